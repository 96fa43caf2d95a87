"""Tracking simulation: knee and ankle motors follow the smoothed video kinematics.

Method (section 2.2 of the paper)
    The rigid-body model follows the smoothed kinematics. Every coordinate except the twelve
    knee and ankle hinges (:data:`FREE_COORDINATES`) is *prescribed* rheonomically: at each
    step its position and velocity are those of the input. The knee and ankle hinges are
    *free*; each is driven by a net-muscle-torque motor with the cascaded control law

        ``T_motor = Kv (Kp (q_desired - q) - qdot)``            [N m]

    (``Kp`` in 1/s turns the angle error into a desired angular velocity, ``Kv`` in
    N m s/rad turns the velocity error into a torque) plus a linear torsional damper
    ``T_damping = -c qdot``. The foot loads (:class:`aclmoments.physics.loads.FootLoads`) act on the
    foot bodies as functions of time. The net torque ``T_motor + T_damping`` of each free hinge
    is its joint moment (the moment of the proximal segment on the distal one about the hinge
    axis, positive in the direction of the coordinate).

Mixed forward / inverse dynamics
    With the mass matrix ``M`` and bias forces ``c(q, qdot)`` (gravity, Coriolis and
    centrifugal terms) of MuJoCo at the current state, the free accelerations solve

        ``M_ff qdd_f = tau_f + Q_ext,f - c_f - M_fp qdd_p``

    with ``qdd_p`` the input accelerations of the prescribed coordinates and ``Q_ext`` the
    generalised force of the foot loads (``mujoco.mj_applyFT``). ``c_f + M_fp qdd_p`` is one
    recursive Newton-Euler pass (``mujoco.mj_rne``) with the free accelerations set to zero.
    Contacts, constraints and actuators of the MJCF model are not evaluated: the only external
    loads are ``loads``; gravity is the model's.

Time integration
    The control law is stiff (the default gains put the fast pole ``Kv / I`` of the light foot
    rotations near 1e6 1/s), so explicit schemes are unstable at 1 ms. The torques are
    treated implicitly (linearly implicit / backward Euler), ``M``, ``c``, ``Q_ext`` and
    ``qdd_p`` explicitly at the start of the step. With step ``h``, state ``(q_n, v_n)``
    and ``v_{n+1} = v_n + h a``, ``q_{n+1} = q_n + h v_{n+1}``, the acceleration ``a`` solves

        ``(M_ff + h (Kv + c) I + h^2 Kv Kp I) a =
        Kv Kp (q_des,n+1 - q_n - h v_n) - (Kv + c) v_n + Q_ext,f - c_f - M_fp qdd_p``

    i.e. ``M_ff a = T_net(q_{n+1}, v_{n+1}, q_des,n+1) + Q_ext,f - c_f - M_fp qdd_p``: the
    torque that acts over the step is the control law evaluated at the end of the step. The
    scheme is unconditionally stable for the linear motor and damper terms (L-stable), exact in
    the static steady state (``e_ss = T_load / (Kv Kp)``) and first-order accurate.

Input interpolation
    The simulation steps through the input samples ``time_s`` (uniform), splitting each sample
    interval into ``ceil(interval / timestep_s)`` equal steps. Between samples the prescribed
    positions are the cubic Hermite interpolants of (q, v), the velocities those of (v, a) and
    the accelerations are linear in time; on the samples they equal the input exactly. The
    desired angles of the free coordinates are interpolated the same way.

Output
    One row per input sample in [start, end] (the state is exactly on the samples). A row holds
    the state at its time and the acceleration and torques of the step that *starts* there, so
    that the row satisfies the equations of motion exactly: ``mj_inverse`` at ``q_full[r]``,
    ``v_full[r]``, ``a_full[r]`` (every coordinate, read back from MuJoCo; prescribed
    accelerations are the input's) gives ``net_Nm[r]`` on the free hinges up to round-off. The
    torques are the control law at the end of that step (implicit integration): with one step
    per sample, ``motor_Nm[r] = Kv (Kp (desired_rad[r+1] - actual_rad[r+1]) -
    actual_rad_s[r+1])``. For the last row the desired angle one step past the end is
    extrapolated (``q + h v + h^2 a / 2`` of the input).

Initial transient
    The free coordinates start from the input's angle and angular velocity at the start. The
    control law only reaches its tracking state (a lag of about ``qdot / Kp``) after a few
    ``1 / Kp``; in the first milliseconds the torque is large (of order ``-I qdot / h`` in the
    first step, ``I`` the hinge's effective inertia). The run therefore has to start in flight
    or at least :data:`MIN_LEAD_S` before initial contact, and the first :data:`TRANSIENT_S`
    should be discarded (see :func:`steady_mask`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields

import mujoco
import numpy as np
import pandas as pd

from .. import conventions as cv
from ..defaults import configured
from ..estimation.smoothing import weighted_moving_average
from .engines import CoordinateMap
from .loads import SIDES, FootLoads
from .tracking_integration import (  # noqa: F401 (FOOT_BODIES, importable from here)
    FOOT_BODIES,
    free_block_gather,
    grid_loads,
    integrate_steps,
    step_grid,
)

__all__ = [
    "FREE_COORDINATES",
    "MIN_LEAD_S",
    "TRANSIENT_S",
    "SimulationResult",
    "TrackingGains",
    "simulate_tracking",
    "steady_mask",
    "tracking_rms_deg",
]

#: The motor-driven coordinates: the three hinges of each knee and ankle (named order).
FREE_COORDINATES: tuple[str, ...] = tuple(
    c
    for c in cv.COORDINATES
    if any(c.startswith(f"{s}_{j}_") for s in SIDES for j in ("knee", "ankle"))
)

#: Least time between the start of a run that does not start in flight and initial contact (s).
MIN_LEAD_S = 0.08

#: Length of the start-up transient to discard from the results (s); ample for the default
#: gains (time constants 1 / Kp = 0.5 ms and I / Kv < 0.1 ms).
TRANSIENT_S = 0.02

# Relative tolerance on the input's sample step for it to count as uniform, and on time
# comparisons (in units of the sample step).
_UNIFORM_RTOL = 1e-6
_TIME_RTOL = 1e-6

_GAIN_FIELDS = ("kp_per_s", "kv_Nm_s_per_rad", "damping_Nm_s_per_rad")


# --------------------------------------------------------------------------------------------
# Gains
# --------------------------------------------------------------------------------------------


def _check_gain(name: str, value: float, *, allow_zero: bool) -> float:
    try:
        out = float(value)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a number; got {value!r}") from exc
    if not math.isfinite(out) or out < 0.0 or (out == 0.0 and not allow_zero):
        bound = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"{name} must be finite and {bound}; got {value!r}")
    return out


@dataclass(frozen=True)
class TrackingGains:
    """Gains of the knee and ankle motors, ``T = Kv (Kp (q_des - q) - qdot) - c qdot``.

    Attributes
    ----------
    kp_per_s : float
        ``Kp`` (1/s): angle error -> desired angular velocity. With the velocity loop fast
        (overdamped), the angle follows the desired one with a first-order lag of time
        constant ``1 / Kp``: a motion at ``qdot`` lags by ``qdot / Kp`` rad.
    kv_Nm_s_per_rad : float
        ``Kv`` (N m s/rad): velocity error -> torque. A static load ``T`` leaves the angle
        error ``T / (Kv Kp)``; with the hinge's effective inertia ``I`` the closed loop
        ``I s^2 + (Kv + c) s + Kv Kp`` is overdamped for ``Kv >= 4 Kp I``.
    damping_Nm_s_per_rad : float
        ``c`` (N m s/rad) of the passive torsional damper, ``T_d = -c qdot``.
    overrides : mapping
        Per-coordinate values: coordinate -> {field name: value}, e.g.
        ``{"right_knee_flexion": {"kp_per_s": 3000.0}}``.

    The configured values (``simulation`` in config.yaml; the schema's defaults) and why
    (70 kg, 1.75 m model; knee flexion inertia of shank and foot about the knee
    I ~ 0.4 kg m^2, the foot's axial rotation ~0.005 kg m^2):

    * ``Kp = 2000 /s``: the lag ``qdot / Kp`` stays below 0.5 deg for angular velocities up to
      17 rad/s (peaks of knee flexion in landing are 10-20 rad/s; the CMU sample reaches 12.5
      rad/s, RMS 5.8 rad/s -> 0.17 deg RMS).
    * ``Kv = 10000 N m s/rad``: ``Kv >= 4 Kp I`` (overdamped, no overshoot) for I up to
      1.25 kg m^2, i.e. also for heavy subjects; the static error of a 300 N m landing moment is
      300 / (Kv Kp) = 1.5e-5 rad. Stability at 1 ms comes from the implicit integration, not
      from the size of the gains.
    * ``c = 1 N m s/rad``: passive joint damping of the order reported for the knee and ankle
      (0.1 to a few N m s/rad). It only splits the net moment between motor and damper (and
      lengthens the lag by a factor 1 + c / Kv).
    """

    kp_per_s: float
    kv_Nm_s_per_rad: float
    damping_Nm_s_per_rad: float
    overrides: Mapping[str, Mapping[str, float]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        _check_gain("kp_per_s", self.kp_per_s, allow_zero=False)
        _check_gain("kv_Nm_s_per_rad", self.kv_Nm_s_per_rad, allow_zero=False)
        _check_gain("damping_Nm_s_per_rad", self.damping_Nm_s_per_rad, allow_zero=True)
        for coord, values in self.overrides.items():
            if coord not in FREE_COORDINATES:
                raise ValueError(
                    f"gain override for {coord!r}: not a motor-driven coordinate "
                    f"({', '.join(FREE_COORDINATES)})"
                )
            unknown = sorted(set(values) - set(_GAIN_FIELDS))
            if unknown:
                raise ValueError(
                    f"gain override for {coord!r} has unknown field(s) {unknown}; "
                    f"allowed: {list(_GAIN_FIELDS)}"
                )
            for key, value in values.items():
                _check_gain(f"{coord} {key}", value, allow_zero=key == "damping_Nm_s_per_rad")

    @classmethod
    def configured(cls) -> TrackingGains:
        """The gains of the config schema's defaults (``simulation`` in config.yaml)."""
        from ..defaults import schema_defaults

        return gains_from_config(schema_defaults()["simulation"])

    def arrays(self, coordinates: Sequence[str]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(Kp, Kv, c), each (n,), for ``coordinates`` (overrides applied)."""
        out = np.empty((3, len(coordinates)))
        for k, coord in enumerate(coordinates):
            values = self.overrides.get(coord, {})
            for i, name in enumerate(_GAIN_FIELDS):
                out[i, k] = float(values.get(name, getattr(self, name)))
        return out[0], out[1], out[2]

    def to_dict(self) -> dict:
        """Plain-dict form (for logs and tables)."""
        out = {f.name: getattr(self, f.name) for f in fields(self) if f.name != "overrides"}
        out["overrides"] = {k: dict(v) for k, v in self.overrides.items()}
        return out


# --------------------------------------------------------------------------------------------
# Result
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """Output of :func:`simulate_tracking` at the input samples in [start, end].

    Arrays are (K, n) with the columns of ``coordinates`` (the free ones), except ``q_full``,
    ``v_full`` and ``a_full`` (K, len(names)), which hold every coordinate in ``names`` order
    (the model's coordinates; m, m/s, m/s^2 for the root translations). ``desired_rad``,
    ``actual_rad`` and ``actual_rad_s`` are at the row's time; ``actual_rad_s2``, ``motor_Nm``
    and ``damping_Nm`` belong to the integration step that starts at the row (see the module
    docstring). ``timestep_s`` is the step used (the sample interval over
    ``steps_per_sample``); ``n_steps`` counts the steps from the first to the last row.
    """

    time_s: np.ndarray
    coordinates: tuple[str, ...]
    desired_rad: np.ndarray
    actual_rad: np.ndarray
    actual_rad_s: np.ndarray
    actual_rad_s2: np.ndarray
    motor_Nm: np.ndarray
    damping_Nm: np.ndarray
    names: tuple[str, ...]
    q_full: np.ndarray
    v_full: np.ndarray
    a_full: np.ndarray
    gains: TrackingGains
    timestep_s: float
    steps_per_sample: int
    n_steps: int

    @property
    def net_Nm(self) -> np.ndarray:
        """Joint moment: motor plus damping torque (N m), (K, n)."""
        return self.motor_Nm + self.damping_Nm

    @property
    def error_rad(self) -> np.ndarray:
        """Tracking error, desired minus actual (rad), (K, n)."""
        return self.desired_rad - self.actual_rad

    def to_table(
        self, smoothing_window_samples: int | None = None, weights: str = "triangular"
    ) -> pd.DataFrame:
        """``time_s`` then, per free coordinate, ``{coord}_desired_rad``, ``_actual_rad``,
        ``_actual_rad_s``, ``_motor_Nm``, ``_damping_Nm``, ``_Nm`` (net) and, with
        ``smoothing_window_samples``, ``_smoothed_Nm``: the net torque through
        :func:`aclmoments.estimation.smoothing.weighted_moving_average` (odd window >= 3 samples).
        Smooth
        only a table from which the start-up transient has been cut, or discard half a window
        more at the start.
        """
        net = self.net_Nm
        smoothed = None
        if smoothing_window_samples is not None:
            smoothed = weighted_moving_average(net, smoothing_window_samples, weights=weights)
        out = {"time_s": self.time_s}
        for k, coord in enumerate(self.coordinates):
            out[f"{coord}_desired_rad"] = self.desired_rad[:, k]
            out[f"{coord}_actual_rad"] = self.actual_rad[:, k]
            out[f"{coord}_actual_rad_s"] = self.actual_rad_s[:, k]
            out[f"{coord}_motor_Nm"] = self.motor_Nm[:, k]
            out[f"{coord}_damping_Nm"] = self.damping_Nm[:, k]
            out[f"{coord}_Nm"] = net[:, k]
            if smoothed is not None:
                out[f"{coord}_smoothed_Nm"] = smoothed[:, k]
        return pd.DataFrame(out)


def steady_mask(result: SimulationResult, transient_s: float = TRANSIENT_S) -> np.ndarray:
    """Rows at least ``transient_s`` after the start of the run (K,) bool."""
    return result.time_s >= result.time_s[0] + transient_s - 1e-12


def tracking_rms_deg(result: SimulationResult, mask: np.ndarray | None = None) -> pd.Series:
    """RMS of desired minus actual angle (deg) per free coordinate, over the rows in ``mask``
    (K,) bool (all rows when None)."""
    err = result.error_rad
    if mask is not None:
        mask = np.asarray(mask, bool)
        if mask.shape != (err.shape[0],):
            raise ValueError(f"mask must have shape ({err.shape[0]},); got {mask.shape}")
        if not mask.any():
            raise ValueError("mask selects no rows")
        err = err[mask]
    rms = np.degrees(np.sqrt(np.mean(err**2, axis=0)))
    return pd.Series(rms, index=list(result.coordinates), name="tracking_rms_deg")


# --------------------------------------------------------------------------------------------
# Input preparation
# --------------------------------------------------------------------------------------------


def _sample_step(time_s: np.ndarray) -> float:
    if time_s.ndim != 1 or time_s.shape[0] < 2:
        raise ValueError(f"time_s must have shape (N,) with N >= 2; got {time_s.shape}")
    if not np.all(np.isfinite(time_s)) or not np.all(np.diff(time_s) > 0):
        raise ValueError("time_s must be finite and strictly increasing")
    step = (time_s[-1] - time_s[0]) / (time_s.shape[0] - 1)
    dev = float(np.max(np.abs(np.diff(time_s) - step)) / step)
    if dev > _UNIFORM_RTOL:
        raise ValueError(f"time_s must be uniform (relative step deviation {dev:.3g})")
    return float(step)


def _window(time_s: np.ndarray, step: float, start_s, end_s) -> tuple[int, int]:
    tol = _TIME_RTOL * step
    t0 = time_s[0] if start_s is None else float(start_s)
    t1 = time_s[-1] if end_s is None else float(end_s)
    if not (time_s[0] - tol <= t0 and t1 <= time_s[-1] + tol):
        raise ValueError(
            f"start/end [{t0!r}, {t1!r}] s must lie within the input [{time_s[0]!r}, "
            f"{time_s[-1]!r}] s"
        )
    i0 = int(np.searchsorted(time_s, t0 - tol, side="left"))
    i1 = int(np.searchsorted(time_s, t1 + tol, side="right")) - 1
    if i1 <= i0:
        raise ValueError(f"start {t0!r} s and end {t1!r} s leave fewer than two input samples")
    return i0, i1


def _check_start(
    loads: FootLoads, t_start: float, ic_s: float | None, min_lead_s: float | None
) -> None:
    """The run must start in flight, or at least ``min_lead_s`` before initial contact."""
    if min_lead_s is None:
        return
    contact = np.zeros(len(loads.time_s), bool)
    for side in SIDES:
        contact |= np.asarray(loads.contact[side], bool)
    if not contact.any() or np.interp(t_start, loads.time_s, contact.astype(float)) == 0.0:
        return  # in flight
    if ic_s is None:
        raise ValueError(
            f"a foot is in contact at the start of the run ({t_start!r} s): start in flight, or "
            f"give ic_s and start at least {min_lead_s} s before it"
        )
    if ic_s - t_start < min_lead_s - 1e-9:
        raise ValueError(
            f"a foot is in contact at the start of the run ({t_start!r} s), which is only "
            f"{ic_s - t_start:.4f} s before initial contact ({ic_s!r} s); start in flight or at "
            f"least {min_lead_s} s before it"
        )


# --------------------------------------------------------------------------------------------
# Simulation
# --------------------------------------------------------------------------------------------


def _free_coordinates(
    mj: mujoco.MjModel,
    cmap: CoordinateMap,
    gains: TrackingGains,
    free_coordinates: Sequence[str] | None,
) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """The model's coordinate names (``cmap.names``, which must cover every degree of freedom
    once) and the motor-driven ones (``free_coordinates``, default those of
    :data:`FREE_COORDINATES` in the model), checked against the gains' overrides."""
    names = tuple(cmap.names)
    n = len(names)
    if mj.nq != mj.nv or mj.nv != n or sorted(int(i) for i in cmap.mujoco) != list(range(n)):
        raise ValueError(
            f"the coordinate map ({n} names) must cover every degree of freedom of the model "
            f"(nq={mj.nq}, nv={mj.nv}) once"
        )
    if free_coordinates is None:
        free = tuple(c for c in FREE_COORDINATES if c in names)
    else:
        free = tuple(free_coordinates)
    if not free:
        raise ValueError("no motor-driven coordinates: none of FREE_COORDINATES is in the model")
    missing = [c for c in free if c not in names]
    if missing or len(set(free)) != len(free):
        raise ValueError(f"free coordinates must be distinct model coordinates; bad: {missing}")
    not_simulated = sorted(set(gains.overrides) - set(free))
    if not_simulated:
        raise ValueError(f"gain overrides for coordinates that are not free: {not_simulated}")
    return names, free


def _checked_states(
    time_s: np.ndarray, q: np.ndarray, v: np.ndarray, a: np.ndarray, n: int
) -> tuple[np.ndarray, float, dict[str, np.ndarray]]:
    """The input's sample times (N,), s, their uniform step (s) and the desired positions,
    velocities and accelerations ``{"q", "v", "a"}``, each (N, n) and finite."""
    time_s = np.asarray(time_s, float)
    step = _sample_step(time_s)
    arrays = {}
    for label, x in (("q", q), ("v", v), ("a", a)):
        x = np.asarray(x, float)
        if x.shape != (time_s.shape[0], n):
            raise ValueError(f"{label} must have shape ({time_s.shape[0]}, {n}); got {x.shape}")
        if not np.all(np.isfinite(x)):
            raise ValueError(f"{label} contains NaN or infinite values")
        arrays[label] = x
    return time_s, step, arrays


def _run_loads(
    loads: FootLoads | None, t_win: np.ndarray, step: float
) -> tuple[FootLoads, np.ndarray]:
    """The foot loads of a run over the sample times ``t_win`` (K,), s (none: zero loads on
    them), and their sample times (L,), s, which must cover the run (to a fraction of the
    input's sample ``step``)."""
    loads = FootLoads.zero(t_win) if loads is None else loads
    lt = np.asarray(loads.time_s, float)
    if lt[0] > t_win[0] + _TIME_RTOL * step or lt[-1] < t_win[-1] - _TIME_RTOL * step:
        raise ValueError(
            f"the loads ({lt[0]!r} to {lt[-1]!r} s) do not cover the run ({t_win[0]!r} to "
            f"{t_win[-1]!r} s)"
        )
    return loads, lt


def _check_free_joints(mj: mujoco.MjModel, fi: np.ndarray) -> None:
    """Refuse a model with joint damping, friction loss or stiffness on the free coordinates
    (MuJoCo indices ``fi``): the implicit step would ignore them."""
    for label, values in (
        ("damping", mj.dof_damping),
        ("frictionloss", mj.dof_frictionloss),
        ("stiffness", mj.jnt_stiffness[mj.dof_jntid]),
    ):
        if np.any(values[fi] != 0):
            raise ValueError(
                f"the model has joint {label} on free coordinates; it would be ignored "
                "(put it in the gains instead)"
            )


def simulate_tracking(
    mj: mujoco.MjModel,
    cmap: CoordinateMap,
    time_s: np.ndarray,
    q: np.ndarray,
    v: np.ndarray,
    a: np.ndarray,
    loads: FootLoads | None,
    gains: TrackingGains | None = None,
    *,
    timestep_s: float | None = None,
    start_s: float | None = None,
    end_s: float | None = None,
    free_coordinates: Sequence[str] | None = None,
    ic_s: float | None = None,
    min_lead_s: float | None = MIN_LEAD_S,
) -> SimulationResult:
    """Simulate the model following the kinematics (see the module docstring for the method).

    Parameters
    ----------
    mj, cmap
        The model and its coordinate map (:func:`aclmoments.physics.engines.coordinate_map`; any
        :class:`CoordinateMap` whose ``names`` cover every degree of freedom).
    time_s : (N,)
        Uniform sample times of the input (s).
    q, v, a : (N, len(cmap.names))
        Desired (smoothed) positions, velocities and accelerations in ``cmap.names`` order.
    loads
        Foot loads (None: no load, flight); must cover [start, end]. Linear in time between
        its samples.
    gains
        :class:`TrackingGains` (default: the configured gains,
        :meth:`TrackingGains.configured`).
    timestep_s
        Largest integration step (s); each sample interval is split into
        ``ceil(interval / timestep_s)`` equal steps.
    start_s, end_s
        Time window (default: the whole input); the run starts on the first sample at or after
        ``start_s`` and ends on the last one at or before ``end_s``.
    free_coordinates
        Motor-driven coordinates (default: those of :data:`FREE_COORDINATES` in the model).
    ic_s
        Time of initial contact (s), for the start condition.
    min_lead_s
        Start condition: the run must start in flight (no ``loads.contact`` flag set at the
        start) or at least ``min_lead_s`` before ``ic_s``; None disables the check.

    Returns
    -------
    SimulationResult
    """
    if timestep_s is None:
        timestep_s = configured("simulation", "timestep_s")
    gains = TrackingGains.configured() if gains is None else gains
    names, free = _free_coordinates(mj, cmap, gains, free_coordinates)
    time_s, step, arrays = _checked_states(time_s, q, v, a, len(names))
    timestep_s = float(timestep_s)
    if not math.isfinite(timestep_s) or timestep_s <= 0:
        raise ValueError(f"timestep_s must be positive; got {timestep_s!r}")
    i0, i1 = _window(time_s, step, start_s, end_s)
    t_win = time_s[i0 : i1 + 1]
    loads, lt = _run_loads(loads, t_win, step)
    _check_start(loads, float(t_win[0]), ic_s, min_lead_s)

    fi = cmap.mujoco[[names.index(c) for c in free]].astype(np.int64)  # MuJoCo indices
    _check_free_joints(mj, fi)

    # ---- input on the step grid (MuJoCo order) ------------------------------------------
    grid = step_grid(cmap, arrays, i0, i1, fi, step, timestep_s, t_win)
    sub, h, qdes = grid.sub, grid.h, grid.qdes

    kp, kv, c = gains.arrays(free)
    k_pos = kv * kp
    # rhs = k_pos * qdes[k+1] - k_pos * q - (h k_pos + kv + c) v + Q_ext,f - rne_f
    drive = k_pos * qdes
    coef_q = k_pos
    coef_v = h * k_pos + kv + c
    diag_add = h * (kv + c) + h * h * k_pos

    # Foot loads on the step grid; the mass-matrix block of the free coordinates, gathered
    # from sparse M.
    loaded = grid_loads(mj, loads, lt, grid.t_grid, grid.n_steps)
    gather = free_block_gather(mj, fi, diag_add)
    rec_state, rec_acc, rec_qpos, rec_qvel = integrate_steps(
        mj, grid, fi, t_win.shape[0], drive, coef_q, coef_v, loaded, gather
    )

    # ---- output on the samples --------------------------------------------------------------
    nf = len(free)
    n_steps = grid.n_steps
    rows = np.arange(0, n_steps + 1, sub)
    end = rows + 1  # end of the step that starts at each row
    q_end, v_end = rec_state[end, :nf], rec_state[end, nf:]
    motor = kv * (kp * (qdes[end] - q_end) - v_end)
    damping = -c * v_end
    acc = rec_acc[rows]
    a_full_m = grid.am.copy()
    a_full_m[:, fi] = acc
    return SimulationResult(
        time_s=t_win.copy(),
        coordinates=free,
        desired_rad=qdes[rows],
        actual_rad=rec_state[rows, :nf],
        actual_rad_s=rec_state[rows, nf:],
        actual_rad_s2=acc,
        motor_Nm=motor,
        damping_Nm=damping,
        names=names,
        q_full=cmap.from_mujoco(rec_qpos).copy(),
        v_full=cmap.from_mujoco(rec_qvel).copy(),
        a_full=cmap.from_mujoco(a_full_m).copy(),
        gains=gains,
        timestep_s=h,
        steps_per_sample=sub,
        n_steps=n_steps,
    )


# --------------------------------------------------------------------------------------------
# The simulate stage of one case
# --------------------------------------------------------------------------------------------


def gains_from_config(config_sim: Mapping) -> TrackingGains:
    """Gains from the ``simulation`` section of config.yaml."""
    return TrackingGains(
        kp_per_s=float(config_sim["kp_per_s"]),
        kv_Nm_s_per_rad=float(config_sim["kv_Nm_s_per_rad"]),
        damping_Nm_s_per_rad=float(config_sim["damping_Nm_s_per_rad"]),
        overrides=dict(config_sim.get("overrides") or {}),
    )


def simulate_case(
    mj: mujoco.MjModel,
    cmap: CoordinateMap,
    kinematics: pd.DataFrame,
    grf: pd.DataFrame,
    ic_time_s: float | None,
    gains: TrackingGains,
    timestep_s: float,
) -> tuple[SimulationResult, np.ndarray]:
    """Simulate one case (kinematics.parquet and grf.parquet tables); returns the result and
    the mask of rows after the start transient (:func:`steady_mask`)."""
    from .com import state_arrays

    q, v, a = state_arrays(kinematics)
    result = simulate_tracking(
        mj,
        cmap,
        kinematics["time_s"].to_numpy(),
        q,
        v,
        a,
        FootLoads.from_table(grf),
        gains,
        timestep_s=float(timestep_s),
        ic_s=ic_time_s,
    )
    return result, steady_mask(result)


def tracking_rms_rows(
    case_id: str, result: SimulationResult, keep: np.ndarray, contact: np.ndarray
) -> list[dict]:
    """Tracking RMS (deg) per knee and ankle coordinate over contact and the whole run."""
    whole = tracking_rms_deg(result, keep)
    during = tracking_rms_deg(result, keep & contact) if (keep & contact).any() else None
    rows = []
    for coord in result.coordinates:
        side, joint, *axis = coord.split("_")
        rows.append(
            {
                "case_id": case_id,
                "coordinate": coord,
                "side": side,
                "joint": joint,
                "axis": "_".join(axis),
                "rms_run_deg": float(whole[coord]),
                "rms_contact_deg": float(during[coord]) if during is not None else float("nan"),
            }
        )
    return rows


def moments_table(
    result: SimulationResult, keep: np.ndarray, smoothing_window_s: float
) -> tuple[pd.DataFrame, int]:
    """The simulation.parquet table: the rows after the start transient, with every net
    moment also through the paper's triangular weighted average of ``smoothing_window_s``
    (an odd number of samples, at least 3) as ``{coordinate}_smoothed_Nm``. Returns the table
    and the window in samples."""
    window = max(
        3,
        int(round(float(smoothing_window_s) / result.timestep_s / result.steps_per_sample)) | 1,
    )
    table = result.to_table().loc[keep].reset_index(drop=True)
    net = table[[f"{c}_Nm" for c in result.coordinates]].to_numpy()
    smoothed = weighted_moving_average(net, window, weights="triangular")
    for k, coord in enumerate(result.coordinates):
        table.insert(
            table.columns.get_loc(f"{coord}_Nm") + 1, f"{coord}_smoothed_Nm", smoothed[:, k]
        )
    return table, window
