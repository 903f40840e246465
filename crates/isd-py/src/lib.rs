//! `isd._isd`: the compiled half of the `isd` Python package. Everything
//! numeric is the same Rust the `isd` command runs (isd-spec, isd-tf,
//! isd-report, isd-cli), so the numbers are the CLI's; `python/isd`
//! wraps these functions in the API a python-control user expects.

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::{PyKeyError, PyMemoryError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

// Named `isd.SpecError`, where the package exports it: an instance pickles
// (a worker's error reaches the parent of a multiprocessing pool).
pyo3::create_exception!(
    isd,
    SpecError,
    PyValueError,
    "A spec that does not validate: `file`, `path` (the field, e.g. `designs[1].inerter.pitch`) and `message`, as the CLI says them."
);

/// A spec error as a Python `SpecError` carrying its file, field path and message.
fn spec_error(py: Python<'_>, e: isd_spec::SpecError) -> PyErr {
    let err = SpecError::new_err(e.to_string());
    let value = err.value(py);
    for (name, text) in [
        ("file", &e.file),
        ("path", &e.location),
        ("message", &e.message),
    ] {
        if let Err(failed) = value.setattr(name, text) {
            return failed;
        }
    }
    err
}

/// A validated spec: the vehicle, the road, the step and the designs.
#[pyclass(frozen, module = "isd")]
struct Model {
    model: isd_spec::Model,
    /// The spec's text, as validated: what a pickled model is rebuilt from.
    text: String,
}

/// `MemoryError` unless `bytes` can be allocated now: the arrays a call is
/// about to fill, asked for up front, so that a size beyond the machine
/// raises instead of aborting the interpreter mid-way.
fn reserve(what: &str, bytes: usize) -> PyResult<()> {
    let mut probe: Vec<u8> = Vec::new();
    probe.try_reserve_exact(bytes).map_err(|_| {
        PyMemoryError::new_err(format!(
            "{what} needs {:.1} GB of memory, which cannot be allocated: ask for fewer points",
            bytes as f64 / 1e9
        ))
    })
}

/// The answer a worker thread sends on `rx`, waited for with the GIL
/// released and signals answered every 50 ms; on a signal's exception,
/// `interrupted()` is called (to stop the worker) and the exception raised.
fn answer<T: Send>(
    py: Python<'_>,
    rx: std::sync::mpsc::Receiver<T>,
    interrupted: impl FnOnce(),
) -> PyResult<T> {
    use std::sync::mpsc::RecvTimeoutError;
    let mut rx = rx;
    loop {
        // the receiver moves through the GIL-free section and back
        let (got, back) =
            py.detach(move || (rx.recv_timeout(std::time::Duration::from_millis(50)), rx));
        rx = back;
        match got {
            Ok(value) => return Ok(value),
            Err(RecvTimeoutError::Timeout) => {
                if let Err(e) = py.check_signals() {
                    interrupted();
                    return Err(e);
                }
            }
            Err(RecvTimeoutError::Disconnected) => {
                return Err(pyo3::exceptions::PyRuntimeError::new_err(
                    "isd's worker thread ended without an answer",
                ));
            }
        }
    }
}

/// `f(cancel)` on a scoped thread while this one waits ([`answer`]): on
/// Ctrl-C `cancel` is set, `f` (which checks it every block of points)
/// stops, and `KeyboardInterrupt` is raised — for work that borrows the
/// caller's arrays.
fn cancellable<T: Send>(
    py: Python<'_>,
    f: impl FnOnce(&std::sync::atomic::AtomicBool) -> T + Send,
) -> PyResult<T> {
    use std::sync::atomic::{AtomicBool, Ordering};
    let cancel = AtomicBool::new(false);
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::scope(|scope| {
        let cancel = &cancel;
        scope.spawn(move || {
            let _ = tx.send(f(cancel));
        });
        // the worker stops at its next block; the scope joins it
        answer(py, rx, || cancel.store(true, Ordering::Relaxed))
    })
}

/// Points between checks of a cancellation flag.
const BLOCK: usize = 1 << 16;

/// `f()` on a thread of its own while this one waits ([`answer`]): Ctrl-C
/// raises `KeyboardInterrupt` at once, the abandoned work running to its
/// end unseen; a spec on a FIFO nobody writes, or a long command, never
/// holds the interpreter.
fn interruptible<T: Send + 'static>(
    py: Python<'_>,
    f: impl FnOnce() -> T + Send + 'static,
) -> PyResult<T> {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    answer(py, rx, || ())
}

