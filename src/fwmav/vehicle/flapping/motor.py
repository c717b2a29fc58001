"""The motor-driven wings as the plant of a closed loop: allocation in volts, the wings'
dynamics integrated with the body's, their wrench (docs/flapping-model.md, "Dynamic
kinematics in free flight").

The prescribed plant (:mod:`.plant`) makes the wings follow the commanded kinematics. Here
each wing's stroke is driven by its motor through the stroke spring and its rotation turns
passively between its stops, (D1)–(D2) of :mod:`.dynamics`; the wings' state
(φ, φ̇, ψ, ψ̇ of the left then the right wing) is a declared state of the plant, integrated
with the rigid body's between samples. In the closed loop:

1. **Allocation in volts.** The thrust ``T = −u_z`` and the torques ``(u_roll, u_pitch,
   u_yaw)`` become the four drive commands (voltage amplitude V_a, differential ΔV = left −
   right, bias V0, split cycle s) through the inverse of the hover sensitivity ``B`` that
   :func:`~.motor_allocation.identify_motor` finds from the dynamic wings' own tethered
   wingbeat means when the run is built: ``v = v_h + B⁻¹ (y − y_h)``. With ``[plant]
   commands = "kinematics"`` the first four applied inputs are the drive commands themselves,
   ``u = (V_a, ΔV, V0, s, ·, ·)`` (V, V, V, 1).
2. **Limits.** The split cycle within ``±split_cycle_limit``, and each motor's voltage
   ``|V0| + V_a,w`` within ``voltage_limit`` (the bias within half of it; the amplitude gives
   way first): the limits of the prescribed plant's stroke with V_a for half a stroke.
3. **Wingbeats.** The drive of each wing, V = V0 + V_a,w cos θ (θ the stroke phase (K1) with
   its fraction 0.5 ∓ s), holds for the wingbeat in progress, which starts at ``t = n/f``; a
   sampled-data loop at a whole multiple ``N f`` of the wingbeat frequency changes it only
   there (the command of the sample at each reversal holds for ``N`` samples).
4. **Motion.** Torso and wings are one multibody system (:mod:`.multibody`, (M2)), all ten
   degrees of freedom solved together under the air's wrench on the wings (with the body's
   velocity and rate in the blade velocities), the motors, springs and stops (D1), the
   disturbance and gravity: the plant moves the body itself (``moves_body``).

The vehicle starts in its periodic hover motion: the wings in the state at the start of a
wingbeat of the tethered drive at the hover voltage (found with the allocation), and the body
on the periodic motion that wingbeat's wrench shakes it with, about the scenario's initial
state (:meth:`MotorWings.body_start`). Started at rest instead, the body would carry the wings'
momentum at that instant (the spars sweep through mid-stroke: about 18 rad/s of pitch and
0.4 m/s fore and aft on flapping-hummingbird) as a drift.
"""
import math

import numpy as np
from typing import Literal

from pydantic import Field

from ...components import Param, State, compiled
from ...schema import Table
from ...errors import ConfigError
from .dynamics import (ACTUATOR_SIZE, D_FREQUENCY, D_LEFT, D_RIGHT, D_START, DRIVE_SIZE,
                       armature, wings_load)
from .free_flight import (OUTPUTS, SCRATCH, add_disturbance, body_state,
                          inertial_acceleration, next_reversal, record_air, record_centre,
                          total_mass)
from .layout import G_ADDED_MASS, GEOMETRY_SIZE
from .multibody import free_motion
from .plant import WingbeatPlant, allocated, allocation_values, within_limits


class MotorTable(Table):
    """``[plant]`` of the motor-driven wings (besides ``model``)."""
    voltage_limit: float = Field(18.0, gt=0,
                                 description="V, the largest voltage a motor is driven with, "
                                             "|V0| + V_a of each wing (Flappy's controller: "
                                             "18 V amplitude)")
    split_cycle_limit: float = Field(0.15, gt=0, lt=0.5,
                                     description="largest |split cycle| of the voltage the "
                                                 "allocation commands")
    commands: Literal["wrench", "kinematics"] = Field(
        "wrench", description="what the applied inputs are: wrench, the torques and forces "
                              "the allocation turns into drive voltages; kinematics, the "
                              "voltage amplitude, differential, bias and split cycle "
                              "(V_a, ΔV, V0, s) in the first four inputs")
    start: Literal["hover", "rest"] = Field(
        "hover", description="hover: the wings and the body start in the periodic hover "
                             "motion (identified in the vehicle's air); rest: the wings at "
                             "rest, the body at the scenario's initial state")


@compiled
def within_voltage_limits(k0, k1, k2, k3, limits):
    """The drive commands ``(V_a, ΔV, V0, s)`` within ``limits = (voltage limit, split-cycle
    limit)``: :func:`~.plant.within_limits` with the amplitude and differential doubled (a
    stroke's reach is half its peak to peak, a motor's voltage |V0| + V_a,w)."""
    a, d, b, s = within_limits(2.0 * k0, 2.0 * k1, k2, k3, limits)
    return 0.5 * a, 0.5 * d, b, s


@compiled
def allocate_voltage(u, hover, inverse, limits):
    """Drive commands ``v_h + B⁻¹ (y − y_h)`` for the applied inputs ``u`` (torques, forces;
    :func:`~.plant.allocated`), within the limits."""
    k0, k1, k2, k3 = allocated(u, hover, inverse)
    return within_voltage_limits(k0, k1, k2, k3, limits)


