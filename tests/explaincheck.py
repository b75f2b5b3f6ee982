"""Every number an explanation prints, read back and held to its source.

An explanation is shown three ways: the Explain window's rows (:func:`pv112demo.explain.rows`,
drawn by ``ui/explain_panel.draw_rows``), the text of ``--probe`` and the JSON of ``--probe
--json``. Each is parsed here back into numbers (:func:`from_rows`, :func:`from_text`,
:func:`from_window`) and checked by :func:`check_rows` / :func:`check_json` against
:class:`Reference`: the core (:func:`pv112demo.shading.shade`) evaluated on the probe's own
inputs (the G-buffer's point, normal and facing, or a point made up by the test), and the
scene's values (the light's position over w, its coefficients, the side's material). Nothing
is taken from the explanation itself. Angles are checked against ``math.acos`` of the core's
cosine, and every formula the text writes out ("1 / (a + b * d + c * d^2) = r", "x^Se = p",
"Ka * Ia = ...") is re-evaluated from the printed numbers: each printed number stands for the
interval its digits allow, and the printed result must lie in the interval the formula gives
on those (so a student re-computing it by hand gets the printed digits, up to that rounding).

English only (the tests run in English; the Czech words are checked elsewhere).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

import numpy as np

from pv112demo.scene import Scene
from pv112demo.shading import shade

NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:e[-+]?\d+)?"
VECTOR = rf"\(({NUMBER}(?:, {NUMBER})*)\)"
#: The rows that carry an RGB value (a swatch in the window, " = (r, g, b)" in the text).
VALUED = ("emission", "global ambient", "ambient", "diffuse", "specular", "sum", "clamped",
          "v0", "v1", "v2", "mix", "drawn", "toon")


# --------------------------------------------------------------------------------------------
# Printed numbers: a value and how far its digits let the true value be
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Printed:
    """A number as printed: its value and the half-unit of its last digit."""

    value: float
    half: float

    @property
    def lo(self) -> float:
        return self.value - self.half

    @property
    def hi(self) -> float:
        return self.value + self.half


def fixed(text: str) -> Printed:
    """A number printed with a fixed count of decimals ("%.4f")."""
    decimals = len(text.split(".")[1]) if "." in text else 0
    return Printed(float(text), 0.5 * 10.0 ** -decimals)


def significant(text: str, digits: int = 4) -> Printed:
    """A number printed with ``digits`` significant digits ("%.4g", trailing zeros dropped)."""
    v = float(text)
    if v == 0.0 or not math.isfinite(v):
        return Printed(v, 0.0)
    return Printed(v, 0.5 * 10.0 ** (math.floor(math.log10(abs(v))) - digits + 1))


def vector(text: str) -> list[Printed]:
    """The components of "(0.123, 0.456, 0.789)" (three decimals each)."""
    return [fixed(c) for c in text.split(", ")]


def close(p: Printed, want: float, what: str, slack: float = 1e-12) -> None:
    """The printed number is ``want`` to its digits."""
    assert abs(p.value - want) <= p.half * (1 + 1e-9) + slack * max(1.0, abs(want)), (
        f"{what}: printed {p.value!r} (+-{p.half:g}), the source says {want!r}")


def close_vector(ps: list[Printed], want, what: str, slack: float = 1e-12) -> None:
    want = np.asarray(want, float).reshape(-1)
    assert len(ps) == len(want), f"{what}: {len(ps)} numbers printed, {len(want)} expected"
    for k, (p, w) in enumerate(zip(ps, want)):
        close(p, float(w), f"{what}[{k}]", slack)


def within(p: Printed, lo: float, hi: float, what: str) -> None:
    """The printed result is consistent with the formula's interval on the printed inputs."""
    slack = 1e-12 * max(1.0, abs(p.value))
    assert p.lo - slack <= hi and p.hi + slack >= lo, (
        f"{what}: printed {p.value!r} (+-{p.half:g}), but the printed numbers give "
        f"[{lo!r}, {hi!r}]")


def redone(p: Printed, text: str, value: float, what: str) -> None:
    """A result, re-evaluated by hand from the printed numbers, gives its printed digits."""
    digits = max(4, len(re.sub(r"e.*|[-+.]", "", text).lstrip("0")))
    assert float(f"{value:.{digits}g}") == p.value, (
        f"{what}: printed {text}, but the printed numbers give {value!r}")


