"""Tests of the simulation result object: signals, validation, exact and atomic CSV."""

import os

import numpy as np
import pandas as pd
import pytest

from fwmav.engine import result as result_module
from fwmav.engine.result import (
    ATTITUDE_AXES,
    POSITION_AXES,
    SIGNAL_NAMES,
    SimulationResult,
    atomic_output,
)


def random_signals(n, seed=0):
    """Random signals spanning many magnitudes, with NaN observer estimates."""
    rng = np.random.default_rng(seed)
    signals = {
        name: rng.standard_normal(n) * 10.0 ** rng.integers(-12, 4, n) for name in SIGNAL_NAMES
    }
    for axis in ATTITUDE_AXES:
        signals[f"d_hat_{axis}"] = np.full(n, np.nan)
    return signals


def make_result(n=50, **overrides):
    fields = dict(
        scenario="paper-pd",
        vehicle="unit",
        attitude_controller="pd",
        t=np.linspace(0.0, 1.0, n),
        signals=random_signals(n),
    )
    fields.update(overrides)
    return SimulationResult(**fields)


def assert_bit_equal(a, b):
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape
    assert np.array_equal(np.isnan(a), np.isnan(b))
    finite = ~np.isnan(a)
    assert np.array_equal(a[finite].view(np.int64), b[finite].view(np.int64))


def test_signal_names_layout():
    assert ATTITUDE_AXES == ("roll", "pitch", "yaw")
    assert POSITION_AXES == ("x", "y", "z")
    assert len(SIGNAL_NAMES) == len(set(SIGNAL_NAMES)) == 48
    assert SIGNAL_NAMES[:12] == (
        "roll", "pitch", "yaw", "x", "y", "z",
        "roll_rate", "pitch_rate", "yaw_rate", "vx", "vy", "vz",
    )
    assert SIGNAL_NAMES[12:18] == tuple(f"{a}_ref" for a in ATTITUDE_AXES + POSITION_AXES)
    assert SIGNAL_NAMES[18] == "e_roll" and SIGNAL_NAMES[24] == "u_roll"
    assert SIGNAL_NAMES[30] == "u_applied_roll" and SIGNAL_NAMES[36] == "d_roll"
    assert SIGNAL_NAMES[-1] == "d_hat_z"


def test_getitem_names_and_status():
    result = make_result()
    assert result["t"] is result.t
    assert result["pitch"] is result.signals["pitch"]
    assert result.names == SIGNAL_NAMES
    assert result.succeeded and result.message == "ok"
    assert result.t_stop == 1.0
    failed = make_result(status=2, message="diverged at t = 0.83 s", t_stop=0.83)
    assert not failed.succeeded and failed.t_stop == 0.83


def test_getitem_unknown_name_lists_valid_names():
    with pytest.raises(KeyError, match="valid names: t, roll, pitch"):
        make_result()["theta"]


def test_arrays_are_read_only_copies():
    signals = random_signals(10)
    result = make_result(n=10, signals=signals)
    signals["roll"][0] = 123.0
    assert result["roll"][0] != 123.0
    with pytest.raises(ValueError):
        result["roll"][0] = 1.0
    with pytest.raises(TypeError):
        result.signals["roll"] = np.zeros(10)


def test_missing_signal_is_rejected():
    signals = random_signals(10)
    del signals["u_yaw"]
    with pytest.raises(ValueError, match="missing signals: u_yaw"):
        make_result(n=10, signals=signals)


def test_wrong_length_is_rejected():
    signals = random_signals(10)
    signals["vz"] = np.zeros(9)
    with pytest.raises(ValueError, match="'vz'"):
        make_result(n=10, signals=signals)


def test_bad_time_axis_is_rejected():
    with pytest.raises(ValueError, match="non-decreasing"):
        make_result(n=10, t=np.linspace(1.0, 0.0, 10))
    with pytest.raises(ValueError, match="finite"):
        make_result(n=3, t=np.array([0.0, np.nan, 1.0]))
    with pytest.raises(ValueError, match="one-dimensional"):
        make_result(n=10, t=np.zeros((10, 1)))


def test_extra_signals_follow_the_standard_ones():
    signals = random_signals(10)
    signals = {"thrust": np.ones(10), **signals}
    result = make_result(n=10, signals=signals)
    assert result.names == SIGNAL_NAMES + ("thrust",)


def test_to_pandas_column_order():
    frame = make_result().to_pandas()
    assert isinstance(frame, pd.DataFrame)
    assert list(frame.columns) == ["t", *SIGNAL_NAMES]
    assert_bit_equal(frame["e_x"].to_numpy(), make_result()["e_x"])


