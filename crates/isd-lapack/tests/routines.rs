//! Each routine called the way Clarabel calls it (through the `blas` and
//! `lapack` crates, so the link to this crate's symbols is tested too) and
//! checked against naive reference arithmetic or known results.

use isd_lapack as _;
use proptest::prelude::*;

/// Column-major matrix with leading dimension `ld ≥ rows`; padding rows are
/// filled with a sentinel that no routine may touch.
#[derive(Clone, Debug)]
struct M {
    rows: usize,
    cols: usize,
    ld: usize,
    data: Vec<f64>,
}

const SENTINEL: f64 = 12345.678;

impl M {
    fn new(rows: usize, cols: usize, pad: usize, seed: &mut u64) -> M {
        let ld = rows.max(1) + pad;
        let mut data = vec![SENTINEL; ld * cols.max(1)];
        for j in 0..cols {
            for i in 0..rows {
                data[i + j * ld] = rand(seed);
            }
        }
        M {
            rows,
            cols,
            ld,
            data,
        }
    }
    fn at(&self, i: usize, j: usize) -> f64 {
        self.data[i + j * self.ld]
    }
    fn set(&mut self, i: usize, j: usize, v: f64) {
        self.data[i + j * self.ld] = v;
    }
    fn padding_intact(&self) -> bool {
        (0..self.cols).all(|j| (self.rows..self.ld).all(|i| self.data[i + j * self.ld] == SENTINEL))
    }
    /// `op(self)[i, j]`.
    fn op(&self, t: bool, i: usize, j: usize) -> f64 {
        if t { self.at(j, i) } else { self.at(i, j) }
    }
}

/// Uniform in (-1, 1) from a 64-bit LCG: deterministic inputs per seed.
fn rand(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
}

fn flag(t: bool) -> u8 {
    if t { b'T' } else { b'N' }
}

