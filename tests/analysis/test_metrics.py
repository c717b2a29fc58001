"""Tests of the tracking metrics against analytic values."""

import csv
import math

import numpy as np
import pytest

from fwmav.analysis.metrics import default_window, metrics_table, tracking_metrics, write_metrics
from fwmav.engine.result import ATTITUDE_AXES, POSITION_AXES, SIGNAL_NAMES, SimulationResult
from fwmav.status import Outcome

AXES = ATTITUDE_AXES + POSITION_AXES
COLUMNS = ["scenario", "label", "loop", "axis", "t_start", "t_end", "rms_error", "max_error",
           "rms_input", "status", "message"]


def sinusoid_result(t, amplitudes, omega=2 * np.pi, input_level=3.0, **fields):
    """e_axis = A_axis sin(omega t), u_axis = input_level (constant); other signals zero."""
    signals = {name: np.zeros_like(t) for name in SIGNAL_NAMES}
    for axis, amplitude in zip(AXES, amplitudes):
        signals[f"e_{axis}"] = amplitude * np.sin(omega * t)
        signals[f"u_{axis}"] = np.full_like(t, input_level)
    base = dict(scenario="analytic", vehicle="unit", attitude_controller="model-based")
    base.update(fields)
    return SimulationResult(t=t, signals=signals, **base)


AMPLITUDES = (1e-3, 2e-3, 3e-3, 1e-12, 0.5, 1e-1)


def test_sinusoid_over_whole_periods():
    t = np.linspace(0.0, 20.0, 20001)
    rows = tracking_metrics(sinusoid_result(t, AMPLITUDES))
    assert [(r["loop"], r["axis"]) for r in rows] == (
        [("attitude", a) for a in ATTITUDE_AXES] + [("position", a) for a in POSITION_AXES]
    )
    for row, amplitude in zip(rows, AMPLITUDES):
        assert row["scenario"] == "analytic" and row["status"] == "ok"
        assert row["rms_error"] == pytest.approx(amplitude / math.sqrt(2), rel=1e-12)
        assert row["max_error"] == pytest.approx(amplitude, rel=1e-6)
        assert row["rms_input"] == pytest.approx(3.0, rel=1e-12)


def test_rms_is_time_weighted_on_a_non_uniform_grid():
    # e = t, sampled densely on [0, 10] and sparsely on [10, 20]:
    # over [5, 20], rms = sqrt(integral of t^2 / 15) = sqrt(175); a plain sample mean is biased.
    t = np.unique(np.concatenate([np.linspace(0, 10, 10001), np.linspace(10, 20, 1001)]))
    signals = {name: np.zeros_like(t) for name in SIGNAL_NAMES}
    signals["e_roll"] = t.copy()
    row = tracking_metrics(SimulationResult("ramp", "unit", "pd", t, signals))[0]
    assert row["rms_error"] == pytest.approx(math.sqrt(175.0), rel=1e-6)
    in_window = t >= 5.0
    sample_rms = math.sqrt(np.mean(t[in_window] ** 2))
    assert abs(sample_rms / math.sqrt(175.0) - 1) > 0.05


def test_window_selects_samples():
    # e = t: on [2, 4] rms = sqrt((4^3 - 2^3) / 3 / 2), max = 4.
    t = np.linspace(0.0, 10.0, 100001)
    signals = {name: np.zeros_like(t) for name in SIGNAL_NAMES}
    signals["e_roll"] = t.copy()
    result = SimulationResult("ramp", "unit", "pd", t, signals)
    row = tracking_metrics(result, t_start=2.0, t_end=4.0)[0]
    assert row["rms_error"] == pytest.approx(math.sqrt((64 - 8) / 6), rel=1e-8)
    assert row["max_error"] == 4.0
    assert tracking_metrics(result, t_start=0.0, t_end=10.0)[0]["max_error"] == 10.0


def test_failed_run_gives_nan_its_outcome_label_and_its_message():
    t = np.linspace(0.0, 0.83, 831)
    message = "diverged at t = 0.83 s: |pitch| reached 85 deg"
    result = sinusoid_result(t, AMPLITUDES, status=Outcome.PITCH_LIMIT, message=message)
    for row in tracking_metrics(result, t_start=0.0, t_end=0.5):  # window inside the run
        assert row["status"] == "pitch_limit" and row["message"] == message
        assert math.isnan(row["rms_error"]) and math.isnan(row["max_error"])
        assert math.isnan(row["rms_input"])


