"""`vehicle-mbs sweep SCENARIO --axis KEY=V1,V2 [--seeds N] -o FILE.nc`: acceptance runs of the 3-D
vehicle over a grid of scenario values, into one labelled netCDF dataset (vehicle_mbs.acceptance_sweep)."""

from pathlib import Path

from ..errors import ScenarioError
from ..io import check_output

SUFFIXES = (".nc", ".h5")


def add_arguments(parser):
    parser.add_argument("--axis", action="append", default=[], metavar="SECTION.KEY=V1,V2,...",
                        help="a sweep axis: any scenario key and its values, typed as with --set (repeatable), e.g. --axis run.speed='160 km/h,200 km/h'")
    parser.add_argument("--seeds", type=int, metavar="N", help="the axis track.seed = 1..N (percentiles over the seeds in the dataset)")
    parser.add_argument("-o", "--output", metavar="FILE.nc", help="the dataset (default: OUTPUT_DIR/<scenario name>_sweep.nc); "
                        "an existing output of the same sweep is resumed")
    parser.add_argument("--workers", type=int, default=2, help="local processes (default: %(default)s; 1 = this process)")
    parser.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="run on a Dask distributed cluster instead of the local pool")


def check(args, scenario):
    from ..acceptance_sweep import check_runs, definition, load_existing, parse_axes

    if args.workers < 1:
        raise ScenarioError(f"{args.workers} is not allowed; allowed: >= 1", key="--workers")
    if args.scheduler is not None and not args.scheduler.startswith("tcp://"):
        raise ScenarioError(f"{args.scheduler!r} is not allowed; allowed: tcp://HOST:PORT", key="--scheduler")
    name = Path(scenario.source).stem if scenario.source.endswith(".toml") else scenario.vehicle.name
    key = "--output" if args.output else "output.directory"
    args.output = Path(args.output) if args.output else Path(scenario.output.directory) / f"{name}_sweep.nc"
    check_output(args.output, key, SUFFIXES)
    args.axes = parse_axes(args.axis, args.scenario, args.set, args.seeds)
    args.n_runs = check_runs(args.scenario, args.set, args.axes)
    load_existing(args.output, definition(args.scenario, args.set, args.axes))  # another sweep's file is refused now


def run(args, scenario) -> dict:
    from ..acceptance_sweep import run_sweep

    out = run_sweep(args.scenario, args.set, args.axes, args.output, args.scheduler, args.workers, progress=not args.no_progress)
    out["axes"] = {a.dim: list(a.labels) for a in args.axes}
    if out["failed"] or out["file"] is None:
        out["_exit_status"] = 1
    return out


def render(r: dict) -> str:
    axes = " x ".join(f"{d} ({len(v)})" for d, v in r["axes"].items())
    where = f"Dask scheduler {r['scheduler']}" if r["scheduler"] else f"{r['workers']} local worker{'s' if r['workers'] != 1 else ''}"
    lines = [f"sweep of {r['runs']} runs over {axes}: {r['ran']} run on {where} in {r['wall_time_s']:.1f} s, "
             f"{r['skipped']} already done",
             f"  complete {r['complete']}, diverged {r['diverged']}, failed {r['failed']}" + (f" ({r['message']})" if r["message"] else "")]
    lines.append(f"  dataset  {r['file']}" if r["file"] else "  dataset  none written: every run failed")
    return "\n".join(lines)
