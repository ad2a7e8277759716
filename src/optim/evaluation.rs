//! What one evaluation of a design returns, and the ordered record of all
//! evaluations an optimiser made (its trace), from which every report is read.

use serde::{Deserialize, Serialize};

use super::hypervolume::hypervolume_2d;

/// Objectives (to minimise) and constraints (feasible when every one is ≤ 0)
/// of one design. A failed evaluation (a diverged or crashed simulation)
/// carries no values and counts as infeasible.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    pub objectives: Vec<f64>,
    pub constraints: Vec<f64>,
    pub failed: bool,
}

impl Evaluation {
    pub fn new(objectives: Vec<f64>, constraints: Vec<f64>) -> Self {
        let failed = objectives.iter().chain(&constraints).any(|v| !v.is_finite());
        Self { objectives, constraints, failed }
    }

    pub fn failure() -> Self {
        Self { objectives: Vec::new(), constraints: Vec::new(), failed: true }
    }

    pub fn feasible(&self) -> bool {
        !self.failed && self.constraints.iter().all(|g| *g <= 0.0)
    }
}

/// One evaluated point of the unit box.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Record {
    pub x: Vec<f64>,
    pub evaluation: Evaluation,
    /// Evaluated below the truth fidelity: it steers the search, but is never a result.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub screening: bool,
}

/// The feasible record with the lowest first objective.
pub fn best_feasible(records: &[Record]) -> Option<&Record> {
    records
        .iter()
        .filter(|r| !r.screening && r.evaluation.feasible())
        .min_by(|a, b| a.evaluation.objectives[0].total_cmp(&b.evaluation.objectives[0]))
}

/// Every evaluation in the order made.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Trace(pub Vec<Record>);

impl Trace {
    pub fn len(&self) -> usize {
        self.0.len()
    }

    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The feasible record with the lowest first objective.
    pub fn best(&self) -> Option<&Record> {
        best_feasible(&self.0)
    }

    /// Best feasible first objective after each evaluation (`None` until one is feasible).
    pub fn best_history(&self) -> Vec<Option<f64>> {
        let mut best: Option<f64> = None;
        self.0
            .iter()
            .map(|r| {
                if !r.screening && r.evaluation.feasible() {
                    let f = r.evaluation.objectives[0];
                    best = Some(best.map_or(f, |b| b.min(f)));
                }
                best
            })
            .collect()
    }

    /// Hypervolume of the feasible points of two objectives against `reference`.
    pub fn hypervolume(&self, reference: [f64; 2]) -> f64 {
        hypervolume_2d(&self.front_points(self.0.len()), reference)
    }

    /// Hypervolume after each evaluation.
    pub fn hypervolume_history(&self, reference: [f64; 2]) -> Vec<f64> {
        (1..=self.0.len()).map(|n| hypervolume_2d(&self.front_points(n), reference)).collect()
    }

    fn front_points(&self, n: usize) -> Vec<[f64; 2]> {
        self.0[..n]
            .iter()
            .filter(|r| !r.screening && r.evaluation.feasible() && r.evaluation.objectives.len() >= 2)
            .map(|r| [r.evaluation.objectives[0], r.evaluation.objectives[1]])
            .collect()
    }
}
