#!/usr/bin/env python3
"""Independent reference for the passive limit of a quarter car (c_t > 0).

Road velocity w = s z_r is white noise; r.m.s. = 2*pi*sqrt(kappa*V) * ||H||_2,
||H||_2^2 = (1/pi) int_0^inf |H(jw)|^2 dw.

Suspension force (on the body, reacting on the wheel):
    F = k_s (z_u - z_s) + u,   u = Y2(s) * s (z_u - z_s).
Q = Y2 / (1 + G Y2) with G = s((m_s+m_u)s^2 + T)/Delta0; every output is
P_zw + P_zu Q P_yw (affine in Q).  Q is expanded in a (normalised) Laguerre
basis  a/(s+a) * ((s-a)/(s+a))^k, k = 0..N-1, plus a constant; the objective is
a frequency-domain quadrature (composite Gauss-Legendre in log w plus tail
nodes), positive-realness is Re Q >= Re G |Q|^2 at sampled frequencies
(rotated second-order cones), solved with cvxpy/Clarabel.

Usage:
    python reference.py                 # all cases of the brief -> stdout JSON lines
    python reference.py --json out.json # also write the list to a file
    python reference.py --conv          # convergence table (N = 20/40/60/80)
"""
import argparse
import json
import math
import sys
import time

import numpy as np
import cvxpy as cp
from scipy.optimize import minimize_scalar

MEASURES = ("comfort", "tyre_load", "travel")


# ---------------------------------------------------------------- plant ----
class Car:
    def __init__(self, ms, mu, kt, ct, ks, kappa, V):
        self.ms, self.mu, self.kt, self.ct, self.ks = ms, mu, kt, ct, ks
        self.kappa, self.V = kappa, V
        self.rms_factor = 2.0 * math.pi * math.sqrt(kappa * V)

    def delta0(self, s):
        ms, mu, ks = self.ms, self.mu, self.ks
        T = self.kt + self.ct * s
        return ms * mu * s**4 + (ms + mu) * ks * s**2 + T * (ms * s**2 + ks)

    def G(self, s):
        T = self.kt + self.ct * s
        return s * ((self.ms + self.mu) * s**2 + T) / self.delta0(s)

    def G_real(self, w):
        """Re G(jw) in exact non-negative form: the only dissipator for a force
        between body and wheel (road fixed) is c_t, and z_u/u = -m_s s^2/Delta0,
        so Re G = c_t w^2 |z_u/u|^2 = c_t m_s^2 w^6 / |Delta0(jw)|^2."""
        return self.ct * self.ms**2 * w**6 / np.abs(self.delta0(1j * w)) ** 2

    def parts(self, s, measure):
        """Return (P_zw, P_zu, P_yw) at complex frequencies s (closed form)."""
        ms, mu, ks, kt = self.ms, self.mu, self.ks, self.kt
        T = kt + self.ct * s
        D = self.delta0(s)
        Pyw = ms * s**2 * T / D                       # v0 = s(z_u - z_s) per w
        if measure == "comfort":                      # s^2 z_s
            Pzw = s * ks * T / D
            Pzu = s**2 * (mu * s**2 + T) / D
        elif measure == "tyre_load":                  # k_t (z_u - z_r)
            Pzw = -kt * (ms * mu * s**3 + (ms + mu) * ks * s) / D
            Pzu = -kt * ms * s**2 / D
        elif measure == "travel":                     # z_s - z_u
            Pzw = -ms * s * T / D
            Pzu = ((ms + mu) * s**2 + T) / D
        else:
            raise ValueError(measure)
        return Pzw, Pzu, Pyw

    def closed_loop(self, s, Y2, measure):
        """Output per unit road velocity with suspension k_s + Y2(s) s,
        obtained by solving the 2x2 equations of motion directly (independent
        of the closed forms above).  Y2: array same shape as s."""
        ms, mu, kt, ct = self.ms, self.mu, self.kt, self.ct
        T = kt + ct * s
        K = self.ks + Y2 * s                          # total suspension impedance/s
        zr = 1.0 / s                                  # w = 1
        # [ms s^2 + K, -K; -K, mu s^2 + K + T] [zs; zu] = [0; T zr]
        a11 = ms * s**2 + K
        a12 = -K
        a22 = mu * s**2 + K + T
        det = a11 * a22 - a12 * a12
        rhs2 = T * zr
        zs = (-a12 * rhs2) / det
        zu = (a11 * rhs2) / det
        if measure == "comfort":
            return s**2 * zs
        if measure == "tyre_load":
            return kt * (zu - zr)
        if measure == "travel":
            return zs - zu
        raise ValueError(measure)


