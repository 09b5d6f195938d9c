"""A tablet unplugged or plugged in is said on screen, briefly, without stopping the visit."""

from __future__ import annotations

import pygame

from drivers import hotplug
from kiosk.app.inputs import InputPlan, screen_notice
from kiosk.gallery import Gallery
from tests.app.conftest import SIZE, make_app


def test_hotplug_notices_become_screen_text_keys() -> None:
    assert screen_notice(hotplug.NOTICE_UNPLUGGED) == ("notice.unplugged", {})
    connected = hotplug.NOTICE_CONNECTED.format(name="Wacom Intuos S")
    assert screen_notice(connected) == ("notice.connected", {"name": "Wacom Intuos S"})
    assert screen_notice("something else") is None


def test_plan_notices_drain_oldest_first() -> None:
    plan = InputPlan(description="test")
    plan.notices.append(("notice.unplugged", {}))
    plan.notices.append(("notice.connected", {"name": "pen"}))
    assert [key for key, _ in plan.drain_notices()] == ["notice.unplugged", "notice.connected"]
    assert plan.drain_notices() == []


def test_the_notice_shows_then_goes_and_the_visit_goes_on(gallery: Gallery) -> None:
    app = make_app(gallery)
    surface = pygame.Surface(SIZE)
    app.update(0.0, 1 / 120)
    app.render(surface)
    before = pygame.image.tobytes(surface, "RGB")
    phase = app.phase
    app.show_notice("notice.unplugged")
    assert app.notice is not None and "mouse" in app.notice
    app.render(surface)
    assert pygame.image.tobytes(surface, "RGB") != before
    app.update(1.0, 1 / 120)
    assert app.notice is not None and app.phase is phase
    app.update(5.0, 1 / 120)
    assert app.notice is None
