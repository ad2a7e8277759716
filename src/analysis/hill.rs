//! Parametric stability of the rotor bouncing on its auxiliary bearing:
//! the Mathieu–Hill analysis of section 7.3 (eqs. 114–125).
//!
//! While the rotor rolls in the AB it is an oscillator of natural frequency
//! ω_n; each revolution the imbalance lifts it off for a fraction f of the
//! period (Fig. 110: f ≈ 0.3), and the contact stiffness is lost (eq. 115,
//! the "contact" function U(t) of Fig. 109). In τ = ωt the perturbation
//! obeys eq. 120,
//!
//!   η'' + 2ζ r η' + r² (1 − U(τ)) η = 0,   r = ω_n / ω,
//!
//! a damped Hill equation (eq. 123) whose coefficient is a rectangular wave
//! (Meissner's equation). Its Fourier form (eqs. 121–124) gives the text's
//! α = r² (1 − 2ε/π) and γ = 2r²/π with 2ε/π = f. Here the stability is
//! computed without truncating that series: from the Floquet multipliers of
//! the monodromy matrix over one period, exactly, as the product of the
//! matrix exponentials of the contact and the loose parts. A multiplier
//! beyond the unit circle is a growing response: parametric resonance.
//! Tongues open near ω ≈ 2ω_n√(1−f)/k, k = 1, 2, …: for f = 0.3 at
//! ω ≈ 1.67 ω_n (the ½X whirl; the text's 1.7 ω_n) and ω ≈ ω_n/1.19 (the 1X
//! whirl).

use nalgebra::{Matrix2, Vector2};

/// Largest Floquet multiplier modulus of x' = A(τ) x over one period, from its monodromy matrix.
pub fn spectral_radius(m: &Matrix2<f64>) -> f64 {
    let (tr, det) = (m.trace(), m.determinant());
    let disc = tr * tr - 4.0 * det;
    if disc >= 0.0 {
        let s = disc.sqrt();
        ((tr + s) / 2.0).abs().max(((tr - s) / 2.0).abs())
    } else {
        det.abs().sqrt()
    }
}

/// State matrix of η'' + 2μ η' + q η = 0 as x = (η, η').
fn state_matrix(q: f64, mu: f64) -> Matrix2<f64> {
    Matrix2::new(0.0, 1.0, -q, -2.0 * mu)
}

/// Monodromy matrix of eq. 120 over one revolution (τ from 0 to 2π): the
/// contact part, 2π(1 − f) long with stiffness r², then the loose part,
/// 2πf long without. Where the loose window sits in the period does not
/// change the multipliers (a cyclic shift is a similarity transform).
pub fn rotor_ab_monodromy(speed_ratio: f64, zeta: f64, loose_fraction: f64) -> Matrix2<f64> {
    let r = 1.0 / speed_ratio;
    let mu = zeta * r;
    let two_pi = 2.0 * std::f64::consts::PI;
    let contact = (state_matrix(r * r, mu) * (two_pi * (1.0 - loose_fraction))).exp();
    let loose = (state_matrix(0.0, mu) * (two_pi * loose_fraction)).exp();
    loose * contact
}

/// Largest Floquet multiplier of the rotor on its AB at ω/ω_n = `speed_ratio`.
pub fn rotor_ab_multiplier(speed_ratio: f64, zeta: f64, loose_fraction: f64) -> f64 {
    spectral_radius(&rotor_ab_monodromy(speed_ratio, zeta, loose_fraction))
}

/// Monodromy matrix of η'' + 2μ η' + q(τ) η = 0 over `period`, by RK4 in
/// `steps` steps: for smooth coefficients (the Mathieu equation).
pub fn monodromy(q: impl Fn(f64) -> f64, mu: f64, period: f64, steps: usize) -> Matrix2<f64> {
    let h = period / steps as f64;
    let f = |t: f64, x: Vector2<f64>| state_matrix(q(t), mu) * x;
    let mut cols = [Vector2::new(1.0, 0.0), Vector2::new(0.0, 1.0)];
    for x in &mut cols {
        let mut t = 0.0;
        for _ in 0..steps {
            let k1 = f(t, *x);
            let k2 = f(t + h / 2.0, *x + k1 * (h / 2.0));
            let k3 = f(t + h / 2.0, *x + k2 * (h / 2.0));
            let k4 = f(t + h, *x + k3 * h);
            *x += (k1 + 2.0 * k2 + 2.0 * k3 + k4) * (h / 6.0);
            t += h;
        }
    }
    Matrix2::from_columns(&cols)
}

