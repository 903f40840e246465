//! BLAS levels 2 and 3: `gemm`, `gemv`, `symv`, `syrk`, `syr2k`.

use crate::{Real, dim, flag, span, span_mut};
use faer::linalg::matmul::triangular::BlockStructure;
use faer::linalg::matmul::{matmul, triangular};
use faer::{Accum, MatMut, MatRef, Par};
use std::ffi::{c_char, c_int};

/// `op(X)` of a stored `rows × cols` matrix: itself or its transpose.
fn op<T>(x: MatRef<'_, T>, transposed: bool) -> MatRef<'_, T> {
    if transposed { x.transpose() } else { x }
}

/// Parses a `trans` flag: `Some(true)` for `T`/`C`, `Some(false)` for `N`.
fn transposed(c: u8) -> Option<bool> {
    match c {
        b'N' => Some(false),
        b'T' | b'C' => Some(true),
        _ => None,
    }
}

/// Parses a `uplo` flag: `Some(true)` for upper.
fn upper(c: u8) -> Option<bool> {
    match c {
        b'U' => Some(true),
        b'L' => Some(false),
        _ => None,
    }
}

/// `C ← beta·C` on the stored triangle (`Some(upper)`) or all of `C`;
/// `beta = 0` sets zeros whatever `C` held (NaN included).
fn scale<T: Real>(mut c: MatMut<'_, T>, beta: T, triangle: Option<bool>) {
    if beta == T::ONE {
        return;
    }
    for j in 0..c.ncols() {
        let rows = match triangle {
            None => 0..c.nrows(),
            Some(true) => 0..(j + 1).min(c.nrows()),
            Some(false) => j..c.nrows(),
        };
        for i in rows {
            let v = &mut c[(i, j)];
            *v = if beta == T::ZERO { T::ZERO } else { beta * *v };
        }
    }
}

/// Element `i` of a strided BLAS vector of length `n` with increment `inc`
/// (a negative increment walks the storage backwards).
fn at(i: usize, n: usize, inc: isize) -> isize {
    if inc > 0 {
        i as isize * inc
    } else {
        (n - 1 - i) as isize * -inc
    }
}

/// `y ← alpha·A·x + beta·y` or `y ← alpha·Aᵀ·x + beta·y`.
unsafe fn gemv<T: Real>(
    trans: *const c_char,
    m: *const c_int,
    n: *const c_int,
    alpha: *const T,
    a: *const T,
    lda: *const c_int,
    x: *const T,
    incx: *const c_int,
    beta: *const T,
    y: *mut T,
    incy: *const c_int,
) {
    unsafe {
        let (Some(t), Some(m), Some(n), Some(lda)) =
            (transposed(flag(trans)), dim(m), dim(n), dim(lda))
        else {
            return;
        };
        let (incx, incy) = (*incx as isize, *incy as isize);
        if lda < m.max(1) || incx == 0 || incy == 0 {
            return;
        }
        let (alpha, beta) = (*alpha, *beta);
        if m == 0 || n == 0 || (alpha == T::ZERO && beta == T::ONE) {
            return;
        }
        let (lx, ly) = if t { (m, n) } else { (n, m) };
        let a = op(
            MatRef::from_column_major_slice_with_stride(span(a, m, n, lda), m, n, lda),
            t,
        );
        matvec(ly, lx, alpha, |i, j| a[(i, j)], (x, incx), beta, (y, incy));
    }
}

/// `y ← alpha·A·x + beta·y` for the `ly × lx` matrix `A(i, j)` and strided
/// vectors `(pointer, increment)`; `beta = 0` ignores what `y` held.
///
/// # Safety
/// `x` and `y` are valid for their lengths and strides and do not overlap.
unsafe fn matvec<T: Real>(
    ly: usize,
    lx: usize,
    alpha: T,
    a: impl Fn(usize, usize) -> T,
    (x, incx): (*const T, isize),
    beta: T,
    (y, incy): (*mut T, isize),
) {
    unsafe {
        for i in 0..ly {
            let yi = &mut *y.offset(at(i, ly, incy));
            *yi = if beta == T::ZERO { T::ZERO } else { beta * *yi };
        }
        if alpha == T::ZERO {
            return;
        }
        for j in 0..lx {
            let xj = alpha * *x.offset(at(j, lx, incx));
            for i in 0..ly {
                *y.offset(at(i, ly, incy)) += a(i, j) * xj;
            }
        }
    }
}

/// `y ← alpha·A·x + beta·y` for symmetric `A`, one triangle stored.
unsafe fn symv<T: Real>(
    uplo: *const c_char,
    n: *const c_int,
    alpha: *const T,
    a: *const T,
    lda: *const c_int,
    x: *const T,
    incx: *const c_int,
    beta: *const T,
    y: *mut T,
    incy: *const c_int,
) {
    unsafe {
        let (Some(up), Some(n), Some(lda)) = (upper(flag(uplo)), dim(n), dim(lda)) else {
            return;
        };
        let (incx, incy) = (*incx as isize, *incy as isize);
        if lda < n.max(1) || incx == 0 || incy == 0 {
            return;
        }
        let (alpha, beta) = (*alpha, *beta);
        if n == 0 || (alpha == T::ZERO && beta == T::ONE) {
            return;
        }
        let a = MatRef::from_column_major_slice_with_stride(span(a, n, n, lda), n, n, lda);
        let sym = |i: usize, j: usize| if (i <= j) == up { a[(i, j)] } else { a[(j, i)] };
        matvec(n, n, alpha, sym, (x, incx), beta, (y, incy));
    }
}

/// `C ← alpha·op(A)·op(B) + beta·C`.
unsafe fn gemm<T: Real>(
    transa: *const c_char,
    transb: *const c_char,
    m: *const c_int,
    n: *const c_int,
    k: *const c_int,
    alpha: *const T,
    a: *const T,
    lda: *const c_int,
    b: *const T,
    ldb: *const c_int,
    beta: *const T,
    c: *mut T,
    ldc: *const c_int,
) {
    unsafe {
        let (Some(ta), Some(tb)) = (transposed(flag(transa)), transposed(flag(transb))) else {
            return;
        };
        let (Some(m), Some(n), Some(k)) = (dim(m), dim(n), dim(k)) else {
            return;
        };
        let (Some(lda), Some(ldb), Some(ldc)) = (dim(lda), dim(ldb), dim(ldc)) else {
            return;
        };
        let (ar, ac) = if ta { (k, m) } else { (m, k) };
        let (br, bc) = if tb { (n, k) } else { (k, n) };
        if lda < ar.max(1) || ldb < br.max(1) || ldc < m.max(1) {
            return;
        }
        let (alpha, beta) = (*alpha, *beta);
        if m == 0 || n == 0 || ((alpha == T::ZERO || k == 0) && beta == T::ONE) {
            return;
        }
        let mut cm =
            MatMut::from_column_major_slice_with_stride_mut(span_mut(c, m, n, ldc), m, n, ldc);
        scale(cm.rb_mut(), beta, None);
        if alpha == T::ZERO || k == 0 {
            return;
        }
        let am = MatRef::from_column_major_slice_with_stride(span(a, ar, ac, lda), ar, ac, lda);
        let bm = MatRef::from_column_major_slice_with_stride(span(b, br, bc, ldb), br, bc, ldb);
        matmul(cm, Accum::Add, op(am, ta), op(bm, tb), alpha, Par::Seq);
    }
}

/// Shared argument handling of `syrk` and `syr2k`: the stored triangle of
/// `C` scaled by `beta`, then `C ← C + alpha·X·Yᵀ` (and `+ alpha·Y·Xᵀ` when
/// `b` is given) on that triangle, with `X = op(A)`, `Y = op(B)`, `n × k`.
unsafe fn rank_k_update<T: Real>(
    uplo: *const c_char,
    trans: *const c_char,
    n: *const c_int,
    k: *const c_int,
    alpha: *const T,
    a: *const T,
    lda: *const c_int,
    b: Option<(*const T, *const c_int)>,
    beta: *const T,
    c: *mut T,
    ldc: *const c_int,
) {
    unsafe {
        let (Some(up), Some(t)) = (upper(flag(uplo)), transposed(flag(trans))) else {
            return;
        };
        let (Some(n), Some(k), Some(lda), Some(ldc)) = (dim(n), dim(k), dim(lda), dim(ldc)) else {
            return;
        };
        let (rows, cols) = if t { (k, n) } else { (n, k) };
        let ldb = match b {
            Some((_, ldb)) => match dim(ldb) {
                Some(l) => l,
                None => return,
            },
            None => rows.max(1),
        };
        if lda < rows.max(1) || ldb < rows.max(1) || ldc < n.max(1) {
            return;
        }
        let (alpha, beta) = (*alpha, *beta);
        if n == 0 || ((alpha == T::ZERO || k == 0) && beta == T::ONE) {
            return;
        }
        let mut cm =
            MatMut::from_column_major_slice_with_stride_mut(span_mut(c, n, n, ldc), n, n, ldc);
        scale(cm.rb_mut(), beta, Some(up));
        if alpha == T::ZERO || k == 0 {
            return;
        }
        let structure = if up {
            BlockStructure::TriangularUpper
        } else {
            BlockStructure::TriangularLower
        };
        let x = op(
            MatRef::from_column_major_slice_with_stride(span(a, rows, cols, lda), rows, cols, lda),
            t,
        );
        let rect = BlockStructure::Rectangular;
        match b {
            None => triangular::matmul(
                cm,
                structure,
                Accum::Add,
                x,
                rect,
                x.transpose(),
                rect,
                alpha,
                Par::Seq,
            ),
            Some((b, _)) => {
                let y = op(
                    MatRef::from_column_major_slice_with_stride(
                        span(b, rows, cols, ldb),
                        rows,
                        cols,
                        ldb,
                    ),
                    t,
                );
                triangular::matmul(
                    cm.rb_mut(),
                    structure,
                    Accum::Add,
                    x,
                    rect,
                    y.transpose(),
                    rect,
                    alpha,
                    Par::Seq,
                );
                triangular::matmul(
                    cm,
                    structure,
                    Accum::Add,
                    y,
                    rect,
                    x.transpose(),
                    rect,
                    alpha,
                    Par::Seq,
                );
            }
        }
    }
}

use faer::reborrow::ReborrowMut;

macro_rules! export {
    ($t:ty, $gemm:ident, $gemv:ident, $symv:ident, $syrk:ident, $syr2k:ident) => {
        /// Reference BLAS `?gemm`: `C ← alpha·op(A)·op(B) + beta·C`.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $gemm(
            transa: *const c_char,
            transb: *const c_char,
            m: *const c_int,
            n: *const c_int,
            k: *const c_int,
            alpha: *const $t,
            a: *const $t,
            lda: *const c_int,
            b: *const $t,
            ldb: *const c_int,
            beta: *const $t,
            c: *mut $t,
            ldc: *const c_int,
        ) {
            unsafe { gemm(transa, transb, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc) }
        }

        /// Reference BLAS `?gemv`: `y ← alpha·op(A)·x + beta·y`.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $gemv(
            trans: *const c_char,
            m: *const c_int,
            n: *const c_int,
            alpha: *const $t,
            a: *const $t,
            lda: *const c_int,
            x: *const $t,
            incx: *const c_int,
            beta: *const $t,
            y: *mut $t,
            incy: *const c_int,
        ) {
            unsafe { gemv(trans, m, n, alpha, a, lda, x, incx, beta, y, incy) }
        }

        /// Reference BLAS `?symv`: `y ← alpha·A·x + beta·y`, `A` symmetric.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $symv(
            uplo: *const c_char,
            n: *const c_int,
            alpha: *const $t,
            a: *const $t,
            lda: *const c_int,
            x: *const $t,
            incx: *const c_int,
            beta: *const $t,
            y: *mut $t,
            incy: *const c_int,
        ) {
            unsafe { symv(uplo, n, alpha, a, lda, x, incx, beta, y, incy) }
        }

        /// Reference BLAS `?syrk`: `C ← alpha·op(A)·op(A)ᵀ + beta·C`, one triangle.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $syrk(
            uplo: *const c_char,
            trans: *const c_char,
            n: *const c_int,
            k: *const c_int,
            alpha: *const $t,
            a: *const $t,
            lda: *const c_int,
            beta: *const $t,
            c: *mut $t,
            ldc: *const c_int,
        ) {
            unsafe { rank_k_update(uplo, trans, n, k, alpha, a, lda, None, beta, c, ldc) }
        }

        /// Reference BLAS `?syr2k`: `C ← alpha·(op(A)·op(B)ᵀ + op(B)·op(A)ᵀ) + beta·C`, one triangle.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $syr2k(
            uplo: *const c_char,
            trans: *const c_char,
            n: *const c_int,
            k: *const c_int,
            alpha: *const $t,
            a: *const $t,
            lda: *const c_int,
            b: *const $t,
            ldb: *const c_int,
            beta: *const $t,
            c: *mut $t,
            ldc: *const c_int,
        ) {
            unsafe {
                rank_k_update(
                    uplo,
                    trans,
                    n,
                    k,
                    alpha,
                    a,
                    lda,
                    Some((b, ldb)),
                    beta,
                    c,
                    ldc,
                )
            }
        }
    };
}

export!(f64, dgemm_, dgemv_, dsymv_, dsyrk_, dsyr2k_);
export!(f32, sgemm_, sgemv_, ssymv_, ssyrk_, ssyr2k_);
