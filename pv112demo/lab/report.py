"""The grader's pictures: the student's, the reference and an amplified difference with a legend.

``--report DIR`` writes, per scene of the battery, ``SCENE-yours.png``, ``SCENE-reference.png``
and ``SCENE-difference.png`` (and the grader's text as ``grade.txt``), each enlarged so that a
student sees the pixels, never overwriting a file (:func:`report_files` names them all before
anything is written; :mod:`pv112demo.userfiles` writes each without replacing).

The difference is amplified: a pixel within the tolerance is black; above it, the colour
climbs a logarithmic ramp from dark red (just over the tolerance) through orange and yellow to
white (64/255 and more); a pixel only one of the two draws covers is magenta; a pixel neither
covers is dark blue-grey. The legend under it says so, in 1/255.

:func:`difference_image` is also what the window's lab shows (numpy only, cheap per frame).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from pv112demo.i18n import N_, _
from pv112demo.lab.grade import Grade, SceneGrade
from pv112demo.userfiles import write_user_file

#: The error (1/255) at which the ramp reaches white.
RAMP_TOP = 64.0
NOT_DRAWN = (34, 34, 46)
STRAY = (255, 0, 255)
#: The ramp's colours, from just over the tolerance to RAMP_TOP (0..255; the window's lab draws
#: the same ramp on the GPU while a slider is dragged).
RAMP_COLORS = ((90, 0, 0), (200, 30, 0), (255, 140, 0), (255, 230, 60), (255, 255, 255))
_RAMP = np.array(RAMP_COLORS, dtype=np.float64)
#: Each picture is enlarged to at least this many pixels across.
REPORT_WIDTH = 384
IMAGES = ("yours", "reference", "difference")


def _ramp(t: np.ndarray) -> np.ndarray:
    """Colours of the ramp at t in [0, 1]: (..., 3) float."""
    x = np.clip(t, 0.0, 1.0) * (len(_RAMP) - 1)
    i = np.minimum(x.astype(int), len(_RAMP) - 2)
    f = (x - i)[..., None]
    return _RAMP[i] * (1 - f) + _RAMP[i + 1] * f


def ramp_color(t: float) -> tuple[float, float, float]:
    """The ramp's colour at t in [0, 1] (0: just over the tolerance, 1: RAMP_TOP), 0..255."""
    return tuple(float(c) for c in _ramp(np.asarray(t, dtype=np.float64)))


def _position(err: np.ndarray, tolerance: float) -> np.ndarray:
    """Where an error over the tolerance is on the ramp (0 at the tolerance, 1 at the top)."""
    low, high = math.log(max(tolerance, 1e-3)), math.log(RAMP_TOP)
    return (np.log(np.maximum(err, tolerance)) - low) / (high - low)


def difference_image(errors: np.ndarray, tolerance: float) -> np.ndarray:
    """(H, W, 4) uint8 of a scene's (H, W) errors in 1/255.

    NaN: neither draw covers the pixel; 255: only one does.
    """
    h, w = errors.shape
    out = np.zeros((h, w, 4), dtype=np.uint8)
    out[..., 3] = 255
    known = np.isfinite(errors)
    out[~known, :3] = NOT_DRAWN
    over = known & (errors > tolerance)
    out[over, :3] = np.round(_ramp(_position(errors[over], tolerance))).astype(np.uint8)
    out[known & (errors >= 255.0), :3] = STRAY
    return out


