//! The linear combinations of stage derivatives that every Runge–Kutta step
//! forms, `y + Σ a_j k_j`, in one pass over the state.

/// `out = base + Σ a_j k_j`, the terms added in order to each entry (the
/// same sums as successive axpys, so bit-identical to them), in blocks of
/// eight entries that stay in registers across the terms: one pass over the
/// state instead of one per stage.
#[inline]
pub(crate) fn combine(base: &[f64], terms: &[(f64, &[f64])], out: &mut [f64]) {
    const BLOCK: usize = 8;
    let n = out.len();
    let body = n - n % BLOCK;
    for (c, o) in out[..body].chunks_exact_mut(BLOCK).enumerate() {
        let at = c * BLOCK;
        let mut acc = [0.0; BLOCK];
        acc.copy_from_slice(&base[at..at + BLOCK]);
        for &(a, k) in terms {
            let kc = &k[at..at + BLOCK];
            for l in 0..BLOCK {
                acc[l] += a * kc[l];
            }
        }
        o.copy_from_slice(&acc);
    }
    for i in body..n {
        let mut v = base[i];
        for &(a, k) in terms {
            v += a * k[i];
        }
        out[i] = v;
    }
}
