"""The commands of ``fwmav``: what each sub-command does with its parsed arguments."""
import math
import re
import sys
import time
from pathlib import Path

from ..errors import ConfigError
from ..progress import bar as _bar, write as _write

EXIT_INPUT_ERROR = 2
EXIT_RUN_FAILED = 1
EXIT_INTERRUPTED = 130
DEFAULT_OUT = Path("out")


def _progress(desc, total):
    return _bar(total=total, desc=desc, unit="s sim", leave=False,
                bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/{total:.1f} s simulated "
                           "[{elapsed}<{remaining}]")


def _simulate_with_progress(scenario, vehicle, rtol, duration=None):
    from ..closed_loop import compose
    from ..simulation import simulate
    compose.announce = _write       # "compiling … (first run … only)"
    from ..scenarios.model import Scenario, load_scenario
    sc = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
    horizon = sc.duration if duration is None else duration
    with _progress(sc.name, horizon) as bar:
        def tick(t):
            bar.n = t
            bar.refresh()
        return simulate(sc, vehicle, rtol=rtol, duration=duration, callback=tick)


def _warn_if_unstable(scenario, vehicle):
    """Warn (not fail) when a scenario violates one of the paper's stability conditions."""
    from ..analysis.stability import check
    try:
        report = check(scenario, vehicle)
    except ConfigError as exc:        # the run may still say what happens: warn, go on
        _write(f"fwmav: warning: {exc}")
        return None
    for c in report.violated:
        _write(f"fwmav: warning: {report.scenario} on {report.vehicle} violates "
               f"{c.equation} {c.name}: margin {c.margin:.3g} "
               f"(see 'fwmav check {report.scenario}')")
    return report


def cmd_check(args):
    from ..analysis.stability import check
    from ..scenarios.model import load_scenario
    report = check(load_scenario(args.scenario, _parameters(args.param)), args.vehicle)
    print(report.format())
    return 0 if not report.violated else EXIT_RUN_FAILED


def _parameters(pairs):
    """``NAME=VALUE`` pairs of ``--param`` as overrides; VALUE is a TOML value."""
    from ..config import tomllib         # tomli before Python 3.11
    overrides = {}
    for pair in pairs:
        name, sep, text = pair.partition("=")
        if not sep or not name.strip():
            raise ConfigError(f"--param needs NAME=VALUE, got {pair!r}")
        try:
            parsed = tomllib.loads(f"value = {text.strip()}")
        except (tomllib.TOMLDecodeError, RecursionError):
            parsed = None
        if parsed is None or list(parsed) != ["value"]:    # not one value (e.g. a newline
            raise ConfigError(f"--param {name.strip()}: {text.strip()[:80]!r} is not a TOML value "
                              f"(e.g. 1.5, [0.9, 1.0, 1.1], true, \"text\")")   # and a table)
        overrides[name.strip()] = parsed["value"]
    return overrides


def _slug(text):
    """``text`` as one safe path component."""
    return re.sub(r"[^A-Za-z0-9._=+-]+", "_", text).strip("._") or "run"


def _run_name(base, overrides, vehicle):
    """The default directory name of a run: ``BASE-VEHICLE``, with the ``--param`` fields
    set on it (``BASE+NAME=VALUE-VEHICLE``), so that runs with other parameters do not
    replace it; a long one is shortened and told apart by a hash."""
    import hashlib
    from ..scenarios.model import _short
    text = base + "".join(f"+{k}={_short(v)}" for k, v in overrides) + f"-{vehicle}"
    slug = _slug(text)
    if len(slug) > 120:
        slug = f"{slug[:100]}-{hashlib.sha256(text.encode()).hexdigest()[:12]}"
    return slug


def _manifest(command, scenarios, results, vehicle, parameters, rtol, window):
    """What ``run.json`` records of a run (:func:`fwmav.output.run_directory`): also, per
    scenario, how its run ended (:func:`fwmav.output.outcome_record`, what
    :func:`fwmav.load` reads back), its components and the parameters their compiled laws
    received."""
    from ..analysis.scene import geometry
    from ..closed_loop.build import component_values
    from ..output import outcome_record
    return {"command": command, "vehicle": vehicle.name, "parameters": parameters,
            "window": list(window), "geometry": geometry(vehicle),
            "scenarios": [{"name": s.name, "label": s.label, "duration": s.duration,
                           "rtol": s.rtol if rtol is None else rtol,
                           **outcome_record(r),
                           "components": component_values(s, vehicle)}
                          for s, r in zip(scenarios, results, strict=True)]}


