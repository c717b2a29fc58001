"""A user's law that raises, returns NaN, exits or is interrupted ends its run with an outcome
that names it (compiled or plain Python), and a law that does not compile is explained."""
import csv
import textwrap

import numpy as np
import pytest

from fwmav import simulate
from fwmav.cli import main
from fwmav.errors import ConfigError
from fwmav.scenarios.model import load_scenario
from fwmav.status import Outcome

LAWS = '''
import math
import sys

import numpy as np
from pydantic import Field

from fwmav.components import AttitudeController, Param, compiled
from fwmav.linalg3 import load3, mv, neg, rows, sub
from fwmav.schema import SPDMatrix, Table


class Gains(Table):
    Kp: SPDMatrix = Field(description="N m/rad")
    Kd: SPDMatrix = Field(description="N m s/rad")
    mode: float = Field(0.0, description="how the law fails (after 0.05 s but for 6)")


PARAMETERS = {"Kp": Param((3, 3), "proportional gain", "N m/rad"),
              "Kd": Param((3, 3), "derivative gain", "N m s/rad"),
              "mode": Param((), "how it fails", "")}


@compiled
def failing(t, y, trig, ref, Kp, Kd, mode):
    qd, dqd, _ = ref
    torque = sub(neg(mv(rows(Kp), sub(load3(y, 0), qd))), mv(rows(Kd), sub(load3(y, 3), dqd)))
    if mode == 6.0:
        raise ValueError("never works")
    if t > 0.05:
        if mode == 1.0:
            raise ValueError("gain schedule out of range")
        if mode == 2.0:
            return (np.nan, torque[1], torque[2]), (np.nan, np.nan, np.nan)
    return torque, (np.nan, np.nan, np.nan)


def failing_python(t, y, trig, ref, Kp, Kd, mode):
    torque, estimate = failing(t, np.asarray(y), trig, ref, Kp, Kd, 0.0)
    if t > 0.05:
        if mode == 1.0:
            raise ValueError("python gain schedule out of range")
        if mode == 2.0:
            return (math.nan, torque[1], torque[2]), estimate
        if mode == 3.0:
            sys.exit(0)
        if mode == 4.0:
            raise KeyboardInterrupt
        if mode == 5.0:
            return (1.0, 2.0), estimate
    return torque, estimate


class Failing(AttitudeController):
    name = "failing"
    Table = Gains
    parameters = PARAMETERS
    update = failing


class FailingPython(AttitudeController):
    name = "failing-python"
    Table = Gains
    parameters = PARAMETERS
    update = staticmethod(failing_python)
'''

BROKEN = '''
import numpy as np
from fwmav.components import AttitudeController, Param, compiled
from fwmav.schema import SPDMatrix, Table
from pydantic import Field


class Gains(Table):
    Kp: SPDMatrix = Field(description="N m/rad")
    Kd: SPDMatrix = Field(description="N m s/rad")


@compiled
def undefined(t, y, trig, ref, Kp, Kd):
    return (y[0] * undefined_gain, 0.0, 0.0), (np.nan, np.nan, np.nan)


@compiled
def wrong_types(t, y, trig, ref, Kp, Kd):
    q = np.quantile(y, "half")
    return (q, 0.0, 0.0), (np.nan, np.nan, np.nan)


def _law(name, update):
    return type(name, (AttitudeController,), {
        "name": name, "Table": Gains, "update": update,
        "parameters": {"Kp": Param((3, 3), "p", "N m/rad"), "Kd": Param((3, 3), "d", "N m s/rad")}})


Undefined = _law("Undefined", undefined)
WrongTypes = _law("WrongTypes", wrong_types)
'''


DIVERGING = '''
import numpy as np
from pydantic import Field

from fwmav.components import AttitudeController, Param, State, compiled
from fwmav.linalg3 import load3, mv, neg, rows, sub
from fwmav.schema import SPDMatrix, Table


class Gains(Table):
    Kp: SPDMatrix = Field(description="N m/rad")
    Kd: SPDMatrix = Field(description="N m s/rad")


@compiled
def pd_with_a_runaway_state(t, y, trig, ref, memory, memory_rate, Kp, Kd):
    qd, dqd, _ = ref
    for i in range(3):              # x <- x + T * 1e6 x: a thousandfold a sample at 1 kHz
        memory_rate[i] = 1e6 * memory[i] + 1.0
    torque = sub(neg(mv(rows(Kp), sub(load3(y, 0), qd))), mv(rows(Kd), sub(load3(y, 3), dqd)))
    return torque, (np.nan, np.nan, np.nan)           # the torque never reads the state


class Runaway(AttitudeController):
    name = "runaway"
    Table = Gains
    states = {"memory": State(3, "a state nothing reads")}
    parameters = {"Kp": Param((3, 3), "p", "N m/rad"), "Kd": Param((3, 3), "d", "N m s/rad")}
    update = pd_with_a_runaway_state
'''


