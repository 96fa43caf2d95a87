"""Loading and checking the workflow configuration and the cases sheet.

Both are validated against the JSON schemas in ``workflow/schemas`` with
``jsonschema`` and completed with the schema's defaults (as ``snakemake.utils.validate`` with
``set_default=True`` does, on the schema already read). Errors are raised as
:class:`ConfigError` with one message that names the file, the case, the column and what is
allowed, so that a bad sheet stops the workflow before any job runs.
"""

from __future__ import annotations

import math
from pathlib import Path

import jsonschema
import pandas as pd

from .formats.bvh import bvh_header_timing
from .formats.pose import AUTO_PRESET, available_presets
from .formats.yamlfile import read_yaml

TRUE_WORDS = {"true", "yes", "1", "y"}
FALSE_WORDS = {"false", "no", "0", "n"}


class ConfigError(ValueError):
    """A configuration or cases-sheet problem; the message says where and what is allowed."""


def _load_schema(path: str | Path) -> dict:
    return read_yaml(path)


def _describe_allowed(schema: dict) -> str:
    parts = [f"a {schema['type']}"] if "type" in schema and "enum" not in schema else []
    if "enum" in schema:
        parts.append("one of " + ", ".join(map(str, schema["enum"])))
    if "pattern" in schema:
        parts.append(f"matching {schema['pattern']}")
    if "maxLength" in schema:
        parts.append(f"at most {schema['maxLength']} characters")
    for key, word in (
        ("minimum", ">="),
        ("exclusiveMinimum", ">"),
        ("maximum", "<="),
        ("exclusiveMaximum", "<"),
    ):
        if key in schema:
            parts.append(f"{word} {schema[key]}")
    return " ".join(parts[:1] + [", ".join(parts[1:])]).strip() if parts else "see the schema"


def _schema_error_message(error: jsonschema.ValidationError, root_schema: dict) -> str:
    path = list(error.absolute_path)
    if error.validator == "additionalProperties":
        allowed = ", ".join(sorted(error.schema.get("properties", {})))
        where = ".".join(map(str, path)) or "top level"
        return f"{error.message} at {where}; allowed keys: {allowed}"
    if error.validator == "required":
        return error.message
    sub = root_schema
    for key in path:
        sub = sub.get("properties", {}).get(key, {}) if isinstance(key, str) else sub
    where = ".".join(map(str, path))
    return f"{where}: {error.instance!r} is not allowed; allowed: {_describe_allowed(sub)}"


def _with_defaults(validator_class):
    """``validator_class`` that also sets every missing property that has a ``default`` (the
    jsonschema FAQ's recipe, which ``snakemake.utils.validate`` uses for ``set_default``)."""
    validate_properties = validator_class.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, schema):
        for name, subschema in properties.items():
            if "default" in subschema:
                instance.setdefault(name, subschema["default"])
        yield from validate_properties(validator, properties, instance, schema)

    return jsonschema.validators.extend(validator_class, {"properties": set_defaults})


def validate_config(config: dict, schema_path: str | Path) -> dict:
    """Validate ``config`` in place (defaults filled in); raise ConfigError on the first error."""
    schema = _load_schema(schema_path)
    validator = jsonschema.Draft202012Validator
    errors = sorted(validator(schema).iter_errors(config), key=lambda e: e.path)
    if errors:
        raise ConfigError(f"config: {_schema_error_message(errors[0], schema)}")
    _with_defaults(validator)(schema).validate(config)
    return config


def _convert(value: str, prop: dict, where: str):
    kind = prop.get("type")
    if kind == "number":
        try:
            number = float(value)
        except ValueError:
            raise ConfigError(f"{where}: {value!r} is not a number") from None
        if not math.isfinite(number):
            raise ConfigError(f"{where}: {value!r} is not a finite number")
        return number
    if kind == "integer":
        try:
            return int(value)
        except ValueError:
            raise ConfigError(f"{where}: {value!r} is not an integer") from None
    if kind == "boolean":
        word = value.strip().lower()
        if word in TRUE_WORDS:
            return True
        if word in FALSE_WORDS:
            return False
        raise ConfigError(f"{where}: {value!r} is not a boolean (true/false)")
    return value