/// The output named `name`, or a `KeyError` listing the six.
fn output(name: &str) -> PyResult<isd_tf::Output> {
    name.parse()
        .map_err(|e: isd_tf::UnknownOutput| PyKeyError::new_err(e.to_string()))
}

impl Model {
    fn design(&self, name: &str) -> PyResult<&isd_spec::Design> {
        self.model.design(name).ok_or_else(|| {
            let names: Vec<&str> = self.model.designs.iter().map(|d| d.name.as_str()).collect();
            PyKeyError::new_err(format!("no design {name:?} (the designs are {names:?})"))
        })
    }

    fn car(&self, d: &isd_spec::Design) -> isd_tf::QuarterCar {
        isd_tf::QuarterCar::new(&self.model.vehicle_for(d), &d.suspension.admittance())
    }
}

#[pymethods]
impl Model {
    /// The spec's name.
    #[getter]
    fn name(&self) -> &str {
        &self.model.name
    }

    /// The spec's text, as validated (what `pickle` and `copy` rebuild
    /// the model from).
    #[getter]
    fn text(&self) -> &str {
        &self.text
    }

    /// The speed of the spec's road (m/s).
    #[getter]
    fn road_speed(&self) -> f64 {
        self.model.road.speed
    }

    /// The designs' names, in spec order.
    #[getter]
    fn designs(&self) -> Vec<String> {
        self.model.designs.iter().map(|d| d.name.clone()).collect()
    }

    /// The `isd norms --json` document, as JSON text.
    fn norms_json(&self, py: Python<'_>) -> String {
        let model = &self.model;
        py.detach(|| {
            serde_json::to_string(&isd_report::norms(model, None)).expect("documents serialise")
        })
    }

    /// The `isd step --json` document (peaks), as JSON text.
    fn peaks_json(&self, py: Python<'_>) -> String {
        let model = &self.model;
        py.detach(|| serde_json::to_string(&isd_report::step(model)).expect("documents serialise"))
    }

