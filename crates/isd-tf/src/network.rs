//! Suspension networks between the sprung and unsprung masses, described by
//! their admittance: force per relative velocity, rational in `s`.

use crate::multipoly::MultiPoly;
use crate::poly::Poly;
use crate::ring::Ring;
use std::f64::consts::PI;

/// How a flywheel's mass is distributed about its axis.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FlywheelShape {
    /// Uniform solid disc: `I = ½ m r²`.
    #[default]
    Disc,
    /// Thin ring, mass at the rim: `I = m r²`.
    Ring,
}

impl FlywheelShape {
    /// Moment of inertia (kg·m²) of a flywheel of `mass` (kg) and `radius` (m).
    pub fn inertia(self, mass: f64, radius: f64) -> f64 {
        match self {
            FlywheelShape::Disc => 0.5 * mass * radius * radius,
            FlywheelShape::Ring => mass * radius * radius,
        }
    }
}

/// Inertance (kg) of a ball-screw inerter, `b = (2π/p)²·I_f` (seed eq. 5).
///
/// ```
/// let b = isd_tf::ball_screw_inertance(0.02, isd_tf::FlywheelShape::Disc.inertia(1.5, 0.059));
/// assert!((b - 257.67).abs() < 0.01);
/// ```
pub fn ball_screw_inertance(pitch: f64, flywheel_inertia: f64) -> f64 {
    let g = 2.0 * PI / pitch;
    g * g * flywheel_inertia
}

/// A rational admittance `Y(s) = num(s) / den(s)`: force per relative velocity.
#[derive(Clone, Debug, PartialEq)]
pub struct Admittance<R: Ring = f64> {
    /// Numerator of `Y(s)`.
    pub num: Poly<R>,
    /// Denominator of `Y(s)`.
    pub den: Poly<R>,
}

impl<R: Ring> Admittance<R> {
    /// The dynamic stiffness `s·Y(s) = P(s)/Q(s)` (force per relative
    /// displacement), with common factors of `s` cancelled exactly.
    pub fn dynamic_stiffness(&self) -> (Poly<R>, Poly<R>) {
        let p = self.num.shift(1);
        let zeros = p
            .coeffs()
            .iter()
            .zip(self.den.coeffs())
            .take_while(|(a, b)| a.is_zero() && b.is_zero())
            .count();
        (p.unshift(zeros), self.den.unshift(zeros))
    }
}

/// The seed's layout: spring `k`, damper `c` and inerter `b` in parallel,
/// `Y(s) = k/s + c + b·s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParallelIsd {
    /// Spring stiffness `k` (N/m).
    pub spring: f64,
    /// Damping coefficient `c` (N·s/m).
    pub damper: f64,
    /// Inertance `b` (kg); zero for a passive suspension.
    pub inertance: f64,
}

impl ParallelIsd {
    /// Leaf index of the spring in [`ParallelIsd::network`].
    pub const SPRING: usize = 0;
    /// Leaf index of the damper in [`ParallelIsd::network`].
    pub const DAMPER: usize = 1;
    /// Leaf index of the inerter in [`ParallelIsd::network`].
    pub const INERTER: usize = 2;

    /// The numeric admittance.
    pub fn admittance(&self) -> Admittance {
        Admittance {
            num: Poly::new([self.spring, self.damper, self.inertance]),
            den: Poly::new([0.0, 1.0]),
        }
    }

    /// The same layout as a network, `parallel(spring, damper, inerter)`,
    /// leaves [`ParallelIsd::SPRING`], [`ParallelIsd::DAMPER`] and
    /// [`ParallelIsd::INERTER`]: what the optimiser and sweeps vary.
    pub fn network(&self) -> Network {
        Network::Parallel(vec![
            Network::Spring(self.spring),
            Network::Damper(self.damper),
            Network::Inerter(self.inertance),
        ])
    }

    /// The layout of [`ParallelIsd::network`], when `network` is one.
    pub fn from_network(network: &Network) -> Option<Self> {
        match network {
            Network::Parallel(b) => match b[..] {
                [
                    Network::Spring(spring),
                    Network::Damper(damper),
                    Network::Inerter(inertance),
                ] => Some(ParallelIsd {
                    spring,
                    damper,
                    inertance,
                }),
                _ => None,
            },
            _ => None,
        }
    }
}

