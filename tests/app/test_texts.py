"""On-screen texts: every language has every English key, with the same placeholders."""

from __future__ import annotations

import re
import string
from pathlib import Path

import pytest

from kiosk.app.texts import LOCALE_DIR, load_texts
from kiosk.doodle.model import MOTION_TYPES
from kiosk.sketch.model import PART_NAMES

KIOSK = Path(__file__).resolve().parents[2] / "kiosk"


def placeholders(text: str) -> set[str]:
    return {name for _, name, _, _ in string.Formatter().parse(text) if name}


@pytest.mark.parametrize("language", ["de", "fr"])
def test_translations_are_complete(language: str) -> None:
    english = load_texts("en")
    other = load_texts(language)
    own = other._table  # the language's own file, without the English fallback
    assert set(own) == english.keys(), set(own) ^ english.keys()
    for key in own:
        assert placeholders(own[key]) == placeholders(english.get(key)), key


def test_every_key_used_in_the_code_exists() -> None:
    english = load_texts("en")
    used: set[str] = set()
    for path in (KIOSK / "app").rglob("*.py"):
        used |= set(
            re.findall(
                r'"((?:attract|draw|decorate|motion|play|idle|error|lockdown)\.[a-z_]+)"',
                path.read_text(),
            )
        )
    assert used, "found no text keys"
    assert used <= english.keys(), used - english.keys()
    for part in PART_NAMES:
        assert f"parts.{part}" in english
    for motion in MOTION_TYPES:
        assert f"motions.{motion}" in english


def test_lookups_and_fallbacks(tmp_path: Path) -> None:
    (tmp_path / "en.toml").write_text('[draw]\ncounter = "{count} of {total}"\nundo = "Undo"\n')
    (tmp_path / "de.toml").write_text('[draw]\ncounter = "{count} von {total}"\n')
    texts = load_texts("de", tmp_path)
    assert texts.get("draw.counter", count=7, total=12) == "7 von 12"
    assert texts.get("draw.undo") == "Undo"  # missing in German: English
    assert texts.get("draw.nothing") == "draw.nothing"  # missing everywhere: the key
    assert texts.reason("unknown_code", "Draw a tail.") == "Draw a tail."  # no generic here
    english = load_texts("en")
    assert english.reason("no_tail", "Draw a tail, please.") == "Draw a tail, please."
    german = load_texts("de")
    assert (
        german.reason("no_tail", "Draw a tail.") == german.get("reasons.no_tail") != "Draw a tail."
    )
    assert german.reason("brand_new_code", "Draw a tail.") == german.get("reasons.generic")


def test_every_recogniser_code_is_translated() -> None:
    codes = set()
    for path in (KIOSK / "sketch").rglob("*.py"):
        codes |= set(
            re.findall(r'NotInterpretable\([^)]*?"([a-z_]+)"\s*,?\s*\)', path.read_text(), re.S)
        )
    codes.add("no_motion")
    assert codes, "found no codes"
    for language in ("de", "fr"):
        texts = load_texts(language)
        assert {f"reasons.{code}" for code in codes} <= set(texts._table), language
    assert LOCALE_DIR.is_dir()
