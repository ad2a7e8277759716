//! A small dense matrix stored by rows, and the dot product its products use.
//!
//! The right-hand sides multiply small dense matrices (the rotor's modal
//! gyroscopic matrix, a wavy spring's `M⁻¹K`) with state vectors every
//! evaluation. Four independent partial sums over exact chunks compile to
//! packed arithmetic without bounds checks; a sequential sum is one long
//! dependency chain, and nalgebra's generic `gemv` spent ~6 instructions per
//! multiply–add at these sizes (callgrind, docs/validation.md). Where the CPU
//! has AVX (checked at run time) the matrix product keeps the four lanes in one
//! register, with the same sums in the same order: results are bit for bit the
//! same, the wavy spring's drop takes 24 % fewer instructions.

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
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU has AVX (checked at run time).
            unsafe { self.mul_into_avx(a, x, out) };
            return;
        }
        self.rows_into(a, x, out, dot4);
    }

    /// [`DenseRows::mul_into`] with the four lanes in one AVX register: the
    /// same products and sums in the same order, half the instructions.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn mul_into_avx(&self, a: f64, x: &[f64], out: &mut [f64]) {
        // SAFETY: AVX is enabled in this function.
        self.rows_into(a, x, out, |row, x| unsafe { dot4_avx(row, x) });
    }

    #[inline(always)]
    fn rows_into(&self, a: f64, x: &[f64], out: &mut [f64], dot: impl Fn(&[f64], &[f64]) -> f64) {
        for (o, row) in out.iter_mut().zip(self.value.chunks_exact(self.n_cols)) {
            *o = a * dot(row, x);
        }
    }
}

/// `y += α x` over the common length. Elementwise, so every instruction set
/// gives the same result; AVX where the CPU has it.
#[inline]
pub fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: the CPU has AVX (checked at run time).
        unsafe { axpy_avx(alpha, x, y) };
        return;
    }
    axpy_body(alpha, x, y);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn axpy_avx(alpha: f64, x: &[f64], y: &mut [f64]) {
    axpy_body(alpha, x, y);
}

#[inline(always)]
fn axpy_body(alpha: f64, x: &[f64], y: &mut [f64]) {
    for (b, a) in y.iter_mut().zip(x) {
        *b += alpha * a;
    }
}

/// [`dot4`] with its four lanes in one AVX register.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn dot4_avx(a: &[f64], b: &[f64]) -> f64 {
    use std::arch::x86_64::{_mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_setzero_pd, _mm256_storeu_pd};
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let body = n - n % 4;
    let mut lanes = [0.0; 4];
    // SAFETY: AVX is enabled here; every load reads four in-bounds elements of
    // a chunk of exactly four, and the store writes the four elements of `lanes`.
    unsafe {
        let mut acc = _mm256_setzero_pd();
        for (x, y) in a[..body].chunks_exact(4).zip(b[..body].chunks_exact(4)) {
            acc = _mm256_add_pd(acc, _mm256_mul_pd(_mm256_loadu_pd(x.as_ptr()), _mm256_loadu_pd(y.as_ptr())));
        }
        _mm256_storeu_pd(lanes.as_mut_ptr(), acc);
    }
    a[body..].iter().zip(&b[body..]).fold((lanes[0] + lanes[1]) + (lanes[2] + lanes[3]), |s, (x, y)| s + x * y)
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

    /// The AVX products are bit for bit the portable ones: the same lanes, sums and order.
    #[test]
    fn the_avx_products_equal_the_portable_ones_bit_for_bit() {
        for n in [1, 4, 7, 16, 48, 51] {
            let a = nalgebra::DMatrix::from_fn(n, n, |i, j| ((i * 13 + j * 5) % 17) as f64 * 0.37 - 2.9 + 1e-3 * (i as f64).sin());
            let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.41).cos() * 1e3).collect();
            let rows = DenseRows::from_dense(&a);
            let mut fast = vec![0.0; n];
            rows.mul_into(0.7, &x, &mut fast);
            let slow: Vec<f64> = (0..n).map(|i| 0.7 * dot4(&rows.value[i * n..(i + 1) * n], &x)).collect();
            assert_eq!(fast, slow, "n {n}");
            let mut y: Vec<f64> = x.iter().map(|v| v * 0.5).collect();
            let mut z = y.clone();
            axpy(-1.3, &x, &mut y);
            for (b, a) in z.iter_mut().zip(&x) {
                *b += -1.3 * a;
            }
            assert_eq!(y, z);
        }
    }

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
