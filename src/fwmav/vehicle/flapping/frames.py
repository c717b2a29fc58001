"""The axes of a wing in fwmav's body frame (x forward, y right, z down).

For the wing on side s (−1 left, +1 right) at stroke φ and rotation ψ (:mod:`.kinematics`):

    e_span = (sin φ,  s cos φ, 0)          hinge to tip
    e_φ    = (cos φ, −s sin φ, 0)          = ∂e_span/∂φ, the direction of the tip for φ̇ > 0
    e_z    = (0, 0, 1)                     the stroke axis is −s e_z
    e_c    = cos ψ e_z + sin ψ e_φ         chord, leading to trailing edge
    n      = cos ψ e_φ − sin ψ e_z         = ∂e_c/∂ψ, the wing normal

ψ turns the wing about s e_span. The angular velocity of the spar relative to the body is
−s φ̇ e_z, that of the membrane −s φ̇ e_z + s ψ̇ e_span. At φ = ψ = 0 the span is along ±y,
the chord hangs down from the leading edge and the normal points forward.

Flappy's frame (x forward, y left, z up) is this one turned half a turn about x: a vector
(x, y, z) of Flappy's is (x, −y, −z) here.
"""
import math

from numba import njit


@njit(cache=True, error_model="numpy")
def wing_axes(side, phi, psi):
    """``(e_span, e_φ, e_c, n)`` of the wing on ``side`` (±1.0), as tuples."""
    sp, cp = math.sin(phi), math.cos(phi)
    ss, cs = math.sin(psi), math.cos(psi)
    span = (sp, side * cp, 0.0)
    tangent = (cp, -side * sp, 0.0)
    chord = (ss * cp, -side * ss * sp, cs)
    normal = (cs * cp, -side * cs * sp, -ss)
    return span, tangent, chord, normal
