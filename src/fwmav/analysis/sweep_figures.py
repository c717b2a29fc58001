"""Summary figures of a sweep: error distributions per scenario and a map of the failures."""
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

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
    """``errors.png``: histograms of the attitude and position RMS errors per scenario (log x)."""
    figure = Figure(figsize=(8.0, 6.0))
    panels = figure.subplots(2, 1)
    for panel, loop, unit in zip(panels, ("attitude", "position"), ("rad", "m")):
        column = f"{loop}_rms_error"
        values = table[column][np.isfinite(table[column]) & (table[column] > 0)] \
            if column in table else []
        if len(values):
            lo, hi = np.log10(values.min()), np.log10(values.max())
            bins = np.logspace(lo - 0.05, hi + 0.05, 30)
            for name, group in table.groupby("scenario"):
                v = group[column][np.isfinite(group[column]) & (group[column] > 0)]
                failed = int((group["status"] != 0).sum())
                panel.hist(v, bins=bins, histtype="step", lw=1.5,
                           label=f"{name} ({len(v)} runs, {failed} failed)")
            panel.set_xscale("log")
            panel.legend(fontsize="small")
        panel.set_xlabel(f"RMS {loop} error norm, t in the metrics window ({unit})")
        panel.set_ylabel("runs")
    figure.suptitle("Error distributions per scenario")
    figure.tight_layout()
    return _save(figure, Path(outdir) / "errors.png")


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
