"""isd against python-control and scipy, side by side, on the same designs.

Run from the repository root (what `just compare` does):

    cargo build --release -p isd-compare
    python3 -m venv bench/compare/.venv
    bench/compare/.venv/bin/pip install -r bench/compare/requirements.txt
    bench/compare/.venv/bin/python bench/compare/compare.py

It writes BENCHMARKS.md: per task, the largest relative difference between
the two sides; the median time per item of isd's library call and of isd's
whole command (process start, spec parsing and the output file included);
the peer's time used the way its documentation recommends (vectorised where
it can be) and, where users also call it so, per call; and both ratios:
library to library, and isd's whole command against the peer's computation
alone. With the machine, the versions and the date.
"""

import datetime
import json
import os
import platform
import subprocess
import sys
import tempfile
import time

import control as ct
import numpy as np
import scipy
import scipy.optimize

# Smith & Wang (2004)'s quarter car: no tyre damping, so every measure is finite.
VEHICLE = (250.0, 35.0, 150e3, 0.0)
ROAD = (5e-7, 25.0)
RNG = np.random.default_rng(20261213)
N_DESIGNS = 400


def state_space(k, c, b, output):
    """The quarter car in coordinates relative to the road, road velocity in."""
    ms, mu, kt, ctd = VEHICLE
    M = np.array([[ms + b, -b], [-b, mu + b]])
    Mi = np.linalg.inv(M)
    K = np.array([[k, -k], [-k, k + kt]])
    C = np.array([[c, -c], [-c, c + ctd]])
    A = np.zeros((4, 4))
    A[0:2, 2:4] = np.eye(2)
    A[2:4, 0:2] = -Mi @ K
    A[2:4, 2:4] = -Mi @ C
    B = np.zeros((4, 1))
    B[0:2, 0] = -1.0
    B[2:4, 0] = Mi @ np.array([0.0, ctd])
    if output == "comfort":  # body acceleration
        Cm, D = A[2:3, :], B[2:3, :]
    elif output == "tyre_load":
        Cm, D = np.array([[0.0, kt, 0.0, 0.0]]), np.zeros((1, 1))
    else:  # travel
        Cm, D = np.array([[1.0, -1.0, 0.0, 0.0]]), np.zeros((1, 1))
    return ct.ss(A, B, Cm, D)


def rms_factor():
    return 2.0 * np.pi * np.sqrt(ROAD[0] * ROAD[1])


def measures(k, c, b):
    return [rms_factor() * ct.norm(state_space(k, c, b, o), 2) for o in ("comfort", "tyre_load", "travel")]


def displacement_system(k, c, b):
    """Absolute coordinates, road displacement in (no tyre damping): outputs
    body and wheel displacement and acceleration."""
    ms, mu, kt, _ = VEHICLE
    M = np.array([[ms + b, -b], [-b, mu + b]])
    Mi = np.linalg.inv(M)
    K = np.array([[k, -k], [-k, k + kt]])
    C = np.array([[c, -c], [-c, c]])
    F = np.array([0.0, kt])
    A = np.zeros((4, 4))
    A[0:2, 2:4] = np.eye(2)
    A[2:4, 0:2] = -Mi @ K
    A[2:4, 2:4] = -Mi @ C
    B = np.zeros((4, 1))
    B[2:4, 0] = Mi @ F
    Cm = np.vstack([[1, 0, 0, 0], A[2], [0, 1, 0, 0], A[3]])
    D = np.vstack([[0.0], B[2], [0.0], B[3]])
    return ct.ss(A, B, Cm, D)


def wk():
    """ISO 2631-1 Wk as isd builds it (crates/isd-tf/src/iso.rs): band limits,
    acceleration-velocity transition and upward step, in series."""
    w = lambda f: 2 * np.pi * f
    w1, w2, w3, w4, w5, w6 = w(0.4), w(100.0), w(12.5), w(12.5), w(2.37), w(3.35)
    q1, q4, q5, q6 = 1 / np.sqrt(2), 0.63, 0.91, 0.91
    quad = lambda w, q: [1.0, w / q, w * w]  # descending
    high = ct.tf([1.0, 0.0, 0.0], quad(w1, q1))
    low = ct.tf([w2 * w2], quad(w2, q1))
    transition = ct.tf([1 / w3, 1.0], [1 / (w4 * w4), 1 / (q4 * w4), 1.0])
    step = ct.tf(quad(w5, q5), quad(w6, q6))
    return high * low * transition * step


