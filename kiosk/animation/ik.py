"""Inverse kinematics by cyclic coordinate descent (after Welman), for many chains at once.

A planar chain hangs from a base point with a base angle; its joints' angles
are relative to the previous link. One CCD sweep starts at the joint nearest
the end effector and goes up the chain: each joint turns toward the line that
would put the effector on the goal, but only by ``stiffness`` of that angle
(the report's 0.6), so the bend spreads up the chain instead of folding the
joints next to the foot; then it is held inside its limits. Sweeps repeat
until every effector is within ``tolerance`` of its goal or ``iterations``
sweeps have run; a chain on its goal stops turning, so its answer does not
depend on the other chains in the batch. Only the position error counts (no orientation goal).

Solves ``M`` independent chains of ``J`` joints in one call: every step is a
numpy operation over the ``M`` rows, so the cost per frame of an animation
is a few microseconds.

Pure: numpy only.
"""

from __future__ import annotations

import numpy as np

__all__ = ["chain_points", "solve_ccd"]


def chain_points(
    base: np.ndarray, base_angle: np.ndarray, angles: np.ndarray, lengths: np.ndarray
) -> np.ndarray:
    """``(M, J + 1, 2) float``: the base, each joint after it and the end effector.

    ``base`` ``(M, 2)``, ``base_angle`` ``(M,)``, ``angles`` ``(M, J)`` relative,
    ``lengths`` ``(M, J)`` or ``(J,)``.
    """
    absolute = np.cumsum(angles, axis=1) + base_angle[:, None]
    points = np.empty((len(angles), angles.shape[1] + 1, 2))
    points[:, 0] = base
    points[:, 1:, 0] = base[:, None, 0] + np.cumsum(lengths * np.cos(absolute), axis=1)
    points[:, 1:, 1] = base[:, None, 1] + np.cumsum(lengths * np.sin(absolute), axis=1)
    return points


def solve_ccd(
    base: np.ndarray,
    base_angle: np.ndarray,
    angles: np.ndarray,
    lengths: np.ndarray,
    goals: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    *,
    stiffness: float = 0.6,
    iterations: int = 40,
    tolerance: float = 0.05,
    max_turn: float = 0.15,
    weights: tuple[float, ...] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Joint angles that bring each chain's end effector to its goal.

    ``base`` ``(M, 2)``, ``base_angle`` ``(M,)``, ``angles`` ``(M, J)`` the
    starting angles (relative, radians), ``lengths`` ``(M, J)`` or ``(J,)``,
    ``goals`` ``(M, 2)``, ``lower`` / ``upper`` ``(M, J)`` or ``(J,)`` the
    joint limits. Returns the new ``(M, J)`` angles and the ``(M,)`` remaining
    distance of each effector from its goal, in pixels.
    """
    angles = np.array(angles, dtype=np.float64, copy=True)
    rows, joints = angles.shape
    lengths = np.broadcast_to(np.asarray(lengths, dtype=np.float64), (rows, joints))
    lower = np.broadcast_to(np.asarray(lower, dtype=np.float64), (rows, joints))
    upper = np.broadcast_to(np.asarray(upper, dtype=np.float64), (rows, joints))
    base_angle = np.asarray(base_angle, dtype=np.float64)
    base = np.asarray(base, dtype=np.float64)
    goals = np.asarray(goals, dtype=np.float64)
    factors = [stiffness * (1.0 if weights is None else weights[j]) for j in range(joints)]

    def positions(
        chain: np.ndarray, turned: np.ndarray, reach: np.ndarray, start: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """``(m, J)`` x and y of each joint after the base (the last is the effector)."""
        absolute = np.cumsum(chain, axis=1)
        absolute += turned[:, None]
        xs = np.cumsum(np.cos(absolute) * reach, axis=1)
        ys = np.cumsum(np.sin(absolute) * reach, axis=1)
        xs += start[:, 0, None]
        ys += start[:, 1, None]
        return xs, ys

    # Only the chains still off their goal are worked on: a chain on its goal stops turning,
    # so its answer does not depend on which other chains share the batch, and the batch
    # shrinks as chains arrive (with a good start most are there before the first sweep).
    live = np.arange(rows)
    chain, reach, turned, start = angles, lengths, base_angle, base
    low, high, goal = lower, upper, goals
    xs, ys = positions(chain, turned, reach, start)
    for _ in range(iterations):
        away = np.hypot(xs[:, -1] - goal[:, 0], ys[:, -1] - goal[:, 1]) > tolerance
        if not away.any():
            break
        if not away.all():
            live = live[away]
            chain, xs, ys = chain[away], xs[away], ys[away]
            reach, turned, start = reach[away], turned[away], start[away]
            low, high, goal = low[away], high[away], goal[away]
        for j in range(joints - 1, -1, -1):
            if j == 0:
                pivot_x, pivot_y = start[:, 0], start[:, 1]
            else:
                pivot_x, pivot_y = xs[:, j - 1], ys[:, j - 1]
            to_effector_x = xs[:, -1] - pivot_x
            to_effector_y = ys[:, -1] - pivot_y
            to_goal_x = goal[:, 0] - pivot_x
            to_goal_y = goal[:, 1] - pivot_y
            turn = np.arctan2(
                to_effector_x * to_goal_y - to_effector_y * to_goal_x,
                to_effector_x * to_goal_x + to_effector_y * to_goal_y,
            )
            column = chain[:, j] + np.clip(factors[j] * turn, -max_turn, max_turn)
            chain[:, j] = np.clip(column, low[:, j], high[:, j])
            xs, ys = positions(chain, turned, reach, start)
        if chain is not angles:
            angles[live] = chain
    xs, ys = positions(angles, base_angle, lengths, base)
    error = np.hypot(xs[:, -1] - goals[:, 0], ys[:, -1] - goals[:, 1])
    return angles, error
