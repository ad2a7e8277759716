//! Standard optimisation test problems on the unit box, with their known
//! optima: the benchmark (`catcher bench optimizer`) and the optimiser tests.

use argmin::core::{CostFunction, Error};
use serde::Serialize;

use super::evaluation::Evaluation;

/// A test problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TestFunction {
    /// Branin–Hoo on [−5, 10] × [0, 15]; three global minima of 10/(8π) = 0.397887.
    Branin,
    /// Hartmann 6-D on [0, 1]^6; minimum −3.32237.
    Hartmann6,
    /// ZDT1 with `ZDT1_DIM` variables, two objectives; optimal front f2 = 1 − √f1.
    Zdt1,
    /// Gramacy et al. (2016): minimise x1 + x2 on [0, 1]² subject to two
    /// non-linear constraints; optimum 0.5998 at (0.1954, 0.4044).
    #[serde(rename = "gramacy")]
    GramacyConstrained,
}

/// Variables of the ZDT1 instance (the usual 30 are beyond a 100-run GP search; 6 is common).
pub const ZDT1_DIM: usize = 6;
/// Reference point of ZDT1 hypervolumes.
pub const ZDT1_REFERENCE: [f64; 2] = [11.0, 11.0];

impl TestFunction {
    pub const NAMES: [&'static str; 4] = ["branin", "hartmann6", "zdt1", "gramacy"];

    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "branin" => Some(Self::Branin),
            "hartmann6" => Some(Self::Hartmann6),
            "zdt1" => Some(Self::Zdt1),
            "gramacy" => Some(Self::GramacyConstrained),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    pub fn dim(self) -> usize {
        match self {
            Self::Branin | Self::GramacyConstrained => 2,
            Self::Hartmann6 => 6,
            Self::Zdt1 => ZDT1_DIM,
        }
    }

    pub fn objectives(self) -> usize {
        if self == Self::Zdt1 { 2 } else { 1 }
    }

    /// The known optimum: the minimum, or for ZDT1 the hypervolume of the
    /// true front against `ZDT1_REFERENCE` (121 − 1/3).
    pub fn optimum(self) -> f64 {
        match self {
            Self::Branin => BRANIN_MINIMUM,
            Self::Hartmann6 => -3.32237,
            Self::Zdt1 => ZDT1_REFERENCE[0] * ZDT1_REFERENCE[1] - 1.0 / 3.0,
            Self::GramacyConstrained => 0.5998,
        }
    }

    pub fn evaluate(self, u: &[f64]) -> Evaluation {
        match self {
            Self::Branin => Evaluation::new(vec![branin(-5.0 + 15.0 * u[0], 15.0 * u[1])], vec![]),
            Self::Hartmann6 => Evaluation::new(vec![hartmann6(u)], vec![]),
            Self::Zdt1 => {
                let g = 1.0 + 9.0 * u[1..].iter().sum::<f64>() / (u.len() - 1) as f64;
                Evaluation::new(vec![u[0], g * (1.0 - (u[0] / g).sqrt())], vec![])
            }
            Self::GramacyConstrained => {
                let (x1, x2) = (u[0], u[1]);
                let c1 = 1.5 - x1 - 2.0 * x2 - 0.5 * (2.0 * std::f64::consts::PI * (x1 * x1 - 2.0 * x2)).sin();
                let c2 = x1 * x1 + x2 * x2 - 1.5;
                Evaluation::new(vec![x1 + x2], vec![c1, c2])
            }
        }
    }
}

/// Branin's constants b, c and t.
const BRANIN_B: f64 = 5.1 / (4.0 * std::f64::consts::PI * std::f64::consts::PI);
const BRANIN_C: f64 = 5.0 / std::f64::consts::PI;
const BRANIN_T: f64 = 1.0 / (8.0 * std::f64::consts::PI);
/// Branin's minimum, 10 t exactly (at x₁ = π, where the square vanishes and cos x₁ = −1).
const BRANIN_MINIMUM: f64 = 10.0 * BRANIN_T;
/// Forrester's minimum (golden section to 1e-15 on [0.7, 0.8]).
const FORRESTER_MINIMUM: f64 = -6.0207400557670825;

fn branin(x1: f64, x2: f64) -> f64 {
    branin_with(x1, x2, BRANIN_B, BRANIN_C, BRANIN_T)
}

/// Branin–Hoo with a = 1, r = 6, s = 10 and the other constants given.
fn branin_with(x1: f64, x2: f64, b: f64, c: f64, t: f64) -> f64 {
    (x2 - b * x1 * x1 + c * x1 - 6.0).powi(2) + 10.0 * (1.0 - t) * x1.cos() + 10.0
}

fn hartmann6(x: &[f64]) -> f64 {
    const ALPHA: [f64; 4] = [1.0, 1.2, 3.0, 3.2];
    const A: [[f64; 6]; 4] = [
        [10.0, 3.0, 17.0, 3.5, 1.7, 8.0],
        [0.05, 10.0, 17.0, 0.1, 8.0, 14.0],
        [3.0, 3.5, 1.7, 10.0, 17.0, 8.0],
        [17.0, 8.0, 0.05, 10.0, 0.1, 14.0],
    ];
    const P: [[f64; 6]; 4] = [
        [0.1312, 0.1696, 0.5569, 0.0124, 0.8283, 0.5886],
        [0.2329, 0.4135, 0.8307, 0.3736, 0.1004, 0.9991],
        [0.2348, 0.1451, 0.3522, 0.2883, 0.3047, 0.6650],
        [0.4047, 0.8828, 0.8732, 0.5743, 0.1091, 0.0381],
    ];
    -(0..4).map(|i| ALPHA[i] * (-(0..6).map(|j| A[i][j] * (x[j] - P[i][j]).powi(2)).sum::<f64>()).exp()).sum::<f64>()
}

impl CostFunction for TestFunction {
    type Param = Vec<f64>;
    type Output = Evaluation;
    fn cost(&self, u: &Vec<f64>) -> Result<Evaluation, Error> {
        Ok(self.evaluate(u))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_minimisers_give_the_known_optima() {
        // Branin minimisers (π, 2.275) and (9.42478, 2.475) in the unit box.
        for (x1, x2) in [(std::f64::consts::PI, 2.275), (9.42478, 2.475), (-std::f64::consts::PI, 12.275)] {
            let f = TestFunction::Branin.evaluate(&[(x1 + 5.0) / 15.0, x2 / 15.0]).objectives[0];
            assert!((f - 0.397887).abs() < 1e-5, "{f}");
        }
        let h = TestFunction::Hartmann6.evaluate(&[0.20169, 0.150011, 0.476874, 0.275332, 0.311652, 0.6573]).objectives[0];
        assert!((h + 3.32237).abs() < 1e-4, "{h}");
        let g = TestFunction::GramacyConstrained.evaluate(&[0.1954, 0.4044]);
        assert!((g.objectives[0] - 0.5998).abs() < 1e-4 && g.constraints[0].abs() < 1e-2 && g.constraints[1] < 0.0, "{g:?}");
        let z = TestFunction::Zdt1.evaluate(&[0.25, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert_eq!(z.objectives, vec![0.25, 0.5]);
    }
}

/// Two-fidelity test problems: the truth and a cheap, biased version of it,
/// published as a pair, with a cost ratio of 1 : 10 in the benchmark.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum MultiFidelityFunction {
    /// Forrester, Sóbester & Keane (2007; *Engineering design via surrogate
    /// modelling*, 2008, §8.5): f(x) = (6x − 2)² sin(12x − 4) on [0, 1],
    /// cheap f_L = 0.5 f + 10(x − 0.5) − 5; minimum −6.0207400557670825 at
    /// x = 0.7572487577 (golden section to 1e-15). The cheap level's own
    /// minimum is in the other basin, near x = 0.14.
    ForresterMf,
    /// Branin–Hoo as the truth, with the low fidelity of the multi-fidelity
    /// BO literature (Kandasamy et al. 2016, NeurIPS, MF-GP-UCB; 2017, ICML,
    /// BOCA; their Dragonfly library): Branin's constants perturbed,
    /// b − 0.01, c − 0.1, t + 0.005, at the lowest fidelity z = 0. Its minima
    /// sit at the truth's x₁, x₂ shifted by 0.05–0.41, where the truth is
    /// 0.003–0.17 above its minimum.
    BraninMf,
    /// Branin–Hoo with the low fidelity of Perdikaris et al. (2017, Proc. R.
    /// Soc. A 473: 20160751), their "medium" level, made for non-linear
    /// multi-fidelity regression: f_L(x) = 10 √f(x − 2) + 2(x₁ − 0.5)
    /// − 3(3x₂ − 1) − 1, the truth shifted by (2, 2) under a square root, so
    /// the cheap level says little about where the truth's minima are.
    BraninMfPerdikaris,
}

impl MultiFidelityFunction {
    pub const NAMES: [&'static str; 3] = ["forrester-mf", "branin-mf", "branin-mf-perdikaris"];

    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "forrester-mf" => Some(Self::ForresterMf),
            "branin-mf" => Some(Self::BraninMf),
            "branin-mf-perdikaris" => Some(Self::BraninMfPerdikaris),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    pub fn dim(self) -> usize {
        match self {
            Self::ForresterMf => 1,
            Self::BraninMf | Self::BraninMfPerdikaris => 2,
        }
    }

    /// The truth's minimum.
    pub fn optimum(self) -> f64 {
        match self {
            Self::ForresterMf => FORRESTER_MINIMUM,
            Self::BraninMf | Self::BraninMfPerdikaris => BRANIN_MINIMUM,
        }
    }

    /// The truth's maximum less its minimum over the box (a 201-point grid per axis).
    pub fn truth_range(self) -> f64 {
        let n = 201;
        let max = match self.dim() {
            1 => (0..n).map(|i| self.value(&[i as f64 / (n - 1) as f64], 1)).fold(f64::NEG_INFINITY, f64::max),
            _ => (0..n * n).map(|k| self.value(&[(k / n) as f64 / (n - 1) as f64, (k % n) as f64 / (n - 1) as f64], 1)).fold(f64::NEG_INFINITY, f64::max),
        };
        max - self.optimum()
    }

    /// The value at unit-box point `u`, level 0 (cheap) or 1 (truth).
    pub fn value(self, u: &[f64], level: usize) -> f64 {
        match self {
            Self::ForresterMf => {
                let x = u[0];
                let f = (6.0 * x - 2.0).powi(2) * (12.0 * x - 4.0).sin();
                if level >= 1 { f } else { 0.5 * f + 10.0 * (x - 0.5) - 5.0 }
            }
            Self::BraninMf => {
                let (x1, x2) = (-5.0 + 15.0 * u[0], 15.0 * u[1]);
                if level >= 1 { branin(x1, x2) } else { branin_with(x1, x2, BRANIN_B - 0.01, BRANIN_C - 0.1, BRANIN_T + 0.005) }
            }
            Self::BraninMfPerdikaris => {
                let (x1, x2) = (-5.0 + 15.0 * u[0], 15.0 * u[1]);
                if level >= 1 { branin(x1, x2) } else { 10.0 * branin(x1 - 2.0, x2 - 2.0).sqrt() + 2.0 * (x1 - 0.5) - 3.0 * (3.0 * x2 - 1.0) - 1.0 }
            }
        }
    }
}

/// A two-fidelity function as the optimiser's problem over its space.
pub struct AtFidelity {
    pub function: MultiFidelityFunction,
    pub space: super::space::Space,
}

impl CostFunction for AtFidelity {
    type Param = Vec<f64>;
    type Output = Evaluation;
    fn cost(&self, x: &Vec<f64>) -> Result<Evaluation, Error> {
        let p = self.space.decode(x);
        let level = usize::from(p.level == self.space.top());
        Ok(Evaluation::new(vec![self.function.value(&p.u, level)], vec![]))
    }
}

#[cfg(test)]
mod multi_fidelity_tests {
    use super::*;

    #[test]
    fn published_optima_and_low_fidelity_forms() {
        let f = MultiFidelityFunction::ForresterMf;
        assert!((f.value(&[0.757249], 1) - f.optimum()).abs() < 1e-5);
        // f_L = 0.5 f + 10 (x − 0.5) − 5: at x = 0.5, f_L = 0.5 f − 5.
        assert!((f.value(&[0.5], 0) - (0.5 * f.value(&[0.5], 1) - 5.0)).abs() < 1e-12);
        // The golden-section minimum is a minimum to round-off.
        for dx in [-1e-6, 1e-6] {
            assert!(f.value(&[0.7572487577134084 + dx], 1) > f.optimum());
        }
        let b = MultiFidelityFunction::BraninMfPerdikaris;
        let u = [(std::f64::consts::PI + 5.0) / 15.0, 2.275 / 15.0];
        assert!((b.value(&u, 1) - b.optimum()).abs() < 1e-12);
        assert!((b.optimum() - 0.397887).abs() < 1e-6);
        // At (x₁, x₂) = (2, 2): f(0, 0) = 55.6021…, f_L = 10√55.6021 + 3 − 15 − 1.
        let u = [7.0 / 15.0, 2.0 / 15.0];
        assert!((b.value(&u, 0) - (10.0 * branin(0.0, 0.0).sqrt() + 3.0 - 15.0 - 1.0)).abs() < 1e-12);
        assert!((branin(0.0, 0.0) - 55.602113).abs() < 1e-5);
        // Ranges over the box: Forrester 16 sin 8 − min at x = 1; Branin 308.129 at (−5, 0).
        assert!((f.truth_range() - (16.0 * 8f64.sin() - f.optimum())).abs() < 1e-9);
        assert!((b.truth_range() - (branin(-5.0, 0.0) - b.optimum())).abs() < 1e-9 && (branin(-5.0, 0.0) - 308.129).abs() < 1e-3);
        // Kandasamy's low fidelity: at x₁ = π its minimum is 10 (t + 0.005),
        // on the parabola of its own b and c (x₂ = 2.4905), where the truth is 0.0464 higher than its minimum.
        let k = MultiFidelityFunction::BraninMf;
        let pi = std::f64::consts::PI;
        let x2 = (BRANIN_B - 0.01) * pi * pi - (BRANIN_C - 0.1) * pi + 6.0;
        let u = [(pi + 5.0) / 15.0, x2 / 15.0];
        assert!((k.value(&u, 0) - 10.0 * (BRANIN_T + 0.005)).abs() < 1e-12);
        assert!((k.value(&u, 1) - k.optimum() - 0.046424).abs() < 1e-5, "{}", k.value(&u, 1) - k.optimum());
    }
}
