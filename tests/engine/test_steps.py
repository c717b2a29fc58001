"""The step control shared by the drivers (fwmav.engine.steps)."""

import numpy as np

from fwmav.engine.steps import STRETCH, step_towards


def test_a_step_within_the_stretch_of_its_target_lands_on_it():
    for split in (False, True):
        assert step_towards(0.01, 0.01 * STRETCH, split) == (0.01 * STRETCH, True)
        assert step_towards(0.02, 0.01, split) == (0.01, True)


def test_a_step_short_of_its_target_is_kept_or_split_into_equal_steps():
    assert step_towards(0.003, 0.01, False) == (0.003, False)
    h, landing = step_towards(0.003, 0.01, True)
    assert not landing and h == 0.01 / 4      # ceil(0.01 / (1.05 * 0.003)) = 4 steps
    h, landing = step_towards(0.0049, 0.01, True)
    assert not landing and h == 0.005 and h <= STRETCH * 0.0049
    assert np.isclose(4 * step_towards(0.0026, 0.01, True)[0], 0.01)
