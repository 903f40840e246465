//! Range bounds of polynomials on sub-boxes of `[-1, 1]ⁿ` from their
//! Bernstein coefficients (the polynomial lies between the smallest and the
//! largest), refined by subdivision. They verify what the SDP claims: that
//! the H2 denominator is positive on the box, and how far the SOS
//! identity's residual can move the bound.

use isd_tf::MultiPoly;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// A polynomial as a dense tensor of coefficients: degree `degs[v]` in
/// variable `v`, coefficient of `Π t_v^{e_v}` at `Σ e_v·strides[v]`.
#[derive(Clone, Debug)]
pub struct Dense {
    degs: Vec<usize>,
    strides: Vec<usize>,
    coeffs: Vec<f64>,
    /// Per variable, `C(k,j)/C(d,j)` at `k·(d+1) + j`: the power-to-Bernstein weights.
    weights: Vec<Vec<f64>>,
}

impl Dense {
    /// The dense form of `p` in `n` variables.
    pub fn new(p: &MultiPoly, n: usize) -> Dense {
        let degs: Vec<usize> = (0..n).map(|v| p.degree_in(v) as usize).collect();
        let mut strides = vec![1; n];
        for v in 1..n {
            strides[v] = strides[v - 1] * (degs[v - 1] + 1);
        }
        let len = degs.iter().map(|d| d + 1).product();
        let mut coeffs = vec![0.0; len];
        for (m, c) in p.terms() {
            let at: usize = m.iter().zip(&strides).map(|(&e, s)| e as usize * s).sum();
            coeffs[at] += c;
        }
        let weights = degs
            .iter()
            .map(|&d| {
                (0..=d)
                    .flat_map(|k| {
                        (0..=d).map(move |j| {
                            if j <= k {
                                binomial(k, j) / binomial(d, j)
                            } else {
                                0.0
                            }
                        })
                    })
                    .collect()
            })
            .collect();
        Dense {
            degs,
            strides,
            coeffs,
            weights,
        }
    }

    /// `(min, max)` of the Bernstein coefficients on the box `[lo, hi]`:
    /// bounds of the polynomial there, widened by a rounding allowance.
    pub fn range(&self, lo: &[f64], hi: &[f64], work: &mut Vec<f64>) -> (f64, f64) {
        work.clear();
        work.extend_from_slice(&self.coeffs);
        for v in 0..self.degs.len() {
            let (d, s) = (self.degs[v], self.strides[v]);
            if d == 0 {
                continue;
            }
            let (a, w) = (lo[v], hi[v] - lo[v]);
            let weights = &self.weights[v];
            for base in (0..work.len()).filter(|i| (i / s) % (d + 1) == 0) {
                let at = |k: usize| base + k * s;
                // q(a + w·u): Taylor shift by a (repeated synthetic division), then scale.
                for i in 0..d {
                    for j in (i..d).rev() {
                        let next = work[at(j + 1)];
                        work[at(j)] += a * next;
                    }
                }
                let mut wk = 1.0;
                for k in 0..=d {
                    work[at(k)] *= wk;
                    wk *= w;
                }
                // Power to Bernstein basis on [0, 1]: b_k = Σ_{j≤k} C(k,j)/C(d,j) c_j.
                for k in (0..=d).rev() {
                    let mut b = 0.0;
                    for j in 0..=k {
                        b += weights[k * (d + 1) + j] * work[at(j)];
                    }
                    work[at(k)] = b;
                }
            }
        }
        let (mut min, mut max, mut size) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
        for &b in work.iter() {
            min = min.min(b);
            max = max.max(b);
            size = size.max(b.abs());
        }
        let allowance = 1e-13 * size.max(self.coeffs.iter().fold(0.0, |m, c| m.max(c.abs())));
        (min - allowance, max + allowance)
    }
}

fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// A sub-box and its lower bound.
struct Leaf {
    lo: Vec<f64>,
    hi: Vec<f64>,
    bound: f64,
}