    /// Per design and output: magnitude (dB), continuous phase (degrees)
    /// and the complex gain per metre of road on frequencies `f` (Hz).
    fn bode<'py>(
        &self,
        py: Python<'py>,
        f: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let f = f.as_slice()?;
        if let Some(x) = f.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
            return Err(PyValueError::new_err(format!(
                "frequencies must be positive and finite (got {x})"
            )));
        }
        // per design and output: dB, degrees and a complex gain per frequency
        let designs = self.model.designs.len();
        reserve(
            "bode",
            f.len().saturating_mul(designs * 6 * 32).saturating_mul(2),
        )?;
        let out = PyDict::new(py);
        for d in &self.model.designs {
            let car = self.car(d);
            let per = PyDict::new(py);
            for o in isd_tf::Output::ALL {
                let tf = car.tf(o);
                let (points, gains) = py.detach(|| {
                    let points = tf.bode(f);
                    let gains: Vec<num_complex::Complex64> =
                        f.iter().map(|&x| tf.gain_at_hz(x)).collect();
                    (points, gains)
                });
                let entry = PyDict::new(py);
                entry.set_item(
                    "magnitude_db",
                    PyArray1::from_iter(py, points.iter().map(|p| p.magnitude_db)),
                )?;
                entry.set_item(
                    "phase_deg",
                    PyArray1::from_iter(py, points.iter().map(|p| p.phase_deg)),
                )?;
                entry.set_item("gain", PyArray1::from_vec(py, gains))?;
                per.set_item(o.name(), entry)?;
            }
            out.set_item(&d.name, per)?;
        }
        Ok(out)
    }

    /// Per design and output (and `tyre_force` where the tyre is damped):
    /// the exact response to the spec's road step at times `t` (s, ≥ 0; 0
    /// means 0⁺); a design whose response cannot be computed maps to the
    /// reason (a string).
    fn step<'py>(
        &self,
        py: Python<'py>,
        t: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let t = t.as_slice()?;
        if let Some(x) = t.iter().find(|x| !(x.is_finite() && **x >= 0.0)) {
            return Err(PyValueError::new_err(format!(
                "times must be finite and not negative (got {x})"
            )));
        }
        let out = PyDict::new(py);
        let signals = self.model.vehicle.time_signals();
        let designs = self.model.designs.len();
        reserve(
            "step",
            t.len()
                .saturating_mul(designs * signals.len() * 8)
                .saturating_mul(2),
        )?;
        for d in &self.model.designs {
            let car = self.car(d);
            let step = self.model.step;
            let signals = &signals;
            let response = cancellable(py, |cancel| {
                car.step_response(signals, &step).map(|r| {
                    let mut columns: Vec<Vec<f64>> = (0..signals.len())
                        .map(|_| Vec::with_capacity(t.len()))
                        .collect();
                    let mut y = vec![0.0; signals.len()];
                    for block in t.chunks(BLOCK) {
                        if cancel.load(std::sync::atomic::Ordering::Relaxed) {
                            break;
                        }
                        for &x in block {
                            r.eval_into(x, &mut y);
                            for (c, &v) in columns.iter_mut().zip(&y) {
                                c.push(v);
                            }
                        }
                    }
                    columns
                })
            })?;
            match response {
                Ok(columns) => {
                    let per = PyDict::new(py);
                    for (o, c) in signals.iter().zip(columns) {
                        per.set_item(o.name(), PyArray1::from_vec(py, c))?;
                    }
                    out.set_item(&d.name, per)?;
                }
                Err(e) => out.set_item(&d.name, e.to_string())?,
            }
        }
        Ok(out)
    }

    /// Per design and output (and `tyre_force` where the tyre is damped):
    /// the exact response to the road of `height` (m) at `time` (s,
    /// increasing), linear between its points, the car at rest on the first
    /// height (`isd simulate`); a design that cannot be driven maps to the
    /// reason (a string).
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        time: PyReadonlyArray1<'py, f64>,
        height: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (t, h) = (time.as_slice()?, height.as_slice()?);
        if t.len() != h.len() || t.len() < 2 {
            return Err(PyValueError::new_err(
                "time and height must have the same length, at least 2",
            ));
        }
        if let Some(i) = (0..t.len())
            .find(|&i| !(t[i].is_finite() && h[i].is_finite()) || (i > 0 && t[i] <= t[i - 1]))
        {
            return Err(PyValueError::new_err(format!(
                "point {i}: times must increase and every value be finite (time {}, height {})",
                t[i], h[i]
            )));
        }
        let signals = self.model.vehicle.time_signals();
        let designs = self.model.designs.len();
        reserve(
            "simulate",
            t.len()
                .saturating_mul(designs * signals.len() * 8)
                .saturating_mul(2),
        )?;
        let out = PyDict::new(py);
        for d in &self.model.designs {
            let car = self.car(d);
            let signals = &signals;
            let columns = cancellable(py, |cancel| {
                let tfs: Vec<isd_tf::Tf> = signals.iter().map(|&s| car.signal_tf(s)).collect();
                car.forced_response(&tfs).map(|mut forced| {
                    let mut columns: Vec<Vec<f64>> = (0..tfs.len())
                        .map(|_| Vec::with_capacity(t.len()))
                        .collect();
                    let mut y = vec![0.0; tfs.len()];
                    for i in 0..t.len() {
                        if i % BLOCK == 0 && cancel.load(std::sync::atomic::Ordering::Relaxed) {
                            break;
                        }
                        let slope = if i + 1 < t.len() {
                            (h[i + 1] - h[i]) / (t[i + 1] - t[i])
                        } else {
                            0.0
                        };
                        forced.next(t[i], h[i], slope, &mut y);
                        for (c, &v) in columns.iter_mut().zip(&y) {
                            c.push(v);
                        }
                    }
                    columns
                })
            })?;
            match columns {
                Ok(columns) => {
                    let per = PyDict::new(py);
                    for (name, c) in signals.iter().zip(columns) {
                        per.set_item(name.name(), PyArray1::from_vec(py, c))?;
                    }
                    out.set_item(&d.name, per)?;
                }
                Err(e) => out.set_item(&d.name, e.to_string())?,
            }
        }
        Ok(out)
    }

    /// The transfer function of `output` per metre of road displacement:
    /// numerator and denominator coefficients in descending powers of `s`
    /// (as `control.tf` takes them).
    fn tf(&self, design: &str, output_name: &str) -> PyResult<(Vec<f64>, Vec<f64>)> {
        let tf = self.car(self.design(design)?).tf(output(output_name)?);
        let descending = |p: &isd_tf::Poly| p.coeffs().iter().rev().copied().collect();
        Ok((descending(&tf.num), descending(&tf.den)))
    }
}

