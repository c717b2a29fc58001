"""Sweeps: the specification (``spec``), the runner, the store of rows, the fingerprint of
their inputs, the lock and the worker processes.

``fwmav.sweep`` is also what ``fwmav sweep`` does, as a function (:func:`fwmav.api.sweep`):
the package is a module that can be called, so that ``fwmav.sweep(spec, out)`` works
whether or not this package has been imported (importing it makes ``fwmav.sweep`` this
module).
"""
import sys
import types


class _Callable(types.ModuleType):
    def __call__(self, spec, out, **options):
        """Run the sweep ``spec`` into ``out``: :func:`fwmav.api.sweep`."""
        from ..api import sweep
        return sweep(spec, out, **options)


sys.modules[__name__].__class__ = _Callable
