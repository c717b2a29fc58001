"""Summary figures of a sweep: the errors against each swept parameter, their distributions
per scenario, and the runs counted by outcome.

The error distributions are small multiples: one row of panels per scenario, the attitude
and position errors side by side, every panel of a column on the same bins and log axis.
Two scenarios never share a panel, so a distribution cannot be drawn under another
(two scenarios with identical errors show two identical, visible histograms), and the
shared axis still compares them at a glance.
"""
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

from ..engine.result import atomic_output

RESERVED = {"run_id", "scenario", "status", "reason", "t_stop", "steps", "wall_time"}


def parameter_columns(table):
    """The swept-parameter columns of a sweep table (numeric, varying), in table order."""
    out = []
    for name in table.columns:
        if name in RESERVED or name.startswith(("rms_", "max_", "attitude_", "position_")):
            continue
        values = table[name]
        if values.dtype.kind in "fiu" and values.nunique() > 1:
            out.append(name)
    return out


def _save(figure, path):
    FigureCanvasAgg(figure)
    with atomic_output(path) as tmp:
        figure.savefig(tmp, format="png", dpi=100)
    return path


def error_distributions(table, outdir):
    """``errors.png``: histograms of the attitude and position RMS errors, one row per scenario.

    Parameters
    ----------
    table : pandas.DataFrame
        The sweep table: ``scenario``, ``status`` and ``attitude_rms_error``,
        ``position_rms_error`` (RMS of the error norm over the metrics window).
    outdir : str or os.PathLike
        Output directory.

    Returns
    -------
    pathlib.Path
        ``outdir/errors.png``. Runs without a positive finite error (failed runs) are
        counted in each panel's title, not drawn on the log axis.
    """
    scenarios = sorted(table["scenario"].unique()) if "scenario" in table else []
    rows = max(1, len(scenarios))
    figure = Figure(figsize=(9.0, 1.0 + 1.9 * rows))
    panels = figure.subplots(rows, 2, sharex="col", squeeze=False)
    for column, (loop, unit) in enumerate((("attitude", "rad"), ("position", "m"))):
        name = f"{loop}_rms_error"
        values = _positive(table[name]) if name in table else np.array([])
        bins = None
        if values.size:
            low, high = np.log10(values.min()), np.log10(values.max())
            bins = np.logspace(low - 0.05, high + 0.05, 30)
        for row, scenario in enumerate(scenarios):
            panel = panels[row, column]
            group = table[table["scenario"] == scenario]
            shown = _positive(group[name]) if name in group else np.array([])
            failed = int((group["status"] != 0).sum())
            color = f"C{row % 10}"
            title = f"{scenario}: {len(group)} runs, {failed} failed"
            if shown.size:
                panel.hist(shown, bins=bins, histtype="stepfilled", facecolor=color,
                           alpha=0.35, edgecolor=color, lw=1.5, label=scenario)
                panel.axvline(np.median(shown), color=color, ls="--", lw=1.0)
                title += f"; median {np.median(shown):.2g} {unit}"
            else:
                panel.text(0.5, 0.5, "no positive finite errors", transform=panel.transAxes,
                           ha="center", va="center", fontsize="small")
            panel.set_title(title, fontsize="small", loc="left")
            panel.set_ylabel("runs")
        if bins is not None:
            axis = panels[0, column].xaxis  # shared by the column
            if high - low < 1.0:
                # Within a decade a log axis has no labels of its own to give: a linear
                # one with a common power of ten tells the values apart.
                panels[0, column].ticklabel_format(axis="x", style="sci", scilimits=(0, 0),
                                                   useOffset=False)
            else:
                panels[0, column].set_xscale("log")
                # A range of a decade or two gets labels at 1, 2 and 5 of each decade.
                subs = (1.0, 2.0, 5.0) if high - low < 1.5 else (1.0,)
                axis.set_major_locator(LogLocator(subs=subs, numticks=7))
                axis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:.0e}"))
                axis.set_minor_formatter(NullFormatter())
        # on the left: a linear axis puts its power of ten at the right end, below the ticks
        panels[-1, column].set_xlabel(f"RMS {loop} error norm in the metrics window ({unit})",
                                      loc="left")
    figure.suptitle("Error distributions per scenario")
    figure.tight_layout()
    return _save(figure, Path(outdir) / "errors.png")


def _positive(values):
    """The finite, positive entries of ``values`` (those a log axis can show)."""
    values = np.asarray(values, dtype=float)
    return values[np.isfinite(values) & (values > 0)]


def scenario_name(name):
    """How a figure names a scenario: a shipped one by its name, a file by its stem."""
    text = str(name)
    return Path(text).stem if text.endswith(".toml") or "/" in text else text


def is_grid(table, params):
    """True if every scenario's runs are the product of a few values of each parameter."""
    if not params:
        return False
    for _, group in table.groupby("scenario"):
        counts = [group[p].nunique() for p in params]
        if max(counts) > 12 or int(np.prod(counts)) != len(group):
            return False
    return True


