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


@njit(cache=True, error_model="numpy")
def rbf_basis_into(z, centres, width, out):
    """Basis vector ``S(Z)`` into ``out`` (nodes,); ``z`` an array or a tuple."""
    inv_b2 = 1.0 / (width * width)
    for j in range(centres.shape[0]):
        acc = 0.0
        for k in range(len(z)):
            d = z[k] - centres[j, k]
            acc += d * d
        out[j] = np.exp(-acc * inv_b2)
    return out


@njit(cache=True, error_model="numpy")
def network_output_t(w, s):
    """``Ŵᵀ S(Z)`` of a network with three outputs (``w`` of shape (nodes, 3)) as a tuple."""
    a0 = a1 = a2 = 0.0
    for j in range(w.shape[0]):
        a0 += w[j, 0] * s[j]
        a1 += w[j, 1] * s[j]
        a2 += w[j, 2] * s[j]
    return a0, a1, a2


@njit(cache=True, error_model="numpy")
def adaptive_law_into(s, e2, w, gamma, sigma, out):
    """``dŴ/dt`` of eq. (26) (or (47) with ``ê_r2``) into ``out`` (nodes, 3)."""
    for i in range(w.shape[1]):
        g, e, sg = gamma[i], e2[i], sigma[i]
        for j in range(w.shape[0]):
            out[j, i] = -g * (s[j] * e + sg * w[j, i])
    return out


@njit(cache=True, error_model="numpy")
def rbf_basis(z, centres, width):
    """Basis vector ``S(Z)``: ``exp(−‖Z − c_j‖²/b²)`` for each row ``c_j`` of ``centres``."""
    return rbf_basis_into(z, centres, width, np.empty(centres.shape[0]))


@njit(cache=True, error_model="numpy")
def network_output(w, s):
    """``Ŵᵀ S(Z)``: the three outputs of the network."""
    out = np.zeros(w.shape[1])
    for j in range(w.shape[0]):
        for i in range(w.shape[1]):
            out[i] += w[j, i] * s[j]
    return out


@njit(cache=True, error_model="numpy")
def adaptive_law(s, e2, w, gamma, sigma):
    """``dŴ/dt`` of eq. (26) (or (47) with ``ê_r2``), column by column."""
    return adaptive_law_into(s, e2, w, gamma, sigma, np.empty_like(w))


def rbf_centres(nodes, centre_range):
    """Centres evenly spaced on the diagonal of the box ``centre_range``¹², shape (nodes, 12).

    The paper does not give them (docs/paper-notes.md).
    """
    lo, hi = (float(c) for c in centre_range)
    line = np.linspace(lo, hi, nodes) if nodes > 1 else np.array([0.5 * (lo + hi)])
    return np.repeat(line[:, None], 12, axis=1)
