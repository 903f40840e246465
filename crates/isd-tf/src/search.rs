//! One-dimensional search: the least of a unimodal function on an interval.

/// The least of `f` on `[a, b]` by golden-section search (40 steps: the
/// interval shrinks by 0.618⁴⁰ ≈ 4·10⁻⁹): `(t, f(t))` at the final
/// interval's midpoint.
pub fn golden_section(mut a: f64, mut b: f64, f: &dyn Fn(f64) -> f64) -> (f64, f64) {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - r * (b - a), a + r * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..40 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = f(d);
        }
    }
    let t = 0.5 * (a + b);
    (t, f(t))
}