@compiled
def wingbeat_drive(t, u, hover, inverse, limits, frequency, drive):
    """The drive of the wingbeat in progress at ``t`` for the applied inputs ``u``, into
    ``drive`` (:data:`~.dynamics.DRIVE`): the allocation's, or ``u[0:4]`` themselves if
    ``limits[2]`` (kinematics)."""
    if limits[2] > 0.0:
        voltage, differential, bias, split = within_voltage_limits(u[0], u[1], u[2], u[3],
                                                                   limits)
    else:
        voltage, differential, bias, split = allocate_voltage(u, hover, inverse, limits)
    drive[D_START] = math.floor(t * frequency) / frequency
    drive[D_FREQUENCY] = frequency
    drive[D_LEFT], drive[D_LEFT + 1], drive[D_LEFT + 2] = (voltage + 0.5 * differential, bias,
                                                           0.5 - split)
    drive[D_RIGHT], drive[D_RIGHT + 1], drive[D_RIGHT + 2] = (voltage - 0.5 * differential,
                                                              bias, 0.5 + split)


@compiled
def motor_motion(t, x, trig, u, d, wings, wings_rate, geometry, actuator, hover, inverse,
                 limits, frequency, gravity, drive, load, system, bias, outputs, next_break):
    """The body's accelerations (ω̇, q̈_t) and the wings' rates under the drive that ``u``
    commands: (M2), all joints free, under the air's wrench, the motors, the disturbance
    ``d`` and gravity; the next reversal of the drive, where it turns, into
    ``next_break``."""
    wingbeat_drive(t, u, hover, inverse, limits, frequency, drive)
    next_break[0] = next_reversal(t, drive[D_START], drive[D_FREQUENCY], drive[D_LEFT + 2],
                                  drive[D_RIGHT + 2])
    nu, omega, r_ib = body_state(x, trig)
    torque, force = wings_load(t, wings, drive, nu, omega, geometry, actuator, bias)
    for k in range(3):
        load[k], load[3 + k] = torque[k], force[k]
    for k in range(4):
        load[6 + k] = bias[k]
    record_air(outputs, wings[0], wings[4], wings[2], wings[6], load)
    add_disturbance(load, r_ib, d)
    first = free_motion(omega, wings, load, armature(actuator), geometry, system, bias)
    for w in range(2):
        i = 4 * w
        wings_rate[i], wings_rate[i + 1] = wings[i + 1], bias[6 + 2 * w]
        wings_rate[i + 2], wings_rate[i + 3] = wings[i + 3], bias[7 + 2 * w]
    record_centre(outputs, x, r_ib, first, total_mass(geometry))
    return ((bias[0], bias[1], bias[2]),
            inertial_acceleration(r_ib, (bias[3], bias[4], bias[5]), gravity))


class MotorWings(WingbeatPlant):
    """Two motor-driven wings on the torso, one multibody system: allocation in volts, (D1),
    blade-element wrench, (M2)."""
    name = "flapping-motor"
    Table = MotorTable
    moves_body = True
    outputs = OUTPUTS
    states = {"wings": State(8, "φ, φ̇, ψ, ψ̇ of the left then the right wing",
                             "rad, rad/s")}
    parameters = {
        "geometry": Param(GEOMETRY_SIZE, "the wing geometry (layout.GEOMETRY), no added mass"),
        "actuator": Param(ACTUATOR_SIZE, "the motor, spring and stops (dynamics.ACTUATOR)"),
        "hover": Param(8, "hover commands (V_h, 0, 0, 0) and outputs y_h = (T, Mx, My, Mz)"),
        "inverse": Param((4, 4), "B⁻¹: drive commands per (T, Mx, My, Mz)"),
        "limits": Param(3, "voltage limit (V), split-cycle limit, 1 if the inputs are the "
                           "drive commands (else 0)"),
        "frequency": Param((), "f, the wingbeat frequency", "Hz"),
        "gravity": Param((), "g", "m/s^2"),
    }
    scratch = {"drive": Param(DRIVE_SIZE, "the drive of the wingbeat in progress"), **SCRATCH}
    update = motor_motion

    @classmethod
    def values(cls, table, context):
        from .dynamics import pack_actuator
        from .layout import pack_geometry
        from .motor_allocation import identify_motor
        vehicle, wings = cls.wings(table, context)
        if not wings.wing_inertia:
            raise ConfigError(f"vehicle {vehicle.name}: the motor-driven wings need their "
                              f"parts' inertia (set [vehicle.flapping] wing_inertia = true)")
        f = wings.wingbeat_frequency
        geometry = pack_geometry(vehicle)
        geometry[G_ADDED_MASS] = 0.0                  # (D2) has no added mass
        common = {"geometry": geometry, "actuator": pack_actuator(vehicle), "frequency": f,
                  "gravity": vehicle.gravity}
        if table.commands == "kinematics":            # no allocation needed, none identified
            return {**common, "hover": np.zeros(8), "inverse": np.eye(4),
                    "limits": [table.voltage_limit, table.split_cycle_limit, 1.0]}
        alloc = identify_motor(vehicle, table.voltage_limit)
        return {**common, **allocation_values(vehicle, table, alloc.hover_voltage, alloc,
                                              table.voltage_limit)}

    @classmethod
    def initial(cls, table, context, values):
        """The wings in their periodic hover motion at the start of a wingbeat; with
        ``start = "rest"`` at rest."""
        from .motor_allocation import identify_motor
        if table.start == "rest":
            return {}
        return {"wings": identify_motor(context.vehicle, table.voltage_limit).hover_state}

    @classmethod
    def body_start(cls, table, context, values):
        """The body on the periodic motion the hover wingbeat shakes it with, at the
        wingbeat's start (:func:`~.motor_allocation.body_oscillation`); none with
        ``start = "rest"``."""
        from .motor_allocation import identify_motor
        if table.start == "rest":
            return None
        return identify_motor(context.vehicle, table.voltage_limit).hover_body[0]
