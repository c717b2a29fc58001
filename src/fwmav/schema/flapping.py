"""``[vehicle.flapping]``: the flapping-wing model of a vehicle (docs/flapping-model.md).

Every length is in fwmav's body frame (x forward, y right, z down), from the body origin;
the left wing is the mirror image of the right one in the x-z plane. The non-dimensional
moments of the wing shape are those of Ellington (1984), ``r̂_k^k = ∫ c r^k dr /
(c̄ R^(k+1))`` and alike; a file lists them as published for the wing it describes.
"""
from typing import Annotated, Literal, Optional

from annotated_types import Ge, Gt, Le, Len
from pydantic import AfterValidator, Field, model_validator

from .base import NonNegative, Positive, Table, toml_text

_List = list[float]
RadiusMoments = Annotated[_List, Len(4, 4)]
ChordMoments = Annotated[_List, Len(3, 3)]
CubeMoments = Annotated[_List, Len(2, 2)]
Triple = Annotated[_List, Len(3, 3)]
Angle = Annotated[float, Gt(0), Le(3.2)]
Fraction = Annotated[float, Gt(0), Le(1)]


def _positive_items(name, values):
    if any(not v > 0 for v in values):
        raise ValueError(f"{name} must be positive, got {toml_text(values)}")


class FlappingWing(Table):
    """``[vehicle.flapping.wing]``: geometry of the right wing (the left one is its mirror
    image)."""
    length: Positive = Field(description="m, wing length R (hinge to tip)")
    mean_chord: Positive = Field(description="m, mean chord c̄ = area / R")
    radius_moments: RadiusMoments = Field(
        description="[r̂00, r̂11, r̂22, r̂33], r̂kk = ∫ c r^k dr / (c̄ R^(k+1)): force and its "
                    "spanwise moment")
    chord_moments: ChordMoments = Field(
        description="[ẑ0, ẑ1, ẑ2], ẑk = ∫ c² r^k dr / (c̄² R^(k+1)): chordwise centre of "
                    "pressure (Flappy's z_cp0..2), rotational force and added mass")
    chord_cube_moments: CubeMoments = Field(
        description="[ĉ0, ĉ1], ĉk = ∫ c³ r^k dr / (c̄³ R^(k+1)): only the added mass and the "
                    "chordwise place of the rotational force use them")
    damping_moment: Positive = Field(
        description="ẑ_rd = ∫ c⁴ dr / (c̄⁴ R), of the rotational damping torque")
    damping_coefficient: NonNegative = Field(
        5.0, description="drag coefficient of a plate pitching about its leading edge "
                         "(rotational damping); 0 turns the damping off")
    hinge: Triple = Field(
        description="m, the right wing's hinge (stroke and rotation axes meet there) in the "
                    "body frame from the body origin; the left hinge has -y")

    @model_validator(mode="after")
    def _moments_positive(self):
        for name in ("radius_moments", "chord_moments", "chord_cube_moments"):
            _positive_items(name, getattr(self, name))
        return self


def _tensor_problem(value):
    """Why ``value`` (a list of 3, the diagonal, or three rows of 3) is not an inertia
    tensor: symmetric, positive semi-definite, each moment at most the sum of the other two
    (the triangle inequality of a rigid body); or None."""
    import numpy as np
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return "must be a list of 3 numbers (the diagonal) or three rows of 3"
    if a.ndim == 1:
        a = np.diag(a)
    if a.shape != (3, 3) or not np.all(np.isfinite(a)):
        return "must be a list of 3 numbers (the diagonal) or three rows of 3"
    if not np.allclose(a, a.T, rtol=1e-12, atol=0.0):
        return "must be symmetric"
    moments = np.linalg.eigvalsh(a)
    scale = max(abs(moments).max(), 1e-300)
    if moments.min() < -1e-9 * scale:
        return f"must be positive semi-definite (smallest principal moment {moments.min():g})"
    if moments[2] > moments[0] + moments[1] + 1e-6 * scale:
        return (f"has principal moments {toml_text(moments.round(15).tolist())} that no rigid "
                f"body has (the largest must not exceed the sum of the other two)")
    return None


def _tensor(value):
    problem = _tensor_problem(value)
    if problem:
        raise ValueError(problem)
    return value


#: An inertia tensor as three rows, or its principal moments as a list of 3
#: (:func:`_tensor_problem` says what it must be).
Tensor = Annotated[list, Len(3, 3), AfterValidator(_tensor)]


class MovingPart(Table):
    """A moving part of a wing (its leading-edge spar moves with the stroke; the membrane
    also rotates): one rigid body of the vehicle's tree (:mod:`fwmav.vehicle.flapping.parts`)."""
    mass: NonNegative = Field(description="kg")
    centre: Triple = Field(
        description="m, centre of mass from the hinge along [span, chord (leading to trailing "
                    "edge), wing normal] of the part's own frame")
    inertia: Tensor = Field(
        description="kg m^2, inertia about the part's centre of mass in its axes [span, chord, "
                    "normal]: three rows, or the principal moments as a list of 3")


