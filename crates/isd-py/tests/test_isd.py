"""isd from Python against python-control on random physical cars, against
the CLI's own documents, and as a hostile user would call it."""

import json
import math
import os
import warnings

import numpy as np
import pytest

import isd

control = pytest.importorskip("control")

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
SPECS = os.path.join(ROOT, "specs")
RNG = np.random.default_rng(20261217)
CASES = 40


def random_spec(tyre_damping: bool, inerter: bool):
    """A random physical quarter car and a parallel design, as a spec dict."""
    r = RNG.uniform
    vehicle = {
        "sprung_mass": r(100, 1500),
        "unsprung_mass": r(15, 150),
        "tyre_stiffness": r(8e4, 6e5),
    }
    if tyre_damping:
        vehicle["tyre_damping"] = r(50, 2000)
    design = {"name": "d", "spring": r(1e4, 2e5), "damper": r(300, 8000)}
    if inerter:
        design["inerter"] = {"inertance": r(1, 400)}
    return {
        "name": "random",
        "vehicle": vehicle,
        "designs": [design],
        "road": {"roughness": r(1e-7, 1e-5), "speed": r(5, 40)},
    }


def rel(a, b):
    return abs(a - b) / max(abs(b), 1e-300)


def velocity_sys(model, output):
    """The output per unit road velocity: the transfer function per unit
    road displacement over s (its numerator has the factor s: cancelled
    exactly)."""
    num, den = model.tf("d", output)
    assert num[-1] == 0
    return control.tf(num[:-1], den)


@pytest.mark.parametrize("case", range(CASES))
def test_norms_match_python_control(case):
    spec = random_spec(tyre_damping=case % 2 == 0, inerter=case % 3 != 0)
    model = isd.load(spec)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        n = model.norms()["d"]
    road = spec["road"]
    scale = 2 * math.pi * math.sqrt(road["roughness"] * road["speed"])
    for measure, output in [
        ("comfort", "sprung_acceleration"),
        ("travel", "suspension_travel"),
        ("tyre_load", "tyre_load"),
    ]:
        sys = velocity_sys(model, output)
        h2 = control.norm(sys, 2)
        if math.isinf(h2):
            assert n[measure] is None
            assert any(measure in str(w.message) for w in caught), caught
        else:
            assert n[measure] is not None
            assert rel(n[measure], scale * h2) < 1e-10, (measure, n[measure], scale * h2)


@pytest.mark.parametrize("case", range(CASES))
def test_bode_matches_frequency_response(case):
    spec = random_spec(tyre_damping=case % 2 == 0, inerter=case % 3 != 0)
    model = isd.load(spec)
    f = np.logspace(-1, 2.5, 300)
    bode = model.bode(f)["d"]
    for output in isd.OUTPUTS:
        sys = model.to_control("d", output)
        response = control.frequency_response(sys, 2 * np.pi * f)
        gain = np.asarray(response.complex).reshape(-1)
        mine = bode[output]
        assert np.all(np.abs(mine["gain"] - gain) <= 1e-10 * np.abs(gain)), output
        db = 20 * np.log10(np.abs(gain))
        assert np.all(np.abs(mine["magnitude_db"] - db) <= 1e-10 * np.maximum(np.abs(db), 1)), output
        # continuous phase: numpy's unwrap of the sampled phase, first value in (-180, 180]
        unwrapped = np.degrees(np.unwrap(np.angle(gain)))
        assert np.all(np.abs(mine["phase_deg"] - unwrapped) <= 1e-8), output


@pytest.mark.parametrize("case", range(CASES))
def test_step_matches_step_response(case):
    spec = random_spec(tyre_damping=False, inerter=case % 3 != 0)
    model = isd.load(spec)
    t = np.linspace(0, 3, 3001)
    mine = model.step(t)["d"]
    height = 0.11  # the spec's default step
    for output in isd.OUTPUTS:
        num, den = model.tf("d", output)
        if len(np.trim_zeros(num, "f")) > len(den):
            continue  # improper: no step response in python-control
        _, y = control.step_response(control.tf(num, den), T=t)
        y = height * np.asarray(y).reshape(-1)
        scale = np.max(np.abs(y))
        assert np.max(np.abs(mine[output] - y)) <= 1e-10 * scale, output