def test_a_controller_state_that_becomes_infinite_ends_the_run_as_controller_diverged(
        tmp_path):
    # the plant stays finite and in its limits; only the controller's own state runs away
    path = tmp_path / "runaway.py"
    path.write_text(textwrap.dedent(DIVERGING))
    r = simulate(load_scenario("realistic-pd", {"attitude.controller": f"{path}:Runaway"}),
                 duration=0.5)
    assert r.status == Outcome.CONTROLLER_DIVERGED and not r.succeeded
    # 1001 ** k passes 1.8e308 after some 103 samples
    assert 0.09 < r.t_stop < 0.12 and "diverged" in r.message
    assert np.all(np.isfinite(r["e_roll"][r.t < r.t_stop - 0.01]))


@pytest.fixture(scope="module")
def laws(tmp_path_factory):
    path = tmp_path_factory.mktemp("laws") / "laws.py"
    path.write_text(textwrap.dedent(LAWS))
    return path


def _sampled(laws, law, mode):
    return load_scenario("realistic-pd", {"attitude.controller": f"{laws}:{law}",
                                          "attitude.mode": mode})


def test_a_compiled_law_that_raises_stops_the_sampled_run_at_that_sample_naming_it(laws):
    r = simulate(_sampled(laws, "Failing", 1.0), duration=0.2)
    assert r.status == Outcome.COMPONENT_ERROR
    first, *frames = r.message.splitlines()
    assert first.startswith("stopped at t = 0.051 s: the attitude controller ")
    assert "laws.py:Failing raised ValueError: gain schedule out of range" in first
    assert any("laws.py" in line for line in frames)
    assert 0.051 <= r.t_stop <= 0.052 + 1e-9      # at most the period after that sample


def test_a_compiled_law_that_returns_nan_is_non_finite_at_the_sample_that_made_it(laws):
    r = simulate(_sampled(laws, "Failing", 2.0), duration=0.2)
    assert r.status == Outcome.NON_FINITE
    assert r.message.startswith("stopped at t = 0.051 s: the attitude controller ")
    assert r.message.endswith("laws.py:Failing returned a non-finite torque")


def test_a_python_law_that_raises_is_reported_with_the_users_own_frames_only(laws):
    r = simulate(_sampled(laws, "FailingPython", 1.0), duration=0.2)
    assert r.status == Outcome.COMPONENT_ERROR
    first, *frames = r.message.splitlines()
    assert first == (f"stopped at t = 0.051 s: the attitude controller {laws}:FailingPython "
                     f"raised ValueError: python gain schedule out of range")
    assert frames and all("fwmav" not in line or "laws.py" in line for line in frames)
    assert any("failing_python" in line for line in frames)


@pytest.mark.parametrize("mode, outcome, words", [
    (2.0, Outcome.NON_FINITE, "returned a non-finite torque"),
    (3.0, Outcome.COMPONENT_ERROR, "raised SystemExit (sys.exit(0))"),
    (5.0, Outcome.COMPONENT_ERROR, "update returned ((1.0, 2.0)"),
])
def test_a_python_law_that_returns_nan_exits_or_returns_a_wrong_shape_fails_its_run(
        laws, mode, outcome, words):
    r = simulate(_sampled(laws, "FailingPython", mode), duration=0.2)
    assert r.status == outcome and not r.succeeded
    assert words in r.message


def test_a_keyboard_interrupt_from_a_python_law_ends_the_command_with_exit_130(laws, tmp_path):
    with pytest.raises(KeyboardInterrupt):
        simulate(_sampled(laws, "FailingPython", 4.0), duration=0.2)
    assert main(["simulate", "realistic-pd", "--param",
                 f'attitude.controller="{laws}:FailingPython"', "--param", "attitude.mode=4.0",
                 "--duration", "0.2", "--out", str(tmp_path / "run")]) == 130
    assert not (tmp_path / "run").exists()


