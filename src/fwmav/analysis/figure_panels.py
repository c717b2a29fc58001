"""Panels of the paper's figures: the layouts and how one signal is drawn on them.

A tracking figure is three stacked panels, one per axis, over the whole run. An error or
input figure has two panels per axis: the *transient*, from the start of the run to the
start of the metrics window (:func:`fwmav.analysis.metrics.default_window`), and the
*steady state*, the metrics window itself. Each panel's y-range is that of its own data,
so the steady state is not squashed by the start-up transient (see :mod:`.figures`).
"""

from __future__ import annotations

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.transforms import blended_transform_factory

from fwmav.analysis.metrics import default_window
from fwmav.engine.result import SimulationResult

DPI = 100
UNITS = {"attitude": "rad", "position": "m"}
INPUT_UNITS = {"attitude": "N m", "position": "N"}
_MARGIN = 0.05  # fraction of the data range left free above and below a signal
_LINE = dict(color="red", lw=1.0)
_REFERENCE = dict(color="blue", ls="--", lw=1.0)
_APPLIED = dict(color="black", ls="--", lw=0.8)


def signal_window(result: SimulationResult) -> tuple[float, float]:
    """The metrics window ``(t_start, t_end)`` of a run, in seconds.

    Parameters
    ----------
    result : SimulationResult
        The run; its last sample time is the horizon (a run that stopped early keeps its
        sample times up to the horizon, with NaN after the stop).

    Returns
    -------
    tuple of float
        :func:`~fwmav.analysis.metrics.default_window` of the last sample time, clipped to
        start no earlier than the first sample; ``(0.5, 1)`` for a run without a time span.
    """
    t = result.t
    if t.size < 2 or not t[-1] > t[0]:
        t0 = float(t[0]) if t.size else 0.0
        return t0 + 0.5, t0 + 1.0
    t_start, t_end = default_window(float(t[-1]))
    return max(t_start, float(t[0])), t_end


def new_tracking_figure(result: SimulationResult) -> tuple[Figure, np.ndarray]:
    """Three stacked panels over the whole run, with the run's early stop marked."""
    figure = _figure((7.0, 6.5), result)
    panels = figure.subplots(3, 1, sharex=True)
    figure.subplots_adjust(left=0.13, right=0.97, top=0.9, bottom=0.12, hspace=0.25)
    for panel in panels:
        _style(panel, result)
    # One legend for the three axes, above the top panel: it never covers a curve.
    panels[0].legend([Line2D([], [], **_LINE), Line2D([], [], **_REFERENCE)],
                     ["actual", "desired"], loc="lower right", bbox_to_anchor=(1.0, 1.0),
                     ncol=2, fontsize="small", frameon=False, borderaxespad=0.1)
    _label_axes(figure, panels[:, None])
    if result.t.size > 1 and result.t[-1] > result.t[0]:
        panels[-1].set_xlim(result.t[0], result.t[-1])
    return figure, panels


def new_signal_figure(result: SimulationResult) -> tuple[Figure, np.ndarray]:
    """Three rows (one per axis) of a transient and a steady-state panel.

    Returns
    -------
    figure : matplotlib.figure.Figure
    panels : ndarray of Axes, shape (3, 2)
        Column 0 the transient (start of the run to the start of the metrics window),
        column 1 the metrics window.
    """
    t_start, t_end = signal_window(result)
    t0 = float(result.t[0]) if result.t.size else t_start - 0.5 * (t_end - t_start)
    figure = _figure((9.0, 6.5), result)
    panels = figure.subplots(3, 2, sharex="col", gridspec_kw={"width_ratios": (1.0, 2.0)})
    figure.subplots_adjust(left=0.09, right=0.98, top=0.86, bottom=0.12, hspace=0.3,
                           wspace=0.16)
    for panel in panels.flat:
        _style(panel, result)
    # A margin before t0: the transient's first samples are not drawn under the y-axis.
    panels[0, 0].set_xlim(t0 - 0.03 * (t_start - t0), t_start)
    panels[0, 1].set_xlim(t_start, t_end)
    # Column headings as plain texts: a title would be placed anew at every drawing.
    for panel, heading in ((panels[0, 0], f"transient, t < {t_start:g} s"),
                           (panels[0, 1], f"metrics window, {t_start:g} s ≤ t ≤ {t_end:g} s")):
        panel.text(1.0, 1.1, heading, transform=panel.transAxes, ha="right", va="bottom",
                   fontsize="small")
    _label_axes(figure, panels)
    return figure, panels


def draw_tracking(panel, result: SimulationResult, loop: str, axis: str) -> list:
    """Draw one axis and its reference over the whole run; return the new artists."""
    artists = [*panel.plot(result.t, finite(result[axis]), **_LINE),
               *panel.plot(result.t, finite(result[f"{axis}_ref"]), **_REFERENCE)]
    panel.set_ylabel(f"{axis} ({UNITS[loop]})")
    panel.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4), useOffset=False)
    panel.relim()  # forget the limits of the previous figure's lines
    panel.autoscale_view(scalex=False)
    return artists


