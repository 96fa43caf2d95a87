"""The result of a stage: a table with the metadata it is written with.

A stage function returns :class:`StageTable` objects; the workflow's scripts write them with
:func:`write` (Parquet through :func:`aclmoments.formats.io.write_table`) and :func:`run_case
<aclmoments.pipeline.case.run_case>` keeps them in memory. A table read back from a file
(:meth:`StageTable.from_file`) and the one a stage returned carry the same metadata, so the next
stage reads either alike.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import pandas as pd

from .. import conventions as cv
from ..formats import io

if TYPE_CHECKING:
    from ..physics.loads import FootLoads


@dataclass(frozen=True, eq=False)
class StageTable:
    """One stage output: ``data`` (the Parquet file's table) and its metadata.

    ``stage``, ``frame``, ``params`` and ``extra`` are the arguments of
    :func:`aclmoments.formats.io.write_table`; ``allow_nan`` lets a table of values that do not
    apply
    everywhere hold NaN.
    """

    data: pd.DataFrame
    stage: str
    frame: str
    params: dict = field(default_factory=dict)
    extra: dict = field(default_factory=dict)
    allow_nan: bool = False

    @property
    def meta(self) -> dict:
        """The metadata as :func:`aclmoments.formats.io.read_table` returns it from the written file
        (``frame``, ``params`` and every ``extra`` key; JSON types, as in the file)."""
        meta = {"stage": self.stage, "frame": self.frame, "params": self.params, **self.extra}
        return json.loads(json.dumps(meta, sort_keys=True))

    @classmethod
    def from_file(cls, path: str | Path) -> StageTable:
        """A stage table read back from its Parquet file."""
        data, meta = io.read_table(path)
        extra = {k: v for k, v in meta.items() if k not in ("stage", "frame", "params")}
        return cls(data, meta.get("stage", ""), meta.get("frame", ""), meta.get("params", {}),
                   extra)  # fmt: skip


def write(table: StageTable, path: str | Path, *, case_id: str | None, code: str | None) -> None:
    """Write a stage table to Parquet (atomically, with units, versions and ``code``)."""
    io.write_table(
        table.data,
        path,
        case_id=case_id,
        stage=table.stage,
        frame=table.frame,
        params=table.params,
        extra=table.extra,
        allow_nan=table.allow_nan,
        code=code,
    )


def write_all(tables: dict, outputs, *, case_id: str | None, code: str | None) -> None:
    """Write every stage table of ``tables`` (name -> :class:`StageTable`) to the output of
    the same name (a Snakemake ``output`` object or a mapping); a name the outputs lack is an
    error, so that no computed table is silently left unwritten."""
    for name, table in tables.items():
        path = outputs[name] if isinstance(outputs, dict) else getattr(outputs, name)
        write(table, path, case_id=case_id, code=code)


def applied_loads(grf: StageTable) -> pd.DataFrame:
    """The loads that the inverse dynamics and the simulation apply, from a published
    ``grf`` table: each foot's load at the kinematics' bandwidth (``load_bandwidth`` of the
    GRF metadata; :func:`aclmoments.physics.loads.matched_load_table`)."""
    from ..physics.loads import matched_load_table

    meta = grf.meta
    return matched_load_table(grf.data, meta["load_bandwidth"], meta["body_mass_kg"] * cv.G_M_S2)


@dataclass(frozen=True, eq=False)
class Loads:
    """The loads stage's result: ``grf`` (the loads of the moments: the estimate, or the
    measured force), the applied loads (``grf`` at the kinematics' bandwidth) and, for a case
    with a measured force, the estimate and its moments (``estimated``: name -> table)."""

    grf: StageTable
    applied: FootLoads
    applied_table: pd.DataFrame
    bandwidth: dict
    estimated: dict = field(default_factory=dict)
    #: com.parquet: the COM stage's table with the COM path of ``grf``'s force beside the
    #: pose's COM (:func:`aclmoments.estimation.grf.load_com_table`).
    com: StageTable | None = None

    @property
    def diagnostics(self) -> dict:
        return self.grf.extra["diagnostics"]