def bode_systems(k, c, b):
    """Body acceleration, suspension travel and tyre load per road
    displacement, as transfer functions (python-control evaluates these
    vectorised over a frequency array; a state-space model is solved per
    frequency)."""
    s = ct.tf("s")
    return [ct.minreal(ct.tf(state_space(k, c, b, o)) * s, verbose=False) for o in ("comfort", "travel", "tyre_load")]


def layout_comfort_tf(k, b, k2, c):
    """Body acceleration per road velocity with the isd layout, spring k ∥
    (inerter b in series with spring k2 ∥ damper c), from its dynamic
    stiffness K(s) = P/Q: T = s·k_t·P·Q / ((m_s s² Q + P)(m_u s² Q + P + k_t Q) − P²)."""
    ms, mu, kt, _ = VEHICLE
    P_ = np.polynomial.polynomial
    # series of inerter (b s²) and spring ∥ damper (k2 + c s): K = b s² (k2 + c s) / (b s² + k2 + c s), plus k
    num = P_.polyadd(P_.polymul([0, 0, b], [k2, c]), P_.polymul([k], [k2, c, b]))
    den = np.array([k2, c, b])
    s2 = [0, 0, 1]
    body = P_.polyadd(P_.polymul(P_.polymul([ms], s2), den), num)
    wheel = P_.polyadd(P_.polyadd(P_.polymul(P_.polymul([mu], s2), den), num), P_.polymul([kt], den))
    delta = P_.polysub(P_.polymul(body, wheel), P_.polymul(num, num))
    top = P_.polymul([0, kt], P_.polymul(num, den))
    return ct.minreal(ct.tf(top[::-1], delta[::-1]), verbose=False)


def spec(path, designs):
    """A spec of these designs on the comparison's vehicle and road."""
    ms, mu, kt, ctd = VEHICLE
    json.dump({
        "name": "compare",
        "vehicle": {"sprung_mass": ms, "unsprung_mass": mu, "tyre_stiffness": kt, "tyre_damping": ctd},
        "designs": [{"name": f"d{i}", "spring": k, "damper": c, **({"inerter": {"inertance": b}} if b > 0 else {})}
                    for i, (k, c, b) in enumerate(designs)],
        "road": {"roughness": ROAD[0], "speed": ROAD[1]},
        "step": {"height": 0.05, "duration": 3.0, "rise_time": 0.0},
    }, open(path, "w"))
    return path


def command(args, out=None, reps=3):
    """Median wall time of the whole `isd` command (stdout to `out`)."""
    times = []
    for _ in range(reps):
        with open(out or os.devnull, "w") as sink:
            t0 = time.perf_counter()
            subprocess.run(["target/release/isd", *args], stdout=sink, stderr=subprocess.DEVNULL, check=True)
            times.append(time.perf_counter() - t0)
    return float(np.median(times))


def multistart(f, lo, hi, starts):
    """scipy's L-BFGS-B from each start on f(*x) over the box [lo, hi], the
    variables scaled to [0, 1]: the best result (x in physical units), every
    start's value, and the number of evaluations."""
    evals = [0]

    def scaled(u):
        evals[0] += 1
        return f(*(lo + u * (hi - lo)))

    best, found = None, []
    for s0 in starts:
        r = scipy.optimize.minimize(scaled, s0, method="L-BFGS-B", bounds=[(0, 1)] * len(lo))
        found.append(float(r.fun))
        if best is None or r.fun < best.fun:
            best = r
    best.x = lo + best.x * (hi - lo)
    return best, found, evals[0]


def timed(f, reps=3):
    best = []
    for _ in range(reps):
        t0 = time.perf_counter()
        out = f()
        best.append(time.perf_counter() - t0)
    return out, float(np.median(best))


def rel(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300)))