/// The kind of a network leaf.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Element {
    /// Spring (N/m).
    Spring,
    /// Damper (N·s/m).
    Damper,
    /// Inerter (kg).
    Inerter,
}

impl Element {
    /// Its spec name.
    pub fn name(self) -> &'static str {
        match self {
            Element::Spring => "spring",
            Element::Damper => "damper",
            Element::Inerter => "inerter",
        }
    }

    /// The SI unit of its value.
    pub fn unit(self) -> &'static str {
        match self {
            Element::Spring => "N/m",
            Element::Damper => "N·s/m",
            Element::Inerter => "kg",
        }
    }
}

/// A spring–damper–inerter network between the sprung and unsprung
/// masses: leaves and series/parallel combinations of subnetworks.
#[derive(Clone, Debug, PartialEq)]
pub enum Network {
    /// Spring of stiffness `k` (N/m): `Y = k/s`.
    Spring(f64),
    /// Damper `c` (N·s/m): `Y = c`.
    Damper(f64),
    /// Inerter `b` (kg): `Y = b·s`.
    Inerter(f64),
    /// Branches side by side: admittances add.
    Parallel(Vec<Network>),
    /// Branches end to end: impedances (1/Y) add.
    Series(Vec<Network>),
}

impl<R: Ring> Admittance<R> {
    /// Cancels common powers of `s` from numerator and denominator.
    fn reduced(self) -> Self {
        let zeros = self
            .num
            .coeffs()
            .iter()
            .zip(self.den.coeffs())
            .take_while(|(a, b)| a.is_zero() && b.is_zero())
            .count();
        Admittance {
            num: self.num.unshift(zeros),
            den: self.den.unshift(zeros),
        }
    }

    /// `a/b + c/d`, over the shared denominator when `b = d` exactly.
    fn sum(x: &Self, y: &Self) -> Self {
        if x.den == y.den {
            Admittance {
                num: &x.num + &y.num,
                den: x.den.clone(),
            }
            .reduced()
        } else {
            Admittance {
                num: &(&x.num * &y.den) + &(&y.num * &x.den),
                den: &x.den * &y.den,
            }
            .reduced()
        }
    }

    fn inverse(&self) -> Self {
        Admittance {
            num: self.den.clone(),
            den: self.num.clone(),
        }
    }
}

impl Network {
    /// The admittance `Y(s)`, derived exactly: parallel branches add
    /// admittances, series branches add impedances. Common factors are
    /// cancelled exactly where they arise structurally: powers of `s` (a
    /// spring in parallel with a spring, a series damper–inerter beside a
    /// spring) and identical denominators of parallel branches (repeated
    /// identical branches); no numerical root matching is attempted.
    ///
    /// ```
    /// use isd_tf::{Network, ParallelIsd};
    /// // Spring, damper and inerter in parallel: the seed's layout.
    /// let n = Network::Parallel(vec![Network::Spring(5e4), Network::Damper(3e3), Network::Inerter(100.0)]);
    /// let (p, q) = n.admittance().dynamic_stiffness();
    /// let (pp, qp) = ParallelIsd { spring: 5e4, damper: 3e3, inertance: 100.0 }.admittance().dynamic_stiffness();
    /// assert_eq!((p.coeffs(), q.coeffs()), (pp.coeffs(), qp.coeffs()));
    /// ```
    pub fn admittance(&self) -> Admittance {
        self.admittance_in(&mut |_, v| v)
    }

    /// The admittance with leaf `i` (depth-first, from 0) equal to
    /// `offset + scale·tⱼ` for each listed `(i, offset, scale)` (variable
    /// `j` is the position in the list) and the other leaves fixed: the
    /// optimiser's exact rational functions of chosen element values.
    pub fn symbolic_admittance(&self, variables: &[(usize, f64, f64)]) -> Admittance<MultiPoly> {
        self.admittance_in(&mut |i, v| match variables.iter().position(|q| q.0 == i) {
            Some(j) => {
                let (_, offset, scale) = variables[j];
                MultiPoly::constant(offset) + MultiPoly::var(j) * &MultiPoly::constant(scale)
            }
            None => MultiPoly::constant(v),
        })
    }

