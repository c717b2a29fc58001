"""The command line end to end on short horizons, and its handling of bad input."""
import json
import re
import subprocess
import sys

import pandas as pd
import pytest

from fwmav.analysis.metrics import METRIC_COLUMNS
from fwmav.cli import main
from fwmav.engine.result import SIGNAL_NAMES


def test_simulate_writes_timeseries_and_metrics_at_full_precision(tmp_path, capsys):
    code = main(["simulate", "paper-model-based", "--vehicle", "unit", "--duration", "0.5",
                 "--out", str(tmp_path)])
    assert code == 0
    ts = pd.read_csv(tmp_path / "timeseries.csv")
    # the signals, then the states of the controllers' observers (3 each)
    assert list(ts.columns) == ["t", *SIGNAL_NAMES, *(f"{loop}.observer[{i}]"
                                                      for loop in ("position", "attitude")
                                                      for i in range(3))]
    assert len(ts) == 51 and ts["t"].iloc[-1] == pytest.approx(0.5)
    assert (ts["e_roll"] == ts["roll"] - ts["roll_ref"]).mean() > 0.9
    text = (tmp_path / "timeseries.csv").read_text().splitlines()[10]
    assert max(len(v) for v in text.split(",")) >= 17          # 17 significant digits
    metrics = pd.read_csv(tmp_path / "metrics.csv")
    assert list(metrics.columns) == list(METRIC_COLUMNS)
    assert len(metrics) == 6
    assert (metrics["t_start"] == 0.25).all() and (metrics["t_end"] == 0.5).all()
    assert set(metrics["status"]) == {"ok"}


def test_pd_timeseries_has_empty_attitude_estimates(tmp_path):
    assert main(["simulate", "paper-pd", "--duration", "0.2", "--out", str(tmp_path)]) == 0
    ts = pd.read_csv(tmp_path / "timeseries.csv")
    assert ts["d_hat_roll"].isna().all() and ts["d_hat_x"].notna().all()


def test_reproduce_and_simulate_write_to_their_own_default_directories(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["reproduce", "--vehicle", "unit", "--duration", "0.3",
                 "--param", "position.K3=400.0"]) == 0
    run = tmp_path / "out" / "reproduce" / "paper+position.K3=400-unit"
    figures = sorted(p.name for p in (run / "figures").glob("fig*.png"))
    assert len(figures) == 24
    assert [f[:5] for f in figures] == [f"fig{n:02d}" for n in range(4, 28)]
    assert (run / "figures" / "comparison.png").stat().st_size > 10_000
    metrics = pd.read_csv(run / "metrics.csv")
    assert len(metrics) == 4 * 6
    assert set(metrics["scenario"]) == {"paper-pd", "paper-model-based", "paper-nn-full-state",
                                        "paper-nn-output-feedback"}
    assert metrics["label"].str.endswith("[position.K3=400]").all()
    manifest = json.loads((run / "run.json").read_text())
    assert manifest["command"] == "reproduce" and manifest["vehicle"] == "unit"
    assert manifest["parameters"] == {"position.K3": 400.0} and manifest["window"] == [0.15, 0.3]
    assert len(manifest["files"]) == 25 + 1 and manifest["fwmav_version"]
    before = (run / "metrics.csv").read_bytes()
    assert main(["simulate", "paper-pd", "--vehicle", "unit", "--duration", "0.2"]) == 0
    assert (tmp_path / "out" / "simulate" / "paper-pd-unit" / "timeseries.csv").exists()
    assert (run / "metrics.csv").read_bytes() == before          # not overwritten


def test_runs_with_other_parameters_get_default_directories_of_their_own(tmp_path,
                                                                          monkeypatch):
    monkeypatch.chdir(tmp_path)
    args = ["simulate", "paper-pd", "--vehicle", "unit", "--duration", "0.1"]
    assert main(args) == 0
    assert main([*args, "--param", "attitude.Kp=[1.0, 2.0, 3.0]", "--param",
                 'scenario.description="a b/c"']) == 0
    runs = sorted(p.name for p in (tmp_path / "out" / "simulate").iterdir())
    assert runs == ["paper-pd+attitude.Kp=_1_2_3_+scenario.description=a_b_c-unit",
                    "paper-pd-unit"]
    assert main([*args, "--param", f'scenario.description="{"x" * 300}"']) == 0
    names = [p.name for p in (tmp_path / "out" / "simulate").iterdir()]
    assert len(names) == 3 and max(map(len, names)) <= 120


def test_an_interrupted_rerun_leaves_the_previous_run_whole(tmp_path, monkeypatch, capsys):
    out = tmp_path / "run"
    args = ["simulate", "paper-pd", "--vehicle", "unit", "--out", str(out)]
    assert main([*args, "--duration", "0.2"]) == 0
    before = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    assert any(p.parts[0] == "figures" for p in before)

    def interrupted(*_):
        raise KeyboardInterrupt
    monkeypatch.setattr("fwmav.analysis.metrics.write_metrics", interrupted)
    assert main([*args, "--duration", "0.3"]) == 130       # after writing timeseries.csv
    assert capsys.readouterr().err.strip().endswith("fwmav: interrupted")
    assert {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()} == before
    assert [p.name for p in tmp_path.iterdir()] == ["run"]   # no temporary directory left


