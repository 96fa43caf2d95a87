"""Names shared by the uncertainty draws (:mod:`aclmoments.studies.uncertainty`) and their
bands (:mod:`aclmoments.studies.uncertainty_bands`): the error sources, the percentiles, the
peak windows and the Table 1 values with intervals. Apart from the draws' module, so that the
bands, which only read the draws' tables, start without the body model and the engines.
"""

from __future__ import annotations

from ..outputs.tables import TRUTH_SUMMARY_KEYS

#: The error sources, in the order of their one-source batches.
SOURCES = ("pose", "body", "ic", "cop", "cutoff")
#: Percentiles of the bands.
PERCENTILES = (5, 25, 50, 75, 95)
#: Peak windows after IC (s): the paper's 0-100 ms and its "reasonable" 80-150 ms.
PEAK_WINDOWS = {"0_100ms": (0.0, 0.1), "80_150ms": (0.08, 0.15)}
#: Table 1 values (kinematics summary) that get intervals.
TABLE1_KEYS = (*TRUTH_SUMMARY_KEYS, "contact_duration_s")


def percentile_column(column: str, pct: int) -> str:
    """``right_knee_valgus_ext_Nm`` -> ``right_knee_valgus_ext_p05_Nm`` (the unit stays last)."""
    for unit in ("_Nm_kg", "_Nm", "_N"):
        if column.endswith(unit):
            return f"{column.removesuffix(unit)}_p{pct:02d}{unit}"
    raise ValueError(f"no unit in {column!r}")
