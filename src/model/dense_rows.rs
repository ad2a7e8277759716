//! A small dense matrix stored by rows, and the dot product its products use.
//!
//! The right-hand sides multiply small dense matrices (the rotor's modal
//! gyroscopic matrix, a wavy spring's `M⁻¹K`) with state vectors every
//! evaluation. Four independent partial sums over exact chunks compile to
//! packed arithmetic without bounds checks; a sequential sum is one long
//! dependency chain, and nalgebra's generic `gemv` spent ~6 instructions per
//! multiply–add at these sizes (callgrind, docs/validation.md).

/// A dense matrix by rows.
#[derive(Debug, Clone, PartialEq)]
pub struct DenseRows {
    n_cols: usize,
    value: Vec<f64>,
}

impl DenseRows {
    pub fn from_dense(a: &nalgebra::DMatrix<f64>) -> Self {
        let value = (0..a.nrows()).flat_map(|i| (0..a.ncols()).map(move |j| a[(i, j)])).collect();
        Self { n_cols: a.ncols(), value }
    }

    pub fn n_rows(&self) -> usize {
        if self.n_cols == 0 { 0 } else { self.value.len() / self.n_cols }
    }

    /// Row i times x.
    #[inline]
    pub fn row_dot(&self, i: usize, x: &[f64]) -> f64 {
        dot4(&self.value[i * self.n_cols..(i + 1) * self.n_cols], x)
    }

    /// `out = a · (A x)`.
    #[inline]
    pub fn mul_into(&self, a: f64, x: &[f64], out: &mut [f64]) {
        for (o, row) in out.iter_mut().zip(self.value.chunks_exact(self.n_cols)) {
            *o = a * dot4(row, x);
        }
    }
}

/// Dot product with four partial sums (lane l sums the entries ≡ l mod 4, the
/// tail after them). On x86-64 the lanes are two SSE2 registers (SSE2 is part
/// of the x86-64 baseline): the same additions in the same order as the
/// portable version, so results are identical on every machine.
#[inline]
pub fn dot4(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let body = n - n % 4;
    let lanes = lanes4(&a[..body], &b[..body]);
    a[body..].iter().zip(&b[body..]).fold((lanes[0] + lanes[1]) + (lanes[2] + lanes[3]), |s, (x, y)| s + x * y)
}

/// The four lane sums of `a · b` over a length that is a multiple of four.
#[cfg(target_arch = "x86_64")]
#[inline]
fn lanes4(a: &[f64], b: &[f64]) -> [f64; 4] {
    use std::arch::x86_64::{_mm_add_pd, _mm_loadu_pd, _mm_mul_pd, _mm_setzero_pd, _mm_storeu_pd};
    debug_assert!(a.len() == b.len() && a.len() % 4 == 0);
    let mut out = [0.0; 4];
    // SAFETY: SSE2 is enabled on every x86-64 target; every load reads four
    // in-bounds elements of a chunk of exactly four, and the stores write the
    // four elements of `out`.
    unsafe {
        let (mut lo, mut hi) = (_mm_setzero_pd(), _mm_setzero_pd());
        for (x, y) in a.chunks_exact(4).zip(b.chunks_exact(4)) {
            lo = _mm_add_pd(lo, _mm_mul_pd(_mm_loadu_pd(x.as_ptr()), _mm_loadu_pd(y.as_ptr())));
            hi = _mm_add_pd(hi, _mm_mul_pd(_mm_loadu_pd(x.as_ptr().add(2)), _mm_loadu_pd(y.as_ptr().add(2))));
        }
        _mm_storeu_pd(out.as_mut_ptr(), lo);
        _mm_storeu_pd(out.as_mut_ptr().add(2), hi);
    }
    out
}

#[cfg(not(target_arch = "x86_64"))]
#[inline]
fn lanes4(a: &[f64], b: &[f64]) -> [f64; 4] {
    let mut acc = [0.0; 4];
    for (x, y) in a.chunks_exact(4).zip(b.chunks_exact(4)) {
        for l in 0..4 {
            acc[l] += x[l] * y[l];
        }
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_times_a_vector_equal_nalgebra_at_every_length() {
        for n in [1, 3, 4, 7, 16, 48] {
            let a = nalgebra::DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 11) as f64 - 5.0 + 0.1 * j as f64);
            let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
            let expect = &a * nalgebra::DVector::from_column_slice(&x);
            let rows = DenseRows::from_dense(&a);
            let mut out = vec![0.0; n];
            rows.mul_into(-2.0, &x, &mut out);
            assert_eq!(rows.n_rows(), n);
            for i in 0..n {
                assert!((out[i] + 2.0 * expect[i]).abs() < 1e-12 * (1.0 + expect[i].abs()), "n {n} row {i}");
                assert!((rows.row_dot(i, &x) - expect[i]).abs() < 1e-12 * (1.0 + expect[i].abs()));
            }
        }
    }
}
