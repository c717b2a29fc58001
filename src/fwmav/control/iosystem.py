"""The vehicle and the closed loops as python-control ``NonlinearIOSystem`` objects.

python-control is imported here, when a system is made, never by ``import fwmav``. The
systems evaluate the compiled loop of the scenario's components (:mod:`.points`); their
``linearize`` uses fwmav's Jacobian (:mod:`.differences`) instead of python-control's
forward difference with a fixed step of 1e-6, which these loops' scales defeat.
"""
import functools

import numpy as np

from ..errors import ConfigError
from .differences import jacobian


def python_control():
    """The ``control`` package (python-control), or a ConfigError saying how to get it."""
    try:
        import control      # the top-level python-control, not this package (absolute)
    except ImportError:
        raise ConfigError("fwmav.control needs python-control: pip install 'fwmav[control]'"
                          ) from None
    return control


def jacobians(fn, t, x, u, scale=1.0):
    """``(A, B, C, D)`` of the loop function ``fn`` at ``(t, x, u)`` and the error
    estimate of each (:func:`.differences.jacobian`; ``scale``: size of the variables, SI)."""
    nx = fn.x0.size
    z0 = np.concatenate([np.asarray(x, float), np.asarray(u, float)])

    def values(points):
        dx, y = fn.batch(t, points[:, :nx], points[:, nx:])
        return np.concatenate([dx, y], axis=1)

    J, err = jacobian(values, z0, scale)
    blocks = lambda m: (m[:nx, :nx], m[:nx, nx:], m[nx:, :nx], m[nx:, nx:])  # noqa: E731
    return blocks(J), blocks(err)


def state_space(fn, t, x, u, name=None):
    """The ``control.StateSpace`` of ``fn`` linearised at ``(t, x, u)``, its states,
    inputs and outputs named as ``fn``'s."""
    ct = python_control()
    (a, b, c, d), _ = jacobians(fn, t, x, u)
    return ct.ss(a, b, c, d, states=list(fn.state_names), inputs=list(fn.input_names),
                 outputs=list(fn.output_names), name=name)


@functools.cache
def _system_class():
    ct = python_control()

    class LoopSystem(ct.NonlinearIOSystem):
        """A composed fwmav loop as a ``NonlinearIOSystem`` (``loop``: its
        :class:`~fwmav.control.points.LoopFunction`). ``linearize`` uses fwmav's
        Jacobian (central differences, a step per entry)."""

        def __init__(self, loop, name=None):
            self.loop = loop
            memo = {}

            def evaluate(t, x, u):
                key = (float(t), np.asarray(x, float).tobytes(), np.asarray(u, float).tobytes())
                if memo.get("key") != key:
                    memo["key"], memo["value"] = key, loop(t, x, u)
                return memo["value"]

            super().__init__(lambda t, x, u, params: evaluate(t, x, u)[0],
                             lambda t, x, u, params: evaluate(t, x, u)[1],
                             states=list(loop.state_names), inputs=list(loop.input_names),
                             outputs=list(loop.output_names), name=name)

        def linearize(self, x0, u0=None, t=0, params=None, eps=None, copy_names=False,
                      **kwargs):
            """The ``StateSpace`` at ``(x0, u0)`` (or an ``OperatingPoint``), with fwmav's
            Jacobian; ``eps`` is ignored (each entry has its own step), names are kept."""
            if isinstance(x0, ct.OperatingPoint):
                u0 = x0.inputs if u0 is None else u0
                x0 = x0.states
            x0 = np.broadcast_to(np.asarray(x0, float), (self.nstates,))
            u0 = np.broadcast_to(np.asarray(0.0 if u0 is None else u0, float),
                                 (self.ninputs,))
            sys = state_space(self.loop, t, x0, u0)
            return ct.ss(sys, **kwargs) if kwargs else sys

    return LoopSystem


def system(loop, name=None):
    """A :class:`~fwmav.control.points.LoopFunction` as a ``control.NonlinearIOSystem``."""
    return _system_class()(loop, name=name)
