"""isd against python-control and scipy, side by side, on the same designs.

Run from the repository root (what `just compare` does):

    cargo build --release -p isd-compare
    python3 -m venv bench/compare/.venv
    bench/compare/.venv/bin/pip install -r bench/compare/requirements.txt
    bench/compare/.venv/bin/python bench/compare/compare.py

It writes BENCHMARKS.md: per task, the largest relative difference between
the two sides and the ratio of their median times per item, with the
machine, the versions and the date.
"""

import datetime
import json
import platform
import subprocess
import sys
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
    job = {
        "vehicle": VEHICLE, "road": ROAD, "designs": designs.tolist(), "frequencies": freqs,
        "step": step, "sweep": [pitches, masses, radius], "optimise": [[500.0, 5000.0], [0.0, 250.0]],
    }
    out = subprocess.run(["target/release/isd-compare"], input=json.dumps(job), capture_output=True, text=True, check=True)
    isd = json.loads(out.stdout)
    rows = []

    # H2: three measures per design.
    py, t_py = timed(lambda: [measures(*d) for d in designs[:100]], reps=5)
    t_py /= 100
    ours = np.array(isd["h2"]["values"][:100], float)
    rows.append(("three r.m.s. (H2) measures, per design, from its parameters (the seed layout's closed form)", rel(ours, py),
                 isd["h2"]["seconds_per_design"], t_py, "python-control `norm(sys, 2)` on a state-space model, ×3"))
    ours = np.array(isd["h2_general"]["values"][:100], float)
    rows.append(("the same by the general path of every network (polynomial algebra, H2 solver)", rel(ours, py),
                 isd["h2_general"]["seconds_per_design"], t_py, "as above"))
    ours = np.array(isd["h2_compiled"]["values"][:100], float)
    rows.append(("the same, compiled once as exact rational functions of (k, c, b)", rel(ours, py),
                 isd["h2_compiled"]["seconds_per_design"], t_py, "as above"))

    # Frequency response per point.
    sys_v = state_space(*designs[0], "comfort")
    w = 2 * np.pi * np.array(freqs)
    h_py, t_py = timed(lambda: 1j * w * np.array([sys_v(1j * x) for x in w]).ravel(), reps=3)
    h_ours = np.array(isd["frequency_response"]["values"])
    h_ours = h_ours[:, 0] + 1j * h_ours[:, 1]
    rows.append(("frequency response, per point", float(np.max(np.abs(h_ours - h_py) / np.abs(h_py))),
                 isd["frequency_response"]["seconds_per_point"], t_py / len(w), "python-control `sys(jω)` (evaluation of the state-space model)"))

    # Step response peaks: python-control on a fine grid (30 001 points over the window).
    t = np.linspace(0.0, step[1], 30001)

    def py_peaks(d):
        r = ct.step_response(displacement_system(*d), T=t)
        y = np.squeeze(r.outputs) * step[0]
        return np.max(np.abs(y), axis=1)

    pk, t_py = timed(lambda: [py_peaks(d) for d in designs[:20]], reps=1)
    ours = np.array(isd["step"]["values"], float)
    rows.append(("step response and its four peaks, per design", rel(ours, pk), isd["step"]["seconds_per_design"], t_py / 20,
                 "python-control `step_response` on 30 001 points, peaks of the samples"))

    # Pitch × mass sweep: 20 × 20 designs.
    def py_sweep():
        k, c, _ = designs[0]
        res = []
        for p in pitches:
            for m in masses:
                b = (2 * np.pi / p) ** 2 * 0.5 * m * radius ** 2
                res.append([b] + measures(k, c, b))
        return res

    sw, t_py = timed(py_sweep, reps=1)
    ours = np.array(isd["sweep"]["values"], float)
    rows.append(("pitch × mass sweep (3 measures), per design", rel(ours, sw), isd["sweep"]["seconds_per_design"], t_py / len(sw),
                 "python-control `norm`, a loop over the grid"))

    # Optimisation: scipy L-BFGS-B from 8 starts against the certified optimum.
    k = designs[0][0]
    evals = [0]

    def comfort(x):
        evals[0] += 1
        return rms_factor() * ct.norm(state_space(k, x[0], x[1], "comfort"), 2)

    starts = np.column_stack([RNG.uniform(500, 5000, 8), RNG.uniform(0, 250, 8)])

    def multistart():
        best = None
        found = []
        for s in starts:
            r = scipy.optimize.minimize(comfort, s, method="L-BFGS-B", bounds=[(500, 5000), (0, 250)])
            found.append(float(r.fun))
            if best is None or r.fun < best.fun:
                best = r
        return best, found

    (best, found), t_py = timed(multistart, reps=1)
    o = isd["optimise"]
    reached = [abs(f - o["value"]) <= 1e-6 * o["value"] for f in found]
    rows.append(("certified optimum of comfort over (c, b), vs scipy L-BFGS-B × 8 starts", abs(best.fun - o["value"]) / o["value"],
                 o["seconds"], t_py, f"scipy best {best.fun:.9f} at c = {best.x[0]:.2f}, b = {best.x[1]:.3f}; "
                 f"{sum(reached)} of 8 starts reach the certified value {o['value']:.9f} to 1e-6 (isd: c = {o['damper']:.2f}, "
                 f"b = {o['inertance']:.3f}, lower bound {o['lower_bound']:.9f}); {evals[0]} objective evaluations"))

    write(rows, criterion_table(isd["compiled_flops"]))


# criterion benchmarks (target/criterion, from `cargo bench`): directory,
# items per iteration, what it is, estimated flops per item and how counted.
CRITERION = [
    ("rms_measures_parallel_closed_form_from_parameters", 1, "three r.m.s. measures from (k, c, b), the seed layout's closed form", 140,
     "140, counted: the coefficients of Δ and the three numerators (36), the quartic's H2 weights (42), three norms (17 each), roots (9)"),
    ("rms_measures_one_design_from_parameters", 1, "the same by the general path: quarter car built, H2 solver (LU) on Δ", 350,
     "≈ 350: polynomial products of the quarter car (~80), the H2 matrix and its LU (~60), three numerators and norms (~70 each)"),
    ("rms_measures_compiled_rational_k_c_b", 1, "the same from the rational functions compiled in (k, c, b)", "k_c_b",
     "5 per term of the compiled polynomials (counted by bench/compare) + power table + Routh"),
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
    ("certified optimum, 1 variable (inertance)", 1, "certified optimum, one variable", None, "dominated by the SDP (Clarabel) and its verification"),
    ("certified optimum, 2 variables (damper, inertance)", 1, "certified optimum, two variables", None, "as above"),
    ("sweep/1000x1000_csv_in_memory", 1_000_000, "sweep, per design, CSV formatted in memory", "b", "compiled in b; formatting the row dominates"),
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
        "medians per item on this machine; isd's come from its libraries (`bench/compare`, built with `--release`), "
        "python-control's from the same loop in Python. Agreement is the largest relative difference over all items.",
        "",
        "| task | max relative difference | isd | python-control / scipy | ratio | peer's method |",
        "|---|---:|---:|---:|---:|---|",
    ]
    for task, diff, ours, theirs, how in rows:
        lines.append(f"| {task} | {diff:.1e} | {fmt(ours)} | {fmt(theirs)} | {theirs / ours:,.0f}× | {how} |")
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
    open("BENCHMARKS.md", "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))


def fmt(seconds):
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6), ("ns", 1e-9)):
        if seconds >= scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds:.2e} s"


if __name__ == "__main__":
    sys.exit(main())