def _enlarge(image: np.ndarray, width: int = REPORT_WIDTH) -> np.ndarray:
    k = max(1, -(-width // image.shape[1]))
    return np.repeat(np.repeat(image, k, axis=0), k, axis=1)


def _font(pixels: int):
    from pv112demo.gpu.headless import _label_font  # the compare panels' font (a TTF)

    return _label_font(pixels)


def legend(width: int, tolerance: float, summary: str = "") -> np.ndarray:
    """The difference's legend: the ramp with its values in 1/255, and what the colours mean.

    ``summary``: a line above the ramp (the scene's numbers).
    """
    h = 100 if summary else 82
    img = Image.new("RGB", (width, h), (24, 24, 24))
    draw = ImageDraw.Draw(img)
    font = _font(13)
    left, right, top, bar = 10, width - 10, 6, 14
    if summary:
        draw.text((left, 4), summary, fill=(235, 235, 235), font=font)
        top += 20
    xs = np.arange(left, right)
    t = (xs - left) / max(1, right - left - 1)
    colors = np.round(_ramp(t)).astype(np.uint8)
    for x, c in zip(xs, colors):
        draw.line([(int(x), top), (int(x), top + bar)], fill=tuple(int(v) for v in c))
    low, high = math.log(tolerance), math.log(RAMP_TOP)
    for value in (tolerance, 2.0, 8.0, 32.0, RAMP_TOP):
        if value < tolerance:
            continue
        x = left + (math.log(value) - low) / (high - low) * (right - left - 1)
        draw.line([(x, top + bar), (x, top + bar + 4)], fill=(235, 235, 235))
        label = f"{value:g}" if value < RAMP_TOP else f"{value:g}+"
        w = draw.textlength(label, font=font)
        draw.text((min(max(x - w / 2, 0), width - w), top + bar + 5), label,
                  fill=(235, 235, 235), font=font)
    draw.text((left, top + bar + 24), _("error in 1/255; black: within {tol}").format(
        tol=f"{tolerance:g}"), fill=(235, 235, 235), font=font)
    draw.rectangle([left, top + bar + 44, left + 12, top + bar + 56], fill=STRAY)
    draw.text((left + 18, top + bar + 42), _("drawn by only one"), fill=(235, 235, 235),
              font=font)
    x2 = left + 18 + draw.textlength(_("drawn by only one"), font=font) + 16
    draw.rectangle([x2, top + bar + 44, x2 + 12, top + bar + 56], fill=NOT_DRAWN,
                   outline=(120, 120, 120))
    draw.text((x2 + 18, top + bar + 42), _("not drawn"), fill=(235, 235, 235), font=font)
    return np.asarray(img.convert("RGBA"))


CAPTIONS = {"yours": N_("yours"), "reference": N_("the reference (the core)"),
            "difference": N_("difference")}


def scene_images(s: SceneGrade, tolerance: float) -> dict[str, np.ndarray]:
    """The three pictures of one graded scene, enlarged and captioned (RGBA uint8)."""
    from pv112demo.gpu.headless import label_image

    c = s.comparison
    status = _("pass") if s.passed else _("FAIL")
    images = {"yours": s.picture.image, "reference": s.reference.image(),
              "difference": difference_image(s.errors, tolerance)}
    out = {}
    for name, image in images.items():
        big = label_image(_enlarge(image), f"{s.scene.name}: {_(CAPTIONS[name])}")
        if name == "difference":
            summary = _("max {max:.2f}/255, mean {mean:.2f}, {over} px over {tol}: "
                        "{status}").format(max=c.max_error, mean=c.mean_error,
                                           over=c.over + s.coverage, tol=f"{tolerance:g}",
                                           status=status)
            big = np.concatenate([big, legend(big.shape[1], tolerance, summary)], axis=0)
        out[name] = big
    return out


def report_files(folder: Path, grade: Grade) -> list[Path]:
    """Every file :func:`write_report` writes for a grade, in order."""
    files = [folder / f"{s.scene.name}-{name}.png" for s in grade.scenes for name in IMAGES]
    return files + [folder / "grade.txt"]


def write_report(folder: Path, grade: Grade, text: str) -> list[Path]:
    """Write a grade's pictures and text into ``folder`` (made if missing), replacing nothing.

    Raises:
        UserFileError: a file exists already, or cannot be written.
    """
    from pv112demo.gpu.headless import png_bytes

    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for s in grade.scenes:
        for name, image in scene_images(s, grade.exercise.tolerance).items():
            path = folder / f"{s.scene.name}-{name}.png"
            written.append(write_user_file(path, png_bytes(image), N_("report picture")))
    written.append(write_user_file(folder / "grade.txt", (text + "\n").encode("utf-8"),
                                   N_("report")))
    return written
