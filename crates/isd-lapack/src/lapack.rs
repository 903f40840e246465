//! LAPACK: `potrf`, `potrs`, `gesv`, `syevr`, `gesdd`, `gesvd`.

use crate::{Real, dim, flag, span, span_mut};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::{
    LltError, LltRegularization, cholesky_in_place, cholesky_in_place_scratch,
};
use faer::linalg::evd::{ComputeEigenvectors, self_adjoint_evd, self_adjoint_evd_scratch};
use faer::linalg::lu::partial_pivoting::factor::{lu_in_place, lu_in_place_scratch};
use faer::linalg::svd::{ComputeSvdVectors, svd, svd_scratch};
use faer::linalg::triangular_solve as tri;
use faer::reborrow::ReborrowMut;
use faer::{Mat, MatMut, MatRef, Par};
use std::ffi::{c_char, c_int};

/// Writes `info` and returns.
unsafe fn set(info: *mut c_int, value: c_int) {
    unsafe { *info = value }
}

/// The factor's view: the lower triangle of `A` as stored, or of `Aᵀ`
/// when the upper triangle is stored (`A = UᵀU` is `Aᵀ = LLᵀ` with `L = Uᵀ`).
fn lower_view<T>(a: MatMut<'_, T>, up: bool) -> MatMut<'_, T> {
    if up { a.transpose_mut() } else { a }
}

/// Cholesky factorisation `A = UᵀU` or `A = LLᵀ` in place.
unsafe fn potrf<T: Real>(
    uplo: *const c_char,
    n: *const c_int,
    a: *mut T,
    lda: *const c_int,
    info: *mut c_int,
) {
    unsafe {
        let up = match flag(uplo) {
            b'U' => true,
            b'L' => false,
            _ => return set(info, -1),
        };
        let Some(n) = dim(n) else {
            return set(info, -2);
        };
        let Some(lda) = dim(lda).filter(|&l| l >= n.max(1)) else {
            return set(info, -4);
        };
        set(info, 0);
        if n == 0 {
            return;
        }
        let mut am =
            MatMut::from_column_major_slice_with_stride_mut(span_mut(a, n, n, lda), n, n, lda);
        // faer uses the other triangle as it likes; LAPACK leaves it alone.
        let mut l = lower_view(am.rb_mut(), up);
        let other: Vec<T> = (0..n)
            .flat_map(|j| (0..j).map(move |i| (i, j)))
            .map(|(i, j)| l[(i, j)])
            .collect();
        let mut mem = MemBuffer::new(cholesky_in_place_scratch::<T>(
            n,
            Par::Seq,
            Default::default(),
        ));
        let regularization = LltRegularization {
            dynamic_regularization_delta: T::ZERO,
            dynamic_regularization_epsilon: T::ZERO,
        };
        let result = cholesky_in_place(
            l.rb_mut(),
            regularization,
            Par::Seq,
            MemStack::new(&mut mem),
            Default::default(),
        );
        let above = (0..n).flat_map(|j| (0..j).map(move |i| (i, j)));
        for ((i, j), v) in above.zip(other) {
            l[(i, j)] = v;
        }
        if let Err(LltError::NonPositivePivot { index }) = result {
            set(info, index as c_int + 1);
        }
    }
}

/// Solves `A·X = B` with the Cholesky factor from `potrf`.
unsafe fn potrs<T: Real>(
    uplo: *const c_char,
    n: *const c_int,
    nrhs: *const c_int,
    a: *const T,
    lda: *const c_int,
    b: *mut T,
    ldb: *const c_int,
    info: *mut c_int,
) {
    unsafe {
        let up = match flag(uplo) {
            b'U' => true,
            b'L' => false,
            _ => return set(info, -1),
        };
        let Some(n) = dim(n) else {
            return set(info, -2);
        };
        let Some(nrhs) = dim(nrhs) else {
            return set(info, -3);
        };
        let Some(lda) = dim(lda).filter(|&l| l >= n.max(1)) else {
            return set(info, -5);
        };
        let Some(ldb) = dim(ldb).filter(|&l| l >= n.max(1)) else {
            return set(info, -7);
        };
        set(info, 0);
        if n == 0 || nrhs == 0 {
            return;
        }
        let am = MatRef::from_column_major_slice_with_stride(span(a, n, n, lda), n, n, lda);
        let l = if up { am.transpose() } else { am };
        let mut bm = MatMut::from_column_major_slice_with_stride_mut(
            span_mut(b, n, nrhs, ldb),
            n,
            nrhs,
            ldb,
        );
        tri::solve_lower_triangular_in_place(l, bm.rb_mut(), Par::Seq);
        tri::solve_upper_triangular_in_place(l.transpose(), bm, Par::Seq);
    }
}

/// LU factorisation with partial pivoting and solve, `A·X = B`.
///
/// `ipiv` gets LAPACK's row interchanges (row `i` swapped with row
/// `ipiv[i]`, 1-based), converted from faer's permutation.
unsafe fn gesv<T: Real>(
    n: *const c_int,
    nrhs: *const c_int,
    a: *mut T,
    lda: *const c_int,
    ipiv: *mut c_int,
    b: *mut T,
    ldb: *const c_int,
    info: *mut c_int,
) {
    unsafe {
        let Some(n) = dim(n) else {
            return set(info, -1);
        };
        let Some(nrhs) = dim(nrhs) else {
            return set(info, -2);
        };
        let Some(lda) = dim(lda).filter(|&l| l >= n.max(1)) else {
            return set(info, -4);
        };
        let Some(ldb) = dim(ldb).filter(|&l| l >= n.max(1)) else {
            return set(info, -7);
        };
        set(info, 0);
        if n == 0 {
            return;
        }
        let mut am =
            MatMut::from_column_major_slice_with_stride_mut(span_mut(a, n, n, lda), n, n, lda);
        let (mut perm, mut perm_inv) = (vec![0usize; n], vec![0usize; n]);
        let mut mem = MemBuffer::new(lu_in_place_scratch::<usize, T>(
            n,
            n,
            Par::Seq,
            Default::default(),
        ));
        lu_in_place(
            am.rb_mut(),
            &mut perm,
            &mut perm_inv,
            Par::Seq,
            MemStack::new(&mut mem),
            Default::default(),
        );
        // Row i of P·A is row perm[i] of A: replay as successive swaps.
        let ipiv = std::slice::from_raw_parts_mut(ipiv, n);
        let mut row_at: Vec<usize> = (0..n).collect(); // original row now at position p
        let mut pos_of: Vec<usize> = (0..n).collect(); // position of original row r
        for i in 0..n {
            let j = pos_of[perm[i]];
            ipiv[i] = j as c_int + 1;
            let (ri, rj) = (row_at[i], row_at[j]);
            row_at.swap(i, j);
            pos_of[ri] = j;
            pos_of[rj] = i;
        }
        if let Some(i) = (0..n).find(|&i| am[(i, i)] == T::ZERO) {
            return set(info, i as c_int + 1);
        }
        if nrhs == 0 {
            return;
        }
        let mut bm = MatMut::from_column_major_slice_with_stride_mut(
            span_mut(b, n, nrhs, ldb),
            n,
            nrhs,
            ldb,
        );
        for (i, &p) in ipiv.iter().enumerate() {
            let j = p as usize - 1;
            if j != i {
                for c in 0..nrhs {
                    let t = bm[(i, c)];
                    bm[(i, c)] = bm[(j, c)];
                    bm[(j, c)] = t;
                }
            }
        }
        let lu = am.rb();
        tri::solve_unit_lower_triangular_in_place(lu, bm.rb_mut(), Par::Seq);
        tri::solve_upper_triangular_in_place(lu, bm, Par::Seq);
    }
}

use faer::reborrow::Reborrow;

/// Symmetric eigenvalues (ascending) and optionally eigenvectors, all or a
/// selection by value (`range = 'V'`, `vl < λ ≤ vu`) or by index (`'I'`).
unsafe fn syevr<T: Real>(
    jobz: *const c_char,
    range: *const c_char,
    uplo: *const c_char,
    n: *const c_int,
    a: *mut T,
    lda: *const c_int,
    vl: *const T,
    vu: *const T,
    il: *const c_int,
    iu: *const c_int,
    _abstol: *const T,
    m: *mut c_int,
    w: *mut T,
    z: *mut T,
    ldz: *const c_int,
    isuppz: *mut c_int,
    work: *mut T,
    lwork: *const c_int,
    iwork: *mut c_int,
    liwork: *const c_int,
    info: *mut c_int,
) {
    unsafe {
        let vectors = match flag(jobz) {
            b'V' => true,
            b'N' => false,
            _ => return set(info, -1),
        };
        let selection = flag(range);
        if !matches!(selection, b'A' | b'V' | b'I') {
            return set(info, -2);
        }
        let up = match flag(uplo) {
            b'U' => true,
            b'L' => false,
            _ => return set(info, -3),
        };
        let Some(n) = dim(n) else {
            return set(info, -4);
        };
        let Some(lda) = dim(lda).filter(|&l| l >= n.max(1)) else {
            return set(info, -6);
        };
        if selection == b'V' && n > 0 && (*vl).partial_cmp(&*vu) != Some(std::cmp::Ordering::Less) {
            return set(info, -8);
        }
        let (il, iu) = (*il, *iu);
        if selection == b'I' {
            if n == 0 && !(il == 1 && iu == 0) {
                return set(info, -9);
            }
            if n > 0 && !(il >= 1 && il <= n as c_int) {
                return set(info, -9);
            }
            if n > 0 && !(iu >= il && iu <= n as c_int) {
                return set(info, -10);
            }
        }
        let Some(ldz) = dim(ldz).filter(|&l| l >= 1 && (!vectors || l >= n)) else {
            return set(info, -15);
        };
        let (min_work, min_iwork) = ((26 * n).max(1), (10 * n).max(1));
        let (lwork, liwork) = (*lwork, *liwork);
        set(info, 0);
        if lwork == -1 || liwork == -1 {
            *work = T::from_usize(min_work);
            *iwork = min_iwork as c_int;
            return;
        }
        if (lwork as i64) < min_work as i64 {
            return set(info, -18);
        }
        if (liwork as i64) < min_iwork as i64 {
            return set(info, -20);
        }
        *m = 0;
        if n == 0 {
            return;
        }
        let am = MatRef::from_column_major_slice_with_stride(span(a, n, n, lda), n, n, lda);
        let lower = if up { am.transpose() } else { am };
        let compute = if vectors {
            ComputeEigenvectors::Yes
        } else {
            ComputeEigenvectors::No
        };
        let mut values = vec![T::ZERO; n];
        let mut u = Mat::<T>::zeros(if vectors { n } else { 0 }, if vectors { n } else { 0 });
        let mut mem = MemBuffer::new(self_adjoint_evd_scratch::<T>(
            n,
            compute,
            Par::Seq,
            Default::default(),
        ));
        let result = self_adjoint_evd(
            lower,
            faer::diag::DiagMut::from_slice_mut(&mut values),
            vectors.then_some(u.as_mut()),
            Par::Seq,
            MemStack::new(&mut mem),
            Default::default(),
        );
        if result.is_err() {
            return set(info, 1);
        }
        let chosen: Vec<usize> = match selection {
            b'A' => (0..n).collect(),
            b'V' => (0..n)
                .filter(|&i| values[i] > *vl && values[i] <= *vu)
                .collect(),
            _ => (il as usize - 1..iu as usize).collect(),
        };
        *m = chosen.len() as c_int;
        let w = std::slice::from_raw_parts_mut(w, n);
        for (k, &i) in chosen.iter().enumerate() {
            w[k] = values[i];
        }
        if vectors && !chosen.is_empty() {
            let mut zm = MatMut::from_column_major_slice_with_stride_mut(
                span_mut(z, n, chosen.len(), ldz),
                n,
                chosen.len(),
                ldz,
            );
            let support = std::slice::from_raw_parts_mut(isuppz, 2 * chosen.len());
            for (k, &i) in chosen.iter().enumerate() {
                for r in 0..n {
                    zm[(r, k)] = u[(r, i)];
                }
                let nonzero = |r: &usize| u[(*r, i)] != T::ZERO;
                support[2 * k] = (0..n).find(nonzero).map_or(1, |r| r + 1) as c_int;
                support[2 * k + 1] = (0..n).rev().find(nonzero).map_or(1, |r| r + 1) as c_int;
            }
        }
    }
}

/// Which singular vectors a job asks for: none, the thin set, all, or the
/// thin set written over `A`.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Job {
    None,
    Thin,
    Full,
    Overwrite,
}

