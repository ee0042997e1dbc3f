"""Track design geometry: straights, clothoid transitions, circular curves and cant, as functions of
the design distance s [m] (pure geometry, no dynamics).

The design is a chain of segments over which the curvature kappa [1/m] (positive: curving to the left)
and the cant e [m] (the rail height difference over multibody.track.RAIL_SPACING, positive: the right
rail higher, as on a left-hand curve) vary linearly; a clothoid is the segment with linear curvature.
The heading psi(s) = integral of kappa is piecewise quadratic and evaluated exactly; the centre line
X(s), Y(s) = integral of (cos psi, sin psi) by 5-point Gauss-Legendre quadrature on every sample
interval split at the segment ends (error below 1e-12 m on a 0.05 m grid). Before s = 0 and after
the end the design continues with its first and last curvature and cant. s = 0 is at the origin,
heading 0 (along x).

Two inputs, both validated with the key, the value and what is allowed (ScenarioError):
- scenario sections ([[track.sections]]): kind = 'straight' (length), 'transition' (length: curvature
  and cant change linearly from the section before to the section after; a straight at either end
  of the list) or 'curve' (length, radius, direction 'left' or 'right', cant >= 0, raised on the
  outer rail);
- a design file (CSV with the header `distance [m], curvature [1/m], cant [mm]` (any length units in
  the brackets), or TOML with [[point]] tables of distance, curvature, cant as strings with units):
  points in order of distance, linear in between; a repeated distance is a step.
"""

from __future__ import annotations

import csv
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ScenarioError
from ..units import parse_quantity

#: Section kinds and the keys each takes (all required).
SECTION_KINDS = {"straight": ("length",), "transition": ("length",), "curve": ("length", "radius", "direction", "cant")}
DIRECTIONS = {"left": 1.0, "right": -1.0}
#: Largest cant [m] accepted (a fifth of the rail spacing: 300 mm; lines are built to 150 ... 200 mm).
MAX_CANT = 0.3
COLUMNS = ("distance", "curvature", "cant")
COLUMN_UNITS = {"distance": "m", "curvature": "1/m", "cant": "m"}
_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(5)


@dataclass(frozen=True)
class Section:
    """One scenario section: kind, length [m], radius [m] (curve; inf otherwise), direction (+1 left,
    -1 right, 0 for straights and transitions), cant [m] (>= 0, on the outer rail)."""

    kind: str
    length: float
    radius: float = math.inf
    direction: float = 0.0
    cant: float = 0.0


@dataclass(frozen=True)
class Design:
    """Breakpoints s [m] (non-decreasing) with curvature kappa [1/m] and signed cant e [m] at each,
    linear in between (see module docstring)."""

    s: np.ndarray
    kappa: np.ndarray
    cant: np.ndarray

    @property
    def length(self) -> float:
        return float(self.s[-1] - self.s[0])

    def _segment(self, s):
        s = np.asarray(s, dtype=float)
        i = np.clip(np.searchsorted(self.s, s, side="right") - 1, 0, len(self.s) - 2)
        return s, i

    def _linear(self, values, s):
        s, i = self._segment(s)
        L = self.s[i + 1] - self.s[i]
        u = np.where(L > 0, (s - self.s[i]) / np.where(L > 0, L, 1.0), 0.0)
        out = values[i] + np.clip(u, 0.0, 1.0) * (values[i + 1] - values[i])
        return np.where(s < self.s[0], values[0], np.where(s >= self.s[-1], values[-1], out))

    def curvature_at(self, s) -> np.ndarray:
        """Curvature [1/m] at s [m] (positive: to the left)."""
        return self._linear(self.kappa, s)

    def cant_at(self, s) -> np.ndarray:
        """Signed cant [m] at s [m] (positive: the right rail higher)."""
        return self._linear(self.cant, s)

    def heading_at(self, s) -> np.ndarray:
        """Design heading [rad] at s [m]: the exact integral of the curvature from s = 0."""
        return self._heading(s) - self._heading(0.0)

    def _heading(self, s):
        ds = np.diff(self.s)
        start = np.concatenate([[0.0], np.cumsum(0.5 * (self.kappa[:-1] + self.kappa[1:]) * ds)])
        s, i = self._segment(s)
        L = ds[i]
        e = np.clip(s - self.s[i], 0.0, L)
        slope = np.where(L > 0, (self.kappa[i + 1] - self.kappa[i]) / np.where(L > 0, L, 1.0), 0.0)
        h = start[i] + self.kappa[i] * e + 0.5 * slope * e * e
        before = np.minimum(s - self.s[0], 0.0) * self.kappa[0]
        after = np.maximum(s - self.s[-1], 0.0) * self.kappa[-1]
        return h + np.where(s < self.s[0], before, 0.0) + np.where(s > self.s[-1], after, 0.0)

    def centre_line(self, s) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """X, Y [m] and heading [rad] of the centre line at increasing distances s [m] (X = Y = 0 and
        heading 0 at s = 0)."""
        s = np.asarray(s, dtype=float)
        low, high = min(s[0], 0.0), max(s[-1], 0.0)
        grid = np.unique(np.concatenate([s, self.s[(self.s > low) & (self.s < high)], [0.0]]))
        a, b = grid[:-1], grid[1:]
        mid, half = 0.5 * (a + b), 0.5 * (b - a)
        h = self.heading_at(mid[:, None] + half[:, None] * _GAUSS_X[None, :])
        X = np.concatenate([[0.0], np.cumsum((half[:, None] * _GAUSS_W * np.cos(h)).sum(axis=1))])
        Y = np.concatenate([[0.0], np.cumsum((half[:, None] * _GAUSS_W * np.sin(h)).sum(axis=1))])
        j = int(np.searchsorted(grid, 0.0))
        X, Y = X - X[j], Y - Y[j]
        keep = np.searchsorted(grid, s)
        return X[keep], Y[keep], self.heading_at(s)


