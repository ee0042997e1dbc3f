"""Vehicle description files: TOML `format = 1` (docs/vehicle-description.md).

    format = 1
    name = "type2"
    reference_body = "carbody"
    [[body]]      name, mass, inertia = [Ixx, Iyy, Izz] (+ products = [Ixy, Ixz, Iyz]), cg = [x, y, z],
                  free = ["x", "y", ...] (default all), joint_to = "track" | body, source
    [[element]]   name, kind, bodies = [a, b], point = [x, y, z] (both ends) or point_a / point_b,
                  the kind's parameters (vehicle_mbs.vehicle.description.ELEMENT_KINDS), source
    [[wheelset]]  body, r0, l0, spin_inertia, f_xi, f_eta, source

Numbers are SI; strings carry units ("60 kN/mm"). `write` gives every dimensioned value with its
SI unit and every value's source.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

from ..errors import ScenarioError
from ..units import parse_quantity
from .description import ELEMENT_KINDS, FORMAT, MOTIONS, TRACK, VECTOR_PARAMETERS, Body, Element, VehicleDescription, Wheelset, element_parameters

BODY_KEYS = ("name", "mass", "inertia", "products", "cg", "free", "joint_to", "role", "source")
WHEELSET_KEYS = ("body", "r0", "l0", "spin_inertia", "f_xi", "f_eta", "source")
TOP_KEYS = ("format", "name", "description", "reference_body", "body", "element", "wheelset")


def read(path) -> VehicleDescription:
    """Read and validate a vehicle file; ScenarioError names the file, the key and the value."""
    path = Path(path)
    src = str(path)
    try:
        text = path.read_bytes().decode("utf-8")
    except OSError as e:
        raise ScenarioError(f"cannot read the vehicle file: {e.strerror}", src, "vehicle.file") from None
    except UnicodeDecodeError:
        raise ScenarioError("not a UTF-8 text file", src, "vehicle.file") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ScenarioError(f"malformed TOML: {e}", src) from None
    return parse(data, src)


def parse(data: dict, src: str) -> VehicleDescription:
    for key in data:
        if key not in TOP_KEYS:
            raise ScenarioError(f"unknown key; allowed: {', '.join(TOP_KEYS)}", src, key)
    if data.get("format") != FORMAT:
        raise ScenarioError(f"format = {data.get('format')!r} is not supported; allowed: format = {FORMAT}", src, "format")
    sources = {}
    bodies = []
    for k, b in enumerate(_tables(data, "body", src)):
        key = f"body[{k}]"
        _known(b, BODY_KEYS, src, key)
        name = _required(b, "name", src, key)
        key = f"body.{name}"
        inertia = _vec(b.get("inertia", [0, 0, 0]), "kg*m^2", src, f"{key}.inertia")
        products = _vec(b.get("products", [0, 0, 0]), "kg*m^2", src, f"{key}.products")
        free = b.get("free", list(MOTIONS))
        if isinstance(free, str):
            free = list(MOTIONS) if free == "all" else [free]
        bodies.append(Body(name, _num(_required(b, "mass", src, key), "kg", src, f"{key}.mass"), tuple(inertia) + tuple(products),
                           tuple(_vec(_required(b, "cg", src, key), "m", src, f"{key}.cg")), tuple(free), b.get("joint_to", TRACK),
                           b.get("role", "")))
        if "source" in b:
            sources[key] = b["source"]
    elements = []
    for k, e in enumerate(_tables(data, "element", src)):
        name = _required(e, "name", src, f"element[{k}]")
        key = f"element.{name}"
        kind = _required(e, "kind", src, key)
        if kind not in ELEMENT_KINDS:
            raise ScenarioError(f"{kind!r} is not an element kind; allowed: {', '.join(ELEMENT_KINDS)}", src, f"{key}.kind")
        ends = _required(e, "bodies", src, key)
        if not isinstance(ends, list) or len(ends) != 2 or not all(isinstance(x, str) for x in ends):
            raise ScenarioError(f"{ends!r} must be two body names [a, b]", src, f"{key}.bodies")
        if "point" in e and ("point_a" in e or "point_b" in e):
            raise ScenarioError("give either point or point_a and point_b", src, f"{key}.point")
        pa = e.get("point", e.get("point_a"))
        pb = e.get("point", e.get("point_b"))
        if pa is None or pb is None:
            raise ScenarioError("needs point (both ends) or point_a and point_b", src, key)
        given = {p: v for p, v in e.items() if p not in ("name", "kind", "bodies", "point", "point_a", "point_b", "source")}
        params = element_parameters(kind, given, src, key)
        elements.append(Element(name, kind, ends[0], ends[1], tuple(_vec(pa, "m", src, f"{key}.point")), tuple(_vec(pb, "m", src, f"{key}.point")), params))
        if "source" in e:
            sources[key] = e["source"]
    wheelsets = []
    for k, w in enumerate(_tables(data, "wheelset", src)):
        key = f"wheelset[{k}]"
        _known(w, WHEELSET_KEYS, src, key)
        body = _required(w, "body", src, key)
        key = f"wheelset.{body}"
        units = {"r0": "m", "l0": "m", "spin_inertia": "kg*m^2", "f_xi": "N", "f_eta": "N"}
        values = {f: _num(_required(w, f, src, key), u, src, f"{key}.{f}") for f, u in units.items()}
        wheelsets.append(Wheelset(body, **values))
        if "source" in w:
            sources[key] = w["source"]
    d = VehicleDescription(str(data.get("name", Path(src).stem)), tuple(bodies), tuple(elements), tuple(wheelsets),
                           str(data.get("reference_body", bodies[0].name if bodies else "")), str(data.get("description", "")),
                           sources, src)
    return d.validate()


def dumps(d: VehicleDescription) -> str:
    """The TOML text of `d` (SI values with units, sources as `source` keys)."""
    out = [f"# Vehicle description (vehicle_mbs, format {FORMAT}); values in SI with units, each with its source.",
           f"format = {FORMAT}", f"name = {_q(d.name)}", f"description = {_q(d.description)}", f"reference_body = {_q(d.reference_body)}", ""]
    for b in d.bodies:
        out += ["[[body]]", f"name = {_q(b.name)}", f"mass = {_u(b.mass, 'kg')}",
                f"inertia = [{', '.join(_u(v, 'kg*m^2') for v in b.inertia[:3])}]"]
        if any(b.inertia[3:]):
            out.append(f"products = [{', '.join(_u(v, 'kg*m^2') for v in b.inertia[3:])}]")
        out += [f"cg = [{', '.join(_u(v, 'm') for v in b.cg)}]", f"free = [{', '.join(_q(m) for m in b.free)}]",
                f"joint_to = {_q(b.joint_to)}"]
        if b.role:
            out.append(f"role = {_q(b.role)}")
        out += _source(d, f"body.{b.name}") + [""]
    for e in d.elements:
        out += ["[[element]]", f"name = {_q(e.name)}", f"kind = {_q(e.kind)}", f"bodies = [{_q(e.a)}, {_q(e.b)}]"]
        if e.point_a == e.point_b:
            out.append(f"point = [{', '.join(_u(v, 'm') for v in e.point_a)}]")
        else:
            out += [f"point_a = [{', '.join(_u(v, 'm') for v in e.point_a)}]", f"point_b = [{', '.join(_u(v, 'm') for v in e.point_b)}]"]
        required, optional = ELEMENT_KINDS[e.kind]
        for name in [n for n in (*required, *optional) if n in e.params]:  # the kind's order, whatever built the element
            value = e.params[name]
            unit = required[name] if name in required else optional[name][0]
            if name == "model":
                out.append(f"model = {_q(value)}")
            elif name == "axis":
                out.append(f"axis = [{', '.join(repr(float(v)) for v in value)}]")
            elif (e.kind, name) in VECTOR_PARAMETERS:
                out.append(f"{name} = [{', '.join(_u(v, unit) for v in value)}]")
            else:
                out.append(f"{name} = {_u(value, unit)}")
        out += _source(d, f"element.{e.name}") + [""]
    for w in d.wheelsets:
        out += ["[[wheelset]]", f"body = {_q(w.body)}", f"r0 = {_u(w.r0, 'm')}", f"l0 = {_u(w.l0, 'm')}",
                f"spin_inertia = {_u(w.spin_inertia, 'kg*m^2')}", f"f_xi = {_u(w.f_xi, 'N')}", f"f_eta = {_u(w.f_eta, 'N')}"]
        out += _source(d, f"wheelset.{w.body}") + [""]
    return "\n".join(out)


def _source(d, key):
    s = d.sources.get(key)
    return [f"source = {_q(s)}"] if s else []


def _q(text) -> str:
    return '"' + str(text).replace("\\", "\\\\").replace('"', '\\"') + '"'


def _u(value: float, unit: str) -> str:
    if math.isinf(value):
        return '"inf"'
    if not unit:
        return repr(float(value))
    return _q(f"{float(value):.15g} {unit}")


def _tables(data, name, src):
    items = data.get(name, [])
    if not isinstance(items, list) or not all(isinstance(x, dict) for x in items):
        raise ScenarioError(f"must be an array of tables [[{name}]]", src, name)
    return items


def _known(table, allowed, src, key):
    for k in table:
        if k not in allowed:
            raise ScenarioError(f"unknown key; allowed: {', '.join(allowed)}", src, f"{key}.{k}")


def _required(table, name, src, key):
    if name not in table:
        raise ScenarioError(f"missing {name!r}", src, key)
    return table[name]


def _num(value, unit, src, key) -> float:
    return parse_quantity(value, unit, key, src)


def _vec(value, unit, src, key) -> list:
    if not isinstance(value, list) or len(value) != 3:
        raise ScenarioError(f"{value!r} must be a list of 3 values [{unit}]", src, key)
    return [parse_quantity(v, unit, key, src) for v in value]
