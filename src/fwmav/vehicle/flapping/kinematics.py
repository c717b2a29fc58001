"""Prescribed wing kinematics: stroke φ(t) and rotation ψ(t) of one wing in one wingbeat.

Angles (docs/flapping-model.md, "Frames"):

- the stroke φ is the angle of the span in the stroke plane (the body's x-y plane), from the
  body's y axis, positive with the tip **forward** (towards +x), for either wing;
- the rotation ψ is the angle of the chord from the vertical (the body's z axis), about the
  span; the geometric angle of attack of a wing on a still body is α = π/2 − |ψ|.

One wingbeat of period T = 1/f starts at the front reversal (φ = φ0 + Φ/2). Its first part,
front to back, takes σT, the second (back to front) (1 − σ)T; σ = 1/2 is the symmetric
wingbeat, σ ≠ 1/2 the split cycle of Doman et al. (2010). The stroke follows a phase θ that
grows linearly from 0 to π in the first part and from π to 2π in the second, the piecewise
cosine of Flappy's split-cycle drive (Fei et al. 2019):

    θ = π τ / (σT)                          0 ≤ τ < σT
    θ = π + π (τ − σT) / ((1 − σ)T)         σT ≤ τ < T
    φ = φ0 + (Φ/2) cos θ                                                       (K1)

The rotation follows a phase θ_r with the same reversals, θ_r = θ at τ = 0, σT, T, whose rate
is continuous (with θ, ψ̇ would jump at the reversals of a split cycle, and the wings' inertia
would hit the body with impulses): on a part of length L starting at τ_0 with θ_r(τ_0) = θ_0,

    θ_r = θ_0 + κ τ' + (π/L − κ)(τ' − sin(2π τ'/L) L/(2π)),  τ' = τ − τ_0,  κ = 2πf     (K2)

so that θ̇_r = κ at every reversal, and θ_r = θ = 2πfτ when σ = 1/2. Then

    ψ = ψm tanh(C sin(θ_r + δ)) / tanh C                                       (K3)

With σ = 1/2, φ = φ0 + (Φ/2) cos 2πfτ and ψ is the rotation of Berman & Wang (2007): C → 0
sinusoidal, C → ∞ a square wave; δ > 0 rotates the wing ahead of the stroke reversal. Rates
and accelerations below are exact; φ̈ jumps at the reversals of a split cycle, ψ̈ does not.

The parameters are those of the current wingbeat: a caller changes them only at a front
reversal (τ = 0), where φ = φ0 + Φ/2, φ̇ = 0 and θ̇_r = κ whatever σ.
"""
import math

from numba import njit


@njit(cache=True, error_model="numpy")
def stroke_phase(tau, frequency, fraction):
    """``(θ, θ̇)`` of (K1) at ``tau`` into the wingbeat (modulo the period)."""
    period = 1.0 / frequency
    tau = tau - math.floor(tau * frequency) * period
    split = fraction * period
    if tau < split:
        rate = math.pi / split
        return rate * tau, rate
    rate = math.pi / (period - split)
    return math.pi + rate * (tau - split), rate


@njit(cache=True, error_model="numpy")
def rotation_phase(tau, frequency, fraction):
    """``(θ_r, θ̇_r, θ̈_r)`` of (K2) at ``tau`` into the wingbeat (modulo the period)."""
    period = 1.0 / frequency
    tau = tau - math.floor(tau * frequency) * period
    split = fraction * period
    if tau < split:
        start, length, t = 0.0, split, tau
    else:
        start, length, t = math.pi, period - split, tau - split
    kappa = 2.0 * math.pi * frequency
    excess = math.pi / length - kappa
    if excess == 0.0:                                   # σ = 1/2: θ_r = 2πfτ
        return start + kappa * t, kappa, 0.0
    w = 2.0 * math.pi / length
    s, c = math.sin(w * t), math.cos(w * t)
    return (start + kappa * t + excess * (t - s / w), kappa + excess * (1.0 - c),
            excess * w * s)


@njit(cache=True, error_model="numpy")
def stroke(theta, rate, amplitude, bias):
    """``(φ, φ̇, φ̈)`` of (K1), φ = φ0 + (Φ/2) cos θ, at phase ``theta`` and rate θ̇ ``rate``."""
    half = 0.5 * amplitude
    c, s = math.cos(theta), math.sin(theta)
    return bias + half * c, -half * rate * s, -half * rate * rate * c


@njit(cache=True, error_model="numpy")
def rotation(theta, rate, accel, pitch_amplitude, sharpness, phase):
    """``(ψ, ψ̇, ψ̈)`` of (K3), ψ = ψm tanh(C sin(θ_r + δ)) / tanh C, at the phase
    ``theta`` = θ_r with rate θ̇_r and acceleration θ̈_r.

    With x = θ_r + δ, u = C sin x and k = ψm / tanh C: ψ̇ = k C sech²u cos x θ̇_r and
    ψ̈ = k C sech²u [cos x θ̈_r − (2 C tanh u cos²x + sin x) θ̇_r²].
    """
    x = theta + phase
    sx, cx = math.sin(x), math.cos(x)
    u = sharpness * sx
    th = math.tanh(u)
    scale = pitch_amplitude / math.tanh(sharpness)
    k = scale * sharpness * (1.0 - th * th)
    return (scale * th, k * cx * rate,
            k * (cx * accel - (2.0 * sharpness * th * cx * cx + sx) * rate * rate))


@njit(cache=True, error_model="numpy")
def wing_angles(tau, frequency, amplitude, bias, fraction, pitch_amplitude, sharpness, phase):
    """``(φ, φ̇, φ̈, ψ, ψ̇, ψ̈)`` of one wing at ``tau`` s into its wingbeat."""
    theta, rate = stroke_phase(tau, frequency, fraction)
    phi, dphi, ddphi = stroke(theta, rate, amplitude, bias)
    theta_r, rate_r, accel_r = rotation_phase(tau, frequency, fraction)
    psi, dpsi, ddpsi = rotation(theta_r, rate_r, accel_r, pitch_amplitude, sharpness, phase)
    return phi, dphi, ddphi, psi, dpsi, ddpsi
