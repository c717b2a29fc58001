"""Disturbances: the paper's sinusoid (80), steps and band-limited gusts (fwmav.disturbances)."""
import numpy as np

from fwmav.disturbances import disturbance, gust_table, vector_sin_into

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