/// Reads and validates a spec file.
#[pyfunction]
fn load_path(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Model> {
    let file = path.display().to_string();
    let text = interruptible(py, move || isd_spec::read(&path))?.map_err(|e| spec_error(py, e))?;
    load_text(py, &text, &file)
}

/// Validates a spec given as JSON text; `file` names it in errors.
#[pyfunction]
fn load_text(py: Python<'_>, text: &str, file: &str) -> PyResult<Model> {
    isd_spec::parse(file, text)
        .map(|model| Model {
            model,
            text: text.to_string(),
        })
        .map_err(|e| spec_error(py, e))
}

/// Runs the `isd` command line `argv` (without the program name) in this
/// process, the GIL released and Ctrl-C answered ([`interruptible`]):
/// `(exit status, what it printed, the error message)`; a refused request
/// may print a document too (an infeasible optimisation's, with
/// `"feasible": false`).
#[pyfunction]
fn run(py: Python<'_>, argv: Vec<String>) -> PyResult<(u8, String, String)> {
    use clap::Parser;
    interruptible(py, move || {
        let cli = match isd_cli::Cli::try_parse_from(std::iter::once("isd".to_string()).chain(argv))
        {
            Ok(cli) => cli,
            Err(e) => return (2, String::new(), e.to_string()),
        };
        let mut out = Vec::new();
        let (status, message) = match isd_cli::run(cli, &mut out) {
            Ok(()) => (0, String::new()),
            Err(f) => (f.status.max(1), f.message),
        };
        (status, String::from_utf8_lossy(&out).into_owned(), message)
    })
}

/// The four r.m.s. measures of parallel spring–damper–inerter designs on
/// one vehicle and road, one design per index of the (equally long)
/// arrays: `(values, codes, reasons)`, `values` and `codes` of shape
/// `(n, m)` (the `m` measures named, in that order), a code `0` for a
/// value and `k + 1` where `reasons[k]` (`isd_tf::Unbounded::ALL[k]`: its
/// text, and whether the value is infinite) says why the value (then NaN)
/// is missing. Compiled once as exact rational functions of the three
/// elements, then evaluated in parallel with the GIL released.
#[pyfunction]
#[allow(clippy::type_complexity, clippy::too_many_arguments)]
fn norms_grid<'py>(
    py: Python<'py>,
    sprung_mass: f64,
    unsprung_mass: f64,
    tyre_stiffness: f64,
    tyre_damping: f64,
    roughness: f64,
    speed: f64,
    spring: PyReadonlyArray1<'py, f64>,
    damper: PyReadonlyArray1<'py, f64>,
    inertance: PyReadonlyArray1<'py, f64>,
    measures: Vec<String>,
) -> PyResult<(
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<u8>>,
    Vec<(String, bool)>,
)> {
    use isd_tf::{Measure, ParallelIsd, RmsFunctions};
    let (k, c, b) = (
        spring.as_slice()?,
        damper.as_slice()?,
        inertance.as_slice()?,
    );
    if k.len() != c.len() || k.len() != b.len() {
        return Err(PyValueError::new_err(
            "spring, damper and inertance must have the same length",
        ));
    }
    for (name, v, least) in [
        ("sprung_mass", sprung_mass, f64::MIN_POSITIVE),
        ("unsprung_mass", unsprung_mass, f64::MIN_POSITIVE),
        ("tyre_stiffness", tyre_stiffness, f64::MIN_POSITIVE),
        ("tyre_damping", tyre_damping, 0.0),
        ("roughness", roughness, f64::MIN_POSITIVE),
        ("speed", speed, f64::MIN_POSITIVE),
    ] {
        if !(v.is_finite() && v >= least) {
            return Err(PyValueError::new_err(format!(
                "{name} must be {} and finite (got {v})",
                if least > 0.0 {
                    "positive"
                } else {
                    "non-negative"
                }
            )));
        }
    }
    for (name, xs) in [("spring", k), ("damper", c), ("inertance", b)] {
        if let Some(x) = xs.iter().find(|x| !(x.is_finite() && **x >= 0.0)) {
            return Err(PyValueError::new_err(format!(
                "{name} must be finite and not negative (got {x})"
            )));
        }
    }
    let vehicle = isd_tf::Vehicle {
        sprung_mass,
        unsprung_mass,
        tyre_stiffness,
        tyre_damping,
    };
    let road = isd_tf::Road { roughness, speed };
    let base = ParallelIsd {
        spring: 1.0,
        damper: 1.0,
        inertance: 1.0,
    }
    .network();
    let leaves = [
        ParallelIsd::SPRING,
        ParallelIsd::DAMPER,
        ParallelIsd::INERTER,
    ];
    let measures: Vec<Measure> = measures
        .iter()
        .map(|m| m.parse())
        .collect::<Result<_, isd_tf::UnknownMeasure>>()
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    if measures.is_empty() || (1..measures.len()).any(|i| measures[..i].contains(&measures[i])) {
        return Err(PyValueError::new_err(
            "measures must name at least one measure, each once",
        ));
    }
    let n = k.len();
    let width = measures.len();
    // the values and codes here, and numpy's masked copies of them
    reserve("norms_grid", n.saturating_mul(width * 9).saturating_mul(3))?;
    let (values, codes) = py
        .detach(|| {
            let f = RmsFunctions::with_measures(&vehicle, &base, &leaves, &road, &measures)?;
            let mut values = vec![0.0f64; n * width];
            let mut codes = vec![0u8; n * width];
            values
                .par_chunks_mut(width)
                .zip(codes.par_chunks_mut(width))
                .enumerate()
                .for_each(|(i, (v, code))| {
                    let at = f.eval(&[k[i], c[i], b[i]]);
                    for (j, &m) in measures.iter().enumerate() {
                        // Every measure was compiled, so `get` always has it.
                        match at.get(m) {
                            Some(Ok(x)) => v[j] = x,
                            missing => {
                                v[j] = f64::NAN;
                                code[j] = missing
                                    .and_then(|r| r.err())
                                    .and_then(|u| {
                                        isd_tf::Unbounded::ALL.iter().position(|w| *w == u)
                                    })
                                    .map_or(u8::MAX, |p| p as u8 + 1);
                            }
                        }
                    }
                });
            Ok::<_, isd_tf::CompileError>((values, codes))
        })
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let shape = [n, width];
    Ok((
        PyArray1::from_vec(py, values).reshape(shape)?,
        PyArray1::from_vec(py, codes).reshape(shape)?,
        isd_tf::Unbounded::ALL
            .iter()
            .map(|u| (u.to_string(), u.is_infinite()))
            .collect(),
    ))
}

