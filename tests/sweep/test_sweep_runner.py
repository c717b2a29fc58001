"""Running a sweep: failures recorded not raised, resume without loss or duplicates, Dask."""
import numpy as np
import pandas as pd
import pytest

from fwmav.cli import main
from fwmav.sweep.runner import CRASHED, INVALID, execute, run_one
from fwmav.sweep.spec import Run, spec_from_dict
from fwmav.sweep.store import ResultStore
from fwmav.errors import ConfigError

SHORT = {"scenario.duration": 0.3}


def small_spec(samples=6):
    return spec_from_dict({
        "sweep": {"scenarios": ["realistic-model-based"], "mode": "random",
                  "samples": samples, "seed": 2, "duration": 0.3},
        "parameters": {"model_error.inertia_scale": {"uniform": [0.7, 1.3], "size": 3},
                       "sensors.seed": {"integers": [0, 1000]}}})


def comparable(table):
    return table.drop(columns=["wall_time"]).sort_values("run_id").reset_index(drop=True)


def test_a_diverging_run_is_a_row_with_its_reason_and_time():
    run = Run(0, "paper-model-based", "hummingbird-robot", {"control.sample_rate": 1000.0},
              0.5, 1e-6)
    row = run_one(run)
    assert row["status"] > 0 and "diverged" in row["reason"] and 0 < row["t_stop"] < 0.5
    assert np.isnan(row["attitude_rms_error"]) and row["control.sample_rate"] == 1000.0


def test_invalid_sampled_values_and_crashes_are_rows_not_exceptions():
    bad = run_one(Run(1, "paper-pd", "unit", {"attitude.Kp": -1.0}, 0.1, None))
    assert bad["status"] == INVALID and "positive definite" in bad["reason"]
    crash = run_one(Run(2, "paper-pd", "no-such-vehicle", {}, 0.1, None))
    assert crash["status"] in (INVALID, CRASHED) and crash["reason"]


def test_vector_parameters_become_one_column_per_axis():
    row = run_one(Run(3, "realistic-pd", "hummingbird-robot",
                      {"model_error.inertia_scale": [1.0, 1.1, 1.2]}, 0.1, None))
    assert row["status"] == 0
    assert [row[f"model_error.inertia_scale[{i}]"] for i in range(3)] == [1.0, 1.1, 1.2]
    assert np.isfinite(row["rms_error_roll"]) and np.isfinite(row["position_rms_error"])


def test_a_sweep_row_s_metrics_are_those_of_simulate_on_its_parameters(tmp_path):
    from fwmav.analysis.metrics import tracking_metrics
    from fwmav.scenarios.model import load_scenario
    from fwmav.simulation import simulate
    spec = small_spec(3)
    runs = spec.runs()
    store = ResultStore(tmp_path, spec.fingerprint(), len(runs))
    execute(runs, store, jobs=1)
    table = comparable(store.consolidate())
    for run, (_, row) in zip(runs, table.iterrows()):
        result = simulate(load_scenario(run.scenario, run.scenario_overrides()),
                          duration=run.duration)
        metrics = {r["axis"]: r for r in tracking_metrics(result)}
        for axis, r in metrics.items():
            for what in ("rms_error", "max_error", "rms_input"):
                assert row[f"{what}_{axis}"] == r[what]
        assert row["attitude_rms_error"] == pytest.approx(
            np.sqrt(sum(metrics[a]["rms_error"] ** 2 for a in ("roll", "pitch", "yaw"))),
            rel=1e-15)
        assert row["position_max_error"] == max(metrics[a]["max_error"] for a in "xyz")


def test_interrupted_sweep_resumes_without_loss_or_duplicates(tmp_path):
    spec = small_spec()
    runs = spec.runs()
    reference = ResultStore(tmp_path / "ref", spec.fingerprint(), len(runs))
    execute(runs, reference, jobs=1, batch=1)
    expected = comparable(reference.consolidate())

    store = ResultStore(tmp_path / "run", spec.fingerprint(), len(runs))
    seen = []

    def stop_after_three(row):
        seen.append(row["run_id"])
        if len(seen) == 3:
            raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        execute(runs, store, jobs=1, batch=1, progress=stop_after_three)
    assert store.done_ids() == set(seen)                 # nothing finished was lost
    again = ResultStore(tmp_path / "run", spec.fingerprint(), len(runs))
    assert execute(runs, again, jobs=1, batch=1) == len(runs) - 3
    table = again.consolidate()
    assert table["run_id"].is_unique and len(table) == len(runs)
    pd.testing.assert_frame_equal(comparable(table), expected)


def test_another_sweep_cannot_resume_into_the_same_directory(tmp_path):
    ResultStore(tmp_path, small_spec(6).fingerprint(), 6)
    with pytest.raises(ConfigError, match="another sweep"):
        ResultStore(tmp_path, small_spec(7).fingerprint(), 7)


def test_runs_on_a_local_dask_cluster_equal_the_local_runs(tmp_path):
    distributed = pytest.importorskip("distributed")
    spec = small_spec(4)
    runs = spec.runs()
    local = ResultStore(tmp_path / "local", spec.fingerprint(), len(runs))
    execute(runs, local, jobs=1)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster:
        remote = ResultStore(tmp_path / "dask", spec.fingerprint(), len(runs))
        execute(runs, remote, scheduler=cluster.scheduler_address, batch=1)
    pd.testing.assert_frame_equal(comparable(remote.consolidate()),
                                  comparable(local.consolidate()))


def test_sweep_command_writes_table_and_figures_then_resumes_with_nothing_to_do(tmp_path,
                                                                                 capsys):
    path = tmp_path / "spec.toml"
    path.write_text('[sweep]\nscenarios = ["realistic-pd", "realistic-model-based"]\n'
                    'mode = "grid"\nduration = 0.3\n'
                    '[parameters."control.sample_rate"]\nvalues = [500.0, 1000.0]\n')
    out = tmp_path / "out"
    assert main(["sweep", str(path), "--out", str(out), "--jobs", "2"]) == 0
    table = pd.read_parquet(out / "results.parquet")
    assert len(table) == 4 and set(table["status"]) == {0}
    assert (out / "figures" / "errors.png").stat().st_size > 5000
    assert (out / "figures" / "failures.png").stat().st_size > 5000
    capsys.readouterr()
    assert main(["sweep", str(path), "--out", str(out)]) == 0
    assert "0 runs now, 4 resumed" in capsys.readouterr().out
