"""The controller list, the field names and docs/file-formats.md come from the declarations."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

from fwmav.components.registry import BUILT_IN
from fwmav.scenarios.model import ATTITUDE_GAINS, POSITION_GAINS
from fwmav.schema import (ATTITUDE_CONTROLLERS, json_schema, reference_markdown,
                          scenario_fields, vehicle_fields)

DOCS = Path(__file__).resolve().parents[2] / "docs" / "file-formats.md"


def test_the_compiled_controller_codes_follow_the_declared_controllers():
    # the shipped format declares these; a built-in beside them brings its own table
    assert tuple(BUILT_IN["attitude"])[:len(ATTITUDE_CONTROLLERS)] == ATTITUDE_CONTROLLERS
    assert tuple(BUILT_IN["attitude"])[len(ATTITUDE_CONTROLLERS):] == ("open-loop",)
    assert set(ATTITUDE_GAINS) == set(ATTITUDE_CONTROLLERS)
    assert ATTITUDE_GAINS["pd"] == ("Kp", "Kd")
    assert ATTITUDE_GAINS["model-based"] == ("K1", "K2", "observer_gain", "e1_weight")
    assert POSITION_GAINS == ("K3", "K4", "observer_gain", "e1_weight")


@pytest.mark.parametrize("controller, present, absent", [
    ("pd", {"attitude.Kp", "attitude.Kd"},
     {"attitude.K1", "attitude.e1_weight", "attitude.network.nodes",
      "attitude.nominal_model.inertia", "attitude.high_gain_observer.epsilon"}),
    ("model-based", {"attitude.K1", "attitude.e1_weight"},
     {"attitude.Kp", "attitude.network.nodes", "attitude.high_gain_observer.lambda"}),
    ("nn-full-state", {"attitude.network.gamma", "attitude.nominal_model.inertia_scale"},
     {"attitude.high_gain_observer.epsilon"}),
    ("nn-output-feedback", {"attitude.high_gain_observer.epsilon",
                            "attitude.high_gain_observer.lambda"}, {"attitude.Kd"}),
])
def test_which_attitude_fields_exist_depends_on_the_controller(controller, present, absent):
    fields = set(scenario_fields(controller))
    assert present <= fields and not absent & fields
    assert {"sensors.delay", "disturbance.position.gust.seed", "model_error.mass_scale",
            "control.sample_rate", "scenario.duration"} <= fields


def test_vehicle_fields_are_named_with_the_vehicle_prefix():
    assert {"vehicle.mass", "vehicle.gravity", "vehicle.inertia", "vehicle.inertia_scale",
            "vehicle.wing.length"} <= set(vehicle_fields())


def test_the_committed_file_formats_reference_is_the_generated_one():
    assert DOCS.read_text() == reference_markdown(), \
        "docs/file-formats.md is stale: write fwmav.schema.reference_markdown() to it"


def test_the_reference_documents_every_field_with_a_meaning():
    text = reference_markdown()
    for controller in ATTITUDE_CONTROLLERS:
        for name, field in scenario_fields(controller).items():
            assert field.description, name
            assert f"| `{name.rsplit('.', 1)[-1]}` |" in text, name
    assert '### [attitude] with controller = "nn-output-feedback"' in text


@pytest.mark.parametrize("kind", ["vehicle", "scenario", "sweep"])
def test_each_format_has_a_json_schema_that_forbids_unknown_keys(kind):
    schema = json.loads(json.dumps(json_schema(kind)))
    assert schema["additionalProperties"] is False


def test_importing_the_schema_does_not_import_numpy_or_build_validators():
    code = ("import sys, fwmav.schema, fwmav.schema.scenario as s; "
            "print('numpy' in sys.modules, s.ScenarioFile.__pydantic_complete__)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]


def test_param_values_parse_without_tomllib_as_on_python_3_10():
    code = ("import sys, tomllib; sys.modules['tomli'] = tomllib; sys.modules['tomllib'] = None; "
            "from fwmav.cli.commands import _parameters; print(_parameters(['attitude.Kp=[1, 2, 3]']))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "{'attitude.Kp': [1, 2, 3]}"
