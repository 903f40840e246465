//! Every closed form against an independent method, on random physical
//! parameter sets: the equations of motion solved directly at each frequency,
//! a Lyapunov equation solved with faer, adaptive quadrature of |T(jω)|², and
//! fine RK4 time stepping of the two-mass ODE.

#![allow(clippy::excessive_precision, clippy::needless_range_loop)]

use approx::assert_relative_eq;
use faer::Mat;
use faer::linalg::solvers::Solve;
use isd_tf::*;
use num_complex::Complex64;
use proptest::prelude::*;

mod common;
use common::{physical, quarter_car_parameters};

/// A suspension for the direct solve: its dynamic stiffness `s·Y(s)`
/// evaluated at complex `s` from the elements themselves (no polynomials),
/// and its admittance for the closed form under test.
trait Strut {
    fn ksus(&self, s: Complex64) -> Complex64;
    fn admittance(&self) -> Admittance;
}

impl Strut for ParallelIsd {
    fn ksus(&self, s: Complex64) -> Complex64 {
        self.spring + self.damper * s + self.inertance * s * s
    }
    fn admittance(&self) -> Admittance {
        ParallelIsd::admittance(self)
    }
}

/// Complex admittance of a network by recursion over the tree.
fn network_y(n: &Network, s: Complex64) -> Complex64 {
    match n {
        Network::Spring(k) => *k / s,
        Network::Damper(c) => Complex64::new(*c, 0.0),
        Network::Inerter(b) => *b * s,
        Network::Parallel(b) => b.iter().map(|n| network_y(n, s)).sum(),
        Network::Series(b) => 1.0 / b.iter().map(|n| 1.0 / network_y(n, s)).sum::<Complex64>(),
    }
}

impl Strut for Network {
    fn ksus(&self, s: Complex64) -> Complex64 {
        s * network_y(self, s)
    }
    fn admittance(&self) -> Admittance {
        Network::admittance(self)
    }
}

/// Equations of motion (seed eqs. 3–4) solved at one complex `s`, per unit
/// road displacement: returns (z_s, z_u).
fn direct(v: &Vehicle, d: &impl Strut, s: Complex64) -> (Complex64, Complex64) {
    let ksus = d.ksus(s);
    let tyre = v.tyre_stiffness + v.tyre_damping * s;
    let a11 = v.sprung_mass * s * s + ksus;
    let a12 = -ksus;
    let a22 = v.unsprung_mass * s * s + ksus + tyre;
    let det = a11 * a22 - a12 * a12;
    // [a11 a12; a12 a22] [zs; zu] = [0; tyre]
    let zs = -a12 * tyre / det;
    let zu = a11 * tyre / det;
    (zs, zu)
}

fn direct_output(v: &Vehicle, d: &impl Strut, o: Output, s: Complex64) -> Complex64 {
    let (zs, zu) = direct(v, d, s);
    match o {
        Output::SprungDisplacement => zs,
        Output::UnsprungDisplacement => zu,
        Output::BodyAcceleration => s * s * zs,
        Output::UnsprungAcceleration => s * s * zu,
        Output::SuspensionTravel => {
            // in the coordinates (z_s − z_u, z_u), free of cancellation when
            // the masses move together:
            // [m_s s² + K, m_s s²; −K, m_u s² + T] [y; z_u] = [0; T z_r]
            let ksus = d.ksus(s);
            let tyre = v.tyre_stiffness + v.tyre_damping * s;
            let (a11, a12) = (v.sprung_mass * s * s + ksus, v.sprung_mass * s * s);
            let (a21, a22) = (-ksus, v.unsprung_mass * s * s + tyre);
            -a12 * tyre / (a11 * a22 - a12 * a21)
        }
        Output::TyreLoad => {
            // in coordinates relative to the road, free of cancellation at
            // low frequency: (M s² + C s + K) x = −M s² z_r
            let ksus = d.ksus(s);
            let tyre = v.tyre_stiffness + v.tyre_damping * s;
            let a11 = v.sprung_mass * s * s + ksus;
            let a22 = v.unsprung_mass * s * s + ksus + tyre;
            let det = a11 * a22 - ksus * ksus;
            let (r1, r2) = (-v.sprung_mass * s * s, -v.unsprung_mass * s * s);
            v.tyre_stiffness * (ksus * r1 + a11 * r2) / det
        }
    }
}

/// ‖B/A‖₂² from the controllability Gramian: A_c P + P A_cᵀ + B Bᵀ = 0,
/// solved as a Kronecker linear system with faer's LU.
fn lyapunov_h2(tf: &Tf) -> f64 {
    // Time scaled first, s = σ·s̃ with σ = (a₀/aₙ)^(1/n), so that the
    // companion matrix's entries are balanced (unscaled, a light wheel on a
    // stiff tyre under a heavy body costs the solve 1e-9 relative):
    // ‖H‖₂² = σ·‖H(σ·)‖₂².
    let (a, b) = (tf.den.coeffs(), tf.num.coeffs());
    let n = a.len() - 1;
    let sigma = match (a[0] / a[n]).abs().powf(1.0 / n as f64) {
        x if x.is_normal() => x,
        _ => 1.0,
    };
    let a: Vec<f64> = a
        .iter()
        .enumerate()
        .map(|(j, c)| c * sigma.powi(j as i32))
        .collect();
    let b: Vec<f64> = b
        .iter()
        .enumerate()
        .map(|(j, c)| c * sigma.powi(j as i32))
        .collect();
    let lead = a[n];
    // controllable canonical form of the strictly proper B/A
    let ac = Mat::<f64>::from_fn(n, n, |i, j| {
        if i == n - 1 {
            -a[j] / lead
        } else if j == i + 1 {
            1.0
        } else {
            0.0
        }
    });
    let cvec: Vec<f64> = (0..n)
        .map(|j| b.get(j).copied().unwrap_or(0.0) / lead)
        .collect();
    // (I ⊗ A + A ⊗ I) vec(P) = −vec(B Bᵀ), B = e_n
    let big = Mat::<f64>::from_fn(n * n, n * n, |r, c| {
        let (i, j) = (r % n, r / n);
        let (k, l) = (c % n, c / n);
        let mut v = 0.0;
        if j == l {
            v += ac[(i, k)];
        }
        if i == k {
            v += ac[(j, l)];
        }
        v
    });
    let rhs = Mat::<f64>::from_fn(n * n, 1, |r, _| if r == n * n - 1 { -1.0 } else { 0.0 });
    let p = big.partial_piv_lu().solve(&rhs);
    let mut s = 0.0;
    for i in 0..n {
        for j in 0..n {
            s += cvec[i] * p[(i + j * n, 0)] * cvec[j];
        }
    }
    sigma * s
}

/// Exact ‖·‖₂² of an output from road velocity: the model's polynomials and
/// the H2 linear system in rational arithmetic from the exact binary values
/// of the inputs. On extreme parameters (near-undamped modes six decades
/// apart) floating-point Lyapunov solvers lose digits; this does not.
fn exact_h2(v: &Vehicle, d: &ParallelIsd, o: Output) -> Option<f64> {
    use num_rational::BigRational as Q;
    use num_traits::Zero;
    let q = |x: f64| Q::from_float(x).unwrap();
    let mul = |p: &[Q], r: &[Q]| {
        let mut out = vec![Q::zero(); p.len() + r.len() - 1];
        for (i, a) in p.iter().enumerate() {
            for (j, b) in r.iter().enumerate() {
                out[i + j] += a * b;
            }
        }
        out
    };
    let add = |p: &[Q], r: &[Q]| {
        (0..p.len().max(r.len()))
            .map(|i| {
                p.get(i).cloned().unwrap_or_else(Q::zero)
                    + r.get(i).cloned().unwrap_or_else(Q::zero)
            })
            .collect::<Vec<Q>>()
    };
    let trim = |mut p: Vec<Q>| {
        while p.last().is_some_and(|c| c.is_zero()) {
            p.pop();
        }
        p
    };
    let (ms, mu, kt, ct) = (
        q(v.sprung_mass),
        q(v.unsprung_mass),
        q(v.tyre_stiffness),
        q(v.tyre_damping),
    );
    let p = vec![q(d.spring), q(d.damper), q(d.inertance)];
    let t = vec![kt.clone(), ct];
    let z = Q::zero;
    let a = add(&[z(), z(), ms.clone()], &p);
    let s2p: Vec<Q> = [z(), z()]
        .into_iter()
        .chain(p.iter().map(|c| c * (&ms + &mu)))
        .collect();
    let den = trim(add(
        &add(&[z(), z(), z(), z(), &ms * &mu], &s2p),
        &mul(&t, &a),
    ));
    // velocity numerators (one factor s cancelled)
    let num = trim(match o {
        Output::SuspensionTravel => [z()]
            .into_iter()
            .chain(t.iter().map(|c| -c * &ms))
            .collect(),
        Output::TyreLoad => {
            let inner = add(
                &[z(), z(), &ms * &mu],
                &p.iter().map(|c| c * (&ms + &mu)).collect::<Vec<_>>(),
            );
            [z()]
                .into_iter()
                .chain(inner.iter().map(|c| -c * &kt))
                .collect()
        }
        Output::BodyAcceleration => [z()].into_iter().chain(mul(&t, &p)).collect(),
        _ => unreachable!(),
    });
    exact_h2_of(&den, &num)
}

/// Exact ‖num/den‖₂² (ascending coefficients, `den` trimmed) by the H2
/// linear system in rational arithmetic; `None` when not strictly proper.
fn exact_h2_of(
    den: &[num_rational::BigRational],
    num: &[num_rational::BigRational],
) -> Option<f64> {
    use num_rational::BigRational as Q;
    use num_traits::{ToPrimitive, Zero};
    let n = den.len() - 1;
    if num.len() > n {
        return None;
    }
    let mut m = vec![vec![Q::zero(); n]; n];
    let mut c = vec![Q::zero(); n];
    for r in 0..n {
        for j in 0..n {
            let i = 2 * r as isize - j as isize;
            if (0..=n as isize).contains(&i) {
                let e = &den[i as usize] * Q::from_integer(2.into());
                m[r][j] = if j % 2 == 1 { -e } else { e };
            }
        }
        for i in 0..num.len() {
            if let Some(l) = (2 * r).checked_sub(i).filter(|l| *l < num.len()) {
                let t = &num[i] * &num[l];
                c[r] = if l % 2 == 1 { &c[r] - t } else { &c[r] + t };
            }
        }
    }
    for k in 0..n {
        let p = (k..n).find(|&i| !m[i][k].is_zero())?;
        m.swap(k, p);
        c.swap(k, p);
        for i in k + 1..n {
            let f = &m[i][k] / &m[k][k];
            for j in k..n {
                let x = &f * &m[k][j];
                m[i][j] -= x;
            }
            let x = &f * &c[k];
            c[i] -= x;
        }
    }
    let mut x = vec![Q::zero(); n];
    for i in (0..n).rev() {
        let mut s = c[i].clone();
        for j in i + 1..n {
            s -= &m[i][j] * &x[j];
        }
        x[i] = s / &m[i][i];
    }
    (&x[n - 1] / &den[n]).to_f64()
}

