"""CCD inverse kinematics against scipy.optimize.least_squares on the same reach targets.

The targets are the toe-joint goals of every leg in every frame of a walk,
a trot, a gallop and a jump of the test cat (so: the reaches the animator
really asks for), each with its shoulder or hip where the body put it. Both
solvers start from the drawn (rest) leg, hold the same joint limits and stop
at the same tolerance. CCD runs as the animator runs it, all chains in one
numpy batch; least_squares (trust-region reflective, bounds = the limits)
solves one chain per call, as it must. Also shown: CCD on one chain at a
time, and the animator's seeded CCD (law-of-cosines start).

Targets: at least 20x faster than least_squares, end-effector error at most
0.5 px. Run: ``.venv/bin/python benchmarks/animation_ik.py``.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from kiosk.animation.animate import _solve_legs
from kiosk.animation.ik import chain_points, solve_ccd
from kiosk.animation.plan import CONTROLLERS, posed_angles
from kiosk.animation.skeleton import LEG_CHAINS, NODE_INDEX, Skeleton
from kiosk.doodle.model import Segment
from kiosk.sketch.model import LEG_NAMES
from tests.characters import make_cat

SEGMENTS = [
    Segment("walk", 0.0, 2.0, 0.0, 600.0),
    Segment("trot", 0.0, 1.2, 0.0, 550.0),
    Segment("gallop", 0.0, 1.0, 0.0, 1000.0),
    Segment("jump", 0.0, 1.0, 0.0, 400.0, apex_height=200.0, apex_x=200.0),
]


def targets(skeleton: Skeleton):  # type: ignore[no-untyped-def]
    """Per leg: bases (M, 2), base angles (M,), goals (M, 2) from real plans; and the plans."""
    from kiosk.animation.animate import _context

    out = {leg: ([], [], []) for leg in LEG_NAMES}
    plans = []
    for segment in SEGMENTS:
        times = np.arange(0.0, segment.duration, 1 / 60)
        context = _context(skeleton, segment, 0, times, segment.duration, 1.0, 1.0, True)
        plan = CONTROLLERS[segment.type](context)
        angles, roots = posed_angles(skeleton, plan)
        nodes = skeleton.forward(roots, angles)
        absolute = skeleton.absolute_angles(angles)
        for k, leg in enumerate(LEG_NAMES):
            base = NODE_INDEX[LEG_CHAINS[leg][0]]
            out[leg][0].append(nodes[:, base])
            out[leg][1].append(absolute[:, base])
            out[leg][2].append(plan.goals[:, k])
        plans.append((plan, angles, nodes, absolute))
    return {leg: tuple(np.concatenate(v) for v in value) for leg, value in out.items()}, plans


def main() -> None:
    skeleton = Skeleton.from_character(make_cat())
    reach, plans = targets(skeleton)
    total = sum(len(v[2]) for v in reach.values())
    print(f"{total} reach targets (4 legs x {total // 4} frames of walk, trot, gallop, jump)")
    tolerance = 0.05
    rows = {}
    for leg, (bases, base_angles, goals) in reach.items():
        chain = [NODE_INDEX[n] for n in LEG_CHAINS[leg][1]]
        # Only goals a leg can reach at all (a flying foot's goal may lie beyond it).
        inside = np.hypot(*(goals - bases).T) <= skeleton.lengths[chain].sum() - 1.0
        rows[leg] = (
            bases[inside],
            base_angles[inside],
            goals[inside],
            skeleton.rest_angles[chain],
            skeleton.lengths[chain],
            skeleton.lower[chain],
            skeleton.upper[chain],
        )
    reachable = sum(len(r[2]) for r in rows.values())
    print(f"{reachable} of them within the leg's reach")

    # CCD, batched per leg, from the drawn leg.
    start = time.perf_counter()
    ccd_errors = []
    for bases, base_angles, goals, rest, lengths, lower, upper in rows.values():
        _, error = solve_ccd(
            bases,
            base_angles,
            np.tile(rest, (len(goals), 1)),
            lengths,
            goals,
            lower,
            upper,
            iterations=200,
            tolerance=tolerance,
        )
        ccd_errors.append(error)
    ccd_time = time.perf_counter() - start
    ccd_error = np.concatenate(ccd_errors)

    # CCD one chain per call (the same code, M = 1).
    start = time.perf_counter()
    single = 0
    for bases, base_angles, goals, rest, lengths, lower, upper in rows.values():
        for i in range(0, len(goals), 10):
            solve_ccd(
                bases[i : i + 1],
                base_angles[i : i + 1],
                rest[None],
                lengths,
                goals[i : i + 1],
                lower,
                upper,
                iterations=200,
                tolerance=tolerance,
            )
            single += 1
    ccd_single = (time.perf_counter() - start) / single

    # least_squares, one chain per call, on every 10th target (it is slow).
    start = time.perf_counter()
    ls_errors = []
    solved = 0
    for bases, base_angles, goals, rest, lengths, lower, upper in rows.values():
        for i in range(0, len(goals), 10):
            base, angle, goal = bases[i : i + 1], base_angles[i : i + 1], goals[i]

            def residual(a: np.ndarray) -> np.ndarray:
                tip = chain_points(base, angle, a[None], lengths)[0, -1]  # noqa: B023
                return tip - goal  # noqa: B023

            fit = least_squares(
                residual, np.clip(rest, lower + 1e-9, upper - 1e-9), bounds=(lower, upper)
            )
            ls_errors.append(float(np.hypot(*fit.fun)))
            solved += 1
    ls_time = (time.perf_counter() - start) / solved
    ls_error = np.array(ls_errors)

    # The animator's seeded CCD over the same plans.
    start = time.perf_counter()
    seeded = []
    for plan, angles, nodes, absolute in plans:
        seeded.append(_solve_legs(skeleton, plan, angles.copy(), nodes, absolute).ravel())
    seeded_time = time.perf_counter() - start
    seeded_error = np.concatenate(seeded)

    per_ccd = ccd_time / reachable
    print(
        f"CCD batched from rest: {per_ccd * 1e6:8.1f} us per target; error "
        f"median {np.median(ccd_error):.3f} px, 99% {np.percentile(ccd_error, 99):.3f} px, "
        f"max {ccd_error.max():.3f} px, {100 * np.mean(ccd_error <= 0.5):.1f}% <= 0.5 px"
    )
    # The same targets least_squares was given (every 10th of each leg).
    picked = np.concatenate([e[::10] for e in ccd_errors])
    both = ls_error <= 0.5
    print(
        f"  on the {both.sum()} targets least_squares reaches within 0.5 px: CCD max error "
        f"{picked[both].max():.3f} px, {100 * np.mean(picked[both] <= 0.5):.1f}% <= 0.5 px"
    )
    print(f"CCD one chain a call:  {ccd_single * 1e6:8.1f} us per target")
    print(
        f"least_squares (trf):   {ls_time * 1e6:8.1f} us per target; error "
        f"median {np.median(ls_error):.3f} px, max {ls_error.max():.3f} px ({solved} targets)"
    )
    print(
        f"animator's seeded CCD: {seeded_time / total * 1e6:8.1f} us per target (all "
        f"{total}, the unreachable too); {100 * np.mean(seeded_error <= 0.5):.1f}% <= 0.5 px"
    )
    print(
        f"speed-up over least_squares: batched CCD {ls_time / per_ccd:.0f}x, "
        f"one-chain CCD {ls_time / ccd_single:.1f}x, seeded CCD "
        f"{ls_time / (seeded_time / total):.0f}x (target >= 20x)"
    )


if __name__ == "__main__":
    main()
