"""PNG and GIF export: drawn from the run and explanation documents in the page's palettes."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from PIL import Image

from colav_explain.errors import InputError
from colav_explain.present.render import GIF_SIZE, MAP_SIZE, PANEL_WIDTH, render_command
from colav_explain.present.web.palettes import palette


def _has_colour(image: Image.Image, hex_colour: str, box: tuple[int, int, int, int] | None = None) -> bool:
    rgb = tuple(int(hex_colour[i:i + 2], 16) for i in (1, 3, 5))
    region = image.convert("RGB").crop(box) if box else image.convert("RGB")
    return any(colour == rgb for _, colour in region.getcolors(maxcolors=1 << 20))


@pytest.mark.parametrize("name", ["day", "dusk", "night"])
def test_png_snapshot_like_figure_5(tmp_path: Path, name: str) -> None:
    out = tmp_path / f"snap-{name}.png"
    message = render_command("trial-1-head-on", str(out), palette=name)
    assert message.startswith(f"wrote {out}") and "decision point" in message
    image = Image.open(out)
    assert image.size == (MAP_SIZE[0] + PANEL_WIDTH, MAP_SIZE[1])
    colours = palette(name)
    map_box = (0, 0, *MAP_SIZE)
    for token in ("sea", "fact", "alternative", "nominal"):
        assert _has_colour(image, colours[token], map_box), token
    assert _has_colour(image, colours["targets"][0], map_box)
    assert _has_colour(image, colours["tint_alternative"], (MAP_SIZE[0], 0, *image.size))


def test_png_at_a_given_time(tmp_path: Path) -> None:
    out = tmp_path / "at.png"
    assert "snapshot at t = 40 s" in render_command("trial-2-crossing", str(out), at_time_s=40.0)


def test_gif_animation(tmp_path: Path, cli: Any) -> None:
    out = tmp_path / "run.gif"
    result = cli("render", "trial-1-head-on", "--out", str(out), "--palette", "night")
    assert result.returncode == 0, result.stderr
    image = Image.open(out)
    assert image.format == "GIF" and image.size == GIF_SIZE and image.n_frames > 50


def test_bad_output_names(tmp_path: Path) -> None:
    with pytest.raises(InputError):
        render_command("trial-1-head-on", str(tmp_path / "x.bmp"))
    with pytest.raises(InputError):
        render_command("trial-1-head-on", str(tmp_path / "missing" / "x.png"))