class Torso(Table):
    """``[vehicle.flapping.torso]``: the body the wings are hinged to, one rigid body of the
    vehicle's tree (everything but the four moving parts)."""
    mass: Positive = Field(description="kg; with the four moving parts, [vehicle] mass")
    centre: Triple = Field(description="m, its centre of mass in the body frame from the body "
                                       "origin")
    inertia: Tensor = Field(description="kg m^2, its inertia about its centre in body axes: "
                                        "three rows, or the principal moments as a list of 3")


class Kinematics(Table):
    """``[vehicle.flapping.kinematics]``: the nominal wing rotation, used where a caller gives
    none (hover identification, the allocation)."""
    pitch_amplitude: Angle = Field(description="rad, ψm of ψ(t) = ψm tanh(C sin θ)/tanh C "
                                               "(Berman & Wang 2007)")
    rotation_sharpness: Annotated[float, Gt(0), Le(50)] = Field(
        description="C of ψ(t): near 0 sinusoidal, large a square wave")
    rotation_phase: Annotated[float, Ge(-3.2), Le(3.2)] = Field(
        0.0, description="rad, δ: > 0 the rotation leads the stroke reversal")


class Actuator(Table):
    """``[vehicle.flapping.actuator]``: the motor and spring that drive each wing's stroke, and
    the stops of its passive rotation (the dynamic kinematics, :mod:`fwmav.vehicle.flapping.
    dynamics`; ``fwmav tethered --drive motor``). Without it the kinematics can only be
    prescribed."""
    resistance: Positive = Field(description="ohm, the motor's winding resistance")
    torque_constant: Positive = Field(description="N m/A, K_t (also V s/rad of back EMF)")
    gear_ratio: Positive = Field(description="N, motor turns per wing stroke turn")
    efficiency: Fraction = Field(description="η of the gearbox")
    rotor_inertia: NonNegative = Field(description="kg m^2, at the motor")
    damping: NonNegative = Field(description="N m s/rad, viscous, at the motor")
    friction: NonNegative = Field(description="N m, Coulomb, at the motor")
    stroke_spring: NonNegative = Field(description="N m/rad, on the stroke, at the wing")
    stop_stiffness: Positive = Field(0.05, description="N m/rad of the rotation stops beyond "
                                                       "rotation_limit")
    stop_damping: NonNegative = Field(2e-5, description="N m s/rad of the stops while engaged")


class Flapping(Table):
    """``[vehicle.flapping]``: wings, their moving masses and the quasi-steady aerodynamics
    (docs/flapping-model.md). A vehicle with it can be flown tethered (``fwmav tethered``)."""
    wingbeat_frequency: Positive = Field(description="Hz, f")
    air_density: NonNegative = Field(1.18009, description="kg/m^3, ρ (0: vacuum)")
    stroke_limit: Angle = Field(description="rad, |φ| the stroke may reach (mechanical stop)")
    rotation_limit: Angle = Field(description="rad, |ψ| at the rotation stops")
    centre_of_mass: Triple = Field(
        [0.0, 0.0, 0.0], description="m, the vehicle's centre of mass with the wings at "
                                     "φ = ψ = 0, body frame from the body origin: the point O "
                                     "whose position the body's state holds; wrenches are "
                                     "about it")
    torso: Torso = Field(description="the torso's mass properties")
    coefficients: Literal["flappy", "dickinson-1999"] = Field(
        "flappy", description="translational force coefficient C_N(α): Flappy's fit, or "
                              "C_L cos α + C_D sin α of Dickinson, Lehmann & Sane (1999)")
    rotational_circulation: bool = Field(
        False, description="add the rotational force of Sane & Dickinson (2002)")
    rotational_coefficient: Positive = Field(
        2.356, description="C_rot = π(3/4 - x̂0) for a rotation axis at x̂0 chords from the "
                           "leading edge (x̂0 = 0: 2.356)")
    added_mass: bool = Field(False, description="add the added-mass force of the wing's own "
                                                "acceleration (Sane & Dickinson 2002)")
    wing_inertia: bool = Field(True, description="the wings' parts move as bodies of their own "
                                                 "(the vehicle a multibody system); false: "
                                                 "their mass is fixed in the body at rest")
    wing: FlappingWing = Field(description="geometry and aerodynamic moments")
    leading_edge: MovingPart = Field(description="the spar: stroke only")
    membrane: MovingPart = Field(description="the membrane: stroke and rotation")
    kinematics: Kinematics = Field(description="nominal wing rotation")
    actuator: Optional[Actuator] = Field(None, description="motor and stops of the dynamic "
                                                           "kinematics; none: prescribed only")


def totals_problem(flapping, mass, inertia):
    """Why the parts of ``flapping`` do not add up to the rigid body's ``mass``, its
    ``centre_of_mass`` and ``inertia`` (3×3, kg m²), or None
    (:func:`fwmav.vehicle.flapping.parts.totals_problem`)."""
    from ..vehicle.flapping.parts import totals_problem as problem
    return problem(flapping, mass, inertia)


__all__ = ["Actuator", "Flapping", "FlappingWing", "Kinematics", "MovingPart", "Torso",
           "totals_problem"]