impl Job {
    fn parse(c: u8) -> Option<Job> {
        match c {
            b'N' => Some(Job::None),
            b'S' => Some(Job::Thin),
            b'A' => Some(Job::Full),
            b'O' => Some(Job::Overwrite),
            _ => None,
        }
    }

    fn compute(self) -> ComputeSvdVectors {
        match self {
            Job::None => ComputeSvdVectors::No,
            Job::Thin | Job::Overwrite => ComputeSvdVectors::Thin,
            Job::Full => ComputeSvdVectors::Full,
        }
    }

    /// Number of vectors computed, for a side of dimension `d` with `k = min(m, n)`.
    fn count(self, d: usize, k: usize) -> usize {
        match self {
            Job::None => 0,
            Job::Thin | Job::Overwrite => k,
            Job::Full => d,
        }
    }
}

/// The SVD `A = U·Σ·Vᵀ` shared by `gesdd` and `gesvd`: `A` is `m × n`;
/// `U` goes to `u` (or over `A`), `Vᵀ` to `vt` (or over `A`). Argument
/// checks are the callers'; returns LAPACK's `info`.
unsafe fn svd_into<T: Real>(
    jobu: Job,
    jobvt: Job,
    m: usize,
    n: usize,
    a: *mut T,
    lda: usize,
    s: *mut T,
    u: *mut T,
    ldu: usize,
    vt: *mut T,
    ldvt: usize,
) -> c_int {
    unsafe {
        let k = m.min(n);
        if k == 0 {
            return 0;
        }
        let copy =
            MatRef::from_column_major_slice_with_stride(span(a, m, n, lda), m, n, lda).to_owned();
        let (nu, nv) = (jobu.count(m, k), jobvt.count(n, k));
        let mut um = Mat::<T>::zeros(m, nu);
        let mut vm = Mat::<T>::zeros(n, nv);
        let mut mem = MemBuffer::new(svd_scratch::<T>(
            m,
            n,
            jobu.compute(),
            jobvt.compute(),
            Par::Seq,
            Default::default(),
        ));
        let result = svd(
            copy.as_ref(),
            faer::diag::DiagMut::from_slice_mut(std::slice::from_raw_parts_mut(s, k)),
            (nu > 0).then_some(um.as_mut()),
            (nv > 0).then_some(vm.as_mut()),
            Par::Seq,
            MemStack::new(&mut mem),
            Default::default(),
        );
        if result.is_err() {
            return 1;
        }
        if nu > 0 {
            let (ptr, ld) = if jobu == Job::Overwrite {
                (a, lda)
            } else {
                (u, ldu)
            };
            let mut dst = MatMut::from_column_major_slice_with_stride_mut(
                span_mut(ptr, m, nu, ld),
                m,
                nu,
                ld,
            );
            dst.copy_from(&um);
        }
        if nv > 0 {
            let (ptr, ld) = if jobvt == Job::Overwrite {
                (a, lda)
            } else {
                (vt, ldvt)
            };
            let mut dst = MatMut::from_column_major_slice_with_stride_mut(
                span_mut(ptr, nv, n, ld),
                nv,
                n,
                ld,
            );
            dst.copy_from(vm.transpose());
        }
        0
    }
}

