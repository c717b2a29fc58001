"""A disturbance model of time and the plant state (a component) acts on the plant."""
from pathlib import Path

import numpy as np
import pytest

from fwmav import simulate
from fwmav.errors import ConfigError
from fwmav.scenarios.model import load_scenario

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "custom_disturbance"
DRAG = EXAMPLE / "paper-model-based-drag.toml"


@pytest.mark.parametrize("base", ["paper-model-based", "realistic-model-based"])
def test_recorded_disturbance_is_the_scenarios_plus_the_drag_on_the_state(base):
    over = {"disturbance.model.component": f"{EXAMPLE / 'drag.py'}:LinearDrag",
            "disturbance.model.translational": 0.01, "disturbance.model.rotational": 1e-4,
            "disturbance.model.wind": [0.5, 0.0, 0.0]}
    with_drag = simulate(load_scenario(base, over), duration=1.0)
    without = simulate(base, duration=1.0)
    assert with_drag.status == without.status == 0
    s, base_d = with_drag.signals, without.signals    # (80), steps, gusts: of time only
    wind = (0.5, 0.0, 0.0)
    for i, (axis, v) in enumerate(zip("xyz", ("vx", "vy", "vz"))):
        np.testing.assert_allclose(s[f"d_{axis}"], base_d[f"d_{axis}"] - 0.01 * (s[v] - wind[i]),
                                   rtol=1e-12, atol=1e-15)
    for axis in ("roll", "pitch", "yaw"):
        np.testing.assert_allclose(s[f"d_{axis}"],
                                   base_d[f"d_{axis}"] - 1e-4 * s[f"{axis}_rate"],
                                   rtol=1e-12, atol=1e-15)
    assert not np.array_equal(s["x"], without.signals["x"])      # and the vehicle feels it


def test_drag_example_flies_and_its_keys_are_fields():
    sc = load_scenario(DRAG, {"disturbance.model.wind": [1.0, 0.0, 0.0]})
    assert sc.disturbance_model.endswith("drag.py:LinearDrag")
    assert sc.disturbance_table.wind == [1.0, 0.0, 0.0]
    with pytest.raises(ConfigError, match="did you mean 'disturbance.model.translational'"):
        load_scenario(DRAG, {"disturbance.model.translationl": 1.0})


def test_a_user_position_controller_equal_to_the_paper_s_computes_the_same(tmp_path):
    source = (Path(__file__).resolve().parents[2] / "src" / "fwmav" / "controllers"
              / "position.py").read_text()
    # The built-in written as a user's file: the same class, imported from a copy.
    (tmp_path / "mine.py").write_text(
        "from fwmav.controllers.position import ModelBasedPosition\n\n\n"
        "class Mine(ModelBasedPosition):\n    name = 'mine'\n")
    assert "class ModelBasedPosition(PositionController)" in source
    ref = f"{tmp_path / 'mine.py'}:Mine"
    user = simulate(load_scenario("paper-model-based", {"position.controller": ref}),
                    duration=1.0)
    built_in = simulate("paper-model-based", duration=1.0)
    for k in built_in.signals:
        np.testing.assert_array_equal(user.signals[k], built_in.signals[k], err_msg=k)
