"""Attract mode's gallery previews: decoded ahead, on the worker, never on the loop's thread."""

from __future__ import annotations

import threading
from pathlib import Path

import numpy as np
import pygame
import pytest

from kiosk.app.previews import PreviewLoader
from kiosk.app.state import Phase
from kiosk.doodle.model import Segment
from kiosk.gallery import Gallery, GalleryAnimation
from tests.app.conftest import make_app
from tests.characters import make_cat

WALK = GalleryAnimation(make_cat(), [Segment("walk", 0.0, 0.6, 650.0, 800.0)])


@pytest.fixture
def kept(tmp_path: Path) -> Gallery:
    """A gallery with three kept walks."""
    gallery = Gallery(tmp_path / "gallery", keep_last=5, width=160)
    for _ in range(3):
        assert gallery.save(WALK, None) is not None
    return gallery


def loads_on(gallery: Gallery, monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """The names of the threads ``gallery.load`` runs on, as it is called."""
    threads: list[str] = []
    original = gallery.load

    def load(entry: Path, max_frames: int = 200):  # type: ignore[no-untyped-def]
        threads.append(threading.current_thread().name)
        return original(entry, max_frames)

    monkeypatch.setattr(gallery, "load", load)
    return threads


def test_previews_are_decoded_on_the_worker_ahead_of_their_turn(
    kept: Gallery, monkeypatch: pytest.MonkeyPatch
) -> None:
    threads = loads_on(kept, monkeypatch)
    loader = PreviewLoader(kept, threaded=True, keep=3)
    try:
        assert loader.entries() is None  # listing: asked, not waited for
        loader.wait()
        entries = loader.entries()
        assert entries is not None and entries == kept.entries()
        loader.want(entries[:2])
        loader.wait()
        first = loader.preview(entries[0])
        assert first is not None and len(first.frames) > 10 and first.fps == pytest.approx(25.0)
        assert loader.preview(entries[1]) is not None  # the next one is ready before its turn
        assert len(threads) == 2 and set(threads) == {"previews"}
        # At most ``keep``, the wanted ones kept.
        loader.want(entries[2:])
        loader.wait()
        loader.want(entries[1:2])
        loader.wait()
        decoded = [e for e in entries if loader.preview(e) is not None]
        assert len(decoded) <= 3 and entries[1] in decoded
        assert threading.main_thread().name not in threads
    finally:
        loader.close()


def test_in_line_previews_decode_on_the_caller_s_thread(
    kept: Gallery, monkeypatch: pytest.MonkeyPatch
) -> None:
    threads = loads_on(kept, monkeypatch)
    loader = PreviewLoader(kept, threaded=False)
    entries = loader.entries()
    assert entries == kept.entries()
    preview = loader.preview(entries[0])
    assert preview is not None and preview.frames
    assert threads == [threading.current_thread().name]


def test_attract_never_decodes_on_the_loop_thread_and_shows_the_gallery(
    kept: Gallery, monkeypatch: pytest.MonkeyPatch, surface: pygame.Surface
) -> None:
    threads = loads_on(kept, monkeypatch)
    app = make_app(kept, background_previews=True)
    assert app.phase is Phase.ATTRACT and app.painter.previews is not None
    try:
        app.update(0.5, 1 / 120)
        app.render(surface)  # asks for the listing, waits for nothing
        app.painter.previews.wait()
        app.render(surface)  # asks for the previews
        app.painter.previews.wait()
        app.render(surface)
        assert threads and set(threads) == {"previews"}
        inline = make_app(kept)
        inline.update(0.5, 1 / 120)
        expected = pygame.Surface(surface.get_size())
        inline.render(expected)
        # Once decoded, the frame is the one the in-line kiosk shows at the same moment.
        assert np.array_equal(pygame.surfarray.array3d(surface), pygame.surfarray.array3d(expected))
        bare = make_app(None)
        bare.update(0.5, 1 / 120)
        bare.render(expected)
        assert not np.array_equal(  # and it shows the gallery
            pygame.surfarray.array3d(surface), pygame.surfarray.array3d(expected)
        )
    finally:
        app.painter.previews.close()
