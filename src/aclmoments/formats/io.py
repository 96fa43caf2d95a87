"""Files of the workflow: Parquet tables with the project's metadata, tables across cases,
text and figures, all written atomically (temp file + rename). The workflow scripts read and
write through this module; the rest of the package takes and returns arrays and tables.

Every stage table is wide, ``time_s`` first (when it is a time series), float64 columns, rows
sorted, no index. The Parquet schema metadata holds, under the key ``aclmoments``, a JSON object
with at least ``case_id``, ``stage``, ``units`` (column -> unit), ``frame``, ``params`` and
``versions`` (the software that made the file).
"""

from __future__ import annotations

import json
import os
import platform
import tempfile
from importlib import metadata
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

METADATA_KEY = b"aclmoments"

#: The frame of every time series of a case, from the import on.
WORLD_FRAME = (
    "world: x = the skeleton's rest-pose forward direction, y = its left, z = up; origin of "
    "the pose file; SI units; angles per aclmoments.conventions"
)

#: Distributions whose versions every output records.
RECORDED_PACKAGES = (
    "numpy",
    "scipy",
    "pandas",
    "pyarrow",
    "matplotlib",
    "mujoco",
    "pin",
    "snakemake",
)

_UNIT_SUFFIXES = (
    ("_kg_m2_s", "kg m^2/s"),
    ("_rad_s2", "rad/s^2"),
    ("_rad_s", "rad/s"),
    ("_rad", "rad"),
    ("_m_s2", "m/s^2"),
    ("_m_s", "m/s"),
    ("_m", "m"),
    ("_Nm_kg", "N m/kg"),
    ("_pct_BWh", "% BW x height"),
    ("_Nm", "N m"),
    ("_N", "N"),
    ("_BW", "body weights"),
    ("_deg", "deg"),
    ("_s", "s"),
    ("_kg_m2", "kg m^2"),
    ("_kg", "kg"),
    ("_hz", "Hz"),
)


def unit_of(column: str) -> str:
    """Unit of a column from its name suffix ('' when it has none, e.g. a flag)."""
    for suffix, unit in _UNIT_SUFFIXES:
        if column.endswith(suffix):
            return unit
    return ""


def software_versions(code: str | None = None) -> dict[str, str]:
    """Versions of Python and the recorded packages (missing ones as 'not installed').

    ``code``: the fingerprint of the package modules that made the file
    (:func:`aclmoments.fingerprint.code_fingerprint`, the rule's ``code`` parameter), recorded
    as ``aclmoments_code_sha256_16``.
    """
    from .. import __version__

    versions = {"python": platform.python_version(), "aclmoments": __version__}
    if code is not None:
        versions["aclmoments_code_sha256_16"] = str(code)
    for name in RECORDED_PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


def write_table(
    df: pd.DataFrame,
    path: str | Path,
    *,
    case_id: str | None,
    stage: str,
    frame: str,
    params: dict | None = None,
    extra: dict | None = None,
    allow_nan: bool = False,
    code: str | None = None,
) -> None:
    """Write ``df`` to Parquet with the project metadata, atomically (temp file + rename).

    Refuses NaN in float columns (unless ``allow_nan``, for tables across cases where a value
    does not apply) and unsorted ``time_s`` so that no stage writes a silently broken table.
    ``code`` is recorded with the software versions (:func:`software_versions`).
    """
    path = Path(path)
    if "time_s" in df:
        if df.columns[0] != "time_s":
            raise ValueError(f"{path}: time_s must be the first column")
        if not df["time_s"].is_monotonic_increasing:
            raise ValueError(f"{path}: rows are not sorted by time_s")
    floats = df.select_dtypes("number")
    if not allow_nan and floats.isna().any().any():
        bad = floats.columns[floats.isna().any()].tolist()
        raise ValueError(f"{path}: NaN in columns {bad[:8]}")
    meta = {
        "case_id": case_id,
        "stage": stage,
        "frame": frame,
        "units": {c: unit_of(c) for c in df.columns},
        "params": params or {},
        "versions": software_versions(code),
        **(extra or {}),
    }
    table = pa.Table.from_pandas(df.reset_index(drop=True), preserve_index=False)
    table = table.replace_schema_metadata(
        {**(table.schema.metadata or {}), METADATA_KEY: json.dumps(meta, sort_keys=True)}
    )
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        pq.write_table(table, tmp)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def read_table(path: str | Path) -> tuple[pd.DataFrame, dict]:
    """Read a stage table and its project metadata."""
    table = pq.read_table(path)
    raw = (table.schema.metadata or {}).get(METADATA_KEY)
    meta = json.loads(raw) if raw else {}
    return table.to_pandas(), meta


def write_text_atomic(text: str, path: str | Path) -> None:
    """Write a text file atomically (temp file + rename)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        fh.write(text)
    os.chmod(tmp, 0o644)
    os.replace(tmp, path)


def read_meta(path: str | Path) -> dict:
    """The project metadata of a stage table, without reading its data."""
    raw = (pq.read_schema(path).metadata or {}).get(METADATA_KEY)
    return json.loads(raw) if raw else {}


def write_table_set(
    rows: list[dict] | pd.DataFrame,
    stem: str | Path,
    *,
    stage: str,
    caption: str,
    code: str | None = None,
) -> None:
    """Write ``stem``.parquet, .csv and .md from rows (one per case, sorted by case id)."""
    df = pd.DataFrame(rows).sort_values("case_id", kind="stable").reset_index(drop=True)
    stem = Path(stem)
    write_table(
        df,
        stem.with_suffix(".parquet"),
        case_id=None,
        stage=stage,
        frame="",
        params={"cases": df["case_id"].tolist()},
        extra={"caption": caption},
        allow_nan=True,
        code=code,
    )
    write_text_atomic(df.to_csv(index=False, float_format="%.6g"), stem.with_suffix(".csv"))
    md = df.to_markdown(index=False, floatfmt=".4g", missingval="")
    write_text_atomic(f"{caption}\n\n{md}\n", stem.with_suffix(".md"))


#: savefig options of an SVG: no date (two runs write the same file).
SVG_OPTIONS = {"metadata": {"Date": None}}
#: ... and of a PNG: no software tag, and zlib's fastest level (lossless, the same pixels; the
#: default level 6 makes the files about 10 % smaller and takes a figure job a third of a
#: second longer).
PNG_OPTIONS = {"metadata": {"Software": None}, "pil_kwargs": {"compress_level": 1}}


def save_figure(fig, *paths: str | Path) -> None:
    """Save a matplotlib figure atomically to every path (format from the suffix), then close
    it. The layout is computed once, at the first save, and kept for the other formats.

    A figure with a layout engine (constrained layout: every figure of the workflow) already
    fits its canvas and is saved as laid out; only one without is cropped to its tight
    bounding box, which costs a second full draw."""
    import matplotlib.pyplot as plt

    crop = {} if fig.get_layout_engine() is not None else {"bbox_inches": "tight"}
    try:
        for k, path in enumerate(map(Path, paths)):
            path.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=path.suffix)
            os.close(fd)
            try:
                options = SVG_OPTIONS if path.suffix == ".svg" else PNG_OPTIONS
                fig.savefig(tmp, **crop, **options)
                os.chmod(tmp, 0o644)
                os.replace(tmp, path)
            except BaseException:
                Path(tmp).unlink(missing_ok=True)
                raise
            if k == 0:
                fig.set_layout_engine("none")
    finally:
        plt.close(fig)