def main():
    designs = np.column_stack([
        RNG.uniform(1e4, 1.2e5, N_DESIGNS),
        RNG.uniform(500.0, 5000.0, N_DESIGNS),
        RNG.uniform(0.0, 300.0, N_DESIGNS),
    ])
    designs[0] = [50e3, 2000.0, 0.0]
    freqs = list(np.logspace(-1, 2, 1000))
    step = (0.05, 3.0)
    pitches = list(np.linspace(0.005, 0.04, 20))
    masses = list(np.linspace(0.1, 3.0, 20))
    radius = 0.059
    bode_grid = (0.1, 100.0, 1_000_000, 1000)
    job = {
        "vehicle": VEHICLE, "road": ROAD, "designs": designs.tolist(), "frequencies": freqs,
        "step": step, "sweep": [pitches, masses, radius], "optimise": [[500.0, 5000.0], [0.0, 250.0]],
        "bode": bode_grid,
        "layout": [[5.0, 600.0], [2000.0, 200000.0], [300.0, 12000.0]],
        "layout_static": [10000.0, 120000.0],
    }
    out = subprocess.run(["target/release/isd-compare"], input=json.dumps(job), capture_output=True, text=True, check=True)
    isd = json.loads(out.stdout)
    scratch = tempfile.mkdtemp()
    many = spec(os.path.join(scratch, "many.json"), designs)
    three = spec(os.path.join(scratch, "three.json"), designs[:3])
    one = spec(os.path.join(scratch, "one.json"), designs[:1])
    # (task, difference, isd library, isd command, peer as documented, peer per call, peer's method)
    rows = []

    # H2: three measures per design. python-control has no vectorised norm: one call per system.
    py, t_py = timed(lambda: [measures(*d) for d in designs[:100]], reps=5)
    t_py /= 100
    t_cmd = command(["norms", many, "--json"]) / N_DESIGNS
    ours = np.array(isd["h2"]["values"][:100], float)
    rows.append(("three r.m.s. (H2) measures, per design, from its parameters (the seed layout's closed form)", rel(ours, py),
                 isd["h2"]["seconds_per_design"], t_cmd, t_py, None,
                 f"`norm(sys, 2)` per system, ×3 (no vectorised form); isd's command: `isd norms --json` of {N_DESIGNS} designs"))
    ours = np.array(isd["h2_general"]["values"][:100], float)
    rows.append(("the same by the general path of every network (polynomial algebra, H2 solver)", rel(ours, py),
                 isd["h2_general"]["seconds_per_design"], t_cmd, t_py, None, "as above (the command takes this path)"))
    ours = np.array(isd["h2_compiled"]["values"][:100], float)
    rows.append(("the same, compiled once as exact rational functions of (k, c, b)", rel(ours, py),
                 isd["h2_compiled"]["seconds_per_design"], None, t_py, None, "as above"))

    # From Python: the isd package's norms_grid over numpy arrays (pip install ./crates/isd-py into
    # this environment), 10⁶ designs; it computes the ISO 2631 comfort too, which the peer's row does not.
    try:
        import isd as isd_py
    except ImportError:
        isd_py = None
    if isd_py is not None:
        vehicle = dict(zip(("sprung_mass", "unsprung_mass", "tyre_stiffness", "tyre_damping"), VEHICLE))
        road = {"roughness": ROAD[0], "speed": ROAD[1]}
        n = 1_000_000
        grid = [RNG.uniform(1e4, 1.2e5, n), RNG.uniform(500.0, 5000.0, n), RNG.uniform(0.0, 300.0, n)]
        plain = ("comfort", "tyre_load", "travel")
        _, t_grid = timed(lambda: isd_py.norms_grid(vehicle, *grid, road=road, measures=plain), reps=5)
        _, t_four = timed(lambda: isd_py.norms_grid(vehicle, *grid, road=road), reps=3)
        first = isd_py.norms_grid(vehicle, designs[:100, 0], designs[:100, 1], designs[:100, 2], road=road)
        ours = np.column_stack([np.ma.getdata(first[m]) for m in plain])
        rows.append(("from Python: `isd.norms_grid` over numpy arrays of 10⁶ designs, per design",
                     rel(ours, py), t_grid / n, None, t_py, None,
                     f"as above; isd: {t_grid:.2f} s for the 10⁶ designs ({t_four:.2f} s with the ISO 2631 comfort too), "
                     "numpy in and out, GIL released"))

    # Frequency response: magnitude (dB) and unwrapped phase (deg) of three outputs of three designs
    # on 10⁶ frequencies. python-control's recommended form: `frequency_response` over a numpy array.
    fmin, fmax, n, every = bode_grid
    f = np.exp(np.log(fmin) + (np.log(fmax) - np.log(fmin)) * np.arange(n) / (n - 1))
    w = 2 * np.pi * f
    systems = [bode_systems(*d) for d in designs[:3]]

    def py_bode():
        res = []
        for sys3 in systems:
            per = []
            for g in sys3:
                h = np.squeeze(ct.frequency_response(g, w).complex)
                per.append((20 * np.log10(np.abs(h)), np.degrees(np.unwrap(np.angle(h)))))
            res.append(per)
        return res

    bode_py, t_vec = timed(py_bode, reps=3)
    t_vec /= 9 * n
    diff = 0.0
    for j in range(3):
        for o in range(3):
            ours = np.array(isd["bode"]["values"][j][o])
            db, deg = bode_py[j][o][0][::every], bode_py[j][o][1][::every]
            wrapped = np.abs(((ours[:, 1] - deg + 180) % 360) - 180) / 180
            diff = max(diff, rel(ours[:, 0], db), float(np.max(wrapped)))
    sys_v = state_space(*designs[0], "comfort")
    pts = w[:: n // 1000]
    _, t_call = timed(lambda: [sys_v(1j * x) for x in pts], reps=3)
    t_call /= len(pts)
    t_cmd = command(["bode", three, "--csv", "--points", str(n), "--outputs", "sprung_acceleration,suspension_travel,tyre_load"],
                    out=os.path.join(scratch, "bode.csv")) / (9 * n)
    rows.append(("frequency response: dB and phase, per frequency and output (3 designs × 3 outputs × 10⁶ frequencies)", diff,
                 isd["bode"]["seconds_per_point_output"], t_cmd, t_vec, t_call,
                 "`frequency_response(tf, omega)` on a numpy array, `20·log10|H|` and `unwrap(angle)` in numpy; per call: "
                 "`sys(jω)` of the state-space model in a Python loop; isd's command: `isd bode --csv` of those three outputs into a file, "
                 "the phase continuous (isd's library: wrapped)"))

    # Step response peaks: python-control per system on a fine grid (30 001 points over the window).
    t = np.linspace(0.0, step[1], 30001)

    def py_peaks(d):
        r = ct.step_response(displacement_system(*d), T=t)
        y = np.squeeze(r.outputs) * step[0]
        return np.max(np.abs(y), axis=1)

    pk, t_py = timed(lambda: [py_peaks(d) for d in designs[:20]], reps=1)
    t_py /= 20
    twenty = spec(os.path.join(scratch, "twenty.json"), designs[:20])
    t_cmd = command(["step", twenty, "--json"]) / 20
    ours = np.array(isd["step"]["values"], float)
    rows.append(("step response and its four peaks, per design", rel(ours, pk), isd["step"]["seconds_per_design"], t_cmd, t_py, None,
                 "`step_response` per system on 30 001 points, peaks of the samples; isd's command: `isd step --json` of 20 designs"))

    # Any road: a 10⁵-point ISO 8608 class C realisation (seed 3) under one design, the road linear
    # between its points on both sides: `isd simulate` (exact recurrence of the modal form) against
    # python-control's `forced_response` and scipy's `lsim(interp=True)` (first-order hold).
    import scipy.signal
    one_spec = spec(os.path.join(scratch, "simulate.json"), designs[1:2])
    road_csv = os.path.join(scratch, "road.csv")
    sim = subprocess.run(["target/release/isd", "simulate", one_spec, "--road", "iso8608:C", "--length", "5000",
                          "--spacing", "0.05", "--seed", "3", "--save-road", road_csv, "--csv"],
                         capture_output=True, text=True, check=True).stdout.splitlines()
    header = sim[0].split(",")
    table = np.array([[float(v) for v in line.split(",")[1:]] for line in sim[1:]])
    col = {name: table[:, i - 1] for i, name in enumerate(header) if i > 0}
    T, U = col["time"], col["road"]
    n_road = len(T)
    ours = np.vstack([col[o] for o in ("sprung_displacement", "sprung_acceleration", "unsprung_displacement", "unsprung_acceleration")])
    sys_sim = displacement_system(*designs[1])
    fr, t_fr = timed(lambda: np.squeeze(ct.forced_response(sys_sim, T=T, U=U).outputs), reps=3)
    A, B, C, D = (np.asarray(m) for m in (sys_sim.A, sys_sim.B, sys_sim.C, sys_sim.D))
    ls, t_ls = timed(lambda: scipy.signal.lsim((A, B, C, D), U, T, interp=True)[1].T, reps=3)
    spread = lambda theirs: float(max(np.max(np.abs(o - t)) / np.max(np.abs(t)) for o, t in zip(ours, theirs)))
    t_cmd = command(["simulate", one_spec, "--road", road_csv, "--csv"]) / n_road
    t_lib = None
    if isd_py is not None:
        car = isd_py.load(one_spec)
        _, t_lib = timed(lambda: car.simulate(U, time=T), reps=3)
        t_lib /= n_road
    rows.append((f"response to a road profile ({n_road:,} points of an ISO 8608 class C realisation), per point and design",
                 spread(ls), t_lib, t_cmd, t_fr / n_road, t_ls / n_road,
                 f"`forced_response(sys, T, U)` (the road linear between points; agreement {spread(fr):.1e}); per call: "
                 f"scipy `lsim(…, interp=True)` (first-order hold, the agreement shown); isd's command: `isd simulate --csv` "
                 "reading the same profile, four of its outputs compared; isd library: `Model.simulate` from Python (six outputs)"))

    # Pitch × mass sweep: python-control `norm` over a 20 × 20 grid; isd's command on 1000 × 1000 into a file.
    def py_sweep():
        k, c, _ = designs[0]
        res = []
        for p in pitches:
            for m in masses:
                b = (2 * np.pi / p) ** 2 * 0.5 * m * radius ** 2
                res.append([b] + measures(k, c, b))
        return res

    sw, t_py = timed(py_sweep, reps=1)
    t_py /= len(sw)
    ms, mu, kt, ctd = VEHICLE
    k, c, _ = designs[0]
    screw = os.path.join(scratch, "screw.json")
    json.dump({"name": "screw", "vehicle": {"sprung_mass": ms, "unsprung_mass": mu, "tyre_stiffness": kt, "tyre_damping": ctd},
               "designs": [{"name": "s", "spring": k, "damper": c,
                            "inerter": {"pitch": 0.02, "flywheel_mass": 1.0, "flywheel_radius": radius, "flywheel_shape": "disc"}}],
               "road": {"roughness": ROAD[0], "speed": ROAD[1]}}, open(screw, "w"))
    t_cmd = command(["sweep", screw, "--design", "s", "--pitch", "0.005:0.04:1000", "--mass", "0.1:3:1000",
                     "--out", os.path.join(scratch, "grid.csv")]) / 1e6
    ours = np.array(isd["sweep"]["values"], float)
    rows.append(("pitch × mass sweep (3 measures), per design", rel(ours, sw), isd["sweep"]["seconds_per_design"], t_cmd, t_py, None,
                 "`norm` per system over a 20 × 20 grid (no vectorised form); isd's command: `isd sweep` 1000 × 1000 into a CSV file"))

    # Optimisation: scipy L-BFGS-B from 8 starts against the certified optimum, plain and ISO 2631-1 comfort,
    # on the variables scaled to [0, 1] (unscaled, damping in N·s/m beside inertance in kg, L-BFGS-B's
    # finite-difference gradients stall far from the optimum: 5 % above it on ISO comfort from every start).
    starts = np.column_stack([RNG.uniform(0, 1, 8), RNG.uniform(0, 1, 8)])
    lo, hi = np.array([500.0, 0.0]), np.array([5000.0, 250.0])
    weighting = ct.ss(wk())
    for key, label, objective in (("optimise", "comfort", None), ("optimise_iso", "ISO 2631-1 comfort", "comfort_iso2631")):
        def cost(c, b):
            g = state_space(k, c, b, "comfort")
            if objective:
                g = ct.series(g, weighting)
            return rms_factor() * ct.norm(g, 2)

        (best, found, evals), t_py = timed(lambda: multistart(cost, lo, hi, starts), reps=1)
        o = isd[key]
        args = ["optimise", one, "--design", "d0", "--damper", "500:5000", "--inertance", "0:250", "--json"]
        t_cmd = command(args + (["--objective", objective] if objective else []))
        reached = [abs(v - o["value"]) <= 1e-6 * o["value"] for v in found]
        rows.append((f"certified optimum of {label} over (c, b), vs scipy L-BFGS-B × 8 starts (uncertified)",
                     abs(best.fun - o["value"]) / o["value"], o["seconds"], t_cmd, t_py, None,
                     f"scipy best {best.fun:.9f} at c = {best.x[0]:.2f}, b = {best.x[1]:.3f}; {sum(reached)} of 8 starts reach "
                     f"the certified value {o['value']:.9f} to 1e-6 (isd: c = {o['damper']:.2f}, b = {o['inertance']:.3f}, lower "
                     f"bound {o['lower_bound']:.9f}, converged: {o['converged']}); {evals} objective evaluations"))

    # A whole layout: the isd layout's inerter, second spring and damper free (Smith & Wang's comparison).
    lo3, hi3 = np.array([5.0, 2000.0, 300.0]), np.array([600.0, 200000.0, 12000.0])
    starts3 = RNG.uniform(0, 1, (8, 3))
    cost3 = lambda b, k2, c: rms_factor() * ct.norm(layout_comfort_tf(k, b, k2, c), 2)
    (best, found, evals), t_py = timed(lambda: multistart(cost3, lo3, hi3, starts3), reps=1)
    o = isd["optimise_layout"]
    layouts_spec = os.path.join(scratch, "layout.json")
    ms, mu, kt, ctd = VEHICLE
    json.dump({"name": "layout", "vehicle": {"sprung_mass": ms, "unsprung_mass": mu, "tyre_stiffness": kt, "tyre_damping": ctd},
               "designs": [{"name": "isd", "network": {"parallel": [{"spring": k}, {"series": [{"inerter": 100.0},
                                                                                       {"parallel": [{"spring": 20000.0}, {"damper": 3000.0}]}]}]}}],
               "road": {"roughness": ROAD[0], "speed": ROAD[1]}}, open(layouts_spec, "w"))
    t_cmd = command(["optimise", layouts_spec, "--design", "isd", "--json",
                     "--element", "parallel[1].series[0].inerter=5:600",
                     "--element", "parallel[1].series[1].parallel[0].spring=2000:200000",
                     "--element", "parallel[1].series[1].parallel[1].damper=300:12000"])
    reached = [abs(v - o["value"]) <= 1e-6 * o["value"] for v in found]
    rows.append(("certified optimum of comfort over the isd layout's inerter, second spring and damper (3 free), vs scipy "
                 "L-BFGS-B × 8 starts", abs(best.fun - o["value"]) / o["value"], o["seconds"], t_cmd, t_py, None,
                 f"scipy best {best.fun:.9f} at b = {best.x[0]:.3f}, k₂ = {best.x[1]:.1f}, c = {best.x[2]:.2f}; {sum(reached)} of 8 "
                 f"starts reach the certified value {o['value']:.9f} to 1e-6 (isd: b = {o['inertance']:.3f}, k₂ = {o['spring']:.1f}, "
                 f"c = {o['damper']:.2f}, lower bound {o['lower_bound']:.9f}, converged: {o['converged']}); {evals} objective "
                 "evaluations on a transfer function derived in numpy"))

    # All four: the static spring free too.
    lo4, hi4 = np.array([10000.0, 5.0, 2000.0, 300.0]), np.array([120000.0, 600.0, 200000.0, 12000.0])
    starts4 = RNG.uniform(0, 1, (8, 4))
    cost4 = lambda k1, b, k2, c: rms_factor() * ct.norm(layout_comfort_tf(k1, b, k2, c), 2)
    (best, found, evals), t_py = timed(lambda: multistart(cost4, lo4, hi4, starts4), reps=1)
    o = isd["optimise_layout4"]
    t_cmd = command(["optimise", layouts_spec, "--design", "isd", "--json",
                     "--element", "parallel[0].spring=10000:120000",
                     "--element", "parallel[1].series[0].inerter=5:600",
                     "--element", "parallel[1].series[1].parallel[0].spring=2000:200000",
                     "--element", "parallel[1].series[1].parallel[1].damper=300:12000"])
    reached = [abs(v - o["value"]) <= 1e-6 * o["value"] for v in found]
    rows.append(("the same with the static spring free too (4 free), vs scipy L-BFGS-B × 8 starts",
                 abs(best.fun - o["value"]) / o["value"], o["seconds"], t_cmd, t_py, None,
                 f"scipy best {best.fun:.9f} at k = {best.x[0]:.1f}, b = {best.x[1]:.3f}, k₂ = {best.x[2]:.1f}, c = {best.x[3]:.2f}; "
                 f"{sum(reached)} of 8 starts reach the certified value {o['value']:.9f} to 1e-6 (isd: k = {o['static']:.1f}, "
                 f"b = {o['inertance']:.3f}, k₂ = {o['spring']:.1f}, c = {o['damper']:.2f}, lower bound {o['lower_bound']:.9f}, "
                 f"converged: {o['converged']}); {evals} objective evaluations"))

    write(rows, criterion_table(isd["compiled_flops"]))


# criterion benchmarks (target/criterion, from `cargo bench`): directory,
# items per iteration, what it is, estimated flops per item and how counted.
CRITERION = [
    ("rms_measures_parallel_closed_form_from_parameters", 1, "three r.m.s. measures from (k, c, b), the seed layout's closed form", 140,
     "140, counted: the coefficients of Δ and the three numerators (36), the quartic's H2 weights (42), three norms (17 each), roots (9)"),
    ("rms_measures_one_design_from_parameters", 1, "the same by the general path: quarter car built, H2 solver (LU) on Δ", 350,
     "≈ 350: polynomial products of the quarter car (~80), the H2 matrix and its LU (~60), three numerators and norms (~70 each)"),
    ("rms_measures_compiled_rational_k_c_b", 1, "the same from the rational functions compiled in (k, c, b)", "k_c_b",
     "2 per term and 4 per group of the compiled polynomials (counted by bench/compare) + power table + Routh"),
    ("rms_measures_compiled_rational_b_tyre_damped", 1, "the same compiled in b alone (the sweep's inner loop)", "b",
     "as above, one variable"),
    ("rms_measures_network_isd_layout", 1, "a network's admittance from its tree, then the three measures", 900,
     "≈ 900: the tree's polynomial algebra (~300) and the n = 6 H2 closed form (~600)"),
    ("rms_measures_comfort_iso2631_one_design", 1, "ISO 2631-1 comfort (order-4 quarter car times the 5/8 Wk filter)", 2500,
     "≈ 2500: the n = 12 H2 closed form (elimination on a 12 × 12 Hurwitz-type matrix, ~n³/3 · 2)"),
    ("frequency_response/complex_gain_per_point", 1000, "complex frequency response, per point", 41,
     "41: Horner at jω for a degree-5 numerator and degree-4 denominator (3 flops per coefficient) and a complex division (11)"),
    ("step_peaks_one_design_3s", 1, "exact step peaks of one design, 3 s window", 120000,
     "≈ 1.2e5: ~1400 samples (32 per period of the fastest mode) × 4 outputs × ~20 flops, plus Newton refinements"),
    ("step_energy_body_acceleration", 1, "step energy of the body acceleration", 300, "≈ 300: strictly proper part and one n = 4 H2 norm"),
    ("certified optimum, 1 variable (inertance)", 1, "certified optimum, one variable", None,
     "branch and bound over Bernstein enclosures of the exact rational function, Newton-polished incumbent"),
    ("certified optimum, 2 variables (damper, inertance)", 1, "certified optimum, two variables", None, "as above"),
    ("certified optimum, 2 variables, ISO 2631-1 comfort", 1, "certified optimum, two variables, ISO 2631-1 comfort", None,
     "as above, on the Wk-weighted rational (degree 11–13 per variable)"),
    ("robust optimum, 2 variables, ISO comfort, 2 mass intervals", 1,
     "robust optimum over a payload (sprung 200–450 kg, unsprung 30–40 kg), two variables, ISO 2631-1 comfort", None,
     "exchange of masses: branch and bound on the largest objective over a mass set, then on the mass for the design's worst case"),
    ("forced_response_1000_points_7_signals", 1000, "`simulate`'s recurrence, per road point (seven signals of a tyre-damped car)", None,
     "four complex multiply–adds for the modes, 7 × 4 for the outputs; exponentials corrected, not recomputed, for rounding-level changes of the step"),
    ("certified optimum, isd layout, 3 free elements", 1, "certified optimum of a whole layout (isd: inerter, second spring, damper)",
     None, "as above, three variables"),
    ("certified optimum, isd layout, 4 free elements", 1, "the same with the static spring free too (four elements)", None,
     "as above, four variables"),
    ("certified optimum, isd layout, 3 free elements, ISO 2631-1 comfort", 1, "the same on ISO 2631-1 comfort", None,
     "deriving the rational function (the symbolic H2 determinants) takes most of it"),
    ("sweep/1000x1000_csv_in_memory", 1_000_000, "sweep, per design, four measures (ISO 2631-1 comfort included), CSV formatted in memory (both cores)",
     None, "compiled in b; the Wk-weighted comfort's rational (degree 11–13 in b) about as long as the three others; seven shortest round-trip numbers (zmij)"),
    ("bode/1e6_points_3_designs_6_outputs_csv_in_memory", 18_000_000, "`bode` CSV, per frequency and output (six outputs, continuous phase), formatted in memory (both cores)",
     None, "evaluation, log10 and atan2 (glibc), the phase's turn from its roots, two shortest round-trip numbers (zmij)"),
    ("floor/1e6_numbers_shortest_round_trip", 1_000_000, "the floor under a CSV number: one shortest round-trip f64 appended (zmij), per number",
     None, "Schubfach/xjb digit generation, and taking the digits out of its buffer"),
    ("floor/1e6_gains_log10_and_atan2", 1_000_000, "the floor under a bode point: `10·log10|H|²` and `atan2` of one gain (glibc), per gain",
     None, "which fix each digit of the output, so they stay"),
    ("report/paper_2022_in_memory", 1, "the seed paper's design-review report, in memory", None, "22 figures, 20 claims × 6 readings, the optimum"),
]


def peak_flops():
    """Double-precision peak of one core: clock × flops per cycle (2 FMA units × vector width × 2)."""
    mhz, width = 0.0, 1
    try:
        text = open("/proc/cpuinfo").read()
        mhz = float(next(l for l in text.splitlines() if l.startswith("cpu MHz")).split(":")[1])
        flags = next(l for l in text.splitlines() if l.startswith("flags"))
        width = 8 if "avx512f" in flags else 4 if "avx2" in flags else 2
    except (OSError, StopIteration, ValueError):
        pass
    return mhz * 1e6 * 2 * width * 2, mhz, width


def criterion_table(compiled):
    import os
    peak, mhz, width = peak_flops()
    lines = [
        "## Where the time goes (criterion)",
        "",
        f"Medians from `cargo bench` (`just bench`) on the same machine, against one core's double-precision peak "
        f"of {peak / 1e9:.1f} GFLOP/s ({mhz:.0f} MHz × 2 FMA units × {width} lanes × 2). Flop counts are operation "
        "counts of the code path (estimates where marked ≈).",
        "",
        "| hot path | median per item | flops per item | GFLOP/s | % of peak | count |",
        "|---|---:|---:|---:|---:|---|",
    ]
    found = False
    for path, items, what, flops, how in CRITERION:
        f = os.path.join("target/criterion", path, "new/estimates.json")
        if not os.path.exists(f):
            continue
        found = True
        t = json.load(open(f))["median"]["point_estimate"] * 1e-9 / items
        if isinstance(flops, str):
            flops = compiled[flops]
        rate = (flops / t) if flops else None
        lines.append(
            f"| {what} | {fmt(t)} | {flops if flops else '—'} | {rate / 1e9:.2f} | {100 * rate / peak:.1f} % | {how} |"
            if rate else f"| {what} | {fmt(t)} | — | — | — | {how} |"
        )
    lines += [
        "",
        "The scalar paths are latency-bound: a handful of dependent multiply–adds per item (Horner chains, one "
        "design's small determinants), far from the vector peak; the sweep spreads designs over both cores with rayon.",
    ]
    return lines if found else ["(Run `cargo bench` first for the criterion table.)"]


def machine():
    cpu = "unknown"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    rustc = subprocess.run(["rustc", "--version"], capture_output=True, text=True).stdout.strip()
    import os
    return cpu, os.cpu_count(), rustc


HAND = "## Measured by hand"


def write(rows, criterion):
    cpu, cores, rustc = machine()
    lines = [
        "# Benchmarks: isd against python-control and scipy",
        "",
        f"Generated by `bench/compare/compare.py` on {datetime.date.today().isoformat()}: {cpu}, {cores} cores, "
        f"{platform.system()} {platform.release()}; {rustc}; Python {platform.python_version()}, python-control "
        f"{ct.__version__}, scipy {scipy.__version__}, numpy {np.__version__}.",
        "",
        "Same designs on both sides (Smith & Wang's quarter car, random springs, dampers and inertances). Times are "
        "medians per item on this machine. *isd library*: the libraries' call (`bench/compare`, built with `--release`). "
        "*isd command*: the whole `isd` command as a user runs it (process start, spec parsing, the computation and "
        "the output written: a file for `bode` and `sweep`), divided by the items it computed. *Peer, as documented*: "
        "python-control or scipy called the way its documentation recommends (vectorised over a numpy array where it "
        "can be; `norm` and `step_response` have no vectorised form and take one system per call). *Per call*: the "
        "peer's per-point form, where users do call it so. The library ratio compares isd's library with the peer as "
        "documented; the end-to-end ratio compares isd's whole command, output included, with the peer's computation "
        "alone. Agreement is the largest relative difference over all items (phases: the wrapped difference over 180°).",
        "",
        "| task | max relative difference | isd library | isd command, end to end | peer, as documented | peer, per call | "
        "library ratio | end-to-end ratio | peer's method |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---|",
    ]
    for task, diff, ours, cmd, theirs, per_call, how in rows:
        ratio = lambda a: f"{theirs / a:,.1f}×" if a else "—"
        lines.append(f"| {task} | {diff:.1e} | {fmt(ours) if ours else '—'} | {fmt(cmd) if cmd else '—'} | {fmt(theirs)} | "
                     f"{fmt(per_call) if per_call else '—'} | {ratio(ours)} | {ratio(cmd)} | {how} |")
    lines += [
        "",
        "Notes:",
        "",
        "- Step peaks: python-control samples the response on a grid, so its peaks are low by up to the change over "
        "half a sample; isd's peaks are exact (modal form, extrema refined by Newton's method) and are checked against "
        "fine time stepping in the property tests. The difference in that row is the peer's sampling error.",
        "- The H2 measures agree to the accuracy of the Lyapunov solution python-control uses.",
        "",
    ] + criterion
    # What was measured by hand (whole commands timed on their own) stays, below its heading.
    kept = ""
    if os.path.exists("BENCHMARKS.md"):
        old = open("BENCHMARKS.md").read()
        if HAND in old:
            kept = "\n" + old[old.index(HAND):]
    open("BENCHMARKS.md", "w").write("\n".join(lines) + "\n" + kept)
    print("\n".join(lines))


def fmt(seconds):
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6), ("ns", 1e-9)):
        if seconds >= scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds:.2e} s"


if __name__ == "__main__":
    sys.exit(main())
