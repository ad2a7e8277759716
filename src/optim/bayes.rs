//! Bayesian optimisation as an argmin [`Solver`]: a Gaussian-process
//! surrogate of every objective and constraint, proposals that maximise the
//! constrained log expected improvement, in batches for the cores.
//!
//! - Initial design: a maximin Latin hypercube of `initial` points.
//! - One objective: EI of the GP of that objective.
//! - Two or more: ParEGO (Knowles 2006) — each proposal draws weights λ on
//!   the simplex and minimises the augmented Chebyshev scalarisation
//!   max_j λ_j f̂_j + 0.05 Σ_j λ_j f̂_j of the objectives normalised to [0, 1]
//!   over the data, so successive proposals spread along the Pareto front.
//! - Batches: the Kriging believer — each chosen point joins the surrogates
//!   with its predicted value before the next one is chosen.
//! - Failed evaluations are infeasible: they are left out of the objective
//!   and constraint surrogates and a success surrogate steers away from them.
//!
//! Every proposal depends only on the data, the seed and the index of the
//! next evaluation (its random stream), so a run replayed from stored
//! evaluations proposes the same points again: that is how a killed study
//! resumes.

use argmin::core::{CostFunction, Error, IterState, KV, Problem, Solver, TerminationReason, TerminationStatus};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::acquisition::{Surrogates, maximise};
use super::evaluation::{Evaluation, Record, best_feasible};
use super::gp::{FitOptions, GaussianProcess, Hyperparameters};
use super::unit_box::{self, maximin_latin_hypercube, uniform};

/// The argmin state of the unit-box optimisers: the best point and its value.
pub type BoxState = IterState<Vec<f64>, (), (), (), (), f64>;

/// Random stream of the initial design.
const INITIAL_STREAM: u64 = u64::MAX;

/// Bayesian optimiser over `[0, 1]^dim`.
#[derive(Debug, Clone)]
pub struct BayesianOptimizer {
    dim: usize,
    budget: usize,
    batch: usize,
    initial: usize,
    seed: u64,
    fit: FitOptions,
    records: Vec<Record>,
    /// Last fitted hyperparameters: objective, each constraint, success.
    warm: Vec<Option<Hyperparameters>>,
}

impl BayesianOptimizer {
    /// `initial` space-filling points, then batches of `batch` until `budget` evaluations.
    pub fn new(dim: usize, budget: usize, batch: usize, initial: usize, seed: u64) -> Self {
        Self {
            dim,
            budget,
            batch: batch.max(1),
            initial: initial.clamp(1, budget.max(1)),
            seed,
            fit: FitOptions::default(),
            records: Vec::new(),
            warm: Vec::new(),
        }
    }

    /// The default initial design size for `dim` inputs: 2d + 2, at least 4.
    pub fn default_initial(dim: usize) -> usize {
        (2 * dim + 2).max(4)
    }

    /// Starts from evaluations already made (for timing a proposal at a given data size).
    pub fn with_records(mut self, records: Vec<Record>) -> Self {
        self.records = records;
        self
    }

    pub fn records(&self) -> &[Record] {
        &self.records
    }

    fn rng(&self, stream: u64) -> ChaCha8Rng {
        unit_box::stream(self.seed, stream)
    }

    fn warm(&self, slot: usize) -> Option<&Hyperparameters> {
        self.warm.get(slot).and_then(Option::as_ref)
    }

    fn set_warm(&mut self, slot: usize, h: &Hyperparameters) {
        if self.warm.len() <= slot {
            self.warm.resize(slot + 1, None);
        }
        self.warm[slot] = Some(h.clone());
    }

    /// The next `k` points.
    pub fn propose(&mut self, k: usize) -> Vec<Vec<f64>> {
        let mut rng = self.rng(self.records.len() as u64);
        let records = self.records.clone();
        let ok: Vec<&Record> = records.iter().filter(|r| !r.evaluation.failed).collect();
        if ok.len() < 2 {
            return uniform(k, self.dim, &mut rng);
        }
        let x_ok: Vec<Vec<f64>> = ok.iter().map(|r| r.x.clone()).collect();
        let n_obj = ok[0].evaluation.objectives.len();
        let n_con = ok[0].evaluation.constraints.len();

        let mut constraints = Vec::new();
        for c in 0..n_con {
            let y: Vec<f64> = ok.iter().map(|r| r.evaluation.constraints[c]).collect();
            match GaussianProcess::fit(x_ok.clone(), &y, self.fit, self.warm(1 + c), &mut rng) {
                Ok(gp) => {
                    self.set_warm(1 + c, gp.hyperparameters());
                    constraints.push(gp);
                }
                Err(_) => return self.random(k, &mut rng),
            }
        }
        let success = if ok.len() < records.len() {
            let x_all: Vec<Vec<f64>> = records.iter().map(|r| r.x.clone()).collect();
            let y: Vec<f64> = records.iter().map(|r| if r.evaluation.failed { -1.0 } else { 1.0 }).collect();
            match GaussianProcess::fit(x_all, &y, self.fit, self.warm(1 + n_con), &mut rng) {
                Ok(gp) => {
                    self.set_warm(1 + n_con, gp.hyperparameters());
                    Some(gp)
                }
                Err(_) => None,
            }
        } else {
            None
        };
        let feasible: Vec<bool> = ok.iter().map(|r| r.evaluation.feasible()).collect();

        let mut chosen: Vec<Vec<f64>> = Vec::new();
        let mut single: Option<GaussianProcess> = None;
        for _ in 0..k {
            let targets = if n_obj == 1 {
                ok.iter().map(|r| r.evaluation.objectives[0]).collect()
            } else {
                parego(&ok, &mut rng)
            };
            let base = match (&single, n_obj) {
                (Some(gp), 1) => gp.clone(),
                _ => match GaussianProcess::fit(x_ok.clone(), &targets, self.fit, self.warm(0), &mut rng) {
                    Ok(gp) => {
                        self.set_warm(0, gp.hyperparameters());
                        if n_obj == 1 {
                            single = Some(gp.clone());
                        }
                        gp
                    }
                    Err(_) => return self.random(k, &mut rng),
                },
            };
            let incumbent = targets.iter().zip(&feasible).filter(|(_, f)| **f).map(|(t, _)| *t).reduce(f64::min);
            let surrogates = Surrogates {
                objective: believe(&base, &chosen),
                constraints: constraints.iter().map(|g| believe(g, &chosen)).collect(),
                success: success.as_ref().map(|g| believe(g, &chosen)),
                incumbent,
            };
            let mut order: Vec<usize> = (0..ok.len()).filter(|&i| feasible[i]).collect();
            order.sort_by(|&a, &b| targets[a].total_cmp(&targets[b]));
            let anchors: Vec<Vec<f64>> = order.iter().take(3).map(|&i| x_ok[i].clone()).chain(chosen.iter().cloned()).collect();
            let x = maximise(&|x: &[f64]| surrogates.ln_acquisition(x), self.dim, &anchors, &mut rng);
            chosen.push(x);
        }
        chosen
    }

