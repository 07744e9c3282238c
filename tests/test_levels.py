"""Levels chosen by accuracy: tolerance (distance to the limit curve, with few points) and max_segment
(longest edge)."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import circlecut
from circlecut.accuracy import choose_level, level_distance, longest_edge
from support import SCHEMES

QUAD = np.array([[0.0, 0.0], [4.0, 0.0], [5.0, 3.0], [1.0, 4.0]])


def hausdorff(a, b, closed):
    """Brute force, over every point and every segment both ways."""

    def one_way(points, other):
        ring = np.vstack([other, other[:1]]) if closed else other
        p, q = ring[:-1], ring[1:]
        d = q - p
        dd = np.einsum("ij,ij->i", d, d)
        along = np.einsum("mij,ij->mi", points[:, None, :] - p[None], d)
        t = np.clip(np.divide(along, dd, out=np.zeros_like(along), where=dd > 0), 0, 1)
        foot = p[None] + t[..., None] * d[None]
        return np.hypot(*(points[:, None, :] - foot).transpose(2, 0, 1)).min(axis=1).max()

    return max(one_way(a, b), one_way(b, a))


@pytest.mark.parametrize("name", SCHEMES)
@pytest.mark.parametrize("closed", [True, False])
@settings(max_examples=10, deadline=None)
@given(cells=st.lists(st.tuples(st.floats(-10, 10), st.floats(-10, 10)), min_size=3, max_size=7))
def test_the_cheap_distance_is_never_below_the_true_one(name, closed, cells):
    p = np.array(cells)
    chosen = circlecut.scheme(name)
    offset = 1 if (not closed and chosen.vertex_slots == 0) else 0
    for _ in range(2):
        q = chosen.step(p, closed)
        # The brute force rounds too: 1e-15 of the data's size is its own noise, not a distance.
        slack = 1e-15 * (np.abs(p).max() + 1)
        assert level_distance(p, q, chosen.arity, closed, offset) >= hausdorff(p, q, closed) * (1 - 1e-12) - slack
        p = q


@pytest.mark.parametrize("name", ["lian4", "chaikin", "quintic", "dlg4", "lian3b", "sabin_dodgson"])
@pytest.mark.parametrize("closed", [True, False])
def test_tolerance_gives_few_points_within_it_of_the_limit_curve(name, closed):
    """The contract of tolerance=T: within T of the scheme's limit curve (here: of a level 3 finer than
    the one reached, and of a far finer one), with at most twice the points shapely's simplify(T)
    keeps of that finer level."""
    shapely = pytest.importorskip("shapely")
    chosen = circlecut.scheme(name)
    for tolerance in (0.5, 0.05, 0.005):
        curve = circlecut.subdivide(QUAD, name, tolerance=tolerance, closed=closed)
        level, _ = choose_level(chosen, QUAD, closed, circlecut.Options(tolerance=tolerance))
        finer = circlecut.subdivide(QUAD, name, level + 3, closed)
        limit = circlecut.subdivide(QUAD, name, level + 6, closed)
        assert hausdorff(curve, finer, closed) <= tolerance
        assert hausdorff(curve, limit, closed) <= tolerance
        line = (shapely.LinearRing if closed else shapely.LineString)(finer)
        simplified = len(shapely.get_coordinates(shapely.simplify(line, tolerance, preserve_topology=False)))
        assert len(curve) <= 2 * simplified, (len(curve), simplified)
        # The level reached is the fewest whose bound on the distance to the limit is half the tolerance.
        if level > 0:
            coarser = circlecut.subdivide(QUAD, name, level - 1, closed)
            assert hausdorff(coarser, limit, closed) > tolerance / 8


def test_max_segment_levels_until_no_edge_is_longer():
    for s in (2.0, 0.3, 0.05):
        curve = circlecut.subdivide(QUAD, "lian4", max_segment=s)
        assert longest_edge(curve, True) <= s
        levels = int(np.log2(len(curve) / 4))
        if levels:
            assert longest_edge(circlecut.subdivide(QUAD, "lian4", levels - 1), True) > s
    both = circlecut.subdivide(QUAD, "chaikin", tolerance=0.5, max_segment=0.05)
    assert longest_edge(both, True) <= 0.05


@pytest.mark.parametrize(
    "kwargs,message",
    [
        ({"levels": 3, "tolerance": 0.1}, "give levels, or tolerance/max_segment to choose them, not both"),
        ({"tolerance": 0}, "tolerance must be a finite number > 0"),
        ({"max_segment": -1}, "max_segment must be a finite number > 0"),
        ({"tolerance": float("nan")}, "tolerance must be a finite number > 0"),
        (
            {"tolerance": 1e-12, "max_points": 1000},
            "tolerance is not reached within the point budget: level 8 would have 1024",
        ),
        ({"max_segment": 1e-9}, "max_segment is not reached within the point budget"),
    ],
)
def test_bad_accuracy_requests(kwargs, message):
    with pytest.raises(circlecut.InputError, match=message):
        circlecut.subdivide(QUAD, "lian4", **kwargs)


def test_cli_tolerance_and_max_segment():
    exe = Path(sys.executable).with_name("circlecut")
    for flag, value in (("--tolerance", "0.05"), ("--max-segment", "0.3")):
        result = subprocess.run(
            [str(exe), "smooth", "-", flag, value], input=json.dumps(QUAD.tolist()), capture_output=True, text=True
        )
        assert result.returncode == 0, result.stderr
        kwargs = {"tolerance": 0.05} if flag == "--tolerance" else {"max_segment": 0.3}
        assert json.loads(result.stdout) == circlecut.subdivide(QUAD, "lian4", **kwargs).tolist()
    both = subprocess.run(
        [str(exe), "smooth", "-", "--levels", "2", "--tolerance", "0.1"],
        input="[[0,0],[1,0],[0,1]]",
        capture_output=True,
        text=True,
    )
    assert both.returncode == 2 and "not both" in both.stderr


def test_a_numpy_rule_by_tolerance_takes_the_level_and_points_the_core_takes_for_the_same_rule():
    """A user's numpy rule is planned in Python (``accuracy.smooth_in_python``) as the core plans its
    own schemes: Chaikin's rule written in numpy reaches the same level with the same points."""

    def chaikin(prev, p, q, following):
        return np.stack([0.75 * p + 0.25 * q, 0.25 * p + 0.75 * q], axis=1)

    mine = circlecut.NonlinearScheme("numpy_chaikin", 2, chaikin, vertex_slots=0)
    for tolerance in (0.5, 0.05, 0.005):
        ours = mine.subdivide(QUAD, tolerance=tolerance)
        theirs = circlecut.subdivide(QUAD, "chaikin", tolerance=tolerance)
        options = circlecut.Options(tolerance=tolerance)
        assert (
            choose_level(mine, QUAD, True, options)[0]
            == choose_level(circlecut.scheme("chaikin"), QUAD, True, options)[0]
        )
        assert ours.shape == theirs.shape and np.allclose(ours, theirs, atol=1e-12)
    with pytest.raises(circlecut.errors.GoalOverBudgetError, match="tolerance is not reached within the point budget"):
        mine.subdivide(QUAD, tolerance=1e-12, max_points=1000)
    with pytest.raises(circlecut.errors.TooFineError, match="tolerance 1e-300 is finer than float64 can show"):
        mine.subdivide(QUAD, tolerance=1e-300)
