"""Tracking metrics over a time window: RMS and peak tracking error, RMS control input.

For each loop (attitude ``e_r1``, position ``e_t1``) and axis, over the samples with
``t_start <= t <= t_end``:

- ``rms_error`` = sqrt( (1/T) * integral of e(t)^2 dt ),
- ``max_error`` = max |e(t)|,
- ``rms_input`` = sqrt( (1/T) * integral of u(t)^2 dt ),

with the integrals taken by the trapezoidal rule over the samples (so non-uniform
sampling is weighted correctly) and T the time they span. A window that the run did
not cover completely, or that holds a non-finite sample, gives NaN: a partial window
is never passed off as a full one. Every row records its window (``t_start``,
``t_end``), the run's ``label`` and an outcome (:class:`fwmav.status.Outcome`): its
label in ``status``, the words in ``message``.
"""

from __future__ import annotations

import csv
import math
import os
from collections.abc import Iterable
from typing import TYPE_CHECKING

import numpy as np

from fwmav.engine.result import (
    ATTITUDE_AXES,
    POSITION_AXES,
    SimulationResult,
    atomic_output,
)

from fwmav.status import Outcome, outcome

if TYPE_CHECKING:
    import pandas

METRIC_COLUMNS = ("scenario", "label", "loop", "axis", "t_start", "t_end", "rms_error",
                  "max_error", "rms_input", "status", "message")
LOOPS = (("attitude", ATTITUDE_AXES), ("position", POSITION_AXES))


def default_window(horizon: float) -> tuple[float, float]:
    """Metrics window: t in [5, 20] s as in the paper's runs; the second half of a shorter run."""
    if horizon > 5.0:
        return 5.0, min(20.0, horizon)
    return 0.5 * horizon, horizon


def _window(result: SimulationResult, t_start: float | None,
            t_end: float | None) -> tuple[float, float]:
    """The window asked for; what is not given comes from :func:`default_window` of the run."""
    if t_start is None or t_end is None:
        start, end = default_window(float(result.t[-1]) if result.t.size else 0.0)
        t_start = start if t_start is None else t_start
        t_end = end if t_end is None else t_end
    return float(t_start), float(t_end)


def _rms(t: np.ndarray, values: np.ndarray) -> float:
    """Time-weighted RMS of ``values`` sampled at ``t`` (trapezoidal rule)."""
    squares = values * values
    duration = t[-1] - t[0]
    if duration <= 0:
        return math.sqrt(float(np.mean(squares)))
    integral = float(np.sum(0.5 * (squares[1:] + squares[:-1]) * np.diff(t)))
    return math.sqrt(integral / duration)


def _run_outcome(result: SimulationResult) -> tuple[Outcome | None, str]:
    try:
        return outcome(result.status), result.message
    except ValueError:
        return None, result.message


def _window_problem(result: SimulationResult, t_start: float,
                    t_end: float) -> tuple[str, str] | None:
    """``(status label, message)`` of why the window cannot be evaluated, or None if it can."""
    if not result.succeeded:
        run, message = _run_outcome(result)
        return (run.label if run is not None else f"unknown_{result.status}"), message
    t = result.t
    if t.size == 0:
        return Outcome.WINDOW_NOT_COVERED.label, "no samples"
    spacing = float(np.median(np.diff(t))) if t.size > 1 else 0.0
    tolerance = 0.5 * spacing + 1e-12 * max(1.0, abs(t_end))
    if t[0] > t_start + tolerance or t[-1] < t_end - tolerance:
        return (Outcome.WINDOW_NOT_COVERED.label,
                f"window [{t_start:g}, {t_end:g}] s not covered "
                f"(samples span {t[0]:g} to {t[-1]:g} s)")
    if not np.any((t >= t_start) & (t <= t_end)):
        return (Outcome.WINDOW_NOT_COVERED.label,
                f"no samples in window [{t_start:g}, {t_end:g}] s")
    return None


