"""The flapping wings as the plant of a closed loop: allocation, kinematics, wrench.

The controllers command body torques and forces, as on the averaged rigid body of the
paper. This plant (:class:`fwmav.components.Plant`) turns the applied inputs into wing
kinematics and flies them (docs/flapping-model.md, docs/paper-notes.md "Flapping plant"):

1. **Allocation.** The thrust ``T = −u_z`` (body z is down) and the torques
   ``(u_roll, u_pitch, u_yaw)`` become the four kinematic commands (amplitude Φ,
   differential ΔΦ, bias φ0, split cycle s) through the inverse of the hover
   sensitivity ``B`` that :func:`~.allocation.identify` finds from the vehicle's own
   wingbeat-mean wrench when the run is built: ``k = k_h + B⁻¹ (y − y_h)``. The forces
   ``u_x``, ``u_y`` cannot be made and are ignored: a position controller for this plant
   tilts the thrust instead (:mod:`fwmav.controllers.thrust_vector`).
   With ``[plant] commands = "kinematics"`` there is no allocation: the first four applied
   inputs are the kinematic commands themselves, ``u = (Φ, ΔΦ, φ0, s, ·, ·)`` (rad, rad,
   rad, 1; the last two unused), for a controller that commands the wings directly (a
   learning agent's policy, :mod:`fwmav.envs`).
2. **Limits.** The split cycle is held within ``±split_cycle_limit``, the bias within half
   the stroke limit, and each wing's stroke ``|φ0| + Φ_w/2`` within the stroke limit (the
   amplitude gives way first, the attitude commands last).
3. **Wingbeats.** The commands hold for the wingbeat in progress, which starts at the
   front stroke reversal ``t = n/f``. A sampled-data loop at a whole multiple ``N f`` of
   the wingbeat frequency (the scenario's ``[control] sample_rate``) changes them only
   there: the plant holds the command of the sample at each reversal for ``N`` samples
   (:meth:`FlappingWings.hold_samples`), while the controllers run at every sample.
4. **Motion.** ``flapping``: torso and wings as one multibody system (:mod:`.multibody`,
   (M3)), the joints following the kinematics, under the instantaneous blade-element wrench
   of the air on both wings with the body's velocity and rate in the blade velocity
   (:mod:`.free_flight`): the plant moves the body itself (``moves_body``);
   ``flapping-averaged``: the rigid body of (5) and (63) under the air's mean wrench over
   the wingbeat at the body's present velocity and rate (:func:`~.tethered.cycle_mean`),
   the averaged model the paper's kind of design assumes.
"""
from typing import Literal

import numpy as np
from pydantic import Field

from ...components import Param, Plant, compiled
from ...errors import ConfigError
from ...schema import Table
from .free_flight import (OUTPUTS, SCRATCH, add_disturbance, air_on_wings, body_state,
                          inertial_acceleration, next_reversal, record_air, record_centre,
                          total_mass)
from .layout import (C_FREQUENCY, C_LEFT, C_RIGHT, C_START, CYCLE_SIZE, GEOMETRY_SIZE,
                     W_AMPLITUDE, W_BIAS, W_FRACTION, W_PHASE, W_PITCH, W_SHARPNESS)
from .multibody import prescribed_motion
from .tethered import _NODES, _WEIGHTS, cycle_mean
from .wrench import air_wrench, cycle_angles


class FlappingTable(Table):
    """``[plant]`` of the flapping wings (besides ``model``)."""
    split_cycle_limit: float = Field(0.15, gt=0, lt=0.5,
                                     description="largest |split cycle| the allocation "
                                                 "commands (Flappy: 0.15)")
    commands: Literal["wrench", "kinematics"] = Field(
        "wrench", description="what the applied inputs are: wrench, the torques and forces "
                              "the allocation turns into kinematics; kinematics, the "
                              "amplitude, differential, bias and split cycle (Φ, ΔΦ, φ0, s) "
                              "in the first four inputs")


class WingsTable(FlappingTable):
    """``[plant]`` of the beating wings (``model = "flapping"``)."""
    start: Literal["hover", "rest"] = Field(
        "hover", description="hover, the body starts on the periodic motion the hover "
                             "wingbeat shakes it with; rest, at the scenario's initial "
                             "state (the wings' momentum at t = 0 then sets the body "
                             "drifting)")


