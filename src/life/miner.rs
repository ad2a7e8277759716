//! Miner's rule, eqs. (42)–(43).

use serde::Serialize;

use super::rainflow::Cycle;
use super::sn_curve::ShearSnCurve;

/// Cumulative damage of a set of cycles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Damage {
    /// D = Σ n_i / N_i, eq. (42).
    pub damage: f64,
    /// Repetitions of the history to failure, 1/D, eq. (43) (∞ for no damage).
    pub life: f64,
}

/// Damage n/N of one counted cycle (eq. 42's term): amplitude = range/2.
pub fn cycle_damage(c: &Cycle, curve: &ShearSnCurve) -> f64 {
    c.count / curve.cycles_to_failure(0.5 * c.range)
}

/// Damage of shear-stress cycles: amplitude = range/2 (mean stress not corrected).
pub fn miner_damage(cycles: &[Cycle], curve: &ShearSnCurve) -> Damage {
    let damage: f64 = cycles.iter().map(|c| cycle_damage(c, curve)).sum();
    Damage { damage, life: if damage > 0.0 { 1.0 / damage } else { f64::INFINITY } }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn miner_sum_by_hand() {
        // Curve with b = −0.1 and τ_f' = 1 GPa: N(τ_a) = ½ (τ_a / 1e9)^(−10).
        let curve = ShearSnCurve { coefficient_pa: 1e9, exponent: -0.1, endurance_limit_pa: 0.0 };
        let cycles = [
            Cycle { range: 1.0e9, mean: 0.5e9, count: 1.0 },  // τ_a = 0.5 GPa: N = ½·2^10 = 512
            Cycle { range: 0.5e9, mean: 0.25e9, count: 0.5 }, // τ_a = 0.25 GPa: N = ½·4^10 = 524288
        ];
        let d = miner_damage(&cycles, &curve);
        let hand = 1.0 / 512.0 + 0.5 / 524_288.0;
        assert!((d.damage - hand).abs() < 1e-15, "{} vs {hand}", d.damage);
        assert!((d.life - 1.0 / hand).abs() < 1e-9);
    }
}