def power_interval(base: Printed, exponent: Printed) -> tuple[float, float]:
    """Every value of x^s over the printed intervals of x >= 0 and s >= 0 (pow(0, 0) = 1)."""
    xs = [max(base.lo, 0.0), max(base.hi, 0.0)]
    ss = [max(exponent.lo, 0.0), max(exponent.hi, 0.0)]
    values = [1.0 if s == 0.0 else (0.0 if x == 0.0 else math.pow(x, s))
              for x in xs for s in ss]
    return min(values), max(values)


def by_hand_power(x: float, s: float) -> float:
    return 1.0 if s == 0.0 else (0.0 if x <= 0.0 else x ** s)


def product_interval(*factors: Printed) -> tuple[float, float]:
    lo = hi = 1.0
    for f in factors:
        corners = [lo * f.lo, lo * f.hi, hi * f.lo, hi * f.hi]
        lo, hi = min(corners), max(corners)
    return lo, hi


# --------------------------------------------------------------------------------------------
# What the explanation must say: the core on the probe's inputs, and the scene
# --------------------------------------------------------------------------------------------


@dataclass
class Reference:
    """The probe's inputs and what the core makes of them.

    Attributes:
        scene: The scene probed.
        position: The point (world).
        normal: The normal as the rasterizer interpolated it (any length, not flipped).
        front: The rasterizer's facing.
        pixel: The probed pixel, or None.
        drawn: The RGB the GPU drew there, or None.
        corners, corner_normals, weights: Gouraud: the triangle's world corners, their
            normals and the point's barycentric weights.
    """

    scene: Scene
    position: np.ndarray
    normal: np.ndarray
    front: bool
    pixel: tuple[int, int] | None = None
    drawn: np.ndarray | None = None
    corners: np.ndarray | None = None
    corner_normals: np.ndarray | None = None
    weights: np.ndarray | None = None
    lit: object = field(init=False)
    corner_lit: object = field(init=False, default=None)

    def __post_init__(self) -> None:
        with np.errstate(under="ignore"):
            self.lit = shade(self.scene, np.asarray(self.position, float)[None],
                             np.asarray(self.normal, float)[None], np.array([self.front]))
            if self.scene.shading.mode == "gouraud":
                self.corner_lit = shade(self.scene, self.corners, self.corner_normals,
                                        np.full(3, self.front))

    @property
    def lit_back(self) -> bool:
        """Two-sided lighting and a back face: the back material, the normal turned."""
        return self.scene.light_model.two_side and not self.front

    @property
    def side(self):
        return self.scene.back_material if self.lit_back else self.scene.material

    @property
    def color(self) -> np.ndarray:
        """The colour the pixel should have: Gouraud's mix of the corners, else the point's."""
        if self.scene.shading.mode == "gouraud":
            return self.weights @ self.corner_lit.color
        return self.lit.color[0]

    def light_where(self, i: int) -> np.ndarray:
        """Where a (world-space) light is: xyz / w, or the unit direction towards it."""
        light = self.scene.lights[i]
        assert light.space == "world", "the reference reads world-space lights"
        p = np.asarray(light.position, float)
        return p[:3] / p[3] if p[3] != 0.0 else p[:3] / np.linalg.norm(p[:3])

    def spec_power(self, i: int) -> float:
        """f * max(spec_dot, 0)^Se, from the core's cosines and the side's shininess."""
        if self.lit.n_dot_l[i, 0] <= 0.0:
            return 0.0
        x, s = max(float(self.lit.spec_dot[i, 0]), 0.0), float(self.side.shininess)
        return 1.0 if s == 0.0 else (0.0 if x == 0.0 else x ** s)


# --------------------------------------------------------------------------------------------
# The three ways an explanation is shown, as (label, text, value)
# --------------------------------------------------------------------------------------------


@dataclass
class Line:
    """One line as shown: its name, its formula, its RGB value (printed or exact)."""

    label: str
    text: str
    value: list[Printed] | None = None


def from_rows(rows) -> list[Line]:
    """The rows of :func:`pv112demo.explain.rows` (values exact)."""
    return [Line(r.label, r.text, None if r.value is None else
                 [Printed(float(c), 0.0) for c in np.asarray(r.value, float)[:3]])
            for r in rows]


