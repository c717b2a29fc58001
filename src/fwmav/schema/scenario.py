"""The scenario file: everything of a run except the vehicle.

Which keys ``[attitude]`` may hold depends on its ``controller`` (a tagged union):
``Kp``, ``Kd`` for ``pd``; ``K1``, ``K2``, ``observer_gain``, ``e1_weight`` for the
others; ``[attitude.network]`` and ``[attitude.nominal_model]`` for ``nn-*``;
``[attitude.high_gain_observer]`` for ``nn-output-feedback`` only.
"""
from typing import Annotated, Literal, Optional, Union

from pydantic import Field, model_validator

from .base import (Count, Interval, NonNegative, Positive, PositiveVector, SPDMatrix, Table,
                   Tolerance, Vector, vector, words_or)
from .realism import Actuators, Control, Gust, ModelError, Sensors, Step


class ScenarioMeta(Table):
    """``[scenario]``: name, horizon and integration."""
    name: Optional[str] = Field(None, description="name in tables and figures; none, or a "
                                                  "shipped scenario's name in a copy of its "
                                                  "file: the file name without .toml")
    description: str = Field("", description="one line shown by `fwmav list`")
    vehicle: str = Field("hummingbird-robot",
                         description="the vehicle it is flown on unless one is named "
                                     "(--vehicle): a shipped name or a path")
    duration: Positive = Field(20.0, description="s, horizon of the run")
    output_step: Positive = Field(0.01, description="s, sampling of the recorded signals")
    rtol: Tolerance = Field(1e-8, description="default relative tolerance of the integrator")
    pitch_limit_deg: Positive = Field(
        85.0, description="deg, |pitch| at which the run is stopped (T is singular at 90 deg)")
    position_error_limit: Optional[Positive] = Field(
        None, description="m, distance from the position reference (79) at which the run is "
                          "stopped as lost; none: never")
    attitude_error_limit: Optional[Positive] = Field(
        None, description="rad, norm of the attitude error (roll, pitch, yaw) beyond which the "
                          "run has failed its task (checked on the recorded samples); none: "
                          "never")


E1_WEIGHT = ("N m/rad, weight P of -P e_1 in the control law; the paper's laws have P = I "
             "(docs/paper-notes.md)")


class PD(Table):
    """``[attitude]`` with ``controller = "pd"``: PD control (81), no observer."""
    controller: Literal["pd"] = Field(description="the attitude controller")
    Kp: SPDMatrix = Field(description="N m/rad, proportional gain K_p of (81)")
    Kd: SPDMatrix = Field(description="N m s/rad, derivative gain K_d of (81)")


class ModelBased(Table):
    """``[attitude]`` with ``controller = "model-based"``: (18) with the observer (12)-(13)."""
    controller: Literal["model-based"] = Field(description="the attitude controller")
    K1: SPDMatrix = Field(description="1/s, K_1 of the backstepping errors (the paper's Kr1)")
    K2: SPDMatrix = Field(description="N m s/rad, K_2 of the control law (the paper's Kr2)")
    observer_gain: SPDMatrix = Field(
        description="N m s/rad, gain K of the disturbance observer (the paper's K3 of Sec. V); "
                    "its pole is about -K/I_p")
    e1_weight: SPDMatrix = Field(1.0, description=E1_WEIGHT)


class Network(Table):
    """``[attitude.network]``: the RBF network of (24)-(26), not specified by the paper."""
    nodes: Count = Field(16, description="number of nodes")
    centre_range: Interval = Field(
        [-1.0, 1.0], description="centres evenly spaced on the diagonal of this box in all "
                                 "12 inputs")
    width: Positive = Field(2.0, description="width b of the Gaussian basis functions")
    gamma: PositiveVector = Field(100.0, description="learning rate: Gamma_i = gamma_i I")
    sigma: PositiveVector = Field(0.02, description="sigma-modification of the weight update")


class NominalModel(Table):
    """``[attitude.nominal_model]``: the nominal model M_0 = T' I_0 T of the NN controllers."""
    inertia: Annotated[Union[Literal["principal", "true"], SPDMatrix],
                       words_or(("principal", "true"), "a matrix")] = Field(
        "principal", description="I_0: the diagonal of the controllers' I_p (\"principal\"), "
                                 "all of it (\"true\"), or a matrix in kg m^2")
    inertia_scale: Positive = Field(1.0, description="factor applied to I_0")


