"""Many curves in one array (circlecut.ragged)."""

import numpy as np
import pytest

from circlecut.ragged import Ragged


def _curves(lengths, seed=0):
    rng = np.random.default_rng(seed)
    return [rng.normal(size=(n, 2)) for n in lengths]


def test_a_ragged_holds_its_curves_as_views_in_order():
    curves = _curves([3, 0, 5, 1])
    ragged = Ragged.of(curves)
    assert len(ragged) == 4 and ragged.offsets.tolist() == [0, 3, 3, 8, 9]
    assert ragged.lengths.tolist() == [3, 0, 5, 1]
    for got, want in zip(ragged, curves):
        np.testing.assert_array_equal(got, want)
        assert not len(got) or np.shares_memory(got, ragged.coords)
    np.testing.assert_array_equal(ragged[-1], curves[-1])
    with pytest.raises(IndexError):
        ragged[4]


def test_a_slice_is_a_ragged_view_and_of_a_ragged_is_itself():
    ragged = Ragged.of(_curves([2, 4, 3]))
    tail = ragged[1:]
    assert tail.offsets.tolist() == [0, 4, 7] and np.shares_memory(tail.coords, ragged.coords)
    assert len(ragged[3:]) == 0 and ragged[2:1].offsets.tolist() == [0]
    assert Ragged.of(ragged) is ragged
    with pytest.raises(ValueError, match="steps of 1"):
        ragged[::2]


def test_empty_curves_of_any_shape_and_no_curves_at_all():
    assert len(Ragged.of([])) == 0 and Ragged.of([]).coords.shape == (0, 2)
    ragged = Ragged.of([np.zeros(0), np.ones((2, 2)), [[3.0, 4.0]]])
    assert ragged.offsets.tolist() == [0, 0, 2, 3] and ragged[2].tolist() == [[3.0, 4.0]]
    with pytest.raises(ValueError, match="2 coordinates"):
        Ragged(np.zeros((4, 3)), np.array([0, 4]))
