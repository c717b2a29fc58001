"""Flat layouts declared as data: ``(name, size, meaning)`` entries, offsets derived.

The loop's parameter vector (:mod:`fwmav.closed_loop.layout`) and the flapping wings' geometry
and wingbeat arrays (:mod:`fwmav.vehicle.flapping.layout`) are declared this way, so that no
offset is numbered by hand.
"""


def offsets(entries):
    """``({name: offset}, size)`` of a declaration of ``(name, size, meaning)`` entries."""
    out, at = {}, 0
    for name, size, _ in entries:
        out[name] = at
        at += size
    return out, at
