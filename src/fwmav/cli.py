"""The ``fwmav`` command line: ``simulate``, ``reproduce``, ``check``, ``sweep`` and ``list``.

Errors in input (unknown scenario or vehicle, malformed TOML, a non-positive-definite
inertia, a negative gain, …) end with one message on stderr and exit code 2.
"""
import argparse
import os
import sys
import time
from pathlib import Path

from tqdm import tqdm

from .errors import ConfigError

EXIT_INPUT_ERROR = 2
EXIT_RUN_FAILED = 1


def _progress(desc, total):
    return tqdm(total=total, desc=desc, unit="s sim", leave=False, file=sys.stderr,
                bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/{total:.1f} s simulated "
                           "[{elapsed}<{remaining}]")


def _simulate_with_progress(scenario, vehicle, rtol, duration=None):
    from .simulation import simulate
    from .scenarios.model import Scenario, load_scenario
    sc = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
    horizon = sc.duration if duration is None else duration
    with _progress(sc.name, horizon) as bar:
        def tick(t):
            bar.n = t
            bar.refresh()
        return simulate(sc, vehicle, rtol=rtol, duration=duration, callback=tick)


def _warn_if_unstable(scenario, vehicle):
    """Warn (not fail) when a scenario violates one of the paper's stability conditions."""
    from .analysis.stability import check
    report = check(scenario, vehicle)
    for c in report.violated:
        tqdm.write(f"fwmav: warning: {report.scenario} on {report.vehicle} violates "
                   f"{c.equation} {c.name}: margin {c.margin:.3g} "
                   f"(see 'fwmav check {report.scenario}')", file=sys.stderr)
    return report


def cmd_check(args):
    from .analysis.stability import check
    from .scenarios.model import load_scenario
    report = check(load_scenario(args.scenario, _parameters(args.param)), args.vehicle)
    print(report.format())
    return 0 if not report.violated else EXIT_RUN_FAILED


def _parameters(pairs):
    """``NAME=VALUE`` pairs of ``--param`` as overrides; VALUE is a TOML value."""
    from .config import tomllib         # tomli before Python 3.11
    overrides = {}
    for pair in pairs:
        name, sep, text = pair.partition("=")
        if not sep or not name.strip():
            raise ConfigError(f"--param needs NAME=VALUE, got {pair!r}")
        try:
            overrides[name.strip()] = tomllib.loads(f"value = {text.strip()}")["value"]
        except tomllib.TOMLDecodeError:
            raise ConfigError(f"--param {name.strip()}: {text.strip()!r} is not a TOML value "
                              f"(e.g. 1.5, [0.9, 1.0, 1.1], true, \"text\")") from None
    return overrides


def cmd_simulate(args):
    from .analysis.metrics import default_window, metrics_table, write_metrics
    from .scenarios.model import load_scenario
    from .vehicle.model import load_vehicle
    vehicle = load_vehicle(args.vehicle)
    scenario = load_scenario(args.scenario, _parameters(args.param))
    _warn_if_unstable(scenario, vehicle)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    result = _simulate_with_progress(scenario, vehicle, args.rtol, args.duration)
    result.to_csv(out / "timeseries.csv")
    write_metrics(metrics_table([result], *default_window(result.t[-1])), out / "metrics.csv")
    print(f"{result.scenario} on {result.vehicle}: {result.message} "
          f"({time.perf_counter() - t0:.1f} s); wrote {out / 'timeseries.csv'} and "
          f"{out / 'metrics.csv'}")
    return 0 if result.succeeded else EXIT_RUN_FAILED


def _run_scenario(name, vehicle, rtol, duration):
    """Worker: simulate one scenario (module level, so that it can be sent to a process)."""
    from .simulation import simulate
    return simulate(name, vehicle, rtol=rtol, duration=duration)


def _simulate_all(names, vehicle, rtol, duration, jobs):
    """Simulate several scenarios on ``jobs`` processes; progress counts finished scenarios."""
    from concurrent.futures import ProcessPoolExecutor, as_completed
    from .scenarios.model import load_scenario
    from .simulation import precompile_on, precompile_parts
    results = {}
    with ProcessPoolExecutor(max_workers=jobs) as pool, \
            tqdm(total=len(names), desc="scenarios", unit="scenario", file=sys.stderr) as bar:
        # A cold start compiles the parts of the simulation path on different processes
        # at once; the scenarios then load them from numba's cache.
        precompile_on(pool, precompile_parts([load_scenario(n) for n in names]))
        # The NN scenarios are the slowest: start from the end of the list.
        futures = {pool.submit(_run_scenario, n, vehicle, rtol, duration): n
                   for n in reversed(names)}
        for future in as_completed(futures):
            name = futures[future]
            results[name] = future.result()
            bar.update()
            tqdm.write(f"{name}: {results[name].message} "
                       f"({results[name].stats.get('steps', 0)} steps)", file=sys.stderr)
    return [results[n] for n in names]


def cmd_reproduce(args):
    from .analysis.figures import comparison_figure, scenario_figures
    from .analysis.metrics import default_window, metrics_table, write_metrics
    from .scenarios.model import SCENARIO_SETS
    from .vehicle.model import load_vehicle
    vehicle = load_vehicle(args.vehicle)
    names = SCENARIO_SETS[args.set]
    for name in names:
        _warn_if_unstable(name, vehicle)
    out = Path(args.out)
    figdir = out / "figures"
    figdir.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    results = _simulate_all(names, vehicle, args.rtol, args.duration, args.jobs)
    paths = []
    for result in tqdm(results, desc="figures", leave=False, file=sys.stderr):
        paths += scenario_figures(result, figdir)
    paths.append(comparison_figure(results, figdir))
    write_metrics(metrics_table(results, *default_window(results[0].t[-1])), out / "metrics.csv")
    print(f"wrote {len(paths)} figures to {figdir} and {out / 'metrics.csv'} "
          f"({time.perf_counter() - t0:.1f} s)")
    return 0


