"""The play screen says which animal it guessed and lets the visitor switch how it moves."""

from __future__ import annotations

import pygame

from kiosk.app.visit import Phase
from tests.app.conftest import CAT_OFFSET, CAT_SCALE, make_app
from tests.app.visitor import Visitor


def _playing(visitor: Visitor) -> None:
    app = visitor.app
    visitor.draw_cat()
    visitor.wait(0.2)
    visitor.press("make_it_move")
    visitor.draw_walk()
    visitor.wait(app.config.animation.play_delay + 0.2)
    assert app.phase is Phase.PLAY and app.animation is not None


def test_the_guess_shows_and_every_choice_replays_at_once(gallery) -> None:  # type: ignore[no-untyped-def]
    app = make_app(gallery)
    surface = pygame.Surface(app.size)
    visitor = Visitor(app, surface=surface, scale=CAT_SCALE, offset=CAT_OFFSET)
    _playing(visitor)
    names = [b.name for b in app.buttons()]
    for choice in ("guess", "cat", "dog", "horse", "mix"):
        assert f"species_{choice}" in names
    # Big enough for a pen: at least 100 px tall on a 1080-line screen.
    for button in app.buttons():
        if button.name.startswith("species_"):
            assert button.rect.height >= app.layout.px(100) - 1
    assert app.species_guess is not None and app.species_guess.species == "cat"
    assert app.body is not None and app.body.species == "cat"
    assert "cat" in (app.view().species_text or "")
    app.render(surface)
    cat_animation = app.animation
    visitor.wait(0.5)
    visitor.press("species_horse")
    assert app.body is not None and app.body.form == "horse"
    assert app.animation is not cat_animation
    assert app.now - app.play_started < 0.2  # replays at once
    assert "horse" in (app.view().species_text or "")
    selected = [b.name for b in app.buttons() if b.name.startswith("species_") and b.primary]
    assert selected == ["species_horse"]
    visitor.press("species_mix")
    assert app.body is not None and set(app.body.mix) == {"cat", "horse"}
    assert "50%" in (app.view().species_text or "")
    app.render(surface)
    visitor.press("species_guess")
    assert app.body is not None and app.body.form == "cat"