/// Adaptive Gauss–Kronrod (7–15) of `f` on `[a, b]`.
fn gk15(f: &dyn Fn(f64) -> f64, a: f64, b: f64, tol: f64, depth: u32) -> f64 {
    const XK: [f64; 8] = [
        0.991455371120812639,
        0.949107912342758525,
        0.864864423359769073,
        0.741531185599394440,
        0.586087235467691130,
        0.405845151377397167,
        0.207784955007898468,
        0.0,
    ];
    const WK: [f64; 8] = [
        0.022935322010529225,
        0.063092092629978553,
        0.104790010322250184,
        0.140653259715525919,
        0.169004726639267903,
        0.190350578064785410,
        0.204432940075298892,
        0.209482141084727828,
    ];
    const WG: [f64; 4] = [
        0.129484966168869693,
        0.279705391489276668,
        0.381830050505118945,
        0.417959183673469388,
    ];
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let fc = f(c);
    let (mut k, mut g) = (WK[7] * fc, WG[3] * fc);
    for i in 0..7 {
        let s = f(c - h * XK[i]) + f(c + h * XK[i]);
        k += WK[i] * s;
        if i % 2 == 1 {
            g += WG[i / 2] * s;
        }
    }
    let (k, g) = (k * h, g * h);
    // `tol` is an error density (per unit length), so that splitting does
    // not tighten it. Roundoff sets a floor: next to a nearly undamped
    // resonance the direct solve itself cancels to ~1e-12, so asking for
    // more only recurses to the depth limit.
    if (k - g).abs() <= tol * (b - a) || (k - g).abs() <= 1e-12 * k.abs() || depth == 0 {
        k
    } else {
        gk15(f, a, c, tol, depth - 1) + gk15(f, c, b, tol, depth - 1)
    }
}

/// (1/π) ∫₀^∞ |T(jω)|² dω with ω = ω₀ tan θ; T from the direct solve.
fn quadrature_h2(v: &Vehicle, d: &impl Strut, o: Output, scale_hint: f64) -> f64 {
    quadrature_h2_weighted(v, d, o, scale_hint, &|_| Complex64::new(1.0, 0.0), &[])
}

