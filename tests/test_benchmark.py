"""The arithmetic of the workflow benchmark."""

import numpy as np
import pytest

from aclmoments.benchmark import fastest, linear_fit


def test_linear_fit_of_an_exact_line():
    n = np.array([10, 50, 200])
    fit = linear_fit(n, 3.0 + 5.0 * n)
    assert fit["slope"] == pytest.approx(5.0) and fit["intercept"] == pytest.approx(3.0)
    assert fit["r2"] == pytest.approx(1.0)
    # Per-case cost falls as the fixed cost spreads: 5.3 at N = 10, 5.015 at N = 200.
    mean = np.mean([5.3, 5.06, 5.015])
    assert fit["spread"] == pytest.approx(5.3 / mean - 1.0)


def test_fastest_keeps_the_best_round_of_each():
    calls = []
    best = fastest({"a": lambda: calls.append("a"), "b": lambda: calls.append("b")}, repeats=3)
    assert calls == ["a", "b"] * 3
    assert set(best) == {"a", "b"} and all(0.0 <= t < 1.0 for t in best.values())
