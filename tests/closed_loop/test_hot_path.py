"""The allocation-free right-hand sides compute what the plain functions compute."""
import numpy as np
import pytest

from fwmav.closed_loop.control import SIGNALS
from fwmav.closed_loop.dynamics import work_size
from fwmav.closed_loop.layout import DQ, DQT, P_GRAVITY, P_HOLD, P_INERTIA, P_MASS, Q
from fwmav.scenarios.model import PAPER_SCENARIOS, REALISTIC_SCENARIOS, load_scenario
from fwmav.simulation import build_run
from fwmav.vehicle.attitude import attitude_acceleration
from fwmav.vehicle.model import load_vehicle
from fwmav.vehicle.position import position_acceleration


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle("hummingbird-robot")


@pytest.mark.parametrize("name", PAPER_SCENARIOS)
def test_compiled_rhs_equals_evaluate(name, vehicle):
    run = build_run(load_scenario(name), vehicle)
    rng = np.random.default_rng(2)
    for _ in range(3):
        x = run.x0 + rng.normal(scale=0.05, size=run.x0.size)
        dx = np.zeros_like(x)
        run.evaluate(0.4, x, dx)
        np.testing.assert_array_equal(run.loop.rhs()(0.4, x, run.p), dx)


@pytest.mark.parametrize("name", REALISTIC_SCENARIOS)
def test_held_rhs_is_the_plant_under_the_held_command(name, vehicle):
    run = build_run(load_scenario(name), vehicle)
    x = run.x0 + 0.01
    p = run.p.copy()
    u_cmd, _ = run.loop.control_values(0.0, x, x, p, np.zeros(x.size))
    p[P_HOLD:P_HOLD + 6] = u_cmd
    dx = np.zeros_like(x)
    u, d = run.loop.vehicle_values(0.25, x, u_cmd, p, dx)
    held = np.full(x.size, np.nan)           # written whole, whatever was there
    run.loop.held_rhs()(0.25, x, p, held, np.full(SIGNALS + work_size(p), np.nan))
    np.testing.assert_array_equal(held, dx)
    # the plant's accelerations are eqs. (5) and (63) with the applied inputs
    inertia = p[P_INERTIA:P_INERTIA + 9].reshape(3, 3)
    q = x[Q:Q + 3]
    np.testing.assert_array_equal(dx[DQ:DQ + 3],
                                  attitude_acceleration(inertia, q, x[DQ:DQ + 3], u[:3], d[:3]))
    np.testing.assert_array_equal(dx[DQT:DQT + 3],
                                  position_acceleration(p[P_MASS], p[P_GRAVITY], q, u[3:], d[3:]))