def metric_figure(table, outdir):
    """``metrics.png``: the attitude and position RMS errors against each swept parameter
    (a column each, at most four), a colour per scenario: for a grid, a line through the
    median over the other parameters at each value, its runs as dots; for a random sample,
    its runs as points. Failed runs have no error and are counted in the legend."""
    params = parameter_columns(table)[:4] or ["run_id"]
    grid = is_grid(table, params)
    scenarios = sorted(table["scenario"].unique()) if "scenario" in table else []
    width = 1.4 + 3.6 * len(params)
    figure = Figure(figsize=(width, 6.4))
    panels = figure.subplots(2, len(params), squeeze=False, sharex="col")
    for column, param in enumerate(params):
        for row, (loop, unit) in enumerate((("attitude", "rad"), ("position", "m"))):
            panel = panels[row, column]
            name = f"{loop}_rms_error"
            for k, scenario in enumerate(scenarios):
                group = table[(table["scenario"] == scenario) & (table["status"] == 0)]
                if name not in group or group.empty:
                    continue
                color = f"C{k % 10}"
                x, y = group[param].to_numpy(float), group[name].to_numpy(float)
                failed = int(((table["scenario"] == scenario) & (table["status"] != 0)).sum())
                label = (f"{scenario_name(scenario)}"
                         + (f" ({failed} failed)" if failed else ""))
                if grid:
                    values = np.unique(x)
                    medians = [np.nanmedian(y[x == v]) for v in values]
                    panel.plot(values, medians, "-o", color=color, ms=4, lw=1.3, label=label)
                    panel.plot(x, y, ".", color=color, alpha=0.35, ms=4)
                else:
                    panel.plot(x, y, "o", color=color, ms=3.5, alpha=0.7, label=label)
            shown = _positive(np.concatenate([line.get_ydata() for line in panel.lines]
                                             or [np.array([])]))
            if shown.size and shown.max() > 10.0 * shown.min():    # more than a decade
                panel.set_yscale("log")
            else:
                panel.ticklabel_format(axis="y", style="sci", scilimits=(0, 0),
                                       useOffset=False)
            panel.grid(True, alpha=0.3)
            if column == 0:
                panel.set_ylabel(f"RMS {loop} error ({unit})")
            if row == 1:
                panel.set_xlabel(param)
    handles, labels = panels[0, 0].get_legend_handles_labels()
    if handles:
        figure.legend(handles, labels, loc="upper center", ncol=min(3, len(handles)),
                      fontsize="small", frameon=False, bbox_to_anchor=(0.5, 0.95))
    kind = "grid: median over the other parameters" if grid else "random sample: every run"
    figure.suptitle(f"Errors in the metrics window against each swept parameter ({kind})",
                    fontsize="medium", y=0.99)
    figure.subplots_adjust(left=1.1 / width, right=1 - 0.2 / width, bottom=0.1,
                           top=0.84, hspace=0.2, wspace=0.28)
    return _save(figure, Path(outdir) / "metrics.png")


def failure_counts(table, outdir):
    """``failures.png``: the runs of each scenario counted by outcome (``ok`` and each
    reason a run failed), a horizontal bar per scenario, each count written on it."""
    scenarios = sorted(table["scenario"].unique()) if "scenario" in table else []
    outcome = table["outcome"] if "outcome" in table else \
        np.where(table["status"] == 0, "ok", "failed")
    kinds = sorted(set(outcome), key=lambda o: (o != "ok", str(o)))
    figure = Figure(figsize=(8.0, 1.6 + 0.55 * max(1, len(scenarios))))
    panel = figure.subplots()
    left = np.zeros(len(scenarios))
    colors = {"ok": "tab:green"}
    spare = iter(["tab:red", "tab:orange", "tab:purple", "tab:brown", "tab:pink", "tab:gray",
                  "tab:olive", "tab:cyan", "tab:blue"] * 4)
    for kind in kinds:
        counts = np.array([int(((table["scenario"] == s) & (outcome == kind)).sum())
                           for s in scenarios])
        color = colors.get(kind) or next(spare)
        bars = panel.barh(range(len(scenarios)), counts, left=left, color=color, label=kind,
                          height=0.6)
        for bar, count in zip(bars, counts):
            if count:
                panel.text(bar.get_x() + bar.get_width() / 2, bar.get_y() + 0.3, str(count),
                           ha="center", va="center", fontsize="small", color="white")
        left += counts
    panel.set_yticks(range(len(scenarios)), [scenario_name(s) for s in scenarios])
    panel.invert_yaxis()
    panel.set_xlabel("runs")
    failed = int((table["status"] != 0).sum()) if "status" in table else 0
    panel.set_title(f"Runs by outcome: {failed} of {len(table)} failed", fontsize="medium")
    panel.legend(loc="lower center", bbox_to_anchor=(0.5, 1.08), ncol=min(4, len(kinds)),
                 fontsize="small", frameon=False)
    figure.tight_layout()
    return _save(figure, Path(outdir) / "failures.png")