def from_text(text: str) -> list[Line]:
    """The lines of ``--probe``'s text: a name (a column of at least 18 characters, as wide
    as the longest name needs), the formula, " = (value)"."""
    out = []
    lines = text.splitlines()
    width = next(w for w in range(18, 80)
                 if all(len(line) < w or line[w - 1] == " " for line in lines))
    for line in lines:
        label, rest = line[:width].strip(), line[width:]
        rest = rest.removesuffix("   [left out by [shading] terms]")
        value = None
        m = re.fullmatch(rf"(.*) = {VECTOR}", rest)
        if label in VALUED and label not in ("clamped", "drawn") and m:
            rest, value = m.group(1), vector(m.group(2))
        out.append(Line(label, rest, value))
    return out


def from_window(calls: list[tuple[str, str]]) -> list[Line]:
    """The Explain window's text as drawn: the heading, then a name and a formula per row.

    ``calls``: (ImGui function, text) in the order ``draw_rows`` made them.
    """
    (kind, head), *rest = calls
    assert kind == "text_colored", calls[:3]
    out = [Line("probe", head.replace("\n", " "))]  # the heading wraps between words
    assert len(rest) % 2 == 0, rest
    for (_k1, label), (k2, body) in zip(rest[::2], rest[1::2]):
        assert k2 == "text_wrapped", (label, body)
        label = label.strip()
        body = re.sub(r"   \[off: key \w+\]$", "", body)
        value = None
        m = re.fullmatch(rf"{VECTOR}   (.*)", body)
        if m and label in VALUED:
            value, body = vector(m.group(1)), m.group(2)
        out.append(Line(label, body, value))
    return out


# --------------------------------------------------------------------------------------------
# The checks
# --------------------------------------------------------------------------------------------


def _match(pattern: str, text: str, what: str) -> re.Match:
    m = re.fullmatch(pattern, text)
    assert m, f"{what}: {text!r} does not read as {pattern!r}"
    return m


def angle(text: str, cos: float, what: str) -> None:
    """"12.3 deg" is the angle whose cosine the core computed (math.acos, in degrees)."""
    m = _match(rf"({NUMBER}) deg", text, what)
    want = math.degrees(math.acos(max(-1.0, min(1.0, cos))))
    close(fixed(m.group(1)), want, f"{what}: the angle of cos {cos!r}", slack=1e-9)


def check_value(line: Line, want, what: str, exact: bool) -> None:
    """A row's RGB against the core's (printed to 3 decimals, or exactly in the rows)."""
    assert line.value is not None, f"{what}: no value shown"
    close_vector(line.value, np.asarray(want, float)[:3], what, slack=1e-12 if exact else 1e-9)


def check_rows(lines: list[Line], ref: Reference, exact: bool = False) -> dict[str, int]:
    """Every number of every line against the core and the scene.

    Args:
        lines: The explanation as shown (:func:`from_rows`, :func:`from_text`,
            :func:`from_window`).
        ref: What it must say.
        exact: Whether the values are exact (the rows) or printed (text, window).

    Returns:
        How many numbers were checked, by kind (so that a test can tell it checked some).
    """
    scene, lit = ref.scene, ref.lit
    mode = scene.shading.mode
    counts = {"numbers": 0, "formulas": 0, "angles": 0}
    by_label: dict[str, list[Line]] = {}
    for line in lines:
        by_label.setdefault(line.label, []).append(line)

    def one(label: str) -> Line:
        (line,) = by_label[label]
        return line

    def count(kind: str, n: int = 1) -> None:
        counts[kind] += n

    # --- the probe line: which pixel, mode, side --------------------------------------------
    head = lines[0]
    assert head.label == "probe", head
    if ref.pixel is not None:
        assert head.text.startswith(f"pixel ({ref.pixel[0]}, {ref.pixel[1]}), "), head.text
    side = "back face" if not ref.front else "front face"
    assert f", {side}" in head.text, (head.text, side)
    assert ("two-sided: the back material and the normal turned around" in head.text) \
        == ref.lit_back, head.text
    # --- V, N, E --------------------------------------------------------------------------
    close_vector(vector(_match(rf"point {VECTOR}", one("V").text, "V").group(1)),
                 ref.position, "V")
    normal = _match(rf"normal {VECTOR}( = the triangle's face normal)?", one("N").text, "N")
    close_vector(vector(normal.group(1)), lit.normal[0], "N (the unit normal used)")
    assert bool(normal.group(2)) == (mode == "flat"), one("N").text
    close_vector(vector(_match(rf"towards the eye {VECTOR}", one("E").text, "E").group(1)),
                 lit.E[0], "E")
    count("numbers", 9)
    if mode == "toon":
        _check_toon(one("toon"), ref, exact, count)
    else:
        _check_equation(lines, by_label, ref, exact, count)
    if mode == "gouraud":
        _check_gouraud(by_label, ref, exact, count)
    if ref.drawn is not None:
        m = _match(r"by the GPU: \((\d+), (\d+), (\d+)\); the core's \((\d+), (\d+), (\d+)\), "
                   r"difference \((-?\d+), (-?\d+), (-?\d+)\)", one("drawn").text, "drawn")
        numbers = [int(g) for g in m.groups()]
        assert numbers[:3] == [int(c) for c in ref.drawn[:3]], (numbers, ref.drawn)
        core8 = [int(c) for c in np.round(np.clip(ref.color[:3], 0, 1) * 255)]
        assert numbers[3:6] == core8, (numbers, core8)
        assert numbers[6:] == [a - b for a, b in zip(numbers[:3], core8)], numbers
        count("numbers", 9)
    return counts


