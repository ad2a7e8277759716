//! Standard optimisation test problems on the unit box, with their known
//! optima: the benchmark (`catcher bench optimizer`) and the optimiser tests.

use argmin::core::{CostFunction, Error};
use serde::Serialize;

use super::evaluation::Evaluation;

/// A test problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TestFunction {
    /// Branin–Hoo on [−5, 10] × [0, 15]; three global minima of 0.397887.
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
            Self::Branin => 0.397887,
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

fn branin(x1: f64, x2: f64) -> f64 {
    use std::f64::consts::PI;
    let (a, b, c, r, s, t) = (1.0, 5.1 / (4.0 * PI * PI), 5.0 / PI, 6.0, 10.0, 1.0 / (8.0 * PI));
    a * (x2 - b * x1 * x1 + c * x1 - r).powi(2) + s * (1.0 - t) * x1.cos() + s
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
    /// cheap f_L = 0.5 f + 10(x − 0.5) − 5; minimum −6.020740 at x = 0.757249.
    ForresterMf,
    /// Branin–Hoo as the truth, with the low fidelity of Perdikaris et al.
    /// (2017, Proc. R. Soc. A 473: 20160751), their "medium" level:
    /// f_L(x) = 10 √f(x − 2) + 2(x₁ − 0.5) − 3(3x₂ − 1) − 1 (a non-linear
    /// transform of the truth, the harder case for autoregressive co-kriging).
    BraninMf,
}

impl MultiFidelityFunction {
    pub const NAMES: [&'static str; 2] = ["forrester-mf", "branin-mf"];

    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "forrester-mf" => Some(Self::ForresterMf),
            "branin-mf" => Some(Self::BraninMf),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    pub fn dim(self) -> usize {
        match self {
            Self::ForresterMf => 1,
            Self::BraninMf => 2,
        }
    }

    /// The truth's minimum.
    pub fn optimum(self) -> f64 {
        match self {
            Self::ForresterMf => -6.020740,
            Self::BraninMf => 0.397887,
        }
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
        let b = MultiFidelityFunction::BraninMf;
        let u = [(std::f64::consts::PI + 5.0) / 15.0, 2.275 / 15.0];
        assert!((b.value(&u, 1) - b.optimum()).abs() < 1e-5);
        // At (x₁, x₂) = (2, 2): f(0, 0) = 55.6021…, f_L = 10√55.6021 + 3 − 15 − 1.
        let u = [7.0 / 15.0, 2.0 / 15.0];
        assert!((b.value(&u, 0) - (10.0 * branin(0.0, 0.0).sqrt() + 3.0 - 15.0 - 1.0)).abs() < 1e-12);
        assert!((branin(0.0, 0.0) - 55.602113).abs() < 1e-5);
    }
}