/// The Mathieu equation y'' + (δ + ε cos t) y = 0: its largest multiplier (period 2π).
pub fn mathieu_multiplier(delta: f64, epsilon: f64) -> f64 {
    spectral_radius(&monodromy(|t| delta + epsilon * t.cos(), 0.0, 2.0 * std::f64::consts::PI, 2000))
}

/// The stability chart of eq. 120 over speed ratio ω/ω_n (x) and loose fraction f (y).
#[derive(Debug, Clone, serde::Serialize)]
pub struct HillChart {
    pub damping_ratio: f64,
    pub speed_ratio: Vec<f64>,
    pub loose_fraction: Vec<f64>,
    /// `max_multiplier[iy][ix]`: > 1 is parametrically unstable.
    pub max_multiplier: Vec<Vec<f64>>,
}

impl HillChart {
    pub fn compute(damping_ratio: f64, speed_ratio: Vec<f64>, loose_fraction: Vec<f64>) -> Self {
        let max_multiplier = loose_fraction.iter().map(|&f| speed_ratio.iter().map(|&s| rotor_ab_multiplier(s, damping_ratio, f)).collect()).collect();
        Self { damping_ratio, speed_ratio, loose_fraction, max_multiplier }
    }

    /// The unstable speed-ratio intervals at loose fraction row `iy`.
    pub fn unstable_bands(&self, iy: usize) -> Vec<(f64, f64)> {
        let row = &self.max_multiplier[iy];
        let mut bands = Vec::new();
        let mut start: Option<usize> = None;
        for (i, &m) in row.iter().enumerate() {
            match (m > 1.0, start) {
                (true, None) => start = Some(i),
                (false, Some(s)) => {
                    bands.push((self.speed_ratio[s], self.speed_ratio[i - 1]));
                    start = None;
                }
                _ => {}
            }
        }
        if let Some(s) = start {
            bands.push((self.speed_ratio[s], *self.speed_ratio.last().unwrap_or(&0.0)));
        }
        bands
    }
}

