"""CCD inverse kinematics reaches reachable goals, holds joint limits, spreads the bend."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from kiosk.animation.ik import chain_points, solve_ccd

LENGTHS = np.array([100.0, 90.0, 45.0])


@settings(max_examples=80, deadline=None)
@given(st.floats(0.35, 0.9), st.floats(-1.2, 1.2))
def test_reaches_a_goal_inside_the_reach(fraction: float, direction: float) -> None:
    distance = fraction * LENGTHS.sum()
    goal = np.array([[distance * np.sin(direction), distance * np.cos(direction)]])
    start = np.array([[0.2, -0.3, 0.2]])
    lower, upper = np.full(3, -2.8), np.full(3, 2.8)
    angles, error = solve_ccd(
        np.zeros((1, 2)), np.array([0.0]), start, LENGTHS, goal, lower, upper, iterations=200
    )
    points = chain_points(np.zeros((1, 2)), np.array([0.0]), angles, LENGTHS)
    assert error[0] <= 0.5
    assert np.allclose(points[0, -1], goal[0], atol=0.5)


@settings(max_examples=60, deadline=None)
@given(st.floats(-300.0, 300.0), st.floats(-300.0, 300.0))
def test_never_leaves_the_joint_limits(x: float, y: float) -> None:
    lower = np.array([-0.5, -0.2, -1.0])
    upper = np.array([0.5, 1.5, 0.3])
    angles, _ = solve_ccd(
        np.zeros((1, 2)),
        np.array([1.0]),
        np.zeros((1, 3)),
        LENGTHS,
        np.array([[x, y]]),
        lower,
        upper,
    )
    assert np.all(angles >= lower - 1e-12) and np.all(angles <= upper + 1e-12)


def test_unreachable_goal_stretches_toward_it() -> None:
    goal = np.array([[0.0, 1000.0]])
    _, error = solve_ccd(
        np.zeros((1, 2)),
        np.array([0.0]),
        np.array([[0.3, 0.3, 0.3]]),
        LENGTHS,
        goal,
        np.full(3, -3.0),
        np.full(3, 3.0),
        iterations=200,
    )
    assert abs(error[0] - (1000.0 - LENGTHS.sum())) < 1.0


def test_stiffness_spreads_the_bend_up_the_chain() -> None:
    goal = np.array([[150.0, 120.0]])
    args = (
        np.zeros((1, 2)),
        np.array([np.pi / 2]),
        np.zeros((1, 3)),
        LENGTHS,
        goal,
        np.full(3, -3.0),
        np.full(3, 3.0),
    )
    stiff, _ = solve_ccd(*args, stiffness=0.6, iterations=1, max_turn=3.0)
    loose, _ = solve_ccd(*args, stiffness=1.0, iterations=1, max_turn=3.0)
    # After one sweep the full-strength joint next to the foot has done most of the turning;
    # with stiffness the base joint's share of the total bend is larger.
    share = lambda a: abs(a[0, 0]) / np.abs(a[0]).sum()  # noqa: E731
    assert share(stiff) > share(loose)


def test_many_chains_at_once_match_one_by_one() -> None:
    rng = np.random.default_rng(3)
    goals = rng.uniform([-80.0, 120.0], [80.0, 200.0], (20, 2))
    base = np.zeros((20, 2))
    together, _ = solve_ccd(
        base,
        np.full(20, np.pi / 2),
        np.zeros((20, 3)),
        LENGTHS,
        goals,
        np.full(3, -2.0),
        np.full(3, 2.0),
        iterations=30,
        tolerance=0.0,
    )
    for i in range(0, 20, 5):
        alone, _ = solve_ccd(
            base[i : i + 1],
            np.array([np.pi / 2]),
            np.zeros((1, 3)),
            LENGTHS,
            goals[i : i + 1],
            np.full(3, -2.0),
            np.full(3, 2.0),
            iterations=30,
            tolerance=0.0,
        )
        assert np.allclose(alone, together[i : i + 1])
