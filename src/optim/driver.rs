//! Runs one optimisation method on a unit-box problem through argmin's
//! `Executor`, with the budget, the trace and a progress observer; the same
//! entry point serves the test-function benchmark and the study optimiser.

use std::sync::{Arc, Mutex};

use argmin::core::observers::{Observe, ObserverMode};
use argmin::core::{CostFunction, Error, Executor, KV, PopulationState, State};
use argmin::solver::neldermead::NelderMead;
use argmin::solver::particleswarm::ParticleSwarm;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::bayes::{BayesianOptimizer, BoxState};
use super::budget::{BudgetExhausted, Budgeted, Penalised};
use super::evaluation::{Evaluation, Trace};
use super::random_search::RandomSearch;
use super::space::Space;
use super::unit_box;

/// The optimisation methods.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Gaussian-process Bayesian optimisation (the default).
    #[default]
    Bo,
    /// argmin's Nelder–Mead, restarted from a new random simplex when it converges.
    NelderMead,
    /// argmin's particle swarm.
    Pso,
    /// Uniform random search.
    Random,
}

impl Method {
    pub const NAMES: [&'static str; 4] = ["bo", "nelder-mead", "pso", "random"];

    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "bo" => Some(Self::Bo),
            "nelder-mead" => Some(Self::NelderMead),
            "pso" => Some(Self::Pso),
            "random" => Some(Self::Random),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    /// Whether the method handles several objectives.
    pub fn multi_objective(self) -> bool {
        matches!(self, Self::Bo | Self::Random)
    }
}

/// Everything a run needs besides the problem.
#[derive(Debug, Clone)]
pub struct Settings {
    pub method: Method,
    /// What is searched: continuous variables, a categorical one, fidelity levels.
    pub space: Space,
    pub objectives: usize,
    /// Evaluations; with fidelity levels, cost units (Σ of the levels' costs).
    pub budget: usize,
    pub batch: usize,
    /// Initial space-filling points (Bayesian optimisation); `None`: 2d + 2.
    pub initial: Option<usize>,
    pub seed: u64,
    /// Hypervolume reference point (two objectives), reported with the progress.
    pub reference: Option<[f64; 2]>,
}

/// Reported after every iteration.
#[derive(Debug, Clone, Serialize)]
pub struct Progress {
    pub iteration: u64,
    pub evaluations: usize,
    pub budget: usize,
    /// Cost spent (evaluations at a single fidelity).
    pub cost: f64,
    /// Best feasible first objective (truth evaluations only).
    pub best: Option<f64>,
    /// Feasible evaluations so far.
    pub feasible: usize,
    /// Hypervolume of the feasible points (two objectives with a reference point).
    pub hypervolume: Option<f64>,
}

#[derive(Debug, thiserror::Error)]
pub enum OptimizeError {
    #[error("{method} optimises one objective; this problem has {objectives} (use bo or random)")]
    TooManyObjectives { method: &'static str, objectives: usize },
    #[error("the problem has no variables to optimise")]
    NoVariables,
    #[error("budget must be at least 1")]
    NoBudget,
    #[error("{method} searches continuous variables only; a categorical variable needs bo or random")]
    Categorical { method: &'static str },
    #[error("multi-fidelity search needs bo (got {method})")]
    MultiFidelityMethod { method: &'static str },
    #[error("multi-fidelity search takes one objective (give the others as constraints); this problem has {0}")]
    MultiFidelityObjectives(usize),
    #[error("the budget ({budget}) is less than one evaluation at the cheapest fidelity (cost {cheapest})")]
    BudgetBelowCost { budget: usize, cheapest: f64 },
    #[error("{0}")]
    Problem(String),
}

type Callback = Arc<Mutex<dyn FnMut(&Progress) + Send>>;

struct Reporter {
    trace: Arc<Mutex<Trace>>,
    space: Space,
    budget: usize,
    reference: Option<[f64; 2]>,
    callback: Callback,
}

impl Reporter {
    fn report(&self, iteration: u64) {
        let Ok(trace) = self.trace.lock() else { return };
        let p = Progress {
            iteration,
            evaluations: trace.len(),
            cost: trace.0.iter().map(|r| self.space.cost_of(&r.x)).sum(),
            budget: self.budget,
            best: trace.best_history().last().copied().flatten(),
            feasible: trace.0.iter().filter(|r| !r.screening && r.evaluation.feasible()).count(),
            hypervolume: self.reference.map(|r| trace.hypervolume(r)),
        };
        drop(trace);
        if let Ok(mut f) = self.callback.lock() {
            f(&p);
        }
    }
}

impl<I: State> Observe<I> for Reporter {
    fn observe_iter(&mut self, state: &I, _kv: &KV) -> Result<(), Error> {
        self.report(state.get_iter());
        Ok(())
    }
}

/// Runs `settings.method` on `problem` until the budget is spent (or a
/// method without restarts stops), and returns every evaluation in order.
pub fn optimize<P>(problem: P, settings: &Settings, progress: impl FnMut(&Progress) + Send + 'static) -> Result<Trace, OptimizeError>
where
    P: CostFunction<Param = Vec<f64>, Output = Evaluation>,
{
    let space = &settings.space;
    if space.width() == 0 {
        return Err(OptimizeError::NoVariables);
    }
    if space.categorical() && matches!(settings.method, Method::NelderMead | Method::Pso) {
        return Err(OptimizeError::Categorical { method: settings.method.name() });
    }
    if space.multi_fidelity() {
        if settings.method != Method::Bo {
            return Err(OptimizeError::MultiFidelityMethod { method: settings.method.name() });
        }
        if settings.objectives > 1 {
            return Err(OptimizeError::MultiFidelityObjectives(settings.objectives));
        }
        if (settings.budget as f64) < space.cost(0) {
            return Err(OptimizeError::BudgetBelowCost { budget: settings.budget, cheapest: space.cost(0) });
        }
    }
    if settings.budget == 0 {
        return Err(OptimizeError::NoBudget);
    }
    if settings.objectives > 1 && !settings.method.multi_objective() {
        return Err(OptimizeError::TooManyObjectives { method: settings.method.name(), objectives: settings.objectives });
    }
    let trace = Arc::new(Mutex::new(Trace::default()));
    let callback: Callback = Arc::new(Mutex::new(progress));
    let reporter = || Reporter { trace: trace.clone(), space: space.clone(), budget: settings.budget, reference: settings.reference, callback: callback.clone() };
    let problem = Budgeted::new(problem, settings.budget as f64, space.clone(), trace.clone());
    let (d, budget, batch, seed) = (space.width(), settings.budget, settings.batch.max(1), settings.seed);
    let outcome: Result<(), Error> = match settings.method {
        Method::Bo => {
            let initial = settings.initial.unwrap_or(BayesianOptimizer::default_initial_for(space));
            let solver = BayesianOptimizer::over(space.clone(), budget as f64, batch, initial, seed);
            Executor::new(problem, solver).add_observer(reporter(), ObserverMode::Always).run().map(|_| ())
        }
        Method::Random => {
            let solver = RandomSearch::new(d, budget, batch, seed);
            Executor::new(problem, solver).add_observer(reporter(), ObserverMode::Always).run().map(|_| ())
        }
        Method::Pso => {
            let rng = unit_box::stream(seed, 1);
            let solver: ParticleSwarm<Vec<f64>, f64, ChaCha8Rng> =
                ParticleSwarm::new((vec![0.0; d], vec![1.0; d]), swarm_size(d, batch)).with_rng_generator(rng);
            Executor::new(Penalised(&problem), solver)
                .configure(|s: PopulationState<_, f64>| s.max_iters(u64::MAX))
                .add_observer(reporter(), ObserverMode::Always)
                .run()
                .map(|_| ())
        }
        Method::NelderMead => nelder_mead_with_restarts(&problem, d, seed, &trace, budget, reporter),
    };
    match outcome {
        Ok(()) => {}
        Err(e) if e.downcast_ref::<BudgetExhausted>().is_some() => {}
        Err(e) => return Err(OptimizeError::Problem(e.to_string())),
    }
    let t = trace.lock().map_err(|_| OptimizeError::Problem("trace lock poisoned".into()))?.clone();
    Ok(t)
}

/// Nelder–Mead from random simplices (edge 0.2 of the box) until the budget is spent
/// (or too little of it is left for a new simplex).
fn nelder_mead_with_restarts<P>(
    problem: &Budgeted<P>,
    d: usize,
    seed: u64,
    trace: &Arc<Mutex<Trace>>,
    budget: usize,
    reporter: impl Fn() -> Reporter,
) -> Result<(), Error>
where
    P: CostFunction<Param = Vec<f64>, Output = Evaluation>,
{
    for restart in 0u64.. {
        let before = trace.lock().map_err(|_| Error::msg("trace lock poisoned"))?.len();
        // argmin's Nelder–Mead evaluates its whole simplex in `init` and cannot
        // stop part-way through it: restart only while a simplex fits the budget.
        if budget < before + d + 1 {
            break;
        }
        let mut rng = unit_box::stream(seed, restart);
        let centre: Vec<f64> = (0..d).map(|_| rng.gen_range(0.2..0.8)).collect();
        let mut simplex = vec![centre.clone()];
        for i in 0..d {
            let mut v = centre.clone();
            v[i] += if v[i] > 0.5 { -0.2 } else { 0.2 };
            simplex.push(v);
        }
        let solver = NelderMead::new(simplex).with_sd_tolerance(1e-6)?;
        Executor::new(Penalised(problem), solver)
            .configure(|s: BoxState| s.max_iters(u64::MAX))
            .add_observer(reporter(), ObserverMode::Always)
            .run()?;
        if trace.lock().map_err(|_| Error::msg("trace lock poisoned"))?.len() == before {
            break;
        }
    }
    Ok(())
}

/// Particles of the swarm: 5 per variable within 8–40, and never fewer than a
/// batch, so one generation fills the batch (a batch above 40 grows the swarm).
fn swarm_size(dim: usize, batch: usize) -> usize {
    (5 * dim).clamp(8, 40).max(batch)
}

#[cfg(test)]
mod swarm_tests {
    use super::*;

    struct Sphere;
    impl CostFunction for Sphere {
        type Param = Vec<f64>;
        type Output = Evaluation;
        fn cost(&self, x: &Self::Param) -> Result<Evaluation, Error> {
            Ok(Evaluation::new(vec![x.iter().map(|v| (v - 0.3).powi(2)).sum()], vec![]))
        }
    }

    #[test]
    fn particle_swarm_takes_a_batch_larger_than_forty_particles() {
        assert_eq!(swarm_size(2, 50), 50);
        assert_eq!(swarm_size(2, 1), 10);
        assert_eq!(swarm_size(20, 1), 40);
        let settings = Settings { method: Method::Pso, space: Space::continuous(2), objectives: 1, budget: 120, batch: 50, initial: None, seed: 1, reference: None };
        let trace = optimize(Sphere, &settings, |_| {}).unwrap();
        assert!(trace.len() <= 120 && trace.len() >= 50, "{}", trace.len());
    }
}
