"""On-screen texts: every language has every English key, with the same placeholders."""

from __future__ import annotations

import re
import string
from pathlib import Path

import pytest

from kiosk.app.texts import LOCALE_DIR, load_texts
from kiosk.doodle.model import MOTION_TYPES
from kiosk.reasons import ENGLISH, Reason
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
    # No translation and no generic text here: the core's English sentence.
    assert texts.reason(Reason.of("no_tail")) == "Draw a tail at the other end of the body."
    english = load_texts("en")
    assert english.reason(Reason.of("no_tail")) == "Draw a tail at the other end of the body."
    german = load_texts("de")
    assert german.reason(Reason.of("no_tail")) == german.get("reasons.no_tail")
    assert german.reason(Reason.of("brand_new_code")) == german.get("reasons.generic")


@pytest.mark.parametrize(
    ("language", "count", "text"),
    [
        ("en", 1, "1 part so far, 11 more."),
        ("en", 7, "7 parts so far, 5 more."),
        ("en", 11, "11 parts so far, one more."),
        ("de", 1, "1 Teil bisher, noch 11."),
        ("de", 11, "11 Teile bisher, noch eins."),
        ("fr", 1, "1 partie pour l'instant, encore 11."),
        ("fr", 11, "11 parties pour l'instant, encore une."),
    ],
)
def test_reasons_are_translated_with_their_values(language: str, count: int, text: str) -> None:
    reason = Reason.of("too_few_parts", count=count, missing=12 - count)
    assert load_texts(language).reason(reason) == text


def test_the_english_texts_are_the_command_lines_sentences() -> None:
    """en.toml repeats the core's templates, so the kiosk and the command line say the same."""
    english = load_texts("en")
    for code, template in ENGLISH.items():
        assert english.get(f"reasons.{code}") == template, code


def test_every_code_the_core_gives_is_translated() -> None:
    codes = set()
    for folder in ("sketch", "doodle"):
        for path in (KIOSK / folder).rglob("*.py"):
            text = path.read_text(encoding="utf-8")
            # The core gives reasons as data, never a sentence of its own.
            assert not re.search(r"NotInterpretable\(\s*f?[\"']", text), path
            codes |= set(re.findall(r'Reason\.of\(\s*f?"([a-z_{}]+)"', text))
    assert {"no_motion", "too_few_parts", "no_tail"} <= codes
    codes = {c for c in codes if "{" not in c} | {"incomplete_fore_leg", "incomplete_rear_leg"}
    assert codes <= set(ENGLISH), codes - set(ENGLISH)
    for language in ("en", "de", "fr"):
        texts = load_texts(language)
        assert {f"reasons.{code}" for code in ENGLISH} <= set(texts._table), language
    assert LOCALE_DIR.is_dir()