def _check_equation(lines, by_label, ref: Reference, exact: bool, count) -> None:
    scene, lit = ref.scene, ref.lit
    side = ref.side
    ka, kd, ks = (np.asarray(getattr(side, n), float)[:3] for n in ("ambient", "diffuse",
                                                                      "specular"))
    (emission,) = by_label["emission"]
    assert emission.text == "Ke"
    check_value(emission, lit.emission[0], "emission", exact)
    (ga,) = by_label["global ambient"]
    m = _match(rf"{VECTOR} \* Ka {VECTOR}", ga.text, "global ambient")
    close_vector(vector(m.group(1)), scene.light_model.ambient[:3], "light model ambient")
    close_vector(vector(m.group(2)), ka, "global ambient's Ka (the side's)")
    check_value(ga, lit.global_ambient[0], "global ambient", exact)
    count("numbers", 9)
    enabled = scene.enabled_lights()
    heads = [k for k, line in enumerate(lines) if line.label.startswith("GL_LIGHT")]
    assert [lines[k].label for k in heads] == [f"GL_LIGHT{i}" for i, _ in enabled]
    if not enabled:
        assert by_label["lights"][0].text == "no light is enabled"
    spec_name = "R.E" if scene.shading.specular == "phong" else "n.H"
    for k, (i, light) in zip(heads, enabled):
        block = {line.label: line for line in lines[k + 1:k + 7]}
        what = f"GL_LIGHT{i}"
        # where
        kind = ("directional spot light" if light.is_directional else "spot light") \
            if light.is_spot else ("directional light" if light.is_directional else
                                   "point light")
        m = _match(rf"{kind} (at|from the direction) {VECTOR}", lines[k].text, what)
        assert m.group(1) == ("from the direction" if light.is_directional else "at")
        close_vector(vector(m.group(2)), ref.light_where(i), f"{what}'s position (xyz / w)")
        count("numbers", 3)
        # attenuation
        att = block["attenuation"].text
        if light.is_directional:
            assert att == "1 (directional: no distance)", att
        else:
            n = NUMBER
            m = _match(rf"d = ({n}): 1 / \(Kc \+ Kl d \+ Kq d\^2\) = 1 / \(({n}) \+ ({n}) \* "
                       rf"({n}) \+ ({n}) \* ({n})\^2\) = ({n})", att, f"{what} attenuation")
            d, k0, k1, d1, k2, d2, r = (significant(g) for g in m.groups())
            assert d1 == d2 == d, att
            close(d, float(lit.distance[i, 0]), f"{what}: d")
            for p, want, name in zip((k0, k1, k2), light.attenuation, ("Kc", "Kl", "Kq")):
                close(p, float(want), f"{what}: {name}")
            close(r, float(lit.attenuation[i, 0]), f"{what}: attenuation")
            # re-evaluated from the printed numbers (each coefficient and d >= 0: the
            # denominator grows with each of them)
            def att_at(a, b, c, x):
                return 1.0 / max(a + b * x + c * x * x, 1e-30)
            lo = att_at(k0.hi, k1.hi, k2.hi, d.hi)
            hi = att_at(max(k0.lo, 0), max(k1.lo, 0), max(k2.lo, 0), max(d.lo, 0))
            formula = (f"{what}: 1 / ({k0.value} + {k1.value} * {d.value} + {k2.value} * "
                       f"{d.value}^2)")
            within(r, lo, hi, formula)
            redone(r, m.group(7), 1.0 / (k0.value + k1.value * d.value
                                         + k2.value * d.value * d.value), formula)
            count("numbers", 5)
            count("formulas")
        # spot
        spot = block["spot"].text
        if not light.is_spot:
            assert spot == "1 (not a spot: cutoff 180)", spot
        else:
            n = NUMBER
            m = _match(rf"-L\.S = ({n}) \(({n} deg) off the axis\) (>=|<) cos\(({n})\) = ({n}): "
                       rf"(.*)", spot, f"{what} spot")
            cos_p, angle_text, cmp, cutoff, cos_cut, verdict = m.groups()
            spot_cos = float(lit.spot_cos[i, 0])
            close(fixed(cos_p), spot_cos, f"{what}: -L.S")
            angle(angle_text, spot_cos, f"{what}: the angle off the spot's axis")
            close(significant(cutoff), light.spot_cutoff, f"{what}: cutoff")
            want_cos = 0.0 if light.spot_cutoff == 90.0 else math.cos(math.radians(
                light.spot_cutoff))
            close(fixed(cos_cut), want_cos, f"{what}: cos(cutoff)")
            inside = spot_cos >= want_cos
            assert cmp == (">=" if inside else "<"), spot
            if inside:
                m = _match(rf"inside: ({n})\^({n}) = ({n})", verdict, f"{what} spot")
                base, exponent, value = (significant(g) for g in m.groups())
                close(base, max(spot_cos, 0.0), f"{what}: max(-L.S, 0)")
                close(exponent, light.spot_exponent, f"{what}: spot exponent")
                close(value, float(lit.spot[i, 0]), f"{what}: spot factor")
                formula = f"{what}: {base.value}^{exponent.value}"
                within(value, *power_interval(base, exponent), formula)
                redone(value, m.group(3), by_hand_power(base.value, exponent.value), formula)
                count("formulas")
            else:
                assert verdict == "outside the cone: 0" and lit.spot[i, 0] == 0.0, verdict
            count("angles")
            count("numbers", 6)
        ia, id_, is_ = (np.asarray(getattr(light, n), float)[:3] for n in ("ambient", "diffuse",
                                                                          "specular"))
        # ambient
        amb = block["ambient"]
        m = _match(rf"Ka \* Ia = {VECTOR} \* {VECTOR}", amb.text, f"{what} ambient")
        pka, pia = vector(m.group(1)), vector(m.group(2))
        close_vector(pka, ka, f"{what}: Ka (the side's)")
        close_vector(pia, ia, f"{what}: Ia")
        check_value(amb, lit.ambient[i, 0], f"{what}: ambient", exact)
        if "ambient" in scene.shading.terms:
            for c in range(3):
                within(amb.value[c], *product_interval(pka[c], pia[c]), f"{what}: Ka * Ia [{c}]")
            count("formulas")
        # diffuse
        dif = block["diffuse"]
        m = _match(rf"max\(n\.L, 0\) \* Kd \* Id: n\.L = ({NUMBER}) \(({NUMBER} deg)\) \* "
                   rf"{VECTOR} \* {VECTOR}", dif.text, f"{what} diffuse")
        n_dot_l = float(lit.n_dot_l[i, 0])
        pndl = fixed(m.group(1))
        close(pndl, n_dot_l, f"{what}: n.L")
        angle(m.group(2), n_dot_l, f"{what}: the angle between N and L")
        pkd, pid = vector(m.group(3)), vector(m.group(4))
        close_vector(pkd, kd, f"{what}: Kd (the side's)")
        close_vector(pid, id_, f"{what}: Id")
        check_value(dif, lit.diffuse[i, 0], f"{what}: diffuse", exact)
        if "diffuse" in scene.shading.terms:
            clamp = Printed(max(pndl.value, 0.0), pndl.half)
            for c in range(3):
                within(dif.value[c], *product_interval(clamp, pkd[c], pid[c]),
                       f"{what}: max(n.L, 0) * Kd * Id [{c}]")
            count("formulas")
        count("angles")
        # specular
        spe = block["specular"]
        if n_dot_l > 0.0:
            name = re.escape(spec_name)
            m = _match(rf"{name} = ({NUMBER}) \(({NUMBER} deg)\), max\({name}, 0\)\^Se = "
                       rf"({NUMBER})\^({NUMBER}) = ({NUMBER}) \* Ks {VECTOR} \* Is {VECTOR}",
                       spe.text, f"{what} specular")
            spec_dot = float(lit.spec_dot[i, 0])
            close(fixed(m.group(1)), spec_dot, f"{what}: {spec_name}")
            angle(m.group(2), spec_dot, f"{what}: the angle of {spec_name}")
            base, se, power = (significant(g) for g in m.group(3, 4, 5))
            close(base, max(spec_dot, 0.0), f"{what}: max({spec_name}, 0)")
            close(se, ref.side.shininess, f"{what}: Se (the side's shininess)")
            close(power, ref.spec_power(i), f"{what}: max({spec_name}, 0)^Se")
            formula = f"{what}: {base.value}^{se.value}"
            within(power, *power_interval(base, se), formula)
            redone(power, m.group(5), by_hand_power(base.value, se.value), formula)
            pks, pis = vector(m.group(6)), vector(m.group(7))
            count("angles")
            count("formulas")
            if "specular" in scene.shading.terms:
                for c in range(3):
                    within(spe.value[c], *product_interval(power, pks[c], pis[c]),
                           f"{what}: specular [{c}]")
        else:
            m = _match(rf"n\.L <= 0: the light is behind, no highlight \(f = 0\) \* Ks {VECTOR} "
                       rf"\* Is {VECTOR}", spe.text, f"{what} specular")
            pks, pis = vector(m.group(1)), vector(m.group(2))
            assert not lit.specular[i, 0].any()
        close_vector(pks, ks, f"{what}: Ks (the side's)")
        close_vector(pis, is_, f"{what}: Is")
        check_value(spe, lit.specular[i, 0], f"{what}: specular", exact)
        # its sum
        total = block["sum"]
        m = _match(rf"attenuation \* spot \* \(ambient \+ diffuse \+ specular\) = ({NUMBER}) \* "
                   rf"({NUMBER}) \* {VECTOR}", total.text, f"{what} sum")
        pa, ps = significant(m.group(1)), significant(m.group(2))
        close(pa, float(lit.attenuation[i, 0]), f"{what}: the sum's attenuation")
        close(ps, float(lit.spot[i, 0]), f"{what}: the sum's spot")
        terms = lit.ambient[i, 0] + lit.diffuse[i, 0] + lit.specular[i, 0]
        pterms = vector(m.group(3))
        close_vector(pterms, terms, f"{what}: ambient + diffuse + specular")
        contribution = lit.attenuation[i, 0] * lit.spot[i, 0] * terms
        check_value(total, contribution, f"{what}: its contribution", exact)
        for c in range(3):
            within(total.value[c], *product_interval(pa, ps, pterms[c]),
                   f"{what}: attenuation * spot * terms [{c}]")
        count("formulas")
        count("numbers", 40)
    (unclamped,) = by_label["sum (unclamped)"]
    close_vector(vector(_match(VECTOR, unclamped.text, "sum (unclamped)").group(1)),
                 lit.unclamped[0], "sum (unclamped)")
    (clamped,) = by_label["clamped"]
    m = _match(rf"to \[0, 1\]: {VECTOR} -> 8-bit \((\d+), (\d+), (\d+)\)(.*)", clamped.text,
               "clamped")
    equation = np.clip(lit.unclamped[0], 0.0, 1.0)
    close_vector(vector(m.group(1)), equation, "clamped")
    assert [int(g) for g in m.group(2, 3, 4)] == [int(c) for c in np.round(equation * 255)]
    assert m.group(5) == ("; what per-fragment shading would draw here"
                          if scene.shading.mode == "gouraud" else ""), m.group(5)
    count("numbers", 9)