class HighGainObserver(Table):
    """``[attitude.high_gain_observer]``: the rate estimate (42)-(43) of output feedback."""
    epsilon: Annotated[Union[Literal["auto"], Positive],
                       words_or(("auto",), "a positive number")] = Field(
        "auto", description="s, 1/epsilon is the observer's bandwidth; \"auto\": "
                            "0.1 lambda min eig(I_0) / max eig(K2)")
    lambda_: Positive = Field(2.0, alias="lambda",
                              description="lambda_1 bar; 2 is a critically damped "
                                          "differentiator")


class NNFullState(ModelBased):
    """``[attitude]`` with ``controller = "nn-full-state"``: (24), (26) with the observer (29)."""
    controller: Literal["nn-full-state"] = Field(description="the attitude controller")
    network: Network = Field(default_factory=Network, description="RBF network")
    nominal_model: NominalModel = Field(default_factory=NominalModel,
                                        description="nominal model")


class NNOutputFeedback(NNFullState):
    """``[attitude]`` with ``controller = "nn-output-feedback"``: (46), (47), observer (50)."""
    controller: Literal["nn-output-feedback"] = Field(description="the attitude controller")
    high_gain_observer: HighGainObserver = Field(default_factory=HighGainObserver,
                                                 description="high-gain observer")


#: The attitude controllers, in the order of their compiled codes
#: (:data:`fwmav.closed_loop.layout.KIND_NAMES`).
ATTITUDE_TABLES = (PD, ModelBased, NNFullState, NNOutputFeedback)
Attitude = Annotated[Union[ATTITUDE_TABLES], Field(discriminator="controller")]


class Position(Table):
    """``[position]``: the model-based position control (73) with the observer (67)-(69)."""
    controller: Literal["model-based"] = Field("model-based",
                                               description="the position controller")
    K3: SPDMatrix = Field(description="1/s, K_3 of (65) (the paper's Kt3)")
    K4: SPDMatrix = Field(description="N s/m, K_4 of (73) (the paper's Kt4)")
    observer_gain: SPDMatrix = Field(
        description="N s/m, gain K_d of the observer (67)-(69) (the paper's K5)")
    e1_weight: SPDMatrix = Field(1.0, description="N/m, weight P_t of -P_t e_1 in (73); "
                                                  "the paper: P_t = I")


class Sinusoid(Table):
    """``offset + amplitude sin(frequency t + phase)`` on each axis of a loop."""
    amplitude: Vector = Field(0.0, description="rad or m (references), N m or N "
                                               "(disturbances)")
    frequency: Vector = Field(0.0, description="rad/s")
    phase: Vector = Field(0.0, description="rad")
    offset: Vector = Field(0.0, description="in the unit of amplitude")


class Reference(Table):
    """``[reference]``: the desired trajectories (78), (79)."""
    attitude: Sinusoid = Field(default_factory=Sinusoid, description="roll, pitch, yaw, rad")
    position: Sinusoid = Field(default_factory=Sinusoid, description="x, y, z, m")


class DisturbanceLoop(Sinusoid):
    """The sinusoid (80) of one loop, plus an optional step and gusts."""
    step: Optional[Step] = Field(None, description="a step; none: no step")
    gust: Optional[Gust] = Field(None, description="random gusts; none: no gusts")


class NoDisturbanceModel(Table):
    """``[disturbance.model]``: a disturbance that depends on time and the plant state,
    added to the sinusoids (80), steps and gusts; ``component = "file.py:Class"`` names
    one (docs/extending.md) and the other keys are its own."""
    component: Literal["none"] = Field("none", description="the disturbance model: none, or "
                                                           "a reference 'file.py:Class'")


class Disturbance(Table):
    """``[disturbance]``: torques D_r (N m) and forces D_t (N) acting on the vehicle."""
    attitude: DisturbanceLoop = Field(default_factory=DisturbanceLoop,
                                      description="torques, N m")
    position: DisturbanceLoop = Field(default_factory=DisturbanceLoop, description="forces, N")
    model: NoDisturbanceModel = Field(default_factory=NoDisturbanceModel,
                                      description="a disturbance of time and the plant state")