def test_ctrl_c_while_figures_are_written_leaves_no_output(tmp_path, monkeypatch, capsys):
    def interrupted(*_):
        raise KeyboardInterrupt
    monkeypatch.setattr("fwmav.analysis.figures.comparison_figure", interrupted)
    out = tmp_path / "out" / "reproduce"
    assert main(["reproduce", "--vehicle", "unit", "--duration", "0.2", "--out", str(out)]) == 130
    assert capsys.readouterr().err.strip().endswith("fwmav: interrupted")
    assert list(tmp_path.iterdir()) == []          # neither the run nor the parents it made


def test_a_directory_that_fwmav_did_not_write_is_refused_before_running(tmp_path, capsys):
    (tmp_path / "notes.txt").write_text("mine")
    assert main(["simulate", "paper-pd", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "refusing to replace" in err and "notes.txt" in err
    assert [p.name for p in tmp_path.iterdir()] == ["notes.txt"]
    assert main(["simulate", "paper-pd", "--out", str(tmp_path / "notes.txt")]) == 2


def _exit_code(args):
    try:
        return main(args)
    except SystemExit as exc:       # argparse
        return exc.code


@pytest.mark.parametrize("args", [
    ["simulate", "paper-pd", "--duration", "inf"],
    ["simulate", "paper-pd", "--duration", "nan"],
    ["simulate", "paper-pd", "--duration", "-1"],
    ["simulate", "paper-pd", "--duration", "1e9"],
    ["simulate", "paper-pd", "--duration", "0.001"],
    ["simulate", "paper-pd", "--rtol", "2"],
    ["simulate", "paper-pd", "--rtol", "1e-30"],
    ["simulate"],
    ["reproduce", "--jobs", "0"],
    ["reproduce", "--jobs", "-2"],
    ["reproduce", "--duration", "1e9"],
    ["reproduce", "--param", "attitude.Kp=1.0"],       # not a field of the NN scenarios
])
def test_bad_command_lines_end_in_one_message_and_exit_2_creating_nothing(tmp_path, capsys,
                                                                           args):
    out = tmp_path / "out"
    assert _exit_code([*args, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("fwmav: error: ") and len(err.strip().splitlines()) == 1
    assert not out.exists()


def test_version_is_the_installed_package_version(capsys):
    from importlib.metadata import version
    import fwmav
    assert _exit_code(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"fwmav {version('fwmav')}" == \
        f"fwmav {fwmav.__version__}"


def test_list_prints_each_scenario_and_vehicle_with_its_description(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    from fwmav.scenarios.model import load_scenario, shipped_scenarios
    for name in shipped_scenarios():
        assert any(line.split()[0] == name and load_scenario(name).description in line
                   for line in out.splitlines())
    assert "Purdue hummingbird robot" in out


def test_a_diverged_run_exits_1_with_its_outcome_in_the_metrics(tmp_path):
    assert main(["simulate", "paper-pd", "--vehicle", "unit", "--duration", "2.5",
                 "--out", str(tmp_path)]) == 1
    metrics = pd.read_csv(tmp_path / "metrics.csv")
    from fwmav.status import Outcome
    assert set(metrics["status"]) <= {o.label for o in Outcome} - {"ok"}
    assert metrics["message"].str.startswith("diverged at t =").all()


def test_progress_does_not_flood_a_log(tmp_path):
    log = tmp_path / "stderr.txt"
    with open(log, "w") as stderr:
        proc = subprocess.run([sys.executable, "-m", "fwmav.cli", "simulate", "paper-pd",
                               "--duration", "6", "--out", str(tmp_path / "out")],
                              stderr=stderr, stdout=subprocess.PIPE, text=True)
    assert proc.returncode == 0
    assert len(re.split(r"[\r\n]+", log.read_text().strip())) <= 2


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


@pytest.mark.parametrize("command", [["simulate", "paper-pd"], ["reproduce"],
                                     ["sweep", "spec.toml"],
                                     ["tethered", "flapping-hummingbird", "--amplitude", "120"]])
def test_an_empty_output_name_is_refused_with_one_line_and_exit_2(command, capsys):
    with pytest.raises(SystemExit) as exc:
        main([*command, "--out", ""])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("fwmav: error: argument --out: give a directory")


def test_list_names_every_built_in_component_under_its_kind(capsys):
    from fwmav.components.registry import BUILT_IN
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    components = out[out.index("components"):].splitlines()
    for kind, names in BUILT_IN.items():
        at = components.index(f"  {kind}:")
        listed = [line.split()[0] for line in components[at + 1:at + 1 + len(names)]]
        assert listed == list(names)


def test_show_prints_a_shipped_file_that_runs_as_a_copy(tmp_path, capsys):
    from fwmav.scenarios.model import DATA_DIR, load_scenario
    assert main(["show", "paper-pd"]) == 0
    text = capsys.readouterr().out
    assert text == (DATA_DIR / "paper-pd.toml").read_text()
    (tmp_path / "mine.toml").write_text(text)
    assert load_scenario(tmp_path / "mine.toml").attitude_controller == "pd"
    assert main(["show", "papr-pd"]) == 2
    assert "did you mean 'paper-pd'?" in capsys.readouterr().err


def test_fields_lists_every_param_name_with_the_value_the_file_gives(capsys):
    from fwmav.schema import scenario_fields
    from fwmav.scenarios.model import load_scenario
    assert main(["fields", "paper-pd"]) == 0
    lines = capsys.readouterr().out.splitlines()
    names = [line.split()[0] for line in lines]
    assert names == list(scenario_fields(*load_scenario("paper-pd").components))
    kp = next(line for line in lines if line.startswith("attitude.Kp "))
    assert kp.split()[1] == "30000.0" and "N m/rad" in kp
    step = next(line for line in lines if line.startswith("disturbance.attitude.step.time "))
    assert "default 0.0" in step