def _prepare(names, args):
    """Load and check everything a command needs, before anything is run or created.

    Returns the scenarios (with ``--duration`` applied), the vehicle and the ``--param``
    overrides.
    """
    from ..scenarios.model import load_scenario
    from ..simulation import check_run
    from ..vehicle.model import load_vehicle
    parameters = _parameters(args.param)
    loaded = [load_scenario(n, parameters) for n in names]
    vehicle = load_vehicle(args.vehicle or loaded[0].vehicle)
    scenarios = [check_run(s, vehicle, rtol=args.rtol, duration=args.duration)[0]
                 for s in loaded]
    return scenarios, vehicle, parameters


def _out(args, *parts):
    from ..output import check_target
    out = Path(args.out) if args.out is not None else DEFAULT_OUT.joinpath(*parts)
    check_target(out)
    return out


def cmd_simulate(args):
    from ..analysis.metrics import default_window, metrics_rows, write_metrics
    from ..output import run_directory
    from ..closed_loop.build import user_files
    [scenario], vehicle, parameters = _prepare([args.scenario], args)
    out = _out(args, "simulate", _run_name(scenario.name, scenario.overrides, vehicle.name))
    for path, digest in user_files(scenario):
        print(f"runs user code {path} (sha256 {digest[:16]}…)")
    _warn_if_unstable(scenario, vehicle)
    t0 = time.perf_counter()
    result = _simulate_with_progress(scenario, vehicle, args.rtol)
    window = default_window(result.t[-1])
    manifest = _manifest("simulate", [scenario], [result], vehicle, parameters, args.rtol,
                         window)
    with run_directory(out, manifest) as tmp:
        result.to_csv(tmp / "timeseries.csv")
        write_metrics(metrics_rows([result], *window), tmp / "metrics.csv")
        figures = []
        if not args.no_figures:             # matplotlib is loaded only to draw them
            from ..analysis.figures import run_figures
            figures = run_figures(result, tmp / "figures")
    head, *details = result.message.splitlines()
    drawn = f", {len(figures)} figures in {out / 'figures'}" if figures else ""
    print(f"{result.label} on {result.vehicle}: {head}, {_largest(result)} "
          f"({time.perf_counter() - t0:.1f} s); wrote {out / 'timeseries.csv'}, "
          f"{out / 'metrics.csv'}{drawn}")
    for line in details:        # e.g. where in the user's file a law raised
        print(line)
    return 0 if result.succeeded else EXIT_RUN_FAILED


def _largest(result):
    """``largest errors 0.0173 rad, 0.0173 m, in [5, 20] s 0.00058 rad, 8.6e-08 m``: the
    attitude and position error norms over the run and over its metrics window."""
    from ..analysis.lost import largest_errors
    from ..analysis.metrics import default_window
    attitude, position = largest_errors(result.signals)
    text = f"largest errors {attitude:.3g} rad, {position:.3g} m"
    if result.t.size:
        start, end = default_window(float(result.t[-1]))
        a, p = largest_errors(result.signals, (result.t >= start) & (result.t <= end))
        if math.isfinite(a) or math.isfinite(p):
            text += f", in [{start:g}, {end:g}] s {a:.2g} rad, {p:.2g} m"
    return text


def _run_scenario(name, parameters, vehicle, rtol, duration):
    """Worker: simulate one scenario (module level, so that it can be sent to a process)."""
    from ..scenarios.model import load_scenario
    from ..simulation import simulate
    return simulate(load_scenario(name, parameters), vehicle, rtol=rtol, duration=duration)


def _simulate_all(scenarios, parameters, vehicle, rtol, duration, jobs, meanwhile=None):
    """Simulate several scenarios on ``jobs`` processes; progress counts finished scenarios.
    ``meanwhile()`` is called while the workers compile."""
    from concurrent.futures import as_completed
    from ..precompile import precompile_on, precompile_parts
    from ..sweep.workers import new_pool, stop
    names = [s.name for s in scenarios]
    results = {}
    pool = new_pool(jobs)       # workers leave Ctrl-C to this process and end with it
    try:
        with _bar(total=len(names), desc="scenarios", unit="scenario") as bar:
            # A cold start compiles the parts of the simulation path on different processes
            # at once; the scenarios then load them from numba's cache.
            precompile_on(pool, precompile_parts(scenarios), meanwhile)
            # The NN scenarios are the slowest: start from the end of the list.
            futures = {pool.submit(_run_scenario, n, parameters, vehicle, rtol, duration): n
                       for n in reversed(names)}
            for future in as_completed(futures):
                name = futures[future]
                results[name] = future.result()
                bar.update()
                _write(f"{results[name].label}: {results[name].message.splitlines()[0]}, "
                       f"{_largest(results[name])} "
                       f"({results[name].stats.get('steps', 0)} steps)")
    except BaseException:
        stop(pool, now=True)
        raise
    pool.shutdown()
    return [results[n] for n in names]