class RigidBodyPlant(Table):
    """``[plant]``: what makes the wrench on the rigid body from the applied inputs. The
    paper's is the rigid body itself, its torques and forces the inputs (5), (63);
    ``model = "file.py:Class"`` names another (docs/extending.md), the other keys its own."""
    model: Literal["rigid-body"] = Field("rigid-body", description="the plant: rigid-body, "
                                                                 "flapping, "
                                                                 "flapping-averaged, "
                                                                 "flapping-motor, or a "
                                                                 "reference 'file.py:Class'")


class Environment(Table):
    """``[environment]``: the air and the gravity the vehicle flies in, where they are not
    the vehicle file's (``none``: the vehicle's)."""
    air_density: Optional[NonNegative] = Field(
        None, description="kg/m^3, ρ of the flapping wings' air (0: vacuum); none: the "
                          "vehicle's [vehicle.flapping] air_density")
    gravity: Optional[NonNegative] = Field(None, description="m/s^2, g; none: the "
                                                             "vehicle's")


class Initial(Table):
    """``[initial]``: the state at t = 0."""
    attitude: Vector = Field(0.0, description="rad, Euler angles x_r1(0)")
    attitude_rate: Vector = Field(0.0, description="rad/s, their rates x_r2(0)")
    position: Vector = Field(0.0, description="m, x_t1(0)")
    velocity: Vector = Field(0.0, description="m/s, x_t2(0)")


class ScenarioFile(Table):
    """A scenario file: ``[scenario]``, ``[attitude]`` and ``[position]`` are required, the
    other tables are optional and "off" (zero, no limit) by default.

    Across tables: ``output_step`` must not exceed ``duration``; sensor noise and delay need
    a sample rate, and the delay is a whole number of sample periods. With ``[control]
    sample_rate`` the output step may be any: outputs between samples hold the signals of
    the last sample (commands, estimates, references) beside the state at that instant.
    """
    scenario: ScenarioMeta = Field(description="name, horizon and integration")
    attitude: Attitude = Field(description="the attitude controller and its gains")
    position: Position = Field(description="the position controller and its gains")
    reference: Reference = Field(default_factory=Reference, description="desired trajectories")
    disturbance: Disturbance = Field(default_factory=Disturbance, description="disturbances")
    initial: Initial = Field(default_factory=Initial, description="initial state")
    plant: RigidBodyPlant = Field(default_factory=RigidBodyPlant,
                                  description="the plant's effectors")
    control: Control = Field(default_factory=Control, description="controller sampling")
    sensors: Sensors = Field(default_factory=Sensors, description="sensor noise and delay")
    actuators: Actuators = Field(default_factory=Actuators, description="actuator limits")
    model_error: ModelError = Field(default_factory=ModelError,
                                    description="the controllers' model of the vehicle")
    environment: Environment = Field(default_factory=Environment,
                                     description="the air and gravity, if not the vehicle's")

    @model_validator(mode="after")
    def _consistent(self):
        step, rate = self.scenario.output_step, self.control.sample_rate
        if step > self.scenario.duration:
            raise ValueError("[scenario] output_step must not exceed duration")
        s = self.sensors
        if isinstance(s, Sensors):
            noisy = s.average or any(vector(v).any() for v in (
                s.attitude_noise, s.rate_noise, s.position_noise, s.velocity_noise))
        else:       # a user's sensor model: it measures in sampled-data loops only
            noisy = True
        delay = float(getattr(s, "delay", 0.0) or 0.0)
        if (noisy or delay > 0) and rate is None:
            raise ValueError("[sensors] noise, delay, averaging and sensor models need a "
                             "sampled-data controller: set [control] sample_rate")
        if rate is not None and delay > 0 and abs(delay * rate - round(delay * rate)) > 1e-6:
            raise ValueError(f"[sensors] delay must be a whole number of sample periods "
                             f"(1/{rate:g} s), got {delay:g} s")
        return self
