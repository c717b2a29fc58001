"""The blade-element aerodynamics: lift on a still body, the compiled form against the NumPy
quadrature, and the damping of body motion by the flapping wings."""
import numpy as np
import pytest

from fwmav.vehicle.flapping import reference
from fwmav.vehicle.flapping.aerodynamics import normal_coefficient
from fwmav.vehicle.flapping.layout import G_INERTIAL, cycle_from_commands, pack_geometry
from fwmav.vehicle.flapping.tethered import mean_wrench
from fwmav.vehicle.flapping.wrench import body_wrench

from flapping_cases import TABLE, VEHICLE, chord, cycle_average, polynomial_wing

F = TABLE.wingbeat_frequency
rng = np.random.default_rng(2019)


def test_flappys_normal_coefficient_is_its_lift_and_drag_projected_on_the_normal():
    for a in np.linspace(0, np.pi, 13):
        lift, drag = 1.8 * np.sin(2 * a), 1.95 - 1.5 * np.cos(2 * a)
        assert normal_coefficient(np.sin(a), np.cos(a), 0) == pytest.approx(
            lift * np.cos(a) + drag * np.sin(a), abs=1e-14)


@pytest.mark.parametrize("sharpness", [0.5, 3.0, 20.0])
def test_mean_lift_on_a_still_body_is_the_blade_element_integral_of_cn_cos_alpha(sharpness):
    # Lift is the upward (−z) component of the normal force C_N q n, and n is tilted by ψ from
    # the horizontal: L = ½ρ c̄ R³ r̂22 C_N(α) cos α φ̇² with α = π/2 − |ψ| (α the geometric angle).
    amplitude, psi_m = 2.1, 0.7
    geometry = pack_geometry(TABLE.model_copy(update={"wing_inertia": False}))
    cycle = cycle_from_commands(0.0, F, amplitude, psi_m, sharpness)
    tau = (np.arange(40000) + 0.5) / (40000 * F)
    _, dphi, _, psi, _, _ = reference.angles(tau, F, amplitude, 0.0, 0.5, psi_m, sharpness, 0.0)
    alpha = np.pi / 2 - np.abs(psi)
    cn = np.array([normal_coefficient(np.sin(a), np.cos(a), 0) for a in alpha])
    w = TABLE.wing
    per_wing = 0.5 * TABLE.air_density * w.mean_chord * w.length ** 3 * w.radius_moments[2] \
        * np.mean(cn * np.cos(alpha) * dphi ** 2)
    mean = cycle_average(cycle, geometry, points=4000)
    assert -mean[2] == pytest.approx(2 * per_wing, rel=1e-6)


def random_case():
    cycle = cycle_from_commands(rng.uniform(0, 1), F, rng.uniform(1.0, 2.6), rng.uniform(0.3, 0.8),
                                rng.uniform(0.5, 6.0), differential=rng.uniform(-0.2, 0.2),
                                bias=rng.uniform(-0.2, 0.2), split_cycle=rng.uniform(-0.15, 0.15),
                                phase=rng.uniform(-0.4, 0.4))
    t = cycle[0] + rng.uniform(0, 1 / F)
    return t, cycle, rng.normal(size=3) * 1.5, rng.normal(size=3) * 5


@pytest.mark.parametrize("options", [{}, {"coefficients": "dickinson-1999"},
                                     {"rotational_circulation": True}, {"added_mass": True},
                                     {"wing_inertia": False, "centre_of_mass": [1e-3, 2e-3, 1e-3]}],
                         ids=["default", "dickinson", "rotational", "added-mass", "no-inertia"])
def test_compiled_wrench_equals_the_numpy_span_quadrature_on_random_states(options):
    table = polynomial_wing(**options)
    geometry = pack_geometry(table)
    for _ in range(25):
        t, cycle, nu, omega = random_case()
        compiled = body_wrench(t, cycle, nu, omega, geometry, np.zeros(6))
        ref = reference.reference_wrench([t], cycle, nu, omega, table, chord)[0]
        np.testing.assert_allclose(compiled[:3], ref[:3], rtol=0, atol=1e-10 * np.abs(ref[:3]).max())
        np.testing.assert_allclose(compiled[3:], ref[3:], rtol=0, atol=1e-10 * np.abs(ref[3:]).max())


def test_the_reference_is_vectorised_over_times():
    table = polynomial_wing()
    t, cycle, nu, omega = random_case()
    times = t + np.linspace(0, 1 / F, 7)
    many = reference.reference_wrench(times, cycle, nu, omega, table, chord)
    one = [reference.reference_wrench([x], cycle, nu, omega, table, chord)[0] for x in times]
    np.testing.assert_allclose(many, one, rtol=1e-13, atol=1e-15)


HOVER = cycle_from_commands(0.0, F, 2.17, 0.785, 3.0)


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_a_body_rotation_meets_an_opposing_mean_torque_from_the_flapping_wings(axis):
    geometry = pack_geometry(VEHICLE)
    still = cycle_average(HOVER, geometry, points=2000)
    for rate in (2.0, -2.0):
        omega = np.zeros(3)
        omega[axis] = rate
        torque = cycle_average(HOVER, geometry, omega=omega, points=2000)[3 + axis] - still[3 + axis]
        assert torque * rate < 0, (axis, rate, torque)


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_a_body_velocity_meets_an_opposing_mean_force(axis):
    geometry = pack_geometry(VEHICLE)
    still = cycle_average(HOVER, geometry, points=2000)
    nu = np.zeros(3)
    nu[axis] = 0.5
    force = cycle_average(HOVER, geometry, nu=nu, points=2000)[axis] - still[axis]
    assert force < 0, (axis, force)


def test_the_rotational_force_adds_lift_to_an_advanced_rotation_and_takes_it_from_a_delayed_one():
    plain = pack_geometry(TABLE.model_copy(update={"rotational_circulation": False}))
    rotational = pack_geometry(TABLE.model_copy(update={"rotational_circulation": True}))
    for phase, sign in ((0.4, 1), (-0.4, -1)):
        cycle = cycle_from_commands(0.0, F, 2.17, 0.785, 3.0, phase=phase)
        extra = -(cycle_average(cycle, rotational, points=2000)[2]
                  - cycle_average(cycle, plain, points=2000)[2])
        assert extra * sign > 0, (phase, extra)


def test_switching_the_wing_inertia_off_changes_the_instant_wrench_not_its_mean():
    on = pack_geometry(VEHICLE)
    off = on.copy()
    off[G_INERTIAL] = 0.0
    cycle = cycle_from_commands(0.0, F, 2.17, 0.785, 3.0, differential=0.1, bias=0.1,
                                split_cycle=0.1)
    delta = mean_wrench(cycle, on) - mean_wrench(cycle, off)        # quadrature split at reversals
    instant = body_wrench(0.2 / F, cycle, np.zeros(3), np.zeros(3), on, np.zeros(6)) \
        - body_wrench(0.2 / F, cycle, np.zeros(3), np.zeros(3), off, np.zeros(6))
    assert np.abs(instant[:3]).max() > 0.1 and np.abs(delta[:3]).max() < 1e-9 * np.abs(instant[:3]).max()
    assert np.abs(delta[3:]).max() < 1e-9 * np.abs(instant[3:]).max()