/// The flags of the `isd` subcommand `command`, without dashes, each with
/// what it takes: `"switch"` (no value), `"value"` (one) or `"repeat"`
/// (one per use, repeatable): what keyword options it takes, and how.
#[pyfunction]
fn flags(command: &str) -> PyResult<Vec<(String, &'static str)>> {
    use clap::{ArgAction, CommandFactory};
    let cli = isd_cli::Cli::command();
    let sub = cli
        .find_subcommand(command)
        .ok_or_else(|| PyValueError::new_err(format!("no isd command {command:?}")))?;
    Ok(sub
        .get_arguments()
        .filter_map(|a| {
            let kind = match a.get_action() {
                ArgAction::Append => "repeat",
                action if action.takes_values() => "value",
                _ => "switch",
            };
            a.get_long().map(|long| (long.to_string(), kind))
        })
        .collect())
}

/// The compiled module.
#[pymodule]
fn _isd(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Model>()?;
    m.add("OUTPUTS", isd_tf::Output::ALL.map(|o| o.name()).to_vec())?;
    m.add(
        "MEASURES",
        isd_tf::Measure::EVERY.map(|m| m.name()).to_vec(),
    )?;
    m.add("SpecError", m.py().get_type::<SpecError>())?;
    m.add_function(wrap_pyfunction!(load_path, m)?)?;
    m.add_function(wrap_pyfunction!(load_text, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(flags, m)?)?;
    m.add_function(wrap_pyfunction!(norms_grid, m)?)?;
    Ok(())
}
