"""``colav-explain import nmea``: an NMEA 0183 recording → a scenario document (see ``docs/ais.md``)."""

from __future__ import annotations

from pathlib import Path

from colav_explain.errors import InputError, Problem
from colav_explain.scenario.ais import decode_lines
from colav_explain.scenario.picture import Picture, PictureOptions, build_picture


def import_nmea(path: str | Path, options: PictureOptions) -> tuple[Picture, int]:
    """The picture of an NMEA file and the number of sentences read; undecodable lines are counted, not fatal."""
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise InputError(Problem(str(path), "", f"cannot read the file: {exc.strerror or exc}")) from None
    decoded = decode_lines(data.splitlines())
    if not decoded.reports:
        detail = ", ".join(f"{n} {why}" for why, n in decoded.skipped.most_common()) or "no sentences"
        raise InputError(Problem(str(path), "", f"no usable AIS position report ({detail})"))
    picture = build_picture(decoded.reports, decoded.statics, decoded.route_deg, options)
    picture.skipped.update(decoded.skipped)
    return picture, decoded.sentences
