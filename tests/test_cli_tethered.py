"""``fwmav tethered`` end to end, and its refusal of bad input."""
import json

import numpy as np
import pandas as pd
import pytest

from fwmav.cli import main


def run(args):
    """``main(args)``'s exit code, also when argparse exits (a usage error)."""
    try:
        return main(args)
    except SystemExit as exc:
        return exc.code


ARGS = ["tethered", "flapping-hummingbird", "--amplitude", "124", "--pitch-amplitude", "45",
        "--rotation-sharpness", "3"]


def test_tethered_writes_the_wingbeat_means_the_last_wingbeat_and_its_figure(tmp_path, capsys):
    out = tmp_path / "run"
    assert main([*ARGS, "--bias", "5", "--differential", "4", "--split-cycle", "0.05",
                 "--cycles", "3", "--out", str(out)]) == 0
    means = pd.read_csv(out / "wrench.csv")
    assert list(means.columns) == ["cycle", "Fx", "Fy", "Fz", "Mx", "My", "Mz"]
    assert list(means["cycle"]) == [0, 1, 2]
    assert (means["Fz"] < 0).all() and (means[["Mx", "My", "Mz"]] > 0).all().all()
    last = pd.read_csv(out / "wrench-last-cycle.csv")
    assert list(last.columns) == ["t", "Fx", "Fy", "Fz", "Mx", "My", "Mz"]
    assert last["t"].iloc[0] == pytest.approx(2 / 34) and last["t"].iloc[-1] < 3 / 34
    assert np.isfinite(last.to_numpy()).all()
    assert (out / "wrench-last-cycle.png").stat().st_size > 10_000
    manifest = json.loads((out / "run.json").read_text())
    assert manifest["command"] == "tethered" and manifest["vehicle"] == "flapping-hummingbird"
    assert manifest["parameters"]["split_cycle"] == 0.05
    assert sorted(manifest["files"]) == ["wrench-last-cycle.csv", "wrench-last-cycle.png",
                                         "wrench.csv"]
    assert "mean thrust" in capsys.readouterr().out


