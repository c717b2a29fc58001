"""The figures of He et al. (2017), Sec. V: Figs. 4-27, and a comparison of the controllers.

Each of the paper's four attitude controllers has six figures, numbered from its entry
in :data:`PAPER_FIGURES`, in the order of :data:`FIGURE_KINDS`: attitude tracking,
position tracking, attitude tracking errors ``e_r1``, position tracking errors ``e_t1``,
attitude control inputs, position control inputs. Figures are drawn on
:class:`matplotlib.figure.Figure` with an Agg canvas, so the user's pyplot backend and
global state are never touched.

Errors and inputs span many orders of magnitude over a run: the paper's runs start at
e(0) = 0.01 rad and u(0) of about -2000 N m, and settle to errors of 1e-12 to 1e-4 and
inputs of +-10 N m; on one axis the steady state is a flat line. So each axis of an error
or input figure has two panels side by side, each with the y-range of its own samples:
the *transient*, from the start to the metrics window
(:func:`fwmav.analysis.metrics.default_window`), its first sample clear of the y-axis,
and the *steady state*, the window itself, which is what ``metrics.csv`` summarises.
Two panels rather than an inset or a symmetric-log axis: each reads as an ordinary linear
plot with its own tick labels, an inset would cover part of the signal it explains, a
symmetric-log axis puts a linear and a logarithmic scale on one axis and is easily
misread, and a run that stopped before the window still shows in the transient panel
how far it got. Tracking figures (a signal
against its reference, both of the reference's size) read well over the whole run and
keep one panel per axis, with one legend above them.

The comparison names each run by :attr:`SimulationResult.label` and its controller, and
gives each run its own colour and line style (:func:`run_styles`).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from types import MappingProxyType

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from fwmav.analysis.figure_panels import (
    DPI,
    INPUT_UNITS,
    UNITS,
    draw_signal,
    differs,
    draw_tracking,
    input_legend,
    new_signal_figure,
    new_tracking_figure,
)
from fwmav.engine.result import (
    ATTITUDE_AXES,
    POSITION_AXES,
    SimulationResult,
    atomic_output,
)

#: First figure number of each attitude controller in the paper.
PAPER_FIGURES = MappingProxyType(
    {"pd": 4, "model-based": 10, "nn-full-state": 16, "nn-output-feedback": 22}
)

#: The six figures of a controller, in the paper's order.
FIGURE_KINDS = (
    "attitude_tracking",
    "position_tracking",
    "attitude_errors",
    "position_errors",
    "attitude_inputs",
    "position_inputs",
)

# How the paper's captions name each controller and its attitude input.
_CONTROLLER_PHRASES = MappingProxyType({
    "pd": ("the PD control", "u_pd"),
    "model-based": ("the model-based control", "u_r0"),
    "nn-full-state": ("the NN control with full state feedback", "u_r1"),
    "nn-output-feedback": ("the NN control with output feedback", "u_r2"),
})
_CONTROLLER_COLORS = MappingProxyType({
    "pd": "tab:red", "model-based": "tab:blue",
    "nn-full-state": "tab:green", "nn-output-feedback": "tab:purple",
})
# Further colours for runs that share a controller, and the line styles of the runs.
_SPARE_COLORS = ("tab:orange", "tab:brown", "tab:pink", "tab:gray", "tab:olive", "tab:cyan")
_LINE_STYLES = ("-", "--", "-.", ":")


def figure_caption(attitude_controller: str, kind: str) -> str:
    """The paper's caption of one figure, e.g. ``"Fig. 4. Tracking performances ..."``.

    Parameters
    ----------
    attitude_controller : str
        A key of :data:`PAPER_FIGURES`.
    kind : str
        One of :data:`FIGURE_KINDS`.

    Returns
    -------
    str
        The caption, symbols in plain text (``q_r``, ``e_r1``, ...). A controller that is
        not one of the paper's (a user's component) gets the same figures, unnumbered.
    """
    if attitude_controller not in PAPER_FIGURES:
        _check_kind(kind)
        by, u_attitude, head = f"the {attitude_controller} control", "u_r", "Figure."
    else:
        number = _figure_number(attitude_controller, kind)
        by, u_attitude = _CONTROLLER_PHRASES[attitude_controller]
        head = f"Fig. {number}."
    text = {
        "attitude_tracking": "Tracking performances of the attitude q_r",
        "position_tracking": "Tracking performances of the position q_t",
        "attitude_errors": "Tracking errors e_r1 of the attitude",
        "position_errors": "Tracking errors e_t1 of the position",
        "attitude_inputs": f"Control inputs {u_attitude} of the attitude control",
        "position_inputs": "Control inputs u_t of the position control",
    }[kind]
    return f"{head} {text} by {by}."


def figure_filename(attitude_controller: str, kind: str) -> str:
    """File name of one figure, e.g. ``"fig04_pd_attitude_tracking.png"``.

    Parameters
    ----------
    attitude_controller : str
        A key of :data:`PAPER_FIGURES`.
    kind : str
        One of :data:`FIGURE_KINDS`.

    Returns
    -------
    str
        ``<controller>_<kind>.png`` for a controller that is not one of the paper's.
    """
    name = "".join(c if c.isalnum() else "_" for c in attitude_controller)
    if attitude_controller not in PAPER_FIGURES:
        _check_kind(kind)
        return f"{name}_{kind}.png"
    return f"fig{_figure_number(attitude_controller, kind):02d}_{name}_{kind}.png"


def scenario_figures(result: SimulationResult, outdir: str | os.PathLike) -> list[Path]:
    """Write the paper's six figures of ``result.attitude_controller`` (the same six,
    unnumbered, for a controller that is not one of the paper's).

    Parameters
    ----------
    result : SimulationResult
        The run. A run that stopped early is drawn up to where it got, with its
        message on the figure.
    outdir : str or os.PathLike
        Output directory, created if missing.

    Returns
    -------
    list of pathlib.Path
        ``outdir/figNN_<controller>_<kind>.png`` in :data:`FIGURE_KINDS` order.

    """
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    # Two figures are redrawn for the six kinds: creating axes and ticks costs as much as
    # drawing them.
    layouts = {"tracking": new_tracking_figure(result), "signals": new_signal_figure(result)}
    drawn = {layout: [] for layout in layouts}
    paths = []
    for kind in FIGURE_KINDS:
        loop, what = kind.split("_")
        layout = "tracking" if what == "tracking" else "signals"
        figure, panels = layouts[layout]
        for artist in drawn[layout]:
            artist.remove()
        drawn[layout] = []
        figure.suptitle(
            f"{figure_caption(result.attitude_controller, kind)}\n"
            f"vehicle: {result.vehicle}, run: {result.label}",
            fontsize="medium",
        )
        for row, axis in enumerate(ATTITUDE_AXES if loop == "attitude" else POSITION_AXES):
            if what == "tracking":
                drawn[layout] += draw_tracking(panels[row], result, loop, axis)
            elif what == "errors":
                drawn[layout] += draw_signal(panels[row], result, f"e_{axis}",
                                             f"e_{axis} ({UNITS[loop]})")
            else:
                drawn[layout] += draw_signal(panels[row], result, f"u_{axis}",
                                             f"u_{axis} ({INPUT_UNITS[loop]})",
                                             applied=f"u_applied_{axis}")
        if what == "inputs" and any(differs(result[f"u_{a}"], result[f"u_applied_{a}"])
                                    for a in (ATTITUDE_AXES if loop == "attitude"
                                              else POSITION_AXES)):
            drawn[layout].append(input_legend(figure))
        paths.append(save_figure(figure, outdir / figure_filename(result.attitude_controller, kind)))
    return paths


#: The span of a run that the wings figure shows, s: its last wingbeats (3.4 at 34 Hz).
WINGS_SPAN = 0.1


def run_figures(result: SimulationResult, outdir: str | os.PathLike) -> list[Path]:
    """Every figure of one run (``fwmav simulate``): the six of :func:`scenario_figures`
    and, for a flapping plant, :func:`wings_figure`."""
    paths = scenario_figures(result, outdir)
    if "stroke_left" in result.names:
        paths.append(wings_figure(result, outdir))
    return paths


def wings_figure(result: SimulationResult, outdir: str | os.PathLike) -> Path:
    """Write ``outdir/wings.png``: the stroke and rotation angles of both wings over the
    last :data:`WINGS_SPAN` seconds of a flapping run (its last wingbeats), in degrees."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    figure = Figure(figsize=(7.0, 5.0), dpi=DPI)
    FigureCanvasAgg(figure)
    panels = figure.subplots(2, 1, sharex=True)
    t = result.t
    end = float(np.nanmax(t[np.isfinite(result["stroke_left"])], initial=t[0] if t.size else 0))
    shown = (t >= end - WINGS_SPAN) & (t <= end)
    for panel, angle in zip(panels, ("stroke", "rotation")):
        for side, style in (("left", dict(color="tab:blue")),
                            ("right", dict(color="tab:orange", ls="--"))):
            panel.plot(t[shown], np.degrees(result[f"{angle}_{side}"][shown]), lw=1.0,
                       label=f"{side} wing", **style)
        panel.set_ylabel(f"{angle} (deg)")
        panel.grid(True, alpha=0.3)
    panels[0].legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=2, frameon=False,
                     fontsize="small", borderaxespad=0.1)
    panels[1].set_xlabel("time (s)")
    figure.suptitle(f"The wings over the last {WINGS_SPAN:g} s\n"
                    f"vehicle: {result.vehicle}, run: {result.label}", fontsize="medium")
    figure.subplots_adjust(left=0.12, right=0.97, top=0.86, bottom=0.11, hspace=0.15)
    if not result.succeeded:
        figure.text(0.01, 0.01, f"run stopped early: {result.message.splitlines()[0]}",
                    color="tab:red", fontsize="small")
    return save_figure(figure, outdir / "wings.png")