def _check_gouraud(by_label, ref: Reference, exact: bool, count) -> None:
    corners = ref.corner_lit.color
    for k in range(3):
        (line,) = by_label[f"v{k}"]
        m = _match(rf"at {VECTOR}, N {VECTOR}: weight ({NUMBER})", line.text, f"v{k}")
        close_vector(vector(m.group(1)), ref.corners[k], f"v{k}: its position")
        close_vector(vector(m.group(2)), ref.corner_normals[k], f"v{k}: its normal")
        close(fixed(m.group(3)), float(ref.weights[k]), f"v{k}: its weight")
        check_value(line, corners[k], f"v{k}: the core's colour of the corner (lit as "
                                      f"{'front' if ref.front else 'back'})", exact)
    (mix,) = by_label["mix"]
    m = _match(r"w0 v0 \+ w1 v1 \+ w2 v2 -> 8-bit \((\d+), (\d+), (\d+)\): the colour GL draws",
               mix.text, "mix")
    want = ref.weights @ corners
    assert [int(g) for g in m.groups()] == [int(c) for c in np.round(np.clip(want[:3], 0, 1)
                                                                   * 255)]
    check_value(mix, want, "mix", exact)
    count("numbers", 3 * 10 + 6)


def _check_toon(line: Line, ref: Reference, exact: bool, count) -> None:
    scene, lit = ref.scene, ref.lit
    i = scene.enabled_lights()[0][0]
    m = _match(rf"intensity = n\.L of GL_LIGHT(\d+) = ({NUMBER}) \(({NUMBER} deg)\): band (\d) "
               rf"of 4 \(0 brightest\); the bands replace the whole equation", line.text, "toon")
    assert int(m.group(1)) == i
    n_dot_l = float(lit.n_dot_l[i, 0])
    close(fixed(m.group(2)), n_dot_l, "toon intensity")
    angle(m.group(3), n_dot_l, "toon: the angle between N and L")
    t0, t1, t2 = scene.shading.toon_thresholds
    band = 0 if n_dot_l > t0 else 1 if n_dot_l > t1 else 2 if n_dot_l > t2 else 3
    assert int(m.group(4)) == band
    check_value(line, scene.shading.toon_colors[band], "toon colour", exact)
    count("numbers", 5)