    fn random(&self, k: usize, rng: &mut ChaCha8Rng) -> Vec<Vec<f64>> {
        uniform(k, self.dim, rng)
    }

    fn evaluate<O>(&mut self, problem: &mut Problem<O>, points: Vec<Vec<f64>>) -> Result<(), Error>
    where
        O: CostFunction<Param = Vec<f64>, Output = Evaluation>,
    {
        let evaluations = problem.bulk_cost(&points)?;
        self.records.extend(points.into_iter().zip(evaluations).map(|(x, evaluation)| Record { x, evaluation }));
        Ok(())
    }

    /// The state after new evaluations: best feasible point by the first objective.
    fn update(&self, state: BoxState) -> (BoxState, Option<KV>) {
        let best = best_feasible(&self.records);
        let kv = argmin::kv!("evaluations" => self.records.len() as u64;);
        match best {
            Some(r) => (state.param(r.x.clone()).cost(r.evaluation.objectives[0]), Some(kv)),
            None => (state, Some(kv)),
        }
    }
}

/// The believer: the GP conditioned also on `pending` at its own predictions.
fn believe(gp: &GaussianProcess, pending: &[Vec<f64>]) -> GaussianProcess {
    if pending.is_empty() {
        return gp.clone();
    }
    let y: Vec<f64> = pending.iter().map(|x| gp.predict(x).mean).collect();
    gp.with_extra(pending, &y).unwrap_or_else(|_| gp.clone())
}

/// ParEGO's augmented Chebyshev scalarisation with random weights.
fn parego(ok: &[&Record], rng: &mut ChaCha8Rng) -> Vec<f64> {
    let m = ok[0].evaluation.objectives.len();
    let raw: Vec<f64> = (0..m).map(|_| -(1.0 - rng.r#gen::<f64>()).ln()).collect();
    let total: f64 = raw.iter().sum();
    let lambda: Vec<f64> = raw.iter().map(|w| w / total).collect();
    let (lo, hi): (Vec<f64>, Vec<f64>) = (0..m)
        .map(|j| {
            let v = ok.iter().map(|r| r.evaluation.objectives[j]);
            (v.clone().fold(f64::INFINITY, f64::min), v.fold(f64::NEG_INFINITY, f64::max))
        })
        .unzip();
    ok.iter()
        .map(|r| {
            let f: Vec<f64> = (0..m).map(|j| (r.evaluation.objectives[j] - lo[j]) / (hi[j] - lo[j]).max(1e-12)).collect();
            let weighted = f.iter().zip(&lambda).map(|(f, l)| f * l);
            weighted.clone().fold(f64::NEG_INFINITY, f64::max) + 0.05 * weighted.sum::<f64>()
        })
        .collect()
}

impl<O> Solver<O, BoxState> for BayesianOptimizer
where
    O: CostFunction<Param = Vec<f64>, Output = Evaluation>,
{
    const NAME: &'static str = "Bayesian optimisation (GP, log-EI, ParEGO, Kriging believer)";

    fn init(&mut self, problem: &mut Problem<O>, state: BoxState) -> Result<(BoxState, Option<KV>), Error> {
        let mut rng = self.rng(INITIAL_STREAM);
        let n = self.initial.min(self.budget);
        let points = maximin_latin_hypercube(n, self.dim, 50, &mut rng);
        // One bulk call: the whole initial design runs in parallel.
        self.evaluate(problem, points)?;
        Ok(self.update(state))
    }

    fn next_iter(&mut self, problem: &mut Problem<O>, state: BoxState) -> Result<(BoxState, Option<KV>), Error> {
        let k = self.batch.min(self.budget.saturating_sub(self.records.len()));
        if k > 0 {
            let points = self.propose(k);
            self.evaluate(problem, points)?;
        }
        Ok(self.update(state))
    }

    fn terminate(&mut self, _state: &BoxState) -> TerminationStatus {
        if self.records.len() >= self.budget {
            TerminationStatus::Terminated(TerminationReason::SolverConverged)
        } else {
            TerminationStatus::NotTerminated
        }
    }
}
