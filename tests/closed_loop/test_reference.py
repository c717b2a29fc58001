"""The compiled right-hand side agrees with an independent NumPy implementation."""
import sys
from pathlib import Path

import numpy as np
import pytest

from fwmav.closed_loop import dynamics
from fwmav.scenarios.model import PAPER_SCENARIOS, load_scenario
from fwmav.vehicle.model import load_vehicle

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
from reference_numpy import Reference  # noqa: E402


@pytest.mark.parametrize("vehicle", ["hummingbird-robot", "unit"])
@pytest.mark.parametrize("name", PAPER_SCENARIOS)
def test_compiled_rhs_matches_numpy_reference_on_random_states(name, vehicle):
    ref = Reference(load_scenario(name), load_vehicle(vehicle))
    rng = np.random.default_rng(5)
    for _ in range(5):
        x = ref.run.x0 + rng.normal(scale=0.05, size=ref.run.x0.size)
        t = rng.uniform(0, 20)
        expected = ref.rhs(t, x)
        got = _rhs(ref.run, t, x)
        scale = np.abs(expected) + 1e-12 * np.abs(expected).max()
        assert np.max(np.abs(got - expected) / scale) < 1e-8


def _rhs(run, t, x):
    dx = np.zeros_like(x)
    run.evaluate(t, x, dx)
    return dx
