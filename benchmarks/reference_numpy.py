"""A plain reference implementation of the paper's closed loops, written the way most users would.

NumPy right-hand side (``np.linalg.solve``, ``np.cross``, matrix products) integrated with
``scipy.integrate.solve_ivp(method="Radau")`` and its finite-difference Jacobian. It shares no code
with fwmav's compiled core (only the data: scenario and vehicle files through fwmav's loaders and
the parameter choices of docs/paper-notes.md), so it doubles as an independent check of the
equations: ``tests/closed_loop/test_reference.py`` compares the two right-hand sides.
"""
from types import SimpleNamespace

import numpy as np
from scipy.integrate import solve_ivp


def T(q):
    s1, c1, s2, c2 = np.sin(q[0]), np.cos(q[0]), np.sin(q[1]), np.cos(q[1])
    return np.array([[1, 0, -s2], [0, c1, c2 * s1], [0, -s1, c2 * c1]])


def Tdot(q, dq):
    s1, c1, s2, c2 = np.sin(q[0]), np.cos(q[0]), np.sin(q[1]), np.cos(q[1])
    return np.array([[0, 0, -c2 * dq[1]],
                     [0, -s1 * dq[0], -s2 * s1 * dq[1] + c2 * c1 * dq[0]],
                     [0, -c1 * dq[0], -s2 * c1 * dq[1] - c2 * s1 * dq[0]]])


def R_BI(q):
    s1, c1, s2, c2, s3, c3 = (np.sin(q[0]), np.cos(q[0]), np.sin(q[1]), np.cos(q[1]),
                              np.sin(q[2]), np.cos(q[2]))
    rx = np.array([[1, 0, 0], [0, c1, s1], [0, -s1, c1]])
    ry = np.array([[c2, 0, -s2], [0, 1, 0], [s2, 0, c2]])
    rz = np.array([[c3, s3, 0], [-s3, c3, 0], [0, 0, 1]])
    return rx @ ry @ rz


def skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