# ----------------------------------------------------------- quadrature ----
def quad_grid(wmin=1e-3, wmax=1e5, panels=1200, order=8):
    """Nodes/weights for int_0^inf f(w) dw: composite Gauss-Legendre in log w on
    [wmin, wmax]; plus a tail node at wmax with weight wmax (exact for f ~ C/w^2)
    and a low node at wmin with weight wmin/3 (exact for f ~ C w^2)."""
    x, wt = np.polynomial.legendre.leggauss(order)
    edges = np.linspace(math.log(wmin), math.log(wmax), panels + 1)
    h = np.diff(edges)
    mid = 0.5 * (edges[:-1] + edges[1:])
    t = (mid[:, None] + 0.5 * h[:, None] * x[None, :]).ravel()
    wt_t = (0.5 * h[:, None] * wt[None, :]).ravel()
    w = np.exp(t)
    weights = wt_t * w
    w = np.concatenate([[wmin], w, [wmax]])
    weights = np.concatenate([[wmin / 3.0], weights, [wmax]])
    return w, weights


def h2sq(H, weights):
    return float(np.sum(weights * np.abs(H) ** 2) / math.pi)


# ---------------------------------------------------------------- basis ----
def basis(w, a, N):
    """Columns: constant, then a/(s+a) ((s-a)/(s+a))^k, k=0..N-1, at s = j w."""
    s = 1j * w
    B = np.empty((w.size, N + 1), dtype=complex)
    B[:, 0] = 1.0
    r = (s - a) / (s + a)
    f = a / (s + a)
    for k in range(N):
        B[:, k + 1] = f
        f = f * r
    return B


# -------------------------------------------------------- spring-damper ----
def spring_damper(car, measure, qw, qwt):
    s = 1j * qw

    def rms(c):
        H = car.closed_loop(s, np.full_like(s, c), measure)
        return car.rms_factor * math.sqrt(h2sq(H, qwt))

    cs = np.logspace(0, 7, 71)
    vals = np.array([rms(c) for c in cs])
    i = int(np.argmin(vals))
    if i == 0:
        return {"c": 0.0, "rms": rms(0.0), "at_bound": "c=0 (or below 1)",
                "rms_c1": float(vals[0])}
    if i == len(cs) - 1:
        return {"c": float(cs[-1]), "rms": float(vals[-1]),
                "at_bound": "c>=1e7 (decreasing with c)"}
    res = minimize_scalar(lambda lc: rms(10 ** lc),
                          bounds=(math.log10(cs[i - 1]), math.log10(cs[i + 1])),
                          method="bounded", options={"xatol": 1e-7})
    return {"c": float(10 ** res.x), "rms": float(res.fun), "at_bound": None}


