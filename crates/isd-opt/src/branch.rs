//! Branch and bound over sub-boxes of `[0, 1]ⁿ` for the least value of a
//! rational function `p/d` where polynomial constraints `gⱼ ≥ 0` hold,
//! each box bounded from its Bernstein coefficients.
//!
//! On a box, with `p` and `d` at the same degrees, `p − γ·d` has the
//! Bernstein coefficients `pᵢ − γ·dᵢ`; where every `dᵢ > 0` they are all
//! nonnegative for `γ = minᵢ pᵢ/dᵢ`, so `p/d ≥ γ` throughout the box. The
//! coefficients converge to the function's values at a grid as the box
//! shrinks, the error falling with the square of its width, so the bound
//! closes on the minimum at the rate branch and bound needs: near a smooth
//! minimum only a few boxes per level survive.
//!
//! Each rounding is accounted for (see [`Dense::bernstein`]): a bound is a
//! bound of the polynomials as given, not of their floating-point images.
//!
//! Where constraints are active at the optimum, `p/d − Σ λⱼ gⱼ` with the
//! Karush–Kuhn–Tucker multipliers `λⱼ ≥ 0` of the incumbent is below `p/d`
//! on the feasible set and stationary at the optimum, so it closes on the
//! constrained minimum at the same rate; each box takes the better of the
//! two bounds. Boxes where some `gⱼ` is certainly negative are dropped.

use crate::bernstein::Dense;
use isd_tf::MultiPoly;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// A rational function `p/d` whose Bernstein coefficients pair up.
struct Ratio {
    p: Dense,
    d: Dense,
    /// `p/d ≥ 0` wherever `d > 0`: a box whose `d` is not certified
    /// positive still has the bound 0.
    nonnegative: bool,
}

impl Ratio {
    fn new(p: &MultiPoly, d: &MultiPoly, n: usize, nonnegative: bool) -> Ratio {
        let degs: Vec<usize> = (0..n)
            .map(|v| p.degree_in(v).max(d.degree_in(v)) as usize)
            .collect();
        Ratio {
            p: Dense::with_degrees(p, &degs),
            d: Dense::with_degrees(d, &degs),
            nonnegative,
        }
    }

    /// A lower bound of `p/d` over the points of `[lo, hi]` where `d > 0`
    /// (`-∞` when none can be given).
    fn bound(&self, lo: &[f64], hi: &[f64], w: &mut Work) -> f64 {
        self.p.bernstein(lo, hi, &mut w.p, &mut w.pe);
        self.d.bernstein(lo, hi, &mut w.d, &mut w.de);
        let mut gamma = f64::INFINITY;
        let mut d_unsigned = false;
        for i in 0..w.p.len() {
            let (p_lo, d_lo, d_hi) = (w.p[i] - w.pe[i], w.d[i] - w.de[i], w.d[i] + w.de[i]);
            if d_lo > 0.0 {
                gamma = gamma.min(if p_lo >= 0.0 {
                    p_lo / d_hi
                } else {
                    p_lo / d_lo
                });
            } else if p_lo >= 0.0 {
                // pᵢ − γdᵢ ≥ 0 for every dᵢ ∈ [d_lo, d_hi] needs γ ≥ 0 and γ·d_hi ≤ p_lo.
                d_unsigned = true;
                if d_hi > 0.0 {
                    gamma = gamma.min(p_lo / d_hi);
                }
            } else {
                return if self.nonnegative {
                    0.0
                } else {
                    f64::NEG_INFINITY
                };
            }
        }
        if gamma.is_nan() {
            return f64::NEG_INFINITY;
        }
        match (gamma < 0.0, d_unsigned, self.nonnegative) {
            (_, _, true) => gamma.max(0.0),
            (true, true, false) => f64::NEG_INFINITY,
            _ => gamma,
        }
    }
}

/// Scratch buffers of the Bernstein coefficients and their error bounds.
#[derive(Default)]
struct Work {
    p: Vec<f64>,
    pe: Vec<f64>,
    d: Vec<f64>,
    de: Vec<f64>,
}

/// A sub-box and its lower bound.
struct Leaf {
    lo: Vec<f64>,
    hi: Vec<f64>,
    bound: f64,
}

impl PartialEq for Leaf {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Leaf {}
impl PartialOrd for Leaf {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Leaf {
    // The heap pops the weakest (lowest) bound first; ties by position,
    // so that the order, and the result, never depend on anything else.
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .bound
            .total_cmp(&self.bound)
            .then_with(|| cmp_slices(&other.lo, &self.lo))
    }
}

fn cmp_slices(a: &[f64], b: &[f64]) -> Ordering {
    a.iter()
        .zip(b)
        .map(|(x, y)| x.total_cmp(y))
        .find(|o| o.is_ne())
        .unwrap_or(Ordering::Equal)
}

/// The search's incumbent: the best feasible point known and its value.
pub(crate) trait Incumbent {
    /// The best value so far (`+∞` before any).
    fn value(&self) -> f64;
    /// Offers the centre of a new box: the incumbent may improve from it.
    fn offer(&mut self, t: &[f64]);
}

/// How a search ended.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Outcome {
    /// The least bound over the boxes left (`+∞` when every box was
    /// dropped: nothing in the box is feasible).
    pub lower_bound: f64,
    /// Boxes bounded.
    pub boxes: usize,
    /// `false` when the budget ran out before the gap closed.
    pub converged: bool,
    /// The centre of the weakest box left (where the bound is lowest).
    pub weakest: Vec<f64>,
}