def test_window_not_covered_gives_nan():
    t = np.linspace(0.0, 10.0, 1001)
    rows = tracking_metrics(sinusoid_result(t, AMPLITUDES), t_start=5.0, t_end=20.0)
    assert all(math.isnan(r["rms_error"]) for r in rows)
    assert rows[0]["status"] == Outcome.WINDOW_NOT_COVERED.label
    assert "not covered" in rows[0]["message"]


def test_non_finite_samples_give_nan():
    t = np.linspace(0.0, 20.0, 2001)
    result = sinusoid_result(t, AMPLITUDES)
    signals = {name: result[name].copy() for name in SIGNAL_NAMES}
    signals["e_y"][1500] = np.inf
    result = SimulationResult("inf", "unit", "pd", t, signals)
    rows = {r["axis"]: r for r in tracking_metrics(result)}
    assert math.isnan(rows["y"]["rms_error"])
    assert rows["y"]["status"] == Outcome.NON_FINITE_SAMPLES.label
    assert "e_y" in rows["y"]["message"]
    assert rows["x"]["status"] == "ok" and np.isfinite(rows["x"]["rms_error"])


def test_empty_window_is_rejected():
    t = np.linspace(0.0, 20.0, 201)
    with pytest.raises(ValueError):
        tracking_metrics(sinusoid_result(t, AMPLITUDES), t_start=10.0, t_end=5.0)


def test_metrics_table_columns_and_rows():
    t = np.linspace(0.0, 20.0, 2001)
    ok = sinusoid_result(t, AMPLITUDES, scenario="a")
    failed = sinusoid_result(t[:100], AMPLITUDES, scenario="b", status=1, message="stopped")
    table = metrics_table([ok, failed])
    assert list(table.columns) == COLUMNS
    assert len(table) == 12
    assert list(table["scenario"]) == ["a"] * 6 + ["b"] * 6
    assert table["rms_error"].dtype == np.float64
    assert table["rms_error"].iloc[6:].isna().all()
    assert list(metrics_table([]).columns) == COLUMNS


def test_write_metrics_full_precision(tmp_path):
    t = np.linspace(0.0, 20.0, 2001)
    table = metrics_table([sinusoid_result(t, AMPLITUDES, scenario="a, b"),
                           sinusoid_result(t[:5], AMPLITUDES, status=1, message="x")])
    path = tmp_path / "metrics.csv"
    write_metrics(table, path)
    assert path.read_text().splitlines()[0] == ",".join(COLUMNS)
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    assert [r["scenario"] for r in rows[:6]] == ["a, b"] * 6
    for column in ("rms_error", "max_error", "rms_input"):
        for row, expected in zip(rows, table[column]):
            if math.isnan(expected):
                assert row[column] == ""
            else:
                assert float(row[column]) == expected  # bit-exact
    assert [p.name for p in tmp_path.iterdir()] == ["metrics.csv"]


def test_every_status_is_an_outcome_label():
    t = np.linspace(0.0, 20.0, 2001)
    runs = [sinusoid_result(t, AMPLITUDES), sinusoid_result(t[:100], AMPLITUDES),
            sinusoid_result(t, AMPLITUDES, status=Outcome.STATE_LIMIT, message="diverged")]
    labels = {o.label for o in Outcome}
    assert set(metrics_table(runs, 5.0, 20.0)["status"]) == {"ok", "window_not_covered",
                                                             "state_limit"} <= labels


def test_rows_record_their_window_and_the_run_label():
    t = np.linspace(0.0, 20.0, 2001)
    result = sinusoid_result(t, AMPLITUDES, label="analytic [attitude.Kp=1e+04]")
    table = metrics_table([result], 2.0, 7.0)
    assert (table["t_start"] == 2.0).all() and (table["t_end"] == 7.0).all()
    assert (table["label"] == "analytic [attitude.Kp=1e+04]").all()


@pytest.mark.parametrize("horizon", [3.0, 8.0, 30.0])
def test_default_window_is_the_command_line_window_of_the_run(horizon):
    t = np.linspace(0.0, horizon, int(horizon * 100) + 1)
    rows = tracking_metrics(sinusoid_result(t, AMPLITUDES))
    start, end = default_window(horizon)
    assert (rows[0]["t_start"], rows[0]["t_end"]) == (start, end)
    assert all(r["status"] == "ok" for r in rows)      # a 3 s run is evaluated on [1.5, 3] s
    assert metrics_table([sinusoid_result(t, AMPLITUDES)]).equals(
        metrics_table([sinusoid_result(t, AMPLITUDES)], start, end))
