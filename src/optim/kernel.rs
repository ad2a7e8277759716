//! The Matérn-5/2 covariance with one length scale per input dimension
//! (automatic relevance determination), on inputs scaled to the unit box.
//!
//! k(r) = σ² (1 + √5 r + 5r²/3) exp(−√5 r),  r² = Σ_j (Δ_j / ℓ_j)².
//! Twice differentiable sample paths: smooth enough for drop-simulation
//! responses, not as overconfident as the squared exponential.
//!
//! Mixed inputs (a categorical design variable such as the damper type):
//! the point carries its choice as one more coordinate after the continuous
//! ones, and the kernel is the product
//!   k((x, c), (x', c')) = k_M(x, x') · C(c, c'),  C = 1 if c = c', else θ,
//! with the exchangeable correlation θ ∈ [0, 1) of any two distinct choices
//! (every pair alike: the kernel does not depend on the order in which the
//! choices are listed). C = (1 − θ) I + θ 11ᵀ is positive semi-definite, so
//! the product of the two is a valid covariance (Schur product theorem).
//! Continuous variables inactive under a choice sit at the box centre; their
//! contribution to k_M between choices is absorbed by θ.


const SQRT_5: f64 = 2.23606797749979;

/// Kernel hyperparameters, for standardised outputs.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Hyperparameters {
    /// ℓ_j per input dimension (unit-box units).
    pub length_scales: Vec<f64>,
    /// σ², the prior variance of the latent function.
    pub signal_variance: f64,
    /// σ_n², the observation noise variance (a small nugget for deterministic simulations).
    pub noise_variance: f64,
    /// θ, the correlation of two distinct choices (`None`: no categorical coordinate).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub category_correlation: Option<f64>,
}

impl Hyperparameters {
    /// The correlation part (1 + √5 r + 5r²/3) e^{−√5 r} at scaled distance r.
    pub fn correlation(r: f64) -> f64 {
        Self::correlation_and_factor(r).0
    }

    /// r between two points.
    pub fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        a.iter().zip(b).zip(&self.length_scales).map(|((x, y), l)| ((x - y) / l).powi(2)).sum::<f64>().sqrt()
    }

    /// k(a, b) without the noise term.
    pub fn covariance(&self, a: &[f64], b: &[f64]) -> f64 {
        self.signal_variance * Self::correlation(self.distance(a, b)) * self.category_factor(a, b)
    }

    /// C(c, c'): 1 for the same choice (or no categorical coordinate), θ otherwise.
    pub fn category_factor(&self, a: &[f64], b: &[f64]) -> f64 {
        let d = self.length_scales.len();
        match (self.category_correlation, a.get(d), b.get(d)) {
            (Some(theta), Some(ca), Some(cb)) if ca != cb => theta,
            _ => 1.0,
        }
    }

    /// −(1/r) dρ/dr = (5/3)(1 + √5 r) e^{−√5 r}: the factor of every length-scale derivative,
    /// ∂k/∂ln ℓ_j = σ² · this · (Δ_j/ℓ_j)².
    pub fn length_scale_factor(r: f64) -> f64 {
        Self::correlation_and_factor(r).1
    }

    /// Both of the above from one exponential (the likelihood gradient needs both per pair).
    pub fn correlation_and_factor(r: f64) -> (f64, f64) {
        let s = SQRT_5 * r;
        let e = (-s).exp();
        ((1.0 + s + s * s / 3.0) * e, 5.0 / 3.0 * (1.0 + s) * e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn correlation_is_one_at_zero_and_decays() {
        assert_eq!(Hyperparameters::correlation(0.0), 1.0);
        assert!(Hyperparameters::correlation(1.0) < 0.6 && Hyperparameters::correlation(1.0) > 0.4);
        assert!(Hyperparameters::correlation(5.0) < 1e-3);
    }

    #[test]
    fn length_scale_derivative_matches_a_finite_difference() {
        let h = |l: f64| Hyperparameters { length_scales: vec![l, 0.7], signal_variance: 1.3, noise_variance: 0.0, category_correlation: None };
        let (a, b) = ([0.1, 0.4], [0.5, 0.2]);
        let l = 0.3;
        let eps = 1e-6;
        let numeric = (h(l * (1.0 + eps)).covariance(&a, &b) - h(l * (1.0 - eps)).covariance(&a, &b)) / (2.0 * eps);
        let r = h(l).distance(&a, &b);
        let analytic = 1.3 * Hyperparameters::length_scale_factor(r) * ((a[0] - b[0]) / l).powi(2);
        assert!((numeric - analytic).abs() < 1e-6 * analytic.abs(), "{numeric} vs {analytic}");
    }

    #[test]
    fn mixed_kernel_is_positive_definite_and_ignores_the_order_of_the_choices() {
        // Points of three choices; relabelling the choices (a permutation) must
        // leave the covariance matrix unchanged, and its eigenvalues positive.
        let h = Hyperparameters { length_scales: vec![0.3, 0.5], signal_variance: 1.0, noise_variance: 0.0, category_correlation: Some(0.6) };
        let pts: Vec<Vec<f64>> = (0..12).map(|i| vec![(i as f64 * 0.37) % 1.0, (i as f64 * 0.71) % 1.0, (i % 3) as f64]).collect();
        let k = |p: &[Vec<f64>]| nalgebra::DMatrix::from_fn(p.len(), p.len(), |a, b| h.covariance(&p[a], &p[b]));
        let k0 = k(&pts);
        let min_eig = k0.clone().symmetric_eigen().eigenvalues.min();
        assert!(min_eig > 1e-6, "smallest eigenvalue {min_eig}");
        let relabel = [2.0, 0.0, 1.0];
        let permuted: Vec<Vec<f64>> = pts.iter().map(|p| vec![p[0], p[1], relabel[p[2] as usize]]).collect();
        assert!((k(&permuted) - &k0).abs().max() < 1e-15);
        // Distinct choices at the same continuous point correlate by θ exactly.
        assert!((h.covariance(&[0.2, 0.2, 0.0], &[0.2, 0.2, 1.0]) - 0.6).abs() < 1e-15);
        // θ beyond [0, 1] breaks positive definiteness: the test can fail.
        let bad = Hyperparameters { category_correlation: Some(-0.9), ..h.clone() };
        let same_x: Vec<Vec<f64>> = (0..3).map(|c| vec![0.5, 0.5, c as f64]).collect();
        let kb = nalgebra::DMatrix::from_fn(3, 3, |a, b| bad.covariance(&same_x[a], &same_x[b]));
        assert!(kb.symmetric_eigen().eigenvalues.min() < 0.0);
    }
}
