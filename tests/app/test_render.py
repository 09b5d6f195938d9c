"""render_frame draws the drawing on its pose: far legs behind in their shade, skeleton on top."""

from __future__ import annotations

import numpy as np
import pygame
import pytest

from kiosk.animation import animate
from kiosk.animation.model import Pose
from kiosk.animation.skinning import bind
from kiosk.app.render import BONE, INK, far_colour, fit_view, render_frame
from kiosk.doodle.model import Segment
from kiosk.sketch.model import JOINT_NAMES, LEG_NAMES
from tests.characters import make_cat

PAPER = (250, 248, 240)


def _pixels(surface: pygame.Surface, colour: tuple[int, int, int]) -> np.ndarray:
    """``(K, 2)`` x, y of the pixels exactly ``colour``."""
    rgb = pygame.surfarray.array3d(surface)
    xs, ys = np.nonzero(np.all(rgb == colour, axis=2))
    return np.c_[xs, ys]


def _frame(cat, skin, pose, **options) -> pygame.Surface:  # type: ignore[no-untyped-def]
    surface = pygame.Surface((1200, 900))
    surface.fill(PAPER)
    render_frame(surface, cat, skin, pose, **options)
    return surface


@pytest.mark.parametrize("fast", [True, False])
def test_rest_pose_draws_the_strokes_where_they_were_drawn(fast: bool) -> None:
    cat = make_cat()
    skin = bind(cat)
    pose = Pose(0.0, 0, cat.joints, cat.ends, dict.fromkeys(LEG_NAMES, True), direction=1.0)
    ink = _pixels(_frame(cat, skin, pose, ground_line=False, fast=fast), INK)
    drawn = np.vstack([s.points for s in cat.strokes])
    assert len(ink) > 500
    # Every inked pixel is near a drawn point, and the ink spans the drawing.
    distance = np.linalg.norm(ink[::3, None, :] - drawn[None, :, :], axis=2).min(axis=1)
    assert distance.max() < 10.0  # half the widest gap between drawn points, plus the pen
    assert ink[:, 0].min() < 360 and ink[:, 0].max() > 940


def test_far_legs_in_their_shade_and_the_skeleton_on_top() -> None:
    cat = make_cat()
    skin = bind(cat)
    animation = animate(cat, [Segment("walk", 0.0, 2.0, 650.0, 1000.0)])
    # The frame where the far fore foot is furthest from the near one (the far legs show).
    pose = max(
        animation.frames,
        key=lambda p: abs(
            p.joints[JOINT_NAMES.index("fore_far_toe"), 0]
            - p.joints[JOINT_NAMES.index("fore_near_toe"), 0]
        ),
    )
    plain = _frame(cat, skin, pose)
    far = _pixels(plain, far_colour(INK))
    assert len(far) > 50
    # Legs only: below the torso axis (but for a stray blended pixel that hits the shade).
    assert np.percentile(far[:, 1], 0.5) > 540
    assert len(_pixels(plain, BONE)) == 0
    overlay = _frame(cat, skin, pose, show_skeleton=True)
    assert len(_pixels(overlay, BONE)) > 200


def test_the_drawing_moves_with_the_walk_and_fits_the_view() -> None:
    cat = make_cat()
    skin = bind(cat)
    animation = animate(cat, [Segment("walk", 0.0, 2.0, 650.0, 1250.0)], fps=10.0)
    scale, offset = fit_view(cat, skin, animation, (640, 360))
    assert 0.1 < scale < 1.0
    centres = []
    for pose in animation.frames:
        surface = pygame.Surface((640, 360))
        surface.fill(PAPER)
        render_frame(surface, cat, skin, pose, scale=scale, offset=offset, ground_line=False)
        ink = _pixels(surface, INK)
        assert ink[:, 0].min() >= 0 and ink[:, 0].max() < 640
        centres.append(ink.mean(axis=0))
    xs = np.array(centres)[:, 0]
    assert xs[-1] - xs[0] > 0.8 * (1250 - 650) * scale
    assert np.all(np.diff(xs) > -3.0)


def test_body_fill_hides_the_far_legs_behind_the_torso() -> None:
    cat = make_cat()
    skin = bind(cat)
    animation = animate(cat, [Segment("walk", 0.0, 2.0, 650.0, 1000.0)])
    pose = animation.frames[len(animation.frames) // 2]
    far = far_colour(INK)
    open_body = _pixels(_frame(cat, skin, pose), far)
    filled = _pixels(_frame(cat, skin, pose, body_fill=PAPER), far)
    assert 0 < len(filled) < len(open_body)


def test_far_colour() -> None:
    assert sum(far_colour((200, 200, 200))) < 600
    assert sum(far_colour((20, 20, 20))) > 60


def _walk_animation(distance: float):  # type: ignore[no-untyped-def]
    from kiosk.animation import animate
    from kiosk.doodle.model import Segment

    cat = make_cat()
    segment = Segment("walk", 0.0, 3.0, 650.0, 650.0 + distance)
    return cat, animate(cat, [segment], fps=20.0)


def test_an_animation_that_stays_on_stage_is_shown_where_it_was_drawn() -> None:
    from kiosk.animation.skinning import bind
    from kiosk.app.render import stage_view

    cat, animation = _walk_animation(200.0)
    assert stage_view(cat, bind(cat), animation, (0, 100, 1920, 830)) == (1.0, (0.0, 0.0))


def test_an_animation_that_runs_off_stage_is_brought_back_with_the_ground_in_place() -> None:
    import numpy as np

    from kiosk.animation.skinning import bind
    from kiosk.app.render import stage_view

    cat, animation = _walk_animation(1500.0)
    skin = bind(cat)
    scale, (dx, dy) = stage_view(cat, skin, animation, (0, 100, 1920, 830))
    assert scale < 1.0
    assert cat.ground_y * scale + dy == pytest.approx(cat.ground_y)
    for pose in animation.frames:
        xs = np.vstack(skin.deform(pose))[:, 0] * scale + dx
        assert xs.min() >= 0.0 and xs.max() <= 1920.0
