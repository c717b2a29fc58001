"""The thrust-vector cascade: (73) realised by thrust along the body axis and a tilt."""
import numpy as np
import pytest

from fwmav.components import PositionController
from fwmav.components.registry import load
from fwmav.controllers.thrust_vector import _tilt_command
from fwmav.errors import ConfigError
from fwmav.scenarios.model import load_scenario
from fwmav.simulation import build_run
from fwmav.vehicle.kinematics import rotation_inertial_from_body
from fwmav.vehicle.model import load_vehicle

MG = 0.12


def _thrust_axis(roll, pitch, yaw):
    """−z_B in the inertial frame (north-east-down): where the thrust points."""
    return -rotation_inertial_from_body(np.array([roll, pitch, yaw]))[:, 2]


@pytest.mark.parametrize("yaw", [0.0, 0.7, -2.0])
@pytest.mark.parametrize("force", [(0.02, 0.0, -MG), (0.0, -0.03, -MG), (0.01, 0.02, -MG),
                                   (0.0, 0.0, -MG)])
def test_the_commanded_tilt_points_the_thrust_along_the_wanted_force(force, yaw):
    roll, pitch = _tilt_command(force, yaw, 1.0)
    np.testing.assert_allclose(_thrust_axis(roll, pitch, yaw),
                               np.asarray(force) / np.linalg.norm(force), atol=1e-12)


def test_a_forward_force_pitches_the_nose_down_and_the_tilt_is_limited():
    roll, pitch = _tilt_command((0.05, 0.0, -MG), 0.0, 1.0)
    assert pitch < 0 and roll == 0.0
    assert _tilt_command((10.0, -10.0, -MG), 0.0, 0.3) == (-0.3, -0.3)    # west, north


def test_at_hover_the_cascade_asks_the_weight_and_no_tilt():
    vehicle = load_vehicle("flapping-hummingbird")
    sc = load_scenario("flapping-hover", {"initial.attitude": 0.0, "initial.position": 0.0})
    run = build_run(sc, vehicle)
    x = run.x0.copy()
    x[:12] = 0.0           # at the point and still (the run starts on the wingbeat's shake)
    u, _ = run.loop.control_values(0.0, x, x, run.p, np.zeros(x.size))
    assert u[5] == pytest.approx(-vehicle.mass * vehicle.gravity, rel=1e-12)
    np.testing.assert_array_equal(u[3:5], 0.0)
    at = run.states("position.tilt")
    np.testing.assert_array_equal(run.x0[at], 0.0)


def test_a_steering_position_controller_takes_the_attitude_reference_and_is_compiled(tmp_path):
    assert load("thrust-vector", "position").steers_attitude
    (tmp_path / "steer.py").write_text(
        "from fwmav.components import PositionController\n"
        "from fwmav.schema import Table\n\n\n"
        "def law(t, y, trig, ref, attitude_ref):\n"
        "    return (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), attitude_ref\n\n\n"
        "class Steer(PositionController):\n    Table = Table\n    steers_attitude = True\n"
        "    update = law\n")
    with pytest.raises(ConfigError, match="must be compiled"):
        load(f"{tmp_path / 'steer.py'}:Steer", "position")
    assert PositionController.steers_attitude is False
