"""The command line end to end on short horizons, and its handling of bad input."""
import subprocess
import sys

import pandas as pd
import pytest

from fwmav.cli import main
from fwmav.engine.result import SIGNAL_NAMES


def test_simulate_writes_timeseries_and_metrics_at_full_precision(tmp_path, capsys):
    code = main(["simulate", "paper-model-based", "--vehicle", "unit", "--duration", "0.5",
                 "--out", str(tmp_path)])
    assert code == 0
    ts = pd.read_csv(tmp_path / "timeseries.csv")
    assert list(ts.columns) == ["t", *SIGNAL_NAMES]
    assert len(ts) == 51 and ts["t"].iloc[-1] == pytest.approx(0.5)
    assert (ts["e_roll"] == ts["roll"] - ts["roll_ref"]).mean() > 0.9
    text = (tmp_path / "timeseries.csv").read_text().splitlines()[10]
    assert max(len(v) for v in text.split(",")) >= 17          # 17 significant digits
    metrics = pd.read_csv(tmp_path / "metrics.csv")
    assert list(metrics.columns)[:6] == ["scenario", "loop", "axis", "rms_error", "max_error",
                                         "rms_input"]
    assert len(metrics) == 6


def test_pd_timeseries_has_empty_attitude_estimates(tmp_path):
    assert main(["simulate", "paper-pd", "--duration", "0.2", "--out", str(tmp_path)]) == 0
    ts = pd.read_csv(tmp_path / "timeseries.csv")
    assert ts["d_hat_roll"].isna().all() and ts["d_hat_x"].notna().all()


def test_reproduce_writes_24_paper_figures_comparison_and_metrics(tmp_path):
    assert main(["reproduce", "--vehicle", "unit", "--duration", "0.3", "--out",
                 str(tmp_path)]) == 0
    figures = sorted(p.name for p in (tmp_path / "figures").glob("fig*.png"))
    assert len(figures) == 24
    assert [f[:5] for f in figures] == [f"fig{n:02d}" for n in range(4, 28)]
    assert (tmp_path / "figures" / "comparison.png").stat().st_size > 10_000
    metrics = pd.read_csv(tmp_path / "metrics.csv")
    assert len(metrics) == 4 * 6
    assert set(metrics["scenario"]) == {"paper-pd", "paper-model-based", "paper-nn-full-state",
                                        "paper-nn-output-feedback"}


@pytest.mark.parametrize("args, message", [
    (["simulate", "paper-lqr"], "unknown scenario 'paper-lqr'"),
    (["simulate", "paper-pd", "--vehicle", "nowhere"], "unknown vehicle 'nowhere'"),
])
def test_bad_names_end_with_one_message_and_exit_code_2(tmp_path, capsys, args, message):
    assert main([*args, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_bad_files_end_with_one_clear_message_without_traceback(tmp_path):
    vehicle = tmp_path / "bad.toml"
    vehicle.write_text("[vehicle]\nmass = 1.0\ninertia = [[1,0,0],[0,-2,0],[0,0,1]]\n")
    scenario = tmp_path / "neg.toml"
    from fwmav.scenarios.model import DATA_DIR
    scenario.write_text((DATA_DIR / "paper-model-based.toml").read_text()
                        .replace("K2 = 500.0", "K2 = -500.0"))
    malformed = tmp_path / "broken.toml"
    malformed.write_text("[scenario\n")
    for args, message in ((["paper-pd", "--vehicle", str(vehicle)], "positive definite"),
                          ([str(scenario)], "K2 must be positive definite"),
                          ([str(malformed)], "malformed TOML")):
        proc = subprocess.run([sys.executable, "-m", "fwmav.cli", "simulate", *args, "--out",
                               str(tmp_path / "out")], capture_output=True, text=True)
        assert proc.returncode == 2
        assert message in proc.stderr
        assert "Traceback" not in proc.stderr
        assert len(proc.stderr.strip().splitlines()) == 1


def test_negative_rtol_is_rejected_by_the_parser(tmp_path):
    with pytest.raises(SystemExit) as exc:
        main(["simulate", "paper-pd", "--rtol", "-1", "--out", str(tmp_path)])
    assert exc.value.code == 2


def test_check_prints_each_condition_with_its_margin(capsys):
    assert main(["check", "paper-model-based", "--vehicle", "unit"]) == 0
    out = capsys.readouterr().out
    assert "(23)" in out and "(77)" in out and "rho0" in out and "all conditions hold" in out


def _weak_observer_scenario(tmp_path):
    from fwmav.scenarios.model import DATA_DIR
    text = (DATA_DIR / "paper-model-based.toml").read_text()
    path = tmp_path / "weak.toml"
    path.write_text(text.replace("observer_gain = 30.0", "observer_gain = 0.5"))
    return path


def test_check_reports_a_violated_condition_with_a_failing_exit_code(tmp_path, capsys):
    assert main(["check", str(_weak_observer_scenario(tmp_path)), "--vehicle", "unit"]) == 1
    assert "VIOLATED" in capsys.readouterr().out


def test_check_param_weakens_the_observer_into_a_violation(capsys):
    assert main(["check", "paper-model-based", "--vehicle", "unit",
                 "--param", "attitude.observer_gain=0.5"]) == 1
    assert "VIOLATED" in capsys.readouterr().out


def test_simulate_warns_but_runs_when_a_condition_is_violated(tmp_path, capsys):
    code = main(["simulate", str(_weak_observer_scenario(tmp_path)), "--vehicle", "unit",
                 "--duration", "0.2", "--out", str(tmp_path / "out")])
    assert code == 0 and (tmp_path / "out" / "timeseries.csv").exists()
    err = capsys.readouterr().err
    assert "warning" in err and "(23)" in err


def test_reproduce_realistic_set_writes_figures_and_metrics_of_the_realistic_runs(tmp_path):
    assert main(["reproduce", "--set", "realistic", "--duration", "0.3", "--out",
                 str(tmp_path)]) == 0
    assert len(list((tmp_path / "figures").glob("fig*.png"))) == 24
    metrics = pd.read_csv(tmp_path / "metrics.csv")
    assert set(metrics["scenario"]) == {"realistic-pd", "realistic-model-based",
                                        "realistic-nn-full-state", "realistic-nn-output-feedback"}


def test_simulate_param_sets_a_scenario_field_by_its_dotted_name(tmp_path):
    base, changed = tmp_path / "base", tmp_path / "changed"
    args = ["simulate", "realistic-model-based", "--duration", "0.3"]
    assert main([*args, "--out", str(base)]) == 0
    assert main([*args, "--out", str(changed), "--param", "model_error.inertia_scale=[1.2, 0.8, 1.0]",
                 "--param", "sensors.seed = 5"]) == 0
    a, b = pd.read_csv(base / "timeseries.csv"), pd.read_csv(changed / "timeseries.csv")
    assert (a["roll"] != b["roll"]).any()


@pytest.mark.parametrize("param, message", [
    ("sensors.sed=5", "no field 'sensors.sed'"),
    ("sensors.seed", "--param needs NAME=VALUE"),
    ("sensors.seed=[1,", "is not a TOML value"),
])
def test_simulate_bad_param_ends_with_one_message(tmp_path, capsys, param, message):
    assert main(["simulate", "realistic-pd", "--param", param, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
