"""Golden tests: each checked-in `golden/NAME.bop.json` links to exactly `golden/NAME.pl`.

Regenerate with `python tests/compiler/golden/regen.py` and review the diff."""

from __future__ import annotations

from pathlib import Path

import pytest

from compiler.linker import link_file
from pl_lang.formatter import format_source

GOLDEN = Path(__file__).parent / "golden"
CASES = sorted(p.name.removesuffix(".bop.json") for p in GOLDEN.glob("*.bop.json"))


def test_the_paper_bop_and_a_transfer_are_among_the_golden_cases() -> None:
    assert {"paper_abdc", "transfer_cabd", "mixed_levels"} <= set(CASES)


@pytest.mark.parametrize("name", CASES)
def test_linking_gives_the_expected_program(name: str) -> None:
    expected = (GOLDEN / f"{name}.pl").read_text(encoding="utf-8")
    linked = link_file(GOLDEN / f"{name}.bop.json", bop_ref=f"{name}.bop.json")
    assert linked.text == expected
    assert f"\n# bop: {name}.bop.json\n" in expected


@pytest.mark.parametrize("name", CASES)
def test_expected_programs_are_formatter_fixed_points(name: str) -> None:
    text = (GOLDEN / f"{name}.pl").read_text(encoding="utf-8")
    assert format_source(text, f"{name}.pl") == text


def test_linking_is_deterministic() -> None:
    a = link_file(GOLDEN / "paper_abdc.bop.json").text
    b = link_file(GOLDEN / "paper_abdc.bop.json").text
    assert a.encode() == b.encode()


def test_the_generated_text_is_already_in_the_formatters_layout(monkeypatch: pytest.MonkeyPatch) -> None:
    """So linking parses the program once (see bench/plc.py); a second parse would mean
    the generator and the formatter disagree."""
    from compiler import linker

    calls: list[str] = []
    real = linker.parse

    def counting(text: str, file: str = "<string>"):  # type: ignore[no-untyped-def]
        calls.append(file)
        return real(text, file)

    monkeypatch.setattr(linker, "parse", counting)
    for name in CASES:
        calls.clear()
        link_file(GOLDEN / f"{name}.bop.json")
        assert calls == ["assembly.pl"], name
