//! # isd-lapack
//!
//! The Fortran BLAS and LAPACK entry points that Clarabel's semidefinite
//! cone calls (through the `blas` and `lapack` crates), implemented on faer,
//! so that the SDP solver builds and runs in pure Rust with no system
//! OpenBLAS and nothing downloaded at build time.
//!
//! Exported, each in single (`s…_`) and double (`d…_`) precision, with the
//! reference calling convention (every argument by pointer, column-major
//! storage, no hidden string lengths — as `blas-sys`/`lapack-sys` declare
//! them):
//!
//! | BLAS | LAPACK |
//! |---|---|
//! | `gemm`, `gemv`, `symv`, `syrk`, `syr2k` | `potrf`, `potrs`, `gesv`, `syevr`, `gesdd`, `gesvd` |
//!
//! Semantics follow the reference implementation: only the referenced
//! triangle of a symmetric matrix is read or written, `beta = 0` ignores the
//! input contents, `lwork = -1` (and `liwork = -1`) is a workspace query
//! that writes the required size to `work[0]` (and `iwork[0]`), and a bad
//! argument gives `info = -i` for argument `i`. Where reference BLAS would
//! call `xerbla` (BLAS routines have no `info`), nothing is written.
//!
//! The crate only has to be linked: depend on it and write
//! `use isd_lapack as _;` once.
//!
//! Numerical work is faer's: matrix products (`matmul`, triangular
//! `matmul`), Cholesky, partial-pivoting LU, the self-adjoint eigensolver
//! and the SVD. The workspace sizes returned by queries are the reference
//! LAPACK minimums; faer's own scratch memory is allocated internally.

#![deny(missing_docs)]
#![allow(clippy::too_many_arguments, clippy::missing_safety_doc)]

mod blas;
mod lapack;
mod real;

pub use real::Real;

/// Reads a Fortran character argument, upper-cased.
///
/// # Safety
/// `c` points to a readable byte.
unsafe fn flag(c: *const std::ffi::c_char) -> u8 {
    unsafe { (*c as u8).to_ascii_uppercase() }
}

/// Column-major view of an `nrows × ncols` matrix with leading dimension
/// `ld`, as a slice of the elements it spans.
///
/// # Safety
/// `ptr` is valid for that span whenever it is non-empty.
unsafe fn span<'a, T>(ptr: *const T, nrows: usize, ncols: usize, ld: usize) -> &'a [T] {
    if nrows == 0 || ncols == 0 {
        return &[];
    }
    unsafe { std::slice::from_raw_parts(ptr, (ncols - 1) * ld + nrows) }
}

/// Mutable counterpart of [`span`].
///
/// # Safety
/// As [`span`], and nothing else refers to the span.
unsafe fn span_mut<'a, T>(ptr: *mut T, nrows: usize, ncols: usize, ld: usize) -> &'a mut [T] {
    if nrows == 0 || ncols == 0 {
        return &mut [];
    }
    unsafe { std::slice::from_raw_parts_mut(ptr, (ncols - 1) * ld + nrows) }
}

/// Reads an integer dimension; `None` when negative.
///
/// # Safety
/// `p` points to a readable `c_int`.
unsafe fn dim(p: *const std::ffi::c_int) -> Option<usize> {
    usize::try_from(unsafe { *p }).ok()
}
