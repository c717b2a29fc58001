"""The ``fwmav`` command line: ``simulate``, ``reproduce``, ``check``, ``sweep`` and ``list``.

Exit codes: 0 success; 1 a run failed or diverged (``simulate``, ``reproduce``), a
stability condition is violated (``check``), or an output could not be written; 2 bad
input (unknown scenario or vehicle, malformed TOML, a non-positive-definite inertia,
a bad option value, an output directory that fwmav did not write, ...), reported as
one line ``fwmav: error: ...`` before anything is computed or created; 130
interrupted (Ctrl-C), reported as ``fwmav: interrupted``, every output file then
complete or absent.

Each command writes into its own directory, by default ``out/simulate/SCENARIO-VEHICLE``
and ``out/reproduce/SET-VEHICLE`` (:mod:`fwmav.output`: written aside and swapped into
place whole, with a manifest ``run.json``).
"""
import argparse
import math
import os
import re
import sys
import time
from pathlib import Path

from .errors import ConfigError
from .progress import bar as _bar, write as _write

EXIT_INPUT_ERROR = 2
EXIT_RUN_FAILED = 1
EXIT_INTERRUPTED = 130
DEFAULT_OUT = Path("out")
SWEEP_EPILOG = """\
a sweep specification, for example:

  [sweep]
  scenarios = ["realistic-model-based", "realistic-nn-full-state"]
  mode = "random"          # or "grid": the product of every parameter's values
  samples = 200            # runs per scenario (random mode)
  seed = 0

  [parameters."model_error.inertia_scale"]   # any scenario field by its dotted name,
  uniform = [0.8, 1.2]                       # or a vehicle field as "vehicle.mass"
  size = 3                                   # one draw per axis
  [parameters."sensors.seed"]
  integers = [0, 1000000]

every key, its type and default: docs/file-formats.md, "Sweep specifications"
"""


def _progress(desc, total):
    return _bar(total=total, desc=desc, unit="s sim", leave=False,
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
        _write(f"fwmav: warning: {report.scenario} on {report.vehicle} violates "
               f"{c.equation} {c.name}: margin {c.margin:.3g} "
               f"(see 'fwmav check {report.scenario}')")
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


def _slug(text):
    """``text`` as one safe path component."""
    return re.sub(r"[^A-Za-z0-9._=+-]+", "_", text).strip("._") or "run"


def _manifest(command, scenarios, vehicle, parameters, rtol, window):
    """What ``run.json`` records of a run (:func:`fwmav.output.run_directory`)."""
    return {"command": command, "vehicle": vehicle.name, "parameters": parameters,
            "window": list(window),
            "scenarios": [{"name": s.name, "label": s.label, "duration": s.duration,
                           "rtol": s.rtol if rtol is None else rtol} for s in scenarios]}


def _prepare(names, args):
    """Load and check everything a command needs, before anything is run or created.

    Returns the scenarios (with ``--duration`` applied), the vehicle and the ``--param``
    overrides.
    """
    from .scenarios.model import load_scenario
    from .simulation import check_run
    from .vehicle.model import load_vehicle
    parameters = _parameters(args.param)
    vehicle = load_vehicle(args.vehicle)
    scenarios = [check_run(load_scenario(n, parameters), vehicle, rtol=args.rtol,
                           duration=args.duration)[0] for n in names]
    return scenarios, vehicle, parameters


def _out(args, *parts):
    from .output import check_target
    out = Path(args.out) if args.out is not None else DEFAULT_OUT.joinpath(*parts)
    check_target(out)
    return out


def cmd_simulate(args):
    from .analysis.metrics import default_window, metrics_rows, write_metrics
    from .output import run_directory
    [scenario], vehicle, parameters = _prepare([args.scenario], args)
    out = _out(args, "simulate", _slug(f"{scenario.name}-{vehicle.name}"))
    _warn_if_unstable(scenario, vehicle)
    t0 = time.perf_counter()
    result = _simulate_with_progress(scenario, vehicle, args.rtol)
    window = default_window(result.t[-1])
    with run_directory(out, _manifest("simulate", [scenario], vehicle, parameters, args.rtol,
                                      window)) as tmp:
        result.to_csv(tmp / "timeseries.csv")
        write_metrics(metrics_rows([result], *window), tmp / "metrics.csv")
    print(f"{result.label} on {result.vehicle}: {result.message} "
          f"({time.perf_counter() - t0:.1f} s); wrote {out / 'timeseries.csv'} and "
          f"{out / 'metrics.csv'}")
    return 0 if result.succeeded else EXIT_RUN_FAILED


def _run_scenario(name, parameters, vehicle, rtol, duration):
    """Worker: simulate one scenario (module level, so that it can be sent to a process)."""
    from .scenarios.model import load_scenario
    from .simulation import simulate
    return simulate(load_scenario(name, parameters), vehicle, rtol=rtol, duration=duration)


def _ignore_interrupt():
    """Workers leave Ctrl-C to the main process, which stops them."""
    import signal
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _stop(pool):
    """Cancel what has not started and end the workers now (Ctrl-C, or an error)."""
    if hasattr(pool, "terminate_workers"):          # Python >= 3.14
        pool.terminate_workers()
        return
    workers = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)   # (forgets the processes)
    for process in workers:
        process.terminate()