def test_simulate_writes_the_failed_run_and_exits_1_with_its_outcome(laws, tmp_path, capsys):
    assert main(["simulate", "realistic-pd", "--param", f'attitude.controller="{laws}:Failing"',
                 "--param", "attitude.mode=1.0", "--duration", "0.2",
                 "--out", str(tmp_path)]) == 1
    with open(tmp_path / "metrics.csv") as f:
        rows = list(csv.DictReader(f))
    assert {row["status"] for row in rows} == {"component_error"}
    out = capsys.readouterr().out
    assert "raised ValueError: gain schedule out of range" in out
    assert "Exception ignored" not in out + capsys.readouterr().err


def test_a_compiled_law_that_raises_in_the_continuous_loop_stops_it_naming_it(laws):
    scenario = load_scenario("paper-pd", {"attitude.controller": f"{laws}:Failing",
                                          "attitude.mode": 1.0})
    r = simulate(scenario, duration=0.2)
    assert r.status == Outcome.COMPONENT_ERROR
    assert "laws.py:Failing raised ValueError: gain schedule out of range" in r.message
    assert 0.05 <= r.t_stop < 0.06
    assert 0.05 < float(r.message.split("t = ")[1].split(" s")[0]) < 0.06


@pytest.fixture(scope="module")
def broken(tmp_path_factory):
    path = tmp_path_factory.mktemp("broken") / "broken.py"
    path.write_text(textwrap.dedent(BROKEN))
    return path


def _refusal(path, law):
    """The message of the ConfigError that refuses the loop of ``path:law``."""
    with pytest.raises(ConfigError) as info:
        simulate(load_scenario("paper-pd", {"attitude.controller": f"{path}:{law}"}),
                 duration=0.1)
    return str(info.value)


def test_an_undefined_name_is_explained_with_the_users_file_line_and_a_hint(broken):
    text = _refusal(broken, "Undefined")
    assert "NameError: name 'undefined_gain' is not defined" in text
    line = next(i for i, s in enumerate(BROKEN.splitlines(), 1) if "* undefined_gain" in s)
    assert f'File "{broken}", line {line}' in text
    assert "hint: the law uses a name its file does not define" in text
    assert "two 3-tuples" not in text


def test_a_call_numba_cannot_type_shows_the_function_the_types_and_the_line(broken):
    text = _refusal(broken, "WrongTypes")
    assert "No implementation of function Function(<function quantile>)" in text
    assert "quantile(array(float64, 1d, C), Literal[str](half))" in text
    assert 'np.quantile(y, "half")' in text and f'File "{broken}"' in text
    assert "numpysupported" in text and " at 0x" not in text


def test_a_nan_of_a_compiled_law_in_the_continuous_loop_is_named_when_the_run_then_fails(laws):
    r = simulate(load_scenario("paper-pd", {"attitude.controller": f"{laws}:Failing",
                                            "attitude.mode": 2.0}), duration=0.2)
    assert r.status == Outcome.NON_FINITE
    assert "laws.py:Failing returned a non-finite torque at t = 0.05" in r.message


def test_each_check_of_the_generated_loops_notes_the_output_it_names():
    import re

    from fwmav.closed_loop import compose, faults, templates
    text = templates.VEHICLE + templates.RIGID_BODY + templates.MOVED_BODY + "".join(
        compose._store(kind, out, 0, "r") for kind, out in faults.OUTPUTS[:2])
    found = re.findall(r'raise NonFiniteOutput\("([\w ]+)", "([\w ]+)"\)\s+'
                       r'note_non_finite\(p, t, (\d)\)', text)
    assert sorted((int(code), (kind, out)) for kind, out, code in found) == \
        list(enumerate(faults.OUTPUTS))
    assert all(faults.NAMES[kind] for kind, _ in faults.OUTPUTS)


def test_a_compiled_law_that_raises_before_the_run_begins_is_one_message_and_exit_1(
        laws, tmp_path, capsys):
    from fwmav.errors import ComponentError
    with pytest.raises(ComponentError, match="at t = 0 s, the attitude controller .*laws.py:"
                                             "Failing raised ValueError: never works"):
        simulate(_sampled(laws, "Failing", 6.0), duration=0.2)
    assert main(["simulate", "realistic-pd", "--param", f'attitude.controller="{laws}:Failing"',
                 "--param", "attitude.mode=6.0", "--duration", "0.2",
                 "--out", str(tmp_path / "run")]) == 1
    err = capsys.readouterr().err
    assert err.startswith("fwmav: error: at t = 0 s, the attitude controller")
    assert "Traceback" not in err and 'laws.py", line' in err

