"""Bad references to a controller are refused with one message that says what to fix."""
import pytest

from fwmav.cli import main
from fwmav.components.registry import BUILT_IN, load
from fwmav.errors import ConfigError
from fwmav.scenarios.model import DATA_DIR, load_scenario

GOOD = '''
import numpy as np
from pydantic import Field
from fwmav.components import AttitudeController, Param, compiled
from fwmav.schema import SPDMatrix, Table

class Gains(Table):
    Kp: SPDMatrix = Field(description="N m/rad")

@compiled
def update(t, y, trig, ref, Kp):
    return (-Kp[0, 0] * y[0], -Kp[1, 1] * y[1], -Kp[2, 2] * y[2]), (np.nan, np.nan, np.nan)

class P(AttitudeController):
    Table = Gains
    parameters = {"Kp": Param((3, 3))}
    update = update
'''


def scenario_with(tmp_path, controller, source=GOOD, gains="Kp = 30000.0"):
    (tmp_path / "ctrl.py").write_text(source)
    text = (DATA_DIR / "paper-pd.toml").read_text()
    text = text.replace('controller = "pd"\nKp = 30000.0\nKd = 0.5',
                        f'controller = "{controller}"\n{gains}')
    path = tmp_path / "s.toml"
    path.write_text(text)
    return path


def test_every_built_in_is_a_component_with_its_declared_name():
    for kind, names in BUILT_IN.items():
        for name in names:
            assert load(name, kind).name == name


def test_a_minimal_user_controller_loads(tmp_path):
    sc = load_scenario(scenario_with(tmp_path, "ctrl.py:P"))
    assert sc.controller_name == "P"


@pytest.mark.parametrize("controller, source, gains, message", [
    ("nothere.py:P", GOOD, "Kp = 1.0", "does not exist"),
    ("folder.py:P", GOOD, "Kp = 1.0", "folder.py is a directory, not a Python file"),
    ("ctrl.py:Q", GOOD, "Kp = 1.0", "has no class 'Q'"),
    ("ctrl.py:Gains", GOOD, "Kp = 1.0", "not a subclass"),
    ("ctrl.py:P", GOOD.replace("ref, Kp)", "ref, K)"), "Kp = 1.0", "must take"),
    ("ctrl.py:P", GOOD + "\nraise RuntimeError('boom')\n", "Kp = 1.0", "failed to import"),
    ("no_such_module_xyz:P", GOOD, "Kp = 1.0", "cannot import"),
    ("ctrl.py:P", GOOD, "Kp = 1.0\nKpp = 2.0", "unknown key 'Kpp'"),
    ("ctrl.py:P", GOOD, "Kp = -1.0", "positive"),
    ("pid", GOOD, "Kp = 1.0", "controller"),
])
def test_bad_controller_references_are_refused_with_one_message(tmp_path, controller, source,
                                                                gains, message):
    (tmp_path / "folder.py").mkdir()
    path = scenario_with(tmp_path, controller, source, gains)
    with pytest.raises(ConfigError, match=message):
        load_scenario(path)