    /// `Y(jω)` evaluated branch by branch in complex arithmetic, never as one
    /// polynomial ratio: well-conditioned at any size, the reference
    /// [`Network::polynomial_error`] checks the polynomial form against.
    pub fn admittance_at(&self, omega: f64) -> num_complex::Complex64 {
        use num_complex::Complex64;
        let s = Complex64::new(0.0, omega);
        match self {
            Network::Spring(k) => *k / s,
            Network::Damper(c) => Complex64::from(*c),
            Network::Inerter(b) => *b * s,
            Network::Parallel(list) => list.iter().map(|n| n.admittance_at(omega)).sum(),
            Network::Series(list) => {
                1.0 / list
                    .iter()
                    .map(|n| 1.0 / n.admittance_at(omega))
                    .sum::<Complex64>()
            }
        }
    }

    /// The worst relative disagreement of the polynomial form `y` (this
    /// network's [`Network::admittance`]) with [`Network::admittance_at`]
    /// over `omegas` (rad/s), and where it is: the digits the polynomial
    /// form keeps. A large network's coefficients (degree 40 and more) can
    /// keep none, and every closed form built on them is then wrong.
    /// Frequencies where either evaluation leaves the floating-point range
    /// are skipped.
    pub fn polynomial_error(
        &self,
        y: &Admittance,
        omegas: impl IntoIterator<Item = f64>,
    ) -> (f64, f64) {
        let mut worst = (0.0, 0.0);
        for w in omegas {
            let exact = self.admittance_at(w);
            let form = y.num.eval_jw(w) / y.den.eval_jw(w);
            if !(exact.norm().is_normal() && form.norm().is_finite()) {
                continue;
            }
            let e = (form - exact).norm() / exact.norm();
            if e > worst.0 {
                worst = (e, w);
            }
        }
        worst
    }

    /// The number of leaves (elements).
    pub fn leaves(&self) -> usize {
        match self {
            Network::Parallel(b) | Network::Series(b) => b.iter().map(Network::leaves).sum(),
            _ => 1,
        }
    }

    /// The leaves depth-first, as `(kind, value)`.
    pub fn elements(&self) -> Vec<(Element, f64)> {
        let mut out = Vec::with_capacity(self.leaves());
        self.visit(&mut |_, n| match n {
            Network::Spring(k) => out.push((Element::Spring, *k)),
            Network::Damper(c) => out.push((Element::Damper, *c)),
            Network::Inerter(b) => out.push((Element::Inerter, *b)),
            _ => {}
        });
        out
    }

    /// Each leaf's path in the spec's syntax, depth-first:
    /// `parallel[1].series[0].damper` (just `spring` for a lone leaf).
    pub fn leaf_paths(&self) -> Vec<String> {
        let mut out = Vec::with_capacity(self.leaves());
        self.visit(&mut |path, n| {
            if let Some(kind) = n.kind() {
                out.push(if path.is_empty() {
                    kind.name().to_string()
                } else {
                    format!("{path}.{}", kind.name())
                });
            }
        });
        out
    }

    /// Calls `f(path of the node, node)` on every node, depth-first, parents first.
    fn visit(&self, f: &mut impl FnMut(&str, &Network)) {
        fn go(n: &Network, path: &str, f: &mut impl FnMut(&str, &Network)) {
            f(path, n);
            if let Network::Parallel(b) | Network::Series(b) = n {
                let name = if matches!(n, Network::Series(_)) {
                    "series"
                } else {
                    "parallel"
                };
                for (i, child) in b.iter().enumerate() {
                    let sep = if path.is_empty() { "" } else { "." };
                    go(child, &format!("{path}{sep}{name}[{i}]"), f);
                }
            }
        }
        go(self, "", f)
    }

    /// A leaf's kind; `None` for a node.
    fn kind(&self) -> Option<Element> {
        match self {
            Network::Spring(_) => Some(Element::Spring),
            Network::Damper(_) => Some(Element::Damper),
            Network::Inerter(_) => Some(Element::Inerter),
            _ => None,
        }
    }

