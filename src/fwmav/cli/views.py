"""The commands that show runs already made: ``fwmav plot``, ``fwmav animate`` and
``fwmav report``. Each reads run directories (:func:`fwmav.load`) and writes its own
output, complete or absent (:mod:`fwmav.output`); none simulates anything."""
import time
from pathlib import Path

from ..errors import ConfigError
from .commands import DEFAULT_OUT, _slug


def add_parsers(sub, directory_name, positive_float):
    p = sub.add_parser("plot", help="draw one run's figures, or overlay several runs")
    p.add_argument("runs", nargs="+", metavar="RUN_DIR",
                   help="directories that fwmav simulate wrote")
    p.add_argument("--signals", default=None, metavar="GROUPS",
                   help="comma-separated signal groups ("
                        "attitude, position, attitude_errors, position_errors, "
                        "attitude_inputs, position_inputs, rates, velocities, "
                        "attitude_disturbances, position_disturbances, wings) or signal "
                        "names (e_roll,u_pitch); default: the paper's six figures")
    p.add_argument("--out", default=None, type=directory_name,
                   help="output directory, replaced whole (default: out/plot/RUNS)")
    p.set_defaults(func=cmd_plot)
    p = sub.add_parser("animate", help="a 3-D animation of a run: body, wings, path (MP4 or GIF)")
    p.add_argument("run", metavar="RUN_DIR", help="a directory that fwmav simulate wrote")
    p.add_argument("--out", default=None,
                   help="the file to write, .mp4 or .gif (default: RUN_DIR's name + .mp4 in "
                        "the current directory)")
    p.add_argument("--speed", type=positive_float, default=None,
                   help="simulated seconds per second of video (default: 1 for a rigid "
                        "body, 0.05 for flapping wings: a wingbeat in 0.6 s)")
    p.add_argument("--fps", type=positive_float, default=30.0,
                   help="frames per second of the video (default: 30)")
    p.add_argument("--start", type=float, default=None, help="first simulated instant, s")
    p.add_argument("--end", type=float, default=None, help="last simulated instant, s")
    p.set_defaults(func=cmd_animate)
    p = sub.add_parser("report", help="one self-contained HTML page of a run or a sweep")
    p.add_argument("dir", metavar="RUN_DIR|SWEEP_DIR")
    p.add_argument("--out", default=None,
                   help="the page to write (default: NAME-report.html beside DIR)")
    p.add_argument("--animation", default=None, metavar="FILE",
                   help="an .mp4 or .gif of fwmav animate to embed in the page")
    p.set_defaults(func=cmd_report)


def _runs(paths):
    from ..output import load
    return [load(path) for path in paths]


def _groups(text, results):
    """The figures ``--signals`` asks for: group names, or one group of signal names."""
    from ..analysis.overlay import GROUPS
    if text is None:
        return None
    items = [item.strip() for item in text.split(",") if item.strip()]
    if not items:
        raise ConfigError("--signals: give signal groups or names, e.g. attitude,e_roll")
    groups = [item for item in items if item in GROUPS]
    for group in groups:
        missing = [str(r.label) for r in results if not set(GROUPS[group][0]) <= set(r.names)]
        if missing:
            raise ConfigError(f"--signals {group}: not recorded by {', '.join(missing)}"
                              + (" (a flapping plant records its wings)"
                                 if group == "wings" else ""))
    names = tuple(item for item in items if item not in GROUPS)
    for name in names:
        missing = [str(r.label) for r in results if name not in r.names and name != "t"]
        if missing:
            from ..schema.messages import suggestion
            raise ConfigError(f"--signals: no signal {name!r} in {', '.join(missing)}"
                              f"{suggestion(name, (*GROUPS, *results[0].names))}")
    return groups + ([names] if names else [])


def cmd_plot(args):
    from ..analysis.figures import run_figures
    from ..analysis.overlay import DEFAULT_GROUPS, distinct_labels, overlay_figures
    from ..output import check_target, run_directory
    results = _runs(args.runs)
    groups = _groups(args.signals, results)
    name = "+".join(Path(p).resolve().name for p in args.runs)
    out = Path(args.out) if args.out is not None else DEFAULT_OUT / "plot" / _slug(name)[:120]
    target = check_target(out)
    for run in args.runs:        # replacing a run it draws would lose that run
        source = Path(run).resolve()
        if target == source or source in target.parents or target in source.parents:
            raise ConfigError(f"--out {out}: it holds the run {run} that the figures are "
                              f"drawn from; give another directory")
    labels = distinct_labels(results, [Path(p).name for p in args.runs])
    manifest = {"command": "plot", "runs": [str(Path(p).resolve()) for p in args.runs],
                "labels": labels, "scenarios": []}
    with run_directory(out, manifest) as tmp:
        if len(results) == 1 and groups is None:
            paths = run_figures(results[0], tmp)
        else:
            paths = overlay_figures(results, labels, groups or DEFAULT_GROUPS, tmp)
    print(f"wrote {len(paths)} figure{'s' * (len(paths) != 1)} to {out}")
    return 0


def cmd_animate(args):
    from ..analysis.animation import animate, video_format
    from ..output import load
    result = load(args.run)
    out = Path(args.out) if args.out else Path(f"{Path(args.run).resolve().name}.mp4")
    video_format(out)
    from ..progress import bar, write
    t0 = time.perf_counter()
    shown = []

    def tick(done, total):
        if not shown:           # the bar starts once the number of frames is known
            shown.append(bar(total=total, desc="frames", unit="frame", leave=False))
        shown[0].update(done - shown[0].n)
    try:
        frames = animate(result, out, speed=args.speed, fps=args.fps, start=args.start,
                         end=args.end, warn=write, progress=tick)
    finally:
        for b in shown:
            b.__exit__(None, None, None)
    elapsed = time.perf_counter() - t0
    print(f"wrote {out}: {frames} frames, {frames / args.fps:.1f} s of video "
          f"({elapsed:.1f} s, {frames / max(elapsed, 1e-9):.0f} frames/s)")
    return 0


def cmd_report(args):
    from ..analysis.report import write_report
    directory = Path(args.dir)
    if not directory.is_dir():
        raise ConfigError(f"{directory}: not a directory (give a run or a sweep directory)")
    out = (Path(args.out) if args.out else
           directory.resolve().parent / f"{directory.resolve().name}-report.html")
    write_report(directory, out, animation=args.animation)
    print(f"wrote {out}")
    return 0