class Reference:
    """The closed loop of one scenario on one vehicle as a NumPy right-hand side."""

    def __init__(self, scenario, vehicle, run=None, nominal=None):
        if run is None:
            from fwmav.simulation import build_run
            run = build_run(scenario, vehicle)   # only for x0
        if nominal is None:                      # the NN controllers' I_0 and the HGO's ε, λ
            from fwmav.scenarios.controller_model import high_gain_epsilon, nominal_inertia
            nn = scenario.network is not None
            nominal = (nominal_inertia(scenario, vehicle) if nn else np.eye(3),
                       high_gain_epsilon(scenario, vehicle)
                       if scenario.attitude_controller == "nn-output-feedback" else 1.0,
                       scenario.hgo_lambda)
        self.run, self.sc, self.v = run, scenario, vehicle
        g, gp = scenario.attitude_gains, scenario.position_gains
        self.kind = scenario.attitude_controller
        self.k1 = g["Kp"] if self.kind == "pd" else g["K1"]
        self.k2 = g["Kd"] if self.kind == "pd" else g["K2"]
        self.k = None if self.kind == "pd" else g["observer_gain"]
        self.k3, self.k4, self.kd = gp["K3"], gp["K4"], gp["observer_gain"]
        self.i0, self.eps, self.lam = nominal
        if scenario.network is not None:
            self.centres, self.width = scenario.network.centres(), scenario.network.width
            self.gamma, self.sigma = scenario.network.gamma, scenario.network.sigma

    def to_arrays(self):
        """Everything :meth:`from_arrays` needs, as plain arrays (for ``np.savez``)."""
        sc, v, net = self.sc, self.v, self.sc.network
        out = dict(kind=self.kind, reference=sc.reference, disturbance=sc.disturbance,
                   gains=np.stack([self.k1, self.k2, np.eye(3) if self.k is None else self.k,
                                   self.k3, self.k4, self.kd]),
                   inertia=v.inertia, mass=v.mass, gravity=v.gravity, x0=self.run.x0,
                   t=self.run.t, i0=self.i0, eps=self.eps, lam=self.lam)
        if net is not None:
            out.update(centres=net.centres(), width=net.width, gamma=net.gamma,
                       sigma=net.sigma)
        return out

    @classmethod
    def from_arrays(cls, a):
        """The reference rebuilt from :meth:`to_arrays`, without importing fwmav."""
        g = a["gains"]
        kind = str(a["kind"])
        gains = {"Kp": g[0], "Kd": g[1]} if kind == "pd" else \
            {"K1": g[0], "K2": g[1], "observer_gain": g[2]}
        network = None if "centres" not in a else SimpleNamespace(
            centres=lambda: a["centres"], width=float(a["width"]), gamma=a["gamma"],
            sigma=a["sigma"])
        sc = SimpleNamespace(attitude_controller=kind, attitude_gains=gains,
                             position_gains={"K3": g[3], "K4": g[4], "observer_gain": g[5]},
                             reference=a["reference"], disturbance=a["disturbance"],
                             network=network)
        v = SimpleNamespace(inertia=a["inertia"], mass=float(a["mass"]),
                            gravity=float(a["gravity"]))
        return cls(sc, v, SimpleNamespace(x0=a["x0"], t=a["t"]),
                   (a["i0"], float(a["eps"]), float(a["lam"])))

    def ref(self, t):
        a, w, ph, c = self.sc.reference
        return c + a * np.sin(w * t + ph), a * w * np.cos(w * t + ph), -a * w**2 * np.sin(w * t + ph)

    def rhs(self, t, x):
        ip, m, grav = self.v.inertia, self.v.mass, self.v.gravity
        q, dq, qt, dqt = x[0:3], x[3:6], x[6:9], x[9:12]
        r, dr, ddr = self.ref(t)
        a, w, ph, c = self.sc.disturbance
        d = c + a * np.sin(w * t + ph)
        dx = np.zeros_like(x)
        # attitude
        if self.kind == "pd":
            u = -self.k1 @ (q - r[:3]) - self.k2 @ (dq - dr[:3])
        else:
            rate = dq
            if self.kind == "nn-output-feedback":
                pi1, rate = x[18:21], x[21:24]
            e1 = q - r[:3]
            alpha = dr[:3] - self.k1 @ e1
            e2 = rate - alpha
            dalpha = ddr[:3] - self.k1 @ (rate - dr[:3])
            d_hat = x[15:18] + self.k @ e2
            if self.kind == "model-based":
                M = ip @ T(q)
                Cx = ip @ Tdot(q, dq) @ dq + np.cross(T(q) @ dq, ip @ (T(q) @ dq))
                u = -e1 - self.k2 @ e2 - d_hat + Cx + M @ dalpha
                dx[15:18] = -self.k @ np.linalg.solve(M, u - Cx + d_hat) + self.k @ dalpha
            else:
                t_ = T(q)
                M0 = t_.T @ self.i0 @ t_
                C0 = t_.T @ self.i0 @ Tdot(q, rate) - t_.T @ skew(self.i0 @ (t_ @ rate)) @ t_
                de2 = -np.linalg.solve(M0, e1 + (self.k2 + C0) @ e2)
                z = np.concatenate([q, rate, de2, dalpha])
                S = np.exp(-np.sum((z - self.centres) ** 2, axis=1) / self.width**2)
                off = 24 if self.kind == "nn-output-feedback" else 18
                W = x[off:].reshape(-1, 3)
                u = -e1 - self.k2 @ e2 - d_hat + C0 @ alpha + W.T @ S
                dx[off:] = (-self.gamma * (np.outer(S, e2) + self.sigma * W)).ravel()
                dx[15:18] = -self.k @ np.linalg.solve(M0, u - C0 @ rate + d_hat)
                if self.kind == "nn-output-feedback":
                    dx[18:21] = rate
                    dx[21:24] = (q - pi1 - self.lam * self.eps * rate) / self.eps**2
        M = ip @ T(q)
        Cq = ip @ Tdot(q, dq) @ dq + np.cross(T(q) @ dq, ip @ (T(q) @ dq))
        dx[0:3] = dq
        dx[3:6] = np.linalg.solve(M, u - Cq + d[:3])
        # position
        e1 = qt - r[3:]
        alpha = dr[3:] - self.k3 @ e1
        e2 = dqt - alpha
        dalpha = ddr[3:] - self.k3 @ (dqt - dr[3:])
        d_hat = x[12:15] + self.kd @ e2
        G = np.array([0, 0, -m * grav])
        R_IB = R_BI(q).T
        ut = np.linalg.solve(R_IB, -e1 - self.k4 @ e2 - d_hat + G + m * dalpha)
        dx[12:15] = -self.kd @ ((R_IB @ ut + d_hat - G) / m) + self.kd @ dalpha
        dx[6:9] = dqt
        dx[9:12] = (R_IB @ ut + d[3:] - G) / m
        return dx

    def solve(self, rtol, atol_per_rtol=1e-3, t_eval=None):
        t_eval = self.run.t if t_eval is None else t_eval
        return solve_ivp(self.rhs, (t_eval[0], t_eval[-1]), self.run.x0, method="Radau",
                         t_eval=t_eval, rtol=rtol, atol=rtol * atol_per_rtol)


def main(argv=None):
    """``python reference_numpy.py RUN.npz OUT.csv RTOL``: one whole reference process.

    Loads a run saved with :meth:`Reference.to_arrays`, integrates it and writes the states
    at the output times as CSV, importing only NumPy and SciPy (``benchmarks/bench_startup.py``).
    """
    import sys
    arrays_path, out, rtol = (argv or sys.argv[1:])[:3]
    with np.load(arrays_path) as f:
        ref = Reference.from_arrays({k: f[k] for k in f.files})
    sol = ref.solve(float(rtol))
    np.savetxt(out, np.column_stack([sol.t, sol.y.T]), delimiter=",", fmt="%.17g")
    assert "numba" not in sys.modules and "fwmav" not in sys.modules, "reference imported fwmav"
    return 0 if sol.success else 1


if __name__ == "__main__":
    raise SystemExit(main())
