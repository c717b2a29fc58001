"""The tethered experiment: convergence of the wingbeat mean, hover, and the signs and axes of
the four kinematic commands."""
import numpy as np
import pytest

from fwmav.vehicle.flapping.layout import cycle_from_commands, pack_geometry
from fwmav.vehicle.flapping.tethered import mean_wrench, panels_for, tethered

from flapping_cases import TABLE, VEHICLE, cycle_average

F = TABLE.wingbeat_frequency
HOVER = np.radians(124.0)


@pytest.mark.parametrize("sharpness", [0.5, 3.0, 12.0, 50.0])
@pytest.mark.parametrize("commands", [{}, {"differential": 0.15, "bias": 0.1, "split_cycle": 0.12,
                                           "phase": 0.3}], ids=["symmetric", "all-commands"])
def test_halving_the_quadrature_step_changes_the_mean_by_less_than_1e_6(commands, sharpness):
    geometry = pack_geometry(VEHICLE)
    cycle = cycle_from_commands(0.0, F, HOVER, 0.78, sharpness, **commands)
    panels = panels_for(cycle)
    coarse, fine = mean_wrench(cycle, geometry, panels), mean_wrench(cycle, geometry, 2 * panels)
    force = np.abs(fine[:3]).max()
    torque = max(np.abs(fine[3:]).max(), force * TABLE.wing.length)   # torques may all be ~0
    assert np.abs(fine[:3] - coarse[:3]).max() < 1e-6 * force
    assert np.abs(fine[3:] - coarse[3:]).max() < 1e-6 * torque


def test_the_tethered_mean_agrees_with_a_plain_midpoint_rule():
    geometry = pack_geometry(VEHICLE)
    cycle = cycle_from_commands(0.0, F, HOVER, 0.78, 3.0, bias=0.1, differential=0.1)
    np.testing.assert_allclose(mean_wrench(cycle, geometry), cycle_average(cycle, geometry, points=8000),
                               rtol=0, atol=1e-7 * 0.13)


def test_the_default_vehicle_hovers_near_124_degrees_peak_to_peak():
    # The independent estimate: mean lift per wing 0.01305 Φ² N (α = 45° all stroke, C_N of
    # Flappy), weight 0.1221 N: Φ = 2.17 rad = 124°. The rotation of sharpness 3 makes α
    # larger at reversal: a few degrees more. ±8° covers the choice of C (0.5 to 50: 128° to 124°).
    from fwmav.vehicle.flapping.allocation import identify
    hover = np.degrees(identify(VEHICLE).hover_amplitude)
    assert 116 < hover < 132, hover


def test_symmetric_kinematics_give_no_mean_side_force_roll_or_yaw():
    result = tethered(VEHICLE, HOVER, 0.78, 3.0, bias=0.1, cycles=2)
    mean = result.means[-1]
    scale = abs(mean[2])
    assert abs(mean[1]) < 1e-12 * scale
    assert abs(mean[3]) < 1e-12 * scale * TABLE.wing.length
    assert abs(mean[5]) < 1e-12 * scale * TABLE.wing.length
    np.testing.assert_allclose(result.means[0], result.means[1], rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("command, axis", [("differential", 0), ("bias", 1), ("split_cycle", 2)],
                         ids=["differential-rolls", "bias-pitches", "split-cycle-yaws"])
def test_each_command_gives_a_torque_of_the_documented_sign_mainly_about_its_own_axis(command, axis):
    # differential (left − right) > 0: roll right, +Mx; bias > 0 (stroke forward): pitch up,
    # +My; split cycle > 0 (right wing slower front to back): yaw right, +Mz.
    geometry = pack_geometry(VEHICLE)
    # about the hover's own moments (the thrust's lever: the centre of mass 0.13 mm forward)
    level = mean_wrench(cycle_from_commands(0.0, F, HOVER, 0.78, 3.0), geometry)[3:]
    for size in (0.1, -0.1):
        cycle = cycle_from_commands(0.0, F, HOVER, 0.78, 3.0, **{command: size})
        torque = mean_wrench(cycle, geometry)[3:] - level
        others = np.delete(torque, axis)
        assert torque[axis] * size > 0, (command, size, torque)
        assert np.abs(others).max() < 0.05 * abs(torque[axis]), (command, torque)


def test_the_last_wingbeat_is_sampled_over_one_period():
    result = tethered(VEHICLE, HOVER, 0.78, 3.0, cycles=3, samples=50)
    assert result.means.shape == (3, 6) and result.wrench.shape == (50, 6)
    assert result.t[0] == pytest.approx(2 / F) and result.t[-1] == pytest.approx(3 / F - 1 / (50 * F))
    np.testing.assert_allclose(result.wrench.mean(0)[2], result.means[-1][2], rtol=1e-3)


def test_the_air_takes_power_from_the_stroke_as_the_cube_of_its_amplitude():
    from fwmav.vehicle.flapping.allocation import identify
    from fwmav.vehicle.flapping.tethered import aerodynamic_power
    a = identify(VEHICLE)

    def power(amplitude):
        return aerodynamic_power(VEHICLE, cycle_from_commands(
            0.0, F, amplitude, a.pitch_amplitude, a.sharpness, phase=a.phase), samples=2000)

    stroke, rotation = power(a.hover_amplitude)
    assert stroke > 0 and rotation > 0
    # on a still body the angle of attack follows ψ alone: the stroke's drag torque goes as
    # φ̇², its power as φ̇³ ∝ Φ³. On the rotation the normal force's chordwise moment, even
    # about mid-stroke against an odd ψ̇, does no net work: what is left is the rotational
    # damping's, which the amplitude does not change
    wider, wider_rotation = power(1.1 * a.hover_amplitude)
    assert wider / stroke == pytest.approx(1.1 ** 3, rel=1e-9)
    assert wider_rotation == pytest.approx(rotation, rel=1e-9)