/// Checks the dimensions shared by `gesdd` and `gesvd`; `Err(info)` names
/// the first bad argument by its position (`m`, `n`, `lda` at `first`,
/// `first + 1`, `first + 3`; `ldu`, `ldvt` at `first + 6`, `first + 8`).
unsafe fn svd_dims(
    first: c_int,
    jobu: Job,
    jobvt: Job,
    m: *const c_int,
    n: *const c_int,
    lda: *const c_int,
    ldu: *const c_int,
    ldvt: *const c_int,
) -> Result<(usize, usize, usize, usize, usize), c_int> {
    unsafe {
        let m = dim(m).ok_or(-first)?;
        let n = dim(n).ok_or(-(first + 1))?;
        let lda = dim(lda).filter(|&l| l >= m.max(1)).ok_or(-(first + 3))?;
        let k = m.min(n);
        let need_u = match jobu {
            Job::Thin | Job::Full => m,
            _ => 1,
        };
        let ldu = dim(ldu)
            .filter(|&l| l >= need_u.max(1))
            .ok_or(-(first + 6))?;
        let need_vt = match jobvt {
            Job::Thin => k,
            Job::Full => n,
            _ => 1,
        };
        let ldvt = dim(ldvt)
            .filter(|&l| l >= need_vt.max(1))
            .ok_or(-(first + 8))?;
        Ok((m, n, lda, ldu, ldvt))
    }
}

