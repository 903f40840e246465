//! Bernstein coefficients of polynomials on sub-boxes of `[0, 1]ⁿ`, with
//! a bound on each one's rounding error: the polynomial lies between the
//! smallest and the largest, and the coefficients converge to its values
//! as the box shrinks. [`crate::branch`] bounds rational functions with them.

use isd_tf::MultiPoly;

/// A polynomial in `u ∈ [0, 1]ⁿ` as a dense tensor of its power
/// coefficients: degree `degs[v]` in variable `v`, the coefficient of
/// `Π u_v^{e_v}` at `Σ e_v·strides[v]`.
///
/// Variables run from each element's lower bound (`u = 0`) to its upper
/// bound, so the shifts to a sub-box are by nonnegative amounts: a
/// polynomial whose coefficients are nonnegative (as the H2 denominators
/// of passive layouts are, in the element values) has Bernstein
/// coefficients computed without cancellation, to a relative accuracy,
/// however small it is in a corner of the box.
#[derive(Clone, Debug)]
pub struct Dense {
    degs: Vec<usize>,
    strides: Vec<usize>,
    coeffs: Vec<f64>,
    /// Per variable, `C(k,j)/C(d,j)` at `k·(d+1) + j`: the power-to-Bernstein weights.
    weights: Vec<Vec<f64>>,
    /// `γ_K` for the `K` sequential roundings of [`Dense::bernstein`].
    gamma: f64,
}

impl Dense {
    /// The dense form of `p` in `n` variables, at its own degree in each.
    pub fn new(p: &MultiPoly, n: usize) -> Dense {
        let degs: Vec<usize> = (0..n).map(|v| p.degree_in(v) as usize).collect();
        Dense::with_degrees(p, &degs)
    }

    /// The dense form of `p` at degree `degs[v]` in variable `v` (at least
    /// `p`'s own: Bernstein coefficients of two polynomials at the same
    /// degrees pair up term by term).
    pub fn with_degrees(p: &MultiPoly, degs: &[usize]) -> Dense {
        let n = degs.len();
        debug_assert!((0..n).all(|v| p.degree_in(v) as usize <= degs[v]));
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
        // Taylor shift (2 roundings per level), scaling, conversion (2 per term).
        let depth = 1 + degs.iter().map(|d| 4 * d + 4).sum::<usize>();
        let ku = depth as f64 * f64::EPSILON / 2.0;
        Dense {
            degs: degs.to_vec(),
            strides,
            coeffs,
            weights,
            gamma: ku / (1.0 - ku),
        }
    }

    /// The Bernstein coefficients on the box `[lo, hi]` (a sub-box of
    /// `[0, 1]ⁿ`) into `out`, and into `err` a bound on each one's rounding
    /// error: the same transform run on the coefficients' magnitudes (every
    /// step is a sum of products, so that run bounds every intermediate
    /// magnitude) times `γ_K`.
    pub fn bernstein(&self, lo: &[f64], hi: &[f64], out: &mut Vec<f64>, err: &mut Vec<f64>) {
        out.clear();
        out.extend_from_slice(&self.coeffs);
        err.clear();
        err.extend(self.coeffs.iter().map(|c| c.abs()));
        for v in 0..self.degs.len() {
            let (d, s) = (self.degs[v], self.strides[v]);
            if d == 0 {
                continue;
            }
            let (a, w) = (lo[v], hi[v] - lo[v]);
            let weights = &self.weights[v];
            for base in fibres(out.len(), s, d) {
                to_bernstein(out, base, s, d, a, w, weights);
                to_bernstein(err, base, s, d, a.abs(), w, weights);
            }
        }
        let g = self.gamma;
        for e in err.iter_mut() {
            // the magnitudes' run is itself rounded (a relative 2γ covers
            // it), and an underflowed product loses at most MIN_POSITIVE
            // (an exact zero stays exact: every input to it was zero)
            *e = if *e > 0.0 {
                *e * g * (1.0 + 2.0 * g) + f64::MIN_POSITIVE
            } else {
                0.0
            };
        }
    }
}

/// The first index of every fibre along a variable of stride `s` and
/// degree `d` in a tensor of `len` coefficients.
fn fibres(len: usize, s: usize, d: usize) -> impl Iterator<Item = usize> {
    (0..len)
        .step_by(s * (d + 1))
        .flat_map(move |outer| (0..s).map(move |inner| outer + inner))
}

/// One fibre `q_k = buf[base + k·s]`, `k = 0..=d`: the power coefficients
/// of `q(u)` become the Bernstein coefficients of `q(a + w·x)` on
/// `x ∈ [0, 1]`.
fn to_bernstein(buf: &mut [f64], base: usize, s: usize, d: usize, a: f64, w: f64, weights: &[f64]) {
    let at = |k: usize| base + k * s;
    // Taylor shift by a (repeated synthetic division), then scale by w.
    if a != 0.0 {
        for i in 0..d {
            for j in (i..d).rev() {
                let next = buf[at(j + 1)];
                buf[at(j)] += a * next;
            }
        }
    }
    let mut wk = 1.0;
    for k in 0..=d {
        buf[at(k)] *= wk;
        wk *= w;
    }
    // Power to Bernstein basis on [0, 1]: b_k = Σ_{j≤k} C(k,j)/C(d,j) c_j.
    for k in (0..=d).rev() {
        let mut b = 0.0;
        for j in 0..=k {
            b += weights[k * (d + 1) + j] * buf[at(j)];
        }
        buf[at(k)] = b;
    }
}

fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `(min, max)` of the Bernstein coefficients widened by their error bounds.
    fn range(p: &Dense, lo: &[f64], hi: &[f64]) -> (f64, f64) {
        let (mut b, mut e) = (Vec::new(), Vec::new());
        p.bernstein(lo, hi, &mut b, &mut e);
        b.iter()
            .zip(&e)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (b, e)| {
                (lo.min(b - e), hi.max(b + e))
            })
    }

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
        for (lo, hi) in [
            ([0.0, 0.0], [1.0, 1.0]),
            ([0.2, 0.5], [0.4, 0.6]),
            ([0.0, 0.9], [0.1, 1.0]),
        ] {
            let (min, max) = range(&dense, &lo, &hi);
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
}
