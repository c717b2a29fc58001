"""Terms of the paper's Lyapunov analyses (Sec. IV) as plain functions on arrays.

Every function takes stacks of states (leading axis = sample) and returns one value
per sample; :mod:`fwmav.analysis.stability` assembles them into conditions and
rates. Not a hot path: NumPy, with the compiled model functions called per sample.

Non-symmetric matrices. ``M_r = I_p T``, ``Ṁ_r = I_p Ṫ``, ``K M_r⁻¹`` and
``K M_0⁻¹`` are not symmetric, so "λ_min" and "λ_max" of them (eqs. (19)–(23),
(34)–(37), (57)–(60)) are read as the extreme eigenvalues of the *symmetric part*
``sym(A) = (A + Aᵀ)/2``: the analyses only use these matrices in quadratic forms,
and ``xᵀ A x = xᵀ sym(A) x``, so ``λ_min(sym A) ‖x‖² ≤ xᵀ A x ≤ λ_max(sym A) ‖x‖²``
is exactly the bound the derivations need. Norms ``‖A‖`` (in (34)–(37), (57)–(60))
are spectral norms (largest singular value).
"""
import numpy as np

from ..controllers.nominal import nominal_coriolis_matrix, nominal_inertia_matrix
from ..vehicle.attitude import inertia_matrix
from ..vehicle.kinematics import euler_rate_matrix_dot

EYE = np.eye(3)
SINGULAR_COS = 1e-12   # |cos θ2| below which T(q_r) (det T = cos θ2) is taken as singular


def sym(a):
    """Symmetric part ``(A + Aᵀ)/2`` of a (stack of) square matrices."""
    return 0.5 * (a + np.swapaxes(a, -1, -2))


def _finite(fn, a):
    """``fn`` per matrix of the stack; ``NaN`` for matrices with non-finite entries."""
    a = np.asarray(a, dtype=float)
    ok = np.all(np.isfinite(a), axis=(-2, -1))
    out = np.asarray(fn(np.where(ok[..., None, None], a, 0.0)), dtype=float)
    return np.where(ok, out, np.nan)


def lambda_min(a):
    """Smallest eigenvalue of ``sym(A)``, per matrix of the stack."""
    return _finite(lambda m: np.linalg.eigvalsh(sym(m))[..., 0], a)


def lambda_max(a):
    """Largest eigenvalue of ``sym(A)``, per matrix of the stack."""
    return _finite(lambda m: np.linalg.eigvalsh(sym(m))[..., -1], a)


def norm2(a):
    """Spectral norm (largest singular value), per matrix of the stack."""
    return _finite(lambda m: np.linalg.norm(m, ord=2, axis=(-2, -1)), a)


def singular_states(angles):
    """Samples at which ``T(q_r)`` is singular (θ2 = ±π/2): ``M_r``, ``M_0`` not invertible."""
    return np.abs(np.cos(angles[:, 1])) < SINGULAR_COS


def safe_inverse(m, bad):
    """Inverse of each matrix of the stack; ``NaN`` where ``bad`` (singular)."""
    m = np.array(m, dtype=float)
    m[bad] = EYE
    inv = np.linalg.inv(m)
    inv[bad] = np.nan
    return inv


def plant_inertia(inertia, angles, rates):
    """``M_r = I_p T(x_r1)`` (1) and ``Ṁ_r = I_p Ṫ(x_r1, x_r2)`` per sample, shapes (N, 3, 3)."""
    inertia = np.array(inertia, dtype=float)   # writable copy: the compiled signatures in use
    m = np.array([inertia_matrix(inertia, q) for q in angles])
    mdot = np.array([inertia @ euler_rate_matrix_dot(q, dq) for q, dq in zip(angles, rates)])
    return m.reshape(-1, 3, 3), mdot.reshape(-1, 3, 3)


def nominal_inertia_stack(inertia0, angles):
    """``M_0 = Tᵀ I_0 T`` (controllers/nominal.py) per sample, shape (N, 3, 3)."""
    inertia0 = np.array(inertia0, dtype=float)
    return np.array([nominal_inertia_matrix(inertia0, q) for q in angles]).reshape(-1, 3, 3)


def coriolis_gain(inertia0, angles):
    """``κ(x_r1)`` with ``‖C_0(x_r1, v) y‖ ≤ κ ‖v‖ ‖y‖`` for all ``v``, ``y``.

    ``C_0(q, v)`` is linear in ``v``: ``C_0(q, v) = Σ_j v_j C_0(q, e_j)``, so by
    Cauchy–Schwarz ``‖C_0(q, v)‖ ≤ ‖v‖ (Σ_j ‖C_0(q, e_j)‖²)^½ =: κ ‖v‖``.
    """
    inertia0 = np.array(inertia0, dtype=float)
    out = np.empty(len(angles))
    for k, q in enumerate(angles):
        blocks = np.array([nominal_coriolis_matrix(inertia0, q, e) for e in EYE])
        out[k] = np.sqrt(np.sum(norm2(blocks) ** 2))
    return out


# --- the e_1 term of every rate -----------------------------------------------------------