/// SVD by divide and conquer (here faer's SVD): `jobz` = `A`, `S`, `O`, `N`.
unsafe fn gesdd<T: Real>(
    jobz: *const c_char,
    m: *const c_int,
    n: *const c_int,
    a: *mut T,
    lda: *const c_int,
    s: *mut T,
    u: *mut T,
    ldu: *const c_int,
    vt: *mut T,
    ldvt: *const c_int,
    work: *mut T,
    lwork: *const c_int,
    _iwork: *mut c_int,
    info: *mut c_int,
) {
    unsafe {
        let Some(job) = Job::parse(flag(jobz)) else {
            return set(info, -1);
        };
        let (Some(mm), Some(nn)) = (dim(m), dim(n)) else {
            return set(info, if dim(m).is_none() { -2 } else { -3 });
        };
        // 'O' writes the smaller side's vectors over A.
        let (jobu, jobvt) = match job {
            Job::Overwrite if mm >= nn => (Job::Overwrite, Job::Full),
            Job::Overwrite => (Job::Full, Job::Overwrite),
            j => (j, j),
        };
        let (m, n, lda, ldu, ldvt) = match svd_dims(2, jobu, jobvt, m, n, lda, ldu, ldvt) {
            Ok(d) => d,
            Err(e) => return set(info, e),
        };
        let (k, mx) = (m.min(n), m.max(n));
        let min_work = match job {
            Job::None => 3 * k + mx.max(7 * k),
            Job::Overwrite => 3 * k + mx.max(5 * k * k + 4 * k),
            _ => 3 * k + mx.max(4 * k * k + 4 * k),
        }
        .max(1);
        set(info, 0);
        if *lwork == -1 {
            *work = T::from_usize(min_work);
            return;
        }
        if (*lwork as i64) < min_work as i64 {
            return set(info, -12);
        }
        set(
            info,
            svd_into(jobu, jobvt, m, n, a, lda, s, u, ldu, vt, ldvt),
        );
    }
}

