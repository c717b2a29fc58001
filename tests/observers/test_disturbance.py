"""The nonlinear disturbance observer (10)–(13), (67)–(69) converges to a known disturbance."""
import numpy as np
from scipy.integrate import solve_ivp

from fwmav.observers.disturbance import disturbance_estimate, disturbance_observer_rate

M = np.array([[2.0, 0.3, 0.0], [0.3, 1.0, 0.1], [0.0, 0.1, 0.5]])
M_INV = np.linalg.inv(M)
GAIN = 20.0 * np.eye(3)
D_CONST = np.array([1.5, -0.7, 0.25])


def tau(t):
    """A known, non-trivial generalised force."""
    return np.array([np.sin(t), 0.5 * np.cos(2 * t), 0.1])


def run(disturbance, t_end=3.0):
    # Plant M ẋ2 = τ + D (so e2 = x2, a = 0), observer state z, D̂(0) = 0.
    def f(t, y):
        x2, z = y[:3], y[3:]
        d_hat = disturbance_estimate(z, GAIN, x2)
        return np.concatenate([M_INV @ (tau(t) + disturbance(t)),
                               disturbance_observer_rate(GAIN, M_INV, tau(t), d_hat, np.zeros(3))])
    y0 = np.zeros(6)
    sol = solve_ivp(f, (0, t_end), y0, method="LSODA", rtol=1e-10, atol=1e-12, dense_output=True)
    return sol


def test_estimate_error_follows_eq15_and_vanishes_for_constant_disturbance():
    sol = run(lambda t: D_CONST)
    for t in (0.5, 1.0, 3.0):
        y = sol.sol(t)
        d_hat = disturbance_estimate(y[3:], GAIN, y[:3])
        # Eq. (15) with Ḋ = 0: D̃' = −K M⁻¹ D̃, D̃(0) = −D  ⇒  D̃(t) = −expm(−K M⁻¹ t) D.
        from scipy.linalg import expm
        np.testing.assert_allclose(d_hat - D_CONST, -expm(-GAIN @ M_INV * t) @ D_CONST, atol=1e-8)
    assert np.abs(d_hat - D_CONST).max() < 1e-6


def test_slowly_varying_disturbance_is_tracked_with_lag_of_order_ddot_over_gain():
    omega = 1.0
    sol = run(lambda t: 10 * np.sin(omega * t) * np.ones(3), t_end=4.0)
    t = np.linspace(2.0, 4.0, 50)
    y = sol.sol(t)
    err = np.array([disturbance_estimate(y[3:, i], GAIN, y[:3, i]) - 10 * np.sin(omega * ti)
                    for i, ti in enumerate(t)])
    # Steady state of (15): D̃ ≈ −M K⁻¹ Ḋ, |Ḋ| ≤ 10.
    bound = 10 * omega * np.linalg.norm(M @ np.linalg.inv(GAIN), 2) * np.sqrt(3)
    assert np.abs(err).max() < 1.2 * bound
    assert np.abs(err).max() > 0.2 * bound   # and it is not trivially zero
