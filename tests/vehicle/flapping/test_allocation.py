"""Hover and the allocation identified from the model's own tethered means."""
import numpy as np
import pytest

from fwmav.vehicle.flapping.allocation import identify
from fwmav.vehicle.flapping.layout import cycle_from_commands, pack_geometry
from fwmav.vehicle.flapping.tethered import mean_wrench

from flapping_cases import TABLE, VEHICLE

ALLOCATION = identify(VEHICLE)


def test_at_the_hover_amplitude_the_mean_thrust_is_the_weight_through_the_hinges_line():
    wrench = ALLOCATION.hover_wrench
    assert -wrench[2] == pytest.approx(VEHICLE.mass * VEHICLE.gravity, rel=1e-10)
    assert np.abs(wrench[[0, 1, 5]]).max() < 1e-12
    # the mean lift acts below the hinges (x = y = 0 of the body origin), and the centre of
    # mass lies 0.13 mm forward of them (Flappy's torso): a nose-down moment of T x_com
    com = np.asarray(TABLE.centre_of_mass)
    expected = np.cross(-com, [0.0, 0.0, wrench[2]])
    np.testing.assert_allclose(wrench[3:5], expected[:2], rtol=0, atol=1e-3 * abs(expected[1]))


def test_the_allocation_is_diagonal_but_for_the_thrust_s_lever_with_positive_entries():
    b = ALLOCATION.sensitivity
    assert (np.diag(b) > 0).all()
    off = b - np.diag(np.diag(b))
    # the thrust pitches by its lever, the centre of mass 0.13 mm forward of the hinges
    x_com = TABLE.centre_of_mass[0]
    assert off[2, 0] == pytest.approx(-x_com * b[0, 0], rel=1e-2)
    off[2, 0] = 0.0
    assert (np.abs(off) < 1e-6 * np.abs(np.diag(b))).all()      # off[i, j] against b[j, j]


def test_the_allocation_predicts_the_mean_wrench_of_a_small_command():
    du = np.array([0.02, 0.02, 0.02, 0.01])
    cycle = cycle_from_commands(0.0, TABLE.wingbeat_frequency, ALLOCATION.hover_amplitude + du[0],
                                ALLOCATION.pitch_amplitude, ALLOCATION.sharpness,
                                differential=du[1], bias=du[2], split_cycle=du[3])
    w = mean_wrench(cycle, pack_geometry(VEHICLE))
    y = np.array([-w[2], w[3], w[4], w[5]])
    y0 = np.array([-ALLOCATION.hover_wrench[2], *ALLOCATION.hover_wrench[3:6]])
    predicted = y0 + ALLOCATION.sensitivity @ du
    np.testing.assert_allclose(y, predicted, rtol=0.05)


def test_the_thrust_grows_as_the_square_of_the_amplitude():
    # T ∝ Φ² for a sinusoidal stroke (F_N ∝ φ̇²): dT/dΦ = 2 T / Φ at hover
    expected = 2 * VEHICLE.mass * VEHICLE.gravity / ALLOCATION.hover_amplitude
    assert ALLOCATION.sensitivity[0, 0] == pytest.approx(expected, rel=1e-6)


def test_the_table_names_every_input_and_output():
    text = ALLOCATION.table()
    for word in ("amplitude", "differential", "bias", "split_cycle", "thrust", "roll", "pitch",
                 "yaw"):
        assert word in text


def test_every_entry_of_the_allocation_is_the_reference_wingbeat_at_the_commanded_kinematics():
    # an independent check: the NumPy reference's blade elements (fwmav.vehicle.flapping.
    # reference, quadrature over the span of a known chord) averaged over the wingbeat of each
    # commanded kinematics, differentiated centrally, against the allocation identified from
    # the compiled tethered means of the same wing
    from dataclasses import replace

    from fwmav.vehicle.flapping.reference import reference_wrench
    from flapping_cases import chord, polynomial_wing

    table = polynomial_wing()
    alloc = identify(replace(VEHICLE, flapping=table))
    f, n = table.wingbeat_frequency, 2000
    zero = np.zeros(3)

    def selected_mean(du):
        cycle = cycle_from_commands(0.0, f, alloc.hover_amplitude + du[0], alloc.pitch_amplitude,
                                    alloc.sharpness, differential=du[1], bias=du[2],
                                    split_cycle=du[3], phase=alloc.phase)
        w = reference_wrench((np.arange(n) + 0.5) / (n * f), cycle, zero, zero, table, chord,
                             stations=16).mean(axis=0)
        return np.array([-w[2], w[3], w[4], w[5]])

    assert selected_mean(np.zeros(4))[0] == pytest.approx(VEHICLE.mass * VEHICLE.gravity,
                                                          rel=1e-6)
    h = 1e-3
    numeric = np.column_stack([(selected_mean(h * e) - selected_mean(-h * e)) / (2 * h)
                               for e in np.eye(4)])
    b = alloc.sensitivity
    scale = np.abs(np.diag(b))                          # each column against its own entry
    # measured: every entry within 1.6e-7 of the largest, the diagonal within 1.2e-6
    np.testing.assert_allclose(numeric, b, rtol=0, atol=1e-6 * scale.max())
    np.testing.assert_allclose(np.diag(numeric), np.diag(b), rtol=1e-5)
    assert numeric[2, 0] == pytest.approx(b[2, 0], rel=1e-6)        # the thrust's lever