/// SVD by QR iteration (here faer's SVD): `jobu`, `jobvt` = `A`, `S`, `O`, `N`.
unsafe fn gesvd<T: Real>(
    jobu: *const c_char,
    jobvt: *const c_char,
    m: *const c_int,
    n: *const c_int,
    a: *mut T,
    lda: *const c_int,
    s: *mut T,
    u: *mut T,
    ldu: *const c_int,
    vt: *mut T,
    ldvt: *const c_int,
    work: *mut T,
    lwork: *const c_int,
    info: *mut c_int,
) {
    unsafe {
        let Some(ju) = Job::parse(flag(jobu)) else {
            return set(info, -1);
        };
        let Some(jv) =
            Job::parse(flag(jobvt)).filter(|j| !(*j == Job::Overwrite && ju == Job::Overwrite))
        else {
            return set(info, -2);
        };
        let (m, n, lda, ldu, ldvt) = match svd_dims(3, ju, jv, m, n, lda, ldu, ldvt) {
            Ok(d) => d,
            Err(e) => return set(info, e),
        };
        let (k, mx) = (m.min(n), m.max(n));
        let min_work = (3 * k + mx).max(5 * k).max(1);
        set(info, 0);
        if *lwork == -1 {
            *work = T::from_usize(min_work);
            return;
        }
        if (*lwork as i64) < min_work as i64 {
            return set(info, -13);
        }
        set(info, svd_into(ju, jv, m, n, a, lda, s, u, ldu, vt, ldvt));
    }
}