def test_numbers_are_the_clis():
    path = os.path.join(SPECS, "smith-wang-2004.json")
    model = isd.load(path)
    status, text, _ = isd._isd.run(["norms", path, "--json"])
    assert status == 0
    cli = {d["name"]: d for d in json.loads(text)["designs"]}
    for name, n in model.norms().items():
        for m in isd.MEASURES:
            assert n[m] == cli[name][m]
    f = [0.5, 1.0, 2.0, 5.0, 10.0, 50.0]
    status, text, _ = isd._isd.run(
        ["bode", path, "--json", "--frequencies", ",".join(map(str, f))]
    )
    assert status == 0
    cli = {d["name"]: d for d in json.loads(text)["designs"]}
    for name, per in model.bode(np.array(f)).items():
        for output, values in per.items():
            for key in ("magnitude_db", "phase_deg"):
                got, want = values[key], np.array(cli[name][output][key])
                assert np.all(np.abs(got - want) <= 1e-12 * np.maximum(np.abs(want), 1)), (name, output, key)


def test_spec_errors_name_the_field_as_the_cli_does(tmp_path):
    spec = random_spec(False, True)
    spec["vehicle"]["sprung_mass"] = -1
    with pytest.raises(isd.SpecError) as e:
        isd.load(spec)
    assert isinstance(e.value, ValueError)
    assert e.value.path == "vehicle.sprung_mass"
    assert "positive" in e.value.message
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(spec))
    with pytest.raises(isd.SpecError) as e:
        isd.load(path)
    status, _, message = isd._isd.run(["norms", str(path)])
    assert status == 2
    assert str(e.value) == message
    spec = random_spec(False, True)
    spec["designs"][0]["dampr"] = 1
    with pytest.raises(isd.SpecError) as e:
        isd.load(spec)
    assert e.value.path.startswith("designs[0]") and "unknown field" in e.value.message
    with pytest.raises(isd.SpecError):
        isd.load(tmp_path / "missing.json")


def test_grid_matches_the_per_design_path():
    v = {"sprung_mass": 320.0, "unsprung_mass": 40.0, "tyre_stiffness": 2.2e5, "tyre_damping": 300.0}
    road = {"roughness": 2e-6, "speed": 20.0}
    k = np.array([2e4, 5e4, 9e4])[:, None]
    c = np.array([800.0, 2500.0])[None, :]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        grid = isd.norms_grid(v, k, c, 120.0, road=road)
    assert grid["comfort"].shape == (3, 2)
    # tyre damping and an inerter: unweighted comfort is unbounded everywhere
    assert grid["comfort"].mask.all()
    assert any("comfort is unbounded at 6 of 6" in str(w.message) for w in caught)
    for i in range(3):
        for j in range(2):
            spec = {
                "name": "g",
                "vehicle": v,
                "designs": [{"name": "d", "spring": float(k[i, 0]), "damper": float(c[0, j]), "inerter": {"inertance": 120.0}}],
                "road": road,
            }
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                n = isd.load(spec).norms()["d"]
            for m in isd.MEASURES:
                if n[m] is None:
                    assert grid[m].mask[i, j]
                else:
                    assert rel(float(grid[m][i, j]), n[m]) < 1e-9, (m, grid[m][i, j], n[m])


