"""The figures of He et al. (2017), Sec. V: Figs. 4-27, and a comparison of the controllers.

Each of the paper's four attitude controllers has six figures, numbered from its entry
in :data:`PAPER_FIGURES`, in the order of :data:`FIGURE_KINDS`: attitude tracking,
position tracking, attitude tracking errors ``e_r1``, position tracking errors ``e_t1``,
attitude control inputs, position control inputs. Figures are drawn on
:class:`matplotlib.figure.Figure` with an Agg canvas, so the user's pyplot backend and
global state are never touched.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from types import MappingProxyType

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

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
_UNITS = {"attitude": "rad", "position": "m"}
_INPUT_UNITS = {"attitude": "N m", "position": "N"}
_DPI = 100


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
        The caption, symbols in plain text (``q_r``, ``e_r1``, ...).
    """
    number = _figure_number(attitude_controller, kind)
    by, u_attitude = _CONTROLLER_PHRASES[attitude_controller]
    text = {
        "attitude_tracking": "Tracking performances of the attitude q_r",
        "position_tracking": "Tracking performances of the position q_t",
        "attitude_errors": "Tracking errors e_r1 of the attitude",
        "position_errors": "Tracking errors e_t1 of the position",
        "attitude_inputs": f"Control inputs {u_attitude} of the attitude control",
        "position_inputs": "Control inputs u_t of the position control",
    }[kind]
    return f"Fig. {number}. {text} by {by}."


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
    """
    number = _figure_number(attitude_controller, kind)
    return f"fig{number:02d}_{attitude_controller.replace('-', '_')}_{kind}.png"


def scenario_figures(result: SimulationResult, outdir: str | os.PathLike) -> list[Path]:
    """Write the paper's six figures of ``result.attitude_controller``.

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

    Raises
    ------
    ValueError
        If the attitude controller is not one of the paper's.
    """
    _check_controller(result.attitude_controller)
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    # One figure is redrawn for the six kinds: creating axes and ticks costs as much as
    # drawing them.
    figure, panels = _new_figure(result)
    paths, drawn = [], []
    for kind in FIGURE_KINDS:
        for artist in drawn:
            artist.remove()
        loop, what = kind.split("_")
        axes = ATTITUDE_AXES if loop == "attitude" else POSITION_AXES
        figure.suptitle(
            f"{figure_caption(result.attitude_controller, kind)}\n"
            f"vehicle: {result.vehicle}, scenario: {result.scenario}",
            fontsize="medium",
        )
        drawn = [artist for panel, axis in zip(panels, axes)
                 for artist in _draw_panel(panel, result, loop, what, axis)]
        paths.append(_save(figure, outdir / figure_filename(result.attitude_controller, kind)))
    return paths


def comparison_figure(
    results: Sequence[SimulationResult], outdir: str | os.PathLike
) -> Path:
    """Write ``outdir/comparison.png``: error norms of all runs on a log scale.

    The top panel shows the attitude error norm ||e_r1|| (rad), the bottom panel the
    position error norm ||e_t1|| (m), one line per run, labelled by its controller.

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
    figure = Figure(figsize=(8.0, 6.5), dpi=_DPI)
    FigureCanvasAgg(figure)
    top, bottom = figure.subplots(2, 1, sharex=True)
    figure.suptitle("Tracking error norms by attitude controller")
    controllers = [r.attitude_controller for r in results]
    notes = []
    for result in results:
        phrase = _CONTROLLER_PHRASES.get(result.attitude_controller)
        label = phrase[0].removeprefix("the ") if phrase else result.attitude_controller
        if controllers.count(result.attitude_controller) > 1:
            label += f" [{result.scenario}]"
        if not result.succeeded:
            label += f" (stopped at t = {result.t_stop:.3g} s)"
            notes.append(f"{result.scenario}: {result.message}")
        color = _CONTROLLER_COLORS.get(result.attitude_controller)
        for panel, axes in ((top, ATTITUDE_AXES), (bottom, POSITION_AXES)):
            norm = np.sqrt(sum(result[f"e_{axis}"] ** 2 for axis in axes))
            panel.plot(result.t, _positive(norm), color=color, lw=1.0, label=label)
    for panel, name, unit in ((top, "||e_r1||", "rad"), (bottom, "||e_t1||", "m")):
        panel.set_yscale("log")
        if not any(np.any(np.isfinite(line.get_ydata())) for line in panel.lines):
            panel.set_ylim(1e-12, 1e-1)  # nothing positive to scale to: the paper's range
        panel.set_ylabel(f"{name} ({unit})")
        panel.grid(True, which="major", alpha=0.3)
    bottom.set_xlabel("time (s)")
    if results:
        top.legend(loc="upper right", fontsize="small")
    figure.subplots_adjust(left=0.11, right=0.97, top=0.92, bottom=0.1 + 0.02 * len(notes),
                           hspace=0.12)
    if notes:
        figure.text(0.01, 0.01, "\n".join(notes), color="tab:red", fontsize="x-small",
                    va="bottom", ha="left")
    return _save(figure, outdir / "comparison.png")


