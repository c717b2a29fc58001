"""A user's controller in one file outside the package runs through everything a built-in does."""
import csv
from pathlib import Path

import numpy as np
import pytest

from fwmav import simulate
from fwmav.cli import main
from fwmav.scenarios.model import load_scenario
from fwmav.schema import scenario_fields

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "custom_controller"
USER_PD = EXAMPLE / "paper_pd.py"


def _series(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {name: np.array([float(r[i]) if r[i] else np.nan for r in rows[1:]])
            for i, name in enumerate(rows[0])}


def _assert_signals_equal(a, b, rtol=1e-9):
    names = [k for k in a if k.startswith(("e_", "u_"))]
    assert len(names) == 18
    for k in names:
        x, y = a[k], b[k]
        np.testing.assert_array_equal(np.isfinite(x), np.isfinite(y))
        scale = np.nanmax(np.abs(x))
        assert np.nanmax(np.abs(x - y)) <= rtol * scale, k


def test_user_pd_example_simulates_as_the_built_in_pd_from_the_repository_root(
        tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    assert main(["simulate", "examples/custom_controller/paper-pd-user.toml",
                 "--out", str(tmp_path / "user")]) == 0
    assert main(["simulate", "paper-pd", "--out", str(tmp_path / "built-in")]) == 0
    user = _series(tmp_path / "user" / "timeseries.csv")
    _assert_signals_equal(_series(tmp_path / "built-in" / "timeseries.csv"), user)
    with open(tmp_path / "user" / "metrics.csv") as f:
        assert next(csv.DictReader(f))["scenario"] == "paper-pd-user"
    import json
    components = json.loads((tmp_path / "user" / "run.json").read_text())["scenarios"][0][
        "components"]
    assert components["attitude"]["component"] == f"{USER_PD}:PaperPD"
    assert components["attitude"]["parameters"]["Kp"][0] == [30000.0, 0.0, 0.0]
    assert components["position"]["component"] == "model-based"
    assert components["disturbance"] == {"component": "none", "parameters": {}}


def test_user_controller_runs_the_sampled_data_loop_with_sensors_and_actuators():
    reference = f"{USER_PD}:PaperPD"
    user = simulate(load_scenario("realistic-pd", {"attitude.controller": reference}),
                    duration=2.0)
    built_in = simulate("realistic-pd", duration=2.0)
    assert user.status == built_in.status == 0
    assert user.attitude_controller == "paper-pd-user"
    _assert_signals_equal(built_in.signals, user.signals, rtol=0.0)


def test_user_scenario_fields_come_from_the_component_table(tmp_path):
    sc = load_scenario(EXAMPLE / "paper-pd-user.toml", {"attitude.Kp": 20000.0})
    assert sc.attitude_gains["Kp"][0, 0] == 20000.0
    assert sc.label == "paper-pd-user [attitude.Kp=2e+04]"
    fields = scenario_fields(sc.attitude_controller)
    assert {"attitude.Kp", "attitude.Kd", "position.K3"} <= set(fields)


def test_check_reports_no_conditions_for_a_user_controller(capsys):
    assert main(["check", str(EXAMPLE / "paper-pd-user.toml")]) == 0
    out = capsys.readouterr().out
    assert "paper-pd-user: no conditions" in out
    assert "(77)" in out                    # the position loop is still checked


def test_user_controller_is_named_relative_to_its_scenario_file(tmp_path, monkeypatch):
    text = (EXAMPLE / "paper-pd-user.toml").read_text()
    (tmp_path / "ctrl").mkdir()
    (tmp_path / "ctrl" / "pd.py").write_text(USER_PD.read_text())
    (tmp_path / "s.toml").write_text(text.replace('"paper_pd.py:PaperPD"', '"ctrl/pd.py:PaperPD"'))
    monkeypatch.chdir(ROOT)               # not the scenario's directory
    sc = load_scenario(tmp_path / "s.toml")
    assert sc.attitude_controller == f"{(tmp_path / 'ctrl' / 'pd.py').resolve()}:PaperPD"


def test_a_second_run_of_a_user_scenario_loads_everything_from_the_cache(tmp_path):
    import os
    import subprocess
    import sys
    (tmp_path / "paper_pd.py").write_text(USER_PD.read_text())
    (tmp_path / "s.toml").write_text((EXAMPLE / "paper-pd-user.toml").read_text())
    env = dict(os.environ, FWMAV_CACHE_DIR=str(tmp_path / "cache"), NUMBA_DEBUG_CACHE="1")
    code = (f"import fwmav; r = fwmav.simulate({str(tmp_path / 's.toml')!r}, duration=0.1); "
            f"assert r.status == 0")

    def run():
        out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                             text=True, check=True).stdout
        return [line for line in out.splitlines() if "data saved to" in line]

    first = run()
    assert any("fwmav_loop_" in line for line in first)     # the user's loop was compiled
    assert run() == []                                      # ... and only then
    loops = list((tmp_path / "cache").glob("*/loops/fwmav_loop_*.py"))
    assert len(loops) == 1
    # Editing the controller gives a new loop module (numba's cache never serves it stale).
    (tmp_path / "paper_pd.py").write_text(USER_PD.read_text() + "\n# edited\n")
    run()
    assert len(list((tmp_path / "cache").glob("*/loops/fwmav_loop_*.py"))) == 2


def test_a_sweep_runs_a_user_controller_on_processes_and_fingerprints_its_file(tmp_path):
    import shutil

    import pandas as pd
    for name in ("paper_pd.py", "paper-pd-user.toml"):
        shutil.copy(EXAMPLE / name, tmp_path / name)
    spec = tmp_path / "spec.toml"
    spec.write_text(f'[sweep]\nscenarios = ["{tmp_path / "paper-pd-user.toml"}", "paper-pd"]\n'
                    f'duration = 0.5\n[parameters."attitude.Kp"]\nvalues = [20000.0, 30000.0]\n')
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out), "--jobs", "2"]) == 0
    table = pd.read_parquet(out / "results.parquet")
    assert len(table) == 4 and set(table["status"]) == {0}
    by = table.groupby("attitude.Kp")["attitude_rms_error"]
    assert (by.max() - by.min()).max() <= 1e-12 * table["attitude_rms_error"].max()
    # The controller file is an input of the rows: an edit refuses the resume.
    (tmp_path / "paper_pd.py").write_text((EXAMPLE / "paper_pd.py").read_text() + "\n#\n")
    assert main(["sweep", str(spec), "--out", str(out), "--jobs", "2"]) == 2