@pytest.mark.parametrize("change, words", [
    (["--amplitude", "-3"], "--amplitude: must be positive"),
    (["--amplitude", "abc"], "--amplitude: not a number"),
    (["--rotation-sharpness", "0"], "--rotation-sharpness: must be positive"),
    (["--split-cycle", "0.5"], "--split-cycle: must lie in (-0.5, 0.5)"),
    (["--bias", "nan"], "--bias: must be finite"),
    (["--cycles", "0"], "--cycles: must be at least 1"),
    (["--cycles", "100000000"], "--cycles: must be at most 10000"),
    (["--amplitude", "200"], "beyond the vehicle's stroke limit"),
    (["--bias", "40"], "beyond the vehicle's stroke limit"),
    (["--pitch-amplitude", "60"], "beyond the rotation stops"),
    (["--differential", "300"], "leaves one wing with no stroke"),
])
def test_a_bad_option_ends_with_one_line_and_exit_2(tmp_path, capsys, change, words):
    args = list(ARGS)
    for flag, value in zip(change[::2], change[1::2]):
        if flag in args:
            args[args.index(flag) + 1] = value
        else:
            args += [flag, value]
    out = tmp_path / "run"
    assert run([*args, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("fwmav: error: ") and words in err[0], err
    assert not out.exists()


@pytest.mark.parametrize("vehicle, words", [
    ("hummingbird-robot", "hummingbird-robot: has no [vehicle.flapping] table"),
    ("no-such-vehicle", "no-such-vehicle"),
])
def test_a_vehicle_without_wings_or_unknown_ends_with_exit_2(tmp_path, capsys, vehicle, words):
    args = list(ARGS)
    args[1] = vehicle
    assert run([*args, "--out", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and words in err[0], err


MOTOR = ["tethered", "flapping-hummingbird", "--drive", "motor", "--voltage", "10"]


def test_the_motor_drive_writes_the_settled_wingbeats_and_the_motion_of_each_wing(tmp_path,
                                                                                  capsys):
    out = tmp_path / "run"
    assert main([*MOTOR, "--voltage-bias", "1", "--voltage-differential", "1", "--split-cycle",
                 "0.1", "--settle", "3", "--cycles", "2", "--out", str(out)]) == 0
    means = pd.read_csv(out / "wrench.csv")
    assert list(means.columns) == ["cycle", "Fx", "Fy", "Fz", "Mx", "My", "Mz"]
    assert list(means["cycle"]) == [3, 4]                  # counted from rest
    assert (means["Fz"] < 0).all() and (means[["Mx", "My", "Mz"]] > 0).all().all()
    wings = pd.read_csv(out / "wings.csv")
    assert list(wings.columns) == ["cycle", "amplitude_left", "amplitude_right", "bias_left",
                                   "bias_right", "rotation_left", "rotation_right"]
    assert list(wings["cycle"]) == [3, 4]
    assert (wings["amplitude_left"] > wings["amplitude_right"]).all()    # 10.5 V and 9.5 V
    assert ((100 < wings["amplitude_right"]) & (wings["amplitude_left"] < 160)).all()
    assert (wings[["bias_left", "bias_right"]] > 0).all().all()          # forward
    assert ((40 < wings[["rotation_left", "rotation_right"]])
            & (wings[["rotation_left", "rotation_right"]] < 55)).all().all()
    last = pd.read_csv(out / "wrench-last-cycle.csv")
    assert list(last.columns) == ["t", "Fx", "Fy", "Fz", "Mx", "My", "Mz"]
    assert last["t"].iloc[0] == pytest.approx(4 / 34) and last["t"].iloc[-1] < 5 / 34
    assert last["Fz"].mean() == pytest.approx(means["Fz"].iloc[-1], rel=1e-2)   # every 10th
    angles = pd.read_csv(out / "wings-last-cycle.csv")
    assert list(angles.columns) == ["t", "stroke_left", "rotation_left", "stroke_right",
                                    "rotation_right"]
    assert np.ptp(angles["stroke_left"]) == pytest.approx(wings["amplitude_left"].iloc[-1],
                                                          rel=1e-3)
    assert np.isfinite(last.to_numpy()).all() and np.isfinite(angles.to_numpy()).all()
    assert (out / "wrench-last-cycle.png").stat().st_size > 10_000
    manifest = json.loads((out / "run.json").read_text())
    assert manifest["drive"] == "motor" and manifest["parameters"]["voltage_v"] == 10
    assert sorted(manifest["files"]) == ["wings-last-cycle.csv", "wings.csv",
                                         "wrench-last-cycle.csv", "wrench-last-cycle.png",
                                         "wrench.csv"]
    assert "after 3 from rest" in capsys.readouterr().out


@pytest.mark.parametrize("args, words", [
    ([*MOTOR, "--amplitude", "120"], "--amplitude: not an option of --drive motor"),
    ([*MOTOR, "--bias", "2", "--rotation-phase", "3"],
     "--bias, --rotation-phase: not an option of --drive motor"),
    ([*ARGS, "--voltage", "9"], "--voltage: not an option of --drive prescribed"),
    ([*ARGS, "--settle", "5"], "--settle: not an option of --drive prescribed"),
    (MOTOR[:4], "required with --drive motor: --voltage"),
    ([*MOTOR, "--voltage-differential", "-20"], "leaves one wing with no drive"),
    ([*MOTOR, "--settle", "-1"], "--settle: must be at least 0"),
    ([*MOTOR, "--settle", "10001"], "--settle: must be at most 10000"),
    ([*MOTOR, "--voltage", "0"], "--voltage: must be positive"),
    ([*MOTOR, "--frequency", "0.1"], "too long for the rotation's stops, which ring at 779 Hz"),
    ([*ARGS, "--drive", "piezo"], "invalid choice: 'piezo'"),
])
def test_an_option_of_the_other_drive_or_a_bad_motor_option_ends_with_exit_2(
        tmp_path, capsys, args, words):
    out = tmp_path / "run"
    assert run([*args, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("fwmav: error: ") and words in err[0], err
    assert not out.exists()


def test_a_missing_required_option_ends_with_exit_2(tmp_path, capsys):
    assert run(["tethered", "flapping-hummingbird", "--amplitude", "120", "--out",
                str(tmp_path)]) == 2
    assert "required" in capsys.readouterr().err


def test_a_drive_that_makes_the_wings_diverge_ends_with_exit_1_and_writes_nothing(tmp_path,
                                                                                 capsys):
    out = tmp_path / "run"
    assert main([*MOTOR[:-1], "1e6", "--settle", "0", "--cycles", "1", "--out", str(out)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "non-finite" in err[0] and "nothing written" in err[0], err
    assert not out.exists()