# --------------------------------------------------------------- limit -----
def solve_limit(car, measure, a, N, qw, qwt, cw, solver="CLARABEL", verbose=False):
    s_q = 1j * qw
    Pzw, Pzu, Pyw = car.parts(s_q, measure)
    g_c = car.G_real(cw)
    sQ = 1.0 / g_c.max()                     # Q = sQ * (basis @ y)
    Bq = basis(qw, a, N) * sQ
    sw = np.sqrt(qwt / math.pi)
    Mq = (Pzu * Pyw * sw)[:, None] * Bq
    A = np.vstack([Mq.real, Mq.imag])
    b = np.concatenate([(Pzw * sw).real, (Pzw * sw).imag])
    J0 = float(b @ b)
    Qm, R = np.linalg.qr(A)
    d = Qm.T @ b
    resid = float(np.sum((b - Qm @ d) ** 2))
    R, d = R / math.sqrt(J0), d / math.sqrt(J0)
    resid /= J0

    Bc = basis(cw, a, N)
    gp = g_c * sQ
    y = cp.Variable(N + 1)
    qr = Bc.real @ y
    qi = Bc.imag @ y
    sg = 2.0 * np.sqrt(gp)
    X = cp.vstack([cp.multiply(sg, qr), cp.multiply(sg, qi), 1 - qr])
    cons = [cp.SOC(1 + qr, X, axis=0)]
    prob = cp.Problem(cp.Minimize(cp.sum_squares(R @ y + d)), cons)
    t0 = time.time()
    try:
        prob.solve(solver=solver, verbose=verbose, max_iter=400,
                   tol_gap_abs=1e-8, tol_gap_rel=1e-8, tol_feas=1e-8,
                   reduced_tol_gap_abs=1e-6, reduced_tol_gap_rel=1e-6)
    except cp.error.SolverError:
        prob.solve(solver="SCS", eps=1e-7, max_iters=20000, time_limit_secs=50,
                   verbose=verbose)
    dt = time.time() - t0
    if y.value is None:
        return {"a": a, "N": N, "status": prob.status, "h2sq": math.inf,
                "rms": math.inf, "y": None, "sQ": sQ, "time": dt}
    yv = np.asarray(y.value)
    J = (float(np.sum((R @ yv + d) ** 2)) + resid) * J0
    return {"a": a, "N": N, "status": prob.status, "h2sq": J,
            "rms": car.rms_factor * math.sqrt(max(J, 0.0)), "y": yv, "sQ": sQ,
            "time": dt}


def check(car, measure, sol):
    """Rebuild Y2 = Q/(1-GQ) on a dense grid, check Re Y2 >= 0, recompute the
    r.m.s. from the closed loop with k_s + Y2 (finer quadrature grid)."""
    a, N, yv, sQ = sol["a"], sol["N"], sol["y"], sol["sQ"]
    wd = WD
    Q = sQ * (basis(wd, a, N) @ yv)
    G = car.G(1j * wd)
    Y2 = Q / (1 - G * Q)
    maxY = float(np.max(np.abs(Y2)))
    minRe = float(np.min(Y2.real))
    disc = car.G_real(wd) * np.abs(Q) ** 2 - Q.real           # <= 0 when feasible
    qw2, qwt2 = quad_grid(panels=2400, order=10)
    Q2 = sQ * (basis(qw2, a, N) @ yv)
    Y22 = Q2 / (1 - car.G(1j * qw2) * Q2)
    H = car.closed_loop(1j * qw2, Y22, measure)
    rms_y2 = car.rms_factor * math.sqrt(h2sq(H, qwt2))
    return {"minReY2_over_maxabsY2": minRe / maxY, "max_abs_Y2": maxY,
            "min_Re_Y2": minRe,
            "max_disc_violation_over_maxabsQ": float(disc.max() / np.max(np.abs(Q))),
            "Y2_at_0": float(Y2[0].real), "Y2_at_inf": float(Y2[-1].real),
            "rms_from_Y2_closed_loop": rms_y2}


def a_candidates(car):
    wb = math.sqrt(car.ks / car.ms)
    ww = math.sqrt((car.kt + car.ks) / car.mu)
    return list(np.geomspace(0.25 * wb, 2.0 * ww, 8))


WD = np.logspace(-4, 7, 200001)          # dense check grid


def solve_refined(car, measure, a, N, qw, qwt, rounds=4, tol=1e-7):
    """Solve with sampled disc constraints; then add the frequencies where the
    disc is violated on the dense grid WD (local maxima) and re-solve."""
    cw = np.unique(np.concatenate([
        np.logspace(-4, 7, 2500),
        a * np.tan(0.5 * np.linspace(0, math.pi, 602)[1:-1])]))
    gd = car.G_real(WD)
    Bd = basis(WD, a, N)
    for it in range(rounds + 1):
        sol = solve_limit(car, measure, a, N, qw, qwt, cw)
        if sol["y"] is None or sol["status"] not in ("optimal", "optimal_inaccurate"):
            break
        Q = sol["sQ"] * (Bd @ sol["y"])
        viol = (gd * np.abs(Q) ** 2 - Q.real) / np.max(np.abs(Q))
        sol["max_viol_rel"] = float(viol.max())
        sol["n_constraint_freqs"] = int(cw.size)
        sol["refine_rounds"] = it
        if viol.max() <= tol or it == rounds:
            break
        # local maxima of the violation above tol, plus their neighbours
        bad = np.where((viol > tol) & (viol >= np.roll(viol, 1)) & (viol >= np.roll(viol, -1)))[0]
        bad = bad[np.argsort(-viol[bad])][:400]
        idx = np.unique(np.clip(np.concatenate([bad - 2, bad, bad + 2]), 0, WD.size - 1))
        cw = np.unique(np.concatenate([cw, WD[idx]]))
    return sol