def comparison_figure(
    results: Sequence[SimulationResult], outdir: str | os.PathLike
) -> Path:
    """Write ``outdir/comparison.png``: error norms of all runs on a log scale.

    The top panel shows the attitude error norm ||e_r1|| (rad), the bottom panel the
    position error norm ||e_t1|| (m), one line per run, labelled by the run's label
    (:attr:`SimulationResult.label`: scenario and the fields set on it) and its
    controller. Every run has its own colour and line style (:func:`run_styles`), so two
    runs of one scenario with different parameters are told apart.

    Parameters
    ----------
    results : sequence of SimulationResult
        The runs to compare; runs that stopped early end where they stopped.
    outdir : str or os.PathLike
        Output directory, created if missing.

    Returns
    -------
    pathlib.Path
        The written file.
    """
    results = list(results)
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    # The legend goes above the panels, two entries a row, so that it covers no line.
    rows = -(-len(results) // 2)
    notes = [f"{r.label}: {r.message}" for r in results if not r.succeeded]
    height = 6.5 + 0.2 * rows + 0.15 * len(notes)
    figure = Figure(figsize=(8.0, height), dpi=DPI)
    FigureCanvasAgg(figure)
    top, bottom = figure.subplots(2, 1, sharex=True)
    figure.suptitle("Tracking error norms by attitude controller", y=1 - 0.12 / height,
                    va="top")
    for result, (color, style) in zip(results, run_styles(results)):
        phrase = _CONTROLLER_PHRASES.get(result.attitude_controller)
        controller = phrase[0].removeprefix("the ") if phrase else result.attitude_controller
        label = f"{result.label}: {controller}"
        if not result.succeeded:
            label += f" (stopped at t = {result.t_stop:.3g} s)"
        for panel, axes in ((top, ATTITUDE_AXES), (bottom, POSITION_AXES)):
            norm = np.sqrt(sum(result[f"e_{axis}"] ** 2 for axis in axes))
            panel.plot(result.t, _positive(norm), color=color, ls=style, lw=1.0, label=label)
    for panel, name, unit in ((top, "||e_r1||", "rad"), (bottom, "||e_t1||", "m")):
        panel.set_yscale("log")
        if not any(np.any(np.isfinite(line.get_ydata())) for line in panel.lines):
            panel.set_ylim(1e-12, 1e-1)  # nothing positive to scale to: the paper's range
        panel.set_ylabel(f"{name} ({unit})")
        panel.grid(True, which="major", alpha=0.3)
    bottom.set_xlabel("time (s)")
    if results:
        figure.legend(handles=top.lines, loc="upper center", ncol=2, fontsize="small",
                      frameon=False, bbox_to_anchor=(0.5, 1 - 0.45 / height))
    figure.subplots_adjust(left=0.11, right=0.97, top=1 - (0.6 + 0.2 * rows) / height,
                           bottom=(0.6 + 0.15 * len(notes)) / height, hspace=0.12)
    if notes:
        figure.text(0.01, 0.01, "\n".join(notes), color="tab:red", fontsize="x-small",
                    va="bottom", ha="left")
    return save_figure(figure, outdir / "comparison.png")


def run_styles(results: Sequence[SimulationResult]) -> list[tuple[str, str]]:
    """A colour and a line style for each run of a comparison, both told apart.

    A run takes its controller's colour unless an earlier run already has it (another
    run of the controller, e.g. the same scenario with other parameters), then the
    first unused spare colour. Line styles follow the order of the runs, so that runs
    whose lines coincide (the four paper scenarios share their position loop) still
    show each colour between the dashes of the others.

    Parameters
    ----------
    results : sequence of SimulationResult

    Returns
    -------
    list of (str, str)
        Matplotlib colour and line style, in the order of ``results``.
    """
    palette = (*_CONTROLLER_COLORS.values(), *_SPARE_COLORS)
    used = []
    for i, result in enumerate(results):
        color = _CONTROLLER_COLORS.get(result.attitude_controller)
        if color is None or color in used:
            free = [c for c in palette if c not in used]
            color = free[0] if free else palette[i % len(palette)]
        used.append(color)
    return [(color, _LINE_STYLES[i % len(_LINE_STYLES)]) for i, color in enumerate(used)]


def _check_controller(attitude_controller: str) -> None:
    if attitude_controller not in PAPER_FIGURES:
        raise ValueError(
            f"no paper figures for attitude controller {attitude_controller!r}; "
            f"known: {', '.join(PAPER_FIGURES)}"
        )


def _check_kind(kind: str) -> None:
    if kind not in FIGURE_KINDS:
        raise ValueError(f"unknown figure kind {kind!r}; known: {', '.join(FIGURE_KINDS)}")


def _figure_number(attitude_controller: str, kind: str) -> int:
    _check_controller(attitude_controller)
    _check_kind(kind)
    return PAPER_FIGURES[attitude_controller] + FIGURE_KINDS.index(kind)


def _positive(values: np.ndarray) -> np.ndarray:
    """Values usable on a log axis: zero, negative and non-finite entries become NaN."""
    return np.where(np.isfinite(values) & (values > 0), values, np.nan)


def save_figure(figure: Figure, path: Path) -> Path:
    """Write ``figure`` to ``path`` as PNG, atomically (complete or absent)."""
    with atomic_output(path) as tmp:
        # Fast zlib level: encoding at the default level costs as much as drawing.
        figure.savefig(tmp, format="png", dpi=DPI, pil_kwargs={"compress_level": 1})
    return path
