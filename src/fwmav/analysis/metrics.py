"""Tracking metrics over a time window: RMS and peak tracking error, RMS control input.

For each loop (attitude ``e_r1``, position ``e_t1``) and axis, over the samples with
``t_start <= t <= t_end``:

- ``rms_error`` = sqrt( (1/T) * integral of e(t)^2 dt ),
- ``max_error`` = max |e(t)|,
- ``rms_input`` = sqrt( (1/T) * integral of u(t)^2 dt ),

with the integrals taken by the trapezoidal rule over the samples (so non-uniform
sampling is weighted correctly) and T the time they span. A window that the run did
not cover completely, or that holds a non-finite sample, gives NaN: a partial window
is never passed off as a full one.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable

import numpy as np
import pandas as pd

from fwmav.engine.result import (
    ATTITUDE_AXES,
    POSITION_AXES,
    SimulationResult,
    atomic_output,
)

METRIC_COLUMNS = ("scenario", "loop", "axis", "rms_error", "max_error", "rms_input", "status")
LOOPS = (("attitude", ATTITUDE_AXES), ("position", POSITION_AXES))


def default_window(horizon: float) -> tuple[float, float]:
    """Metrics window: t in [5, 20] s as in the paper's runs; the second half of a shorter run."""
    if horizon > 5.0:
        return 5.0, min(20.0, horizon)
    return 0.5 * horizon, horizon


def _rms(t: np.ndarray, values: np.ndarray) -> float:
    """Time-weighted RMS of ``values`` sampled at ``t`` (trapezoidal rule)."""
    squares = values * values
    duration = t[-1] - t[0]
    if duration <= 0:
        return math.sqrt(float(np.mean(squares)))
    integral = float(np.sum(0.5 * (squares[1:] + squares[:-1]) * np.diff(t)))
    return math.sqrt(integral / duration)


def _window_problem(result: SimulationResult, t_start: float, t_end: float) -> str | None:
    """Why the window cannot be evaluated, or None if it can."""
    if not result.succeeded:
        return result.message
    t = result.t
    if t.size == 0:
        return "no samples"
    spacing = float(np.median(np.diff(t))) if t.size > 1 else 0.0
    tolerance = 0.5 * spacing + 1e-12 * max(1.0, abs(t_end))
    if t[0] > t_start + tolerance or t[-1] < t_end - tolerance:
        return (
            f"window [{t_start:g}, {t_end:g}] s not covered "
            f"(samples span {t[0]:g} to {t[-1]:g} s)"
        )
    return None


def tracking_metrics(
    result: SimulationResult, t_start: float = 5.0, t_end: float = 20.0
) -> list[dict]:
    """Tracking metrics of one run, one row per loop and axis.

    Parameters
    ----------
    result : SimulationResult
        The run to evaluate.
    t_start, t_end : float
        The evaluation window (s), inclusive at both ends.

    Returns
    -------
    list of dict
        Six rows (attitude roll/pitch/yaw, then position x/y/z) with keys
        ``scenario, loop, axis, rms_error, max_error, rms_input, status``. Errors are in
        rad (attitude) or m (position), inputs in N m or N. ``status`` is ``"ok"``, or the
        result's message if the run stopped early, or the reason the window could not
        be evaluated (not covered by the samples, empty, non-finite samples); in every
        case but ``"ok"`` the numeric values are NaN.

    Raises
    ------
    ValueError
        If ``t_end < t_start``.
    """
    if not t_end >= t_start:
        raise ValueError(f"empty window: t_start = {t_start} > t_end = {t_end}")
    problem = _window_problem(result, t_start, t_end)
    in_window = (result.t >= t_start) & (result.t <= t_end)
    if problem is None and not np.any(in_window):
        problem = f"no samples in window [{t_start:g}, {t_end:g}] s"
    t = result.t[in_window]
    rows = []
    for loop, axes in LOOPS:
        for axis in axes:
            row = {"scenario": result.scenario, "loop": loop, "axis": axis,
                   "rms_error": math.nan, "max_error": math.nan, "rms_input": math.nan,
                   "status": problem or "ok"}
            if problem is None:
                error = result[f"e_{axis}"][in_window]
                control = result[f"u_{axis}"][in_window]
                if np.all(np.isfinite(error)) and np.all(np.isfinite(control)):
                    row["rms_error"] = _rms(t, error)
                    row["max_error"] = float(np.max(np.abs(error)))
                    row["rms_input"] = _rms(t, control)
                else:
                    row["status"] = "non-finite samples in window"
            rows.append(row)
    return rows


def metrics_table(
    results: Iterable[SimulationResult], t_start: float = 5.0, t_end: float = 20.0
) -> pd.DataFrame:
    """Tracking metrics of several runs as one table.

    Parameters
    ----------
    results : iterable of SimulationResult
        The runs, in the order their rows should appear.
    t_start, t_end : float
        The evaluation window (s), see :func:`tracking_metrics`.

    Returns
    -------
    pandas.DataFrame
        Columns exactly ``scenario, loop, axis, rms_error, max_error, rms_input,
        status``; six rows per run.
    """
    rows = [row for result in results for row in tracking_metrics(result, t_start, t_end)]
    table = pd.DataFrame(rows, columns=list(METRIC_COLUMNS))
    return table.astype({"rms_error": float, "max_error": float, "rms_input": float})


def write_metrics(table: pd.DataFrame, path: str | os.PathLike) -> None:
    """Write a metrics table to CSV at full precision, atomically.

    Parameters
    ----------
    table : pandas.DataFrame
        As returned by :func:`metrics_table`.
    path : str or os.PathLike
        Target file; replaced only once completely written. Floats are written with
        17 significant digits (exact round trip), NaN as an empty field.
    """
    with atomic_output(path) as tmp:
        table.to_csv(tmp, index=False, float_format="%.17g", na_rep="", lineterminator="\n")