def load_cases(
    sheet_path: str | Path,
    schema_path: str | Path,
    *,
    base_dir: str | Path = ".",
    preset_dirs: tuple[str | Path, ...] = (),
) -> pd.DataFrame:
    """Read, convert and validate the cases sheet; one row per case, indexed by ``case_id``.

    Empty cells take the schema default (or stay missing, as NaN, for optional columns without
    one). Checks beyond the schema: unique case ids, a readable pose file, a known skeleton
    preset (or ``auto``) for BVH cases, the model file of an OpenSim case, the force,
    external-loads and reference-moment files where given, and a window with its start before
    its end.
    """
    sheet_path = Path(sheet_path)
    schema = _load_schema(schema_path)
    props = schema["properties"]
    try:
        raw = pd.read_csv(
            sheet_path,
            sep="\t",
            dtype=str,
            keep_default_na=False,
            comment="#",
            skip_blank_lines=True,
        )
    except pd.errors.EmptyDataError:
        raise ConfigError(
            f"{sheet_path}: the cases sheet has no header and no rows (empty, or only comments "
            "and blank lines); see config/README.md for the columns"
        ) from None
    except UnicodeDecodeError:
        raise ConfigError(
            f"{sheet_path}: the cases sheet is not a text file (not UTF-8); save it as a "
            "tab-separated text file"
        ) from None
    except (OSError, pd.errors.ParserError) as exc:
        raise ConfigError(f"{sheet_path}: cannot read the cases sheet ({exc})") from None
    raw.columns = [c.strip() for c in raw.columns]
    unknown = [c for c in raw.columns if c not in props]
    if unknown:
        raise ConfigError(f"{sheet_path}: unknown columns {unknown}; allowed: {', '.join(props)}")
    if "case_id" not in raw.columns:
        raise ConfigError(f"{sheet_path}: the column 'case_id' is required")
    if raw.empty:
        raise ConfigError(
            f"{sheet_path}: the cases sheet has no rows (empty, or only a header, comments and "
            "blank lines); see config/README.md for the columns"
        )

    presets = available_presets(tuple(preset_dirs))
    base_dir = Path(base_dir)
    rows = []
    seen = set()
    for line, record in enumerate(raw.to_dict("records"), start=2):
        case = record.get("case_id", "").strip() or f"<row at line {line}>"
        longest = props["case_id"].get("maxLength")
        if longest and len(case) > longest:
            raise ConfigError(
                f"{sheet_path}: line {line}, column 'case_id': the case id {case[:24]!r}... has "
                f"{len(case)} characters, at most {longest} are allowed (it names files and "
                "directories)"
            )
        row = {}
        for column, value in record.items():
            value = value.strip()
            if value == "":
                continue
            row[column] = _convert(
                value, props[column], f"{sheet_path}: case {case!r}, column {column!r}"
            )
        errors = sorted(
            jsonschema.Draft202012Validator(schema).iter_errors(row), key=lambda e: list(e.path)
        )
        if errors:
            raise ConfigError(
                f"{sheet_path}: case {case!r}, column "
                f"{_column_of(errors[0])!r}: {_schema_error_message(errors[0], schema)}"
            )
        # The schema's defaults of the empty cells (the sheet is flat: one level of columns).
        row |= {
            c: prop["default"] for c, prop in props.items() if c not in row and "default" in prop
        }
        if case in seen:
            raise ConfigError(f"{sheet_path}: case {case!r}, column 'case_id': duplicate id")
        seen.add(case)
        _check_case(row, sheet_path, base_dir, presets, tuple(preset_dirs))
        rows.append(row)
    cases = pd.DataFrame(rows).set_index("case_id", drop=False)
    for column in props:
        if column not in cases:
            cases[column] = math.nan
    return cases


def complete_case_row(
    row: dict,
    schema_path: str | Path,
    *,
    base_dir: str | Path = ".",
    preset_dirs: tuple[str | Path, ...] = (),
) -> dict:
    """One case's row given as a dict (typed values, as :func:`load_cases` makes them),
    validated against the sheet's schema and completed with its defaults, with the checks
    of :func:`load_cases` (files, preset, times in the track); columns without a value or a
    default are None."""
    schema = _load_schema(schema_path)
    props = schema["properties"]
    given = {k: v for k, v in row.items() if v is not None and v != ""}
    case = given.get("case_id", "<row>")
    unknown = [c for c in given if c not in props]
    if unknown:
        raise ConfigError(f"case {case!r}: unknown columns {unknown}; allowed: {', '.join(props)}")
    errors = sorted(
        jsonschema.Draft202012Validator(schema).iter_errors(given), key=lambda e: list(e.path)
    )
    if errors:
        raise ConfigError(
            f"case {case!r}, column {_column_of(errors[0])!r}: "
            f"{_schema_error_message(errors[0], schema)}"
        )
    given |= {c: p["default"] for c, p in props.items() if c not in given and "default" in p}
    _check_case(
        given,
        Path("<row>"),
        Path(base_dir),
        available_presets(tuple(preset_dirs)),
        tuple(preset_dirs),
    )
    return {c: given.get(c) for c in props}


