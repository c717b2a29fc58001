"""The Jacobian of fwmav.control: central differences with a step chosen per entry."""
import numpy as np

from fwmav.control import jacobian


def loop_like(z):
    """Rows with the difficulties of the composed loops, and their exact Jacobian at 0."""
    x, y = z[:, 0], z[:, 1]
    rows = np.stack([
        np.exp(-(1e9 * x) ** 2) * (x + 2.0 * y),    # a Gaussian basis far narrower than 1
        (9.81 + 3.0 * y) - 9.81 * np.cos(x),        # rounding against a large constant
        1e18 * (x - 0.5 * y),                       # a stiff row (1/ε²)
        np.sin(x) * np.cos(3.0 * y),                # smooth, nonlinear
        np.tanh(1e4 * x),                           # saturates at large steps
        np.zeros_like(x),                           # nothing
    ], axis=1)
    exact = np.array([[1.0, 2.0], [0.0, 3.0], [1e18, -0.5e18], [1.0, 0.0], [1e4, 0.0],
                      [0.0, 0.0]])
    return rows, exact


def test_each_entry_takes_a_step_that_fits_its_own_scale():
    J, _ = jacobian(lambda z: loop_like(z)[0], np.zeros(2))
    exact = loop_like(np.zeros((1, 2)))[1]
    np.testing.assert_allclose(J, exact, rtol=1e-9, atol=1e-9)


def test_error_estimate_bounds_the_error_of_every_entry():
    z0 = np.array([0.0, 0.3])
    J, error = jacobian(lambda z: loop_like(z)[0][:, 1:], z0)   # the smooth rows
    exact = loop_like(z0[None, :])[1][1:]
    exact[2] = [np.cos(3 * 0.3), -3.0 * np.sin(0.0) * np.sin(3 * 0.3)]
    assert np.all(np.abs(J - exact) <= error + 1e-15 * np.abs(exact))
    assert np.all(error <= 1e-6 * np.maximum(np.abs(exact), 1.0))
