//! Hertzian point (elliptical) contact of a ball on a raceway: contact
//! ellipse, load–deflection and the stresses of eqs. (37)–(39).
//!
//! With effective radii R_x ≤ R_y, the ellipse eccentricity e solves
//! (Johnson, *Contact Mechanics*, eq. 4.39) `R_x/R_y = (K − E)/(k² E − K)`,
//! with `k = a/b = 1/√(1−e²)` and K, E the complete elliptic integrals of modulus e. Then (Hamrock & Dowson)
//! `a = (6k²E W R/(πE'))^(1/3)`, `b = (6E W R/(πkE'))^(1/3)`,
//! `δ = K [(9/(2ER)) (W/(πkE'))²]^(1/3)`, with `1/R = 1/R_x + 1/R_y` and
//! `E' = 2/((1−ν₁²)/E₁ + (1−ν₂²)/E₂)`. The major axis a lies across the rolling direction.

use serde::Serialize;

use crate::model::material::Material;

/// Complete elliptic integrals K(e), E(e) of modulus e, by the arithmetic–geometric mean.
pub fn elliptic_integrals(e: f64) -> (f64, f64) {
    let (mut a, mut b) = (1.0_f64, (1.0 - e * e).sqrt());
    let mut c = e;
    let mut sum = 0.5 * c * c;
    let mut power = 0.5;
    for _ in 0..40 {
        if c.abs() < 1e-16 {
            break;
        }
        let (an, bn) = (0.5 * (a + b), (a * b).sqrt());
        c = 0.5 * (a - b);
        power *= 2.0;
        sum += power * c * c;
        a = an;
        b = bn;
    }
    let k = std::f64::consts::PI / (2.0 * a);
    (k, k * (1.0 - sum))
}

/// τ0/σ_max of the orthogonal sub-surface shear (Lundberg–Palmgren), eqs. (37), (39):
/// `b/a = √((t² − 1)(2t − 1))`, `τ0/σ_max = √(2t − 1) / (2t(t + 1))`.
pub fn orthogonal_shear_ratio(b_over_a: f64) -> f64 {
    let f = |t: f64| ((t * t - 1.0) * (2.0 * t - 1.0)).sqrt() - b_over_a;
    let (mut lo, mut hi) = (1.0, 2.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 { lo = mid } else { hi = mid }
    }
    let t = 0.5 * (lo + hi);
    (2.0 * t - 1.0).sqrt() / (2.0 * t * (t + 1.0))
}

/// The geometry and materials of one ball–race contact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PointContact {
    /// Effective radius in the rolling direction R_x, m.
    pub rx: f64,
    /// Effective radius across it R_y (≥ R_x), m.
    pub ry: f64,
    /// Effective modulus E', Pa.
    pub modulus: f64,
    /// Ellipticity k = a/b.
    pub ellipticity: f64,
    /// K(e) and E(e).
    pub k_integral: f64,
    pub e_integral: f64,
    /// Load–deflection constant K_h of `W = K_h δ^(3/2)` (eqs. 13–14's k_i, k_e), N/m^1.5.
    pub stiffness: f64,
}

/// The contact under one load.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HertzPoint {
    /// Semi-major axis a (across rolling), m.
    pub a: f64,
    /// Semi-minor axis b (along rolling), m.
    pub b: f64,
    /// Approach of the two bodies δ, m.
    pub deflection: f64,
    /// Peak pressure σ_max = 3W/(2πab), eq. (38), Pa.
    pub max_pressure: f64,
    /// Orthogonal sub-surface shear amplitude τ0, eq. (37), Pa.
    pub orthogonal_shear: f64,
}