    /// `true` when leaf `index` (depth-first) lies in a series chain, which
    /// it leaves without force at the value 0: the network then changes
    /// (a spring–inerter branch loses its resonance, at a frequency that
    /// tends to 0 or infinity as the element does), so that a measure's
    /// value at 0 may differ from its limit there.
    pub fn in_series(&self, index: usize) -> bool {
        self.series_chain(index).is_some()
    }

    /// The innermost series chain leaf `index` lies in, as the chain's
    /// number among the nodes depth-first; `None` outside any chain. Two
    /// leaves of one chain both at 0 leave a corner whose limit depends on
    /// how it is approached (the branch's resonance √(k/b) anywhere).
    pub fn series_chain(&self, index: usize) -> Option<usize> {
        // (leaves counted in `next`, nodes in `node`; the found leaf's chain)
        fn go(
            n: &Network,
            index: usize,
            next: &mut usize,
            node: &mut usize,
            chain: Option<usize>,
        ) -> Option<Option<usize>> {
            let here = *node;
            *node += 1;
            match n {
                Network::Spring(_) | Network::Damper(_) | Network::Inerter(_) => {
                    *next += 1;
                    (*next - 1 == index).then_some(chain)
                }
                Network::Parallel(b) => b.iter().find_map(|c| go(c, index, next, node, chain)),
                Network::Series(b) => b.iter().find_map(|c| go(c, index, next, node, Some(here))),
            }
        }
        go(self, index, &mut 0, &mut 0, None).flatten()
    }

    /// Sets leaf `index`'s (depth-first) value; `false` when there is no such leaf.
    pub fn set_leaf(&mut self, index: usize, value: f64) -> bool {
        fn go(n: &mut Network, index: usize, value: f64, next: &mut usize) -> bool {
            match n {
                Network::Spring(v) | Network::Damper(v) | Network::Inerter(v) => {
                    *next += 1;
                    if *next - 1 == index {
                        *v = value;
                        return true;
                    }
                    false
                }
                Network::Parallel(b) | Network::Series(b) => {
                    b.iter_mut().any(|c| go(c, index, value, next))
                }
            }
        }
        go(self, index, value, &mut 0)
    }

    /// The passive network the design tends to as every inertance tends to
    /// zero: inerters removed, a series chain through one removed (it
    /// carries no force), one-branch nodes collapsed. With it, where each
    /// leaf went (`None` for removed ones). `None` when nothing is left.
    pub fn without_inerters(&self) -> Option<(Network, Vec<Option<usize>>)> {
        fn go(n: &Network, kept: &mut usize, map: &mut Vec<Option<usize>>) -> Option<Network> {
            match n {
                Network::Inerter(_) => {
                    map.push(None);
                    None
                }
                Network::Spring(_) | Network::Damper(_) => {
                    map.push(Some(*kept));
                    *kept += 1;
                    Some(n.clone())
                }
                Network::Parallel(b) | Network::Series(b) => {
                    let series = matches!(n, Network::Series(_));
                    let start = map.len();
                    let kept_at = *kept;
                    let children: Vec<Option<Network>> =
                        b.iter().map(|c| go(c, kept, map)).collect();
                    let open = series && children.iter().any(Option::is_none);
                    let mut left: Vec<Network> = children.into_iter().flatten().collect();
                    if open || left.is_empty() {
                        // Nothing of this node survives: unmap its leaves.
                        for m in &mut map[start..] {
                            *m = None;
                        }
                        *kept = kept_at;
                        return None;
                    }
                    Some(match left.len() {
                        1 => left.pop().expect("one branch"),
                        _ if series => Network::Series(left),
                        _ => Network::Parallel(left),
                    })
                }
            }
        }
        let (mut kept, mut map) = (0, Vec::with_capacity(self.leaves()));
        go(self, &mut kept, &mut map).map(|n| (n, map))
    }

    /// The admittance over any [`Ring`], each leaf's value given by
    /// `value(depth-first index, numeric value)`.
    fn admittance_in<R: Ring>(&self, value: &mut impl FnMut(usize, f64) -> R) -> Admittance<R> {
        let mut next = 0;
        self.admittance_from(value, &mut next)
    }

