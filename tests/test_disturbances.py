"""Disturbances: the paper's sinusoid (80), steps and band-limited gusts (fwmav.disturbances)."""
import numpy as np

import pytest

from fwmav.disturbances import (disturbance, gust_table, smooth_omega_max,
                                taylor_coefficients_into, taylor_disturbance_into, taylor_order,
                                taylor_span,
                                vector_sin_into)

PAPER = np.zeros((4, 6))
PAPER[0], PAPER[1] = 10.0, 1.0          # D_i = 10 sin(t), eq. (80)
NO_STEP = np.full(6, np.inf)
NO_GUST = np.zeros((0, 3, 6))


def test_paper_disturbance_is_ten_sin_t_on_every_axis():
    for t in (0.0, 0.3, 2.0, 17.5):
        np.testing.assert_allclose(disturbance(t, PAPER, NO_STEP, np.zeros(6), NO_GUST),
                                   10.0 * np.sin(t), rtol=1e-15)


def test_step_adds_its_size_from_its_time_on():
    times = np.array([1.0, 2.0, np.inf, 0.0, 5.0, 5.0])
    sizes = np.array([1.0, -2.0, 3.0, 4.0, 5.0, 6.0])
    zero = np.zeros((4, 6))
    np.testing.assert_array_equal(disturbance(0.5, zero, times, sizes, NO_GUST),
                                  [0, 0, 0, 4, 0, 0])
    np.testing.assert_array_equal(disturbance(5.0, zero, times, sizes, NO_GUST),
                                  [1, -2, 0, 4, 5, 6])


def test_gust_table_is_reproducible_from_its_seed_and_stays_in_band():
    a = gust_table(np.ones(6), (0.5, 4.0), 32, seed=7)
    b = gust_table(np.ones(6), (0.5, 4.0), 32, seed=7)
    c = gust_table(np.ones(6), (0.5, 4.0), 32, seed=8)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    freq_hz = a[:, 1, :] / (2 * np.pi)
    assert freq_hz.min() >= 0.5 and freq_hz.max() <= 4.0


def test_gust_has_the_requested_standard_deviation():
    std = np.array([0.0, 1.0, 2.0, 0.5, 3.0, 1e-3])
    gusts = gust_table(std, (0.5, 5.0), 64, seed=1)
    t = np.linspace(0.0, 2000.0, 200_001)
    zero = np.zeros((4, 6))
    d = np.array([disturbance(ti, zero, NO_STEP, np.zeros(6), gusts) for ti in t])
    np.testing.assert_allclose(d.std(axis=0), std, rtol=0.05)
    assert np.all(np.abs(d.mean(axis=0)) <= 0.05 * std + 1e-12)


def test_vector_sine_agrees_with_numpy_to_the_last_bits():
    rng = np.random.default_rng(3)
    for lo, hi in [(-1.0, 1.0), (-300.0, 300.0), (0.0, 1e4), (-8e5, 8e5)]:
        x = rng.uniform(lo, hi, 200_000)
        got = vector_sin_into(x, np.empty_like(x))
        expected = np.sin(x)
        assert np.all(np.abs(got - expected) <= 2 * np.spacing(np.abs(expected)))
        assert np.abs(got - expected).max() <= 2.3e-16
    special = np.array([0.0, -0.0, 1e-300, -1e-300, np.pi / 2, np.pi, 1.5 * np.pi, 710.0])
    np.testing.assert_allclose(vector_sin_into(special, np.empty(8)), np.sin(special),
                               rtol=3e-16, atol=3e-16)


def test_vector_sine_falls_back_to_numpy_outside_its_range():
    for bad in (np.inf, np.nan, 1e6, -1e300):
        x = np.array([0.3, bad, 2.0])
        with np.errstate(invalid="ignore"):
            expected = np.sin(x)
        np.testing.assert_array_equal(vector_sin_into(x, np.empty(3)), expected)


def test_gust_is_its_sum_of_sinusoids():
    gusts = gust_table(np.array([0.0, 1.0, 2.0, 0.5, 3.0, 1e-3]), (0.1, 2.0), 16, seed=2)
    zero = np.zeros((4, 6))
    for t in (0.0, 0.37, 19.99):
        expected = (gusts[:, 0] * np.sin(gusts[:, 1] * t + gusts[:, 2])).sum(axis=0)
        got = disturbance(t, zero, NO_STEP, np.zeros(6), gusts)
        # the sines agree with np.sin to 1 ulp; summation order differs from NumPy's
        scale = gusts[:, 0].sum(axis=0).max()
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-15 * scale)


