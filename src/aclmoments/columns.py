"""Columns of the stage tables as arrays."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd


def column_stack(table: pd.DataFrame, names: Sequence[str]) -> np.ndarray:
    """The columns ``names`` of ``table`` as one float array (N, len(names)).

    Column by column: ``table[list].to_numpy()`` builds an intermediate DataFrame, several
    times slower on the wide stage tables, and this sits on the per-draw path.
    """
    return np.column_stack([table[name].to_numpy(float) for name in names])
