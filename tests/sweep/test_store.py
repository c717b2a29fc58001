"""The sweep's store: resume cost, corrupt files, values of any type, edited inputs, the lock."""
import os
import shutil
import subprocess
import sys
import textwrap

import pandas as pd
import pyarrow.parquet as pq
import pytest

from fwmav.cli import main
from fwmav.errors import ConfigError
from fwmav.scenarios.model import DATA_DIR as SCENARIOS
from fwmav.sweep.runner import execute
from fwmav.sweep.spec import Run
from fwmav.sweep.store import ResultStore
from fwmav.vehicle.model import DATA_DIR as VEHICLES


def runs(n, scenario="paper-model-based"):
    return [Run(i, scenario, "hummingbird-robot", {}, 0.05, None) for i in range(n)]


def synthetic(ids):
    return [{"run_id": i, "scenario": "paper-model-based", "status": 0, "reason": "",
             "t_stop": 0.05, "steps": 10, "attitude_rms_error": 1e-3 * i, "wall_time": 0.1}
            for i in ids]


def stored(directory, n, per_part):
    store = ResultStore(directory, "fp", n)
    for first in range(0, n, per_part):
        store.append(synthetic(range(first, min(n, first + per_part))))
    return store


def test_resuming_a_finished_sweep_reads_each_part_file_once(tmp_path, monkeypatch):
    stored(tmp_path, 200, 20)                       # 10 part files
    reads = []
    real = pq.read_table
    monkeypatch.setattr(pq, "read_table", lambda *a, **k: reads.append(a) or real(*a, **k))
    assert execute(runs(200), ResultStore(tmp_path, "fp", 200), jobs=1) == 0
    assert len(reads) <= 10                          # not once per run and part file


def test_many_small_part_files_are_merged_into_one_without_losing_a_row(tmp_path):
    before = stored(tmp_path, 60, 1).table()         # 60 part files of one row
    store = ResultStore(tmp_path, "fp", 60)
    assert execute(runs(60), store, jobs=1) == 0
    assert len(list((tmp_path / "parts").glob("part-*.parquet"))) == 1
    pd.testing.assert_frame_equal(store.table(), before)


def small_sweep(directory, n=4):
    store = ResultStore(directory, "fp", n)
    execute(runs(n), store, jobs=1, batch=1, flush_rows=1)     # one part file per run
    return store


def test_a_truncated_part_file_is_reported_set_aside_and_its_runs_run_again(tmp_path):
    expected = small_sweep(tmp_path).table().drop(columns="wall_time")
    victim = sorted((tmp_path / "parts").glob("part-*.parquet"))[2]
    victim.write_bytes(victim.read_bytes()[:100])
    warnings = []
    store = ResultStore(tmp_path, "fp", 4, warn=warnings.append)
    assert execute(runs(4), store, jobs=1) == 1
    assert len(warnings) == 1 and str(victim) in warnings[0]
    assert victim.with_name(victim.name + ".corrupt").exists() and not victim.exists()
    pd.testing.assert_frame_equal(store.consolidate().drop(columns="wall_time"), expected)


def test_a_truncated_sweep_json_is_rebuilt_when_every_part_carries_the_fingerprint(tmp_path):
    small_sweep(tmp_path)
    manifest = tmp_path / "sweep.json"
    manifest.write_text(manifest.read_text()[:20])
    warnings = []
    store = ResultStore(tmp_path, "fp", 4, warn=warnings.append)
    assert len(warnings) == 1 and "sweep.json" in warnings[0]
    assert store.done_ids() == {0, 1, 2, 3}
    with pytest.raises(ConfigError, match="another sweep"):    # and it guards again
        ResultStore(tmp_path, "other", 4)


