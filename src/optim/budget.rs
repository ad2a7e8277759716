//! The problem wrappers every method runs through: [`Budgeted`] keeps the
//! search in the unit box, counts evaluations against the budget and records
//! the trace; [`Penalised`] turns an evaluation into the single number that
//! Nelder–Mead and particle swarm minimise.

use std::borrow::Borrow;
use std::sync::{Arc, Mutex};

use argmin::core::{CostFunction, Error, SendAlias, SyncAlias};

use super::evaluation::{Evaluation, Record, Trace};
use super::space::Space;
use super::unit_box::clamp;

/// Returned (as the argmin error) when the budget is spent: the normal end
/// of methods that do not count evaluations themselves.
#[derive(Debug, thiserror::Error)]
#[error("evaluation budget spent")]
pub struct BudgetExhausted;

/// Penalty per unit of constraint violation, and the value of a failed run.
const PENALTY: f64 = 1e3;
const FAILED: f64 = 1e9;

/// A problem on `[0, 1]^d` with a budget and a shared trace.
pub struct Budgeted<P> {
    inner: P,
    /// In cost units: evaluations at a single fidelity, Σ level costs otherwise.
    budget: f64,
    space: Space,
    trace: Arc<Mutex<Trace>>,
}

impl<P> Budgeted<P> {
    pub fn new(inner: P, budget: f64, space: Space, trace: Arc<Mutex<Trace>>) -> Self {
        Self { inner, budget, space, trace }
    }
}

impl<P> CostFunction for Budgeted<P>
where
    P: CostFunction<Param = Vec<f64>, Output = Evaluation>,
{
    type Param = Vec<f64>;
    type Output = Evaluation;

    fn cost(&self, x: &Vec<f64>) -> Result<Evaluation, Error> {
        Ok(self.bulk_cost(&[x])?.remove(0))
    }

    fn bulk_cost<Q>(&self, params: &[Q]) -> Result<Vec<Evaluation>, Error>
    where
        Q: Borrow<Vec<f64>> + SyncAlias,
        Evaluation: SendAlias,
        Self: SyncAlias,
    {
        let spent: f64 = self.trace.lock().map_err(|_| Error::msg("trace lock poisoned"))?.0.iter().map(|r| self.space.cost_of(&r.x)).sum();
        let mut left = self.budget - spent + 1e-9;
        let allowed = params
            .iter()
            .take_while(|p| {
                left -= self.space.cost_of(Borrow::<Vec<f64>>::borrow(*p));
                left >= 0.0
            })
            .count();
        if allowed == 0 {
            return Err(BudgetExhausted.into());
        }
        let points: Vec<Vec<f64>> = params[..allowed].iter().map(|p| clamp(p.borrow())).collect();
        let evaluations = self.inner.bulk_cost(&points)?;
        let mut trace = self.trace.lock().map_err(|_| Error::msg("trace lock poisoned"))?;
        trace.0.extend(points.into_iter().zip(evaluations.iter().cloned()).map(|(x, evaluation)| Record { screening: self.space.screening(&x), x, evaluation }));
        if allowed < params.len() {
            return Err(BudgetExhausted.into());
        }
        Ok(evaluations)
    }
}

/// One number for scalar minimisers: the objective plus a penalty on
/// constraint violation; failed runs get a large constant.
pub struct Penalised<'a, P>(pub &'a P);

pub fn penalised(e: &Evaluation) -> f64 {
    if e.failed || e.objectives.is_empty() {
        return FAILED;
    }
    e.objectives[0] + PENALTY * e.constraints.iter().map(|g| g.max(0.0)).sum::<f64>()
}

impl<P> CostFunction for Penalised<'_, P>
where
    P: CostFunction<Param = Vec<f64>, Output = Evaluation>,
{
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Vec<f64>) -> Result<f64, Error> {
        Ok(penalised(&self.0.cost(x)?))
    }

    fn bulk_cost<Q>(&self, params: &[Q]) -> Result<Vec<f64>, Error>
    where
        Q: Borrow<Vec<f64>> + SyncAlias,
        f64: SendAlias,
        Self: SyncAlias,
    {
        let points: Vec<Vec<f64>> = params.iter().map(|p| p.borrow().clone()).collect();
        Ok(self.0.bulk_cost(&points)?.iter().map(penalised).collect())
    }
}