macro_rules! export {
    ($t:ty, $potrf:ident, $potrs:ident, $gesv:ident, $syevr:ident, $gesdd:ident, $gesvd:ident) => {
        /// LAPACK `?potrf`: Cholesky factorisation of a symmetric positive definite matrix.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $potrf(
            uplo: *const c_char,
            n: *const c_int,
            a: *mut $t,
            lda: *const c_int,
            info: *mut c_int,
        ) {
            unsafe { potrf(uplo, n, a, lda, info) }
        }

        /// LAPACK `?potrs`: solve with a Cholesky factor from `?potrf`.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $potrs(
            uplo: *const c_char,
            n: *const c_int,
            nrhs: *const c_int,
            a: *const $t,
            lda: *const c_int,
            b: *mut $t,
            ldb: *const c_int,
            info: *mut c_int,
        ) {
            unsafe { potrs(uplo, n, nrhs, a, lda, b, ldb, info) }
        }

        /// LAPACK `?gesv`: solve a general system by LU with partial pivoting.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $gesv(
            n: *const c_int,
            nrhs: *const c_int,
            a: *mut $t,
            lda: *const c_int,
            ipiv: *mut c_int,
            b: *mut $t,
            ldb: *const c_int,
            info: *mut c_int,
        ) {
            unsafe { gesv(n, nrhs, a, lda, ipiv, b, ldb, info) }
        }

        /// LAPACK `?syevr`: selected eigenvalues and eigenvectors of a symmetric matrix.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $syevr(
            jobz: *const c_char,
            range: *const c_char,
            uplo: *const c_char,
            n: *const c_int,
            a: *mut $t,
            lda: *const c_int,
            vl: *const $t,
            vu: *const $t,
            il: *const c_int,
            iu: *const c_int,
            abstol: *const $t,
            m: *mut c_int,
            w: *mut $t,
            z: *mut $t,
            ldz: *const c_int,
            isuppz: *mut c_int,
            work: *mut $t,
            lwork: *const c_int,
            iwork: *mut c_int,
            liwork: *const c_int,
            info: *mut c_int,
        ) {
            unsafe {
                syevr(
                    jobz, range, uplo, n, a, lda, vl, vu, il, iu, abstol, m, w, z, ldz, isuppz,
                    work, lwork, iwork, liwork, info,
                )
            }
        }

        /// LAPACK `?gesdd`: singular value decomposition.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $gesdd(
            jobz: *const c_char,
            m: *const c_int,
            n: *const c_int,
            a: *mut $t,
            lda: *const c_int,
            s: *mut $t,
            u: *mut $t,
            ldu: *const c_int,
            vt: *mut $t,
            ldvt: *const c_int,
            work: *mut $t,
            lwork: *const c_int,
            iwork: *mut c_int,
            info: *mut c_int,
        ) {
            unsafe {
                gesdd(
                    jobz, m, n, a, lda, s, u, ldu, vt, ldvt, work, lwork, iwork, info,
                )
            }
        }

        /// LAPACK `?gesvd`: singular value decomposition.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $gesvd(
            jobu: *const c_char,
            jobvt: *const c_char,
            m: *const c_int,
            n: *const c_int,
            a: *mut $t,
            lda: *const c_int,
            s: *mut $t,
            u: *mut $t,
            ldu: *const c_int,
            vt: *mut $t,
            ldvt: *const c_int,
            work: *mut $t,
            lwork: *const c_int,
            info: *mut c_int,
        ) {
            unsafe {
                gesvd(
                    jobu, jobvt, m, n, a, lda, s, u, ldu, vt, ldvt, work, lwork, info,
                )
            }
        }
    };
}

export!(f64, dpotrf_, dpotrs_, dgesv_, dsyevr_, dgesdd_, dgesvd_);
export!(f32, spotrf_, spotrs_, sgesv_, ssyevr_, sgesdd_, sgesvd_);
