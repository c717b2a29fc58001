"""The integrators and the result object.

The integrators take the right-hand side as a first-class function (a ``numba.cfunc``
of :data:`fwmav.engine.common.RHS_SIGNATURE`). numba calls that feature experimental
and warns each time it compiles a caller; fwmav depends on it by design (its use is
covered by ``tests/engine``), so the warning is silenced here, for that message only.
"""
import warnings

from numba.core.errors import NumbaExperimentalFeatureWarning

warnings.filterwarnings("ignore", message="First-class function type feature is experimental",
                        category=NumbaExperimentalFeatureWarning)
