"""Where everything goes on the screen, from its size alone: bars, panel, buttons, keypad.

Pure geometry (``pygame.Rect`` needs no display), shared by the visit logic
(hit-testing the pen) and the screens (drawing), so what is drawn is exactly
what can be hit. Sizes scale with the screen height and ``display.ui_scale``;
buttons are at least 100 px tall on a 1080-line screen, for a pen held by a
child.
"""

from __future__ import annotations

from dataclasses import dataclass

import pygame

from kiosk.app.widgets import Button
from kiosk.lockdown import KEYPAD_KEYS

__all__ = ["Layout"]


@dataclass(frozen=True)
class Layout:
    width: int
    height: int
    scale: float = 1.0

    @property
    def unit(self) -> float:
        """One pixel of a 1080-line design, in this screen's pixels."""
        return self.height / 1080 * self.scale

    def px(self, value: float) -> int:
        return max(1, round(value * self.unit))

    @property
    def top_bar(self) -> pygame.Rect:
        return pygame.Rect(0, 0, self.width, self.px(100))

    @property
    def bottom_bar(self) -> pygame.Rect:
        height = self.px(150)
        return pygame.Rect(0, self.height - height, self.width, height)

    @property
    def canvas(self) -> pygame.Rect:
        """Where the visitor draws: between the bars."""
        top = self.top_bar.bottom
        return pygame.Rect(0, top, self.width, self.bottom_bar.top - top)

    @property
    def panel(self) -> pygame.Rect:
        """The checklist panel at the right of the draw screen."""
        width = min(self.px(400), self.width // 3)
        canvas = self.canvas
        return pygame.Rect(self.width - width, canvas.top, width, canvas.height)

    @property
    def guide_ground_y(self) -> int:
        """Where the draw screen suggests the ground line, before anything is recognised."""
        canvas = self.canvas
        return canvas.top + round(canvas.height * 0.82)

    def _row(self, specs: list[tuple[str, str, bool, bool]]) -> list[Button]:
        """Buttons along the bottom bar: ordinary ones from the left, the primary at the right."""
        bar = self.bottom_bar
        height = self.px(112)
        gap = self.px(28)
        top = bar.centery - height // 2
        buttons: list[Button] = []
        x = gap
        ordinary_width = min(self.px(330), (self.width - 5 * gap) // 4)
        primary_width = min(self.px(480), (self.width - 5 * gap) // 3)
        for name, text, primary, enabled in specs:
            if primary:
                continue
            rect = pygame.Rect(x, top, ordinary_width, height)
            buttons.append(Button(name, text, rect, False, enabled))
            x += ordinary_width + gap
        right = self.width - gap
        for name, text, primary, enabled in reversed(specs):
            if not primary:
                continue
            rect = pygame.Rect(right - primary_width, top, primary_width, height)
            buttons.append(Button(name, text, rect, True, enabled))
            right -= primary_width + gap
        return buttons

    def draw_buttons(self, can_undo: bool) -> list[Button]:
        return self._row(
            [
                ("undo", "draw.undo", False, can_undo),
                ("start_over", "draw.start_over", False, can_undo),
            ]
        )

    def decorate_buttons(self) -> list[Button]:
        return self._row(
            [
                ("undo", "draw.undo", False, True),
                ("start_over", "draw.start_over", False, True),
                ("make_it_move", "decorate.make_it_move", True, True),
            ]
        )

    def motion_buttons(self, can_play: bool, has_doodle: bool) -> list[Button]:
        return self._row(
            [
                ("clear_motion", "motion.clear", False, has_doodle),
                ("new_animal", "motion.new_animal", False, True),
                ("play", "motion.play", True, can_play),
            ]
        )

    def play_buttons(self) -> list[Button]:
        return self._row(
            [
                ("change_motion", "play.change_motion", False, True),
                ("new_animal", "play.new_animal", False, True),
                ("play_again", "play.play_again", True, True),
            ]
        )

    def species_buttons(self, choices: tuple[str, ...], selected: str) -> list[Button]:
        """The animal to move as, one big button each along the top of the stage (the chosen
        one drawn as the primary)."""
        canvas = self.canvas
        height = self.px(100)
        gap = self.px(18)
        width = min(self.px(230), (self.width - (len(choices) + 1) * gap) // max(1, len(choices)))
        x = self.width - gap - len(choices) * (width + gap) + gap
        top = canvas.top + gap
        return [
            Button(
                f"species_{name}",
                f"play.species_{name}",
                pygame.Rect(x + i * (width + gap), top, width, height),
                name == selected,
            )
            for i, name in enumerate(choices)
        ]

    @property
    def keypad_panel(self) -> pygame.Rect:
        key = self.px(120)
        gap = self.px(18)
        width = 3 * key + 4 * gap
        height = self.px(110) + 4 * key + 5 * gap
        rect = pygame.Rect(0, 0, width, height)
        rect.center = (self.width // 2, self.height // 2)
        return rect

    def keypad_buttons(self) -> list[Button]:
        panel = self.keypad_panel
        key = self.px(120)
        gap = self.px(18)
        buttons = []
        for row, keys in enumerate(KEYPAD_KEYS):
            for column, name in enumerate(keys):
                rect = pygame.Rect(
                    panel.left + gap + column * (key + gap),
                    panel.top + self.px(110) + gap + row * (key + gap),
                    key,
                    key,
                )
                text = f"lockdown.{name}" if not name.isdigit() else name
                buttons.append(Button(f"key:{name}", text, rect, name == "ok", True))
        return buttons