def test_grid_computes_the_measures_asked():
    v = {"sprung_mass": 250, "unsprung_mass": 35, "tyre_stiffness": 150e3}
    k, c, b = np.linspace(2e4, 1e5, 7), 3e3, np.linspace(0, 300, 7)
    all4 = isd.norms_grid(v, k, c, b)
    two = isd.norms_grid(v, k, c, b, measures=["travel", "comfort_iso2631"])
    assert list(two) == ["travel", "comfort_iso2631"]
    for m in two:
        assert np.array_equal(two[m], all4[m])
    with pytest.raises(ValueError, match="not a measure"):
        isd.norms_grid(v, k, c, b, measures=["comfrot"])
    with pytest.raises(ValueError, match="each once"):
        isd.norms_grid(v, k, c, b, measures=["travel", "travel"])


def test_grid_refuses_bad_input():
    v = {"sprung_mass": 250, "unsprung_mass": 35, "tyre_stiffness": 150e3}
    with pytest.raises(ValueError, match="inertance must be finite and not negative"):
        isd.norms_grid(v, 5e4, 3e3, [1.0, float("nan")])
    with pytest.raises(ValueError, match="unknown keys"):
        isd.norms_grid({**v, "mass": 1}, 5e4, 3e3, 1.0)
    with pytest.raises(ValueError, match="broadcast"):
        isd.norms_grid(v, [1e4, 2e4], [1e3, 2e3, 3e3], 1.0)
    with pytest.raises(ValueError, match="sprung_mass must be positive"):
        isd.norms_grid({**v, "sprung_mass": 0}, 5e4, 3e3, 1.0)


def test_optimise_and_pareto_take_the_clis_requests():
    path = os.path.join(SPECS, "smith-wang-2004.json")
    o = isd.optimise(path, "passive", objective="comfort_iso2631", damper=(200, 5000), inertance=(0, 500))
    assert o["feasible"] and o["solver"]["certified"]
    assert o["lower_bound"] <= o["value"] and o["gap"] <= 1e-6
    status, text, _ = isd._isd.run(
        ["optimise", path, "--design", "passive", "--objective", "comfort_iso2631", "--damper", "200:5000", "--inertance", "0:500", "--json"]
    )
    assert json.loads(text)["value"] == o["value"]
    front = isd.pareto(path, "passive", ["comfort", "tyre_load"], damper=(500, 5000), inertance=(0, 300), points=4)
    assert 2 <= len(front["points"]) <= 4
    assert all(p["certified"] for p in front["points"])
    with pytest.raises(isd.CommandError) as e:
        isd.optimise(path, "passive", objective="comfort", damper=(500, 5000), constraint=["travel<=1e-9"])
    assert e.value.status == 2 and e.value.document["feasible"] is False
    with pytest.raises(isd.CommandError, match="no design"):
        isd.optimise(path, "nope", damper=(1, 2))
    with pytest.raises(ValueError, match="save_spec"):
        isd.optimise(path, "passive", damper=(500, 5000), save_spec="x.json")


def test_hostile_arguments_raise_not_crash():
    model = isd.load(os.path.join(SPECS, "smith-wang-2004.json"))
    with pytest.raises(ValueError):
        model.bode([0.0, 1.0])
    with pytest.raises(ValueError):
        model.step([-1.0])
    with pytest.raises(ValueError):
        model.bode(np.ones((2, 2)))
    with pytest.raises(KeyError):
        model.tf("nope", "tyre_load")
    with pytest.raises(KeyError):
        model.tf("passive", "body_acceleration")
    tiny = random_spec(False, True)
    tiny["designs"][0]["inerter"]["inertance"] = 1e-300
    assert isd.load(tiny).norms()["d"]["travel"] > 0
    huge = random_spec(False, True)
    huge["designs"][0]["spring"] = 1e300
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        n = isd.load(huge).norms()["d"]
    assert all(v is None or math.isfinite(v) for k, v in n.items() if k != "hinf")


