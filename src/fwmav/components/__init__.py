"""Components of the closed loop, and the registry of the built-in ones.

A component is one class (:mod:`.base`): it declares its file table, states and
parameters, and provides a compiled law. There are six kinds, each a base class here:
the attitude controller, the position controller, a disturbance that depends on time
and the plant state, the plant's effectors (what turns the applied inputs into the
wrench on the rigid body), the actuators (what turns the commands into the applied
inputs) and the sensors (what the controllers measure of the plant state). The paper's controllers are registered by name
(:mod:`.registry`); any other is named in a scenario by reference,
``"path/to/file.py:Class"`` (relative to the scenario file) or ``"package.module:Class"``.
docs/extending.md is the contract.
"""
from .base import Component, Context, Param, State, compiled


class AttitudeController(Component):
    """An attitude controller: the measured plant state in, the body torque out.

    ``update(t, y, trig, ref, **declared)`` returns ``(torque, d_hat)``, two 3-tuples (or
    arrays of 3): the commanded torques (N m) and its estimate of the disturbance torques
    (NaN where it has none). ``y`` is the measured plant state (12: angles, rates,
    position, velocity), ``trig`` the sines and cosines of its angles
    (:func:`fwmav.vehicle.kinematics.euler_trig`), ``ref`` the attitude reference
    ``(value, rate, acceleration)``, three 3-tuples. Each declared state arrives as an
    array with its rate ``<name>_rate`` beside it, which ``update`` writes; each
    parameter and scratch array by its name.
    """
    kind = "attitude"
    equation = ""


class PositionController(Component):
    """A position controller: the measured plant state in, the forces out.

    ``update(t, y, trig, ref, **declared)`` returns ``(force, d_hat)``: the commanded
    forces in the body frame (N) and its estimate of the disturbance forces (NaN where it
    has none). ``ref`` is the position reference (79): value, rate and acceleration,
    three 3-tuples; the rest is as for :class:`AttitudeController`.

    A vehicle whose thrust is along its body axis only (a flapping-wing one) reaches a
    position by tilting. A controller for it sets ``steers_attitude = True``: its
    ``update(t, y, trig, ref, attitude_ref, **declared)`` also receives the scenario's
    attitude reference (78) and returns ``(force, d_hat, attitude)``, where ``attitude``
    (value, rate, acceleration) is what the attitude controller then tracks; it runs
    first.
    """
    kind = "position"
    equation = ""
    steers_attitude = False


class Disturbance(Component):
    """A disturbance that depends on time and the plant state (wind, aerodynamic damping).

    ``update(t, x, trig, **declared)`` returns ``(torque, force)``, two 3-tuples: the
    disturbance torques (N m) and forces (N, inertial frame), added to the scenario's
    disturbance (80). ``x`` is the true plant state (12), ``trig`` the sines and cosines
    of its angles. It may declare states (integrated with the plant) and parameters.
    """
    kind = "disturbance"
    equation = ""


class Plant(Component):
    """The plant's effectors: the applied inputs in, the wrench on the rigid body out.

    ``update(t, x, trig, u, **declared)`` returns ``(torque, force)``, two 3-tuples: the
    torques (N m) and forces (N) in the body frame, about the centre of mass, that the
    attitude (5) and position (63) dynamics receive. ``x`` is the true plant state (12:
    angles, rates, position, velocity), ``trig`` the sines and cosines of its angles,
    ``u`` the six inputs after the actuators (dead zone, saturation, lag): the commanded
    torques and forces. The paper's plant (``rigid-body``) applies ``u`` itself; a
    flapping-wing plant makes the wrench with its wings. Its states are integrated with
    the body's; its parameters typically come from the vehicle (``Context.vehicle``).

    ``hold_samples(table, context)`` (optional) gives, for a sampled-data run, the samples
    over which the plant holds one command: the command of every ``n``-th sample is applied
    until the next one, while the controllers still run at every sample. Default 1.
    ``body_start(table, context, values)`` (optional) gives the body's departure from the
    scenario's initial state at t = 0 (beating wings shake it within each wingbeat).

    A plant whose moving parts change the body's inertia (wings as bodies of their own)
    moves the body itself: with ``moves_body = True`` its ``update(t, x, trig, u, d,
    **declared)`` also receives ``d``, the disturbance the body feels (6: the torques D_r
    in the body frame and the forces D_t in the inertial frame, (80) plus the disturbance
    model's), and returns ``(angular, linear)``: the body's angular acceleration ω̇ (body
    frame, rad/s²) and the inertial acceleration q̈_t of its point (m/s², gravity
    included); the Euler angles follow from ω = T q̇_r (1). ``outputs`` (optional): the
    names and units of signals it writes into its scratch ``outputs`` at each evaluation,
    recorded with the run.
    """
    kind = "plant"
    equation = ""
    moves_body = False
    outputs = ()

    @classmethod
    def hold_samples(cls, table, context):
        """Samples over which a sampled-data run holds one command for this plant (1)."""
        return 1

    @classmethod
    def body_start(cls, table, context, values):
        """The body's departure at t = 0 from the scenario's ``[initial]`` state (12: angles,
        rates, position, velocity), added to it; None (the default): none. For a plant whose
        own periodic motion shakes the body within each cycle (beating wings), so that the
        body starts on that motion about the initial state, which stays the state the
        sensors' first (averaged) measurement reads."""
        return None


class Actuator(Component):
    """The actuators: the commanded inputs in, the applied inputs out.

    ``update(t, x, trig, u, **declared)`` returns ``(torque, force)``, two 3-tuples: the
    applied torques (N m) and forces (N) that the plant receives, for the commands ``u``
    (six: torques, then forces, as the controllers computed them, or as held by a
    sampled-data loop). ``x`` is the true plant state, ``trig`` the sines and cosines of
    its angles. Its states (a lag's) are integrated with the plant's.

    ``settle(table, context, values, command)`` (optional) gives the states at t = 0 for
    the first command, e.g. a lag that starts in steady state; None: ``initial()``'s.
    """
    kind = "actuator"
    equation = ""

    @classmethod
    def settle(cls, table, context, values, command):
        """The states at t = 0 once the first command is known; None: ``initial()``'s."""
        return None


class Sensor(Component):
    """The sensors of a sampled-data loop: the plant state in, the measurement out.

    ``update(t, x, noise, y, **declared)`` writes the measurement (12: angles, rates,
    position, velocity, as the controllers read them) into ``y``. ``x`` is the true plant
    state the loop's delay gives (the state of ``delay`` seconds before), ``noise`` 12
    independent standard normal draws for this sample (seeded), to scale as the sensor
    needs. It is called once per sample, with its states (not their rates).

    States are what a sensor integrates between samples, an analog filter before the
    sampler: ``track(t, x, trig, **declared)``, compiled, writes their rates from the true
    plant state ``x``; it is called with the plant's right-hand side.

    ``timing(table)`` gives ``(delay, seed)``: the delay (s, a whole number of sample
    periods) and the seed of the noise; by default the table's ``delay`` and ``seed``
    keys, 0 where it has none.
    """
    kind = "sensor"
    equation = ""
    track = None

    @classmethod
    def timing(cls, table):
        """``(delay in s, seed of the noise)`` of the sensors described by ``table``."""
        return float(getattr(table, "delay", 0.0)), int(getattr(table, "seed", 0))


__all__ = ["Actuator", "AttitudeController", "Component", "Context", "Disturbance", "Param",
           "Plant", "PositionController", "Sensor", "State", "compiled"]