@pytest.mark.parametrize("omega, interval, expected", [(0.0, 1e-3, 0), (1.0, 0.0, 0),
                                                        (1.0, 2.0 ** -54, 0), (12.6, 1e-3, 6),
                                                        (100.0, 1e-3, 9), (1e3, 1e-3, -1)])
def test_taylor_order_is_the_first_whose_remainder_is_below_rounding(omega, interval, expected):
    order = taylor_order(omega, interval, 11)
    assert order == expected
    if order > 0:   # the remainder bound (ωh)^(N+1)/(N+1)! crosses 2^-53 between N-1 and N
        x = omega * interval
        assert x ** (order + 1) / np.prod(np.arange(1.0, order + 2)) <= 2.0 ** -53
        assert x ** order / np.prod(np.arange(1.0, order + 1)) > 2.0 ** -53


def test_taylor_span_is_the_longest_run_of_samples_one_polynomial_covers():
    samples, order = taylor_span(12.6, 1e-3, 11)      # 2 Hz gusts at 1 kHz
    assert 1 < samples < 64 and order == 11
    assert taylor_order(12.6, samples * 1e-3, 11) == order
    assert taylor_order(12.6, (samples + 1) * 1e-3, 11) == -1
    assert taylor_span(0.0, 1e-3, 11) == (64, 0)
    assert taylor_span(1e4, 1e-3, 11) == (1, -1)


def test_smooth_omega_max_ignores_terms_of_zero_amplitude():
    table = np.zeros((4, 6))
    table[0, 1], table[1, 1], table[1, 2] = 1.0, 3.0, 50.0     # axis 2 has A = 0
    gusts = gust_table([1, 0, 0, 0, 0, 0], (0.1, 2.0), 8, seed=1)
    gusts[:, 1, 1:] = 1e3                                       # zero-amplitude axes
    assert smooth_omega_max(table, gusts) == max(3.0, gusts[:, 1, 0].max())
    assert smooth_omega_max(np.zeros((4, 6)), np.zeros((0, 3, 6))) == 0.0


def test_taylor_polynomial_equals_the_disturbance_to_rounding_over_a_sample_interval():
    rng = np.random.default_rng(3)
    table = np.zeros((4, 6))
    table[0], table[1] = rng.uniform(0.5, 2.0, 6), rng.uniform(0.5, 6.0, 6)
    table[2], table[3] = rng.uniform(0, 6, 6), rng.uniform(-1, 1, 6)
    step_time, step_size = np.full(6, 10.0005), rng.uniform(-1, 1, 6)
    gusts = gust_table(rng.uniform(0.1, 1.0, 6), (0.1, 2.0), 16, seed=4)
    v = np.concatenate((table.ravel(), step_time, step_size, gusts.ravel()))
    interval = 1e-3
    order = taylor_order(smooth_omega_max(table, gusts), interval, 11)
    assert order > 0
    scale = np.abs(table[0]) + np.abs(table[3]) + np.abs(gusts[:, 0]).sum(axis=0)
    coefficients, work = np.empty(6 * (order + 1)), np.empty(30 * gusts.shape[0])
    for t0 in (0.0, 3.7, 10.0, 19.999):
        taylor_coefficients_into(t0, v, 0, 36, gusts.shape[0], order, coefficients, work)
        no_step = np.concatenate((coefficients, np.full(6, np.inf), np.zeros(6)))
        n = coefficients.size
        for tau in np.linspace(0.0, interval, 7):
            got = taylor_disturbance_into(t0 + tau, no_step, 0, t0, order, n, n + 6, np.empty(6))
            exact = disturbance(t0 + tau, table, step_time, np.zeros(6), gusts)
            assert np.all(np.abs(got - exact) <= 4e-15 * scale), (t0, tau)
        # the step is added exactly (it is not smooth)
        with_step = taylor_disturbance_into(t0 + interval, np.concatenate((coefficients, step_time,
                                            step_size)), 0, t0, order,
                                            coefficients.size, coefficients.size + 6, np.empty(6))
        expected = disturbance(t0 + interval, table, step_time, step_size, gusts)
        assert np.all(np.abs(with_step - expected) <= 4e-15 * (scale + np.abs(step_size)))