def from_sections(sections) -> Design:
    """The design of validated `Section`s (`parse_sections`), from s = 0."""
    points = []  # (s, kappa, cant) at each section end; None values of transitions filled below
    s = 0.0
    values = []
    for sec in sections:
        if sec.kind == "straight":
            values.append((0.0, 0.0))
        elif sec.kind == "curve":
            values.append((sec.direction / sec.radius, sec.direction * sec.cant))
        else:
            values.append(None)
    for k, sec in enumerate(sections):
        if values[k] is None:
            before = next((values[j] for j in range(k - 1, -1, -1) if values[j] is not None), (0.0, 0.0))
            after = next((values[j] for j in range(k + 1, len(values)) if values[j] is not None), (0.0, 0.0))
        else:
            before = after = values[k]
        points.append((s, *before))
        s += sec.length
        points.append((s, *after))
    p = np.array(points)
    return Design(p[:, 0], p[:, 1], p[:, 2])


def parse_sections(items, source: str | None = None, key: str = "track.sections") -> tuple[Section, ...]:
    """Validate a list of section tables (strings with units) into Sections."""
    if not isinstance(items, (list, tuple)) or not all(isinstance(x, (dict, Section)) for x in items):
        raise ScenarioError(f"{items!r} is not allowed; allowed: a list of tables [[track.sections]]", source, key)
    out = []
    for n, item in enumerate(items):
        if isinstance(item, Section):  # already validated (a scenario's own value)
            out.append(item)
            continue
        where = f"{key}[{n}]"
        kind = item.get("kind")
        if kind not in SECTION_KINDS:
            raise ScenarioError(f"{kind!r} is not allowed; allowed: one of {', '.join(map(repr, SECTION_KINDS))}", source, f"{where}.kind")
        keys = SECTION_KINDS[kind]
        for k in item:
            if k != "kind" and k not in keys:
                raise ScenarioError(f"unknown key for a {kind}; allowed: kind, {', '.join(keys)}", source, f"{where}.{k}")
        missing = [k for k in keys if k not in item]
        if missing:
            raise ScenarioError(f"missing; a {kind} needs {', '.join(keys)}", source, f"{where}.{missing[0]}")
        length = _positive(item["length"], "m", source, f"{where}.length")
        if kind != "curve":
            out.append(Section(kind, length))
            continue
        radius = _positive(item["radius"], "m", source, f"{where}.radius")
        direction = item["direction"]
        if direction not in DIRECTIONS:
            raise ScenarioError(f"{direction!r} is not allowed; allowed: 'left' or 'right'", source, f"{where}.direction")
        cant = parse_quantity(item["cant"], "m", f"{where}.cant", source, require_unit=True)
        if not 0.0 <= cant <= MAX_CANT:
            raise ScenarioError(f"{item['cant']!r} is out of range; allowed: 0 ... {MAX_CANT * 1e3:g} mm", source, f"{where}.cant")
        out.append(Section(kind, length, radius, DIRECTIONS[direction], cant))
    return tuple(out)


