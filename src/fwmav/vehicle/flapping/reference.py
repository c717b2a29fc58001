"""The physics of :func:`~.wrench.body_wrench` in plain NumPy, formulated independently: a
reference for the tests and the benchmarks.

Where the compiled code uses the closed forms of the radius moments, this one integrates the
blade elements of a given chord distribution c(r) by Gauss–Legendre quadrature over the span;
the wing's axes come from rotation matrices (R_z(−sφ) R_y(ψ) of the wing at rest), the
velocities of its stations from angular velocities, and the reaction of the moving parts from
the second derivatives of those matrices. It is vectorised over times and stations.

The compiled model equals it when the moments in the vehicle's table are those of c(r)
(:func:`wing_moments`), to rounding (the quadrature is exact for polynomial chords of degree
up to ``stations / 2 - 1``).
"""
import numpy as np

from .parts import local_inertia

from .layout import (C_FREQUENCY, C_LEFT, C_RIGHT, C_START, W_AMPLITUDE, W_BIAS, W_FRACTION,
                     W_PHASE, W_PITCH, W_SHARPNESS)

_KZ = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])   # d R_z(a)/da at 0
_KY = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])   # d R_y(a)/da at 0


def _rz(a):
    c, s, z, o = np.cos(a), np.sin(a), np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1),
                     np.stack([z, z, o], -1)], -2)


def _ry(a):
    c, s, z, o = np.cos(a), np.sin(a), np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([c, z, s], -1), np.stack([z, o, z], -1),
                     np.stack([-s, z, c], -1)], -2)


def angles(tau, frequency, amplitude, bias, fraction, pitch_amplitude, sharpness, phase):
    """``(φ, φ̇, φ̈, ψ, ψ̇, ψ̈)`` arrays at the times ``tau`` into the wingbeat: (K1)–(K3) of
    :mod:`.kinematics`, ψ differentiated here through dψ/dx = k C cos x / cosh²(C sin x)."""
    period = 1.0 / frequency
    tau = np.mod(tau, period)
    first = tau < fraction * period
    length = np.where(first, fraction * period, (1 - fraction) * period)
    t = np.where(first, tau, tau - fraction * period)
    start = np.where(first, 0.0, np.pi)
    theta, rate = start + np.pi * t / length, np.pi / length
    kappa, w = 2 * np.pi * frequency, 2 * np.pi / length
    excess = np.pi / length - kappa
    theta_r = start + kappa * t + excess * (t - np.sin(w * t) / w)
    rate_r = kappa + excess * (1 - np.cos(w * t))
    accel_r = excess * w * np.sin(w * t)
    x = theta_r + phase
    k = pitch_amplitude / np.tanh(sharpness)
    u = sharpness * np.sin(x)
    d1 = k * sharpness * np.cos(x) / np.cosh(u) ** 2                # dψ/dx
    d2 = -k * sharpness * (np.sin(x) + 2 * sharpness * np.cos(x) ** 2 * np.tanh(u)) \
        / np.cosh(u) ** 2                                             # d²ψ/dx²
    half = amplitude / 2
    return (bias + half * np.cos(theta), -half * rate * np.sin(theta),
            -half * rate ** 2 * np.cos(theta), k * np.tanh(u), d1 * rate_r,
            d2 * rate_r ** 2 + d1 * accel_r)


def _coefficient(alpha, kind):
    if kind == "flappy":
        return 1.8 * np.sin(2 * alpha) * np.cos(alpha) + 1.95 * np.sin(alpha) \
            - 1.5 * np.cos(2 * alpha) * np.sin(alpha)
    a = np.degrees(np.minimum(alpha, np.pi - alpha))
    lift = 0.225 + 1.58 * np.sin(np.radians(2.13 * a - 7.20))
    drag = 1.92 - 1.55 * np.cos(np.radians(2.04 * a - 9.82))
    return np.maximum(lift * np.cos(np.radians(a)) + drag * np.sin(np.radians(a)), 0.0)


def _pressure_centre(alpha):
    return 0.46 - 0.332 * np.cos(alpha) - 0.037 * np.cos(3 * alpha) - 0.013 * np.cos(5 * alpha)