def test_a_plain_python_controller_flies_the_sampled_data_loop_as_the_built_in():
    python = simulate(load_scenario(EXAMPLE / "realistic-pd-python.toml"), duration=2.0)
    built_in = simulate("realistic-pd", duration=2.0)
    assert python.status == built_in.status == 0
    assert python.attitude_controller == "paper-pd-python"
    _assert_signals_equal(built_in.signals, python.signals, rtol=1e-9)


def test_a_plain_python_controller_is_refused_in_the_continuous_time_loop(tmp_path):
    from fwmav.errors import ConfigError
    sc = load_scenario("paper-pd", {"attitude.controller":
                                    f"{EXAMPLE / 'paper_pd_python.py'}:PaperPDPython"})
    with pytest.raises(ConfigError, match="runs only in a sampled-data scenario"):
        simulate(sc)


def test_a_plain_python_controller_with_an_actuator_lag_starts_it_at_its_first_command():
    from fwmav.simulation import build_run
    from fwmav.vehicle.model import load_vehicle
    over = {"actuators.torque_lag": 0.002}
    python = build_run(load_scenario(EXAMPLE / "realistic-pd-python.toml", over),
                       load_vehicle("hummingbird-robot"))
    built_in = build_run(load_scenario("realistic-pd", over), load_vehicle("hummingbird-robot"))
    np.testing.assert_array_equal(python.x0, built_in.x0)
    assert np.any(python.x0[python.states("actuator")][:3] != 0)


def test_the_lqr_example_a_controller_the_paper_does_not_have_flies_its_scenario():
    result = simulate(load_scenario(EXAMPLE / "lqr-hover.toml"), duration=2.0)
    assert result.status == 0 and result.attitude_controller == "lqr-hover"
    late = result.t >= 1.0
    for axis in ("roll", "pitch", "yaw"):
        assert np.max(np.abs(result[f"e_{axis}"][late])) < 1e-10
    assert np.all(np.isfinite(result["d_hat_roll"]))          # it reports an estimate


def test_check_reports_the_conditions_a_user_controller_states(capsys):
    assert main(["check", str(EXAMPLE / "lqr-hover.toml")]) == 0
    out = capsys.readouterr().out
    assert "design-model poles in the left half-plane" in out
    assert "as the controller's component states them" in out
    from fwmav.analysis.stability import check
    report = check(load_scenario(EXAMPLE / "lqr-hover.toml"))
    (mine,) = [c for c in report.conditions if c.form == "component"]
    assert mine.holds and mine.margin > 0


def test_a_sweep_of_a_user_controller_on_a_dask_worker_process_equals_the_local_one(tmp_path):
    import shutil

    import pandas as pd
    distributed = pytest.importorskip("distributed")
    from fwmav.sweep.runner import execute
    from fwmav.sweep.spec import spec_from_dict
    from fwmav.sweep.store import ResultStore
    for name in ("paper_pd.py", "paper-pd-user.toml"):
        shutil.copy(EXAMPLE / name, tmp_path / name)
    spec = spec_from_dict({"sweep": {"scenarios": [str(tmp_path / "paper-pd-user.toml")],
                                     "duration": 0.3},
                           "parameters": {"attitude.Kp": {"values": [20000.0, 30000.0]}}})
    runs = spec.runs()
    local = ResultStore(tmp_path / "local", spec.fingerprint(), len(runs))
    execute(runs, local, jobs=1)
    # a worker in a process of its own imports the user's file from its absolute path
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        remote = ResultStore(tmp_path / "dask", spec.fingerprint(), len(runs))
        execute(runs, remote, scheduler=cluster.scheduler_address, batch=1)

    def rows(store):
        return (store.consolidate().drop(columns=["wall_time"]).sort_values("run_id")
                .reset_index(drop=True))
    assert set(rows(remote)["status"]) == {0}
    pd.testing.assert_frame_equal(rows(remote), rows(local))