class AveragedTable(FlappingTable):
    """``[plant]`` of the wingbeat mean (``model = "flapping-averaged"``)."""
    panels: int = Field(8, ge=1, le=256,
                        description="Gauss-Legendre panels (4 nodes) per piece of the "
                                    "wingbeat for its mean")


@compiled
def _row(hover, inverse, j, d0, d1, d2, d3):
    return (hover[j] + inverse[j, 0] * d0 + inverse[j, 1] * d1 + inverse[j, 2] * d2
            + inverse[j, 3] * d3)


@compiled
def allocated(u, hover, inverse):
    """The four commands ``k_h + B⁻¹ (y − y_h)`` for the applied inputs ``u`` (torques,
    forces), ``y = (−u_z, u_roll, u_pitch, u_yaw)``, before any limit."""
    d0, d1, d2, d3 = -u[5] - hover[4], u[0] - hover[5], u[1] - hover[6], u[2] - hover[7]
    k0, k1 = _row(hover, inverse, 0, d0, d1, d2, d3), _row(hover, inverse, 1, d0, d1, d2, d3)
    k2, k3 = _row(hover, inverse, 2, d0, d1, d2, d3), _row(hover, inverse, 3, d0, d1, d2, d3)
    return k0, k1, k2, k3


@compiled
def allocate(u, hover, inverse, limits):
    """Kinematic commands ``(Φ, ΔΦ, φ0, s)`` for the applied inputs ``u`` (:func:`allocated`),
    within the limits ``(stroke limit, split-cycle limit)``."""
    k0, k1, k2, k3 = allocated(u, hover, inverse)
    return within_limits(k0, k1, k2, k3, limits)


@compiled
def within_limits(k0, k1, k2, k3, limits):
    """The kinematic commands ``(Φ, ΔΦ, φ0, s)`` held within the limits ``(stroke limit,
    split-cycle limit)``: the split cycle and the bias clipped, then each wing's stroke
    ``|φ0| + Φ_w/2`` within the stroke limit, the amplitude giving way first."""
    stroke = limits[0]
    split = min(max(k3, -limits[1]), limits[1])
    bias = min(max(k2, -0.5 * stroke), 0.5 * stroke)
    room = 2.0 * (stroke - abs(bias))                   # the widest stroke a wing may have
    differential = min(max(k1, -room), room)
    amplitude = min(max(k0, 0.5 * abs(differential)), room - 0.5 * abs(differential))
    return amplitude, differential, bias, split


@compiled
def _wingbeat(t, u, rotation, hover, inverse, limits, cycle):
    """The wingbeat in progress at ``t`` for the applied inputs ``u``, into ``cycle``: the
    allocation's kinematics, or ``u[0:4]`` themselves if ``limits[2]`` (kinematics)."""
    if limits[2] > 0.0:
        amplitude, differential, bias, split = within_limits(u[0], u[1], u[2], u[3], limits)
    else:
        amplitude, differential, bias, split = allocate(u, hover, inverse, limits)
    f = rotation[3]
    cycle[C_START] = np.floor(t * f) / f
    cycle[C_FREQUENCY] = f
    _wing(cycle, C_LEFT, amplitude + 0.5 * differential, bias, 0.5 - split, rotation)
    _wing(cycle, C_RIGHT, amplitude - 0.5 * differential, bias, 0.5 + split, rotation)


@compiled
def _wing(cycle, base, amplitude, bias, fraction, rotation):
    cycle[base + W_AMPLITUDE] = amplitude
    cycle[base + W_BIAS] = bias
    cycle[base + W_FRACTION] = fraction
    cycle[base + W_PITCH] = rotation[0]
    cycle[base + W_SHARPNESS] = rotation[1]
    cycle[base + W_PHASE] = rotation[2]


@compiled
def flapping_motion(t, x, trig, u, d, geometry, rotation, hover, inverse, limits, gravity,
                    cycle, load, system, bias, outputs, next_break):
    """The body's accelerations (ω̇, q̈_t) with the wings beating the wingbeat that ``u``
    commands: (M3) under the air's wrench, the disturbance ``d`` and gravity; the next
    reversal, where the stroke's acceleration jumps, into ``next_break``."""
    _wingbeat(t, u, rotation, hover, inverse, limits, cycle)
    next_break[0] = next_reversal(t, cycle[C_START], cycle[C_FREQUENCY],
                                  cycle[C_LEFT + W_FRACTION], cycle[C_RIGHT + W_FRACTION])
    nu, omega, r_ib = body_state(x, trig)
    left, right = cycle_angles(t, cycle, C_LEFT), cycle_angles(t, cycle, C_RIGHT)
    air_on_wings(left, right, nu, omega, geometry, load)
    record_air(outputs, left[0], right[0], left[3], right[3], load)
    add_disturbance(load, r_ib, d)
    wings = (left[0], left[1], left[3], left[4], right[0], right[1], right[3], right[4])
    angular, relative, first = prescribed_motion(omega, wings,
                                                 (left[2], left[5], right[2], right[5]), load,
                                                 geometry, system, bias)
    record_centre(outputs, x, r_ib, first, total_mass(geometry))
    return angular, inertial_acceleration(r_ib, relative, gravity)


