"""What shows on top of any screen: the idle countdown, a friendly message, the PIN keypad."""

from __future__ import annotations

import math

import pygame

from kiosk.app.screens.common import BAR, HINT, INK, Painter
from kiosk.app.state import VisitView
from kiosk.app.widgets import draw_button


def _dim(surface: pygame.Surface) -> None:
    shade = pygame.Surface(surface.get_size(), pygame.SRCALPHA)
    shade.fill((0, 0, 0, 120))
    surface.blit(shade, (0, 0))


def _box(surface: pygame.Surface, painter: Painter, width: int, height: int) -> pygame.Rect:
    rect = pygame.Rect(0, 0, width, height)
    rect.center = surface.get_rect().center
    pygame.draw.rect(surface, (255, 255, 255), rect, border_radius=painter.px(24))
    pygame.draw.rect(surface, BAR, rect, painter.px(5), border_radius=painter.px(24))
    return rect


def message(surface: pygame.Surface, painter: Painter, text: str) -> None:
    rect = _box(surface, painter, min(surface.get_width() - 40, painter.px(1100)), painter.px(260))
    inner = rect.inflate(-painter.px(60), -painter.px(60))
    painter.wrapped(surface, text, painter.px(50), INK, inner, center=True)


def countdown(surface: pygame.Surface, view: VisitView, painter: Painter, left: float) -> None:
    """The idle warning: still there? and the seconds ``left`` before the reset."""
    _dim(surface)
    rect = _box(surface, painter, min(surface.get_width() - 40, painter.px(1100)), painter.px(380))
    inner = rect.inflate(-painter.px(60), -painter.px(60))
    y = painter.wrapped(
        surface, view.texts.get("idle.still_there"), painter.px(50), INK, inner, center=True
    )
    seconds = max(0, math.ceil(left))
    text = view.texts.get("idle.countdown", seconds=seconds)
    painter.texts.blit_centered(
        surface, text, painter.px(64), HINT, (rect.centerx, y + painter.px(70)), bold=True
    )


def keypad(surface: pygame.Surface, view: VisitView, painter: Painter) -> None:
    keypad = view.keypad
    assert keypad is not None
    _dim(surface)
    panel = view.layout.keypad_panel
    pygame.draw.rect(surface, (255, 255, 255), panel, border_radius=painter.px(18))
    pygame.draw.rect(surface, BAR, panel, painter.px(4), border_radius=painter.px(18))
    title = keypad.message or view.texts.get("lockdown.title")
    color = HINT if keypad.message else INK
    painter.texts.blit_centered(
        surface, title, painter.px(34), color, (panel.centerx, panel.top + painter.px(34))
    )
    dots = "*" * keypad.entered
    painter.texts.blit_centered(
        surface, dots or " ", painter.px(50), INK, (panel.centerx, panel.top + painter.px(82))
    )
    for button in view.layout.keypad_buttons():
        draw_button(surface, button, view.texts.get(button.text), painter.texts)


def notice(surface: pygame.Surface, painter: Painter, text: str) -> None:
    """A small banner at the foot of the screen that does not stop the visit."""
    font_size = painter.px(30)
    width = min(surface.get_width() - 40, painter.px(900))
    rect = pygame.Rect(0, 0, width, painter.px(70))
    rect.midbottom = (surface.get_width() // 2, surface.get_height() - painter.px(130))
    pygame.draw.rect(surface, BAR, rect, border_radius=painter.px(16))
    painter.wrapped(surface, text, font_size, (255, 255, 255), rect.inflate(-20, -16), center=True)


def render(surface: pygame.Surface, view: VisitView, painter: Painter) -> None:
    if view.notice is not None:
        notice(surface, painter, view.notice)
    if view.countdown is not None:
        countdown(surface, view, painter, view.countdown)
    if view.message is not None:
        message(surface, painter, view.message)
    if view.keypad is not None:
        keypad(surface, view, painter)
