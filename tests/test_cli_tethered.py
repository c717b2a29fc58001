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


def test_a_missing_required_option_ends_with_exit_2(tmp_path, capsys):
    assert run(["tethered", "flapping-hummingbird", "--amplitude", "120", "--out",
                str(tmp_path)]) == 2
    assert "required" in capsys.readouterr().err
