"""Draw the animal (and decorate it): the ink, the ground line, the counter and checklist."""

from __future__ import annotations

import pygame

from kiosk.app.screens.common import (
    BACKGROUND,
    FAINT,
    GOOD,
    GROUND,
    HINT,
    INK,
    PANEL,
    Painter,
)
from kiosk.app.state import Phase, VisitView
from kiosk.sketch.model import JOINT_NAMES, PART_NAMES


def render(surface: pygame.Surface, view: VisitView, painter: Painter) -> None:
    layout = view.layout
    texts = view.texts
    surface.fill(BACKGROUND)
    decorating = view.phase is Phase.DECORATE
    painter.title_bar(surface, texts.get("decorate.title" if decorating else "draw.title"))
    panel = layout.panel
    canvas = layout.canvas

    # The ground line: the recognised one, or where we suggest standing the animal.
    if view.character is not None:
        ground_y = view.character.ground_y
        pygame.draw.line(surface, GROUND, (0, ground_y), (panel.left, ground_y), painter.px(4))
    else:
        ground_y = layout.guide_ground_y
        painter.dashed_line(surface, GROUND, ground_y, 0, panel.left, painter.px(3))
    painter.line_label(surface, texts.get("draw.ground"), GROUND, ground_y)

    # The checklist panel.
    pygame.draw.rect(surface, PANEL, panel)
    progress = view.progress
    x = panel.left + painter.px(24)
    y = panel.top + painter.px(20)
    counter = texts.get("draw.counter", count=progress.links, total=progress.total)
    rendered = painter.texts.render(
        counter, painter.px(84), GOOD if progress.links >= 12 else INK, True
    )
    surface.blit(rendered, (x, y))
    y += rendered.get_height() + painter.px(10)
    if progress.links >= progress.total:
        y = painter.wrapped(
            surface,
            texts.get("draw.all_there"),
            painter.px(34),
            GOOD,
            pygame.Rect(x, y, panel.width - painter.px(40), 200),
        )
    else:
        surface.blit(painter.texts.render(texts.get("draw.missing"), painter.px(32), INK), (x, y))
        y += painter.px(40)
        missing = set(progress.missing)
        size = painter.px(29)
        for part in PART_NAMES:
            done = part not in missing
            mark = "+" if done else "-"
            color = FAINT if done else INK
            line = painter.texts.render(f"{mark} {texts.part(part)}", size, color)
            surface.blit(line, (x + painter.px(8), y))
            y += size + painter.px(3)
    y += painter.px(14)
    if progress.labels and len(progress.labels) == len(view.strokes):
        last = progress.labels[-1]
        decoration = len(view.strokes) - 1 in progress.annotations
        said = None
        if last:
            said = texts.get("draw.probable", part=texts.part(last))
        elif decoration or len(view.strokes) > progress.total:
            said = texts.get("draw.annotation")
        if said:
            width = panel.width - painter.px(40)
            y = painter.wrapped(surface, said, painter.px(30), INK, pygame.Rect(x, y, width, 200))
    if view.hint:
        # Before twelve strokes a hint is guidance; after, it says what is wrong.
        painter.wrapped(
            surface,
            view.hint,
            painter.px(30),
            HINT if len(view.strokes) >= progress.total else INK,
            pygame.Rect(x, y + painter.px(10), panel.width - painter.px(40), canvas.bottom - y),
        )

    painter.ink_layer(surface, view, view.strokes, "drawing")
    if view.character is not None:
        _skeleton(surface, view, painter)
    painter.live_ink(surface, view)
    painter.bottom_bar(surface)
    painter.buttons(surface, view)


SKELETON = (240, 120, 40)


def _skeleton(surface: pygame.Surface, view: VisitView, painter: Painter) -> None:
    """The recognised skeleton over the drawing, thin: the visitor sees it was understood."""
    assert view.character is not None
    joints = view.character.joints
    index = {name: i for i, name in enumerate(JOINT_NAMES)}
    width = max(1, painter.px(3))
    for parent, child in view.character.bones:
        a, b = joints[index[parent]], joints[index[child]]
        pygame.draw.line(
            surface, SKELETON, (float(a[0]), float(a[1])), (float(b[0]), float(b[1])), width
        )
    radius = max(2, painter.px(6))
    for x, y in joints:
        pygame.draw.circle(surface, SKELETON, (float(x), float(y)), radius)
