"""`vehicle-mbs info`: what a scenario resolves to (vehicle, yaw damper, wheel-rail contact and creep
law, track excitation, operating point, layout)."""

from ..layout import build_layout


def add_arguments(parser):
    pass


def excitation(scenario) -> str:
    """The track excitation of a time-domain run in words; 'none' if there is neither a design
    track (curves), an irregularity nor an initial kick (such a run stays at rest)."""
    tr = scenario.track
    parts = []
    if tr.design:
        parts.append(f"design track {tr.design}")
    elif any(sec.kind != "straight" for sec in tr.sections):
        parts.append(f"design track of {len(tr.sections)} sections")
    if tr.irregularity == "sinusoid" and tr.amplitude > 0:
        parts.append(f"sinusoid {tr.amplitude * 1e3:g} mm, {tr.wavelength:g} m")
    elif tr.irregularity == "file":
        parts.append(f"measured irregularity {tr.file}")
    elif tr.irregularity not in ("none", "sinusoid"):
        parts.append(f"{tr.irregularity} spectrum, seed {tr.seed}, {tr.f_min:g}-{tr.f_max:g} Hz")
    if tr.kick != 0:
        parts.append(f"kick {tr.kick * 1e3:g} mm")
    return ", ".join(parts) or "none"


def run(args, scenario) -> dict:
    p = scenario.vehicle.params
    layout = build_layout(p, scenario.yaw_damper.model)
    yd, wr = scenario.yaw_damper, scenario.wheel_rail
    contact = ({"model": "profiles", "wheel_profile": wr.wheel_profile, "rail_profile": wr.rail_profile,
                "gauge_m": wr.gauge, "rail_inclination": wr.rail_inclination, "friction": wr.friction}
               if wr.contact == "profiles" else {"model": "conicity", "conicity": wr.conicity})
    return {
        "title": scenario.title,
        "source": scenario.source,
        "vehicle": scenario.vehicle.name,
        "topology": p.topology,
        "yaw_damper": {"model": yd.model, "k_series_kN_per_mm": yd.k_series / 1e6, "c_kN_s_per_m": yd.c / 1e3, "b_kg": yd.b},
        "contact": contact,
        "creep": wr.creep,
        "conicity": wr.conicity,
        "excitation": excitation(scenario),
        "speed_kmh": scenario.run.speed * 3.6,
        "duration_s": scenario.run.duration,
        "integrator": scenario.run.integrator,
        "n_dof": layout.n,
        "n_states": layout.n_states,
        "dofs": list(layout.dofs),
        "internal_states": list(layout.internal),
    }


def render(r: dict) -> str:
    yd, c = r["yaw_damper"], r["contact"]
    if c["model"] == "profiles":
        contact = (f"real profiles {c['wheel_profile']} on {c['rail_profile']}, gauge {c['gauge_m'] * 1e3:g} mm, "
                   f"inclination {c['rail_inclination']:g}, friction {c['friction']:g}")
    else:
        contact = f"conicity {c['conicity']:g} (linear geometry)"
    note = "  note         no excitation (no irregularity, no kick): a time-domain run stays at rest" if r["excitation"] == "none" else None
    lines = [
        f"{r['title'] or r['source']}",
        f"  source       {r['source']}",
        f"  vehicle      {r['vehicle']} ({r['topology']}), {r['n_dof']} DOFs + {len(r['internal_states'])} Maxwell states",
        f"  yaw damper   {yd['model']}: k = {yd['k_series_kN_per_mm']:g} kN/mm, c = {yd['c_kN_s_per_m']:g} kN*s/m, b = {yd['b_kg']:g} kg",
        f"  wheel-rail   {contact}; creep law {r['creep']}",
        f"  excitation   {r['excitation']}",
        f"  run          {r['speed_kmh']:g} km/h for {r['duration_s']:g} s ({r['integrator']})",
    ]
    return "\n".join(lines + ([note] if note else []))