def test_csv_header_and_column_order(tmp_path):
    path = tmp_path / "run.csv"
    make_result(n=3).to_csv(path)
    lines = path.read_text().splitlines()
    assert lines[0] == ",".join(["t", *SIGNAL_NAMES])
    assert len(lines) == 4
    fields = lines[1].split(",")
    assert len(fields) == 1 + len(SIGNAL_NAMES)
    assert fields[SIGNAL_NAMES.index("d_hat_roll") + 1] == ""  # NaN is an empty field


def test_csv_round_trip_is_bit_exact(tmp_path):
    signals = random_signals(200, seed=3)
    special = [1.234567890123e-11, np.nan, -0.0, 5e-324, 1 / 3, 0.1, 1e308, np.inf, -np.inf]
    signals["e_pitch"][: len(special)] = special
    t = np.cumsum(np.random.default_rng(1).uniform(1e-4, 1e-2, 200))
    original = make_result(n=200, t=t, signals=signals, message="x, y")
    path = tmp_path / "run.csv"
    original.to_csv(path)
    back = SimulationResult.from_csv(
        path, scenario="paper-pd", vehicle="unit", attitude_controller="pd"
    )
    assert back.names == original.names
    assert_bit_equal(back.t, original.t)
    for name in SIGNAL_NAMES:
        assert_bit_equal(back[name], original[name])
    assert np.signbit(back["e_pitch"][2])
    assert back.scenario == "paper-pd" and back.succeeded


def test_from_csv_takes_metadata(tmp_path):
    path = tmp_path / "run.csv"
    make_result(n=5).to_csv(path)
    back = SimulationResult.from_csv(
        path, scenario="s", vehicle="v", attitude_controller="nn-full-state",
        status=1, message="diverged", t_stop=0.5, stats={"steps": 7},
    )
    assert (back.scenario, back.vehicle, back.attitude_controller) == ("s", "v", "nn-full-state")
    assert (back.status, back.message, back.t_stop) == (1, "diverged", 0.5)
    assert back.stats == {"steps": 7}


def test_from_csv_rejects_missing_columns(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("t,roll\n0,1\n")
    with pytest.raises(ValueError, match="missing signals"):
        SimulationResult.from_csv(path)


def test_failed_write_leaves_no_file(tmp_path, monkeypatch):
    path = tmp_path / "run.csv"

    def explode(values):
        raise RuntimeError("disk full")

    monkeypatch.setattr(result_module, "_format_row", explode)
    with pytest.raises(RuntimeError, match="disk full"):
        make_result().to_csv(path)
    assert list(tmp_path.iterdir()) == []


def test_failed_write_keeps_the_old_file(tmp_path, monkeypatch):
    path = tmp_path / "run.csv"
    make_result(n=4).to_csv(path)
    before = path.read_bytes()
    calls = []

    def explode_late(values):
        calls.append(1)
        if len(calls) > 10:  # part of the file has been written
            raise RuntimeError("interrupted")
        return ",".join(map(repr, values)) + "\n"

    monkeypatch.setattr(result_module, "_format_row", explode_late)
    with pytest.raises(RuntimeError, match="interrupted"):
        make_result(n=50).to_csv(path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["run.csv"]


def test_atomic_output_replaces_only_on_success(tmp_path):
    path = tmp_path / "out.txt"
    with atomic_output(path) as tmp:
        assert tmp.parent == tmp_path and tmp != path
        tmp.write_text("new")
        assert not path.exists()
    assert path.read_text() == "new"
    umask = os.umask(0)
    os.umask(umask)
    assert os.stat(path).st_mode & 0o777 == 0o666 & ~umask  # not the 0o600 of mkstemp


def test_csv_round_trip_of_an_empty_run(tmp_path):
    path = tmp_path / "empty.csv"
    make_result(n=0, t=np.array([]), signals={n: [] for n in SIGNAL_NAMES}).to_csv(path)
    back = SimulationResult.from_csv(path)
    assert back.t.shape == (0,) and back.names == SIGNAL_NAMES


def test_the_temporaries_of_a_killed_writer_are_removed_and_a_live_ones_kept(tmp_path):
    import os
    import subprocess
    import sys
    from fwmav.engine.result import remove_stale_temporaries
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True).stdout.strip()
    stale = tmp_path / f".errors.png.{dead}-0123abcd.tmp"
    live = tmp_path / f".failures.png.{os.getpid()}-89abcdef.tmp"
    mine = tmp_path / ".notes.tmp"
    for f in (stale, live, mine):
        f.write_text("x")
    assert remove_stale_temporaries(tmp_path) == [stale.name]
    assert not stale.exists() and live.exists() and mine.exists()
