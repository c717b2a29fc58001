"""Gaussian RBF basis and the σ-modified adaptive law (26)."""
import numpy as np

from fwmav.controllers.rbf_network import adaptive_law, network_output, rbf_basis


def test_basis_is_gaussian_in_distance_to_centres():
    centres = np.array([np.zeros(12), np.ones(12)])
    z = np.full(12, 0.5)
    s = rbf_basis(z, centres, 2.0)
    np.testing.assert_allclose(s, np.exp(-12 * 0.25 / 4.0) * np.ones(2))
    assert rbf_basis(np.zeros(12), centres, 2.0)[0] == 1.0


def test_adaptive_law_is_eq26_column_by_column():
    rng = np.random.default_rng(3)
    s, e2 = rng.random(5), rng.normal(size=3)
    w = rng.normal(size=(5, 3))
    gamma, sigma = np.array([100.0, 50.0, 10.0]), np.array([0.02, 0.1, 1.0])
    dw = adaptive_law(s, e2, w, gamma, sigma)
    for i in range(3):
        np.testing.assert_allclose(dw[:, i], -gamma[i] * (s * e2[i] + sigma[i] * w[:, i]))
    np.testing.assert_allclose(network_output(w, s), w.T @ s)


def test_sigma_modification_makes_weights_decay_without_error():
    w = np.ones((4, 3))
    dw = adaptive_law(np.ones(4), np.zeros(3), w, np.full(3, 100.0), np.full(3, 0.02))
    np.testing.assert_allclose(dw, -2.0 * w)