def test_a_plain_python_controller_in_a_continuous_loop_gives_exit_2_and_one_line(tmp_path,
                                                                                  capsys):
    path = scenario_with(tmp_path, "ctrl.py:P", GOOD.replace("@compiled\n", ""))
    assert main(["simulate", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "runs only in a sampled-data scenario" in err[0]
    assert not (tmp_path / "out").exists()


def test_a_disturbance_model_must_be_compiled(tmp_path):
    from fwmav.components.base import check_update
    from fwmav.components import Disturbance

    class Plain(Disturbance):
        Table = object
        update = staticmethod(lambda t, x, trig: ((0.0,) * 3, (0.0,) * 3))
    with pytest.raises(ConfigError, match="must be compiled"):
        check_update(Plain, "disturbance")


def test_a_law_that_does_not_type_check_in_the_loop_is_one_short_message_with_a_fitting_hint(tmp_path, capsys):
    path = scenario_with(tmp_path, "ctrl.py:P", GOOD.replace(
        "return (-Kp[0, 0] * y[0], -Kp[1, 1] * y[1], -Kp[2, 2] * y[2]), (np.nan, np.nan, np.nan)",
        "return 1.0"))
    assert main(["simulate", str(path), "--duration", "0.1", "--out", str(tmp_path / "o")]) == 2
    err = [line for line in capsys.readouterr().err.strip().splitlines()
           if not line.startswith("compiling the closed loop")]     # the announcement
    assert len(err) <= 4 and err[0].endswith("ctrl.py:P' does not compile:")
    assert "failed to unpack float64" in err
    assert err[-1].startswith("hint: the attitude controller's update must return two 3-tuples")
    assert not (tmp_path / "o").exists()


def test_a_file_without_a_class_is_told_how_to_name_one(tmp_path):
    with pytest.raises(ConfigError, match="'file.py:Class' or 'module:Class'; got 'ctrl.py'"):
        load_scenario(scenario_with(tmp_path, "ctrl.py"))
    with pytest.raises(ConfigError, match="must name a file or module and a class"):
        load_scenario(scenario_with(tmp_path, ":P"))


@pytest.mark.parametrize("name", ["t", "ref", "lambda", "b", "not-a-name"])
def test_a_declared_name_that_cannot_be_an_argument_is_refused(name):
    from fwmav.components import AttitudeController, Param, compiled
    from fwmav.components.base import check_update

    @compiled
    def update(t, y, trig, ref):
        return (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)

    class Bad(AttitudeController):
        Table = object
        parameters = {name: Param(())}
    Bad.update = update
    with pytest.raises(ConfigError, match="cannot be an argument of update"):
        check_update(Bad, "attitude")


def test_a_damaged_generated_module_is_rewritten(tmp_path, monkeypatch):
    import sys
    from fwmav.closed_loop import compose
    monkeypatch.setattr(compose, "cache_dir", lambda: tmp_path)
    texts = compose.loop_source("pd")
    saved = {n: m for n, m in sys.modules.items() if n.startswith("fwmav_")}
    for name in saved:                            # as in a new process
        del sys.modules[name]
    compose._module.cache_clear()
    try:
        compose.compose("pd")
        written = {p.name.split("_")[1]: p for p in tmp_path.glob("fwmav_*.py")}
        assert sorted(written) == ["controllers", "loop", "vehicle"]
        for name in [n for n in sys.modules if n.startswith("fwmav_")]:
            del sys.modules[name]
        written["loop"].write_text(texts["loop"][:100])                 # truncated
        written["controllers"].write_bytes(b"\xff\xfe not python")     # garbage
        compose._module.cache_clear()
        compose.compose("pd")
        for kind, path in written.items():
            assert path.read_text() == texts[kind]
    finally:
        compose._module.cache_clear()
        for name in [n for n in sys.modules if n.startswith("fwmav_")]:
            del sys.modules[name]
        sys.modules.update(saved)



def test_a_run_says_which_user_code_it_runs_and_records_its_digest(tmp_path, capsys):
    import hashlib
    import json
    path = scenario_with(tmp_path, "ctrl.py:P")
    out = tmp_path / "out"
    main(["simulate", str(path), "--duration", "0.01", "--out", str(out)])
    code = tmp_path / "ctrl.py"
    digest = hashlib.sha256(code.read_bytes()).hexdigest()
    assert f"runs user code {code} (sha256 {digest[:16]}" in capsys.readouterr().out
    recorded = json.loads((out / "run.json").read_text())["scenarios"][0]["components"]
    assert recorded["attitude"]["file"] == str(code)
    assert recorded["attitude"]["sha256"] == digest
    assert "file" not in recorded["position"]                 # a built-in


def test_a_component_that_calls_sys_exit_fails_the_run_and_writes_nothing(tmp_path, capsys):
    path = scenario_with(tmp_path, "ctrl.py:P", "import sys\nsys.exit(0)\n")
    out = tmp_path / "out"
    assert main(["simulate", str(path), "--out", str(out)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "ended by SystemExit(0)" in err[0], err
    assert not out.exists()
