"""The README's plot of one arm drop: wrist height over time, kinematic vs dynamic.

    uv run --frozen python -m gesture_tools.sim.arm_drop_plot

(from the repository root) realizes a NOVA script for novel text (a committed fixture of
`gesture_tools.sim.nova_scripts`) both ways on the default character at its default tension,
takes the longest rest after an at-side retraction (`gesture_tools.sim.effects.arm_drops`) and draws
the falling wrist's height in both clips to `docs/arm-drop.png`, printing the drop's figures.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path
from typing import Final

import numpy as np
from PIL import Image, ImageDraw

from animator.character.character import load_character
from animator.planning.planner import plan_tracks
from animator.sim.characters import character_sim
from animator.sim.dynamic import plan_dynamic, simulate_tracks
from gesture_schemas import GestureScript
from gesture_tools.sim.effects import arm_drops

ROOT: Final = Path(".")
"""The repository root: run from there, as the other tools are."""
SCRIPT: Final = ROOT / "services/animator/tests/data/nova_scripts/cooking-instructions.en.jl.json"
OUTPUT: Final = ROOT / "docs" / "arm-drop.png"
SIZE: Final = (960, 440)
MARGIN: Final = (80, 30, 30, 60)
"""left, top, right, bottom, pixels."""
COLOURS: Final = {"kinematic": (90, 90, 90), "dynamic": (214, 96, 36)}


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m gesture_tools.sim.arm_drop_plot")
    parser.add_argument("--script", type=Path, default=SCRIPT)
    parser.add_argument("-o", "--output", type=Path, default=OUTPUT)
    args = parser.parse_args(argv)
    script = GestureScript.model_validate_json(args.script.read_text("utf-8"))
    character = load_character("default")
    fps = 60
    kinematic = plan_tracks(script, character, seed=0).sample(fps)
    tracks = plan_dynamic(script, character, seed=0, max_duration_s=120.0)
    dynamic = simulate_tracks(tracks, character_sim("default"), fps).motion
    drop = max(arm_drops(dynamic, kinematic, script), key=lambda d: d.rest_end_s - d.retraction_s)
    start_s, end_s = drop.retraction_s - 0.3, drop.rest_end_s
    frames = slice(int(start_s * fps), int(end_s * fps) + 1)
    joint = kinematic.skeleton.joint_index(f"{drop.side}Hand")
    heights = {
        "kinematic": kinematic.world_positions()[frames, joint, 2],
        "dynamic": dynamic.world_positions()[frames, joint, 2],
    }
    times = kinematic.times_s[frames]
    draw_plot(args.output, times, heights, f"{args.script.name}: {drop.side} wrist")
    print(
        f"wrote {args.output}: {drop.side} wrist, retraction at {drop.retraction_s:.2f} s, "
        f"drop {drop.drop_m * 100:.1f} cm, swing past rest {drop.overshoot_m * 100:.1f} cm, "
        f"{drop.reversals} reversals, settled {drop.settled}"
    )
    return 0


def draw_plot(
    path: Path, times_s: np.ndarray, heights_m: dict[str, np.ndarray], title: str
) -> None:
    image = Image.new("RGB", SIZE, "white")
    draw = ImageDraw.Draw(image)
    left, top, right, bottom = MARGIN
    width, height = SIZE[0] - left - right, SIZE[1] - top - bottom
    low = min(float(h.min()) for h in heights_m.values()) - 0.01
    high = max(float(h.max()) for h in heights_m.values()) + 0.01

    def xy(t: np.ndarray, z: np.ndarray) -> list[tuple[float, float]]:
        x = left + (t - times_s[0]) / (times_s[-1] - times_s[0]) * width
        y = top + (high - z) / (high - low) * height
        return list(zip(x.tolist(), y.tolist(), strict=True))

    draw.rectangle((left, top, left + width, top + height), outline=(0, 0, 0))
    for z in np.arange(np.ceil(low * 10) / 10, high, 0.1):
        ((_, y),) = xy(np.array([times_s[0]]), np.array([z]))
        draw.line((left - 5, y, left, y), fill=(0, 0, 0))
        draw.text((8, y - 6), f"{z * 100:.0f} cm", fill=(0, 0, 0))
    for t in np.arange(np.ceil(times_s[0] * 2) / 2, times_s[-1], 0.5):
        ((x, _),) = xy(np.array([t]), np.array([low]))
        draw.line((x, top + height, x, top + height + 5), fill=(0, 0, 0))
        draw.text((x - 12, top + height + 10), f"{t:.1f} s", fill=(0, 0, 0))
    for k, (name, z) in enumerate(heights_m.items()):
        draw.line(xy(times_s, z), fill=COLOURS[name], width=3)
        y = top + 18 + 18 * k
        draw.line((left + width - 220, y, left + width - 195, y), fill=COLOURS[name], width=3)
        draw.text((left + width - 188, y - 6), name, fill=COLOURS[name])
    draw.text((left, SIZE[1] - 22), f"{title} height over time (world z)", fill=(0, 0, 0))
    path.parent.mkdir(parents=True, exist_ok=True)
    image.save(path, optimize=True)


if __name__ == "__main__":
    raise SystemExit(main())
