//! Illustrative, plainly synthetic O-ring data (issue 5): the measured
//! Viton-70 curves of Smalley et al. (1978) used in chapter V are not
//! available. Generated from a fractional Zener law with stated parameters and
//! 2 % seeded multiplicative noise; never attributed to Smalley.

use rand::{Rng, SeedableRng};

use super::oring_data::{OringData, OringPoint};

/// `K*(ω) = K_e + (K_g − K_e) (iωτ)^α / (1 + (iωτ)^α)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FractionalZener {
    /// Equilibrium (low-frequency) stiffness K_e, N/m.
    pub k_equilibrium: f64,
    /// Glassy (high-frequency) stiffness K_g, N/m.
    pub k_glassy: f64,
    /// Relaxation time τ, s.
    pub tau: f64,
    /// Fractional order α ∈ (0, 1].
    pub alpha: f64,
}

impl FractionalZener {
    /// Complex stiffness at ω (rad/s): (real, imaginary).
    pub fn stiffness(&self, omega: f64) -> (f64, f64) {
        let x = (omega * self.tau).powf(self.alpha);
        let phase = self.alpha * std::f64::consts::FRAC_PI_2;
        let z = nalgebra::Complex::from_polar(x, phase);
        let k = self.k_equilibrium + (self.k_glassy - self.k_equilibrium) * z / (1.0 + z);
        (k.re, k.im)
    }
}

/// The shipped synthetic set at a squeeze ratio (%): K_e = 2e6 N/m × (s/10)^1.3,
/// K_g = 10 K_e, τ = 1/(2π·150 Hz), α = 0.6; 25 log-spaced points 10–1000 Hz.
pub fn synthetic_viton(squeeze_percent: f64, seed: u64) -> OringData {
    generate(squeeze_percent, seed, 0.02)
}

/// The shipped law without noise: the truth the synthetic sets sample.
#[cfg(test)]
pub(crate) fn noise_free(squeeze_percent: f64) -> OringData {
    generate(squeeze_percent, 0, 0.0)
}

fn generate(squeeze_percent: f64, seed: u64, noise_amplitude: f64) -> OringData {
    let law = FractionalZener {
        k_equilibrium: 2e6 * (squeeze_percent / 10.0).powf(1.3),
        k_glassy: 2e7 * (squeeze_percent / 10.0).powf(1.3),
        tau: 1.0 / (2.0 * std::f64::consts::PI * 150.0),
        alpha: 0.6,
    };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let points = (0..25)
        .map(|i| {
            let f = 10.0 * 100f64.powf(i as f64 / 24.0);
            let (re, im) = law.stiffness(2.0 * std::f64::consts::PI * f);
            let noise = |rng: &mut rand_chacha::ChaCha8Rng| 1.0 + noise_amplitude * (2.0 * rng.r#gen::<f64>() - 1.0);
            let k = re * noise(&mut rng);
            OringPoint { frequency_hz: (f * 1000.0).round() / 1000.0, stiffness: k, loss_factor: im / re * noise(&mut rng) }
        })
        .collect();
    let metadata = vec![
        ("material".into(), "fluoroelastomer (Viton-70-like), SYNTHETIC".into()),
        ("synthetic".into(), "true — illustrative data, not measured, not Smalley et al. (1978)".into()),
        ("law".into(), format!("fractional Zener K_e={:.4e} N/m, K_g={:.4e} N/m, tau={:.4e} s, alpha=0.6, 2% noise, seed {seed}", law.k_equilibrium, law.k_glassy, law.tau)),
        ("squeeze_ratio_percent".into(), format!("{squeeze_percent}")),
        ("cross_section_mm".into(), "3.53".into()),
        ("temperature_c".into(), "25".into()),
        ("source".into(), "catcher fit::synthetic_viton".into()),
    ];
    OringData { metadata, points, warnings: Vec::new() }
}