def best_over_a(car, measure, N, qw, qwt, cands):
    """Scan the Laguerre pole a over cands (1 refinement round each), then
    re-solve the best a with full constraint refinement."""
    best = None
    tried = []
    for a in cands:
        sol = solve_refined(car, measure, a, N, qw, qwt, rounds=1)
        tried.append({"a": a, "rms": sol["rms"], "status": sol["status"],
                      "max_viol_rel": sol.get("max_viol_rel"),
                      "refine_rounds": sol.get("refine_rounds")})
        if sol["status"] in ("optimal", "optimal_inaccurate") and (
                best is None or sol["rms"] < best["rms"]):
            best = sol
    best = solve_refined(car, measure, best["a"], N, qw, qwt, rounds=5)
    return best, tried


CASES = [
    ("A", dict(ms=118, mu=30, kt=200000, ct=2000, ks=100000, kappa=5e-7, V=25),
     ("comfort", "tyre_load", "travel")),
    ("B", dict(ms=250, mu=35, kt=150000, ct=1500, ks=50000, kappa=5e-7, V=25),
     ("comfort", "tyre_load", "travel")),
    ("C", dict(ms=400, mu=45, kt=250000, ct=500, ks=40000, kappa=5e-7, V=20),
     ("comfort", "tyre_load")),
]


def run_case(name, p, measure, Ns=(20, 40, 60, 80), quiet=False):
    car = Car(**p)
    qw, qwt = quad_grid()
    sd = spring_damper(car, measure, qw, qwt)
    passive0 = car.rms_factor * math.sqrt(h2sq(car.closed_loop(1j * qw, 0 * qw, measure), qwt))
    cands = a_candidates(car)
    conv = {}
    best = None
    tried_last = None
    for N in Ns:
        # full a-grid for small N; for N > 40 only the 3 best a of the previous N
        sol, tried = best_over_a(car, measure, N, qw, qwt, cands)
        if N >= 40:
            cands = [t["a"] for t in sorted(tried, key=lambda t: t["rms"])[:3]]
        conv[str(N)] = {"rms": sol["rms"], "a": sol["a"], "status": sol["status"],
                        "max_viol_rel": sol.get("max_viol_rel")}
        best, tried_last = sol, tried
        if not quiet:
            print(f"  [{name} {measure}] N={N} a={sol['a']:.3g} rms={sol['rms']:.6g} "
                  f"t={sol['time']:.1f}s", file=sys.stderr)
    chk = check(car, measure, best)
    out = {"case": name, **p, "measure": measure, "rms_factor": car.rms_factor,
           "rms_Y2_zero": passive0,
           "spring_damper": sd,
           "limit_rms": best["rms"], "basis_laguerre_terms": best["N"],
           "basis_size_incl_constant": best["N"] + 1, "laguerre_pole_a": best["a"],
           "solver_status": best["status"], "solve_time_s": best["time"],
           "n_constraint_freqs": best.get("n_constraint_freqs"),
           "refine_rounds": best.get("refine_rounds"),
           "a_tried_at_final_N": tried_last,
           "convergence": conv, "check": chk,
           "Q_coeffs": (best["y"] * best["sQ"]).tolist()}
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--json", help="write list of results to this file")
    ap.add_argument("--case", help="only this case letter")
    args = ap.parse_args()
    results = []
    for name, p, measures in CASES:
        if args.case and args.case != name:
            continue
        for m in measures:
            r = run_case(name, p, m)
            print(json.dumps(r), flush=True)
            results.append(r)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()