/// A symmetric positive definite `n × n` matrix `B·Bᵀ + n·I`.
fn spd(n: usize, pad: usize, seed: &mut u64) -> M {
    let b = M::new(n, n, 0, seed);
    let mut a = M::new(n, n, pad, seed);
    for i in 0..n {
        for j in 0..n {
            let v: f64 = (0..n).map(|l| b.at(i, l) * b.at(j, l)).sum();
            a.set(i, j, v + if i == j { n as f64 } else { 0.0 });
        }
    }
    a
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn gemm_matches_naive(m in 0usize..7, n in 0usize..7, k in 0usize..7, ta: bool, tb: bool,
                          beta_zero: bool, seed in any::<u64>()) {
        let mut s = seed;
        let a = if ta { M::new(k, m, 2, &mut s) } else { M::new(m, k, 2, &mut s) };
        let b = if tb { M::new(n, k, 1, &mut s) } else { M::new(k, n, 1, &mut s) };
        let mut c = M::new(m, n, 3, &mut s);
        if beta_zero {
            for j in 0..n { for i in 0..m { c.set(i, j, f64::NAN); } }
        }
        let (alpha, beta) = (0.7, if beta_zero { 0.0 } else { -1.3 });
        let expect: Vec<f64> = (0..n).flat_map(|j| (0..m).map(move |i| (i, j))).map(|(i, j)| {
            let ab: f64 = (0..k).map(|l| a.op(ta, i, l) * b.op(tb, l, j)).sum();
            alpha * ab + if beta_zero { 0.0 } else { beta * c.at(i, j) }
        }).collect();
        unsafe {
            blas::dgemm(flag(ta), flag(tb), m as i32, n as i32, k as i32, alpha, &a.data, a.ld as i32,
                        &b.data, b.ld as i32, beta, &mut c.data, c.ld as i32);
        }
        for j in 0..n { for i in 0..m { prop_assert!(close(c.at(i, j), expect[i + j * m])); } }
        prop_assert!(c.padding_intact());
    }

    #[test]
    fn gemv_matches_naive(m in 1usize..7, n in 1usize..7, t: bool, incx in prop::sample::select(vec![-2i32, -1, 1, 3]),
                          incy in prop::sample::select(vec![-1i32, 1, 2]), seed in any::<u64>()) {
        let mut s = seed;
        let a = M::new(m, n, 1, &mut s);
        let (lx, ly) = if t { (m, n) } else { (n, m) };
        let x: Vec<f64> = (0..lx * incx.unsigned_abs() as usize).map(|_| rand(&mut s)).collect();
        let mut y: Vec<f64> = (0..ly * incy.unsigned_abs() as usize).map(|_| rand(&mut s)).collect();
        let idx = |i: usize, len: usize, inc: i32| if inc > 0 { i * inc as usize } else { (len - 1 - i) * (-inc) as usize };
        let expect: Vec<f64> = (0..ly).map(|i| {
            let ax: f64 = (0..lx).map(|j| a.op(t, i, j) * x[idx(j, lx, incx)]).sum();
            2.0 * ax + 0.5 * y[idx(i, ly, incy)]
        }).collect();
        unsafe { blas::dgemv(flag(t), m as i32, n as i32, 2.0, &a.data, a.ld as i32, &x, incx, 0.5, &mut y, incy) };
        for (i, e) in expect.iter().enumerate() { prop_assert!(close(y[idx(i, ly, incy)], *e)); }
    }

    #[test]
    fn symv_reads_one_triangle(n in 1usize..7, up: bool, seed in any::<u64>()) {
        let mut s = seed;
        let mut a = M::new(n, n, 1, &mut s);
        // The symmetric matrix is the stored triangle; the other one is garbage.
        let sym = |a: &M, i: usize, j: usize| if (i <= j) == up { a.at(i, j) } else { a.at(j, i) };
        let x: Vec<f64> = (0..n).map(|_| rand(&mut s)).collect();
        let mut y: Vec<f64> = (0..n).map(|_| rand(&mut s)).collect();
        let expect: Vec<f64> = (0..n).map(|i| (0..n).map(|j| sym(&a, i, j) * x[j]).sum::<f64>() - y[i]).collect();
        for i in 0..n { for j in 0..n { if i != j && (i < j) != up { a.set(i, j, f64::NAN); } } }
        unsafe { blas::dsymv(if up { b'U' } else { b'L' }, n as i32, 1.0, &a.data, a.ld as i32, &x, 1, -1.0, &mut y, 1) };
        for i in 0..n { prop_assert!(close(y[i], expect[i])); }
    }

    #[test]
    fn syrk_and_syr2k_update_one_triangle(n in 0usize..7, k in 0usize..6, up: bool, t: bool, two: bool,
                                          seed in any::<u64>()) {
        let mut s = seed;
        let a = if t { M::new(k, n, 1, &mut s) } else { M::new(n, k, 1, &mut s) };
        let b = if t { M::new(k, n, 2, &mut s) } else { M::new(n, k, 2, &mut s) };
        let mut c = M::new(n, n, 1, &mut s);
        let before = c.clone();
        let uplo = if up { b'U' } else { b'L' };
        unsafe {
            if two {
                blas::dsyr2k(uplo, flag(t), n as i32, k as i32, 0.5, &a.data, a.ld as i32, &b.data, b.ld as i32, 2.0, &mut c.data, c.ld as i32);
            } else {
                blas::dsyrk(uplo, flag(t), n as i32, k as i32, 0.5, &a.data, a.ld as i32, 2.0, &mut c.data, c.ld as i32);
            }
        }
        for i in 0..n {
            for j in 0..n {
                if i != j && (i < j) != up {
                    prop_assert_eq!(c.at(i, j).to_bits(), before.at(i, j).to_bits());
                    continue;
                }
                // op(A) is n × k: row i of op(A) is column i of A when transposed.
                let x = |m: &M, r: usize, l: usize| if t { m.at(l, r) } else { m.at(r, l) };
                let prod: f64 = (0..k).map(|l| if two {
                    x(&a, i, l) * x(&b, j, l) + x(&b, i, l) * x(&a, j, l)
                } else {
                    x(&a, i, l) * x(&a, j, l)
                }).sum();
                prop_assert!(close(c.at(i, j), 0.5 * prod + 2.0 * before.at(i, j)));
            }
        }
        prop_assert!(c.padding_intact());
    }

    #[test]
    fn potrf_potrs_solve_spd(n in 1usize..8, up: bool, nrhs in 1usize..3, seed in any::<u64>()) {
        let mut s = seed;
        let a0 = spd(n, 1, &mut s);
        let mut a = a0.clone();
        let uplo = if up { b'U' } else { b'L' };
        let mut info = -99;
        unsafe { lapack::dpotrf(uplo, n as i32, &mut a.data, a.ld as i32, &mut info) };
        prop_assert_eq!(info, 0);
        // The factor reproduces A, and the other triangle is untouched.
        for i in 0..n {
            for j in 0..n {
                if i != j && (i < j) != up {
                    prop_assert_eq!(a.at(i, j).to_bits(), a0.at(i, j).to_bits());
                    continue;
                }
                let f = |r: usize, c: usize| if up { if r <= c { a.at(r, c) } else { 0.0 } } else if r >= c { a.at(r, c) } else { 0.0 };
                let v: f64 = (0..n).map(|l| if up { f(l, i) * f(l, j) } else { f(i, l) * f(j, l) }).sum();
                prop_assert!((v - a0.at(i, j)).abs() < 1e-10 * (n as f64).powi(2));
            }
        }
        let rhs = M::new(n, nrhs, 0, &mut s);
        let mut x = rhs.clone();
        unsafe { lapack::dpotrs(uplo, n as i32, nrhs as i32, &a.data, a.ld as i32, &mut x.data, x.ld as i32, &mut info) };
        prop_assert_eq!(info, 0);
        for c in 0..nrhs {
            for i in 0..n {
                let v: f64 = (0..n).map(|j| a0.at(i, j) * x.at(j, c)).sum();
                prop_assert!((v - rhs.at(i, c)).abs() < 1e-10);
            }
        }
    }

    #[test]
    fn gesv_solves_with_lapack_pivots(n in 1usize..8, nrhs in 0usize..3, seed in any::<u64>()) {
        let mut s = seed;
        let a0 = M::new(n, n, 1, &mut s);
        let b0 = M::new(n, nrhs, 1, &mut s);
        let (mut a, mut b) = (a0.clone(), b0.clone());
        let mut ipiv = vec![0i32; n];
        let mut info = -99;
        unsafe { lapack::dgesv(n as i32, nrhs as i32, &mut a.data, a.ld as i32, &mut ipiv, &mut b.data, b.ld as i32, &mut info) };
        prop_assert_eq!(info, 0);
        // P·A = L·U with P the row interchanges ipiv, applied in order.
        let mut pa = a0.clone();
        for (i, &p) in ipiv.iter().enumerate() {
            prop_assert!(p as usize > i && p as usize <= n);
            for c in 0..n { let t = pa.at(i, c); pa.set(i, c, pa.at(p as usize - 1, c)); pa.set(p as usize - 1, c, t); }
        }
        for i in 0..n {
            for j in 0..n {
                let v: f64 = (0..=i.min(j)).map(|l| if l == i { a.at(i, j) } else { a.at(i, l) * a.at(l, j) }).sum();
                prop_assert!((v - pa.at(i, j)).abs() < 1e-10);
            }
        }
        for c in 0..nrhs {
            for i in 0..n {
                let v: f64 = (0..n).map(|j| a0.at(i, j) * b.at(j, c)).sum();
                let cond_scale = 1e-8 * (1.0 + (0..n).map(|j| b.at(j, c).abs()).fold(0.0, f64::max));
                prop_assert!((v - b0.at(i, c)).abs() < cond_scale);
            }
        }
    }

    #[test]
    fn syevr_all_and_selected(n in 1usize..9, up: bool, vectors: bool, seed in any::<u64>()) {
        let mut s = seed;
        let mut a0 = M::new(n, n, 1, &mut s);
        for i in 0..n { for j in 0..i { let v = a0.at(i, j); a0.set(j, i, v); } }
        let (w, z, m) = syevr(&a0, if up { b'U' } else { b'L' }, vectors, b'A', 0.0, 0.0, 0, 0);
        prop_assert_eq!(m, n);
        prop_assert!(w.windows(2).all(|p| p[0] <= p[1]));
        let trace: f64 = (0..n).map(|i| a0.at(i, i)).sum();
        prop_assert!((w.iter().sum::<f64>() - trace).abs() < 1e-10 * n as f64);
        if vectors {
            for k in 0..n {
                for i in 0..n {
                    let av: f64 = (0..n).map(|j| a0.at(i, j) * z[j + k * n]).sum();
                    prop_assert!((av - w[k] * z[i + k * n]).abs() < 1e-10 * n as f64);
                }
                for l in 0..n {
                    let dot: f64 = (0..n).map(|i| z[i + k * n] * z[i + l * n]).sum();
                    let delta = if k == l { 1.0 } else { 0.0 };
                    prop_assert!((dot - delta).abs() < 1e-10);
                }
            }
        }
        // By index: the middle ones; by value: those in (w[0], w[n-1]].
        let (il, iu) = (1 + n / 3, n - n / 3);
        let (wi, _, mi) = syevr(&a0, b'U', false, b'I', 0.0, 0.0, il as i32, iu as i32);
        prop_assert_eq!(mi, iu - il + 1);
        for k in 0..mi { prop_assert!(close(wi[k], w[il - 1 + k])); }
        if n > 1 && w[n - 1] > w[0] {
            let (wv, _, mv) = syevr(&a0, b'L', vectors, b'V', w[0], w[n - 1], 0, 0);
            let expect: Vec<f64> = w.iter().copied().filter(|&x| x > w[0] && x <= w[n - 1]).collect();
            prop_assert_eq!(mv, expect.len());
            for k in 0..mv { prop_assert!(close(wv[k], expect[k])); }
        }
    }

    #[test]
    fn gesdd_and_gesvd_reconstruct(m in 1usize..7, n in 1usize..7, job in prop::sample::select(vec![b'S', b'A', b'O', b'N']),
                                   divide: bool, seed in any::<u64>()) {
        let mut s = seed;
        let a0 = M::new(m, n, 1, &mut s);
        let k = m.min(n);
        let mut a = a0.clone();
        let (ucols, vtrows) = match job { b'A' => (m, n), b'N' => (0, 0), _ => (k, k) };
        let (ldu, ldvt) = (m.max(1), n.max(1));
        let mut u = vec![0.0; ldu * m];
        let mut vt = vec![0.0; ldvt * n];
        let mut sv = vec![0.0; k];
        let mut info = -99;
        let mut work = vec![0.0];
        let mut iwork = vec![0i32; 8 * k];
        // Clarabel's pattern: query, resize, call.
        for query in [true, false] {
            let lwork = if query { -1 } else { work[0] as i32 };
            unsafe {
                if divide {
                    lapack::dgesdd(job, m as i32, n as i32, &mut a.data, a.ld as i32, &mut sv, &mut u, ldu as i32, &mut vt,
                                   ldvt as i32, &mut work, lwork, &mut iwork, &mut info);
                } else {
                    let (ju, jv) = match job { b'O' => (b'O', b'S'), j => (j, j) };
                    lapack::dgesvd(ju, jv, m as i32, n as i32, &mut a.data, a.ld as i32, &mut sv, &mut u, ldu as i32,
                                   &mut vt, ldvt as i32, &mut work, lwork, &mut info);
                }
            }
            prop_assert_eq!(info, 0);
            if query {
                prop_assert!(work[0] >= 1.0);
                work.resize(work[0] as usize, 0.0);
            }
        }
        prop_assert!(sv.windows(2).all(|p| p[0] >= p[1]) && sv.iter().all(|&x| x >= 0.0));
        // Frobenius norm is the root of the sum of squared singular values.
        let fro: f64 = a0.data.iter().enumerate().filter(|(i, _)| i % a0.ld < m).map(|(_, x)| x * x).sum();
        prop_assert!((fro - sv.iter().map(|x| x * x).sum::<f64>()).abs() < 1e-10 * (1.0 + fro));
        if job == b'N' { return Ok(()); }
        // Where each factor was written ('O' puts the smaller side's over A).
        let u_at = |i: usize, l: usize| if job == b'O' && (m >= n || !divide) { a.at(i, l) } else { u[i + l * ldu] };
        let vt_at = |l: usize, j: usize| if job == b'O' && divide && m < n { a.at(l, j) } else { vt[l + j * ldvt] };
        let _ = (ucols, vtrows);
        for i in 0..m {
            for j in 0..n {
                let v: f64 = (0..k).map(|l| u_at(i, l) * sv[l] * vt_at(l, j)).sum();
                prop_assert!((v - a0.at(i, j)).abs() < 1e-10);
            }
        }
    }
}