def draw_signal(pair, result: SimulationResult, name: str, ylabel: str,
                applied: str | None = None) -> list:
    """Draw one error or input signal on a (transient, steady-state) pair of panels.

    Each panel gets only its own samples and a y-range fitted to them. A panel without
    finite samples says why instead (e.g. the run stopped before the window). An input's
    ``applied`` signal (after the actuators) is drawn dashed over the commanded one where
    the two differ anywhere in the run, and the y-range then holds both.

    Parameters
    ----------
    pair : sequence of two Axes
        The transient and the steady-state panel of one row of :func:`new_signal_figure`.
    result : SimulationResult
    name : str
        The signal, e.g. ``"e_roll"`` (errors get a power-of-ten factor on their axis).
    ylabel : str
        Label of the row, e.g. ``"e_roll (rad)"``.
    applied : str, optional
        The input after the actuators, e.g. ``"u_applied_roll"``.

    Returns
    -------
    list
        The new artists, to be removed before the next figure is drawn on the panels.
    """
    t, values = result.t, finite(result[name])
    second = None
    if applied is not None and not differs(result[name], result[applied]):
        applied = None
    if applied is not None:
        second = finite(result[applied])
    t_start, t_end = signal_window(result)
    first = int(np.searchsorted(t, t_start, side="left"))
    last = int(np.searchsorted(t, t_end, side="right"))
    # The transient reaches the window's first sample, so that the two panels join.
    parts = (slice(0, min(first + 1, t.size)), slice(first, last))
    scilimits = (0, 0) if name.startswith("e_") else (-3, 4)  # errors: 1e-12 to 1e-1
    artists = []
    for column, (panel, part) in enumerate(zip(pair, parts)):
        artists += panel.plot(t[part], values[part], **_LINE)
        shown = values[part]
        if second is not None:
            artists += panel.plot(t[part], second[part], **_APPLIED)
            shown = np.concatenate((shown, second[part]))
        limits = data_limits(shown)
        panel.tick_params(axis="y", labelleft=limits is not None)
        if limits is None:
            panel.set_ylim(-1.0, 1.0)
            artists.append(panel.text(0.5, 0.5, _no_data(result, in_window=column == 1),
                                      transform=panel.transAxes, ha="center", va="center",
                                      fontsize="small", color="tab:red"))
        else:
            panel.set_ylim(*limits)
        panel.ticklabel_format(axis="y", style="sci", scilimits=scilimits, useOffset=False)
    pair[0].set_ylabel(ylabel)
    return artists


def differs(a: np.ndarray, b: np.ndarray) -> bool:
    """True if two signals differ at some sample (NaN equal to NaN)."""
    return not np.array_equal(a, b, equal_nan=True)


def input_legend(figure: Figure) -> object:
    """The legend of an input figure whose applied inputs differ from the commanded."""
    return figure.legend([Line2D([], [], **_LINE), Line2D([], [], **_APPLIED)],
                         ["commanded", "applied (after the actuators)"], loc="lower right",
                         bbox_to_anchor=(0.99, 0.0), ncol=2, fontsize="small", frameon=False)


def data_limits(values: np.ndarray) -> tuple[float, float] | None:
    """A y-range holding the finite ``values`` with a margin; None if there are none."""
    values = values[np.isfinite(values)]
    if values.size == 0:
        return None
    low, high = float(values.min()), float(values.max())
    size = max(abs(low), abs(high))
    if high - low <= 1e-12 * size:  # constant: a range around it
        pad = _MARGIN * size if size > 0 else 1.0
    else:
        pad = _MARGIN * (high - low)
    return low - pad, high + pad


def finite(values: np.ndarray) -> np.ndarray:
    """Values with non-finite entries replaced by NaN (drawn as gaps)."""
    return np.where(np.isfinite(values), values, np.nan)


def _no_data(result: SimulationResult, *, in_window: bool) -> str:
    where = "in the metrics window" if in_window else "before the metrics window"
    if not result.succeeded and np.isfinite(result.t_stop):
        return f"no samples {where}:\nthe run stopped at t = {result.t_stop:.3g} s"
    return f"no finite samples {where}"


def _figure(size: tuple[float, float], result: SimulationResult) -> Figure:
    figure = Figure(figsize=size, dpi=DPI)
    FigureCanvasAgg(figure)
    if not result.succeeded:
        figure.text(0.01, 0.01, f"run stopped early: {result.message}", color="tab:red",
                    fontsize="small", va="bottom", ha="left")
    return figure


def _label_axes(figure: Figure, panels: np.ndarray) -> None:
    """A time axis on the bottom row only, and axis labels at fixed places.

    Hidden upper time axes draw no ticks, and a fixed label is not placed anew beside
    its tick labels at every drawing: both halve the cost of drawing six panels.
    """
    for panel in panels[:, 0]:
        panel.yaxis.set_label_coords(
            0.01, 0.5, transform=blended_transform_factory(figure.transFigure, panel.transAxes))
        panel.yaxis.label.set_verticalalignment("top")  # the rotated text's left edge
    for panel in panels[:-1].flat:
        panel.xaxis.set_visible(False)
    for panel in panels[-1]:
        panel.set_xlabel("time (s)")
        panel.xaxis.set_label_coords(0.5, -0.2)


def _style(panel, result: SimulationResult) -> None:
    panel.locator_params(nbins=4)  # few tick labels: text layout dominates drawing
    panel.grid(True, axis="y", alpha=0.3)
    if not result.succeeded and np.isfinite(result.t_stop):
        panel.axvline(result.t_stop, color="tab:red", ls=":", lw=1.0)