/// The problem: minimise `p/d` (or the largest of several `pₖ/dₖ`) on
/// `[0, 1]ⁿ` where every `gⱼ ≥ 0`.
pub(crate) struct Search {
    n: usize,
    /// The objective is the largest of these: a box's bound is the largest
    /// of their bounds.
    objectives: Vec<Ratio>,
    lagrangian: Option<Ratio>,
    constraints: Vec<Dense>,
}

impl Search {
    /// `p/d` (nonnegative where `d > 0`, as squared measures are) under `g ≥ 0`.
    pub fn new(n: usize, p: &MultiPoly, d: &MultiPoly, g: &[MultiPoly]) -> Search {
        Self::largest(n, &[(p, d)], g, true)
    }

    /// `maxₖ pₖ/dₖ` under `g ≥ 0`; `nonnegative` when every `pₖ/dₖ` is
    /// (squared measures), else a maximum sought as the least of `−f`.
    pub fn largest(
        n: usize,
        ratios: &[(&MultiPoly, &MultiPoly)],
        g: &[MultiPoly],
        nonnegative: bool,
    ) -> Search {
        Search {
            n,
            objectives: ratios
                .iter()
                .map(|(p, d)| Ratio::new(p, d, n, nonnegative))
                .collect(),
            lagrangian: None,
            constraints: g.iter().map(|g| Dense::new(g, n)).collect(),
        }
    }

    /// Adds the bound from `p/d − Σ λⱼ gⱼ`, whose numerator is
    /// `p − d·Σ λⱼ gⱼ` (no effect when every `λⱼ` is 0).
    pub fn with_multipliers(
        mut self,
        p: &MultiPoly,
        d: &MultiPoly,
        g: &[MultiPoly],
        lambda: &[f64],
    ) -> Search {
        let mut sum = MultiPoly::default();
        for (g, &l) in g.iter().zip(lambda) {
            if l > 0.0 {
                sum = sum + g.clone() * &MultiPoly::from_terms([(vec![], l)]);
            }
        }
        if !sum.is_empty() {
            let num = p.clone() - d.clone() * &sum;
            self.lagrangian = Some(Ratio::new(&num, d, self.n, false));
        }
        self
    }

    /// `None` when some constraint is certainly violated throughout the box,
    /// else the box's bound.
    fn bound(&self, lo: &[f64], hi: &[f64], w: &mut Work) -> Option<f64> {
        for g in &self.constraints {
            g.bernstein(lo, hi, &mut w.p, &mut w.pe);
            if w.p.iter().zip(&w.pe).all(|(b, e)| b + e < 0.0) {
                return None;
            }
        }
        let plain = self
            .objectives
            .iter()
            .map(|o| o.bound(lo, hi, w))
            .fold(f64::NEG_INFINITY, f64::max);
        let lagrange = self
            .lagrangian
            .as_ref()
            .map_or(f64::NEG_INFINITY, |l| l.bound(lo, hi, w));
        Some(plain.max(lagrange))
    }

    /// Splits the weakest box across its widest side until the incumbent is
    /// within `tolerance` (relative) of the least bound, or `budget` boxes
    /// have been bounded: a count, never a time, so the result is the same
    /// on any machine.
    pub fn run(&self, tolerance: f64, budget: usize, incumbent: &mut dyn Incumbent) -> Outcome {
        let n = self.n;
        let mut w = Work::default();
        let (lo, hi) = (vec![0.0; n], vec![1.0; n]);
        let mut heap = BinaryHeap::new();
        let mut boxes = 1;
        incumbent.offer(&vec![0.5; n]);
        if let Some(bound) = self.bound(&lo, &hi, &mut w) {
            heap.push(Leaf { lo, hi, bound });
        }
        // (Without an incumbent nothing is close: ∞ − b ≤ tol·∞ would stop
        // the search before any feasible design is offered.)
        let close =
            |best: f64, bound: f64| best.is_finite() && best - bound <= tolerance * best.abs();
        loop {
            let best = incumbent.value();
            // Boxes no better than the incumbent need no more work.
            let Some(weakest) = heap.peek() else {
                return Outcome {
                    lower_bound: if best.is_finite() {
                        best
                    } else {
                        f64::INFINITY
                    },
                    boxes,
                    converged: true,
                    weakest: vec![0.5; n],
                };
            };
            let centre = |l: &Leaf| l.lo.iter().zip(&l.hi).map(|(a, b)| 0.5 * (a + b)).collect();
            if close(best, weakest.bound) || boxes + 2 > budget {
                return Outcome {
                    lower_bound: weakest.bound.min(best),
                    boxes,
                    converged: close(best, weakest.bound),
                    weakest: centre(weakest),
                };
            }
            let Leaf { lo, hi, .. } = heap.pop().expect("peeked");
            let v = (0..n)
                .max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b])).then(b.cmp(&a)))
                .unwrap_or(0);
            let mid = 0.5 * (lo[v] + hi[v]);
            let (mut hi_left, mut lo_right) = (hi.clone(), lo.clone());
            hi_left[v] = mid;
            lo_right[v] = mid;
            for (l, h) in [(lo, hi_left), (lo_right, hi)] {
                boxes += 1;
                let Some(bound) = self.bound(&l, &h, &mut w) else {
                    continue;
                };
                let leaf = Leaf {
                    lo: l,
                    hi: h,
                    bound,
                };
                incumbent.offer(&centre(&leaf));
                let best = incumbent.value();
                if bound < best {
                    heap.push(leaf);
                }
            }
        }
    }
}