/// Calls `dsyevr` with Clarabel's query-then-call pattern; returns the
/// selected eigenvalues, eigenvectors (column-major, `n` rows) and count.
#[allow(clippy::too_many_arguments)]
fn syevr(
    a0: &M,
    uplo: u8,
    vectors: bool,
    range: u8,
    vl: f64,
    vu: f64,
    il: i32,
    iu: i32,
) -> (Vec<f64>, Vec<f64>, usize) {
    let n = a0.rows;
    let mut a = a0.clone();
    let mut w = vec![0.0; n];
    let mut z = vec![0.0; if vectors { n * n } else { 1 }];
    let mut isuppz = vec![0i32; 2 * n];
    let (mut work, mut iwork) = (vec![0.0], vec![0i32]);
    let (mut m, mut info) = (0, -99);
    let jobz = if vectors { b'V' } else { b'N' };
    for query in [true, false] {
        let (lwork, liwork) = if query {
            (-1, -1)
        } else {
            (work[0] as i32, iwork[0])
        };
        unsafe {
            lapack::dsyevr(
                jobz,
                range,
                uplo,
                n as i32,
                &mut a.data,
                a.ld as i32,
                vl,
                vu,
                il,
                iu,
                -1.0,
                &mut m,
                &mut w,
                &mut z,
                n as i32,
                &mut isuppz,
                &mut work,
                lwork,
                &mut iwork,
                liwork,
                &mut info,
            );
        }
        assert_eq!(info, 0);
        if query {
            assert_eq!(work[0] as usize, 26 * n);
            assert_eq!(iwork[0] as usize, 10 * n);
            work.resize(work[0] as usize, 0.0);
            iwork.resize(iwork[0] as usize, 0);
        }
    }
    (w, z, m as usize)
}

