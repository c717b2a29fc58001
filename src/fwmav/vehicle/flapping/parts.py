"""The mass properties of the flapping vehicle's parts, and their totals (plain NumPy).

The vehicle is a tree of five rigid bodies (docs/flapping-model.md, "The vehicle as a
multibody system"): the torso, and per wing the leading-edge spar on the stroke joint and
the membrane on the rotation joint. ``[vehicle.flapping.torso]`` gives the torso's mass,
centre (body frame, from the body origin) and inertia about its centre (body axes);
``[vehicle.flapping.leading_edge]`` and ``.membrane`` give each part's mass, centre from the
hinge and inertia about its centre, both in the part's own axes (span, chord, normal) of
:mod:`.frames` (the same numbers for the left wing, the mirror image).

The reference point O of the body's state is ``centre_of_mass``: the vehicle's centre of
mass with both wings at φ = ψ = 0, a point fixed in the torso. ``[vehicle] mass`` and
``inertia`` are the totals about O in that pose (:func:`rest_totals`); the schema checks
them against the parts.
"""
import numpy as np


def part_axes(side, phi=0.0, psi=0.0):
    """The (span, chord, normal) axes of the spar and of the membrane of the wing on ``side``
    (±1) at stroke ``phi`` and rotation ``psi``, each as the columns of a 3×3 array."""
    sp, cp, ss, cs = np.sin(phi), np.cos(phi), np.sin(psi), np.cos(psi)
    span = np.array([sp, side * cp, 0.0])
    tangent = np.array([cp, -side * sp, 0.0])
    vertical = np.array([0.0, 0.0, 1.0])
    chord = cs * vertical + ss * tangent
    normal = cs * tangent - ss * vertical
    return np.column_stack([span, vertical, tangent]), np.column_stack([span, chord, normal])


def local_inertia(value):
    """A part's inertia as a 3×3 array: a list of 3 is its diagonal."""
    a = np.asarray(value, dtype=float)
    return np.diag(a) if a.ndim == 1 else a


def bodies(table, phi=(0.0, 0.0), psi=(0.0, 0.0)):
    """``[(mass, centre, inertia), ...]`` of the torso and the four moving parts (left spar,
    left membrane, right spar, right membrane) in the body frame, centres from the body
    origin, inertias about each centre in body axes, at the strokes ``phi`` and rotations
    ``psi`` (left, right)."""
    torso = table.torso
    out = [(torso.mass, np.asarray(torso.centre, dtype=float), local_inertia(torso.inertia))]
    hinge_right = np.asarray(table.wing.hinge, dtype=float)
    for w, side in enumerate((-1.0, 1.0)):
        hinge = hinge_right * np.array([1.0, side, 1.0])
        for part, axes in zip((table.leading_edge, table.membrane),
                              part_axes(side, phi[w], psi[w])):
            centre = hinge + axes @ np.asarray(part.centre, dtype=float)
            out.append((part.mass, centre, axes @ local_inertia(part.inertia) @ axes.T))
    return out


def totals(parts):
    """Mass, centre of mass and inertia about it of ``parts`` (as :func:`bodies` gives)."""
    mass = sum(m for m, _, _ in parts)
    com = sum(m * c for m, c, _ in parts) / mass
    inertia = np.zeros((3, 3))
    for m, c, i in parts:
        r = c - com
        inertia += i + m * (r @ r * np.eye(3) - np.outer(r, r))
    return mass, com, inertia


def rest_totals(table):
    """``(mass, centre of mass, inertia about it)`` of the vehicle with both wings at
    φ = ψ = 0: what ``[vehicle] mass``, ``[vehicle.flapping] centre_of_mass`` and
    ``[vehicle] inertia`` must be."""
    return totals(bodies(table))


def totals_problem(table, mass, inertia):
    """Why ``[vehicle]`` ``mass``, ``inertia`` (3×3, kg m²) and ``centre_of_mass`` do not
    match the parts of the ``[vehicle.flapping]`` table ``table``, or None."""
    m, com, total = rest_totals(table)
    if abs(m - mass) > 1e-3 * mass:
        return (f"flapping: torso.mass + 2 x (leading_edge.mass + membrane.mass) = {m:.6g} kg "
                f"must equal mass = {mass:.6g} kg (within 0.1 %)")
    given = np.asarray(table.centre_of_mass, dtype=float)
    if np.linalg.norm(com - given) > 1e-5:
        return (f"flapping: centre_of_mass = {given.tolist()} m is not the centre of mass of "
                f"the parts with the wings at rest, {np.round(com, 8).tolist()} m (within "
                f"0.01 mm)")
    if np.abs(total - inertia).max() > 1e-2 * np.abs(total).max():
        shown = np.array2string(total / 1e-9, precision=4, separator=", ")
        return (f"flapping: inertia is not that of the parts with the wings at rest about "
                f"centre_of_mass (within 1 % of its largest entry): {shown} e-9 kg m^2")
    return None