def _column_of(error: jsonschema.ValidationError) -> str:
    if error.validator == "required":
        return error.message.split("'")[1]
    return ".".join(map(str, error.absolute_path)) or "?"


def _check_case(
    row: dict, sheet_path: Path, base_dir: Path, presets: dict, preset_dirs: tuple = ()
) -> None:
    case = row["case_id"]
    where = f"{sheet_path}: case {case!r}"
    pose = base_dir / row["pose_file"]
    if not pose.is_file():
        raise ConfigError(f"{where}, column 'pose_file': no such file {str(pose)!r}")
    try:
        with open(pose, "rb") as fh:
            fh.read(1)
    except OSError as exc:
        raise ConfigError(
            f"{where}, column 'pose_file': cannot read {str(pose)!r} ({exc.strerror})"
        ) from None
    preset = row.get("skeleton_preset")
    if row["format"] == "bvh" and preset != AUTO_PRESET and preset not in presets:
        raise ConfigError(
            f"{where}, column 'skeleton_preset': {preset!r} is not a known "
            f"preset; allowed: {AUTO_PRESET}, {', '.join(sorted(presets))}"
        )
    if row["format"] in ("trc", "keypoints") and preset != AUTO_PRESET:
        from .formats.keypoints import available_keypoint_sets

        sets = available_keypoint_sets(tuple(preset_dirs))
        if preset not in sets:
            raise ConfigError(
                f"{where}, column 'skeleton_preset': {preset!r} is not a known keypoint set; "
                f"allowed: {AUTO_PRESET}, {', '.join(sorted(sets))}"
            )
    if row["format"] == "bvh":
        _check_times_in_track(row, where, pose)
    files = ["model_file"] if row["format"] == "opensim" else []
    files += ["force_file", "external_loads_file", "reference_moments_file"]
    for column in files:
        if row.get(column) is None:
            continue
        path = base_dir / row[column]
        if not path.is_file():
            raise ConfigError(f"{where}, column {column!r}: no such file {str(path)!r}")
    start, end = row.get("window_start_s"), row.get("window_end_s")
    if start is not None and end is not None and not start < end:
        raise ConfigError(
            f"{where}, columns 'window_start_s'/'window_end_s': the start ({start}) must come "
            f"before the end ({end})"
        )


def _check_times_in_track(row: dict, where: str, pose: Path) -> None:
    """The sheet's times of a BVH case inside its track (frame k at k / rate), from the file's
    header; a file without a readable header is left to the import, which names the problem."""
    timing = bvh_header_timing(pose)
    if timing is None:
        return
    frames, frame_time = timing
    dt = 1.0 / row["frame_rate_hz"] if row.get("frame_rate_hz") else frame_time
    t0 = dt if row.get("drop_first_frame") else 0.0
    t1 = (frames - 1) * dt
    for column in ("ic_time_s", "contact_end_s", "window_start_s", "window_end_s"):
        value = row.get(column)
        if value is not None and not t0 - 1e-9 <= value <= t1 + 1e-9:
            raise ConfigError(
                f"{where}, column {column!r}: {value:g} s lies outside the track, which spans "
                f"{t0:g} to {t1:g} s ({frames} frames at {1.0 / dt:g} Hz in {str(pose)!r})"
            )


def batch_indices(draws: int, batch_size: int) -> list[list[int]]:
    """Draw indices of each batch of uncertainty draws (``batch_size`` draws, the last one
    shorter): one job each. Here, not in :mod:`aclmoments.studies.uncertainty`, so that planning the
    workflow imports none of the numerics."""
    size = max(1, int(batch_size))
    return [list(range(i, min(i + size, draws))) for i in range(0, draws, size)]