    fn admittance_from<R: Ring>(
        &self,
        value: &mut impl FnMut(usize, f64) -> R,
        next: &mut usize,
    ) -> Admittance<R> {
        let mut leaf = |x: f64, num: fn(R) -> Vec<R>, den: Vec<R>| {
            let v = value(*next, x);
            *next += 1;
            Admittance {
                num: Poly::new(num(v)),
                den: Poly::new(den),
            }
        };
        let (zero, one) = (R::zero(), R::constant(1.0));
        match self {
            Network::Spring(k) => leaf(*k, |v| vec![v], vec![zero, one]),
            Network::Damper(c) => leaf(*c, |v| vec![v], vec![one]),
            Network::Inerter(b) => leaf(*b, |v| vec![R::zero(), v], vec![one]),
            Network::Parallel(branches) | Network::Series(branches) => {
                let series = matches!(self, Network::Series(_));
                let open = || Admittance {
                    num: Poly::zero(),
                    den: Poly::new([R::constant(1.0)]),
                };
                let ys: Vec<Admittance<R>> = branches
                    .iter()
                    .map(|b| b.admittance_from(value, next))
                    .collect();
                // An element of value 0 (exactly) in series passes no force:
                // the chain is open, Y = 0, rather than 1/(… + 1/0).
                if series && ys.iter().any(|y| y.num.is_zero()) {
                    return open();
                }
                // Branches with the same denominator are summed first,
                // wherever they stand: their common factor then cancels
                // exactly (two identical branches apart in the list would
                // otherwise meet an accumulated sum and leave a spurious,
                // undamped mode).
                let mut groups: Vec<Admittance<R>> = Vec::new();
                for y in ys {
                    let y = if series { y.inverse() } else { y };
                    match groups.iter_mut().find(|g| g.den == y.den) {
                        Some(g) => *g = Admittance::sum(g, &y),
                        None => groups.push(y),
                    }
                }
                let total = groups
                    .into_iter()
                    .reduce(|acc, y| Admittance::sum(&acc, &y))
                    .unwrap_or_else(open);
                if series { total.inverse() } else { total }
            }
        }
    }

    /// Static stiffness `lim_{s→0} s·Y(s)` (N/m): positive exactly when a
    /// path of springs joins the two masses, so that the network carries
    /// the static load.
    pub fn static_stiffness(&self) -> f64 {
        match self {
            Network::Spring(k) => *k,
            Network::Damper(_) | Network::Inerter(_) => 0.0,
            Network::Parallel(b) => b.iter().map(Network::static_stiffness).sum(),
            Network::Series(b) => {
                let k: Vec<f64> = b.iter().map(Network::static_stiffness).collect();
                if k.contains(&0.0) {
                    0.0
                } else {
                    1.0 / k.iter().map(|k| 1.0 / k).sum::<f64>()
                }
            }
        }
    }

    /// Total inertance of its inerters (kg), for tables.
    pub fn total_inertance(&self) -> f64 {
        match self {
            Network::Inerter(b) => *b,
            Network::Spring(_) | Network::Damper(_) => 0.0,
            Network::Parallel(b) | Network::Series(b) => {
                b.iter().map(Network::total_inertance).sum()
            }
        }
    }
}

impl std::fmt::Display for Network {
    /// `parallel(spring 36000, series(damper 2400, inerter 120))`: every value
    /// exactly, or to `p` significant digits with `{:.p}` (for people).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let value = |v: f64| match f.precision() {
            // the shortest form of v rounded to p significant digits
            Some(p) => format!("{:.*e}", p.max(1) - 1, v)
                .parse::<f64>()
                .map_or(v.to_string(), |r| r.to_string()),
            None => v.to_string(),
        };
        let list = |f: &mut std::fmt::Formatter<'_>, name: &str, b: &[Network]| {
            write!(f, "{name}(")?;
            for (i, n) in b.iter().enumerate() {
                if i > 0 {
                    f.write_str(", ")?;
                }
                match f.precision() {
                    Some(p) => write!(f, "{n:.p$}")?,
                    None => write!(f, "{n}")?,
                }
            }
            f.write_str(")")
        };
        match self {
            Network::Spring(k) => write!(f, "spring {}", value(*k)),
            Network::Damper(c) => write!(f, "damper {}", value(*c)),
            Network::Inerter(b) => write!(f, "inerter {}", value(*b)),
            Network::Parallel(b) => list(f, "parallel", b),
            Network::Series(b) => list(f, "series", b),
        }
    }
}
