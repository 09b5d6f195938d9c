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
    # Buffers reused by every step.
    absolute = np.empty((rows, joints))
    step_x = np.empty((rows, joints))
    step_y = np.empty((rows, joints))
    base_x, base_y = base[:, 0], base[:, 1]
    goal_x, goal_y = goals[:, 0], goals[:, 1]

    def positions() -> tuple[np.ndarray, np.ndarray]:
        np.cumsum(angles, axis=1, out=absolute)
        np.add(absolute, base_angle[:, None], out=absolute)
        np.cos(absolute, out=step_x)
        np.sin(absolute, out=step_y)
        np.multiply(step_x, lengths, out=step_x)
        np.multiply(step_y, lengths, out=step_y)
        xs = np.cumsum(step_x, axis=1)
        ys = np.cumsum(step_y, axis=1)
        xs += base_x[:, None]
        ys += base_y[:, None]
        return xs, ys

    xs, ys = positions()
    for _ in range(iterations):
        error = np.hypot(xs[:, -1] - goal_x, ys[:, -1] - goal_y)
        # A chain stops turning once it is on its goal, so each chain's answer does not
        # depend on which other chains share the batch.
        active = error > tolerance
        if not active.any():
            break
        for j in range(joints - 1, -1, -1):
            if j == 0:
                pivot_x, pivot_y = base_x, base_y
            else:
                pivot_x, pivot_y = xs[:, j - 1], ys[:, j - 1]
            to_effector_x = xs[:, -1] - pivot_x
            to_effector_y = ys[:, -1] - pivot_y
            to_goal_x = goal_x - pivot_x
            to_goal_y = goal_y - pivot_y
            turn = np.arctan2(
                to_effector_x * to_goal_y - to_effector_y * to_goal_x,
                to_effector_x * to_goal_x + to_effector_y * to_goal_y,
            )
            factor = stiffness * (1.0 if weights is None else weights[j])
            step = np.where(active, np.clip(factor * turn, -max_turn, max_turn), 0.0)
            column = angles[:, j] + step
            np.clip(column, lower[:, j], upper[:, j], out=column)
            angles[:, j] = np.where(active, column, angles[:, j])
            xs, ys = positions()
    error = np.hypot(xs[:, -1] - goal_x, ys[:, -1] - goal_y)
    return angles, error
