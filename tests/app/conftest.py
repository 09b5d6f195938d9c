"""Fixtures for the kiosk tests: a config, a gallery in a temporary folder, a visitor."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import msgspec
import pygame
import pytest

from kiosk.app.visit import KioskApp
from kiosk.config import KioskConfig
from kiosk.gallery import Gallery
from tests.app.visitor import CatPipeline, Visitor

SIZE = (1280, 720)
#: The hand-built cat, scaled to stand on a 720-line screen (ground line at y = 530).
CAT_SCALE = 0.6
CAT_OFFSET = (60.0, 50.0)


#: Idle timeouts short enough that walking away takes few ticks in a test.
TEST_IDLE = {"warning_after": 4.0, "countdown": 3.0, "play_warning_after": 3.0}


def small_config(**sections: dict[str, object]) -> KioskConfig:
    config = KioskConfig()
    config = msgspec.structs.replace(config, idle=msgspec.structs.replace(config.idle, **TEST_IDLE))
    changes = {}
    for name, values in sections.items():
        changes[name] = msgspec.structs.replace(getattr(config, name), **values)
    return msgspec.structs.replace(config, **changes)


@pytest.fixture(autouse=True)
def private_data_home(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A KioskApp built without a gallery opens the configured one: keep it in tmp_path."""
    monkeypatch.delenv("STATE_DIRECTORY", raising=False)
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "data-home"))


@pytest.fixture
def gallery(tmp_path: Path) -> Iterator[Gallery]:
    g = Gallery(tmp_path / "gallery", keep_last=5)
    yield g
    g.close()


@pytest.fixture
def surface() -> pygame.Surface:
    return pygame.Surface(SIZE)


def make_app(
    gallery: Gallery | None, config: KioskConfig | None = None, **kwargs: object
) -> KioskApp:
    pipeline = kwargs.pop("pipeline", None) or CatPipeline(CAT_SCALE, CAT_OFFSET)
    return KioskApp(
        config or small_config(),
        SIZE,
        now=0.0,
        gallery=gallery,
        pipeline=pipeline,
        **kwargs,  # type: ignore[arg-type]
    )


@pytest.fixture
def visitor(gallery: Gallery, surface: pygame.Surface) -> Visitor:
    return Visitor(make_app(gallery), surface=surface, scale=CAT_SCALE, offset=CAT_OFFSET)