impl PartialEq for Leaf {
    fn eq(&self, other: &Self) -> bool {
        self.bound.total_cmp(&other.bound) == Ordering::Equal
    }
}
impl Eq for Leaf {}
impl PartialOrd for Leaf {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Leaf {
    // The heap pops the weakest (lowest) bound first.
    fn cmp(&self, other: &Self) -> Ordering {
        other.bound.total_cmp(&self.bound)
    }
}

/// Narrowest side a box is split to (the box starts 2 wide): below it the
/// weakest box is where the certificate's residual, not the Bernstein
/// enclosure, limits the bound, and splitting gains nothing.
const MIN_WIDTH: f64 = 1.0 / 64.0;

/// Lower bound on `[-1,1]ⁿ` of a function from per-box bounds, refining
/// the weakest box (split across its widest side) until the bound reaches
/// `target`, the weakest box is narrower than [`MIN_WIDTH`] on every side,
/// or `max_boxes` boxes have been made.
pub fn lower_bound(
    n: usize,
    target: f64,
    max_boxes: usize,
    mut leaf: impl FnMut(&[f64], &[f64]) -> f64,
) -> f64 {
    let (lo, hi) = (vec![-1.0; n], vec![1.0; n]);
    let bound = leaf(&lo, &hi);
    let mut heap = BinaryHeap::from([Leaf { lo, hi, bound }]);
    let mut made = 1;
    while let Some(worst) = heap.peek() {
        if worst.bound >= target || made + 2 > max_boxes {
            break;
        }
        let v = (0..n)
            .max_by(|&a, &b| (worst.hi[a] - worst.lo[a]).total_cmp(&(worst.hi[b] - worst.lo[b])))
            .unwrap_or(0);
        if worst.hi[v] - worst.lo[v] < MIN_WIDTH && worst.bound > f64::NEG_INFINITY {
            break;
        }
        let Leaf { lo, hi, .. } = heap.pop().expect("peeked");
        let mid = 0.5 * (lo[v] + hi[v]);
        let (mut hi_left, mut lo_right) = (hi.clone(), lo.clone());
        hi_left[v] = mid;
        lo_right[v] = mid;
        for (l, h) in [(lo, hi_left), (lo_right, hi)] {
            let bound = leaf(&l, &h);
            heap.push(Leaf {
                lo: l,
                hi: h,
                bound,
            });
        }
        made += 2;
    }
    heap.peek().map_or(f64::NEG_INFINITY, |l| l.bound)
}

/// A verified lower bound of `p/d` on the box where `p − γ·d − ρ` is
/// nonnegative on the feasible set (the SOS certificate with residual `ρ`):
/// per sub-box, the better of `γ + min ρ/d` and `min p / max d`, the latter
/// covering corners where `d` is small and the residual would swamp the
/// former. `-∞` where `d` could not be shown positive.
pub fn verify_ratio(
    n: usize,
    gamma: f64,
    p: &Dense,
    d: &Dense,
    rho: &Dense,
    target: f64,
    max_boxes: usize,
) -> f64 {
    let mut work = Vec::new();
    lower_bound(n, target, max_boxes, |lo, hi| {
        let (dmin, dmax) = d.range(lo, hi, &mut work);
        if dmin <= 0.0 {
            return f64::NEG_INFINITY;
        }
        let (rmin, _) = rho.range(lo, hi, &mut work);
        let (pmin, _) = p.range(lo, hi, &mut work);
        let by_certificate = gamma + if rmin < 0.0 { rmin / dmin } else { rmin / dmax };
        let direct = if pmin > 0.0 { pmin / dmax } else { pmin / dmin };
        by_certificate.max(direct)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bernstein_range_encloses_the_polynomial() {
        // 3 t0² t1 − t0 + 0.5 t1³ − 0.2 on sub-boxes.
        let p = MultiPoly::from_terms([
            (vec![2, 1], 3.0),
            (vec![1], -1.0),
            (vec![0, 3], 0.5),
            (vec![], -0.2),
        ]);
        let dense = Dense::new(&p, 2);
        let mut work = Vec::new();
        for (lo, hi) in [
            ([-1.0, -1.0], [1.0, 1.0]),
            ([0.2, -0.5], [0.4, 0.1]),
            ([-1.0, 0.9], [-0.9, 1.0]),
        ] {
            let (min, max) = dense.range(&lo, &hi, &mut work);
            let mut true_min = f64::INFINITY;
            let mut true_max = f64::NEG_INFINITY;
            for i in 0..=50 {
                for j in 0..=50 {
                    let t = [
                        lo[0] + (hi[0] - lo[0]) * i as f64 / 50.0,
                        lo[1] + (hi[1] - lo[1]) * j as f64 / 50.0,
                    ];
                    let v = p.eval(&t);
                    true_min = true_min.min(v);
                    true_max = true_max.max(v);
                }
            }
            assert!(
                min <= true_min && max >= true_max,
                "{min} {max} vs {true_min} {true_max}"
            );
            // Corners are Bernstein coefficients: the bound is exact when the extremum is at a corner.
            let width = hi[0] - lo[0];
            assert!(
                true_min - min < 10.0 * width,
                "bound should tighten on small boxes"
            );
        }
    }

    #[test]
    fn subdivision_proves_positivity() {
        // (t - 0.3)² + 1e-4 is positive, though the whole-box Bernstein bound is not.
        let p = MultiPoly::from_terms([(vec![2], 1.0), (vec![1], -0.6), (vec![], 0.09 + 1e-4)]);
        let dense = Dense::new(&p, 1);
        let mut work = Vec::new();
        let lb = lower_bound(1, 0.0, 10_000, |lo, hi| dense.range(lo, hi, &mut work).0);
        assert!(lb > 0.0 && lb <= 1e-4);
    }
}
