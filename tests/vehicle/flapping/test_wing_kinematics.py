"""The prescribed stroke and rotation: shape, split cycle and exact derivatives."""
import numpy as np
import pytest

from fwmav.vehicle.flapping import reference
from fwmav.vehicle.flapping.kinematics import wing_angles

F = 34.0
T = 1 / F
rng = np.random.default_rng(10)
PARAMS = [(rng.uniform(0.5, 2.8), rng.uniform(-0.3, 0.3), rng.uniform(0.3, 0.7),
           rng.uniform(0.2, 0.8), rng.uniform(0.3, 8.0), rng.uniform(-0.5, 0.5))
          for _ in range(8)]


def angles(tau, p):
    return np.array(wing_angles(tau, F, *p))


@pytest.mark.parametrize("p", PARAMS)
def test_rates_and_accelerations_are_the_derivatives_of_the_angles(p):
    fraction = p[2]
    h = 1e-7 * T
    for tau in rng.uniform(0.02, 0.98, 20) * T:
        if min(abs(tau - fraction * T), tau, T - tau) < 1e-4 * T:
            continue                              # φ̈ jumps at the reversals of a split cycle
        a, up, down = angles(tau, p), angles(tau + h, p), angles(tau - h, p)
        for value, rate in ((0, 1), (1, 2), (3, 4), (4, 5)):
            derivative = (up[value] - down[value]) / (2 * h)
            assert derivative == pytest.approx(a[rate], rel=1e-5, abs=1e-6 * abs(a[rate]) + 1e-3)


@pytest.mark.parametrize("p", PARAMS)
def test_the_stroke_goes_front_to_back_in_the_fraction_sigma_of_the_wingbeat(p):
    amplitude, bias, fraction = p[:3]
    front, back = angles(0.0, p), angles(fraction * T, p)
    assert front[0] == pytest.approx(bias + amplitude / 2) and front[1] == pytest.approx(0, abs=1e-9)
    assert back[0] == pytest.approx(bias - amplitude / 2) and back[1] == pytest.approx(0, abs=1e-9)
    inside = np.array([angles(tau, p)[1] for tau in np.linspace(0.01, 0.99, 30) * fraction * T])
    assert (inside < 0).all()                     # front to back, then back to front
    assert angles(T + 0.3 * T, p) == pytest.approx(angles(0.3 * T, p))   # periodic


def test_the_symmetric_wingbeat_is_a_cosine_and_the_rotation_that_of_berman_and_wang():
    amplitude, bias, psi_m, c = 2.0, 0.1, 0.7, 3.0
    for tau in np.linspace(0, T, 17, endpoint=False):
        phi, _, _, psi, _, _ = wing_angles(tau, F, amplitude, bias, 0.5, psi_m, c, 0.0)
        assert phi == pytest.approx(bias + amplitude / 2 * np.cos(2 * np.pi * F * tau))
        assert psi == pytest.approx(psi_m * np.tanh(c * np.sin(2 * np.pi * F * tau)) / np.tanh(c))


def test_the_angle_of_attack_is_90_degrees_at_reversal_and_90_minus_psi_m_mid_stroke():
    psi_m = 0.6
    at = [wing_angles(tau, F, 2.0, 0.0, 0.5, psi_m, 2.0, 0.0)[3] for tau in (0.0, T / 4, T / 2)]
    alpha = np.pi / 2 - np.abs(at)
    assert alpha == pytest.approx([np.pi / 2, np.pi / 2 - psi_m, np.pi / 2])


@pytest.mark.parametrize("p", PARAMS)
def test_the_reference_kinematics_equal_the_compiled_ones(p):
    tau = rng.uniform(0, 2 * T, 50)
    ref = np.array(reference.angles(tau, F, *p)).T
    np.testing.assert_allclose(ref, [angles(x, p) for x in tau], rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("p", PARAMS)
def test_the_rotation_rate_is_continuous_at_the_reversals_of_a_split_cycle(p):
    h = 1e-9 * T
    for at in (p[2] * T, T):
        before, after = angles(at - h, p), angles(at + h, p)
        assert after[4] == pytest.approx(before[4], rel=1e-6, abs=1e-3)
        assert after[5] == pytest.approx(before[5], rel=1e-4, abs=1.0)
        assert after[3] == pytest.approx(before[3], abs=1e-6)
