"""Compare every Parquet table of two results trees, column by column.

    python tools/compare_outputs.py OLD_RESULTS NEW_RESULTS [TOLERANCE]

For each file of OLD_RESULTS (e.g. a copy of ``results/`` from before a change) the file of the
same path in NEW_RESULTS must have the same columns and rows, and every numeric column must
agree to TOLERANCE (default 1e-9) of that column's largest absolute value in OLD_RESULTS;
other columns must be equal. Prints one line per difference (MISSING, SHAPE with the new and
the gone columns, DIFF with the relative and absolute difference) and a summary line with the
worst relative difference; exits 1 when anything differs. This is how a refactoring shows that
the numbers did not move.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq


def compare(old: Path, new: Path, tolerance: float) -> int:
    worst, where, bad = 0.0, None, 0
    files = sorted(old.rglob("*.parquet"))
    for path in files:
        rel = path.relative_to(old)
        other = new / rel
        if not other.exists():
            print("MISSING", rel)
            bad += 1
            continue
        a, b = pq.read_table(path).to_pandas(), pq.read_table(other).to_pandas()
        if list(a.columns) != list(b.columns) or len(a) != len(b):
            added = sorted(set(b.columns) - set(a.columns))
            gone = sorted(set(a.columns) - set(b.columns))
            print("SHAPE", rel, a.shape, b.shape, "new:", added, "gone:", gone)
            bad += 1
            continue
        for col in a.columns:
            x, y = a[col], b[col]
            if x.dtype.kind in "fiu" and y.dtype.kind in "fiu":
                xv, yv = x.to_numpy(float), y.to_numpy(float)
                if not np.array_equal(np.isnan(xv), np.isnan(yv)):
                    print("DIFF", rel, col, "NaN pattern")
                    bad += 1
                    continue
                finite = np.isfinite(xv) & np.isfinite(yv)
                if not finite.any():
                    continue
                scale = float(np.max(np.abs(xv[finite])))
                diff = float(np.max(np.abs(xv[finite] - yv[finite])))
                rel_diff = diff / scale if scale > 0 else diff
                if rel_diff > worst:
                    worst, where = rel_diff, f"{rel}:{col}"
                if rel_diff > tolerance:
                    print("DIFF", rel, col, f"{rel_diff:.3g}", f"{diff:.3g}")
                    bad += 1
            elif not x.equals(y):
                print("DIFF", rel, col, "non-numeric")
                bad += 1
    print(f"files: {len(files)} differing: {bad} worst relative: {worst:.3g} ({where})")
    return 1 if bad else 0


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    tol = float(sys.argv[3]) if len(sys.argv) == 4 else 1e-9
    sys.exit(compare(Path(sys.argv[1]), Path(sys.argv[2]), tol))