def tracking_metrics(
    result: SimulationResult, t_start: float | None = None, t_end: float | None = None
) -> list[dict]:
    """Tracking metrics of one run, one row per loop and axis.

    Parameters
    ----------
    result : SimulationResult
        The run to evaluate.
    t_start, t_end : float, optional
        The evaluation window (s), inclusive at both ends. By default
        :func:`default_window` of the run's horizon (its last sample time), the window
        that the command line uses: [5, 20] s for the paper's 20 s runs.

    Returns
    -------
    list of dict
        Six rows (attitude roll/pitch/yaw, then position x/y/z) with the keys of
        :data:`METRIC_COLUMNS`. Errors are in rad (attitude) or m (position), inputs in
        N m or N. ``status`` is the label of an :class:`fwmav.status.Outcome`: ``ok``,
        the run's outcome if it stopped early (``pitch_limit``, ...), or
        ``window_not_covered`` / ``non_finite_samples`` if the window cannot be
        evaluated; ``message`` says it in words. In every case but ``ok`` the numeric
        values are NaN.

    Raises
    ------
    ValueError
        If ``t_end < t_start``.
    """
    t_start, t_end = _window(result, t_start, t_end)
    if not t_end >= t_start:
        raise ValueError(f"empty window: t_start = {t_start} > t_end = {t_end}")
    problem = _window_problem(result, t_start, t_end)
    in_window = (result.t >= t_start) & (result.t <= t_end)
    t = result.t[in_window]
    status, message = problem or (Outcome.OK.label, Outcome.OK.message)
    rows = []
    for loop, axes in LOOPS:
        for axis in axes:
            row = {"scenario": result.scenario, "label": result.label, "loop": loop,
                   "axis": axis, "t_start": t_start, "t_end": t_end, "rms_error": math.nan,
                   "max_error": math.nan, "rms_input": math.nan, "status": status,
                   "message": message}
            if problem is None:
                error = result[f"e_{axis}"][in_window]
                control = result[f"u_{axis}"][in_window]
                if np.all(np.isfinite(error)) and np.all(np.isfinite(control)):
                    row["rms_error"] = _rms(t, error)
                    row["max_error"] = float(np.max(np.abs(error)))
                    row["rms_input"] = _rms(t, control)
                else:
                    row["status"] = Outcome.NON_FINITE_SAMPLES.label
                    row["message"] = (f"non-finite samples of e_{axis} or u_{axis} in window "
                                      f"[{t_start:g}, {t_end:g}] s")
            rows.append(row)
    return rows


def metrics_rows(
    results: Iterable[SimulationResult], t_start: float | None = None,
    t_end: float | None = None
) -> list[dict]:
    """The rows of :func:`metrics_table` as dicts, without pandas (the command line's path)."""
    return [row for result in results for row in tracking_metrics(result, t_start, t_end)]


def metrics_table(
    results: Iterable[SimulationResult], t_start: float | None = None,
    t_end: float | None = None
) -> pandas.DataFrame:
    """Tracking metrics of several runs as one table.

    Parameters
    ----------
    results : iterable of SimulationResult
        The runs, in the order their rows should appear.
    t_start, t_end : float, optional
        The evaluation window (s), see :func:`tracking_metrics`; by default each run's
        own :func:`default_window`.

    Returns
    -------
    pandas.DataFrame
        Columns exactly :data:`METRIC_COLUMNS`; six rows per run.
    """
    import pandas as pd
    table = pd.DataFrame(metrics_rows(results, t_start, t_end), columns=list(METRIC_COLUMNS))
    return table.astype({"t_start": float, "t_end": float, "rms_error": float,
                         "max_error": float, "rms_input": float})


def _csv_field(value) -> str:
    if isinstance(value, float):
        return "" if math.isnan(value) else "%.17g" % value
    return str(value)


def write_metrics(table, path: str | os.PathLike) -> None:
    """Write a metrics table to CSV at full precision, atomically.

    Parameters
    ----------
    table : pandas.DataFrame or list of dict
        As returned by :func:`metrics_table` or :func:`metrics_rows`.
    path : str or os.PathLike
        Target file; replaced only once completely written. Columns
        :data:`METRIC_COLUMNS`; floats are written with 17 significant digits (exact
        round trip), NaN as an empty field.
    """
    rows = table.to_dict("records") if hasattr(table, "to_dict") else table
    with atomic_output(path) as tmp:
        with open(tmp, "w", newline="", encoding="utf-8") as handle:
            writer = csv.writer(handle, lineterminator="\n")
            writer.writerow(METRIC_COLUMNS)
            for row in rows:
                writer.writerow([_csv_field(row[c]) for c in METRIC_COLUMNS])
