//! Uniform random search over the unit box, as an argmin [`Solver`]: the
//! baseline every other method must beat with the same budget.

use argmin::core::{CostFunction, Error, KV, Problem, Solver, TerminationReason, TerminationStatus};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::bayes::BoxState;
use super::evaluation::Evaluation;

#[derive(Debug, Clone)]
pub struct RandomSearch {
    dim: usize,
    budget: usize,
    batch: usize,
    seed: u64,
    evaluated: usize,
    best: Option<(f64, Vec<f64>)>,
}

impl RandomSearch {
    pub fn new(dim: usize, budget: usize, batch: usize, seed: u64) -> Self {
        Self { dim, budget, batch: batch.max(1), seed, evaluated: 0, best: None }
    }
}

impl<O> Solver<O, BoxState> for RandomSearch
where
    O: CostFunction<Param = Vec<f64>, Output = Evaluation>,
{
    const NAME: &'static str = "Random search";

    fn next_iter(&mut self, problem: &mut Problem<O>, state: BoxState) -> Result<(BoxState, Option<KV>), Error> {
        let k = self.batch.min(self.budget.saturating_sub(self.evaluated));
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(self.evaluated as u64);
        let points: Vec<Vec<f64>> = (0..k).map(|_| (0..self.dim).map(|_| rng.r#gen::<f64>()).collect()).collect();
        let evaluations = problem.bulk_cost(&points)?;
        self.evaluated += k;
        for (x, e) in points.into_iter().zip(evaluations) {
            if e.feasible() && self.best.as_ref().is_none_or(|(b, _)| e.objectives[0] < *b) {
                self.best = Some((e.objectives[0], x));
            }
        }
        let kv = argmin::kv!("evaluations" => self.evaluated as u64;);
        Ok(match &self.best {
            Some((f, x)) => (state.param(x.clone()).cost(*f), Some(kv)),
            None => (state, Some(kv)),
        })
    }

    fn terminate(&mut self, _state: &BoxState) -> TerminationStatus {
        if self.evaluated >= self.budget {
            TerminationStatus::Terminated(TerminationReason::SolverConverged)
        } else {
            TerminationStatus::NotTerminated
        }
    }
}