def wing_moments(chord, length, points=64):
    """The moments of ``[vehicle.flapping.wing]`` of the chord distribution ``chord(r)`` (a
    vectorised function on [0, length], m): mean chord, r̂kk, ẑk, ĉk and ẑ_rd."""
    x, w = np.polynomial.legendre.leggauss(points)
    r, w = length * (x + 1) / 2, w * length / 2
    c = chord(r)
    cbar = (w @ c) / length

    def moment(p, k):
        return (w @ (c ** p * r ** k)) / (cbar ** p * length ** (k + 1))
    return {"mean_chord": cbar, "radius_moments": [moment(1, k) for k in range(4)],
            "chord_moments": [moment(2, k) for k in range(3)],
            "chord_cube_moments": [moment(3, k) for k in range(2)],
            "damping_moment": moment(4, 0)}


def _part_motion(side, rz, ry, dphi, ddphi, dpsi, ddpsi, hinge, part, membrane):
    """One moving part relative to the body, from the rotation matrices and their
    derivatives: its centre from the centre of mass, that centre's velocity and acceleration,
    its angular velocity and that velocity's rate, and its inertia about its centre, body
    frame (n, 3) and (n, 3, 3)."""
    base = np.array([[0.0, side, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])  # span, chord, normal
    rho = np.asarray(part.centre) @ base
    inertia = base.T @ local_inertia(part.inertia) @ base
    if not membrane:
        dpsi, ddpsi, ry = 0 * dpsi, 0 * ddpsi, np.broadcast_to(np.eye(3), ry.shape)
    ry_ky = ry @ _KY
    p_phi = -side * rz @ _KZ @ ry @ rho
    p_psi = rz @ ry_ky @ rho
    p_phiphi = rz @ _KZ @ _KZ @ ry @ rho
    p_phipsi = -side * rz @ _KZ @ ry_ky @ rho
    p_psipsi = rz @ ry_ky @ _KY @ rho
    velocity = p_phi * dphi[:, None] + p_psi * dpsi[:, None]
    a = (p_phiphi * dphi[:, None] ** 2 + 2 * p_phipsi * (dphi * dpsi)[:, None]
         + p_psipsi * dpsi[:, None] ** 2 + p_phi * ddphi[:, None] + p_psi * ddpsi[:, None])
    a_mat = np.swapaxes(ry, -1, -2) @ _KZ @ ry                 # R_yᵀ K_z R_y
    w_hat = -side * dphi[:, None, None] * a_mat + dpsi[:, None, None] * _KY
    dw_hat = (-side * ddphi[:, None, None] * a_mat + ddpsi[:, None, None] * _KY
              - side * (dphi * dpsi)[:, None, None] * (a_mat @ _KY - _KY @ a_mat))
    w = np.stack([w_hat[:, 2, 1], w_hat[:, 0, 2], w_hat[:, 1, 0]], -1)     # part axes
    dw = np.stack([dw_hat[:, 2, 1], dw_hat[:, 0, 2], dw_hat[:, 1, 0]], -1)
    rot = rz @ ry
    position = hinge + (rot @ rho)
    return (position, velocity, a, np.einsum("nij,nj->ni", rot, w),
            np.einsum("nij,nj->ni", rot, dw), rot @ inertia @ np.swapaxes(rot, -1, -2))


def _part(side, rz, ry, dphi, ddphi, dpsi, ddpsi, hinge, part, membrane):
    """Force and torque (n, 3) of one moving part on a body held still."""
    position, _, a, w, dw, inertia = _part_motion(side, rz, ry, dphi, ddphi, dpsi, ddpsi,
                                                  hinge, part, membrane)
    h_dot = np.einsum("nij,nj->ni", inertia, dw) + np.cross(
        w, np.einsum("nij,nj->ni", inertia, w))
    force = -part.mass * a
    torque = np.cross(position, force) - h_dot
    return force, torque


def _wing(side, kin, hinge, nu, omega, table, chord, stations):
    phi, dphi, ddphi, psi, dpsi, ddpsi = kin
    rz, ry = _rz(-side * phi), _ry(psi)
    rot = rz @ ry
    span, chord_dir, normal = rot[:, :, 1] * side, rot[:, :, 2], rot[:, :, 0]
    R, rho = table.wing.length, table.air_density
    x, wq = np.polynomial.legendre.leggauss(stations)
    r, wq = R * (x + 1) / 2, wq * R / 2
    c = chord(r)
    stroke_rate = np.zeros_like(span)
    stroke_rate[:, 2] = -side * dphi

    def velocity(radius):            # (n, k, 3) of the stations at ``radius`` (k,)
        arm = hinge + radius[None, :, None] * span[:, None, :]
        return (nu + np.cross(omega, arm)
                + np.cross(stroke_rate[:, None, :], radius[None, :, None] * span[:, None, :]))
    r_cp = (wq @ (c * r ** 3)) / (wq @ (c * r ** 2))
    v_cp = velocity(np.array([r_cp]))[:, 0]
    un_cp, uc_cp = np.sum(v_cp * normal, -1), np.sum(v_cp * chord_dir, -1)
    alpha = np.arctan2(np.abs(un_cp), -uc_cp)
    v = velocity(r)
    un, uc = np.sum(v * normal[:, None], -1), np.sum(v * chord_dir[:, None], -1)
    q = -np.sign(un_cp)[:, None] * 0.5 * rho * _coefficient(alpha, table.coefficients)[:, None] \
        * c * (un ** 2 + uc ** 2) * wq                                       # (n, k)
    d = _pressure_centre(alpha)[:, None] * c
    rate = dpsi + side * np.sum(omega * span, -1)
    forces = [(q, d)]
    if table.rotational_circulation:
        speed = np.hypot(un_cp, uc_cp)
        u = (un * un_cp[:, None] + uc * uc_cp[:, None]) / np.where(speed > 0, speed, 1.0)[:, None]
        forces.append((-table.rotational_coefficient * rho * rate[:, None] * c ** 2 * u * wq,
                       np.broadcast_to(c / 4, q.shape)))
    if table.added_mass:
        accel = r * (ddphi * np.cos(psi) - dphi * dpsi * np.sin(psi))[:, None] \
            + c / 2 * ddpsi[:, None]
        forces.append((-rho * np.pi * c ** 2 / 4 * accel * wq, np.broadcast_to(c / 2, q.shape)))
    force, torque = np.zeros_like(span), np.zeros_like(span)
    for f, x_c in forces:
        point = hinge + r[None, :, None] * span[:, None] + x_c[..., None] * chord_dir[:, None]
        df = f[..., None] * normal[:, None]
        force += df.sum(1)
        torque += np.cross(point, df).sum(1)
    damping = -rho * table.wing.damping_coefficient / 8 * (wq @ c ** 4) * np.abs(rate) * rate
    torque += (side * damping)[:, None] * span
    if table.wing_inertia:
        for part, membrane in ((table.leading_edge, False), (table.membrane, True)):
            f, m = _part(side, rz, ry, dphi, ddphi, dpsi, ddpsi, hinge, part, membrane)
            force, torque = force + f, torque + m
    return force, torque


def reference_wrench(t, cycle, nu, omega, table, chord, stations=32):
    """The wrench (n, 6) at the times ``t`` (n,) of the wingbeat ``cycle`` on a body moving at
    ``nu``, ``omega`` (3,), for the ``[vehicle.flapping]`` table ``table`` whose wing has the
    chord distribution ``chord(r)``; body frame, about the centre of mass, N and N m."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    nu, omega = np.asarray(nu, dtype=float), np.asarray(omega, dtype=float)
    com = np.asarray(table.centre_of_mass, dtype=float)
    total = np.zeros((len(t), 6))
    for side, base in ((-1.0, C_LEFT), (1.0, C_RIGHT)):
        p = [cycle[base + k] for k in (W_AMPLITUDE, W_BIAS, W_FRACTION, W_PITCH, W_SHARPNESS,
                                      W_PHASE)]
        kin = angles(t - cycle[C_START], cycle[C_FREQUENCY], *p)
        hinge = np.asarray(table.wing.hinge, dtype=float) * [1.0, side, 1.0] - com
        f, m = _wing(side, kin, hinge, nu, omega, table, chord, stations)
        total += np.hstack([f, m])
    return total


def free_body_motion(t, cycle, nu, omega, gravity, table, chord, stations=32):
    """The body's angular acceleration ω̇ and the inertial acceleration of its centre of mass
    at rest (body frame, (n, 3) each) at the times ``t`` of the wingbeat ``cycle``, the body
    moving at ``nu``, ``omega`` and feeling ``gravity`` (3,: g in body axes), by Newton and
    Euler for the torso and each moving part: Σ m_k a_k = F, Σ (ρ_k × m_k a_k + I_k α_k +
    w_k × I_k w_k) = M about that point, with a_k = a + ω̇ × ρ_k + ω × (ω × ρ_k) + 2 ω × ρ̇_k
    + ρ̈_k and α_k = ω̇ + Ω̇_k + ω × Ω_k, solved for (ω̇, a); F and M the air's on the wings
    and gravity on every part."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    n = len(t)
    nu, omega, g = (np.asarray(v, dtype=float) for v in (nu, omega, gravity))
    still = table.model_copy(update={"wing_inertia": False})
    air = reference_wrench(t, cycle, nu, omega, still, chord, stations)
    com = np.asarray(table.centre_of_mass, dtype=float)
    torso = table.torso
    bodies = [(torso.mass, np.broadcast_to(np.asarray(torso.centre) - com, (n, 3)),
               np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3)),
               np.broadcast_to(local_inertia(torso.inertia), (n, 3, 3)))]
    for side, base in ((-1.0, C_LEFT), (1.0, C_RIGHT)):
        p = [cycle[base + k] for k in (W_AMPLITUDE, W_BIAS, W_FRACTION, W_PITCH, W_SHARPNESS,
                                      W_PHASE)]
        phi, dphi, ddphi, psi, dpsi, ddpsi = angles(t - cycle[C_START], cycle[C_FREQUENCY], *p)
        hinge = np.asarray(table.wing.hinge, dtype=float) * [1.0, side, 1.0] - com
        for part, membrane in ((table.leading_edge, False), (table.membrane, True)):
            bodies.append((part.mass, *_part_motion(side, _rz(-side * phi), _ry(psi), dphi,
                                                    ddphi, dpsi, ddpsi, hinge, part,
                                                    membrane)))

    def skew(v):
        z = np.zeros(len(v))
        return np.stack([np.stack([z, -v[:, 2], v[:, 1]], -1),
                         np.stack([v[:, 2], z, -v[:, 0]], -1),
                         np.stack([-v[:, 1], v[:, 0], z], -1)], -2)

    a_mat = np.zeros((n, 6, 6))
    rhs = np.concatenate([air[:, 3:6], air[:, 0:3]], axis=1)      # moment, then force
    w = np.broadcast_to(omega, (n, 3))
    for mass, rho, rho_dot, rho_ddot, rate, rate_dot, inertia in bodies:
        k = skew(rho)
        c = (np.cross(w, np.cross(w, rho)) + 2 * np.cross(w, rho_dot) + rho_ddot)
        spin = w + rate
        a_mat[:, 0:3, 0:3] += inertia - mass * k @ k                 # ω̇ in the moment
        a_mat[:, 0:3, 3:6] += mass * k                               # a in the moment
        a_mat[:, 3:6, 0:3] -= mass * k                               # ω̇ in the force
        a_mat[:, 3:6, 3:6] += mass * np.eye(3)                       # a in the force
        rhs[:, 0:3] += np.cross(rho, mass * (g - c)) - np.einsum(
            "nij,nj->ni", inertia, rate_dot + np.cross(w, rate)) - np.cross(
            spin, np.einsum("nij,nj->ni", inertia, spin))
        rhs[:, 3:6] += mass * (g - c)
    z = np.linalg.solve(a_mat, rhs[..., None])[..., 0]
    return z[:, 0:3], z[:, 3:6]
