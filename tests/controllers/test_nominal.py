"""The nominal model M0, C0 of the NN controllers satisfies Property 1."""
import numpy as np
import pytest

from fwmav.controllers.nominal import nominal_coriolis_matrix, nominal_inertia_matrix
from fwmav.vehicle.model import load_vehicle

I0 = np.diag(np.diag(load_vehicle("hummingbird-robot").inertia))
rng = np.random.default_rng(7)
STATES = [(rng.uniform(-1.2, 1.2, 3), rng.normal(size=3)) for _ in range(10)]


@pytest.mark.parametrize("q, dq", STATES)
def test_mdot_minus_two_c_is_skew_symmetric(q, dq):
    h = 1e-6
    m_dot = (nominal_inertia_matrix(I0, q + h * dq) - nominal_inertia_matrix(I0, q - h * dq)) / (2 * h)
    s = m_dot - 2 * nominal_coriolis_matrix(I0, q, dq)
    np.testing.assert_allclose(s, -s.T, atol=1e-9 * np.abs(I0).max())


@pytest.mark.parametrize("q, dq", STATES)
def test_nominal_model_is_the_lagrangian_of_the_rigid_body(q, dq):
    """M0 q̈ + C0 q̇ = Tᵀ (I0 ẇ + w × I0 w): the body-torque equation premultiplied by Tᵀ."""
    from fwmav.vehicle.kinematics import euler_rate_matrix, euler_rate_matrix_dot
    ddq = rng.normal(size=3)
    t, td = euler_rate_matrix(q), euler_rate_matrix_dot(q, dq)
    w, wd = t @ dq, t @ ddq + td @ dq
    lhs = nominal_inertia_matrix(I0, q) @ ddq + nominal_coriolis_matrix(I0, q, dq) @ dq
    np.testing.assert_allclose(lhs, t.T @ (I0 @ wd + np.cross(w, I0 @ w)), rtol=1e-10, atol=1e-18)


@pytest.mark.parametrize("q, dq", STATES[:3])
def test_nominal_inertia_is_symmetric_positive_definite(q, dq):
    m = nominal_inertia_matrix(I0, q)
    np.testing.assert_allclose(m, m.T, atol=1e-20)
    assert np.linalg.eigvalsh(m).min() > 0