def check_json(out: dict, ref: Reference) -> int:
    """Each value of ``--probe --json`` against the core; returns how many were checked."""
    lit, scene = ref.lit, ref.scene
    checked = 0

    def same(got, want, what: str, atol: float = 1e-12) -> None:
        nonlocal checked
        want = np.asarray(want, float).reshape(-1)
        got_a = np.asarray(got, float).reshape(-1)
        assert got_a.shape == want.shape and np.allclose(got_a, want, rtol=1e-12, atol=atol), (
            f"JSON {what}: {got} but the core says {want.tolist()}")
        checked += len(want)

    assert out["hit"] is True and out["mode"] == scene.shading.mode
    if ref.pixel is not None:
        assert out["pixel"] == list(ref.pixel)
    same(out["position"], ref.position, "position")
    same(out["normal"], lit.normal[0], "normal")
    assert out["front"] is bool(ref.front)
    same(out["color"], ref.color, "color")
    if ref.drawn is not None:
        assert out["drawn"] == [int(c) for c in ref.drawn[:3]]
    same(out["emission"], lit.emission[0], "emission")
    same(out["global_ambient"], lit.global_ambient[0], "global_ambient")
    enabled = scene.enabled_lights()
    assert [lx["index"] for lx in out["lights"]] == [i for i, _ in enabled]
    for lx, (i, light) in zip(out["lights"], enabled):
        what = f"lights[{i}]"
        for key in ("L", "H", "R", "ambient", "diffuse", "specular"):
            same(lx[key], getattr(lit, key)[i, 0], f"{what}.{key}")
        same(lx["E"], lit.E[0], f"{what}.E")
        for key in ("n_dot_l", "spec_dot", "attenuation", "spot"):
            same(lx[key], getattr(lit, key)[i, 0], f"{what}.{key}")
        if light.is_directional:
            assert lx["distance"] is None, lx["distance"]
        else:
            same(lx["distance"], lit.distance[i, 0], f"{what}.distance")
        same(lx["contribution"], lit.attenuation[i, 0] * lit.spot[i, 0]
             * (lit.ambient[i, 0] + lit.diffuse[i, 0] + lit.specular[i, 0]),
             f"{what}.contribution")
    if scene.shading.mode == "gouraud":
        same(out["weights"], ref.weights, "weights")
        for k, v in enumerate(out["vertices"]):
            same(v["position"], ref.corners[k], f"vertices[{k}].position")
            same(v["normal"], ref.corner_normals[k], f"vertices[{k}].normal")
            same(v["color"], ref.corner_lit.color[k], f"vertices[{k}].color")
    return checked
