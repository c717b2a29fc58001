"""Disturbances: the paper's sinusoid (80), steps and band-limited gusts (fwmav.disturbances)."""
import numpy as np

from fwmav.disturbances import disturbance, gust_table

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