#[test]
fn known_eigenvalues_and_singular_values() {
    // [[2, 1], [1, 2]] has eigenvalues 1 and 3.
    let a = M {
        rows: 2,
        cols: 2,
        ld: 2,
        data: vec![2.0, 1.0, 1.0, 2.0],
    };
    let (w, _, m) = syevr(&a, b'U', true, b'A', 0.0, 0.0, 0, 0);
    assert_eq!(m, 2);
    assert!(close(w[0], 1.0) && close(w[1], 3.0));
    // diag(3, -4) as 2 × 3 with a zero column: singular values 4 and 3.
    let mut b = vec![3.0, 0.0, 0.0, -4.0, 0.0, 0.0];
    let mut s = vec![0.0; 2];
    let mut work = vec![0.0; 64];
    let mut info = 0;
    unsafe {
        lapack::dgesvd(
            b'N',
            b'N',
            2,
            3,
            &mut b,
            2,
            &mut s,
            &mut [0.0],
            1,
            &mut [0.0],
            1,
            &mut work,
            64,
            &mut info,
        );
    }
    assert_eq!(info, 0);
    assert!(close(s[0], 4.0) && close(s[1], 3.0));
}

#[test]
fn failures_are_reported_in_info() {
    let mut info = 0;
    // Not positive definite at the second leading minor.
    let mut a = vec![1.0, 0.0, 0.0, -1.0];
    unsafe { lapack::dpotrf(b'L', 2, &mut a, 2, &mut info) };
    assert_eq!(info, 2);
    // Singular: U(2,2) = 0.
    let mut a = vec![1.0, 2.0, 2.0, 4.0];
    let (mut ipiv, mut b) = (vec![0; 2], vec![1.0, 1.0]);
    unsafe { lapack::dgesv(2, 1, &mut a, 2, &mut ipiv, &mut b, 2, &mut info) };
    assert_eq!(info, 2);
    // Bad arguments: info = -(position).
    unsafe { lapack::dpotrf(b'X', 2, &mut a, 2, &mut info) };
    assert_eq!(info, -1);
    unsafe { lapack::dpotrf(b'U', 2, &mut a, 1, &mut info) };
    assert_eq!(info, -4);
    let mut w = vec![0.0; 2];
    let mut m = 0;
    let mut work = vec![0.0; 10];
    let mut iwork = vec![0; 20];
    unsafe {
        lapack::dsyevr(
            b'N',
            b'A',
            b'U',
            2,
            &mut a,
            2,
            0.0,
            0.0,
            0,
            0,
            -1.0,
            &mut m,
            &mut w,
            &mut [0.0],
            1,
            &mut [0; 4],
            &mut work,
            10,
            &mut iwork,
            20,
            &mut info,
        );
    }
    assert_eq!(info, -18, "lwork below 26n");
    let mut s = vec![0.0; 2];
    unsafe {
        lapack::dgesdd(
            b'S',
            2,
            2,
            &mut a,
            2,
            &mut s,
            &mut [0.0; 4],
            2,
            &mut [0.0; 4],
            2,
            &mut work,
            1,
            &mut [0; 16],
            &mut info,
        );
    }
    assert_eq!(info, -12, "lwork below the minimum");
}