def _check_controller(attitude_controller: str) -> None:
    if attitude_controller not in PAPER_FIGURES:
        raise ValueError(
            f"no paper figures for attitude controller {attitude_controller!r}; "
            f"known: {', '.join(PAPER_FIGURES)}"
        )


def _figure_number(attitude_controller: str, kind: str) -> int:
    _check_controller(attitude_controller)
    if kind not in FIGURE_KINDS:
        raise ValueError(f"unknown figure kind {kind!r}; known: {', '.join(FIGURE_KINDS)}")
    return PAPER_FIGURES[attitude_controller] + FIGURE_KINDS.index(kind)


def _new_figure(result: SimulationResult) -> tuple[Figure, np.ndarray]:
    """Three stacked panels sharing the time axis, with the run's early stop marked."""
    figure = Figure(figsize=(7.0, 6.5), dpi=_DPI)
    FigureCanvasAgg(figure)
    panels = figure.subplots(3, 1, sharex=True)
    figure.subplots_adjust(left=0.13, right=0.97, top=0.9, bottom=0.12, hspace=0.25)
    for panel in panels:
        panel.locator_params(nbins=5)  # fewer tick labels: text layout dominates drawing
        panel.grid(True, alpha=0.3)
        if not result.succeeded and np.isfinite(result.t_stop):
            panel.axvline(result.t_stop, color="tab:red", ls=":", lw=1.0)
    panels[-1].set_xlabel("time (s)")
    if result.t.size > 1 and result.t[-1] > result.t[0]:
        panels[-1].set_xlim(result.t[0], result.t[-1])
    if not result.succeeded:
        figure.text(0.01, 0.01, f"run stopped early: {result.message}", color="tab:red",
                    fontsize="small", va="bottom", ha="left")
    return figure, panels


def _draw_panel(panel, result: SimulationResult, loop: str, what: str, axis: str) -> list:
    """Draw one axis of one figure (tracking, error or input); return the new artists."""
    t = result.t
    if what == "tracking":
        artists = [
            *panel.plot(t, _finite(result[axis]), color="red", lw=1.0, label=axis),
            *panel.plot(t, _finite(result[f"{axis}_ref"]), color="blue", ls="--", lw=1.0,
                        label=f"{axis} desired"),
        ]
        artists.append(panel.legend(handles=artists, loc="upper right", fontsize="x-small"))
        panel.set_ylabel(f"{axis} ({_UNITS[loop]})")
        scilimits = (-3, 4)
    elif what == "errors":
        artists = panel.plot(t, _finite(result[f"e_{axis}"]), color="red", lw=1.0)
        panel.set_ylabel(f"e_{axis} ({_UNITS[loop]})")
        scilimits = (0, 0)  # errors span 1e-12 to 1e-1: always a power-of-ten factor
    else:
        artists = panel.plot(t, _finite(result[f"u_{axis}"]), color="red", lw=1.0)
        panel.set_ylabel(f"u_{axis} ({_INPUT_UNITS[loop]})")
        scilimits = (-3, 4)
    panel.ticklabel_format(axis="y", style="sci", scilimits=scilimits, useOffset=False)
    panel.relim()  # forget the limits of the previous figure's lines
    panel.autoscale_view(scalex=False)
    return artists


def _finite(values: np.ndarray) -> np.ndarray:
    """Values with non-finite entries replaced by NaN (drawn as gaps)."""
    return np.where(np.isfinite(values), values, np.nan)


def _positive(values: np.ndarray) -> np.ndarray:
    """Values usable on a log axis: zero, negative and non-finite entries become NaN."""
    return np.where(np.isfinite(values) & (values > 0), values, np.nan)


def _save(figure: Figure, path: Path) -> Path:
    with atomic_output(path) as tmp:
        # Fast zlib level: encoding at the default level costs as much as drawing.
        figure.savefig(tmp, format="png", dpi=_DPI, pil_kwargs={"compress_level": 1})
    return path