def cmd_reproduce(args):
    from ..analysis.figures import comparison_figure, scenario_figures
    from ..analysis.metrics import default_window, metrics_rows, write_metrics
    from ..output import run_directory
    from ..scenarios.model import SCENARIO_SETS
    names = SCENARIO_SETS[args.set]
    scenarios, vehicle, parameters = _prepare(names, args)
    out = _out(args, "reproduce", _run_name(args.set, parameters.items(), vehicle.name))
    t0 = time.perf_counter()
    # the stability conditions are checked while the workers compile
    results = _simulate_all(scenarios, parameters, vehicle, args.rtol, args.duration, args.jobs,
                            lambda: [_warn_if_unstable(s, vehicle) for s in scenarios])
    window = default_window(results[0].t[-1])
    with run_directory(out, _manifest("reproduce", scenarios, results, vehicle, parameters,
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
    from ..analysis.sweep_figures import error_distributions, failure_counts, metric_figure
    from ..engine.result import remove_stale_temporaries
    from ..sweep.fingerprint import sweep_inputs
    from ..sweep.runner import check_options, execute, summary
    from ..sweep.spec import load_spec
    from ..sweep.store import ResultStore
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
    for directory in (out, figdir):        # what a sweep killed while writing left there
        remove_stale_temporaries(directory)
    metric_figure(table, figdir)
    error_distributions(table, figdir)
    failure_counts(table, figdir)
    print(summary(table).to_string())
    print(f"{executed} runs now, {done} resumed, {int((table['status'] != 0).sum())} failed "
          f"({time.perf_counter() - t0:.1f} s); wrote {out / 'results.parquet'} and "
          f"{figdir}/metrics.png, errors.png, failures.png")
    return 0


def cmd_list(args):
    from ..components.registry import BUILT_IN, load
    from ..scenarios.model import load_scenario, shipped_scenarios
    from ..vehicle.model import load_vehicle, shipped_vehicles
    for title, names, load_file in (("scenarios", shipped_scenarios(), load_scenario),
                                    ("vehicles", shipped_vehicles(), load_vehicle)):
        print(f"{title}:")
        width = max(map(len, names), default=0)
        for name in names:
            print(f"  {name:<{width}}  {load_file(name).description}".rstrip())
    print("components (the names a scenario gives; docs/extending.md for your own):")
    width = max(len(name) for names in BUILT_IN.values() for name in names)
    for kind, names in BUILT_IN.items():
        print(f"  {kind}:")
        for name in names:
            print(f"    {name:<{width}}  {_summary(load(name, kind).__doc__)}".rstrip())
    return 0


def _summary(doc, width=76):
    """The first sentence of a docstring, cut to ``width`` characters."""
    paragraph = " ".join((doc or "").strip().split("\n\n")[0].split())
    sentence = paragraph.split(". ")[0].rstrip(".") + "." if paragraph else ""
    return sentence if len(sentence) <= width else sentence[:width - 1].rstrip() + "…"


def cmd_show(args):
    """Print a shipped scenario or vehicle file, to start one's own from."""
    from ..scenarios.model import DATA_DIR as SCENARIOS, shipped_scenarios
    from ..vehicle.model import DATA_DIR as VEHICLES, shipped_vehicles
    for names, directory in ((shipped_scenarios(), SCENARIOS), (shipped_vehicles(), VEHICLES)):
        if args.name in names:
            sys.stdout.write((directory / f"{args.name}.toml").read_text(encoding="utf-8"))
            return 0
    from ..schema.messages import suggestion
    known = shipped_scenarios() + shipped_vehicles()
    raise ConfigError(f"no shipped scenario or vehicle named {args.name!r}"
                      f"{suggestion(args.name, known)} (fwmav list shows them)")
