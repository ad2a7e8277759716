//! Regularised Stribeck friction between shaft and race, eqs. (24)–(26).

/// `μ(v) = (2/π) arctan(ε_f v) [ (μ_s − μ_d) / (1 + δ_f |v|) + μ_d ]`, eq. (25).
///
/// The arctan replaces sign(v) (eq. 24) so the law is smooth; the friction
/// force on the body whose surface slides at +v is `−μ(v) F_N`, eq. (26).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StribeckFriction {
    /// Static friction coefficient μ_s.
    pub mu_static: f64,
    /// Dynamic (sliding) friction coefficient μ_d.
    pub mu_dynamic: f64,
    /// Steepness ε_f of the arctan regularisation, s/m.
    pub epsilon_f: f64,
    /// Rate δ_f at which μ falls from μ_s to μ_d with slip speed, s/m.
    pub delta_f: f64,
}

impl StribeckFriction {
    /// Signed friction coefficient at slip velocity `v` (m/s).
    pub fn coefficient(&self, v: f64) -> f64 {
        std::f64::consts::FRAC_2_PI
            * (self.epsilon_f * v).atan()
            * ((self.mu_static - self.mu_dynamic) / (1.0 + self.delta_f * v.abs()) + self.mu_dynamic)
    }

    /// [`StribeckFriction::coefficient`] and [`StribeckFriction::slope`] at `v`
    /// with one arctan.
    pub fn coefficient_and_slope(&self, v: f64) -> (f64, f64) {
        let spread = self.mu_static - self.mu_dynamic;
        let denom = 1.0 + self.delta_f * v.abs();
        let g = spread / denom + self.mu_dynamic;
        let dg = -spread * self.delta_f * v.signum() / (denom * denom);
        let ev = self.epsilon_f * v;
        let atan = ev.atan();
        let two_over_pi = std::f64::consts::FRAC_2_PI;
        (two_over_pi * atan * g, two_over_pi * (self.epsilon_f / (1.0 + ev * ev) * g + atan * dg))
    }

    /// Slope dμ/dv of eq. (25), s/m: `(2/π)[ε_f/(1 + ε_f² v²) g(v) + arctan(ε_f v) g'(v)]`
    /// with `g = (μ_s − μ_d)/(1 + δ_f|v|) + μ_d`. At v = 0 it is `(2/π) ε_f μ_s`: the
    /// stiffness of the stick phase.
    pub fn slope(&self, v: f64) -> f64 {
        self.coefficient_and_slope(v).1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn odd_and_tends_to_dynamic_coefficient() {
        let f = StribeckFriction { mu_static: 0.2, mu_dynamic: 0.15, epsilon_f: 1e4, delta_f: 1.0 };
        assert_eq!(f.coefficient(0.0), 0.0);
        assert!((f.coefficient(0.3) + f.coefficient(-0.3)).abs() < 1e-15);
        assert!((f.coefficient(1e4) - 0.15).abs() < 1e-4);
        // Near zero slip the coefficient peaks close to μ_s (Fig. 8).
        let peak = (1..2000).map(|i| f.coefficient(i as f64 * 1e-5)).fold(0.0, f64::max);
        assert!(peak > 0.19 && peak < 0.2, "{peak}");
    }

    #[test]
    fn slope_is_the_derivative_of_the_coefficient() {
        let f = StribeckFriction { mu_static: 0.45, mu_dynamic: 0.35, epsilon_f: 1e4, delta_f: 1.0 };
        assert!((f.slope(0.0) - std::f64::consts::FRAC_2_PI * 1e4 * 0.45).abs() < 1e-9);
        for v in [-2.0f64, -1e-3, -3e-5, 2e-5, 4e-4, 0.7, 30.0] {
            let dv = 1e-9 * (1.0 + v.abs());
            let numeric = (f.coefficient(v + dv) - f.coefficient(v - dv)) / (2.0 * dv);
            let rel = (f.slope(v) - numeric).abs() / numeric.abs().max(1e-3);
            assert!(rel < 1e-5, "v = {v}: {} vs {numeric}", f.slope(v));
        }
    }
}
