"""The animator's NOVA-planned fixture scripts are what NOVA plans today (cross-service: this
test may import both; the animator's own tests read the committed files only)."""

from __future__ import annotations

from pathlib import Path

import pytest

from gesture_tools.sim.nova_scripts import planned_scripts, script_json

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = ROOT / "services" / "animator" / "tests" / "data" / "nova_scripts"
SPEECH = ROOT / "tests" / "data" / "evaluation" / "speech"


def test_every_text_and_speaker_has_a_fixture() -> None:
    texts = sorted(p.stem for p in SPEECH.glob("*.json"))
    expected = {f"{t}.{speaker}.json" for t in texts for speaker in ("jl", "mr")}
    assert {p.name for p in FIXTURES.glob("*.json")} == expected


@pytest.mark.parametrize("name", ["customer-support.en.mr.json"])
def test_the_fixture_is_what_nova_plans(name: str) -> None:
    """Regenerate with `uv run --frozen python -m gesture_tools.sim.nova_scripts`."""
    [(planned_name, script)] = list(planned_scripts([name], speech_dir=SPEECH))
    assert planned_name == name
    assert script_json(script) == (FIXTURES / name).read_text("utf-8")
