"""`vehicle-mbs critical-speed`: lowest speed at which a mode below max_frequency reaches zeta = 0,
from the eigen model or from time histories (growth of the response to a kick), next to each other."""

from ..linear.assembly import LinearModel
from ..linear.stability import critical_speed


def add_arguments(parser):
    parser.add_argument("--method", choices=["eigen", "time-domain"], default="eigen",
                        help="eigen: linear model (default); time-domain: growth rate of kicked runs of the 3-D vehicle "
                             "under the paper's assumptions (its linearisation is the eigen model), bracketed")
    parser.add_argument("--excitation", choices=["kick", "track"], default="kick", help="time-domain excitation (default: %(default)s)")


def check(args, scenario):
    """The time-domain method runs Exudyn: check what its runs need (run.check_time_domain)."""
    if args.method == "time-domain":
        from .run import check_time_domain

        check_time_domain(scenario)


def run(args, scenario) -> dict:
    st = scenario.stability
    eig = critical_speed(LinearModel.from_scenario(scenario), st.speed_min, st.speed_max, st.max_frequency).as_dict()
    if args.method == "eigen":
        return {"method": "eigen", "conicity": scenario.wheel_rail.conicity, **eig}
    from ..analysis.growth import critical_speed_time_domain

    td = critical_speed_time_domain(scenario, st.speed_min, st.speed_max, excitation=args.excitation).as_dict()
    return {"method": "time-domain", "conicity": scenario.wheel_rail.conicity, **td, "eigen": eig}


def render(r: dict) -> str:
    def line(d, name):
        if d["critical_speed_kmh"] is None:
            return f"{name}: stable up to {d['searched_up_to_kmh']:.0f} km/h"
        return f"{name}: critical speed {d['critical_speed_kmh']:.1f} km/h at {d['frequency_hz']:.2f} Hz" + (f", {d['mode']}" if d.get("mode") else "")

    text = line(r, r["method"]) + f" (conicity {r['conicity']:g})"
    return text + ("\n" + line(r["eigen"], "eigen") if "eigen" in r else "")