impl PointContact {
    /// Contact of two bodies with principal radii of curvature (positive convex,
    /// negative concave): body 1 `r1x, r1y`, body 2 `r2x, r2y`.
    pub fn new(r1x: f64, r1y: f64, r2x: f64, r2y: f64, m1: &Material, m2: &Material) -> Self {
        let cx = 1.0 / r1x + 1.0 / r2x;
        let cy = 1.0 / r1y + 1.0 / r2y;
        let (rx, ry) = if cx >= cy { (1.0 / cx, 1.0 / cy) } else { (1.0 / cy, 1.0 / cx) };
        let modulus = 2.0
            / ((1.0 - m1.poisson_ratio.powi(2)) / m1.youngs_modulus + (1.0 - m2.poisson_ratio.powi(2)) / m2.youngs_modulus);
        // Solve R_x/R_y = (K − E)/(k²E − K) for e by bisection (the right side falls from 1 to 0).
        let target = rx / ry;
        let ratio = |e: f64| {
            let (k, ee) = elliptic_integrals(e);
            let k2 = 1.0 / (1.0 - e * e);
            (k - ee) / (k2 * ee - k)
        };
        let (mut lo, mut hi) = (1e-9, 1.0 - 1e-15);
        if target < 1.0 - 1e-12 {
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if ratio(mid) > target { lo = mid } else { hi = mid }
            }
        } else {
            hi = 1e-9;
        }
        let e = 0.5 * (lo + hi);
        let (k_integral, e_integral) = elliptic_integrals(e);
        let ellipticity = 1.0 / (1.0 - e * e).sqrt();
        let r = 1.0 / (1.0 / rx + 1.0 / ry);
        // δ = K [(9/(2ER)) (W/(πkE'))²]^(1/3)  ⇒  W = K_h δ^(3/2).
        let c = k_integral * (9.0 / (2.0 * e_integral * r) / (std::f64::consts::PI * ellipticity * modulus).powi(2)).cbrt();
        let stiffness = c.powf(-1.5);
        Self { rx, ry, modulus, ellipticity, k_integral, e_integral, stiffness }
    }

    /// Effective radius R = 1/(1/R_x + 1/R_y), m.
    pub fn radius(&self) -> f64 {
        1.0 / (1.0 / self.rx + 1.0 / self.ry)
    }

    /// Load W (N) at deflection δ (m): `K_h δ^(3/2)`.
    pub fn load(&self, deflection: f64) -> f64 {
        if deflection <= 0.0 { 0.0 } else { self.stiffness * deflection.powf(1.5) }
    }

    /// Ellipse, deflection and stresses under load W (N).
    pub fn under_load(&self, w: f64) -> HertzPoint {
        if w <= 0.0 {
            return HertzPoint { a: 0.0, b: 0.0, deflection: 0.0, max_pressure: 0.0, orthogonal_shear: 0.0 };
        }
        let (k, ee, pi) = (self.ellipticity, self.e_integral, std::f64::consts::PI);
        let r = self.radius();
        let a = (6.0 * k * k * ee * w * r / (pi * self.modulus)).cbrt();
        let b = (6.0 * ee * w * r / (pi * k * self.modulus)).cbrt();
        let deflection = (w / self.stiffness).powf(2.0 / 3.0);
        let max_pressure = 3.0 * w / (2.0 * pi * a * b);
        HertzPoint { a, b, deflection, max_pressure, orthogonal_shear: orthogonal_shear_ratio(b / a) * max_pressure }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elliptic_integrals_known_values() {
        let (k, e) = elliptic_integrals(0.0);
        assert!((k - std::f64::consts::FRAC_PI_2).abs() < 1e-14 && (e - std::f64::consts::FRAC_PI_2).abs() < 1e-14);
        // Modulus sin 60°: K = 2.156515647, E = 1.211056028 (Abramowitz & Stegun table 17.5).
        let (k, e) = elliptic_integrals(60f64.to_radians().sin());
        assert!((k - 2.156_515_647).abs() < 1e-8, "{k}");
        assert!((e - 1.211_056_028).abs() < 1e-8, "{e}");
    }

    #[test]
    fn sphere_on_flat_is_the_classical_hertz_solution() {
        let steel = Material::steel();
        let r = 0.01;
        let c = PointContact::new(r, r, f64::INFINITY, f64::INFINITY, &steel, &steel);
        let w = 1000.0;
        let h = c.under_load(w);
        let e_star = c.modulus / 2.0;
        let a = (3.0 * w * r / (4.0 * e_star)).cbrt();
        assert!((h.a / a - 1.0).abs() < 1e-6 && (h.b / a - 1.0).abs() < 1e-6);
        assert!((h.deflection / (a * a / r) - 1.0).abs() < 1e-6);
        assert!((h.max_pressure / (3.0 * w / (2.0 * std::f64::consts::PI * a * a)) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn ball_in_groove_matches_hamrock_brewe_approximations() {
        // 19.05 mm ball on a 90.95 mm inner raceway, groove conformity 0.52.
        let steel = Material::steel();
        let d = 0.01905;
        let c = PointContact::new(d / 2.0, d / 2.0, 0.09095 / 2.0, -0.52 * d, &steel, &steel);
        assert!(c.ry > c.rx);
        let alpha = c.ry / c.rx;
        let k_hb = 1.0339 * alpha.powf(0.636);
        let e_hb = 1.0003 + 0.5968 / alpha;
        let f_hb = std::f64::consts::FRAC_PI_2 + (std::f64::consts::FRAC_PI_2 - 1.0) * alpha.ln();
        assert!((c.ellipticity / k_hb - 1.0).abs() < 0.02, "{} vs {k_hb}", c.ellipticity);
        assert!((c.e_integral / e_hb - 1.0).abs() < 0.01);
        assert!((c.k_integral / f_hb - 1.0).abs() < 0.02);
        // Load–deflection law is self-consistent and p_max is of order GPa at kN loads.
        let h = c.under_load(5000.0);
        assert!((c.load(h.deflection) / 5000.0 - 1.0).abs() < 1e-10);
        assert!(h.max_pressure > 1e9 && h.max_pressure < 5e9, "{}", h.max_pressure);
        assert!(h.a > h.b);
    }

    #[test]
    fn orthogonal_shear_limits() {
        // Line contact (b/a → 0): τ0 = 0.25 σ_max.
        assert!((orthogonal_shear_ratio(1e-9) - 0.25).abs() < 1e-4);
        let circle = orthogonal_shear_ratio(1.0);
        assert!(circle > 0.2 && circle < 0.25, "{circle}");
    }
}