@compiled
def flapping_wrench(t, x, trig, u, geometry, rotation, hover, inverse, limits, cycle, wrench):
    """The air's instantaneous wrench on the wings beating the wingbeat that ``u`` commands,
    on a body at ``x`` (``(torque, force)``; what :func:`averaged_wrench` averages)."""
    _wingbeat(t, u, rotation, hover, inverse, limits, cycle)
    nu, omega, _ = body_state(x, trig)
    air_wrench(t, cycle, nu, omega, geometry, wrench)
    return (wrench[3], wrench[4], wrench[5]), (wrench[0], wrench[1], wrench[2])


@compiled
def averaged_wrench(t, x, trig, u, geometry, rotation, hover, inverse, limits, cycle, wrench):
    """The air's wingbeat-mean wrench of that wingbeat at the body's present velocity and
    rate."""
    _wingbeat(t, u, rotation, hover, inverse, limits, cycle)
    nu, omega, _ = body_state(x, trig)
    cycle_mean(cycle, geometry, int(rotation[4]), _NODES, _WEIGHTS, wrench, nu, omega)
    return (wrench[3], wrench[4], wrench[5]), (wrench[0], wrench[1], wrench[2])


def wingbeat_samples(name, context, refuse=True):
    """``N`` of the scenario's sample rate ``N f``, a whole multiple of the wingbeat frequency
    ``f`` of the vehicle: the samples over which the plant ``name`` holds a command; a
    ConfigError at another rate if ``refuse`` (its wingbeat changes at stroke reversal only),
    else 1."""
    from .layout import flapping_table
    f = flapping_table(context.vehicle).wingbeat_frequency
    rate = context.scenario.sample_rate
    n = 0 if rate is None else round(rate / f)
    if n >= 1 and abs(rate - n * f) <= 1e-9 * rate:
        return n
    if refuse:
        raise ConfigError(f"the {name} plant changes its wingbeat at stroke reversal only: "
                          f"set [control] sample_rate to a whole multiple of {f:g} Hz (the "
                          f"wingbeat frequency of {context.vehicle.name}); got "
                          f"{'none' if rate is None else f'{rate:g}'}")
    return 1


def allocation_values(vehicle, table, hover, alloc, limit):
    """The ``hover``, ``inverse`` and ``limits`` parameters of an allocation ``alloc``
    (its hover wrench and sensitivity) whose hover command is ``hover``, within the limit
    ``limit`` of its amplitude and the table's split-cycle limit."""
    y_h = np.array([vehicle.mass * vehicle.gravity, *alloc.hover_wrench[3:6]])
    return {"hover": np.concatenate([[hover, 0.0, 0.0, 0.0], y_h]),
            "inverse": np.linalg.inv(alloc.sensitivity),
            "limits": [limit, table.split_cycle_limit,
                       1.0 if table.commands == "kinematics" else 0.0]}


class WingbeatPlant(Plant):
    """A plant whose wings take a command once a wingbeat, at stroke reversal: a sampled-data
    loop at a whole multiple ``N f`` of the wingbeat frequency holds the command of each
    reversal for ``N`` samples (:meth:`hold_samples`); another rate is refused unless
    ``needs_wingbeat_sampling`` is False (then each sample's command is taken)."""
    #: The wingbeat must not change between reversals.
    needs_wingbeat_sampling = True

    @classmethod
    def hold_samples(cls, table, context):
        """``N`` of a sample rate ``N f``: the samples of one wingbeat."""
        return wingbeat_samples(cls.name, context, refuse=cls.needs_wingbeat_sampling)

    @classmethod
    def wings(cls, table, context):
        """The vehicle and its ``[vehicle.flapping]`` table, once the sample rate is one the
        wings can follow."""
        from .layout import flapping_table
        cls.hold_samples(table, context)
        return context.vehicle, flapping_table(context.vehicle)