def _positive(value, unit, source, key) -> float:
    x = parse_quantity(value, unit, key, source, require_unit=True)
    if not 0.0 < x < math.inf:
        raise ScenarioError(f"{value!r} is out of range; allowed: a finite {'length' if unit == 'm' else 'value'} > 0 {unit}", source, key)
    return x


def from_scenario(track) -> Design | None:
    """The design of a scenario's [track] section (sections or design file; None: straight)."""
    if track.design:
        return read_design(track.design)
    return from_sections(track.sections) if track.sections else None


def read_design(path, key: str = "track.design", source: str | None = None) -> Design:
    """A design file (CSV or TOML, module docstring); errors name `key` in `source`."""
    path = Path(path)
    where = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ScenarioError(f"{where!r} cannot be read ({exc.strerror}); allowed: a readable CSV or TOML design file", source, key) from None
    if path.suffix.lower() == ".toml":
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise ScenarioError(f"not valid TOML ({exc})", where, key) from None
        points = data.get("point")
        if not isinstance(points, list) or len(points) < 2:
            raise ScenarioError("needs at least two [[point]] tables with distance, curvature, cant", where, "point")
        rows = []
        for n, p in enumerate(points):
            for k in p:
                if k not in COLUMNS:
                    raise ScenarioError(f"unknown key; allowed: {', '.join(COLUMNS)}", where, f"point[{n}].{k}")
            missing = [c for c in COLUMNS if c not in p]
            if missing:
                raise ScenarioError(f"missing; a point needs {', '.join(COLUMNS)}", where, f"point[{n}].{missing[0]}")
            rows.append([parse_quantity(p[c], COLUMN_UNITS[c], f"point[{n}].{c}", where, require_unit=True) for c in COLUMNS])
    elif path.suffix.lower() == ".csv":
        lines = list(csv.reader(text.splitlines()))
        header = [h.strip() for h in lines[0]] if lines else []
        units = []
        for c, h in zip(COLUMNS, header):
            name, _, unit = h.partition("[")
            if name.strip() != c or not unit.endswith("]"):
                raise ScenarioError(f"header {header!r} is not allowed; allowed: distance [m], curvature [1/m], cant [mm]", where, "header")
            units.append(unit[:-1].strip())
        if len(header) != 3:
            raise ScenarioError(f"header {header!r} is not allowed; allowed: distance [m], curvature [1/m], cant [mm]", where, "header")
        rows = []
        for n, line in enumerate(lines[1:], start=2):
            if not line or not "".join(line).strip():
                continue
            if len(line) != 3:
                raise ScenarioError(f"{','.join(line)!r} has {len(line)} columns; allowed: 3 (distance, curvature, cant)", where, f"line {n}")
            rows.append([parse_quantity(f"{v.strip()} {u}", COLUMN_UNITS[c], f"line {n}.{c}", where) for v, u, c in zip(line, units, COLUMNS)])
        if len(rows) < 2:
            raise ScenarioError("needs at least two rows of distance, curvature, cant", where, "rows")
    else:
        raise ScenarioError(f"{where!r} is not allowed; allowed: a file name ending in .csv or .toml", source, key)
    p = np.array(rows, dtype=float)
    if not np.all(np.isfinite(p)):
        raise ScenarioError("non-finite value; allowed: finite distance, curvature, cant", where, "rows")
    bad = np.flatnonzero(np.diff(p[:, 0]) < 0)
    if bad.size:
        raise ScenarioError(f"distance {p[bad[0] + 1, 0]:g} m after {p[bad[0], 0]:g} m; allowed: non-decreasing distances", where, "distance")
    if np.abs(p[:, 2]).max() > MAX_CANT:
        raise ScenarioError(f"cant {np.abs(p[:, 2]).max() * 1e3:g} mm is out of range; allowed: |cant| <= {MAX_CANT * 1e3:g} mm", where, "cant")
    return Design(p[:, 0], p[:, 1], p[:, 2])


def curve(radius: float, cant: float, direction: float = 1.0, run_in: float = 50.0, transition: float = 100.0,
          length: float = 300.0) -> Design:
    """Straight run-in [m], clothoid transition [m] and circular curve of `radius` [m] and `cant` [m]
    over `length` [m], to the left (direction +1) or right (-1)."""
    return from_sections((Section("straight", run_in), Section("transition", transition),
                          Section("curve", length, radius, direction, cant)))
