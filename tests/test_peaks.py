"""kiosk.peaks gives what scipy.signal.find_peaks gives, without importing scipy.signal."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.signal
from hypothesis import given, settings
from hypothesis import strategies as st

from kiosk.peaks import find_peaks, local_maxima


@settings(max_examples=300, deadline=None, derandomize=True)
@given(
    values=st.lists(st.integers(-5, 5), min_size=0, max_size=60),
    scale=st.sampled_from([1.0, 0.37, 25.0]),
    prominence=st.sampled_from([0.0, 0.5, 1.0, 2.5, 7.0]),
)
def test_same_peaks_and_prominences_as_scipy(
    values: list[int], scale: float, prominence: float
) -> None:
    # Small integers make plateaus and equal neighbours common.
    x = np.array(values, dtype=np.float64) * scale
    ours, mine = find_peaks(x, prominence=prominence * scale)
    theirs, props = scipy.signal.find_peaks(x, prominence=prominence * scale)
    assert ours.tolist() == theirs.tolist()
    np.testing.assert_allclose(mine["prominences"], props["prominences"])


def test_a_smooth_signal() -> None:
    t = np.linspace(0, 6 * np.pi, 2000)
    x = np.sin(t) + 0.3 * np.sin(7 * t)
    for prominence in (0.1, 0.5, 1.5):
        ours, _ = find_peaks(x, prominence=prominence)
        theirs, _ = scipy.signal.find_peaks(x, prominence=prominence)
        assert ours.tolist() == theirs.tolist()


@pytest.mark.parametrize(
    ("x", "expected"),
    [
        ([], []),
        ([1.0], []),
        ([0, 1, 0], [1]),
        ([0, 2, 2, 2, 0], [2]),
        ([0, 2, 2, 0], [1]),
        ([3, 1, 3], []),
    ],
)
def test_local_maxima(x: list[float], expected: list[int]) -> None:
    assert local_maxima(np.array(x, dtype=float)).tolist() == expected