def _simulate_all(scenarios, parameters, vehicle, rtol, duration, jobs):
    """Simulate several scenarios on ``jobs`` processes; progress counts finished scenarios."""
    from concurrent.futures import ProcessPoolExecutor, as_completed
    from .simulation import precompile_on, precompile_parts
    names = [s.name for s in scenarios]
    results = {}
    pool = ProcessPoolExecutor(max_workers=jobs, initializer=_ignore_interrupt)
    try:
        with _bar(total=len(names), desc="scenarios", unit="scenario") as bar:
            # A cold start compiles the parts of the simulation path on different processes
            # at once; the scenarios then load them from numba's cache.
            precompile_on(pool, precompile_parts(scenarios))
            # The NN scenarios are the slowest: start from the end of the list.
            futures = {pool.submit(_run_scenario, n, parameters, vehicle, rtol, duration): n
                       for n in reversed(names)}
            for future in as_completed(futures):
                name = futures[future]
                results[name] = future.result()
                bar.update()
                _write(f"{results[name].label}: {results[name].message} "
                       f"({results[name].stats.get('steps', 0)} steps)")
    except BaseException:
        _stop(pool)
        raise
    pool.shutdown()
    return [results[n] for n in names]


def cmd_reproduce(args):
    from .analysis.figures import comparison_figure, scenario_figures
    from .analysis.metrics import default_window, metrics_rows, write_metrics
    from .output import run_directory
    from .scenarios.model import SCENARIO_SETS
    names = SCENARIO_SETS[args.set]
    scenarios, vehicle, parameters = _prepare(names, args)
    out = _out(args, "reproduce", _slug(f"{args.set}-{vehicle.name}"))
    for scenario in scenarios:
        _warn_if_unstable(scenario, vehicle)
    t0 = time.perf_counter()
    results = _simulate_all(scenarios, parameters, vehicle, args.rtol, args.duration, args.jobs)
    window = default_window(results[0].t[-1])
    with run_directory(out, _manifest("reproduce", scenarios, vehicle, parameters,
                                      args.rtol, window)) as tmp:
        figdir = tmp / "figures"
        figdir.mkdir()
        paths = []
        for result in _bar(iterable=results, desc="figures", leave=False):
            paths += scenario_figures(result, figdir)
        paths.append(comparison_figure(results, figdir))
        write_metrics(metrics_rows(results, *window), tmp / "metrics.csv")
    failed = [r for r in results if not r.succeeded]
    for r in failed:
        print(f"fwmav: {r.label} on {r.vehicle}: {r.message}", file=sys.stderr)
    print(f"wrote {len(paths)} figures to {out / 'figures'} and {out / 'metrics.csv'} "
          f"({time.perf_counter() - t0:.1f} s)")
    return EXIT_RUN_FAILED if failed else 0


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
                        warn=lambda line: _write(f"fwmav: warning: {line}"))
    t0 = time.perf_counter()
    with store.lock:        # one sweep per directory, released however this ends
        done = len(store.done_ids())
        failures = int((store.table().get("status", []) != 0).sum()) if done else 0
        with _bar(total=len(runs), initial=done, desc="runs", unit="run",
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
    from .scenarios.model import load_scenario, shipped_scenarios
    from .vehicle.model import load_vehicle, shipped_vehicles
    for title, names, load in (("scenarios", shipped_scenarios(), load_scenario),
                               ("vehicles", shipped_vehicles(), load_vehicle)):
        print(f"{title}:")
        width = max(map(len, names), default=0)
        for name in names:
            print(f"  {name:<{width}}  {load(name).description}".rstrip())
    return 0


def _positive_float(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be positive: {text!r}")
    return value


def _positive_finite(text):
    value = _positive_float(text)
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be finite: {text!r}")
    return value


def _positive_int(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1: {text!r}")
    return value


class _Parser(argparse.ArgumentParser):
    """Usage errors as one line ``fwmav: error: ...`` and exit 2, like every bad input."""

    def error(self, message):
        self.exit(EXIT_INPUT_ERROR, f"fwmav: error: {message} (see '{self.prog} --help')\n")


class _Version(argparse.Action):
    """``--version``: the installed package's version, looked up only when asked."""

    def __init__(self, option_strings, dest, **kwargs):
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None):
        from . import __version__
        print(f"fwmav {__version__}")
        parser.exit()


def build_parser():
    parser = _Parser(
        prog="fwmav", description="Simulate and control flapping-wing micro aerial vehicles "
                                  "(He et al., IEEE Trans. Cybernetics 47(10), 2017).")
    parser.add_argument("--version", action=_Version, help="print the version and exit")
    sub = parser.add_subparsers(dest="command", required=True)
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--vehicle", default="hummingbird-robot",
                        help="shipped vehicle name or path to a vehicle TOML file "
                             "(default: hummingbird-robot)")
    common.add_argument("--rtol", type=_positive_finite, default=None,
                        help="relative tolerance of the integrator, in [1e-13, 1) "
                             "(default: the scenario's)")
    common.add_argument("--duration", type=_positive_finite, default=None,
                        help="override the scenario horizon, s (at least one output step)")
    params = argparse.ArgumentParser(add_help=False)
    params.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                        help="set a scenario field by its dotted name, e.g. "
                             "--param model_error.mass_scale=1.1 (repeatable; VALUE is TOML)")
    p = sub.add_parser("simulate", parents=[common, params], help="run one scenario")
    p.add_argument("scenario", help="shipped scenario name or path to a scenario TOML file")
    p.add_argument("--out", default=None,
                   help="output directory, replaced whole (default: "
                        "out/simulate/SCENARIO-VEHICLE)")
    p.set_defaults(func=cmd_simulate)
    p = sub.add_parser("reproduce", parents=[common, params],
                       help="run the paper's four scenarios; write Figures 4-27 and metrics")
    p.add_argument("--set", choices=("paper", "realistic"), default="paper",
                   help="the paper's scenarios (default) or the realistic-* ones, drawn as "
                        "the paper's figures of the same kind")
    p.add_argument("--out", default=None,
                   help="output directory, replaced whole (default: out/reproduce/SET-VEHICLE)")
    p.add_argument("--jobs", type=_positive_int, default=min(2, os.cpu_count() or 1),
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
                                     "resumable, local or on a Dask cluster",
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       epilog=SWEEP_EPILOG)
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
    from .interrupt import handled
    try:
        with handled():
            args = build_parser().parse_args(argv)
            return args.func(args)
    except ConfigError as exc:
        print(f"fwmav: error: {exc}", file=sys.stderr)
        return EXIT_INPUT_ERROR
    except OSError as exc:
        print(f"fwmav: error: {exc}", file=sys.stderr)
        return EXIT_RUN_FAILED
    except KeyboardInterrupt:
        print("fwmav: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