def test_the_readme_example_prints_what_it_says(monkeypatch, capsys):
    """The README's Python example runs from the clone's root, and each
    `print` shows what its comment says."""
    import re

    monkeypatch.chdir(ROOT)
    readme = open(os.path.join(ROOT, "README.md"), encoding="utf-8").read()
    block = re.search(r"## From Python.*?```python\n(.*?)```", readme, re.S).group(1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", isd.IsdWarning)
        exec(compile(block, "README.md", "exec"), {})
    printed = capsys.readouterr().out.splitlines()
    promised = [
        line.split("#", 1)[1].strip().split(" (")[0].split(";")[0]
        for line in block.splitlines()
        if line.startswith("print(")
    ]
    assert len(printed) == len(promised)
    for got, want in zip(printed, promised):
        assert got == want


def test_the_module_docstring_example(monkeypatch):
    import doctest

    monkeypatch.chdir(ROOT)
    failures, tried = doctest.testmod(isd)
    assert tried > 0 and failures == 0


def test_step_samples_are_the_clis():
    """model.step on the window's grid is isd step --samples, tyre_force
    included on the seed's damped tyre."""
    path = os.path.join(SPECS, "paper-2022.json")
    model = isd.load(path)
    status, text, _ = isd._isd.run(["step", path, "--samples", "31", "--csv"])
    assert status == 0
    rows = [line.split(",") for line in text.splitlines()]
    header = rows[0]
    assert header[-1] == "tyre_force"
    t = np.array([float(r[1]) for r in rows[1:] if r[0] == model.designs[0]])
    mine = model.step(t)
    for name in model.designs:
        cli = np.array([[float(v) for v in r[2:]] for r in rows[1:] if r[0] == name])
        assert sorted(mine[name]) == sorted(header[2:])
        for k, output in enumerate(header[2:]):
            assert np.array_equal(mine[name][output], cli[:, k]), (name, output)


def test_simulate_is_the_clis(tmp_path):
    """model.simulate on a road is isd simulate's CSV on the same road."""
    path = os.path.join(SPECS, "example-car.json")
    model = isd.load(path)
    distance = np.linspace(0, 20, 401)
    height = np.where((distance > 5) & (distance < 5.5), 0.05 * np.sin(np.pi * (distance - 5) / 0.5), 0.0)
    road = tmp_path / "road.csv"
    road.write_text("distance,height\n" + "".join(f"{float(d)!r},{float(h)!r}\n" for d, h in zip(distance, height)))
    mine = model.simulate(height, distance=distance)
    status, text, _ = isd._isd.run(["simulate", path, "--road", str(road), "--csv"])
    assert status == 0
    rows = [line.split(",") for line in text.splitlines()]
    header = rows[0]
    for name in model.designs:
        cli = np.array([[float(v) for v in r[4:]] for r in rows[1:] if r[0] == name])
        for k, output in enumerate(header[4:]):
            assert np.array_equal(mine[name][output], cli[:, k]), (name, output)
    with pytest.raises(ValueError):
        model.simulate([0.0, 1.0], time=[0.0, 0.0])
    with pytest.raises(ValueError):
        model.simulate([0.0, 1.0], time=[0.0, 1.0], distance=[0.0, 1.0])


def test_simulate_beyond_the_floating_point_range_is_masked():
    model = isd.load(os.path.join(SPECS, "paper-2022.json"))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        out = model.simulate([1e306, -1e306, 1e306], time=[0.0, 0.01, 0.02])
    column = out["passive"]["tyre_force"]
    assert isinstance(column, np.ma.MaskedArray) and column.mask.any()
    assert any("tyre_force leaves the floating-point range" in str(w.message) for w in caught)
    fine = model.simulate([1e300, -1e300, 1e300], time=[0.0, 1.0, 2.0])["passive"]["tyre_force"]
    assert not isinstance(fine, np.ma.MaskedArray) and np.all(np.isfinite(fine))


@pytest.mark.parametrize("case", range(20))
def test_simulate_matches_scipy_lsim_first_order_hold(case):
    """model.simulate against scipy's lsim with the input linear between
    points (interp=True; scipy needs even spacing) on a random road, random
    cars without tyre damping (the outputs scipy can take)."""
    signal = pytest.importorskip("scipy.signal")
    spec = random_spec(tyre_damping=False, inerter=case % 3 != 0)
    model = isd.load(spec)
    t = np.arange(1500) * RNG.uniform(0.002, 0.01)
    height = np.cumsum(RNG.normal(0, 0.002, t.size))
    height -= height[0]
    mine = model.simulate(height, time=t)["d"]
    for output in ("sprung_displacement", "unsprung_displacement", "suspension_travel", "tyre_load", "sprung_acceleration"):
        num, den = model.tf("d", output)
        if len(np.trim_zeros(num, "f")) > len(den):
            continue
        _, y, _ = signal.lsim((num, den), height, t, interp=True)
        assert np.max(np.abs(mine[output] - y)) <= 1e-9 * np.max(np.abs(y)), output


def test_pareto_robust_to_payload():
    """pareto(sprung_mass=...) is isd pareto --sprung-mass: every point's
    measures are worst cases over the payload, the last point is the
    robust optimum of the first measure."""
    path = os.path.join(SPECS, "smith-wang-2004.json")
    bounds = dict(damper=(500, 5000), inertance=(0, 250), sprung_mass=(200, 400))
    front = isd.pareto(path, "passive", ["comfort", "tyre_load"], points=3, **bounds)
    assert front["payload"]["sprung_mass"] == [200.0, 400.0]
    points = front["points"]
    assert len(points) >= 2
    assert all(a["tyre_load"] < b["tyre_load"] and a["comfort"] > b["comfort"] for a, b in zip(points, points[1:]))
    assert points[-1]["comfort"] == isd.optimise(path, "passive", **bounds)["value"]


def test_optimise_robust_to_payload():
    """optimise(sprung_mass=...) is isd optimise --sprung-mass: the worst
    case over the payload, certified, its masses named, the design as
    given worse."""
    path = os.path.join(SPECS, "smith-wang-2004.json")
    doc = isd.optimise(path, "passive", damper=(500, 5000), inertance=(0, 250), sprung_mass=(200, 400))
    assert doc["lower_bound"] <= doc["value"] <= doc["lower_bound"] * (1 + 1e-6)
    payload = doc["payload"]
    assert payload["sprung_mass"] == [200.0, 400.0] and payload["unsprung_mass"] is None
    assert payload["worst_case"]["value"] == doc["value"]
    assert payload["nominal_worst_case"]["value"] >= doc["value"]
    with pytest.raises(isd.CommandError):
        isd.optimise(path, "passive", damper=(500, 5000), sprung_mass=(0, 400))


def _admittance(a, w):
    """Y(jw) from a document's pole-residue admittance."""
    poles = np.array([complex(*p) for p in a["poles"]])
    residues = np.array([complex(*r) for r in a["residues"]])
    s = 1j * w
    return a["direct"] + a["inerter"] * s + np.sum(residues[:, None] / (s - poles[:, None]), axis=0)


def test_limit_against_an_independent_quadrature():
    """isd.limit's value is the r.m.s. of the car with k_s || Y2, Y2 read
    back from the document's poles and residues and the car solved by numpy
    frequency by frequency (scipy's quad over the spectrum): an independent
    route to the number. The admittance is positive-real on a dense grid."""
    from scipy import integrate

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", isd.IsdWarning)
        doc = isd.limit(os.path.join(SPECS, "paper-2022.json"), objective="comfort_iso2631", basis=16)
    p = doc["points"][0]
    assert p["value"] < p["passive"]["value"]
    assert 0 < p["lower_bound"] <= p["value"] and p["gap"] == pytest.approx(1 - p["lower_bound"] / p["value"])
    a = p["admittance"]
    grid = np.logspace(-3, 5, 20000)
    assert np.all(_admittance(a, grid).real >= 0)
    with open(os.path.join(SPECS, "paper-2022.json"), encoding="utf-8") as f:
        spec = json.load(f)
    v, road = spec["vehicle"], spec["road"]
    ms, mu, kt, ct = v["sprung_mass"], v["unsprung_mass"], v["tyre_stiffness"], v["tyre_damping"]
    ks = p["static_stiffness"]

    def wk(w):
        f = lambda x: 2 * math.pi * x  # noqa: E731
        s = 1j * w
        quad = lambda wn, q: s**2 + s * wn / q + wn**2  # noqa: E731
        w1, w2, w3, w4, w5, w6 = f(0.4), f(100.0), f(12.5), f(12.5), f(2.37), f(3.35)
        q1, q4, q5, q6 = 1 / math.sqrt(2), 0.63, 0.91, 0.91
        return (s**2 / quad(w1, q1)) * (w2**2 / quad(w2, q1)) \
            * ((1 + s / w3) / (1 + s / (q4 * w4) + s**2 / w4**2)) * (quad(w5, q5) / quad(w6, q6))

    def density(w):
        s = 1j * w
        k = ks + s * _admittance(a, np.atleast_1d(w))[0]
        t = kt + ct * s
        a11, a22 = ms * s**2 + k, mu * s**2 + k + t
        zr = 1 / s  # per unit road velocity
        zs = k * t * zr / (a11 * a22 - k * k)
        return abs(s**2 * zs * wk(w)) ** 2

    h2 = 0.0
    edges = np.logspace(-3, 5, 41)
    for lo, hi in zip(edges[:-1], edges[1:]):
        h2 += integrate.quad(density, lo, hi, limit=200, epsrel=1e-11)[0]
    rms = 2 * math.pi * math.sqrt(road["roughness"] * road["speed"]) * math.sqrt(h2 / math.pi)
    assert abs(rms / p["value"] - 1) < 1e-7, (rms, p["value"])


def test_limit_saves_its_admittance_as_a_design(tmp_path):
    """isd.limit(save_spec=...) writes the reduced admittance as a design:
    Model.norms gives the limit's measures for it to 1e-9, and
    Model.to_control's transfer function is the car with k_s || Y2 solved by
    numpy from the document's poles and residues, frequency by frequency."""
    control = pytest.importorskip("control")
    saved = tmp_path / "saved.json"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", isd.IsdWarning)
        doc = isd.limit(
            os.path.join(SPECS, "smith-wang-2004.json"), objective="tyre_load", basis=16, save_spec=str(saved)
        )
    p = doc["points"][0]
    r = p["reduced"]
    name = "tyre_load limit, degree 4"
    model = isd.load(str(saved))
    assert name in model.designs
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", isd.IsdWarning)
        norms = model.norms()[name]
    for m in isd.MEASURES:
        assert norms[m] == pytest.approx(r["measures"][m], rel=1e-9), m
    with open(os.path.join(SPECS, "smith-wang-2004.json"), encoding="utf-8") as f:
        v = json.load(f)["vehicle"]
    ms, mu, kt, ct = v["sprung_mass"], v["unsprung_mass"], v["tyre_stiffness"], v.get("tyre_damping", 0.0)
    ks = p["static_stiffness"]
    sys = model.to_control(name, "suspension_travel")
    for w in (0.5, 3.0, 12.0, 70.0, 400.0):
        s = 1j * w
        k = ks + s * _admittance(r, np.atleast_1d(w))[0]
        t = kt + ct * s
        a11, a22 = ms * s**2 + k, mu * s**2 + k + t
        det = a11 * a22 - k * k
        travel = (k * t - a11 * t) / det  # z_s − z_u per unit road displacement
        assert complex(sys(s)) == pytest.approx(travel, rel=1e-9), w
    # save_spec is the limit's alone
    with pytest.raises(ValueError):
        isd.optimise(os.path.join(SPECS, "smith-wang-2004.json"), "passive", damper=(500, 5000), save_spec="x.json")


def test_limit_keywords():
    """static_stiffness as a tuple, constraints as a list, bad keywords
    refused with the CLI's message."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", isd.IsdWarning)
        doc = isd.limit(
            os.path.join(SPECS, "smith-wang-2004.json"),
            objective="tyre_load",
            static_stiffness=(40000, 60000, 2),
            constraint=["travel<=0.01"],
            basis=16,
        )
    assert [p["static_stiffness"] for p in doc["points"]] == [40000, 60000]
    for p in doc["points"]:
        assert p["measures"]["travel"] <= 0.01 * (1 + 1e-9)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", isd.IsdWarning)
        front = isd.limit(
            os.path.join(SPECS, "smith-wang-2004.json"),
            objectives=["comfort", "tyre_load"],
            points=3,
            basis=16,
        )
    assert front["objectives"] == ["comfort", "tyre_load"] and len(front["points"]) == 3
    assert front["points"][-1]["frontier"]["bound"] is None
    for p in front["points"]:
        assert p["lower_bound"] <= p["value"]
    with pytest.raises(isd.CommandError) as e:
        isd.limit(os.path.join(SPECS, "smith-wang-2004.json"), objective="travel")
    assert e.value.status == 2 and "stiffer damper" in str(e.value)


def test_errors_and_models_survive_pickling():
    """What a multiprocessing pool sends back and forth: a CommandError
    keeps its status and document, a SpecError its file, path and message
    (it is isd.SpecError, importable), a Model its spec."""
    import copy
    import pickle

    path = os.path.join(SPECS, "smith-wang-2004.json")
    with pytest.raises(isd.CommandError) as e:
        isd.optimise(path, "passive", objective="comfort", damper=(500, 5000), constraint=["travel<=1e-9"])
    back = pickle.loads(pickle.dumps(e.value))
    assert type(back) is isd.CommandError and str(back) == str(e.value)
    assert back.status == 2 and back.document == e.value.document
    spec = random_spec(False, False)
    spec["designs"][0]["spring"] = -1.0
    with pytest.raises(isd.SpecError) as s:
        isd.load(spec)
    back = pickle.loads(pickle.dumps(s.value))
    assert type(back) is isd.SpecError and isd.SpecError.__module__ == "isd"
    assert (back.file, back.path, back.message) == (s.value.file, s.value.path, s.value.message)
    assert not back.path.endswith(":")
    model = isd.load(path)
    for twin in (pickle.loads(pickle.dumps(model)), copy.deepcopy(model), copy.copy(model)):
        assert twin.designs == model.designs and twin.norms() == model.norms()


def test_keywords_are_checked_as_python_checks_them():
    path = os.path.join(SPECS, "smith-wang-2004.json")
    for bad in (None, False, (0, 100)):
        with pytest.raises(TypeError, match="inertnace"):
            isd.optimise(path, "passive", damper=(500, 5000), inertnace=bad)
    with pytest.raises(ValueError, match="save_spec"):
        isd.optimise(path, "passive", damper=(500, 5000), **{"save-spec": "x.json"})
    with pytest.raises(ValueError, match="whole number"):
        isd.layouts(path, static_stiffness=(40000, 60000, 2.7))
    with pytest.raises(ValueError, match="min, max, n"):
        isd.limit(path, static_stiffness=(40000, 60000))
    with pytest.raises(ValueError, match="road: missing"):
        isd.norms_grid({"sprung_mass": 250, "unsprung_mass": 35, "tyre_stiffness": 1.5e5}, 5e4, 3e3, 0.0, road={})
    one = isd.norms_grid({"sprung_mass": 250, "unsprung_mass": 35, "tyre_stiffness": 1.5e5}, 5e4, 3e3, 0.0, measures="comfort")
    assert list(one) == ["comfort"]
    spec = random_spec(False, False)
    spec["designs"][0]["name"] = "-soft"
    spec["designs"][0]["spring"] = np.float64(spec["designs"][0]["spring"])
    doc = isd.optimise(spec, "-soft", damper=(500, 5000))
    assert doc["feasible"]
    spec["designs"][0]["damper"] = float("nan")
    with pytest.raises(isd.SpecError, match=r"designs\[0\]\.damper") as e:
        isd.load(spec)
    assert e.value.path == "designs[0].damper"
    with pytest.raises(isd.SpecError, match=r"designs\[0\]\.damper"):
        isd.optimise(spec, "-soft", damper=(500, 5000))
    spec["designs"][0]["damper"] = np.array(1000.0)
    assert isd.load(spec).designs == ["-soft"]
    with pytest.raises(TypeError, match="csv"):
        isd.pareto(path, "passive", ["comfort", "tyre_load"], points=3, csv=True)
    with pytest.raises(TypeError, match="takes a value"):
        isd.optimise(path, "passive", damper=(500, 5000), tolerance=True)
    two = isd.optimise(path, "passive", damper=(500, 5000), inertance=(0, 300),
                       constraint=("travel<=0.01", "tyre_load<=1000"))
    assert [c["measure"] for c in two["constraints"]] == ["travel", "tyre_load"]
    front = isd.pareto(path, "passive", "comfort,tyre_load", points=2, damper=(500, 5000))
    assert front["objectives"] == ["comfort", "tyre_load"]


def test_warnings_point_at_the_callers_line():
    spec = random_spec(False, False)
    spec["designs"][0]["damper"] = 0.0
    model = isd.load(spec)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        model.norms()
        isd.pareto(os.path.join(SPECS, "smith-wang-2004.json"), "passive", ["comfort", "tyre_load"],
                   damper=(500, 5000), inertance=(0, 250), points=6)
    assert caught and all(w.filename == __file__ for w in caught), [(w.filename, str(w.message)) for w in caught]


def test_sizes_beyond_the_machine_raise_memory_error():
    model = isd.load(os.path.join(SPECS, "smith-wang-2004.json"))
    f = np.linspace(1.0, 2.0, 30_000_000)
    with pytest.raises(MemoryError, match="bode"):
        model.bode(f)
    del f
    t = np.linspace(0.0, 1.0, 200_000_000)
    with pytest.raises(MemoryError, match="step"):
        model.step(t)


def test_a_spec_on_a_fifo_nobody_writes_leaves_other_threads_running(tmp_path):
    """Loading blocks only the caller: the GIL is released while it waits
    (and Ctrl-C is answered every 50 ms)."""
    import threading
    import time

    fifo = tmp_path / "spec.json"
    os.mkfifo(fifo)
    threading.Thread(target=lambda: isd.load(fifo), daemon=True).start()
    start = time.monotonic()
    count = 0
    while time.monotonic() - start < 0.5:
        count += 1
    assert count > 1000
    # a writer ends the wait
    with open(fifo, "w") as w:
        json.dump(random_spec(False, False), w)


def test_a_long_simulate_answers_ctrl_c():
    """Ctrl-C stops a long Model.simulate within a block of points (it
    answered only when the whole road was driven)."""
    import signal
    import threading
    import time

    model = isd.load(random_spec(False, True))
    n = 10_000_000
    time_ = np.linspace(0.0, 100.0, n)
    height = 0.01 * np.sin(time_)
    sent, armed = [], [True]

    def handler(signum, frame):
        # a signal after the call (a race with cancel) must not escape
        if armed[0]:
            raise KeyboardInterrupt

    previous = signal.signal(signal.SIGINT, handler)
    timer = threading.Timer(0.3, lambda: (sent.append(time.monotonic()), os.kill(os.getpid(), signal.SIGINT)))
    timer.start()
    try:
        model.simulate(height, time=time_)
        interrupted = False
    except KeyboardInterrupt:
        interrupted, answered = True, time.monotonic()
    finally:
        armed[0] = False
        timer.cancel()
        timer.join()
        signal.signal(signal.SIGINT, previous)
    if not interrupted:
        pytest.skip("this machine drove 10⁷ points before the signal came")
    assert sent and answered - sent[0] < 0.5
