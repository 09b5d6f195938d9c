"""A tablet unplugged or plugged in is said on screen, briefly, without stopping the visit.

Notices travel as data (:class:`drivers.notice.Notice`: a code and values) and
are translated by the app from ``config/locale``; nothing parses sentences.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

import pygame
import pytest

from drivers import hotplug
from drivers.notice import CONNECTED, UNPLUGGED, Notice
from kiosk.app.inputs import InputPlan, WatchedInput
from kiosk.app.texts import load_texts
from kiosk.config import KioskConfig
from kiosk.gallery import Gallery
from tests.app.conftest import SIZE, make_app

LOCALE = Path(__file__).resolve().parents[2] / "config" / "locale"


def test_a_notice_is_a_code_and_values() -> None:
    notice = Notice.of(CONNECTED, name="Wacom Intuos S")
    assert notice == hotplug.connected_notice("Wacom Intuos S")
    assert notice.code == "connected" and notice.arguments == {"name": "Wacom Intuos S"}
    assert notice.english == "Tablet connected: Wacom Intuos S"
    assert Notice(UNPLUGGED) == hotplug.NOTICE_UNPLUGGED and hash(notice) == hash(
        Notice.of(CONNECTED, name="Wacom Intuos S")
    )
    assert Notice.of("battery", level=5).english == "battery: level=5"


@pytest.mark.parametrize("language", ["en", "de", "fr"])
def test_every_language_translates_the_drivers_notices(language: str) -> None:
    table = tomllib.loads((LOCALE / f"{language}.toml").read_text(encoding="utf-8"))
    assert {UNPLUGGED, CONNECTED} <= set(table["notice"])
    texts = load_texts(language)
    shown = texts.notice(hotplug.connected_notice("Huion H640P"))
    assert "Huion H640P" in shown and "{" not in shown
    assert texts.notice(hotplug.NOTICE_UNPLUGGED) == table["notice"][UNPLUGGED]
    # A code without a text yet is shown as its English sentence, never as a raw key.
    assert texts.notice(Notice.of("battery", level=5)) == "battery: level=5"


def test_the_watcher_queues_the_notice_itself() -> None:
    plan = InputPlan(description="test")
    watched = WatchedInput(
        lambda *a, **k: None,
        list,
        lambda: None,
        KioskConfig(),  # type: ignore[arg-type,return-value]
    )
    watched.notices = plan.notices
    watched._notice(hotplug.NOTICE_UNPLUGGED)
    watched._notice(hotplug.connected_notice("pen"))
    assert plan.drain_notices() == [Notice(UNPLUGGED), Notice.of(CONNECTED, name="pen")]
    assert plan.drain_notices() == []


def test_the_notice_shows_then_goes_and_the_visit_goes_on(gallery: Gallery) -> None:
    app = make_app(gallery)
    surface = pygame.Surface(SIZE)
    app.update(0.0, 1 / 120)
    app.render(surface)
    before = pygame.image.tobytes(surface, "RGB")
    phase = app.phase
    app.show_notice(hotplug.NOTICE_UNPLUGGED)
    assert app.notice is not None and "mouse" in app.notice
    app.render(surface)
    assert pygame.image.tobytes(surface, "RGB") != before
    app.update(1.0, 1 / 120)
    assert app.notice is not None and app.phase is phase
    app.update(5.0, 1 / 120)
    assert app.notice is None


def test_a_german_kiosk_says_it_in_german(gallery: Gallery) -> None:
    from tests.app.conftest import small_config

    app = make_app(gallery, small_config(display={"language": "de"}))
    app.show_notice(hotplug.connected_notice("Wacom One"))
    assert app.notice == load_texts("de").get("notice.connected", name="Wacom One")
    assert app.notice != load_texts("en").get("notice.connected", name="Wacom One")
