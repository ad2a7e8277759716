//! Uniform random search over the unit box, as an argmin [`Solver`]: the
//! baseline every other method must beat with the same budget.

use argmin::core::{CostFunction, Error, KV, Problem, Solver, TerminationReason, TerminationStatus};
use super::bayes::BoxState;
use super::evaluation::{Evaluation, Record, best_feasible};
use super::unit_box::{stream, uniform};

#[derive(Debug, Clone)]
pub struct RandomSearch {
    dim: usize,
    budget: usize,
    batch: usize,
    seed: u64,
    records: Vec<Record>,
}

impl RandomSearch {
    pub fn new(dim: usize, budget: usize, batch: usize, seed: u64) -> Self {
        Self { dim, budget, batch: batch.max(1), seed, records: Vec::new() }
    }
}

impl<O> Solver<O, BoxState> for RandomSearch
where
    O: CostFunction<Param = Vec<f64>, Output = Evaluation>,
{
    const NAME: &'static str = "Random search";

    fn next_iter(&mut self, problem: &mut Problem<O>, state: BoxState) -> Result<(BoxState, Option<KV>), Error> {
        let n = self.records.len();
        let k = self.batch.min(self.budget.saturating_sub(n));
        let points = uniform(k, self.dim, &mut stream(self.seed, n as u64));
        let evaluations = problem.bulk_cost(&points)?;
        self.records.extend(points.into_iter().zip(evaluations).map(|(x, evaluation)| Record { x, evaluation, screening: false }));
        let kv = argmin::kv!("evaluations" => self.records.len() as u64;);
        Ok(match best_feasible(&self.records) {
            Some(r) => (state.param(r.x.clone()).cost(r.evaluation.objectives[0]), Some(kv)),
            None => (state, Some(kv)),
        })
    }

    fn terminate(&mut self, _state: &BoxState) -> TerminationStatus {
        if self.records.len() >= self.budget {
            TerminationStatus::Terminated(TerminationReason::SolverConverged)
        } else {
            TerminationStatus::NotTerminated
        }
    }
}