def test_a_truncated_sweep_json_beside_unmarked_rows_is_refused_with_one_message(tmp_path):
    small_sweep(tmp_path)
    pd.DataFrame(synthetic([9])).to_parquet(tmp_path / "parts" / "part-00000009-x.parquet")
    (tmp_path / "sweep.json").write_text("{")
    with pytest.raises(ConfigError, match="sweep.json is unreadable.*fingerprint"):
        ResultStore(tmp_path, "fp", 4)


def test_a_parameter_mixing_text_and_numbers_is_stored_as_text_in_every_part(tmp_path):
    store = ResultStore(tmp_path, "fp", 5)
    rows = synthetic(range(5))
    for row, value in zip(rows, ["auto", 0.004, "auto", 0.004, None]):
        row["attitude.high_gain_observer.epsilon"] = value
    store.append(rows[:1])          # text alone
    store.append(rows[1:2])         # a number alone
    store.append(rows[2:])          # both together, and a missing value
    column = store.consolidate()["attitude.high_gain_observer.epsilon"]
    assert list(column) == ["auto", "0.004", "auto", "0.004", None]
    assert list(pd.read_parquet(tmp_path / "results.parquet")["run_id"]) == [0, 1, 2, 3, 4]


def test_a_sweep_whose_values_mix_auto_and_a_number_keeps_every_row(tmp_path, capsys):
    spec = tmp_path / "eps.toml"
    spec.write_text('[sweep]\nscenarios = ["realistic-nn-output-feedback"]\nmode = "grid"\n'
                    'duration = 0.05\n[parameters."attitude.high_gain_observer.epsilon"]\n'
                    'values = ["auto", 0.004]\n')
    assert main(["sweep", str(spec), "--out", str(tmp_path / "out"), "--jobs", "1"]) == 0
    table = pd.read_parquet(tmp_path / "out" / "results.parquet")
    assert list(table["attitude.high_gain_observer.epsilon"]) == ["auto", "0.004"]
    assert list(table["status"]) == [0, 0]


@pytest.mark.parametrize("kind", ["scenario", "vehicle"])
def test_an_input_file_edited_before_the_resume_refuses_it_naming_the_file(tmp_path, kind,
                                                                           capsys):
    scenario = shutil.copy(SCENARIOS / "paper-model-based.toml", tmp_path / "s.toml")
    vehicle = shutil.copy(VEHICLES / "hummingbird-robot.toml", tmp_path / "v.toml")
    spec = tmp_path / "spec.toml"
    spec.write_text(f'[sweep]\nscenarios = ["{scenario}"]\nvehicle = "{vehicle}"\n'
                    'mode = "grid"\nduration = 0.05\n'
                    '[parameters."model_error.mass_scale"]\nvalues = [0.9, 1.1]\n')
    argv = ["sweep", str(spec), "--out", str(tmp_path / "out"), "--jobs", "1"]
    assert main(argv) == 0
    edited = scenario if kind == "scenario" else vehicle
    with open(edited, "a") as f:
        f.write("\n# edited\n")
    capsys.readouterr()
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert f"{kind} file {edited} changed" in err and err.count("\n") == 1


HOLD_LOCK = textwrap.dedent("""
    import fcntl, os, sys, time
    fd = os.open(sys.argv[1], os.O_RDWR | os.O_CREAT)
    fcntl.flock(fd, fcntl.LOCK_EX)
    os.write(fd, str(os.getpid()).encode())
    print("locked", flush=True)
    time.sleep(60)
""")


