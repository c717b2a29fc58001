"""3-vectors and 3×3 matrices as tuples, for the compiled right-hand sides.

On the hot path a 3-vector is a tuple of three floats and a 3×3 matrix a tuple of
three row tuples. numba keeps such tuples in registers: building one allocates
nothing, and passing one to a function costs nothing, while every small NumPy array
costs an allocation (~30 ns) and every array passed to a compiled function that is
not inlined costs reference counting (~100 ns per call with a handful of arrays).
numba would also send ``@`` and ``np.linalg`` to BLAS/LAPACK, whose call overhead
dominates for 3×3 operands. The right-hand side reads its arrays (state, parameters)
into tuples once with :func:`load3` and :func:`load33`, computes with the functions
here and writes its result with :func:`store3`; :func:`view2` cuts tables out of
the flat parameter vector without the cost of ``reshape``.

The products sum their terms in index order, ``a[i][0] b[0] + a[i][1] b[1] +
a[i][2] b[2]``, as the earlier array versions did, so results are bit for bit the same.

Two compiler settings of the hot path:

- ``error_model="numpy"``: a division by zero gives ``inf``/NaN (which the integrators
  report as non-finite) instead of raising, which a right-hand side cannot propagate
  anyway; the raising variant made every call of a function that divides cost ~100 ns.
- ``inline="always"`` on the functions that pass arrays (views of the state and the
  parameters) between the stages of a right-hand side: numba inlines them into their
  caller, where the reference counts of those views cancel. Each view handed to a
  compiled function that is not inlined costs two atomic operations.
"""
import numpy as np
from numba import njit
from numpy.lib.stride_tricks import as_strided


@njit(cache=True, error_model="numpy")
def view2(v, offset, rows, cols):
    """``v[offset:offset + rows·cols]`` as a row-major ``(rows, cols)`` view of ``v``.

    The same as ``reshape`` for a contiguous ``v``, but numba's ``reshape`` costs some
    50 ns per call, ``as_strided`` nothing.
    """
    step = v.itemsize
    return as_strided(v[offset:offset + rows * cols], shape=(rows, cols),
                      strides=(cols * step, step))


@njit(cache=True, error_model="numpy")
def load3(v, i=0):
    """``(v[i], v[i+1], v[i+2])`` of an array (or tuple)."""
    return v[i], v[i + 1], v[i + 2]


@njit(cache=True, error_model="numpy")
def load33(v, i=0):
    """The 3×3 matrix stored row-major in ``v[i:i+9]`` of a flat array."""
    return load3(v, i), load3(v, i + 3), load3(v, i + 6)


@njit(cache=True, error_model="numpy")
def rows(a):
    """A 3×3 array as a matrix tuple."""
    return (a[0, 0], a[0, 1], a[0, 2]), (a[1, 0], a[1, 1], a[1, 2]), (a[2, 0], a[2, 1], a[2, 2])


@njit(cache=True, error_model="numpy")
def store3(out, v, i=0):
    """Write the 3-vector ``v`` into ``out[i:i+3]``; returns ``out``."""
    out[i], out[i + 1], out[i + 2] = v[0], v[1], v[2]
    return out


@njit(cache=True, error_model="numpy")
def add(a, b):
    """``a + b`` of 3-vectors."""
    return a[0] + b[0], a[1] + b[1], a[2] + b[2]


@njit(cache=True, error_model="numpy")
def sub(a, b):
    """``a − b`` of 3-vectors."""
    return a[0] - b[0], a[1] - b[1], a[2] - b[2]


@njit(cache=True, error_model="numpy")
def neg(a):
    """``−a`` of a 3-vector."""
    return -a[0], -a[1], -a[2]


@njit(cache=True, error_model="numpy")
def scale(s, a):
    """``s a`` of a scalar and a 3-vector."""
    return s * a[0], s * a[1], s * a[2]


@njit(cache=True, error_model="numpy")
def madd(a, b):
    """``a + b`` of 3×3 matrices."""
    return add(a[0], b[0]), add(a[1], b[1]), add(a[2], b[2])


@njit(cache=True, error_model="numpy")
def msub(a, b):
    """``a − b`` of 3×3 matrices."""
    return sub(a[0], b[0]), sub(a[1], b[1]), sub(a[2], b[2])


@njit(cache=True, error_model="numpy")
def transpose(a):
    """``aᵀ`` of a 3×3 matrix."""
    return ((a[0][0], a[1][0], a[2][0]), (a[0][1], a[1][1], a[2][1]),
            (a[0][2], a[1][2], a[2][2]))


@njit(cache=True, error_model="numpy")
def dot(a, b):
    """``a · b`` of 3-vectors."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(cache=True, error_model="numpy")
def mv(a, v):
    """``a v`` of a 3×3 matrix and a 3-vector."""
    return dot(a[0], v), dot(a[1], v), dot(a[2], v)


@njit(cache=True, error_model="numpy")
def mtv(a, v):
    """``aᵀ v``."""
    return mv(transpose(a), v)


@njit(cache=True, error_model="numpy")
def mm(a, b):
    """``a b`` of 3×3 matrices."""
    bt = transpose(b)
    return ((dot(a[0], bt[0]), dot(a[0], bt[1]), dot(a[0], bt[2])),
            (dot(a[1], bt[0]), dot(a[1], bt[1]), dot(a[1], bt[2])),
            (dot(a[2], bt[0]), dot(a[2], bt[1]), dot(a[2], bt[2])))


@njit(cache=True, error_model="numpy")
def mtm(a, b):
    """``aᵀ b`` of 3×3 matrices."""
    return mm(transpose(a), b)


@njit(cache=True, error_model="numpy")
def inv3(a):
    """``a⁻¹`` of a 3×3 matrix by cofactors (NaN-filled if singular)."""
    (a00, a01, a02), (a10, a11, a12), (a20, a21, a22) = a
    c00 = a11 * a22 - a12 * a21
    c01 = a12 * a20 - a10 * a22
    c02 = a10 * a21 - a11 * a20
    det = a00 * c00 + a01 * c01 + a02 * c02
    r = 1.0 / det if det != 0.0 else np.nan
    return ((c00 * r, (a02 * a21 - a01 * a22) * r, (a01 * a12 - a02 * a11) * r),
            (c01 * r, (a00 * a22 - a02 * a20) * r, (a02 * a10 - a00 * a12) * r),
            (c02 * r, (a01 * a20 - a00 * a21) * r, (a00 * a11 - a01 * a10) * r))


@njit(cache=True, error_model="numpy")
def skew(v):
    """Cross-product matrix: ``mv(skew(a), b) == a × b``."""
    return (0.0, -v[2], v[1]), (v[2], 0.0, -v[0]), (-v[1], v[0], 0.0)


@njit(cache=True, error_model="numpy")
def cross(a, b):
    """``a × b`` of 3-vectors."""
    return a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]


@njit(cache=True, error_model="numpy", inline="always")
def finite3(a):
    """True if the three entries of ``a`` are finite (neither NaN nor infinite)."""
    return np.isfinite(a[0]) and np.isfinite(a[1]) and np.isfinite(a[2])


@njit(cache=True, error_model="numpy", inline="always")
def all_finite(v):
    """True if every entry of the 1-D array ``v`` is finite."""
    for i in range(v.size):
        if not np.isfinite(v[i]):
            return False
    return True
