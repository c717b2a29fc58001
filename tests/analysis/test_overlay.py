"""``fwmav simulate`` draws its figures, ``fwmav plot`` redraws one run or overlays several,
each run named by its run.json."""
import json

import pytest

from fwmav.analysis.overlay import DEFAULT_GROUPS, distinct_labels
from fwmav.cli import main
from fwmav.output import load


def test_simulate_writes_the_six_figures_of_its_run_and_lists_them(rigid_runs):
    run = rigid_runs[0]
    figures = sorted(p.name for p in (run / "figures").iterdir())
    assert figures == ["fig04_pd_attitude_tracking.png", "fig05_pd_position_tracking.png",
                       "fig06_pd_attitude_errors.png", "fig07_pd_position_errors.png",
                       "fig08_pd_attitude_inputs.png", "fig09_pd_position_inputs.png"]
    listed = json.loads((run / "run.json").read_text())["files"]
    assert all(f"figures/{name}" in listed for name in figures)


def test_no_figures_writes_none(tmp_path):
    out = tmp_path / "r"
    assert main(["simulate", "paper-pd", "--vehicle", "unit", "--duration", "0.1",
                 "--out", str(out), "--no-figures"]) == 0
    assert not (out / "figures").exists()


def test_a_flapping_run_also_draws_its_wings(flapping_run, tmp_path):
    out = tmp_path / "p"
    assert main(["plot", str(flapping_run), "--out", str(out)]) == 0
    assert (out / "wings.png").stat().st_size > 5000


def test_load_gives_the_run_its_names_and_outcome_from_run_json(rigid_runs):
    result = load(rigid_runs[1])
    assert (result.scenario, result.vehicle, result.attitude_controller) == (
        "paper-model-based", "unit", "model-based")
    assert result.succeeded and result.message == "ok" and result.t_stop == pytest.approx(0.3)
    assert result.metadata["command"] == "simulate" and result.stats["steps"] > 0
    import fwmav
    assert fwmav.load(rigid_runs[1]).label == "paper-model-based"


def test_plot_overlays_two_runs_labelled_by_their_run_json(rigid_runs, tmp_path, capsys):
    out = tmp_path / "both"
    assert main(["plot", *map(str, rigid_runs), "--out", str(out)]) == 0
    assert sorted(p.stem for p in out.glob("*.png")) == sorted(DEFAULT_GROUPS)
    assert json.loads((out / "run.json").read_text())["labels"] == ["paper-pd",
                                                                     "paper-model-based"]
    assert "wrote 6 figures" in capsys.readouterr().out


def test_plot_draws_the_signals_asked_for(rigid_runs, tmp_path):
    out = tmp_path / "some"
    assert main(["plot", *map(str, rigid_runs), "--signals", "rates,e_roll,u_applied_x",
                 "--out", str(out)]) == 0
    assert sorted(p.name for p in out.glob("*.png")) == ["rates.png", "signals.png"]


@pytest.mark.parametrize("signals, message", [
    ("e_rol", "no signal 'e_rol' in paper-pd"),
    ("wings", "--signals wings: not recorded by paper-pd"),
    (",", "--signals: give signal groups or names"),
])
def test_plot_refuses_signals_it_cannot_draw(rigid_runs, tmp_path, capsys, signals, message):
    assert main(["plot", str(rigid_runs[0]), "--signals", signals,
                 "--out", str(tmp_path / "x")]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


def test_runs_of_one_label_are_told_apart(rigid_runs):
    one = load(rigid_runs[0])
    assert distinct_labels([one, one], ["a", "b"]) == ["paper-pd on unit (a)",
                                                       "paper-pd on unit (b)"]


def test_a_directory_that_holds_no_run_is_one_line_and_exit_2(tmp_path, capsys):
    (tmp_path / "run.json").write_text("{not json")
    assert main(["plot", str(tmp_path), "--out", str(tmp_path / "o")]) == 2
    assert "not a run manifest" in capsys.readouterr().err


def test_plot_never_replaces_a_run_it_draws(rigid_runs, capsys):
    before = sorted(p.name for p in rigid_runs[0].iterdir())
    assert main(["plot", str(rigid_runs[0]), "--out", str(rigid_runs[0])]) == 2
    assert "holds the run" in capsys.readouterr().err
    assert sorted(p.name for p in rigid_runs[0].iterdir()) == before


def test_a_run_json_without_an_outcome_names_its_controller_by_its_component(rigid_runs,
                                                                           tmp_path):
    import shutil
    old = tmp_path / "old"
    shutil.copytree(rigid_runs[0], old)
    record = json.loads((old / "run.json").read_text())
    for key in ("attitude_controller", "status", "outcome", "message", "t_stop", "stats"):
        del record["scenarios"][0][key]
    (old / "run.json").write_text(json.dumps(record))
    result = load(old)
    assert result.attitude_controller == "pd" and result.label == "paper-pd"