@pytest.mark.skipif(os.name != "posix", reason="flock")
def test_a_directory_in_use_by_another_sweep_is_refused_until_that_sweep_dies(tmp_path,
                                                                              capsys):
    spec = tmp_path / "spec.toml"
    spec.write_text('[sweep]\nscenarios = ["paper-model-based"]\nduration = 0.05\n')
    out = tmp_path / "out"
    argv = ["sweep", str(spec), "--out", str(out), "--jobs", "1"]
    assert main(argv) == 0
    holder = subprocess.Popen([sys.executable, "-c", HOLD_LOCK, str(out / ".lock")],
                              stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline() == "locked\n"
        capsys.readouterr()
        assert main(argv) == 2
        assert capsys.readouterr().err == (f"fwmav: error: {out} is in use by another sweep "
                                           f"(pid {holder.pid}); wait for it to finish or "
                                           f"choose another --out\n")
    finally:
        holder.kill()
        holder.wait()
    assert main(argv) == 0          # the lock of a killed sweep is gone with it


def test_rows_of_an_earlier_version_without_file_hashes_are_not_resumed_as_this_sweeps(tmp_path):
    (tmp_path / "sweep.json").write_text('{"fingerprint": "fp", "runs": 4, "spec": "s.toml"}')
    with pytest.raises(ConfigError, match="earlier fwmav"):
        ResultStore(tmp_path, "fp", 4)


def test_an_input_file_edited_while_the_sweep_runs_is_reported(tmp_path):
    from fwmav.sweep.fingerprint import sweep_inputs
    from fwmav.sweep.spec import spec_from_dict
    scenario = shutil.copy(SCENARIOS / "paper-model-based.toml", tmp_path / "s.toml")
    spec = spec_from_dict({"sweep": {"scenarios": [str(scenario)], "mode": "grid",
                                     "duration": 0.05},
                           "parameters": {"model_error.mass_scale": {"values": [0.9, 1.1]}}})
    warnings = []
    store = ResultStore(tmp_path / "out", sweep_inputs(spec), 2, warn=warnings.append)

    def edit_after_the_first_run(row):
        with open(scenario, "a") as f:
            f.write("\n# edited\n")
    execute(spec.runs(), store, jobs=1, batch=1, progress=edit_after_the_first_run)
    assert len(warnings) == 1 and f"{scenario} changed while the sweep ran" in warnings[0]


def test_a_sweep_is_not_written_into_a_file_or_a_directory_that_is_not_a_sweeps(tmp_path):
    (tmp_path / "f").write_text("x")
    with pytest.raises(ConfigError, match="is a file, not a directory"):
        ResultStore(tmp_path / "f", "fp", 2)
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("keep")
    with pytest.raises(ConfigError, match=r"holds files that are not a sweep's \(notes.txt\)"):
        ResultStore(tmp_path / "mine", "fp", 2)
    assert sorted(p.name for p in (tmp_path / "mine").iterdir()) == ["notes.txt"]


def test_a_sweep_whose_every_run_is_refused_still_ends_with_its_table(tmp_path, capsys):
    spec = tmp_path / "s.toml"
    spec.write_text('[sweep]\nscenarios = ["paper-pd"]\nduration = 0.1\n'
                    '[parameters."scenario.output_step"]\nvalues = [0.03]\n')
    assert main(["sweep", str(spec), "--out", str(tmp_path / "o"), "--jobs", "1"]) == 0
    table = pd.read_parquet(tmp_path / "o" / "results.parquet")
    assert len(table) == 1 and table["status"].iloc[0] == -1
    assert table["outcome"].iloc[0] == "invalid_input"
    assert "1 failed" in capsys.readouterr().out


def test_a_sweep_whose_runs_have_invalid_vehicles_is_refused_before_any_run(tmp_path, capsys):
    spec = tmp_path / "s.toml"
    spec.write_text('[sweep]\nscenarios = ["flapping-hover"]\nmode = "random"\nsamples = 4\n'
                    'duration = 0.08823529411764706\n'
                    '[parameters."vehicle.mass"]\nuniform = [0.010, 0.014]\n')
    assert main(["sweep", str(spec), "--out", str(tmp_path / "o"), "--jobs", "1"]) == 2
    err = capsys.readouterr().err
    assert "4 of 4 runs have a vehicle that is not valid; the first, run 0 (vehicle.mass=" in err
    assert "must equal mass" in err
    assert not (tmp_path / "o").exists()