def prescribed_values(cls, table, context):
    """The parameters shared by the prescribed wings and their average: the geometry, the
    rotation, and the allocation (identified from the vehicle's tethered means; with
    ``commands = "kinematics"`` none is needed, and none is identified)."""
    from .layout import pack_geometry
    vehicle, wings = cls.wings(table, context)
    f = wings.wingbeat_frequency
    geometry = pack_geometry(vehicle)
    # the wingbeat mean's quadrature (the beating wings do not read it)
    panels = getattr(table, "panels", AveragedTable.model_fields["panels"].default)
    if table.commands == "kinematics":
        k = wings.kinematics
        return {"geometry": geometry,
                "rotation": [k.pitch_amplitude, k.rotation_sharpness, k.rotation_phase, f,
                             panels],
                "hover": np.zeros(8), "inverse": np.eye(4),
                "limits": [wings.stroke_limit, table.split_cycle_limit, 1.0]}
    from .allocation import identify
    alloc = identify(vehicle)
    return {"geometry": geometry,
            "rotation": [alloc.pitch_amplitude, alloc.sharpness, alloc.phase, f, panels],
            **allocation_values(vehicle, table, alloc.hover_amplitude, alloc,
                                wings.stroke_limit)}


class FlappingWings(WingbeatPlant):
    """Two flapping wings on the torso, one multibody system: allocation, prescribed
    kinematics, blade-element wrench, (M3)."""
    name = "flapping"
    Table = WingsTable
    moves_body = True
    outputs = OUTPUTS
    parameters = {
        "geometry": Param(GEOMETRY_SIZE, "the wing geometry and mass properties "
                                         "(layout.GEOMETRY)"),
        "rotation": Param(5, "ψm (rad), C, δ (rad), f (Hz), quadrature panels"),
        "hover": Param(8, "hover commands (Φ_h, 0, 0, 0) and outputs y_h = (T, Mx, My, Mz)"),
        "inverse": Param((4, 4), "B⁻¹: kinematic commands per (T, Mx, My, Mz)"),
        "limits": Param(3, "stroke limit (rad), split-cycle limit, 1 if the inputs are the "
                           "kinematic commands (else 0)"),
        "gravity": Param((), "g", "m/s^2"),
    }
    scratch = {"cycle": Param(CYCLE_SIZE, "the wingbeat in progress"), **SCRATCH}
    update = flapping_motion

    @classmethod
    def values(cls, table, context):
        return {**prescribed_values(cls, table, context), "gravity": context.vehicle.gravity}

    @classmethod
    def body_start(cls, table, context, values):
        """The body on the periodic motion the commanded hover wingbeat shakes it with, at
        the wingbeat's start (:func:`~.motor_allocation.body_oscillation` of the wrench on a
        held torso): started at rest, it would carry the wings' momentum at that instant
        as a drift."""
        from .allocation import identify
        from .layout import cycle_from_commands
        from .motor_allocation import body_oscillation
        from .tethered import wrench_series
        if table.start == "rest":
            return None
        vehicle = context.vehicle
        rotation = values["rotation"]
        f = rotation[3]
        cycle = cycle_from_commands(0.0, f, identify(vehicle).hover_amplitude, rotation[0],
                                    rotation[1], phase=rotation[2])
        samples = 400
        wrench = wrench_series(np.arange(samples) / (samples * f), cycle, values["geometry"],
                               np.empty((samples, 6)))
        return body_oscillation(wrench, f, vehicle.mass, vehicle.inertia)[0]


class AveragedFlapping(WingbeatPlant):
    """The averaged counterpart: the rigid body under the air's wingbeat-mean wrench of the
    same allocation, a command held for a wingbeat as on the wings where the sample rate
    allows (a whole multiple of the wingbeat frequency), else for a sample."""
    name = "flapping-averaged"
    Table = AveragedTable
    parameters = {k: v for k, v in FlappingWings.parameters.items() if k != "gravity"}
    scratch = {"cycle": Param(CYCLE_SIZE, "the wingbeat in progress"),
               "wrench": Param(6, "the wings' wrench")}
    update = averaged_wrench
    needs_wingbeat_sampling = False

    @classmethod
    def values(cls, table, context):
        return prescribed_values(cls, table, context)
