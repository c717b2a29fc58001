"""Summary figures of a sweep: error distributions per scenario and a map of the failures.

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
        panels[-1, column].set_xlabel(f"RMS {loop} error norm in the metrics window ({unit})")
    figure.suptitle("Error distributions per scenario")
    figure.tight_layout()
    return _save(figure, Path(outdir) / "errors.png")


def _positive(values):
    """The finite, positive entries of ``values`` (those a log axis can show)."""
    values = np.asarray(values, dtype=float)
    return values[np.isfinite(values) & (values > 0)]


def failure_map(table, outdir):
    """``failures.png``: the runs over the first two swept parameters, failures marked."""
    params = parameter_columns(table)
    scenarios = sorted(table["scenario"].unique())
    figure = Figure(figsize=(4.5 * len(scenarios), 4.0))
    panels = np.atleast_1d(figure.subplots(1, len(scenarios), squeeze=False)[0])
    for panel, name in zip(panels, scenarios):
        group = table[table["scenario"] == name]
        x = group[params[0]] if params else group["run_id"]
        y = group[params[1]] if len(params) > 1 else np.zeros(len(group))
        ok = group["status"] == 0
        panel.scatter(x[ok], np.asarray(y)[ok], s=12, c="tab:blue", label="ok")
        panel.scatter(x[~ok], np.asarray(y)[~ok], s=24, c="tab:red", marker="x", label="failed")
        panel.set_title(f"{name}: {int((~ok).sum())} of {len(group)} failed", fontsize="medium")
        panel.set_xlabel(params[0] if params else "run_id")
        panel.set_ylabel(params[1] if len(params) > 1 else "")
        panel.legend(fontsize="small")
    figure.tight_layout()
    return _save(figure, Path(outdir) / "failures.png")
