"""Several runs on one figure (``fwmav plot RUN RUN …``): one figure per signal group, one
line per run, each run in its own colour and line style (:func:`.figures.run_styles`) and
named by its label.

A group is three signals of one kind (:data:`GROUPS`); a list of signal names given by the
user makes one figure of its own. Tracking signals (the state against its reference) are
drawn over the whole run, the reference of the first run dashed in grey. Errors and inputs
get the two panels of the paper's figures (:mod:`.figure_panels`), the transient and the
metrics window, each with the y-range of its own samples.
"""
from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from fwmav.analysis.figure_panels import DPI, data_limits, finite, signal_window
from fwmav.analysis.figures import run_styles, save_figure
from fwmav.engine.result import ATTITUDE_AXES, POSITION_AXES, SimulationResult

#: The signal groups of an overlay: name -> (signals, unit, drawn as tracking).
GROUPS = {
    "attitude": (ATTITUDE_AXES, "rad", True),
    "position": (POSITION_AXES, "m", True),
    "attitude_errors": (tuple(f"e_{a}" for a in ATTITUDE_AXES), "rad", False),
    "position_errors": (tuple(f"e_{a}" for a in POSITION_AXES), "m", False),
    "attitude_inputs": (tuple(f"u_{a}" for a in ATTITUDE_AXES), "N m", False),
    "position_inputs": (tuple(f"u_{a}" for a in POSITION_AXES), "N", False),
    "rates": (("roll_rate", "pitch_rate", "yaw_rate"), "rad/s", False),
    "velocities": (("vx", "vy", "vz"), "m/s", False),
    "attitude_disturbances": (tuple(f"d_{a}" for a in ATTITUDE_AXES), "N m", False),
    "position_disturbances": (tuple(f"d_{a}" for a in POSITION_AXES), "N", False),
    "wings": (("stroke_left", "stroke_right", "rotation_left", "rotation_right"), "rad",
              False),
}
#: The groups drawn when none are asked for: the six of the paper's figures.
DEFAULT_GROUPS = ("attitude", "position", "attitude_errors", "position_errors",
                  "attitude_inputs", "position_inputs")


def distinct_labels(results: Sequence[SimulationResult], names: Sequence[str]) -> list[str]:
    """A label per run that tells it apart: its own label, then ``on VEHICLE``, then the
    name of its directory (``names``) where two would still read the same."""
    labels = [r.label for r in results]
    if len(set(labels)) < len(labels):
        labels = [f"{r.label} on {r.vehicle}" for r in results]
    if len(set(labels)) < len(labels):
        labels = [f"{label} ({name})" for label, name in zip(labels, names)]
    return labels


def overlay_figures(results: Sequence[SimulationResult], labels: Sequence[str],
                    groups: Sequence[str | tuple[str, ...]],
                    outdir: str | os.PathLike) -> list[Path]:
    """Write one overlay figure per group into ``outdir``: ``GROUP.png`` for a group of
    :data:`GROUPS`, ``signals.png`` for a tuple of signal names.

    Raises
    ------
    KeyError
        If a signal of a tuple is not recorded by every run (named in the message).
    """
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    paths = []
    for group in groups:
        if isinstance(group, str):
            names, unit, tracking = GROUPS[group]
            if not all(n in r.names for r in results for n in names):
                continue        # e.g. the wings of a rigid-body run
            title, file = group.replace("_", " "), f"{group}.png"
        else:
            names, unit, tracking, title, file = group, "", False, "signals", "signals.png"
        paths.append(_overlay(results, labels, names, unit, tracking, title, outdir / file))
    return paths


def _overlay(results, labels, names, unit, tracking, title, path):
    rows = len(names)
    columns = 1 if tracking else 2
    height = 1.9 * rows + 1.4 + 0.2 * len(results)
    figure = Figure(figsize=(9.0, height), dpi=DPI)
    FigureCanvasAgg(figure)
    panels = np.asarray(figure.subplots(rows, columns, sharex="col", squeeze=False,
                                        gridspec_kw={"width_ratios": (1.0,) if tracking
                                                     else (1.0, 2.0)}))
    t_start, t_end = signal_window(results[0])
    styles = run_styles(results)
    handles, desired = [], None
    for row, name in enumerate(names):
        for column in range(columns):
            panel = panels[row, column]
            shown = []
            for result, label, (color, style) in zip(results, labels, styles):
                t, values = result.t, finite(result[name])
                if columns == 2:
                    part = (t <= t_start) if column == 0 else (t >= t_start) & (t <= t_end)
                    t, values = t[part], values[part]
                line, = panel.plot(t, values, color=color, ls=style, lw=1.0, label=label)
                shown.append(values)
                if row == 0 and column == 0:
                    handles.append(line)
            if tracking and f"{name}_ref" in results[0].names:
                reference, = panel.plot(results[0].t, finite(results[0][f"{name}_ref"]),
                                        color="0.5", ls="--", lw=0.8, label="desired")
                desired = desired or reference
            limits = data_limits(np.concatenate(shown)) if shown else None
            if limits is not None:
                panel.set_ylim(*limits)
            panel.grid(True, axis="y", alpha=0.3)
            panel.locator_params(nbins=4)
            panel.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4), useOffset=False)
        panels[row, 0].set_ylabel(f"{name} ({unit})" if unit else name)
    for column in range(columns):
        panels[-1, column].set_xlabel("time (s)")
    if columns == 2:
        panels[0, 0].set_title(f"transient, t < {t_start:g} s", fontsize="small", loc="right")
        panels[0, 1].set_title(f"metrics window, {t_start:g} s ≤ t ≤ {t_end:g} s",
                               fontsize="small", loc="right")
    if desired is not None:
        handles.append(desired)
    legend_rows = -(-len(handles) // 2)
    figure.legend(handles=handles, loc="upper center", ncol=2, fontsize="small",
                  frameon=False, bbox_to_anchor=(0.5, 1 - 0.5 / height))
    figure.suptitle(f"{title} of {len(results)} runs", y=1 - 0.12 / height, va="top")
    stopped = [f"{label}: stopped at t = {r.t_stop:.3g} s ({r.message.splitlines()[0]})"
               for r, label in zip(results, labels) if not r.succeeded]
    figure.subplots_adjust(left=0.1, right=0.98, hspace=0.3, wspace=0.18,
                           top=1 - (0.75 + 0.2 * legend_rows) / height,
                           bottom=(0.55 + 0.15 * len(stopped)) / height)
    if stopped:
        figure.text(0.01, 0.01, "\n".join(stopped), color="tab:red", fontsize="x-small",
                    va="bottom")
    return save_figure(figure, path)