/// As [`quadrature_h2`] for `W(s)·T(s)`, also split at the weighting's
/// corner frequencies `corners` (rad/s).
fn quadrature_h2_weighted(
    v: &Vehicle,
    d: &impl Strut,
    o: Output,
    scale_hint: f64,
    weight: &dyn Fn(Complex64) -> Complex64,
    corners: &[f64],
) -> f64 {
    let w0 = (v.tyre_stiffness / v.unsprung_mass).sqrt();
    let f = |theta: f64| {
        let w = w0 * theta.tan();
        let s = Complex64::new(0.0, w);
        let t = weight(s) * direct_output(v, d, o, s) / s; // from road velocity
        t.norm_sqr() * w0 / theta.cos().powi(2)
    };
    // split at the modes so that every resonance is resolved
    let mut cuts = vec![1e-12, std::f64::consts::FRAC_PI_2 - 1e-12];
    cuts.extend(corners.iter().map(|c| (c / w0).atan()));
    for pole in QuarterCar::new(v, &d.admittance())
        .characteristic()
        .roots()
        .unwrap()
    {
        let th = (pole.norm() / w0).atan();
        for k in [-2.0, -1.0, 0.0, 1.0, 2.0] {
            let th2 = ((pole.norm() + k * pole.re.abs()) / w0).atan();
            if th2 > 1e-12 && th2 < cuts[1] {
                cuts.push(th2);
            }
        }
        cuts.push(th);
    }
    cuts.sort_by(f64::total_cmp);
    cuts.windows(2)
        .map(|w| gk15(&f, w[0], w[1], 1e-12 * scale_hint, 24))
        .sum::<f64>()
        / std::f64::consts::PI
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// The closed-form transfer functions equal the direct solve of the
    /// equations of motion.
    #[test]
    fn transfer_functions_match_equations_of_motion((v, d) in physical(), re in -50.0..50.0f64, im in 0.1..500.0f64) {
        let car = QuarterCar::new(&v, &d.admittance());
        let s = Complex64::new(re, im);
        for o in Output::ALL {
            let a = car.tf(o).eval(s);
            let b = direct_output(&v, &d, o, s);
            prop_assert!((a - b).norm() <= 1e-10 * b.norm().max(1e-300), "{o:?}: {a} vs {b}");
        }
    }

    /// `Tf::bode`'s phase is the sampled phase unwrapped (numpy's `unwrap`)
    /// on a grid fine enough that no step exceeds 180°, its first value in
    /// (−180°, 180°], and its magnitude the exact `|H(jω)|` in dB.
    #[test]
    fn bode_phase_is_the_unwrapped_phase((v, d) in physical()) {
        let car = QuarterCar::new(&v, &d.admittance());
        let f: Vec<f64> = (0..4001).map(|i| 0.01 * 1e5f64.powf(i as f64 / 4000.0)).collect();
        for o in Output::ALL {
            let tf = car.tf(o);
            let bode = tf.bode(&f);
            let mut unwrapped = tf.bode_at_hz(f[0]).phase_deg;
            prop_assert!((bode[0].phase_deg - unwrapped).abs() < 1e-9);
            for (k, &x) in f.iter().enumerate().skip(1) {
                let wrapped = tf.bode_at_hz(x).phase_deg;
                unwrapped += (wrapped - unwrapped + 180.0).rem_euclid(360.0) - 180.0;
                prop_assert!((bode[k].phase_deg - unwrapped).abs() < 1e-6, "{o:?} at {x} Hz: {} vs {unwrapped}", bode[k].phase_deg);
                let db = 20.0 * tf.eval_jw(std::f64::consts::TAU * x).norm().log10();
                prop_assert!((bode[k].magnitude_db - db).abs() < 1e-9 * db.abs().max(1.0));
            }
        }
    }

    /// At any frequency from 1e-300 Hz to 1e300 Hz (where `H(jω)` as it
    /// stands underflows or overflows) `bode_at_hz` is the response the
    /// roots give, `|a/b|·Π|jω − z|/Π|jω − p|` summed in logarithms, and its
    /// phase theirs, wrapped; at everyday frequencies the scaled evaluation
    /// is the plain one.
    #[test]
    fn bode_at_extreme_frequencies_is_what_the_roots_give((v, d) in physical(), e in -300.0..300.0f64) {
        let car = QuarterCar::new(&v, &d.admittance());
        for o in Output::ALL {
            let tf = car.tf(o);
            let (Some(zeros), Some(poles)) = (tf.num.roots(), tf.den.roots()) else { continue };
            let lead = |p: &isd_tf::Poly| *p.coeffs().last().unwrap();
            let ratio = lead(&tf.num) / lead(&tf.den);
            for f in [10f64.powf(e), 1e-300, 1e300] {
                let w = std::f64::consts::TAU * f;
                let s = num_complex::Complex64::new(0.0, w);
                let db = 20.0 * (ratio.abs().log10()
                    + zeros.iter().map(|z| (s - z).norm().log10()).sum::<f64>()
                    - poles.iter().map(|p| (s - p).norm().log10()).sum::<f64>());
                let deg = (if ratio < 0.0 { 180.0 } else { 0.0 })
                    + zeros.iter().map(|z| (s - z).arg().to_degrees()).sum::<f64>()
                    - poles.iter().map(|p| (s - p).arg().to_degrees()).sum::<f64>();
                let b = tf.bode_at_hz(f);
                prop_assert!((b.magnitude_db - db).abs() <= 1e-9 * db.abs().max(1.0), "{o:?} at {f} Hz: {} dB vs {db}", b.magnitude_db);
                let turn = (b.phase_deg - deg) / 360.0;
                prop_assert!((turn - turn.round()).abs() * 360.0 < 1e-6, "{o:?} at {f} Hz: {}° vs {deg}", b.phase_deg);
                prop_assert!(b.phase_deg > -180.0 && b.phase_deg <= 180.0, "{o:?} at {f} Hz: {}°", b.phase_deg);
            }
            for f in [0.01, 1.0, 100.0] {
                let (plain, scaled) = (tf.bode_at_hz(f), tf.scaled_bode_at_hz(f).unwrap());
                prop_assert!((plain.magnitude_db - scaled.magnitude_db).abs() < 1e-9 * plain.magnitude_db.abs().max(1.0));
                prop_assert!((plain.phase_deg - scaled.phase_deg).abs() < 1e-9);
            }
        }
    }

    /// Carrying the continuous phase from point to point (where the roots
    /// bound its change below 90°) gives, bit for bit, the phase the sum
    /// over the roots gives at every point alone, on grids from 3 points to
    /// 3000, fine or coarse, in either direction.
    #[test]
    fn carried_phase_is_the_phase_from_the_roots((v, d) in physical(), points in 3usize..3000, low in -3.0..1.0f64, decades in 0.01..6.0f64, reverse: bool) {
        let car = QuarterCar::new(&v, &d.admittance());
        let mut f: Vec<f64> = (0..points).map(|i| 10f64.powf(low + decades * i as f64 / (points - 1) as f64)).collect();
        if reverse {
            f.reverse();
        }
        for o in Output::ALL {
            let tf = car.tf(o);
            let Some(alone) = tf.phase_from(f[0]) else { continue };
            for (p, &x) in tf.bode(&f).iter().zip(&f) {
                let wrapped = tf.bode_at_hz(x).phase_deg;
                let want = alone.deg(std::f64::consts::TAU * x, wrapped);
                prop_assert_eq!(p.phase_deg, want, "{:?} at {} Hz", o, x);
            }
        }
    }

    /// Closed-form H2 equals the Lyapunov solution (faer) to 1e-9 relative.
    #[test]
    fn h2_matches_lyapunov((v, d) in physical()) {
        let car = QuarterCar::new(&v, &d.admittance());
        for o in [Output::BodyAcceleration, Output::SuspensionTravel, Output::TyreLoad] {
            let tf = car.velocity_tf(o);
            match h2_squared(&tf) {
                Ok(x) => {
                    let y = lyapunov_h2(&tf);
                    prop_assert!((x - y).abs() <= 1e-9 * y, "{o:?}: {x} vs {y}");
                }
                Err(Unbounded::DirectFeedthrough) => {
                    prop_assert!(o == Output::BodyAcceleration && v.tyre_damping > 0.0 && d.inertance > 0.0);
                }
                Err(e) => prop_assert!(false, "{o:?} unexpectedly unbounded: {e}"),
            }
        }
    }

    /// The exact rational function of (k, c, b) agrees with the numeric value.
    #[test]
    fn rational_in_parameters_matches((v, d) in physical()) {
        let vars = [ParallelIsd::SPRING, ParallelIsd::DAMPER, ParallelIsd::INERTER].map(|i| (i, 0.0, 1.0));
        let sym = QuarterCar::with_ring(&v, &d.network().symbolic_admittance(&vars));
        let car = QuarterCar::new(&v, &d.admittance());
        let x = [d.spring, d.damper, d.inertance];
        for m in [Measure::TyreLoad, Measure::Travel] {
            let r = sym.squared_rms_rational(m, &Road::SMITH_WANG).unwrap();
            let exact = car.rms(m, &Road::SMITH_WANG).unwrap();
            prop_assert!((r.eval(&x).sqrt() / exact - 1.0).abs() < 1e-9);
        }
        // comfort: a rational function only when it has no direct feedthrough
        // for generic parameters, i.e. without tyre damping
        let comfort = sym.squared_rms_rational(Measure::Comfort, &Road::SMITH_WANG);
        if v.tyre_damping > 0.0 {
            prop_assert_eq!(comfort, Err(Unbounded::DirectFeedthrough));
        } else {
            let exact = car.rms(Measure::Comfort, &Road::SMITH_WANG).unwrap();
            prop_assert!((comfort.unwrap().eval(&x).sqrt() / exact - 1.0).abs() < 1e-9);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// The compiled rational functions give the numeric closed form's values
    /// (and its verdicts on unboundedness), for every choice of variables.
    #[test]
    fn compiled_functions_match((v, d) in physical(), which in 1usize..8) {
        let vars: Vec<usize> = (0..3).filter(|i| which & (1 << i) != 0).collect();
        // The free leaves start at 1, the fixed ones at the design's values.
        let mut base = d.network();
        for &i in &vars {
            base.set_leaf(i, 1.0);
        }
        let f = RmsFunctions::with_measures(&v, &base, &vars, &Road::SMITH_WANG, &Measure::EVERY).unwrap();
        let values = [d.spring, d.damper, d.inertance];
        let x: Vec<f64> = vars.iter().map(|&i| values[i]).collect();
        prop_assert_eq!(f.design(&x), d.network());
        let got = f.eval(&x);
        let car = QuarterCar::new(&v, &d.admittance());
        for m in Measure::EVERY {
            // (the Wk-weighted comfort too: degree 11–13 per variable)
            match (got.get(m).unwrap(), car.rms(m, &Road::SMITH_WANG)) {
                (Ok(a), Ok(b)) => prop_assert!((a - b).abs() <= 1e-9 * b, "{m:?}: {a} vs {b}"),
                (a, b) => prop_assert_eq!(a, b),
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Nearly undamped designs (dampers down to 1e-6 N·s/m under an
    /// inerter), where the compiled rationals of (k, c, b) cancel past their
    /// digits: every value they give is the design's own closed form to
    /// 1e-6 where that is sure of itself, or withheld.
    #[test]
    fn compiled_functions_never_lose_their_digits_unseen(
        (v, d) in physical(),
        damper in -6.0..3.0f64,
        inertance in 1.0..500.0f64,
    ) {
        let d = ParallelIsd { damper: 10f64.powf(damper), inertance, ..d };
        let base = ParallelIsd { spring: 1.0, damper: 1.0, inertance: 1.0 }.network();
        let f = RmsFunctions::with_measures(&v, &base, &[0, 1, 2], &Road::SMITH_WANG, &Measure::EVERY).unwrap();
        let got = f.eval(&[d.spring, d.damper, d.inertance]);
        let car = QuarterCar::new(&v, &d.admittance());
        for m in Measure::EVERY {
            if let (Ok(a), Ok((b, bound))) = (got.get(m).unwrap(), car.rms_with_error_bound(m, &Road::SMITH_WANG)) {
                if bound <= ILL_CONDITIONED {
                    prop_assert!((a - b).abs() <= 1e-6 * b, "{m:?} of {d:?}: {a} vs {b}");
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    /// Closed-form H2 equals adaptive quadrature of |T(jω)|² computed from
    /// the equations of motion (end to end: derivation and norm).
    #[test]
    fn h2_matches_quadrature((v, d) in physical()) {
        let car = QuarterCar::new(&v, &d.admittance());
        for o in [Output::BodyAcceleration, Output::SuspensionTravel, Output::TyreLoad] {
            if let Ok(x) = car.h2_squared(o) {
                let y = quadrature_h2(&v, &d, o, x);
                prop_assert!((x - y).abs() <= 1e-9 * x, "{o:?}: {x} vs {y}");
            }
        }
    }
}

/// RK4 on the physical ODE `M q̈ + C q̇ + K q = f`, with the tyre-damper
/// impulse `c_t h` as the initial velocity; returns max |·| of
/// (z_s, z̈_s, z_u, z̈_u), refined by a parabola through the three samples
/// around each sampled maximum.
fn rk4_peaks(v: &Vehicle, d: &ParallelIsd, h: f64, t_end: f64, dt: f64) -> [f64; 4] {
    let (ms, mu, b) = (v.sprung_mass, v.unsprung_mass, d.inertance);
    let det = (ms + b) * (mu + b) - b * b;
    let minv = [[(mu + b) / det, b / det], [b / det, (ms + b) / det]];
    let force = |q: [f64; 4]| -> [f64; 2] {
        let (zs, zu, vs, vu) = (q[0], q[1], q[2], q[3]);
        let fsus = d.spring * (zu - zs) + d.damper * (vu - vs);
        let ftyre = v.tyre_stiffness * (h - zu) + v.tyre_damping * (0.0 - vu);
        [fsus, -fsus + ftyre]
    };
    let acc = |q: [f64; 4]| {
        let f = force(q);
        [
            minv[0][0] * f[0] + minv[0][1] * f[1],
            minv[1][0] * f[0] + minv[1][1] * f[1],
        ]
    };
    let rhs = |q: [f64; 4]| {
        let a = acc(q);
        [q[2], q[3], a[0], a[1]]
    };
    let imp = v.tyre_damping * h;
    let mut q = [0.0, 0.0, minv[0][1] * imp, minv[1][1] * imp];
    let sig = |q: [f64; 4]| {
        let a = acc(q);
        [q[0], a[0], q[1], a[1]]
    };
    // whole steps that end exactly at t_end: a peak at the window's end
    // moves with it
    let steps = (t_end / dt).ceil() as usize;
    let dt = t_end / steps as f64;
    let mut hist: Vec<[f64; 4]> = Vec::with_capacity(steps + 1);
    hist.push(sig(q));
    for _ in 0..steps {
        let k1 = rhs(q);
        let k2 = rhs(std::array::from_fn(|i| q[i] + 0.5 * dt * k1[i]));
        let k3 = rhs(std::array::from_fn(|i| q[i] + 0.5 * dt * k2[i]));
        let k4 = rhs(std::array::from_fn(|i| q[i] + dt * k3[i]));
        q = std::array::from_fn(|i| q[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        hist.push(sig(q));
    }
    std::array::from_fn(|j| {
        let (k, _) = hist
            .iter()
            .enumerate()
            .max_by(|a, b| a.1[j].abs().total_cmp(&b.1[j].abs()))
            .unwrap();
        // parabola through three samples around the sampled maximum (the
        // first three when it is the first sample: the peak may lie just
        // after t = 0⁺; the last three when it is the last, where a vertex
        // beyond the window is no peak of it)
        let c = k.clamp(1, hist.len() - 2);
        let (ym, y0, yp) = (hist[c - 1][j].abs(), hist[c][j].abs(), hist[c + 1][j].abs());
        let den = ym - 2.0 * y0 + yp;
        let sampled = hist[k][j].abs();
        if den >= 0.0 {
            return sampled;
        }
        let x = 0.5 * (ym - yp) / den; // vertex offset in steps from c
        if (c - 1 == 0 && x < -1.0) || (c + 2 == hist.len() && x > 1.0) {
            return sampled;
        }
        sampled.max(y0 - 0.125 * (yp - ym).powi(2) / den)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    /// Exact step peaks equal a fine RK4 simulation to 1e-6 relative.
    #[test]
    fn step_peaks_match_time_stepping((v, d) in physical(), h in 0.01..0.2f64) {
        let car = QuarterCar::new(&v, &d.admittance());
        let t_end = 1.5;
        let peaks = car.step_peaks(&StepInput { height: h, duration: t_end, rise_time: 0.0 }).unwrap();
        let wmax = car.characteristic().roots().unwrap().iter().map(|p| p.norm()).fold(0.0, f64::max);
        let dt = 0.002 / wmax;
        let reference = rk4_peaks(&v, &d, h, t_end, dt);
        let exact = [peaks.sprung_displacement.value, peaks.sprung_acceleration.value,
                     peaks.unsprung_displacement.value, peaks.unsprung_acceleration.value];
        for j in 0..4 {
            prop_assert!((exact[j] - reference[j]).abs() <= 1e-6 * reference[j], "{j}: {} vs {}", exact[j], reference[j]);
        }
    }
}

#[test]
fn seed_inertance_from_ball_screw() {
    let disc = ball_screw_inertance(0.02, FlywheelShape::Disc.inertia(1.5, 0.059));
    assert_relative_eq!(disc, 257.67, max_relative = 1e-4);
    // with the paper's 11.8 cm read as the radius the inertance is four times larger
    let r = ball_screw_inertance(0.02, FlywheelShape::Disc.inertia(1.5, 0.118));
    assert_relative_eq!(r, 4.0 * disc, max_relative = 1e-12);
    assert_relative_eq!(FlywheelShape::Ring.inertia(2.0, 0.1), 0.02);
}

#[test]
fn unbounded_measures_say_why() {
    let v = Vehicle {
        sprung_mass: 118.0,
        unsprung_mass: 30.0,
        tyre_stiffness: 2e5,
        tyre_damping: 2000.0,
    };
    let d = ParallelIsd {
        spring: 1e5,
        damper: 1e3,
        inertance: 250.0,
    };
    let car = QuarterCar::new(&v, &d.admittance());
    let m = car.rms_measures(&Road::SMITH_WANG);
    assert_eq!(m.comfort, Err(Unbounded::DirectFeedthrough));
    assert!(m.tyre_load.is_ok() && m.travel.is_ok());
    // displacement under white road velocity drifts
    assert_eq!(
        car.h2_squared(Output::SprungDisplacement),
        Err(Unbounded::PoleAtOrigin)
    );
    // passive with tyre damping: body acceleration is finite
    let passive = QuarterCar::new(
        &v,
        &ParallelIsd {
            inertance: 0.0,
            ..d
        }
        .admittance(),
    );
    assert!(passive.rms(Measure::Comfort, &Road::SMITH_WANG).is_ok());
}

#[test]
fn routh_test_classifies() {
    assert!(is_hurwitz(&[2.0, 3.0, 1.0])); // (s+1)(s+2)
    assert!(!is_hurwitz(&[-2.0, 1.0, 1.0])); // (s+2)(s-1)
    assert!(!is_hurwitz(&[1.0, 0.0, 1.0])); // s²+1, marginal
    // s³ + s² + 2s + 8: all coefficients positive but unstable
    assert!(!is_hurwitz(&[8.0, 2.0, 1.0, 1.0]));
    assert!(is_hurwitz(&[6.0, 11.0, 6.0, 1.0]));
    let t = Tf::new(Poly::new([1.0]), Poly::new([1.0, 0.0, 1.0]));
    assert_eq!(h2_squared(&t), Err(Unbounded::NotAsymptoticallyStable));
}

#[test]
fn modes_are_body_and_wheel_hop() {
    let v = Vehicle {
        sprung_mass: 118.0,
        unsprung_mass: 30.0,
        tyre_stiffness: 2e5,
        tyre_damping: 2000.0,
    };
    let car = QuarterCar::new(
        &v,
        &ParallelIsd {
            spring: 1e5,
            damper: 1e3,
            inertance: 0.0,
        }
        .admittance(),
    );
    let modes = car.modes().unwrap();
    assert_eq!(modes.all.len(), 2);
    assert!(modes.body().natural_frequency_hz < modes.wheel_hop().natural_frequency_hz);
    // near the uncoupled estimates √(k k_t/(k+k_t)/m_s) and √((k+k_t)/m_u)
    let body = (1e5 * 2e5 / 3e5 / 118.0f64).sqrt() / std::f64::consts::TAU;
    let wheel = (3e5 / 30.0f64).sqrt() / std::f64::consts::TAU;
    assert!((modes.body().natural_frequency_hz / body - 1.0).abs() < 0.2);
    assert!((modes.wheel_hop().natural_frequency_hz / wheel - 1.0).abs() < 0.2);
}

#[test]
fn ramp_tends_to_step() {
    let v = Vehicle {
        sprung_mass: 118.0,
        unsprung_mass: 30.0,
        tyre_stiffness: 2e5,
        tyre_damping: 0.0,
    };
    let car = QuarterCar::new(
        &v,
        &ParallelIsd {
            spring: 1e5,
            damper: 1e3,
            inertance: 250.0,
        }
        .admittance(),
    );
    let step = car
        .step_peaks(&StepInput {
            height: 0.11,
            duration: 3.0,
            rise_time: 0.0,
        })
        .unwrap();
    let ramp = car
        .step_peaks(&StepInput {
            height: 0.11,
            duration: 3.0,
            rise_time: 1e-7,
        })
        .unwrap();
    assert_relative_eq!(
        step.sprung_displacement.value,
        ramp.sprung_displacement.value,
        max_relative = 1e-5
    );
    assert_relative_eq!(
        step.unsprung_acceleration.value,
        ramp.unsprung_acceleration.value,
        max_relative = 1e-4
    );
    // a slow ramp barely excites the body: overshoot small
    let slow = car
        .step_peaks(&StepInput {
            height: 0.11,
            duration: 3.0,
            rise_time: 2.0,
        })
        .unwrap();
    assert!(slow.sprung_displacement.value < step.sprung_displacement.value);
}

/// Log-uniform over `[lo, hi]`.
fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

/// Extreme but valid vehicles: masses 1 kg – 10 t, stiffnesses 1 N/m – 1e9 N/m
/// (tyre 1e3 – 1e9), dampings 1e-2 – 1e6 N·s/m, inertances 1e-6 – 1e5 kg.
fn extreme() -> impl Strategy<Value = (Vehicle, ParallelIsd)> {
    (
        log_uniform(1.0, 1e4),
        log_uniform(1.0, 1e4),
        log_uniform(1e3, 1e9),
        prop_oneof![Just(0.0), log_uniform(1e-2, 1e6)],
        log_uniform(1.0, 1e9),
        log_uniform(1e-2, 1e6),
        prop_oneof![Just(0.0), log_uniform(1e-6, 1e5)],
    )
        .prop_map(quarter_car_parameters)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    /// Over the extreme ranges the closed form still equals the exact
    /// (rational-arithmetic) value and the frequency response still equals
    /// the direct solve.
    #[test]
    fn extreme_parameters_stay_accurate((v, d) in extreme(), f in log_uniform(1e-3, 1e4)) {
        let car = QuarterCar::new(&v, &d.admittance());
        let s = Complex64::new(0.0, std::f64::consts::TAU * f);
        for o in Output::ALL {
            let a = car.tf(o).eval_jw(s.im);
            let b = direct_output(&v, &d, o, s);
            prop_assert!((a - b).norm() <= 1e-8 * b.norm(), "{o:?} at {f} Hz: {a} vs {b}");
        }
        let m = car.rms_measures(&Road::SMITH_WANG);
        // accurate, or flagged: the error bound says how many digits to trust
        for meas in Measure::ALL {
            let bound = car.rms_error_bound(meas).unwrap_or(0.0);
            let tol = 1e-9f64.max(10.0 * bound);
            let reference = exact_h2(&v, &d, meas.output());
            match (m.get(meas).unwrap(), reference) {
                (Ok(x), Some(y)) => {
                    let y = Road::SMITH_WANG.rms_factor() * y.sqrt();
                    prop_assert!((x - y).abs() <= tol * y, "{meas:?}: {x} vs {y}, bound {bound:e}");
                }
                (Err(Unbounded::DirectFeedthrough), None) => {}
                (x, y) => prop_assert!(false, "{meas:?}: {x:?} vs {y:?}"),
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    /// The seed layout's straight-line fast path equals the exact
    /// (rational-arithmetic) H2 norms and says "unbounded" for the same
    /// reason as the general path, on physical and extreme parameters.
    #[test]
    fn parallel_closed_form_matches_exact_values(
        (v, d) in prop_oneof![physical(), extreme()],
        zero in 0usize..6,
    ) {
        // exact zeros where they change the structure: spring, damper, both dampers
        let (v, d) = match zero {
            0 => (v, ParallelIsd { spring: 0.0, ..d }),
            1 => (Vehicle { tyre_damping: 0.0, ..v }, ParallelIsd { damper: 0.0, ..d }),
            _ => (v, d),
        };
        let car = QuarterCar::new(&v, &d.admittance());
        let fast = d.rms_measures(&v, &Road::SMITH_WANG);
        let general = car.rms_measures(&Road::SMITH_WANG);
        for meas in Measure::ALL {
            let bound = car.rms_error_bound(meas).unwrap_or(0.0);
            let tol = 1e-9f64.max(10.0 * bound);
            match (fast.get(meas).unwrap(), general.get(meas).unwrap()) {
                (Ok(x), Ok(_)) => {
                    let y = Road::SMITH_WANG.rms_factor() * exact_h2(&v, &d, meas.output()).unwrap().sqrt();
                    prop_assert!((x - y).abs() <= tol * y, "{meas:?}: {x} vs exact {y}, bound {bound:e}");
                }
                (x, y) => prop_assert_eq!(x, y, "{:?}", meas),
            }
        }
    }
}

/// A nearly undamped mode (large inertance locking the masses): the
/// quadrature reference once recursed without end here.
#[test]
fn quadrature_regression_nearly_undamped() {
    let v = Vehicle {
        sprung_mass: 56.656796246833196,
        unsprung_mass: 182.44185083622935,
        tyre_stiffness: 688846.071631412,
        tyre_damping: 0.0,
    };
    let d = ParallelIsd {
        spring: 5701.574082019264,
        damper: 5672.258960647723,
        inertance: 854.6392211683713,
    };
    let car = QuarterCar::new(&v, &d.admittance());
    for o in [
        Output::BodyAcceleration,
        Output::SuspensionTravel,
        Output::TyreLoad,
    ] {
        let x = car.h2_squared(o).unwrap();
        let y = quadrature_h2(&v, &d, o, x);
        assert!((x - y).abs() <= 1e-9 * x, "{o:?}: {x} vs {y}");
    }
}

/// ISO 2631-1 Wk from its factored definition (band limiting, a–v
/// transition, upward step), independent of the expanded polynomials.
fn wk_factored(s: Complex64) -> Complex64 {
    let w = |f: f64| 2.0 * std::f64::consts::PI * f;
    let q1 = std::f64::consts::FRAC_1_SQRT_2;
    let (w1, w2, w3, w4, w5, w6) = (w(0.4), w(100.0), w(12.5), w(12.5), w(2.37), w(3.35));
    let hh = s * s / (s * s + s * w1 / q1 + w1 * w1);
    let hl = w2 * w2 / (s * s + s * w2 / q1 + w2 * w2);
    let ht = (1.0 + s / w3) / (1.0 + s / (0.63 * w4) + s * s / (w4 * w4));
    let hs = (s * s + s * w5 / 0.91 + w5 * w5) / (s * s + s * w6 / 0.91 + w6 * w6);
    hh * hl * ht * hs
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    /// ISO 2631-1 comfort: the closed form (H2 of the Wk-weighted body
    /// acceleration) against quadrature of |Wk·T|², tyre damping and
    /// inerter included, where plain comfort is unbounded.
    #[test]
    fn comfort_iso2631_matches_quadrature((v, d) in physical()) {
        let car = QuarterCar::new(&v, &d.admittance());
        let road = Road::SMITH_WANG;
        let closed = car.rms(Measure::ComfortIso2631, &road).unwrap();
        let corners: Vec<f64> = [0.4, 2.37, 3.35, 12.5, 100.0].iter().map(|f| 2.0 * std::f64::consts::PI * f).collect();
        let h2 = quadrature_h2_weighted(&v, &d, Output::BodyAcceleration, (closed / road.rms_factor()).powi(2), &wk_factored, &corners);
        let quad = road.rms_factor() * h2.sqrt();
        prop_assert!((closed / quad - 1.0).abs() < 1e-9, "{closed} vs {quad}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    /// H∞ peaks from the critical points of |T|² against a dense log scan
    /// of the directly solved equations of motion, refined by golden sections.
    #[test]
    fn hinf_peaks_match_a_dense_scan((v, d) in physical()) {
        let car = QuarterCar::new(&v, &d.admittance());
        for o in Output::ALL {
            let tf = car.tf(o);
            let peak = match hinf_peak(&tf) {
                Ok(p) => p,
                // Acceleration per road displacement rises without bound
                // when tyre damping and an inerter are both present.
                Err(Unbounded::Improper) => {
                    prop_assert!(tf.num.degree() > tf.den.degree());
                    continue;
                }
                Err(e) => return Err(TestCaseError::fail(format!("{o:?}: {e:?}"))),
            };
            let g = |w: f64| direct_output(&v, &d, o, Complex64::new(0.0, w)).norm();
            let w = |i: usize| 2.0 * std::f64::consts::PI * 10f64.powf(-3.0 + 7.0 * i as f64 / 40_000.0);
            let mut scan = g(0.0).max(g(w(40_000)));
            for i in 1..40_000 {
                if g(w(i)) >= g(w(i - 1)) && g(w(i)) >= g(w(i + 1)) {
                    let (mut lo, mut hi) = (w(i - 1), w(i + 1));
                    for _ in 0..100 {
                        let (a, b) = (lo + (hi - lo) * 0.382, lo + (hi - lo) * 0.618);
                        if g(a) < g(b) { lo = a } else { hi = b }
                    }
                    scan = scan.max(g(0.5 * (lo + hi)));
                }
            }
            prop_assert!(peak.gain >= scan * (1.0 - 1e-9), "{o:?}: {} below the scan {scan}", peak.gain);
            prop_assert!(peak.gain <= scan * (1.0 + 1e-9) || peak.frequency_hz.is_none(), "{o:?}: {} above {scan}", peak.gain);
            if let Some(f) = peak.frequency_hz {
                let at = g(2.0 * std::f64::consts::PI * f);
                prop_assert!((at / peak.gain - 1.0).abs() < 1e-9);
            }
        }
    }

    /// Band-limited r.m.s. (partial fractions to logarithms) against
    /// adaptive quadrature over the band, and over [0, ∞) against the H2 norm.
    #[test]
    fn band_limited_h2_matches_quadrature((v, d) in physical(), lo in 0.1..3.0f64, width in 0.5..30.0f64) {
        let car = QuarterCar::new(&v, &d.admittance());
        let two_pi = 2.0 * std::f64::consts::PI;
        for o in [Output::BodyAcceleration, Output::SuspensionTravel, Output::TyreLoad] {
            let tf = car.velocity_tf(o);
            let Some(band) = band_h2_squared(&tf, two_pi * lo, two_pi * (lo + width)).unwrap() else { continue };
            let f = |w: f64| (direct_output(&v, &d, o, Complex64::new(0.0, w)) / Complex64::new(0.0, w)).norm_sqr();
            let quad = gk15(&f, two_pi * lo, two_pi * (lo + width), 1e-13 * band.max(1e-300), 30) / std::f64::consts::PI;
            prop_assert!((band / quad - 1.0).abs() < 1e-8, "{o:?}: {band} vs {quad}");
            if let Ok(h2) = h2_squared(&tf) {
                let all = band_h2_squared(&tf, 0.0, 1e12).unwrap().unwrap();
                prop_assert!((all / h2 - 1.0).abs() < 1e-6, "{o:?}: {all} vs {h2}");
            }
            // the quadrature the closed form falls back on, against it
            let alone = band_quadrature(&tf, two_pi * lo, two_pi * (lo + width)).unwrap();
            prop_assert!((alone / band - 1.0).abs() < 1e-10, "{o:?}: {alone} vs {band}");
        }
    }

    /// An undamped design (no damper, no tyre damping: two modes on the
    /// imaginary axis) has a finite r.m.s. over a band that holds neither
    /// mode — below the body's, between the two, above the wheel's — equal
    /// to the quadrature of the equations of motion solved directly; over
    /// a band holding a mode it is unbounded.
    #[test]
    fn an_undamped_design_has_a_finite_band_value_between_its_modes((v, d) in physical(), spread in 0.1..0.9f64) {
        let v = Vehicle { tyre_damping: 0.0, ..v };
        let undamped = ParallelIsd { damper: 0.0, ..d };
        let car = QuarterCar::new(&v, &undamped.admittance());
        let poles = car.velocity_tf(Output::SuspensionTravel).den.roots().unwrap();
        let mut modes: Vec<f64> = poles.iter().map(|p| p.im.abs()).filter(|w| *w > 0.0).collect();
        modes.sort_by(f64::total_cmp);
        modes.dedup_by(|a, b| (*a / *b - 1.0).abs() < 1e-9);
        prop_assume!(modes.len() == 2 && modes[1] > 1.5 * modes[0]);
        let (w1, w2) = (modes[0], modes[1]);
        let gap = |a: f64, b: f64| (a * (b / a).powf(0.5 * (1.0 - spread)), a * (b / a).powf(0.5 * (1.0 + spread)));
        for (lo, hi) in [gap(0.01 * w1, w1), gap(w1, w2), gap(w2, 100.0 * w2)] {
            for o in [Output::BodyAcceleration, Output::SuspensionTravel, Output::TyreLoad] {
                let tf = car.velocity_tf(o);
                let value = band_h2_squared(&tf, lo, hi).unwrap().unwrap();
                let f = |w: f64| (direct_output(&v, &undamped, o, Complex64::new(0.0, w)) / Complex64::new(0.0, w)).norm_sqr();
                let quad = gk15(&f, lo, hi, 1e-14 * value, 40) / std::f64::consts::PI;
                prop_assert!((value / quad - 1.0).abs() < 1e-9, "{o:?} over {lo}–{hi} rad/s: {value} vs {quad}");
            }
        }
        let tf = car.velocity_tf(Output::SuspensionTravel);
        prop_assert_eq!(band_h2_squared(&tf, 0.5 * w1, 2.0 * w1), Err(Unbounded::NotAsymptoticallyStable));
    }
}

/// Random networks of 2–6 springs, dampers and inerters in series and
/// parallel that carry the static load.
fn network() -> impl Strategy<Value = Network> {
    let leaf = prop_oneof![
        (5e3..3e5f64).prop_map(Network::Spring),
        (200.0..1e4f64).prop_map(Network::Damper),
        (1.0..500.0f64).prop_map(Network::Inerter),
    ];
    leaf.prop_recursive(3, 6, 3, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 2..=3).prop_map(Network::Parallel),
            prop::collection::vec(inner, 2..=3).prop_map(Network::Series),
        ]
    })
    .prop_filter("carries the static load, at most 6 elements", |n| {
        fn leaves(n: &Network) -> usize {
            match n {
                Network::Parallel(b) | Network::Series(b) => b.iter().map(leaves).sum(),
                _ => 1,
            }
        }
        n.static_stiffness() > 0.0 && (2..=6).contains(&leaves(n))
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Any network: transfer functions from the exact admittance against the
    /// equations of motion with the network evaluated element by element,
    /// and the H2 measures against quadrature of |T(jω)|².
    #[test]
    fn networks_match_the_direct_solve_and_quadrature((v, _) in physical(), net in network()) {
        // an everyday network's polynomial form keeps its digits (the spec's
        // check refuses those that do not)
        let (error, at) = net.polynomial_error(&net.admittance(), (0..=140).map(|i| 10f64.powf(-2.0 + i as f64 / 20.0)));
        prop_assert!(error < 1e-10, "{error:e} at {at} rad/s for {net}");
        let car = QuarterCar::new(&v, &net.admittance());
        for o in Output::ALL {
            let tf = car.tf(o);
            for w in [0.3, 4.0, 25.0, 160.0] {
                let s = Complex64::new(0.0, w);
                let (a, b) = (tf.eval_jw(w), direct_output(&v, &net, o, s));
                prop_assert!((a - b).norm() <= 1e-9 * b.norm().max(1e-300), "{o:?} at {w}: {a} vs {b} for {net}");
            }
        }
        // Quadrature of a nearly undamped mode (damping ratio below 1e-3)
        // needs millions of panels: the closed form is checked against the
        // exact-arithmetic route elsewhere; here such cases keep only the
        // frequency-response check.
        let poles = car.characteristic().roots().unwrap();
        let resolvable = poles.iter().all(|p| p.re.abs() >= 1e-3 * p.norm());
        for o in [Output::SuspensionTravel, Output::TyreLoad, Output::BodyAcceleration] {
            match h2_squared(&car.velocity_tf(o)) {
                Ok(_) if !resolvable => {}
                Ok(h2) => {
                    let q = quadrature_h2(&v, &net, o, h2);
                    prop_assert!((h2 / q - 1.0).abs() < 1e-9, "{o:?}: {h2} vs {q} for {net}");
                }
                // Unbounded only for a structural reason the network explains.
                Err(Unbounded::DirectFeedthrough) => prop_assert!(v.tyre_damping > 0.0 && net.total_inertance() > 0.0),
                Err(Unbounded::NotAsymptoticallyStable) => {
                    // A mode on the imaginary axis (a lossless loop), confirmed by the poles.
                    let poles = car.characteristic().roots().unwrap();
                    prop_assert!(poles.iter().any(|p| p.re >= -1e-6 * p.norm()), "{net}: {poles:?}");
                }
                Err(e) => return Err(TestCaseError::fail(format!("{o:?}: {e:?} for {net}"))),
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Any passive network, its static spring taken out (`Y − k/s`) and the
    /// rest written as poles and residues: proven positive-real (no passive
    /// network refused), and beside the spring again the same car to 1e-9
    /// — frequency response and every r.m.s. measure.
    #[test]
    fn a_network_as_poles_and_residues_is_the_network((v, _) in physical(), net in network()) {
        let y = net.admittance();
        // Y = N/(s D′), k = N(0)/D′(0): the rest is (N − k D′)/s over D′
        // (its constant term 0 but for rounding)
        let dp = y.den.unshift(1);
        let k = y.num.coeff(0) / dp.coeff(0);
        prop_assert!((k / net.static_stiffness() - 1.0).abs() < 1e-12);
        let rest = &y.num - &dp.scale(&k);
        let (num, den) = (Poly::new(rest.coeffs().iter().skip(1).copied()), dp);
        let pr = PoleResidue::from_polynomials(&num, &den).unwrap();
        let repeated = pr.poles.iter().enumerate().any(|(i, p)| {
            pr.poles[..i].iter().any(|q| (p - q).norm() <= 1e-6 * p.norm())
        });
        prop_assume!(!repeated && pr.degree() <= 12);
        prop_assert_eq!(pr.check(), Ok(()), "{}: {:?}", net, pr);
        let car = QuarterCar::new(&v, &pr.beside_spring(k).unwrap());
        let reference = QuarterCar::new(&v, &y);
        for o in Output::ALL {
            for w in [0.3, 4.0, 25.0, 160.0] {
                let (a, b) = (car.tf(o).eval_jw(w), reference.tf(o).eval_jw(w));
                prop_assert!((a - b).norm() <= 1e-9 * b.norm().max(1e-300), "{o:?} at {w}: {a} vs {b} for {net}");
            }
        }
        for m in Measure::EVERY {
            // to 1e-9, or to what the two closed forms bound their own errors
            // by (the degree-11 Wk-weighted comfort keeps fewer digits)
            if let Ok((r, rb)) = reference.rms_with_error_bound(m, &Road::SMITH_WANG) {
                let (c, cb) = car.rms_with_error_bound(m, &Road::SMITH_WANG).unwrap();
                prop_assert!((c / r - 1.0).abs() < 1e-9 + 10.0 * (rb + cb), "{m:?}: {c} vs {r} for {net}");
            }
        }
    }
}

/// Every element value of `n` times `k`: the admittance times `k`.
fn scaled(n: &Network, k: f64) -> Network {
    match n {
        Network::Spring(v) => Network::Spring(v * k),
        Network::Damper(v) => Network::Damper(v * k),
        Network::Inerter(v) => Network::Inerter(v * k),
        Network::Parallel(b) => Network::Parallel(b.iter().map(|x| scaled(x, k)).collect()),
        Network::Series(b) => Network::Series(b.iter().map(|x| scaled(x, k)).collect()),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    /// Two identical branches apart in a parallel list are one branch of
    /// doubled values (issue 30: `two series(1e4, 10 kg)` beside a damper
    /// left a spurious undamped mode and an unbounded norm): same
    /// characteristic degree, same measures.
    #[test]
    fn identical_branches_apart_are_one_doubled((v, d) in physical(), x in network()) {
        let (k, c) = (d.spring, d.damper);
        // a branch between them whose denominator is its own (springs and
        // dampers keep a sum's): a Maxwell element
        let z = Network::Series(vec![Network::Spring(2e4), Network::Damper(500.0)]);
        let apart = Network::Parallel(vec![x.clone(), z.clone(), x.clone(), Network::Spring(k), Network::Damper(c)]);
        let one = Network::Parallel(vec![z, scaled(&x, 2.0), Network::Spring(k), Network::Damper(c)]);
        let (a, b) = (QuarterCar::new(&v, &apart.admittance()), QuarterCar::new(&v, &one.admittance()));
        prop_assert_eq!(a.characteristic().degree(), b.characteristic().degree(), "{}", apart);
        for m in Measure::EVERY {
            match (a.rms(m, &Road::SMITH_WANG), b.rms(m, &Road::SMITH_WANG)) {
                (Ok(p), Ok(q)) => prop_assert!((p / q - 1.0).abs() < 1e-9, "{m:?}: {p} vs {q} for {apart}"),
                (p, q) => prop_assert_eq!(p.is_ok(), q.is_ok(), "{:?}: {:?} vs {:?} for {}", m, p, q, apart),
            }
        }
    }
}

/// The network with leaf `index` (depth-first) set to `value`.
fn with_leaf(n: &Network, index: usize, value: f64) -> Network {
    fn go(n: &Network, index: usize, value: f64, next: &mut usize) -> Network {
        match n {
            Network::Parallel(b) => {
                Network::Parallel(b.iter().map(|x| go(x, index, value, next)).collect())
            }
            Network::Series(b) => {
                Network::Series(b.iter().map(|x| go(x, index, value, next)).collect())
            }
            leaf => {
                let here = *next == index;
                *next += 1;
                match (leaf, here) {
                    (Network::Spring(_), true) => Network::Spring(value),
                    (Network::Damper(_), true) => Network::Damper(value),
                    (Network::Inerter(_), true) => Network::Inerter(value),
                    (other, _) => other.clone(),
                }
            }
        }
    }
    go(n, index, value, &mut 0)
}

fn leaf_value(n: &Network, index: usize) -> f64 {
    fn go(n: &Network, index: usize, next: &mut usize) -> Option<f64> {
        match n {
            Network::Parallel(b) | Network::Series(b) => b.iter().find_map(|x| go(x, index, next)),
            Network::Spring(v) | Network::Damper(v) | Network::Inerter(v) => {
                let here = *next == index;
                *next += 1;
                here.then_some(*v)
            }
        }
    }
    go(n, index, &mut 0).expect("leaf exists")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    /// Exact rational functions of chosen network elements (the
    /// optimiser's input) against the numeric closed form of the network
    /// with those elements set.
    #[test]
    fn network_rational_functions_match_the_numeric_closed_form(
        (v, _) in physical(), net in network(), pick in any::<(u8, u8)>(), t in (-1.0..1.0f64, -1.0..1.0f64),
    ) {
        let n = net.leaves();
        let (i, j) = (pick.0 as usize % n, pick.1 as usize % n);
        let chosen: Vec<usize> = if i == j { vec![i] } else { vec![i, j] };
        let vars: Vec<(usize, f64, f64)> = chosen.iter().map(|&k| {
            let x = leaf_value(&net, k);
            (k, x, 0.3 * x)
        }).collect();
        let sym = QuarterCar::with_ring(&v, &net.symbolic_admittance(&vars));
        let point = [t.0, t.1];
        let mut numeric = net.clone();
        for (k, &(leaf, offset, scale)) in vars.iter().enumerate() {
            numeric = with_leaf(&numeric, leaf, offset + scale * point[k]);
        }
        let car = QuarterCar::new(&v, &numeric.admittance());
        for m in Measure::EVERY {
            let (Ok(r), Ok((exact, bound))) = (sym.squared_rms_rational(m, &Road::SMITH_WANG), car.rms_with_error_bound(m, &Road::SMITH_WANG)) else { continue };
            // The reference must have the digits compared: a random network
            // with no damper can leave modes with damping ratios of 1e-8,
            // where the numeric value is flagged or withheld (its own bound).
            if bound > ILL_CONDITIONED {
                continue;
            }
            // The Wk-weighted rational (degree 11–13 in each element),
            // expanded in floating point, keeps fewer digits on a network
            // with no damper: 7.2e-7 seen (against 1.5e-13 for the numeric
            // closed form, checked in exact arithmetic) — within the 1e-6
            // the optimiser holds its designs' values to.
            let tol = if m == Measure::ComfortIso2631 { 1e-6 } else { 1e-7 };
            let got = r.eval(&point[..vars.len()]).sqrt();
            prop_assert!((got / exact - 1.0).abs() < tol, "{m:?}: {got} vs {exact} for {net} with {vars:?}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    /// A spring–inerter branch in series beside the spring and damper, its
    /// inerter or its spring a variable from 0, where the branch carries no
    /// force and the denominator loses a root: numerator and denominator of
    /// every bounded measure share a power of the variable, which is found
    /// and cancelled, and the cancelled ratio at 0 is the design without the
    /// branch, at 1 the numeric closed form.
    #[test]
    fn a_series_element_from_zero_cancels_exactly(
        (v, d) in physical(), k2 in 1e3..3e5f64, b in 1.0..500.0f64, spring_free: bool,
    ) {
        let net = Network::Parallel(vec![
            Network::Spring(d.spring),
            Network::Damper(d.damper),
            Network::Series(vec![Network::Spring(k2), Network::Inerter(b)]),
        ]);
        let (leaf, top) = if spring_free { (2, k2) } else { (3, b) };
        let sym = QuarterCar::with_ring(&v, &net.symbolic_admittance(&[(leaf, 0.0, top)]));
        let without = QuarterCar::new(&v, &Network::Parallel(vec![Network::Spring(d.spring), Network::Damper(d.damper)]).admittance());
        let car = QuarterCar::new(&v, &net.admittance());
        for m in Measure::EVERY {
            let (Ok(r), Ok((limit, bound))) = (sym.squared_rms_rational(m, &Road::SMITH_WANG), without.rms_with_error_bound(m, &Road::SMITH_WANG)) else { continue };
            if bound > ILL_CONDITIONED {
                continue;
            }
            let common = r.num.monomial_gcd(&r.den);
            prop_assert!(common.first().is_some_and(|&e| e >= 1), "{m:?}: no common factor ({common:?})");
            let (num, den) = (r.num.div_monomial(&common), r.den.div_monomial(&common));
            let at = |u: f64| (num.eval(&[u]) / den.eval(&[u])).sqrt();
            // Without a tyre damper the road reaches the wheel through the
            // tyre spring only, its force spectrum falling as 1/ω², and the
            // branch's resonance (at √(k₂/b), off to 0 or infinity) takes
            // nothing with it: the limit is the design without the branch.
            // Under a tyre damper the force c_t·ż_r is white, and comfort
            // keeps what the resonance takes: the limit is not that value.
            if v.tyre_damping == 0.0 {
                prop_assert!((at(0.0) / limit - 1.0).abs() < 1e-7, "{m:?} at 0: {} vs {limit}", at(0.0));
            }
            if let Ok((exact, bound)) = car.rms_with_error_bound(m, &Road::SMITH_WANG) {
                if bound <= ILL_CONDITIONED {
                    prop_assert!((at(1.0) / exact - 1.0).abs() < 1e-7, "{m:?} at 1: {} vs {exact}", at(1.0));
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Leaf access (`elements`, `set_leaf`, `leaf_paths`) agrees with the
    /// independent tree walks above, and `without_inerters` is the limit of
    /// the admittance as every inertance tends to zero.
    #[test]
    fn leaves_and_the_passive_limit(net in network(), pick in any::<u8>()) {
        let n = net.leaves();
        let k = pick as usize % n;
        let elements = net.elements();
        prop_assert_eq!(elements.len(), n);
        prop_assert_eq!(net.leaf_paths().len(), n);
        prop_assert_eq!(elements[k].1, leaf_value(&net, k));
        let mut set = net.clone();
        prop_assert!(set.set_leaf(k, 1234.5));
        prop_assert_eq!(&set, &with_leaf(&net, k, 1234.5));
        prop_assert!(!set.set_leaf(n, 1.0));

        let (passive, map) = net.without_inerters().expect("a spring path survives");
        prop_assert_eq!(map.len(), n);
        let kept = passive.elements();
        for (i, m) in map.iter().enumerate() {
            if let Some(j) = m {
                prop_assert_eq!(kept[*j], elements[i]);
            }
        }
        prop_assert_eq!(map.iter().flatten().count(), kept.len());
        let mut tiny = net.clone();
        for (i, (kind, b)) in elements.iter().enumerate() {
            if *kind == Element::Inerter {
                tiny.set_leaf(i, b * 1e-9);
            }
        }
        for w in [0.7, 9.0, 80.0] {
            let s = Complex64::new(0.0, w);
            let (a, b) = (network_y(&tiny, s), network_y(&passive, s));
            prop_assert!((a - b).norm() <= 1e-5 * b.norm(), "{net} → {passive} at {w}: {a} vs {b}");
        }
    }
}

#[test]
fn leaf_paths_follow_the_spec_syntax() {
    let net = Network::Parallel(vec![
        Network::Spring(36e3),
        Network::Series(vec![Network::Damper(2400.0), Network::Inerter(120.0)]),
    ]);
    assert_eq!(
        net.leaf_paths(),
        [
            "parallel[0].spring",
            "parallel[1].series[0].damper",
            "parallel[1].series[1].inerter"
        ]
    );
    let (passive, map) = net.without_inerters().unwrap();
    assert_eq!(passive, Network::Spring(36e3));
    assert_eq!(map, [Some(0), None, None]);
    let p = ParallelIsd {
        spring: 1.0,
        damper: 2.0,
        inertance: 3.0,
    };
    assert_eq!(ParallelIsd::from_network(&p.network()), Some(p));
    assert_eq!(p.network().admittance(), p.admittance());
}

/// The other tyre reading solved directly: the road acts through the tyre
/// spring only, the tyre damper on the wheel velocity: (z_s, z_u).
fn direct_spring_input(v: &Vehicle, d: &impl Strut, s: Complex64) -> (Complex64, Complex64) {
    let ksus = d.ksus(s);
    let tyre = v.tyre_stiffness + v.tyre_damping * s;
    let a11 = v.sprung_mass * s * s + ksus;
    let a22 = v.unsprung_mass * s * s + ksus + tyre;
    let det = a11 * a22 - ksus * ksus;
    let force = Complex64::new(v.tyre_stiffness, 0.0);
    (ksus * force / det, a11 * force / det)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    /// The tyre-spring reading against its equations of motion, tyre load included.
    #[test]
    fn road_through_the_tyre_spring_matches_its_direct_solve((v, d) in physical()) {
        let car = QuarterCar::new(&v, &d.admittance()).road_through_tyre_spring();
        for w in [0.5, 7.0, 60.0, 400.0] {
            let s = Complex64::new(0.0, w);
            let (zs, zu) = direct_spring_input(&v, &d, s);
            let want = [
                (Output::SprungDisplacement, zs),
                (Output::UnsprungDisplacement, zu),
                (Output::BodyAcceleration, s * s * zs),
                (Output::UnsprungAcceleration, s * s * zu),
                (Output::SuspensionTravel, zs - zu),
                (Output::TyreLoad, v.tyre_stiffness * (zu - 1.0)),
            ];
            for (o, b) in want {
                let a = car.tf(o).eval_jw(w);
                prop_assert!((a - b).norm() <= 1e-8 * b.norm().max(1e-300), "{o:?} at {w}: {a} vs {b}");
                let av = car.velocity_tf(o).eval_jw(w) * s;
                prop_assert!((av - b).norm() <= 1e-8 * b.norm().max(1e-300), "{o:?} per velocity at {w}");
            }
        }
    }

    /// Step energy after 0⁺ (closed form, strictly proper part) against the
    /// exact modal response squared and integrated in closed form over a
    /// window long enough for it to decay, and that integral against
    /// Gauss–Legendre quadrature of the response; the rational function of
    /// the inertance against the numeric value.
    #[test]
    fn step_energy_matches_the_time_domain((v, d) in physical(), spring_input in any::<bool>()) {
        let make = |car: QuarterCar| if spring_input { car.road_through_tyre_spring() } else { car };
        let car = make(QuarterCar::new(&v, &d.admittance()));
        let poles = car.characteristic().roots().unwrap();
        let slowest = poles.iter().map(|p| -p.re).fold(f64::INFINITY, f64::min);
        prop_assume!(slowest > 0.05 && poles.iter().all(|p| -p.re >= 1e-3 * p.norm()));
        let window = 40.0 / slowest;
        let outputs = [Output::BodyAcceleration, Output::UnsprungAcceleration, Output::SuspensionTravel, Output::TyreLoad];
        let response = car.step_response(&outputs, &StepInput { height: 1.0, duration: window, rise_time: 0.0 });
        let Ok(response) = response else { return Ok(()) };
        for (k, o) in outputs.iter().enumerate() {
            let exact = car.step_energy(*o).unwrap();
            let modal = response.integral_of_square(k);
            prop_assert!((modal / exact - 1.0).abs() < 1e-7, "{o:?}: modal {modal} vs closed form {exact}");
        }
        // The closed-form window integral against quadrature, on a short window.
        let short = car.step_response(&outputs, &StepInput { height: 1.0, duration: 0.3, rise_time: 0.0 }).unwrap();
        let fastest = poles.iter().map(|p| p.norm()).fold(0.0, f64::max);
        let panels = ((0.3 * fastest).ceil() as usize * 4).clamp(64, 200_000);
        for k in 0..outputs.len() {
            let q = gauss_legendre(0.0, 0.3, panels, |t| short.eval(t)[k].powi(2));
            let c = short.integral_of_square(k);
            prop_assert!((q / c - 1.0).abs() < 1e-8, "{:?}: quadrature {q} vs closed form {c}", outputs[k]);
        }
        // Exact in the inertance.
        let sym = QuarterCar::with_ring(&v, &d.network().symbolic_admittance(&[(ParallelIsd::INERTER, 0.0, 1.0)]));
        let sym = if spring_input { sym.road_through_tyre_spring() } else { sym };
        let r = sym.step_energy_rational(Output::BodyAcceleration).unwrap();
        let e = car.step_energy(Output::BodyAcceleration).unwrap();
        prop_assert!((r.eval(&[d.inertance]) / e - 1.0).abs() < 1e-8);
    }
}

/// Composite 8-point Gauss–Legendre quadrature of `f` over `[a, b]`.
fn gauss_legendre(a: f64, b: f64, panels: usize, f: impl Fn(f64) -> f64) -> f64 {
    const X: [f64; 4] = [
        0.183_434_642_495_649_8,
        0.525_532_409_916_329,
        0.796_666_477_413_626_7,
        0.960_289_856_497_536_3,
    ];
    const W: [f64; 4] = [
        0.362_683_783_378_362,
        0.313_706_645_877_887_3,
        0.222_381_034_453_374_5,
        0.101_228_536_290_376_3,
    ];
    let h = (b - a) / panels as f64;
    (0..panels)
        .map(|i| {
            let mid = a + (i as f64 + 0.5) * h;
            X.iter()
                .zip(&W)
                .map(|(x, w)| w * (f(mid - 0.5 * h * x) + f(mid + 0.5 * h * x)))
                .sum::<f64>()
                * 0.5
                * h
        })
        .sum()
}

#[test]
fn body_and_wheel_hop_are_vibrations_even_beside_real_network_poles() {
    // Smith & Wang's vehicle with the ISD layout: two real poles beside three pairs.
    let v = Vehicle {
        sprung_mass: 250.0,
        unsprung_mass: 35.0,
        tyre_stiffness: 150e3,
        tyre_damping: 0.0,
    };
    let net = Network::Parallel(vec![
        Network::Spring(50e3),
        Network::Series(vec![
            Network::Inerter(100.0),
            Network::Parallel(vec![Network::Spring(20e3), Network::Damper(3000.0)]),
        ]),
    ]);
    let modes = QuarterCar::new(&v, &net.admittance()).modes().unwrap();
    assert!(
        modes.all.iter().any(|m| m.pole.im == 0.0),
        "the layout has real poles"
    );
    assert!(modes.body().pole.im > 0.0 && modes.wheel_hop().pole.im > 0.0);
    assert!(modes.body().natural_frequency_hz < modes.wheel_hop().natural_frequency_hz);
}

/// Every element of a network multiplied by `f` (admittances scale by `f`).
fn scaled_network(n: &Network, f: f64) -> Network {
    match n {
        Network::Spring(k) => Network::Spring(k * f),
        Network::Damper(c) => Network::Damper(c * f),
        Network::Inerter(b) => Network::Inerter(b * f),
        Network::Parallel(b) => Network::Parallel(b.iter().map(|x| scaled_network(x, f)).collect()),
        Network::Series(b) => Network::Series(b.iter().map(|x| scaled_network(x, f)).collect()),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Physical facts. A passive network never destabilises the quarter car
    /// (no pole right of the imaginary axis: it can only dissipate or store
    /// energy). Multiplying every mass, stiffness, damping and inertance by
    /// the same factor leaves the displacement responses unchanged (the
    /// equations of motion are homogeneous in them). The step response
    /// settles at the road height.
    #[test]
    fn passive_networks_are_stable_scale_free_and_settle((v, _) in physical(), net in network(), f in 1e-3..1e3f64) {
        let car = QuarterCar::new(&v, &net.admittance());
        let poles = car.characteristic().roots().unwrap();
        for p in &poles {
            prop_assert!(p.re <= 1e-7 * p.norm(), "{net}: pole {p} right of the axis");
        }
        let sv = Vehicle {
            sprung_mass: v.sprung_mass * f,
            unsprung_mass: v.unsprung_mass * f,
            tyre_stiffness: v.tyre_stiffness * f,
            tyre_damping: v.tyre_damping * f,
        };
        let scaled = QuarterCar::new(&sv, &scaled_network(&net, f).admittance());
        for o in [Output::SprungDisplacement, Output::UnsprungDisplacement, Output::SuspensionTravel] {
            for w in [0.2, 3.0, 40.0, 500.0] {
                let (a, b) = (car.tf(o).eval_jw(w), scaled.tf(o).eval_jw(w));
                prop_assert!((a - b).norm() <= 1e-9 * a.norm().max(1e-300), "{o:?} at {w}: {a} vs {b}");
            }
        }
        // Settling: decays as exp(Re p · t) for the slowest pole.
        let slowest = poles.iter().map(|p| -p.re).fold(f64::INFINITY, f64::min);
        prop_assume!(slowest > 0.05);
        let t = 40.0 / slowest;
        let h = 0.07;
        let Ok(r) = car.step_response(&[Output::SprungDisplacement, Output::UnsprungDisplacement, Output::TyreLoad], &StepInput { height: h, duration: t, rise_time: 0.0 }) else { return Ok(()) };
        let y = r.eval(t);
        prop_assert!((y[0] / h - 1.0).abs() < 1e-9 && (y[1] / h - 1.0).abs() < 1e-9, "{net}: settles at {y:?}");
        prop_assert!(y[2].abs() < 1e-9 * v.tyre_stiffness * h, "dynamic tyre load vanishes: {}", y[2]);
    }

    /// b → 0 gives the passive results continuously: the r.m.s. measures
    /// (comfort only without tyre damping, where it stays finite) and the
    /// step peaks at a vanishing inertance tend to those without inerter.
    #[test]
    fn vanishing_inertance_gives_the_passive_results((v, d) in physical()) {
        let passive = ParallelIsd { inertance: 0.0, ..d };
        let tiny = ParallelIsd { inertance: 1e-9 * v.unsprung_mass, ..d };
        let (a, b) = (
            QuarterCar::new(&v, &passive.admittance()),
            QuarterCar::new(&v, &tiny.admittance()),
        );
        let road = Road::SMITH_WANG;
        for m in [Measure::TyreLoad, Measure::Travel, Measure::ComfortIso2631] {
            let (x, y) = (a.rms(m, &road).unwrap(), b.rms(m, &road).unwrap());
            prop_assert!((x / y - 1.0).abs() < 1e-6, "{m:?}: {x} vs {y}");
        }
        if v.tyre_damping == 0.0 {
            let (x, y) = (a.rms(Measure::Comfort, &road).unwrap(), b.rms(Measure::Comfort, &road).unwrap());
            prop_assert!((x / y - 1.0).abs() < 1e-6);
        }
        let step = StepInput { height: 0.05, duration: 2.0, rise_time: 0.0 };
        if let (Ok(p), Ok(q)) = (a.step_peaks(&step), b.step_peaks(&step)) {
            prop_assert!((p.sprung_displacement.value / q.sprung_displacement.value - 1.0).abs() < 1e-6);
            prop_assert!((p.unsprung_displacement.value / q.unsprung_displacement.value - 1.0).abs() < 1e-6);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Extreme but valid parameters (masses 1 kg–10 t, stiffnesses up to
    /// 1e9 N/m, inertances 1e-6–1e5 kg): the exact step response is either
    /// refused with a reason, or its squared accelerations and travel,
    /// integrated in closed form from the modes over a window in which the
    /// response has decayed, equal the step energies of the H2 closed form —
    /// two independent routes — wherever the H2 system is not flagged
    /// ill-conditioned.
    #[test]
    fn extreme_step_responses_are_accurate_or_refused((v, d) in extreme()) {
        let car = QuarterCar::new(&v, &d.admittance());
        let bounds: Option<Vec<f64>> = Measure::ALL.iter().map(|&m| car.rms_error_bound(m)).collect();
        let Some(bounds) = bounds else { return Ok(()) };
        prop_assume!(bounds.iter().all(|&b| b <= ILL_CONDITIONED));
        let poles = car.characteristic().roots().unwrap();
        let slowest = poles.iter().map(|p| -p.re).fold(f64::INFINITY, f64::min);
        prop_assume!(slowest > 0.0 && slowest.is_finite());
        let outputs = [Output::BodyAcceleration, Output::SuspensionTravel, Output::TyreLoad];
        let input = StepInput { height: 1.0, duration: 40.0 / slowest, rise_time: 0.0 };
        let Ok(r) = car.step_response(&outputs, &input) else { return Ok(()) };
        for (i, o) in outputs.iter().enumerate() {
            let Ok(e) = car.step_energy(*o) else { continue };
            let m = r.integral_of_square(i);
            prop_assert!((m / e - 1.0).abs() < 1e-6, "{o:?}: modal {m} vs H2 {e} for {v:?} {d:?}");
        }
    }
}

/// Networks of 2–6 elements with extreme values: springs 1 N/m – 1e9 N/m,
/// dampers 1e-2 – 1e6 N·s/m, inerters 1e-6 – 1e5 kg.
fn extreme_network() -> impl Strategy<Value = Network> {
    let leaf = prop_oneof![
        log_uniform(1.0, 1e9).prop_map(Network::Spring),
        log_uniform(1e-2, 1e6).prop_map(Network::Damper),
        log_uniform(1e-6, 1e5).prop_map(Network::Inerter),
    ];
    leaf.prop_recursive(3, 6, 3, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 2..=3).prop_map(Network::Parallel),
            prop::collection::vec(inner, 2..=3).prop_map(Network::Series),
        ]
    })
    .prop_filter("carries the static load, at most 6 elements", |n| {
        n.static_stiffness() > 0.0 && (2..=6).contains(&n.leaves())
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    /// Extreme networks on extreme vehicles, 1e-3 – 1e4 Hz: the frequency
    /// response from the exact admittance equals the element-by-element
    /// direct solve, and each H2 measure equals the exact rational solution
    /// of its H2 system — to 1e-9, or within the error bound the tool
    /// reports (condition number × unit roundoff; `isd norms` warns when
    /// it exceeds 1e-8).
    #[test]
    fn extreme_networks_stay_accurate_or_flagged(
        (v, _) in extreme(),
        net in extreme_network(),
        f in log_uniform(1e-3, 1e4),
    ) {
        use num_rational::BigRational as Q;
        let car = QuarterCar::new(&v, &net.admittance());
        let w = std::f64::consts::TAU * f;
        for o in Output::ALL {
            let (a, b) = (car.tf(o).eval_jw(w), direct_output(&v, &net, o, Complex64::new(0.0, w)));
            prop_assert!((a - b).norm() <= 1e-8 * b.norm(), "{o:?} at {f} Hz: {a} vs {b} for {net} on {v:?}");
        }
        let exact = |p: &Poly| p.coeffs().iter().map(|&c| Q::from_float(c).unwrap()).collect::<Vec<_>>();
        for meas in Measure::ALL {
            let tf = car.velocity_tf(meas.output());
            let bound = car.rms_error_bound(meas).unwrap_or(0.0);
            match h2_squared(&tf) {
                Ok(x) => {
                    let y = exact_h2_of(&exact(&tf.den), &exact(&tf.num)).unwrap();
                    prop_assert!((x - y).abs() <= 1e-9f64.max(10.0 * bound) * y.abs(), "{meas:?}: {x} vs exact {y}, bound {bound:e}, {net} on {v:?}");
                }
                Err(Unbounded::DirectFeedthrough) => prop_assert!(v.tyre_damping > 0.0 && net.total_inertance() > 0.0),
                // Singular to double precision: only with a mode (nearly)
                // on the imaginary axis, damping ratio below 1e-3.
                Err(Unbounded::NumericallySingular) => {
                    let poles = car.characteristic().roots().unwrap();
                    prop_assert!(poles.iter().any(|p| p.re.abs() <= 1e-3 * p.norm()), "{meas:?}: {net}: {poles:?}");
                }
                Err(Unbounded::NotAsymptoticallyStable) => {
                    let poles = car.characteristic().roots().unwrap();
                    prop_assert!(poles.iter().any(|p| p.re >= -1e-6 * p.norm()), "{net}: {poles:?}");
                }
                Err(e) => return Err(TestCaseError::fail(format!("{meas:?}: {e:?} for {net}"))),
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    /// On the physical ranges every finite measure, the ISO-weighted one
    /// (an order-9 H2 system) included, has eight or more right digits by
    /// its own error bound: `isd norms` never flags a physical design.
    #[test]
    fn physical_designs_are_never_flagged((v, d) in physical()) {
        let car = QuarterCar::new(&v, &d.admittance());
        for m in Measure::EVERY {
            if car.rms(m, &Road::SMITH_WANG).is_ok() {
                let bound = car.rms_error_bound(m).unwrap();
                prop_assert!(bound <= ILL_CONDITIONED, "{m:?}: bound {bound:e} for {v:?}, {d:?}");
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    /// Roots of every size at once (the largest up to 1e3, groups 10^2 –
    /// 10^30 apart down to 1e-290, real or in conjugate pairs): each is recovered to 1e-9 relative from
    /// the expanded polynomial, where a single balanced companion matrix
    /// fails (the Newton polygon splits the groups).
    #[test]
    fn roots_of_widely_different_sizes_are_each_accurate(
        top in -2.0f64..3.0,
        groups in proptest::collection::vec((2.0f64..30.0, 0.0f64..1.0, any::<bool>()), 2..5)
    ) {
        // one root (or pair) per group, the largest 10^top, each next one
        // 10^2 – 10^30 smaller, so that the product's coefficients keep
        // every root's digits; groups stop before the product underflows
        let mut e = top;
        let mut product = 0.0;
        let mut want: Vec<Complex64> = Vec::new();
        let mut p = Poly::new([1.0]);
        for (gap, angle, pair) in &groups {
            let r = 10f64.powf(e);
            product += if *pair { 2.0 * e } else { e };
            if product < -290.0 {
                break;
            }
            e -= gap;
            if *pair {
                let z = Complex64::from_polar(r, std::f64::consts::PI * (0.55 + 0.4 * angle));
                p = &p * &Poly::new([z.norm_sqr(), -2.0 * z.re, 1.0]);
                want.extend([z, z.conj()]);
            } else {
                p = &p * &Poly::new([r, 1.0]);
                want.push(Complex64::new(-r, 0.0));
            }
        }
        prop_assume!(want.len() >= 2);
        // every coefficient a normal number (no underflow in building the test)
        prop_assume!(p.coeffs().iter().all(|c| c.abs() >= f64::MIN_POSITIVE && c.is_finite()));
        let got = p.roots().expect("roots");
        prop_assert_eq!(got.len(), want.len());
        for w in &want {
            let best = got.iter().map(|g| (g - w).norm() / w.norm()).fold(f64::INFINITY, f64::min);
            prop_assert!(best < 1e-9, "root {w} recovered to {best:.1e} from {:?}", p.coeffs());
        }
    }

    /// A vanishing spring (the body hangs on the damper alone): the step
    /// peaks tend continuously to their limit, down to 1e-200 N/m, where a
    /// pole of 1e-204 s⁻¹ sits beside the tyre's.
    #[test]
    fn step_peaks_are_continuous_as_the_spring_vanishes((v, d) in physical(), e in 12.0f64..200.0) {
        let peaks = |k: f64| {
            QuarterCar::new(&v, &ParallelIsd { spring: k, ..d }.admittance())
                .step_peaks(&StepInput { height: 0.1, duration: 2.0, rise_time: 0.0 })
        };
        let (Ok(tiny), Ok(small)) = (peaks(10f64.powf(-e)), peaks(1e-12)) else {
            return Ok(());
        };
        for (a, b) in [
            (tiny.sprung_displacement, small.sprung_displacement),
            (tiny.sprung_acceleration, small.sprung_acceleration),
            (tiny.unsprung_displacement, small.unsprung_displacement),
            (tiny.unsprung_acceleration, small.unsprung_acceleration),
        ] {
            prop_assert!((a.value - b.value).abs() <= 1e-8 * b.value, "{} vs {}", a.value, b.value);
        }
    }

    /// A road ramp as its rise time goes to 0: the displacement peaks tend
    /// to the ideal step's (the accelerations with tyre damping grow as
    /// c_t·h/(m_u·τ) during the ramp, which is the model's answer).
    #[test]
    fn ramp_peaks_tend_to_the_ideal_step((v, d) in physical(), e in 12.0f64..300.0) {
        let car = QuarterCar::new(&v, &d.admittance());
        let at = |tau: f64| car.step_peaks(&StepInput { height: 0.1, duration: 2.0, rise_time: tau });
        let (Ok(ramp), Ok(step)) = (at(10f64.powf(-e)), at(0.0)) else { return Ok(()) };
        for (a, b) in [
            (ramp.sprung_displacement, step.sprung_displacement),
            (ramp.unsprung_displacement, step.unsprung_displacement),
        ] {
            prop_assert!((a.value - b.value).abs() <= 1e-9 * b.value, "{} vs {}", a.value, b.value);
        }
        // the body acceleration jumps only through tyre damping and an inerter together
        if v.tyre_damping == 0.0 || d.inertance == 0.0 {
            let (a, b) = (ramp.sprung_acceleration.value, step.sprung_acceleration.value);
            prop_assert!((a - b).abs() <= 1e-9 * b, "{a} vs {b}");
        }
        if v.tyre_damping == 0.0 {
            let (a, b) = (ramp.unsprung_acceleration.value, step.unsprung_acceleration.value);
            prop_assert!((a - b).abs() <= 1e-9 * b, "{a} vs {b}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// The division-free determinant (expansion over column subsets, the
    /// last row added to shared minors) equals faer's LU determinant.
    #[test]
    fn determinant_matches_lu(n in 1usize..9, seed in prop::collection::vec(-3.0..3.0f64, 64)) {
        let m: Vec<Vec<f64>> = (0..n).map(|i| (0..n).map(|j| seed[i * 8 + j]).collect()).collect();
        let lu = Mat::from_fn(n, n, |i, j| m[i][j]).determinant();
        let ours = isd_tf::determinant(&m);
        let scale: f64 = m.iter().map(|r| r.iter().map(|x| x * x).sum::<f64>().sqrt()).product();
        prop_assert!((ours - lu).abs() <= 1e-12 * scale.max(1.0), "{ours} vs {lu}");
    }
}

/// The case that set the ISO comfort tolerance above (found by the proptest
/// in CI): a network of springs and inerters alone under a tyre damper. The
/// numeric closed form is exact to 1e-12; the Wk-weighted rational
/// function 7.2e-7 off, within 1e-6.
#[test]
fn an_undamped_network_iso_rational_against_exact() {
    use num_rational::BigRational as Q;
    let v = Vehicle {
        sprung_mass: 342.1580475113756,
        unsprung_mass: 10.0,
        tyre_stiffness: 899738.2216768524,
        tyre_damping: 2083.4635842404678,
    };
    let net = Network::Series(vec![
        Network::Spring(31412.602868164093),
        Network::Parallel(vec![
            Network::Spring(167831.32566993483),
            Network::Inerter(302.9676666652148),
            Network::Series(vec![
                Network::Inerter(330.2962343925181),
                Network::Spring(216237.23242495087),
            ]),
        ]),
    ]);
    let vars = [
        (4, 216237.23242495087, 0.3 * 216237.23242495087),
        (0, 31412.602868164093, 0.3 * 31412.602868164093),
    ];
    let sym = QuarterCar::with_ring(&v, &net.symbolic_admittance(&vars));
    let t = [-0.5783804049961375, 0.0];
    let numeric = with_leaf(&net, 4, vars[0].1 + vars[0].2 * t[0]);
    let car = QuarterCar::new(&v, &numeric.admittance());
    let m = Measure::ComfortIso2631;
    let rational = sym
        .squared_rms_rational(m, &Road::SMITH_WANG)
        .unwrap()
        .eval(&t)
        .sqrt();
    let closed = car.rms(m, &Road::SMITH_WANG).unwrap();
    let tf = car.measure_tf(m);
    let exact = |p: &Poly| {
        p.coeffs()
            .iter()
            .map(|&c| Q::from_float(c).unwrap())
            .collect::<Vec<_>>()
    };
    let y = exact_h2_of(&exact(&tf.den), &exact(&tf.num))
        .unwrap()
        .sqrt()
        * Road::SMITH_WANG.rms_factor();
    assert!((closed / y - 1.0).abs() < 1e-12, "{closed} vs exact {y}");
    assert!((rational / y - 1.0).abs() < 1e-6, "{rational} vs exact {y}");
}
