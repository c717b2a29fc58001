"""Gaussian radial-basis-function network and its adaptive law, eqs. (24)–(26), (47).

The network output is ``Ŵᵀ S(Z)`` with ``S_j(Z) = exp(−‖Z − c_j‖² / b²)``,
``Ŵ`` of shape (nodes, 3): column ``i`` is ``Ŵ_i`` of the paper. The adaptive law
with σ-modification is

    dŴ_i/dt = −Γ_i [S(Z) e_r2i + σ_i Ŵ_i]                     (26), (47)

with ``Γ_i = γ_i I``. Node count, centres ``c_j`` and width ``b`` are not given in
the paper; they are scenario data (see docs/paper-notes.md).
"""
import numpy as np
from numba import njit


@njit(cache=True)
def rbf_basis(z, centres, width):
    """Basis vector ``S(Z)``: ``exp(−‖Z − c_j‖²/b²)`` for each row ``c_j`` of ``centres``."""
    n = centres.shape[0]
    s = np.empty(n)
    inv_b2 = 1.0 / (width * width)
    for j in range(n):
        acc = 0.0
        for k in range(z.shape[0]):
            d = z[k] - centres[j, k]
            acc += d * d
        s[j] = np.exp(-acc * inv_b2)
    return s


@njit(cache=True)
def network_output(w, s):
    """``Ŵᵀ S(Z)``: the three outputs of the network."""
    out = np.zeros(w.shape[1])
    for j in range(w.shape[0]):
        for i in range(w.shape[1]):
            out[i] += w[j, i] * s[j]
    return out


@njit(cache=True)
def adaptive_law(s, e2, w, gamma, sigma):
    """``dŴ/dt`` of eq. (26) (or (47) with ``ê_r2``), column by column."""
    dw = np.empty_like(w)
    for i in range(w.shape[1]):
        dw[:, i] = -gamma[i] * (s * e2[i] + sigma[i] * w[:, i])
    return dw
