"""`vehicle-mbs crosscheck`: the 3-D multibody vehicle's linearisation against the eigen model.

--physics paper (default): the 3-D model reduced to the paper's assumptions; its lateral
eigenvalues must equal the eigen model's (exit 1 if worse than --tolerance or hunting MAC < 0.999).
--physics full: hunting eigenvalue and linear critical speed with each effect the paper leaves out
switched on alone, then all (vehicle_mbs.multibody.crosscheck.TERMS).

With a vehicle file ([vehicle] file) the 3-D model is built from the file and the eigen model from
the parameter set (vehicle.preset): --physics paper then tells whether the file is the preset's
vehicle (an edited file fails, with the size of the difference); the file must keep the preset's
body and yaw damper names and be left-right symmetric (checked before any computation).
"""

from __future__ import annotations

import math

from ..errors import ScenarioError
from ..multibody.physics import PHYSICS


def add_arguments(parser) -> None:
    parser.add_argument("--physics", choices=tuple(PHYSICS), default="paper",
                        help="paper: agreement under the paper's assumptions; full: term-by-term effect of what they leave out")
    parser.add_argument("--tolerance", type=float, default=1e-6,
                        help="largest allowed relative eigenvalue difference [-] with --physics paper (default: %(default)g)")


def check(args, scenario):
    if not 0.0 < args.tolerance < math.inf:
        raise ScenarioError(f"{args.tolerance!r} is not allowed; allowed: a relative difference > 0", key="--tolerance")
    from ..multibody.crosscheck import check_comparable

    check_comparable(scenario)


def run(args, scenario) -> dict:
    from ..multibody.crosscheck import crosscheck_paper, physics_terms

    if args.physics == "full":
        return physics_terms(scenario)
    result = crosscheck_paper(scenario, tolerance=args.tolerance)
    result["_exit_status"] = 0 if result["passed"] else 1
    return result


def render(r: dict) -> str:
    if "terms" in r:
        lines = [f"3-D multibody model at {r['speed_m_per_s'] * 3.6:g} km/h: hunting mode and linear critical speed",
                 f"  {'physics':70s} {'f [Hz]':>7s} {'zeta':>8s} {'V_crit [km/h]':>14s} {'dV [km/h]':>10s}"]
        for t in r["terms"]:
            f = "-" if t["hunting_frequency_hz"] is None else f"{t['hunting_frequency_hz']:.3f}"
            z = "-" if t["hunting_zeta"] is None else f"{t['hunting_zeta']:+.4f}"
            v = "stable" if t["critical_speed_kmh"] is None else f"{t['critical_speed_kmh']:.1f}"
            dv = "" if t["delta_critical_speed_kmh"] is None else f"{t['delta_critical_speed_kmh']:+.1f}"
            lines.append(f"  {t['term']:70s} {f:>7s} {z:>8s} {v:>14s} {dv:>10s}")
        lines.append("  zeta = Re(s)/|s|, negative = stable")
        return "\n".join(lines)
    lines = [
        f"3-D multibody model (paper's assumptions) vs eigen model at {r['speed_m_per_s'] * 3.6:g} km/h: "
        f"{r['n_lateral_eigenvalues']} lateral eigenvalues, {r['n_compared_below_20_hz']} below 20 Hz",
        f"  max relative difference  {r['max_relative_difference']:.3e} (tolerance {r['tolerance']:g}); all modes {r['max_relative_difference_all']:.3e}",
        f"  lateral-vertical coupling of the linearisation {r['lateral_vertical_coupling']:.1e} (0 for a symmetric vehicle)",
    ]
    if r["hunting_mac"] is None:
        lines.append("  hunting mode             none found by the eigen model")
    else:
        lines.append(f"  hunting mode             relative difference {r['hunting_relative_difference']:.3e}, MAC {r['hunting_mac']:.9f} (min {r['min_hunting_mac']})")
    lines.append("  PASSED" if r["passed"] else "  FAILED")
    return "\n".join(lines)