def e1_rate(p, k1, shift=0.0):
    """``2λ_min(sym(P K_1) − shift·I)/λ_max(P)``: the ``e_1`` term of ρ0–ρ3.

    ``V`` weighs ``e_1`` with ``½ e_1ᵀ P e_1`` and ``V̇`` contains ``−e_1ᵀ P K_1 e_1``;
    for ``P = I`` this is the paper's ``2λ_min(K_1)`` (``2λ_min(K_1 − c_2² I)`` in (58),
    ``shift = c_2²/a``).
    """
    return 2.0 * (float(lambda_min(np.asarray(p) @ np.asarray(k1))) - shift) / float(lambda_max(p))


# --- model-based control (18): eqs. (19)-(23) -------------------------------------------

def damping_margin(k2, mdot, shift=0.5):
    """``λ_min(K_2 − ½ Ṁ_r − shift·I)``, first condition of (23) (the paper: shift = ½ = a/2)."""
    return lambda_min(k2 - 0.5 * mdot) - shift


def observer_margin(k, m_inv, shift=1.0):
    """``λ_min(K M⁻¹ − shift·I)``: second condition of (23) (``M = M_r``) and of (77)
    (``M = M_t``); the paper: shift = 1 = b/2 + 1/(2ac)."""
    return lambda_min(k @ m_inv) - shift


def rho0(e1, damping, m, observer):
    """ρ0 of (21): ``min[e1, 2 damping / λ_max(M_r), 2 observer]`` per sample.

    ``e1`` is :func:`e1_rate` (the paper: ``2λ_min(K_1)``).
    """
    return np.minimum(np.minimum(e1, 2.0 * damping / lambda_max(m)), 2.0 * observer)


# --- NN controllers (24), (46): eqs. (34)-(37), (57)-(60) -------------------------------

def young_observer_margin(k, m0_inv, psi, shift=1.0):
    """``λ_min[K M_0⁻¹ − (‖K M_0⁻¹‖²/ψ + shift) I]``: last condition of (37) and of (60)."""
    a = k @ m0_inv
    return lambda_min(a) - norm2(a) ** 2 / psi - shift


def psi_threshold(k, m0_inv, shift=1.0):
    """Smallest ψ for which :func:`young_observer_margin` is positive at every sample.

    The margin is ``λ_min(sym A) − shift − ‖A‖²/ψ`` (``A = K M_0⁻¹``), increasing in
    ψ with supremum ``λ_min(sym A) − shift``; it is positive iff
    ``ψ > ‖A‖² / (λ_min(sym A) − shift)``. Returns ``inf`` if
    ``λ_min(sym A) ≤ shift`` at some sample (then no ψ works). Since
    ``‖A‖ ≥ λ_min(sym A)`` and ``x − x²/ψ ≤ ψ/4``, the threshold is always at least
    ``4·shift``: for ψ ≤ 4 the paper's condition (shift = 1) fails whatever the gains.
    """
    a = k @ m0_inv
    lo = lambda_min(a) - shift
    if not np.all(lo > 0):
        return np.inf
    return float(np.max(norm2(a) ** 2 / lo))


def sigma_gamma(sigma, gamma):
    """``min_i σ_i / λ_max(Γ_i⁻¹) = min_i σ_i γ_i`` for ``Γ_i = γ_i I`` (last term of (35))."""
    return float(np.min(np.asarray(sigma) * np.asarray(gamma)))


def rho1(e1, damping, m0, observer, sigma, gamma):
    """ρ1 of (35), with ``λ_max(M_0)`` where (35) prints ``λ_max(M_r)`` (V1 (31) has M_0).

    ``min[e1, 2 damping/λ_max(M_0), 2·observer, min σ_iγ_i]``; ``damping`` is
    ``λ_min(K_2 − a I)`` (the paper: ``K_2 − I``).
    """
    terms = (np.full(len(m0), e1), 2.0 * damping / lambda_max(m0), 2.0 * observer,
             np.full(len(m0), sigma_gamma(sigma, gamma)))
    return np.min(np.array(terms), axis=0)


def rho2(e1, damping, m0, observer, sigma, gamma):
    """ρ2 of (58).

    ``min[e1, 2 damping/λ_max(M_0), 2·observer, min σ_iγ_i/2]`` with ``e1`` the
    paper's ``2λ_min(K_1 − c_2²I)`` and ``damping`` its ``λ_min(K_2 − 5/2 I)``.
    """
    terms = (np.full(len(m0), e1), 2.0 * damping / lambda_max(m0), 2.0 * observer,
             np.full(len(m0), 0.5 * sigma_gamma(sigma, gamma)))
    return np.min(np.array(terms), axis=0)


# --- position control (73): eqs. (74)-(77) ----------------------------------------------

def rho3(e1, damping, mass, observer):
    """ρ3 of (75): ``min[e1, 2 damping/m, 2 observer]`` (``M_t = m I``); the paper:
    ``min[2λ_min(K_3), 2λ_min(K_4 − ½I)/m, 2λ_min(K_d/m − I)]``."""
    return float(min(e1, 2.0 * damping / mass, 2.0 * observer))