/// The text's Fourier reading of eq. 122 (eq. 124): α and γ at ω/ω_n with loose fraction f.
pub fn text_alpha_gamma(speed_ratio: f64, loose_fraction: f64) -> (f64, f64) {
    let r2 = 1.0 / (speed_ratio * speed_ratio);
    (r2 * (1.0 - loose_fraction), 2.0 * r2 / std::f64::consts::PI)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// δ on a Mathieu transition curve at ε, found by bisection between a
    /// stable and an unstable δ.
    fn boundary(epsilon: f64, mut stable: f64, mut unstable: f64) -> f64 {
        let (ms, mu) = (mathieu_multiplier(stable, epsilon), mathieu_multiplier(unstable, epsilon));
        assert!(ms <= 1.0 + 1e-9 && mu > 1.0 + 1e-9, "ε {epsilon}: δ {stable} → {ms}, δ {unstable} → {mu}");
        for _ in 0..50 {
            let mid = 0.5 * (stable + unstable);
            if mathieu_multiplier(mid, epsilon) > 1.0 + 1e-9 { unstable = mid } else { stable = mid }
        }
        0.5 * (stable + unstable)
    }

    /// The Ince–Strutt diagram's transition curves (perturbation series,
    /// e.g. Nayfeh & Mook, Nonlinear Oscillations, §5.2): δ = ¼ ± ε/2 − ε²/8
    /// ∓ ε³/32; δ = 1 − ε²/12 and δ = 1 + 5ε²/12; δ = −ε²/2.
    #[test]
    fn floquet_boundaries_match_the_ince_strutt_curves() {
        for eps in [0.1, 0.2, 0.4] {
            let lower = boundary(eps, 0.25 - 0.75 * eps, 0.25);
            let upper = boundary(eps, 0.25 + eps, 0.25);
            let e2 = eps * eps;
            let tol = eps.powi(4);
            assert!((lower - (0.25 - eps / 2.0 - e2 / 8.0 + eps * e2 / 32.0)).abs() < tol, "ε {eps}: lower {lower}");
            assert!((upper - (0.25 + eps / 2.0 - e2 / 8.0 - eps * e2 / 32.0)).abs() < tol, "ε {eps}: upper {upper}");
            let second_lower = boundary(eps, 1.0 - eps, 1.0);
            let second_upper = boundary(eps, 1.0 + eps, 1.0 + e2 / 6.0);
            assert!((second_lower - (1.0 - e2 / 12.0)).abs() < 2.0 * tol, "ε {eps}: {second_lower}");
            assert!((second_upper - (1.0 + 5.0 * e2 / 12.0)).abs() < 2.0 * tol, "ε {eps}: {second_upper}");
            let zeroth = boundary(eps, 0.01, -e2);
            assert!((zeroth - (-e2 / 2.0)).abs() < tol, "ε {eps}: {zeroth}");
        }
    }

    /// The exact piecewise monodromy against RK4 on the same rectangular coefficient.
    #[test]
    fn the_exact_monodromy_matches_integration() {
        for (s, zeta, f) in [(1.7, 0.05, 0.3), (0.84, 0.02, 0.3), (2.5, 0.1, 0.1)] {
            let exact = rotor_ab_monodromy(s, zeta, f);
            let r = 1.0 / s;
            let two_pi = 2.0 * std::f64::consts::PI;
            // Smooth enough for RK4: the jump sits exactly on a step boundary.
            let steps = 200_000;
            let q = |t: f64| if t < two_pi * (1.0 - f) - 1e-12 { r * r } else { 0.0 };
            let numeric = monodromy(q, zeta * r, two_pi, steps);
            assert!((exact - numeric).norm() < 1e-3 * exact.norm(), "{s} {zeta} {f}: {exact} vs {numeric}");
        }
    }

    /// Without damping the monodromy keeps area (det = 1); with it, det = e^{−4πζr}.
    #[test]
    fn damping_sets_the_determinant() {
        let m = rotor_ab_monodromy(1.3, 0.0, 0.3);
        assert!((m.determinant() - 1.0).abs() < 1e-12);
        let (zeta, s) = (0.04, 1.3);
        let m = rotor_ab_monodromy(s, zeta, 0.3);
        assert!((m.determinant() - (-4.0 * std::f64::consts::PI * zeta / s).exp()).abs() < 1e-12);
    }

    /// The text's two whirls (section 7.3): with 30 % of each revolution out
    /// of contact, the rotor is unstable near ω = 1.7 ω_n (½X whirl) and near
    /// ω = ω_n/1.19 (1X whirl), stable between them and far above.
    #[test]
    fn the_tongues_sit_where_the_text_found_the_whirls() {
        let f = 0.3;
        let zeta = 0.02;
        assert!(rotor_ab_multiplier(1.67, zeta, f) > 1.0, "principal tongue at 2√0.7 = 1.67");
        assert!(rotor_ab_multiplier(1.0 / 1.19, zeta, f) > 1.0, "second tongue at √0.7 = 0.84 = 1/1.19");
        assert!(rotor_ab_multiplier(1.25, zeta, f) < 1.0, "between the tongues");
        assert!(rotor_ab_multiplier(3.0, zeta, f) < 1.0, "above the principal tongue");
        // Without loss of contact there is no parametric excitation at all.
        for s in [0.5, 0.84, 1.67, 2.0, 3.0] {
            assert!(rotor_ab_multiplier(s, zeta, 0.0) < 1.0, "{s}");
        }
        // Damping closes the tongues' tips: at f = 0.05 the principal tongue is thin.
        assert!(rotor_ab_multiplier(2.0 * 0.95f64.sqrt(), 0.3, 0.05) < 1.0);
    }
}
