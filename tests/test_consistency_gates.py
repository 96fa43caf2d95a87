"""Consistency gates against plausible mistakes that gave wrong moments without a word: an IC on
a foot in the air, a force file in another clock or with its feet swapped, a window that starts
inside a stance, a sheet IC outside the window; the repair of glitches of light segments; one
line and a hint that points to the cause for each. The bad inputs are made on the fly from the
shipped files (in ``tmp_path``)."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from aclmoments import run_case
from aclmoments.errors import InputError
from aclmoments.estimation import contact_gates, glitch_repair, plate_gates
from aclmoments.formats.bvh import read_bvh
from aclmoments.formats.forceplate import ForceDataError, read_external_loads
from aclmoments.outputs import qc, qc_physics

REPO = Path(__file__).resolve().parents[1]
CONFIG = REPO / "config" / "config.yaml"
SAMPLE = REPO / "data" / "raw" / "cmu_127_13" / "cmu_127_13_run_sidestep_left.bvh"
BMC = REPO / "data" / "raw" / "bmc_running"
GATES = {
    "ic_sole_height_m": 0.1,
    "ic_speed_ratio_max": 1.0,
    "plate_cop_distance_m": 0.05,
    "impulse_warn_fraction": 0.1,
    "impulse_fail_fraction": 0.3,
    "glitch_max_frames": 3,
    "glitch_max_effect_pct_bwh": 1.0,
}


def case_row(case_id, **changes):
    from aclmoments.pipeline.case import case_row as row_of
    from aclmoments.pipeline.case import load_config

    row = row_of(case_id, load_config(CONFIG, REPO), REPO)
    return {**row, **changes}


def run(case_id, **changes):
    return run_case(case_row(case_id, **changes), CONFIG, base_dir=REPO, simulate=False)


def glitched_bvh(tmp_path, joint, frame, degrees, channel="Xrotation", to_end=False) -> Path:
    """The sample file with ``degrees`` added to one rotation channel of ``joint`` in one
    frame (``to_end``: in that frame and every later one, a step)."""
    lines = SAMPLE.read_text().splitlines()
    motion = read_bvh(SAMPLE)
    spec = next(j for j in motion.joints if j.name == joint)
    column = spec.channel_start + spec.channels.index(channel)
    k0 = next(i for i, line in enumerate(lines) if line.startswith("Frame Time")) + 1 + frame
    for k in range(k0, len(lines) if to_end else k0 + 1):
        values = lines[k].split()
        if not values:
            continue
        values[column] = f"{float(values[column]) + degrees:.4f}"
        lines[k] = " ".join(values)
    path = tmp_path / f"{joint}_{frame}_{degrees:g}{'_step' if to_end else ''}.bvh"
    path.write_text("\n".join(lines) + "\n")
    return path


def import_sample(path):
    from aclmoments.pipeline import settings as st
    from aclmoments.pipeline.importing import import_pose

    row = case_row("cmu_127_13", pose_file=str(path))
    case = st.import_params(row)
    return import_pose(case, {"pose_file": str(path)}, st.ImportSettings((), 0.02, GATES))


# --------------------------------------------------------------------------------------------
# 1. An IC on a foot in the air
# --------------------------------------------------------------------------------------------


def test_sheet_ic_on_a_foot_in_the_air_is_refused_naming_its_height_and_the_other_side():
    with pytest.raises(contact_gates.ContactGateError) as err:
        run("drop_landing_lab", injured_side="left")
    text = str(err.value)
    assert "case drop_landing_lab" in text and "gate ic_sole_height" in text
    assert "left (injured) foot's lowest sole point is 0.3" in text
    assert "Is injured_side right?" in text
    assert "\n" not in text


def test_the_ic_gates_follow_the_input_quality_and_a_swapped_side_is_refused_at_both():
    """A video track's feet float and sink by centimetres (gates.by_quality widens the two IC
    limits for it), yet the injured side swapped on drop_landing_lab (the left foot 0.34 m up)
    is still refused when the sheet says the input is video."""
    from aclmoments.pipeline import settings as st
    from aclmoments.pipeline.case import load_config

    config = load_config(CONFIG, REPO)
    video = st.rule_params(config, case_row("lab_cut_video"))["dynamics"]["gates"]
    lab = st.rule_params(config, case_row("lab_cut_lab"))["dynamics"]["gates"]
    assert (lab["ic_sole_height_m"], lab["ic_speed_ratio_max"]) == (0.1, 1.0)
    assert (video["ic_sole_height_m"], video["ic_speed_ratio_max"]) == (0.2, 2.0)
    with pytest.raises(contact_gates.ContactGateError, match="gate ic_sole_height"):
        run("drop_landing_lab", injured_side="left", quality="video")


def test_shipped_ic_passes_the_contact_gates_and_they_reach_the_qc_rows():
    result = run("drop_landing_lab")
    diagnostics = result.stage_tables["grf"].meta["diagnostics"]
    rows = {r["gate"]: r for r in diagnostics["consistency_gates"]}
    assert rows["ic_sole_height"]["status"] == "pass"
    assert 0.0 <= rows["ic_sole_height"]["value"] < 0.05  # the right foot is down at 0.11 s
    assert rows["ic_sole_slowing"]["value"] < 0.5
    grf = result.stage_tables["grf"]
    gates = {r["gate"] for r in qc_physics.physics_gates("drop_landing_lab", grf.data, grf.meta)}
    assert {"ic_sole_height", "ic_sole_slowing", "ic_not_at_window_start"} <= gates


def test_no_initial_contact_stops_the_loads_stage_before_any_moment():
    """A window that holds only the flight before the landing (drop_landing_lab, 0-0.1 s, no
    sheet IC): no IC is found, and the case stops in the loads stage with the one-line
    message of what was searched, before grf.parquet or any moment exists."""
    from aclmoments.errors import NoContactError

    with pytest.raises(NoContactError) as err:
        run("drop_landing_lab", ic_time_s=None, window_start_s=0.0, window_end_s=0.1)
    text = str(err.value)
    assert text.startswith("case drop_landing_lab: no initial contact of the right")
    assert "window 0 to 0.1 s" in text and "ic_time_s" in text and "\n" not in text


def test_a_swinging_foot_is_not_slowing():
    """A sole point moving at constant speed past the ground: the speed ratio is 1."""
    t = np.arange(0, 0.3, 0.001)
    point = np.stack([2.0 * t, 0 * t, 0.01 + 0 * t], axis=1)
    sole = {s: {p: point.copy() for p in contact_gates.SOLE_POINTS} for s in ("left", "right")}
    assert contact_gates.sole_speed_ratio(t, sole, "right", 150) == pytest.approx(1.0)
    stopping = point.copy()
    stopping[150:, 0] = stopping[150, 0]
    sole["right"] = {p: stopping for p in contact_gates.SOLE_POINTS}
    assert contact_gates.sole_speed_ratio(t, sole, "right", 150) < 0.05


# --------------------------------------------------------------------------------------------
# 2-3. A force file in another clock, swapped plates, no measured stance, impulse
# --------------------------------------------------------------------------------------------


def shifted_force_file(tmp_path, shift_s=100.0) -> Path:
    lines = (BMC / "grf_run.mot").read_text().splitlines()
    k = next(i for i, line in enumerate(lines) if line.strip().startswith("time"))
    body = [
        "\t".join([f"{float(line.split()[0]) + shift_s:.8f}", *line.split()[1:]])
        for line in lines[k + 1 :]
        if line.strip()
    ]
    path = tmp_path / "grf_shifted.mot"
    path.write_text("\n".join(lines[: k + 1] + body) + "\n")
    return path


def edited_loads(tmp_path, old, new, name) -> Path:
    text = (BMC / "grf_setup.xml").read_text()
    assert old in text
    path = tmp_path / name
    path.write_text(text.replace(old, new))
    return path


def test_force_file_in_another_clock_is_refused(tmp_path):
    with pytest.raises(plate_gates.PlateGateError, match="gate plate_time_overlap") as err:
        run("bmc_running", force_file=str(shifted_force_file(tmp_path)))
    assert "spans 100 to 100.8 s" in str(err.value) and "0 % covered" in str(err.value)


def test_swapped_external_loads_bodies_are_refused_naming_plate_and_feet(tmp_path):
    text = (BMC / "grf_setup.xml").read_text()
    swapped = text.replace("calcn_r", "X").replace("calcn_l", "calcn_r").replace("X", "calcn_l")
    path = tmp_path / "swapped.xml"
    path.write_text(swapped)
    with pytest.raises(plate_gates.PlateGateError, match="gate plate_cop_under_foot") as err:
        run("bmc_running", external_loads_file=str(path))
    text = str(err.value)
    assert "plate 'left' (assigned to the right foot)" in text
    assert "from the right sole and 0.000 m from the left sole" in text
    assert "swapped" in text


def test_shipped_force_plate_passes_every_plate_gate():
    result = run("bmc_running")
    rows = {
        r["gate"]: r for r in result.stage_tables["grf"].meta["diagnostics"]["consistency_gates"]
    }
    assert rows["plate_time_overlap"]["value"] == pytest.approx(1.0)
    assert rows["plate_cop_under_foot"]["value"] < 0.005
    assert rows["plate_injured_stance"]["status"] == "pass"
    assert rows["plate_impulse"]["status"] == "pass" and rows["plate_impulse"]["value"] < 0.05


def test_no_measured_stance_of_the_injured_foot_fails():
    t = np.arange(0, 0.5, 0.001)
    plate = pd.DataFrame({"time_s": t, "left_contact": t > 0.1, "right_contact": False})
    row = plate_gates.stance_gate("c", plate, "right")
    assert row["status"] == "fail" and "loaded: left" in row["message"]


def ballistic_stance(mass_kg=70.0, force_scale=1.0):
    """A body that stands on the right plate 0.1-0.4 s with a half-sine vertical force and is
    ballistic elsewhere: its COM velocity by integration, the plate's force scaled by
    ``force_scale`` (1: the balance holds exactly)."""
    t = np.arange(0, 0.5, 0.001)
    on = (t >= 0.1) & (t <= 0.4)
    fz = np.where(on, 2.0 * mass_kg * 9.81 * np.sin(np.pi * (t - 0.1) / 0.3), 0.0)
    acc = fz / mass_kg - 9.81
    vz = -1.0 + np.concatenate([[0.0], np.cumsum(0.5 * (acc[1:] + acc[:-1]) * 0.001)])
    plate = pd.DataFrame({"time_s": t})
    for side in ("left", "right"):
        for a in "xyz":
            plate[f"{side}_grf_{a}_N"] = (fz * force_scale if a == "z" else 0 * t) * (
                side == "right"
            )
        plate[f"{side}_contact"] = on & (side == "right")
    com = pd.DataFrame({"com_x_m_s": 0 * t, "com_y_m_s": 0 * t, "com_z_m_s": vz})
    contact = {"left": np.zeros(len(t), bool), "right": on}
    return plate, com, contact


def test_impulse_gate_is_zero_for_a_balanced_stance_and_grades_a_wrong_force():
    plate, com, contact = ballistic_stance()
    row = plate_gates.impulse_gate("c", plate, com, contact, 70.0, "right", 0.1, 0.3)
    assert row["status"] == "pass" and row["value"] < 1e-3
    plate, com, contact = ballistic_stance(force_scale=1.2)  # ~0.2 of the impulse is extra
    row = plate_gates.impulse_gate("c", plate, com, contact, 70.0, "right", 0.1, 0.3)
    assert row["status"] == "warn" and 0.1 < row["value"] < 0.3
    plate, com, contact = ballistic_stance(force_scale=2.0)
    assert (
        plate_gates.impulse_gate("c", plate, com, contact, 70.0, "right", 0.1, 0.3)["status"]
        == "fail"
    )
    contact["left"][200:250] = True  # a step off the plates: the balance does not apply
    row = plate_gates.impulse_gate("c", plate, com, contact, 70.0, "right", 0.1, 0.3)
    assert row["status"] == "not available"


def test_distance_to_the_sole_is_zero_inside_and_euclidean_outside():
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    points = np.array([[0.5, 0.5], [2.0, 0.5], [2.0, 2.0], [-0.3, 0.5]])
    d = plate_gates.distance_to_sole(points, np.repeat(square[None], 4, axis=0))
    np.testing.assert_allclose(d, [0.0, 1.0, math.sqrt(2.0), 0.3], atol=1e-12)


# --------------------------------------------------------------------------------------------
# 5. Windows: an IC at the window's first sample, a sheet IC outside the window, no IC
# --------------------------------------------------------------------------------------------


def test_window_that_starts_inside_a_stance_is_refused():
    with pytest.raises(contact_gates.ContactGateError, match="ic_not_at_window_start") as err:
        run("cmu_127_13", window_start_s=0.5, window_end_s=1.2)
    assert "the window's first sample (0.5 s)" in str(err.value)
    assert "window_start_s" in str(err.value) and "ic_time_s" in str(err.value)


def test_sheet_ic_outside_the_window_is_refused_at_import():
    rows = qc.time_gates(
        "c", np.arange(0, 1.5, 0.01), {"ic_time_s": 0.3, "window_start_s": 0.5,
                                       "window_end_s": 1.2}
    )  # fmt: skip
    row = {r["gate"]: r for r in rows}["ic_time_s_inside_window"]
    assert row["status"] == "fail" and "the window spans 0.5 to 1.2 s" in row["message"]
    with pytest.raises(qc.ImportGateError, match="gate ic_time_s_inside_window"):
        qc.raise_on_failure(rows, "x.bvh")


def test_no_ic_names_what_was_searched_and_offers_the_sheet_and_the_window():
    text = contact_gates.no_ic_message(
        "c", np.linspace(0.5, 1.2, 701), "right", (0.5, 1.2), {"ground_height_source": "5th"}
    )
    assert "no initial contact of the right (injured) foot" in text
    assert "window 0.5 to 1.2 s" in text and "ic_time_s" in text and "window_start_s" in text
    row = qc_physics.contact_gate("c", {"ic_time_s": None, "no_ic_message": text})
    assert row["status"] == "fail" and row["message"].startswith("no initial contact")


# --------------------------------------------------------------------------------------------
# 6. Glitches of light segments are repaired, heavy ones refuse the case
# --------------------------------------------------------------------------------------------


def test_wrist_glitch_of_one_frame_is_interpolated_warned_and_recorded(tmp_path):
    pose = import_sample(glitched_bvh(tmp_path, "RightHand", 60, 170.0))
    quality = pose.extra["quality"]
    (entry,) = quality["repaired_glitches"]
    assert entry["joint"] == "right_wrist" and entry["rows"] == [59, 59]
    assert entry["effect_bound_pct_bwh"] < 0.1
    row = {r["gate"]: r for r in quality["gates"]}["glitch_repair"]
    assert row["status"] == "warn" and "right_wrist at rows 59-59" in row["message"]
    clean = import_sample(SAMPLE).data
    wrist = [c for c in clean.columns if c.startswith("right_wrist")]
    # the repaired frame lies between its neighbours; every other frame is untouched
    np.testing.assert_allclose(pose.data.drop(index=59)[wrist], clean.drop(index=59)[wrist])
    lo = clean.loc[[58, 60], wrist].min().to_numpy() - 1e-9
    hi = clean.loc[[58, 60], wrist].max().to_numpy() + 1e-9
    assert np.all((pose.data.loc[59, wrist].to_numpy() >= lo) & (pose.data.loc[59, wrist] <= hi))


@pytest.mark.parametrize(
    ("joint", "degrees", "why"),
    [
        ("RightLeg", 170.0, "enters the knee and ankle moments directly"),
        ("LowerBack", 120.0, "exceeds 1"),
        ("LeftArm", 170.0, "exceeds 1"),
    ],
)
def test_glitches_of_heavy_segments_or_of_the_legs_refuse_the_case(tmp_path, joint, degrees, why):
    with pytest.raises(qc.ImportGateError, match="gate glitch_repair") as err:
        import_sample(glitched_bvh(tmp_path, joint, 60, degrees))
    assert why in str(err.value) and "angular_velocity_bound" in str(err.value)


def test_effect_bound_is_the_displaced_weight_over_body_weight_times_height():
    """A hand alone turned by 180 degrees: its mass fraction times twice its COM distance from
    the wrist, over the height."""
    reach = glitch_repair.segment_reach(1.75, {})
    mass, com, _ = reach["right_hand"]
    bound = glitch_repair.effect_bound_pct_bwh("right_wrist", math.pi, 1.75, reach)
    assert bound == pytest.approx(100 * mass * 2 * com / 1.75)
    assert 0.0061 * 0.99 < mass < 0.0061 * 1.01  # de Leva's 0.61 %
    assert glitch_repair.subtree("right_elbow") == ("right_forearm", "right_hand")
    assert glitch_repair.DIRECT_SEGMENTS == {"left_shank", "left_foot", "right_shank", "right_foot"}


def test_a_jump_that_does_not_come_back_is_a_step_spread_over_a_window_a_joint_can_move_in():
    q = np.zeros((20, 3))
    q[10:, 0] = 3.0
    glitches, complete = glitch_repair.find_glitches(q, 1 / 120, 100.0, 3)
    assert glitches == [] and not complete  # not a glitch: it does not come back
    # As a step: the shortest window around the jump whose mean rate is at most half the
    # bound, widened a frame each side at a time: 3 rad over 9 frame intervals (40 rad/s).
    (window,), complete = glitch_repair.find_glitches(q, 1 / 120, 100.0, 3, steps=True)
    assert complete and window == (6, 13)
    rate = 3.0 / ((window[1] + 1 - (window[0] - 1)) / 120)
    assert rate <= glitch_repair.STEP_RATE_FRACTION * 100.0
    q[12:, 0] = 0.0  # out at row 10, back at row 12: rows 10-11
    assert glitch_repair.find_glitches(q, 1 / 120, 100.0, 3) == ([(10, 11)], True)
    assert glitch_repair.find_glitches(q, 1 / 120, 100.0, 3, steps=True) == ([(10, 11)], True)
    # A fast run longer than glitch_max_frames is motion, not a step: left to the gate.
    fast = np.zeros((20, 3))
    fast[8:14, 0] = np.arange(1, 7) * 1.0
    fast[14:, 0] = 6.0
    assert glitch_repair.find_glitches(fast, 1 / 120, 100.0, 3, steps=True)[1] is False


def test_a_wrist_that_jumps_and_stays_is_spread_warned_and_recorded(tmp_path):
    """A real converter's fault (a CMU file's right wrist jumps at 114 rad/s once and stays):
    the sample's right wrist turned by 55 degrees from frame 60 on. The step is spread over a
    few frames around it, warned, recorded as a step in the pose metadata and the QC row; the
    frames outside the window keep the stepped file's angles (the hand ends where the file
    says), and the case goes on."""
    stepped = glitched_bvh(tmp_path, "RightHand", 60, 55.0, to_end=True)
    raw = import_sample(glitched_bvh(tmp_path, "RightHand", 60, 0.0, to_end=True)).data
    pose = import_sample(stepped)
    (entry,) = pose.extra["quality"]["repaired_glitches"]
    assert entry["joint"] == "right_wrist" and entry["kind"] == "step"
    first, last = entry["rows"]
    assert first <= 59 <= last and last - first <= 6
    assert entry["effect_bound_pct_bwh"] < 0.1
    row = {r["gate"]: r for r in pose.extra["quality"]["gates"]}["glitch_repair"]
    assert row["status"] == "warn" and "a step of right_wrist" in row["message"]
    wrist = [c for c in pose.data.columns if c.startswith("right_wrist")]
    # Outside the window: the clean file's angles before, the turned hand's after.
    np.testing.assert_allclose(pose.data.loc[: first - 1, wrist], raw.loc[: first - 1, wrist])
    assert not np.allclose(pose.data.loc[last + 1 :, wrist], raw.loc[last + 1 :, wrist])
    rate = np.abs(np.diff(pose.data[wrist].to_numpy(), axis=0)) * 120.0
    assert rate.max() < qc.MAX_ANGULAR_VELOCITY_RAD_S
    # The same step in a knee refuses the case.
    with pytest.raises(qc.ImportGateError, match="gate glitch_repair"):
        import_sample(glitched_bvh(tmp_path, "RightLeg", 60, 55.0, to_end=True))


# --------------------------------------------------------------------------------------------
# 7. One line, and hints that point to the cause
# --------------------------------------------------------------------------------------------


def test_force_file_errors_are_input_errors_without_a_wrong_hint(tmp_path):
    assert issubclass(ForceDataError, InputError)
    no_torque = edited_loads(tmp_path, "L_ground_torque_", "L_moment_", "no_torque.xml")
    with pytest.raises(ForceDataError, match="torque columns") as err:
        read_external_loads(no_torque, BMC / "grf_run.mot")
    assert "torque_identifier" in str(err.value)
    unknown = edited_loads(tmp_path, "calcn_l", "calcaneus_left", "unknown_body.xml")
    with pytest.raises(ForceDataError, match="applied_to_body 'calcaneus_left'") as err:
        read_external_loads(unknown, BMC / "grf_run.mot")
    assert "body_sides" not in str(err.value) and "calcn_l" in str(err.value)


def test_force_file_error_in_a_script_is_one_line(tmp_path):
    unknown = edited_loads(tmp_path, "calcn_l", "calcaneus_left", "unknown_body.xml")
    log = tmp_path / "job.log"
    script = tmp_path / "script.py"
    script.write_text(
        "from aclmoments import runlog\n"
        "from aclmoments.formats.forceplate import read_external_loads\n"
        f"runlog.configure({str(log)!r}, case='bmc_running')\n"
        f"read_external_loads({str(unknown)!r}, {str(BMC / 'grf_run.mot')!r})\n"
    )
    proc = subprocess.run([sys.executable, str(script)], capture_output=True, text=True)
    assert proc.returncode == 1 and "Traceback" not in proc.stderr
    lines = log.read_text().strip().splitlines()
    assert len(lines) == 1 and "case bmc_running:" in lines[0] and "unknown_body.xml" in lines[0]


@pytest.mark.parametrize("factor", [1.2, 2.0])
def test_time_base_hint_gives_the_true_factor_from_the_flight_parabola(factor):
    """A ballistic raw COM on a time base stretched by ``factor``: the parabola gives
    -g / factor^2 and the hint the factor, whatever the filtered mean says."""
    t = np.arange(0.0, 0.4, 1 / 120) * factor
    z = 1.0 + 1.0 * (t / factor) - 0.5 * 9.81 * (t / factor) ** 2
    raw = (t, np.stack([0 * t, 0 * t, z], axis=1))
    grid = np.arange(t[0], t[-1], 0.001)
    grf = pd.DataFrame({"time_s": grid, "flight": True})
    parabola = contact_gates.flight_parabola(raw, grf)
    assert parabola == pytest.approx(-9.81 / factor**2, rel=1e-9)
    hint = qc_physics.time_base_hint(-1.5, parabola)
    assert f"a time base off by a factor {factor:.3g}" in hint


def test_degrees_read_as_radians_are_named():
    t = np.arange(0, 1, 0.01)
    data = pd.DataFrame(
        {"time_s": t, "pelvis_x_m": 0 * t, "right_knee_flexion_rad": 60 * np.sin(8 * t)}
    )
    row = {r["gate"]: r for r in qc.track_bound_gates("c", data, 0.01)}["angular_velocity_bound"]
    assert row["status"] == "fail" and "likely in degrees, not radians" in row["message"]


def test_implausible_body_points_to_mass_for_height_not_the_unit():
    row = contact_gates.body_gate("c", 40.0, 2.10)
    assert row["status"] == "fail" and "9.07 kg/m^2" in row["message"]
    assert "body_mass_kg and height_m" in row["message"]
    assert contact_gates.body_gate("c", 70.0, 1.75)["status"] == "pass"
    skeleton = {"segment_lengths_m": {"left_thigh": 0.42, "left_shank": 0.44}}  # about 1.75 m
    row = qc.height_gate("c", skeleton, 2.10, 0.0254 / 0.45)
    assert row["status"] == "warn" and "check the sheet's height_m" in row["message"]
    assert "check metres_per_unit" not in row["message"]
    row = qc.height_gate("c", skeleton, 1.75 * 2.54, 0.01)  # a file in inches read as cm
    assert "check metres_per_unit" in row["message"]
