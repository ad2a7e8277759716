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
        std::f64::consts::FRAC_2_PI * (self.epsilon_f * v).atan() * self.stribeck_factor(v)
    }

    /// The Stribeck factor `g(v) = (μ_s − μ_d)/(1 + δ_f|v|) + μ_d` of eq. (25),
    /// which the arctan multiplies.
    pub fn stribeck_factor(&self, v: f64) -> f64 {
        (self.mu_static - self.mu_dynamic) / (1.0 + self.delta_f * v.abs()) + self.mu_dynamic
    }

    /// The slip at which the law gives `mu` on its rising branch near zero
    /// slip, by the arctan's exact inverse with g at the slip before:
    /// `v = tan(π μ / (2 g(v))) / ε_f`. g changes slowly with v (δ_f |Δv| ≪ 1
    /// on the stick branch), so each pass shrinks the error by a factor
    /// |μ_s − μ_d| δ_f |dv/dg|: 1e-4 to 6e-3 at ε_f = 1e4 (the more, the
    /// nearer |μ| comes to g); a Newton step polishes it.
    /// Needs |μ| < min(μ_s, μ_d).
    pub fn stick_slip_estimate(&self, mu: f64, passes: usize) -> f64 {
        let mut v = 0.0;
        for _ in 0..passes {
            v = (std::f64::consts::FRAC_PI_2 * mu / self.stribeck_factor(v)).tan() / self.epsilon_f;
        }
        v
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

    /// The arctan's inverse with the Stribeck factor updated: each pass comes
    /// at least 100× closer, on both sides of zero and with μ_s
    /// below μ_d; without g's update (μ_s in place of g) it would stay off by
    /// g's change over the slip.
    #[test]
    fn the_stick_slip_estimate_inverts_the_law_near_zero_slip() {
        for (mu_s, mu_d) in [(0.45, 0.35), (0.15, 0.3)] {
            let f = StribeckFriction { mu_static: mu_s, mu_dynamic: mu_d, epsilon_f: 1e4, delta_f: 1.0 };
            for share in [-0.9, -0.3, 0.05, 0.6, 0.9] {
                let mu = share * mu_s.min(mu_d);
                let off = |passes: usize| (f.coefficient(f.stick_slip_estimate(mu, passes)) - mu).abs() / mu.abs();
                let (one, two, three) = (off(1), off(2), off(3));
                assert!(one < 1e-2 && two < (1e-2 * one).max(1e-15) && three < (1e-2 * two).max(1e-15), "{share}: off by {one:e}, {two:e}, {three:e}");
            }
        }
    }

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