def cmd_sweep(args):
    from .analysis.sweep_figures import error_distributions, failure_map
    from .sweep.fingerprint import sweep_inputs
    from .sweep.runner import check_options, execute, summary
    from .sweep.spec import load_spec
    from .sweep.store import ResultStore
    check_options(args.jobs, args.batch, args.scheduler)
    spec = load_spec(args.spec)
    runs = spec.runs()
    out = Path(args.out)
    store = ResultStore(out, sweep_inputs(spec), len(runs), args.spec,
                        warn=lambda line: tqdm.write(f"fwmav: warning: {line}", file=sys.stderr))
    t0 = time.perf_counter()
    with store.lock:        # one sweep per directory, released however this ends
        done = len(store.done_ids())
        failures = int((store.table().get("status", []) != 0).sum()) if done else 0
        with tqdm(total=len(runs), initial=done, desc="runs", unit="run", file=sys.stderr,
                  dynamic_ncols=True) as bar:
            bar.set_postfix(failed=failures)

            def tick(row):
                nonlocal failures
                failures += row["status"] != 0
                bar.set_postfix(failed=failures)
                bar.update()
            executed = execute(runs, store, jobs=args.jobs, scheduler=args.scheduler,
                               batch=args.batch, progress=tick)
        table = store.consolidate()
    figdir = out / "figures"
    figdir.mkdir(exist_ok=True)
    error_distributions(table, figdir)
    failure_map(table, figdir)
    print(summary(table).to_string())
    print(f"{executed} runs now, {done} resumed, {int((table['status'] != 0).sum())} failed "
          f"({time.perf_counter() - t0:.1f} s); wrote {out / 'results.parquet'} and "
          f"{figdir}/errors.png, failures.png")
    return 0


def cmd_list(args):
    from .scenarios.model import shipped_scenarios
    from .vehicle.model import shipped_vehicles
    print("scenarios:", ", ".join(shipped_scenarios()))
    print("vehicles: ", ", ".join(shipped_vehicles()))
    return 0


def _positive_float(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be positive: {text!r}")
    return value


def build_parser():
    parser = argparse.ArgumentParser(
        prog="fwmav", description="Simulate and control flapping-wing micro aerial vehicles "
                                  "(He et al., IEEE Trans. Cybernetics 47(10), 2017).")
    sub = parser.add_subparsers(dest="command", required=True)
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--vehicle", default="hummingbird-robot",
                        help="shipped vehicle name or path to a vehicle TOML file "
                             "(default: hummingbird-robot)")
    common.add_argument("--rtol", type=_positive_float, default=None,
                        help="relative tolerance of the integrator (default: the scenario's)")
    common.add_argument("--duration", type=_positive_float, default=None,
                        help="override the scenario horizon, s")
    params = argparse.ArgumentParser(add_help=False)
    params.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                        help="set a scenario field by its dotted name, e.g. "
                             "--param model_error.mass_scale=1.1 (repeatable; VALUE is TOML)")
    p = sub.add_parser("simulate", parents=[common, params], help="run one scenario")
    p.add_argument("scenario", help="shipped scenario name or path to a scenario TOML file")
    p.add_argument("--out", default="out", help="output directory (default: out)")
    p.set_defaults(func=cmd_simulate)
    p = sub.add_parser("reproduce", parents=[common],
                       help="run the paper's four scenarios; write Figures 4-27 and metrics")
    p.add_argument("--set", choices=("paper", "realistic"), default="paper",
                   help="the paper's scenarios (default) or the realistic-* ones, drawn as "
                        "the paper's figures of the same kind")
    p.add_argument("--out", default="out", help="output directory (default: out)")
    p.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1),
                   help="scenarios simulated in parallel (default: 2)")
    p.set_defaults(func=cmd_reproduce)
    p = sub.add_parser("check", parents=[params], help="evaluate the paper's stability conditions (23), (37), "
                                     "(60), (77) for a scenario on a vehicle")
    p.add_argument("scenario", help="shipped scenario name or path to a scenario TOML file")
    p.add_argument("--vehicle", default="hummingbird-robot",
                   help="shipped vehicle name or path to a vehicle TOML file "
                        "(default: hummingbird-robot)")
    p.set_defaults(func=cmd_check)
    p = sub.add_parser("sweep", help="run a grid or random sample of scenario fields; "
                                     "resumable, local or on a Dask cluster")
    p.add_argument("spec", help="sweep specification TOML file")
    p.add_argument("--out", default="sweep-out", help="output directory (default: sweep-out)")
    p.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1),
                   help="local worker processes, at least 1 (default: 2)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="address of a Dask distributed scheduler to run on instead, "
                        "e.g. tcp://host:8786")
    p.add_argument("--batch", type=int, default=2,
                   help="runs per task, at least 1 (default: 2)")
    p.set_defaults(func=cmd_sweep)
    p = sub.add_parser("list", help="list shipped scenarios and vehicles")
    p.set_defaults(func=cmd_list)
    return parser


def main(argv=None):
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except ConfigError as exc:
        print(f"fwmav: error: {exc}", file=sys.stderr)
        return EXIT_INPUT_ERROR
    except OSError as exc:
        print(f"fwmav: error: {exc}", file=sys.stderr)
        return EXIT_RUN_FAILED
    except KeyboardInterrupt:
        print("fwmav: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