#[test]
fn single_precision_entry_points() {
    let a = [1.0f32, 3.0, 2.0, 4.0]; // [[1, 2], [3, 4]]
    let mut c = [0.0f32; 4];
    unsafe { blas::sgemm(b'N', b'T', 2, 2, 2, 1.0, &a, 2, &a, 2, 0.0, &mut c, 2) };
    assert_eq!(c, [5.0, 11.0, 11.0, 25.0]);
    let mut spd = [4.0f32, 2.0, 2.0, 3.0];
    let mut info = -1;
    unsafe { lapack::spotrf(b'L', 2, &mut spd, 2, &mut info) };
    assert_eq!(info, 0);
    assert!(
        (spd[0] - 2.0).abs() < 1e-6
            && (spd[1] - 1.0).abs() < 1e-6
            && (spd[3] - 2f32.sqrt()).abs() < 1e-6
    );
    let mut sym = [2.0f32, 1.0, 1.0, 2.0];
    let (mut w, mut m) = ([0.0f32; 2], 0);
    let (mut work, mut iwork) = ([0.0f32; 52], [0; 20]);
    unsafe {
        lapack::ssyevr(
            b'N',
            b'A',
            b'L',
            2,
            &mut sym,
            2,
            0.0,
            0.0,
            0,
            0,
            -1.0,
            &mut m,
            &mut w,
            &mut [0.0],
            1,
            &mut [0; 4],
            &mut work,
            52,
            &mut iwork,
            20,
            &mut info,
        );
    }
    assert_eq!((info, m), (0, 2));
    assert!((w[0] - 1.0).abs() < 1e-6 && (w[1] - 3.0).abs() < 1e-6);
}
