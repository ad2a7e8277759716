//! `catcher study optimize`: an optimiser from [`crate::optim`] choosing the
//! design points of a study. Every evaluation is a design point with its runs
//! (one per uncertain sample) in the same store as grid studies, so `study
//! show`, `pareto` and `map` read optimised studies unchanged.
//!
//! What the optimiser sees (minimisation in the unit box):
//! - objectives: the robust aggregate of each objective metric, negated when
//!   maximised; fatigue life as log10(drops) (lives span 1 … 10⁶ drops),
//!   capped at 10¹² drops;
//! - constraints: g ≤ 0 per bound, scaled by the bound (log10 for life);
//! - a design with a failed run is a failed evaluation (infeasible).
//!
//! Resume: the stored design points are the optimiser's history. A rerun
//! replays the method from the start with the same seed; each proposal is
//! checked against the stored point of the same index and answered from the
//! store, so the method's state is rebuilt from the stored evaluations and
//! it continues with the same next points an uninterrupted run would take.

use std::path::PathBuf;
use std::sync::Mutex;
use std::time::Instant;

use argmin::core::{CostFunction, Error, SendAlias, SyncAlias};
use serde::Serialize;
use sha2::{Digest, Sha256};

use super::aggregate::{DesignResult, Senses, designs};
use super::error::StudyError;
use super::expand::{Assignment, from_search_point};
use super::metrics::Metric;
use super::runner::{Cancel, LoadedStudy, execute};
use super::spec::{Goal, Limit, Scale, Sense};
use super::store::Store;
use crate::optim::{Evaluation, Method, OptimizeError, Progress, Settings, Trace, optimize};

/// Lives above this count as this many drops in the surrogate.
const LIFE_CAP_DROPS: f64 = 1e12;

/// Command-line choices; `None` takes the study file's `[optimizer]` value.
#[derive(Debug, Clone, Default)]
pub struct OptimizeOptions {
    pub db: PathBuf,
    /// Worker threads (0: all cores).
    pub jobs: usize,
    pub budget: Option<usize>,
    pub batch: Option<usize>,
    pub seed: Option<u64>,
    /// Stops the optimisation after the runs in flight ([`StudyError::Cancelled`]).
    pub cancel: Cancel,
    /// Store the next batch's designs with pending runs and stop
    /// ([`StudyError::Proposed`]) instead of simulating them: the batches of
    /// a sharded optimisation (run elsewhere, merged, proposed again).
    pub propose_only: bool,
}

/// The settings a run resolved to.
#[derive(Debug, Clone, Serialize)]
pub struct Resolved {
    pub method: &'static str,
    pub budget: usize,
    pub batch: usize,
    pub seed: u64,
    pub initial: Option<usize>,
}

/// One iteration as reported.
#[derive(Debug, Clone, Serialize)]
pub struct IterationReport {
    pub iteration: u64,
    pub evaluations: usize,
    /// Cost spent (evaluations at a single fidelity).
    pub cost: f64,
    pub budget: usize,
    pub feasible: usize,
    /// Best feasible value of the first objective, in the metric's units.
    pub best: Option<f64>,
    /// Hypervolume in the optimiser's space (log10 life, other metrics as stored).
    pub hypervolume: Option<f64>,
}

/// What `optimize_study` reports along the way.
pub enum OptimizeEvent<'a> {
    /// Runs of the current batch: (finished, to do).
    Runs(usize, usize),
    Iteration(&'a IterationReport),
}

/// The outcome of `catcher study optimize`.
#[derive(Debug, Clone, Serialize)]
pub struct OptimizeReport {
    pub study: String,
    pub settings: Resolved,
    pub evaluations: usize,
    /// Evaluations answered from the store (resumed), not simulated now.
    pub reused: usize,
    pub simulated_runs: usize,
    pub failed_evaluations: usize,
    pub first_objective: String,
    /// Best feasible first objective after each evaluation, metric units.
    pub best_history: Vec<Option<f64>>,
    /// Hypervolume after each evaluation (two objectives).
    pub hypervolume_history: Option<Vec<f64>>,
    pub reference: Option<[f64; 2]>,
    pub wall_time_s: f64,
}

/// How metric values become the optimiser's objectives and constraints.
#[derive(Debug, Clone)]
pub struct Transform {
    pub goals: Vec<Goal>,
    pub limits: Vec<Limit>,
}

fn scale(m: Metric, v: f64) -> f64 {
    if m.is_life() { v.clamp(1e-300, LIFE_CAP_DROPS).log10() } else { v }
}

impl Transform {
    /// Objective j in minimisation form. On the log scale a value ≤ 0 has no
    /// image: the evaluation fails (non-finite), and the study's validation
    /// allows `log` only for metrics that are positive.
    pub fn objective(&self, j: usize, value: f64) -> f64 {
        let g = self.goals[j];
        let v = match g.scale {
            Scale::Log if g.metric.is_life() => scale(g.metric, value),
            Scale::Log => if value > 0.0 { value.log10() } else { f64::NAN },
            Scale::Linear => value,
        };
        if g.sense == Sense::Maximize { -v } else { v }
    }

    /// Back to the metric's units.
    pub fn metric_value(&self, j: usize, objective: f64) -> f64 {
        let g = self.goals[j];
        let v = if g.sense == Sense::Maximize { -objective } else { objective };
        match g.scale {
            Scale::Log => 10f64.powf(v),
            Scale::Linear => v,
        }
    }

    /// The optimiser's view of an aggregated design.
    pub fn evaluate(&self, d: &DesignResult) -> Evaluation {
        if !d.complete {
            return Evaluation::failure();
        }
        let mut objectives = Vec::new();
        for (j, g) in self.goals.iter().enumerate() {
            match d.metrics.get(g.metric) {
                Some(v) => objectives.push(self.objective(j, v)),
                None => return Evaluation::failure(),
            }
        }
        let mut constraints = Vec::new();
        for l in &self.limits {
            let Some(v) = d.metrics.get(l.metric) else { return Evaluation::failure() };
            let v = scale(l.metric, v);
            if let Some(max) = l.max {
                let b = scale(l.metric, max);
                constraints.push((v - b) / b.abs().max(1.0));
            }
            if let Some(min) = l.min {
                let b = scale(l.metric, min);
                constraints.push((b - v) / b.abs().max(1.0));
            }
        }
        Evaluation::new(objectives, constraints)
    }
}

type Events<'e> = Mutex<&'e mut (dyn FnMut(OptimizeEvent) + Send)>;

/// The study as an argmin cost function over the design variables' unit box.
struct StudyProblem<'a, 'e> {
    study: &'a LoadedStudy,
    store: Store,
    study_id: i64,
    jobs: usize,
    cancel: Cancel,
    propose_only: bool,
    transform: Transform,
    senses: Senses,
    runtime: tokio::runtime::Runtime,
    state: Mutex<ProblemState>,
    events: &'a Events<'e>,
}

struct ProblemState {
    /// Stored design points, by index.
    stored: Vec<Assignment>,
    next_index: usize,
    reused: usize,
    simulated_runs: usize,
    /// (designs, runs) of the batch `propose_only` stored and stopped at.
    proposed: Option<(usize, usize)>,
}

impl StudyProblem<'_, '_> {
    fn evaluate_batch(&self, points: &[Vec<f64>]) -> Result<Vec<Evaluation>, StudyError> {
        if self.cancel.is_cancelled() {
            return Err(StudyError::Cancelled(self.study.spec.study.name.clone()));
        }
        let mut st = self.state.lock().map_err(|_| StudyError::Query("optimiser state lock poisoned".into()))?;
        let first = st.next_index;
        let wanted: Vec<Assignment> = points.iter().map(|u| from_search_point(&self.study.spec, u)).collect();
        for (k, w) in wanted.iter().enumerate() {
            if let Some(s) = st.stored.get(first + k) {
                if !same(s, w) {
                    return Err(StudyError::Query(format!(
                        "design point {} of study '{}' in the store ({}) is not the one the optimiser proposes now ({}): \
                         the store was filled by another method, seed or batch size; rerun with those or delete the study",
                        first + k,
                        self.study.spec.study.name,
                        s.to_json(),
                        w.to_json()
                    )));
                }
            }
        }
        let n_stored = st.stored.len();
        let new: Vec<Assignment> = wanted.iter().skip(n_stored.saturating_sub(first)).cloned().collect();
        let range = first as i64..(first + points.len()) as i64;
        let events = self.events;
        let runs = self.runtime.block_on(async {
            if !new.is_empty() {
                self.store.append_designs(self.study_id, n_stored, &new, &self.study.plan.samples).await?;
            }
            let tasks: Vec<_> = self.store.pending(self.study_id, false).await?.into_iter().filter(|t| range.contains(&t.design_index)).collect();
            let pending_designs: std::collections::HashSet<i64> = tasks.iter().map(|t| t.design_index).collect();
            if self.propose_only && !tasks.is_empty() {
                return Ok::<_, StudyError>((Vec::new(), 0, pending_designs, tasks.len()));
            }
            let progress = |done: usize, todo: usize| {
                if let Ok(mut f) = events.lock() {
                    f(OptimizeEvent::Runs(done, todo));
                }
            };
            let (finished, _) = if tasks.is_empty() { (0, 0) } else { execute(&self.store, self.study, tasks, self.jobs, &progress, None, &self.cancel).await? };
            let runs: Vec<_> = self.store.runs(self.study_id).await?.into_iter().filter(|r| range.contains(&r.design_index)).collect();
            Ok::<_, StudyError>((runs, finished, pending_designs, 0))
        })?;
        let (runs, simulated, pending_designs, proposed_runs) = (runs.0, runs.1, runs.2, runs.3);
        if proposed_runs > 0 {
            st.proposed = Some((pending_designs.len(), proposed_runs));
            return Err(StudyError::Proposed { study: self.study.spec.study.name.clone(), designs: pending_designs.len(), runs: proposed_runs });
        }
        if self.cancel.is_cancelled() {
            return Err(StudyError::Cancelled(self.study.spec.study.name.clone()));
        }
        let results = designs(&runs, self.study.spec.aggregate.robust, &self.senses, &self.transform.limits);
        // From the store: designs stored before this batch whose runs were all done
        // (a stored design with pending runs is simulated now, not reused).
        st.reused += (first..(first + points.len()).min(n_stored)).filter(|i| !pending_designs.contains(&(*i as i64))).count();
        st.simulated_runs += simulated;
        st.stored.extend(new);
        st.next_index += points.len();
        // A design whose runs all succeeded but lack an objective or constraint
        // value is the study's error (the model does not compute that metric),
        // not an infeasible design: it would turn the search into random search.
        for d in &results {
            if !d.complete || d.failed_runs > 0 {
                continue;
            }
            let goals = self.transform.goals.iter().map(|g| ("objective", g.metric));
            let limits = self.transform.limits.iter().map(|l| ("constraint", l.metric));
            if let Some((kind, m)) = goals.chain(limits).find(|(_, m)| d.metrics.get(*m).is_none()) {
                return Err(StudyError::invalid(
                    format!("{kind} '{}'", m.column()),
                    format!(
                        "design {} of study '{}' finished every run without a value for it: the case's bearing model does not compute it \
                         (life_drops needs ball-by-ball ABs, max_temperature_rise_k their thermal network)",
                        d.design_index,
                        self.study.spec.study.name
                    ),
                ));
            }
        }
        Ok(results.iter().map(|d| self.transform.evaluate(d)).collect())
    }
}

/// Equal up to the last bits a round trip through the store may change.
fn same(a: &Assignment, b: &Assignment) -> bool {
    use super::expand::Value;
    a.0.len() == b.0.len()
        && a.0.iter().zip(&b.0).all(|((pa, va), (pb, vb))| {
            pa == pb
                && match (va, vb) {
                    (Value::Number(x), Value::Number(y)) => (x - y).abs() <= 1e-12 * x.abs().max(y.abs()).max(1e-300),
                    (x, y) => x == y,
                }
        })
}

impl CostFunction for &StudyProblem<'_, '_> {
    type Param = Vec<f64>;
    type Output = Evaluation;

    fn cost(&self, u: &Vec<f64>) -> Result<Evaluation, Error> {
        Ok(self.bulk_cost(&[u])?.remove(0))
    }

    fn bulk_cost<Q>(&self, params: &[Q]) -> Result<Vec<Evaluation>, Error>
    where
        Q: std::borrow::Borrow<Vec<f64>> + SyncAlias,
        Evaluation: SendAlias,
        Self: SyncAlias,
    {
        let points: Vec<Vec<f64>> = params.iter().map(|p| p.borrow().clone()).collect();
        self.evaluate_batch(&points).map_err(|e| Error::msg(e.to_string()))
    }
}

/// The optimiser settings of a study, with command-line overrides.
pub fn resolve(study: &LoadedStudy, options: &OptimizeOptions) -> Result<(Method, Resolved), StudyError> {
    let spec = study.spec.optimizer.clone().unwrap_or_default();
    study.spec.validate_optimizer(&spec)?;
    let method = Method::parse(&spec.method).ok_or_else(|| StudyError::invalid("optimizer.method", format!("unknown method '{}'", spec.method)))?;
    let budget = options.budget.or(spec.budget).ok_or_else(|| {
        StudyError::invalid("optimizer.budget", "give the number of design evaluations with --budget N or `budget` in [optimizer]")
    })?;
    if budget == 0 {
        return Err(StudyError::invalid("--budget", "must be ≥ 1"));
    }
    let cores = if options.jobs == 0 { std::thread::available_parallelism().map_or(1, |n| n.get()) } else { options.jobs };
    let samples = study.plan.samples.len().max(1);
    // Without an explicit batch, a stored optimisation keeps the batch it
    // resolved when it started (its sequence of points depends on it);
    // a new one takes it from the cores.
    let stored = match options.batch.or(spec.batch) {
        Some(_) => None,
        None if options.db.exists() => super::store::blocking(async {
            let store = Store::open(&options.db).await?;
            store.optimizer_batch(&study.spec.study.name).await
        })?,
        None => None,
    };
    let batch = options.batch.or(spec.batch).or(stored).unwrap_or(cores.div_ceil(samples).max(1));
    if batch == 0 {
        return Err(StudyError::invalid("--batch", "must be ≥ 1"));
    }
    let seed = options.seed.unwrap_or(spec.seed);
    Ok((method, Resolved { method: method.name(), budget, batch, seed, initial: spec.initial }))
}

/// The hypervolume reference in the optimiser's space, for two objectives.
fn reference(study: &LoadedStudy, t: &Transform) -> Result<Option<[f64; 2]>, StudyError> {
    if t.goals.len() != 2 {
        return Ok(None);
    }
    let given = study.spec.optimizer.as_ref().and_then(|o| o.reference.clone());
    let mut r = [0.0; 2];
    for (j, g) in t.goals.iter().enumerate() {
        let v = match &given {
            Some(v) => v[j],
            None => {
                let l = t.limits.iter().find(|l| l.metric == g.metric);
                let bound = match g.sense {
                    Sense::Maximize => l.and_then(|l| l.min),
                    Sense::Minimize => l.and_then(|l| l.max),
                };
                bound.ok_or_else(|| {
                    StudyError::invalid(
                        "optimizer.reference",
                        format!("objective '{}' has no constraint bound to use as hypervolume reference: give `reference`", g.metric.column()),
                    )
                })?
            }
        };
        r[j] = t.objective(j, v);
    }
    Ok(Some(r))
}

/// Hash of the study, base case and the settings that decide the sequence of points.
fn optimised_hash(study: &LoadedStudy, method: Method, r: &Resolved) -> String {
    let mut h = Sha256::new();
    h.update(study.hash().as_bytes());
    h.update(format!("optimizer method={} seed={} batch={} initial={:?}", method.name(), r.seed, r.batch, r.initial).as_bytes());
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

/// Runs (or resumes) the optimiser on a study.
pub fn optimize_study(
    study: &LoadedStudy,
    options: &OptimizeOptions,
    events: &mut (dyn FnMut(OptimizeEvent) + Send),
) -> Result<OptimizeReport, StudyError> {
    let started = Instant::now();
    let (method, resolved) = resolve(study, options)?;
    let spec = &study.spec;
    let transform = Transform { goals: spec.goals()?, limits: spec.limits()? };
    let senses = Senses::new(&transform.goals, &transform.limits);
    let reference = reference(study, &transform)?;
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .map_err(|e| StudyError::Database { path: options.db.display().to_string(), message: e.to_string() })?;
    let (store, study_id, stored) = runtime.block_on(async {
        let store = Store::open(&options.db).await?;
        let empty = super::expand::Plan { designs: vec![], samples: study.plan.samples.clone() };
        let id = store
            .register(&spec.study.name, &study.spec_text, &optimised_hash(study, method, &resolved), &study.base_case_text, &empty)
            .await?;
        store.set_optimizer_batch(id, resolved.batch).await?;
        let mut stored: Vec<(i64, Assignment)> = store.runs(id).await?.into_iter().map(|r| (r.design_index, r.design)).collect();
        stored.dedup_by_key(|(d, _)| *d);
        Ok::<_, StudyError>((store, id, stored.into_iter().map(|(_, a)| a).collect::<Vec<_>>()))
    })?;
    let events: Events = Mutex::new(events);
    let problem = StudyProblem {
        study,
        store,
        study_id,
        jobs: options.jobs,
        cancel: options.cancel.clone(),
        propose_only: options.propose_only,
        transform: transform.clone(),
        senses,
        runtime,
        state: Mutex::new(ProblemState { stored, next_index: 0, reused: 0, simulated_runs: 0, proposed: None }),
        events: &events,
    };
    let settings = Settings {
        method,
        space: spec.search_space(),
        objectives: transform.goals.len(),
        budget: resolved.budget,
        batch: resolved.batch,
        initial: resolved.initial,
        seed: resolved.seed,
        reference,
    };
    let t = transform.clone();
    let (tx, rx) = std::sync::mpsc::channel::<IterationReport>();
    let trace = std::thread::scope(|scope| {
        let worker = scope.spawn(|| {
            optimize(&problem, &settings, move |p: &Progress| {
                let _ = tx.send(IterationReport {
                    iteration: p.iteration,
                    evaluations: p.evaluations,
                    cost: p.cost,
                    budget: p.budget,
                    feasible: p.feasible,
                    best: p.best.map(|b| t.metric_value(0, b)),
                    hypervolume: p.hypervolume,
                });
            })
        });
        for report in rx {
            if let Ok(mut f) = events.lock() {
                f(OptimizeEvent::Iteration(&report));
            }
        }
        worker.join().map_err(|_| StudyError::Query("the optimiser thread panicked".into()))
    })?;
    let proposed = problem.state.lock().ok().and_then(|s| s.proposed);
    let trace: Trace = trace.map_err(|e| match e {
        _ if options.cancel.is_cancelled() => StudyError::Cancelled(spec.study.name.clone()),
        _ if proposed.is_some() => {
            let (designs, runs) = proposed.unwrap_or_default();
            StudyError::Proposed { study: spec.study.name.clone(), designs, runs }
        }
        OptimizeError::Problem(m) => StudyError::Query(m),
        other => StudyError::invalid("optimizer", other.to_string()),
    })?;
    let st = problem.state.lock().map_err(|_| StudyError::Query("optimiser state lock poisoned".into()))?;
    problem.runtime.block_on(problem.store.finish_if_complete(study_id))?;
    Ok(OptimizeReport {
        study: spec.study.name.clone(),
        settings: resolved,
        evaluations: trace.len(),
        reused: st.reused,
        simulated_runs: st.simulated_runs,
        failed_evaluations: trace.0.iter().filter(|r| r.evaluation.failed).count(),
        first_objective: transform.goals[0].metric.column().to_string(),
        best_history: trace.best_history().into_iter().map(|b| b.map(|b| transform.metric_value(0, b))).collect(),
        hypervolume_history: reference.map(|r| trace.hypervolume_history(r)),
        reference,
        wall_time_s: started.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn transform(metric: Metric, sense: Sense, scale: Scale) -> Transform {
        Transform { goals: vec![Goal { metric, sense, scale }], limits: Vec::new() }
    }

    #[test]
    fn a_log_scaled_objective_is_the_decimal_log_of_the_metric_and_maps_back() {
        let t = transform(Metric::PeakContactForceN, Sense::Minimize, Scale::Log);
        assert!((t.objective(0, 2500.0) - 2500f64.log10()).abs() < 1e-12);
        assert!((t.metric_value(0, t.objective(0, 2500.0)) - 2500.0).abs() < 1e-9);
        // A tenfold ratio is one unit wherever it sits.
        assert!((t.objective(0, 5e4) - t.objective(0, 5e3) - 1.0).abs() < 1e-12);
        assert!(t.objective(0, 0.0).is_nan(), "no image: the evaluation fails rather than being clamped");
        let max = transform(Metric::PeakContactForceN, Sense::Maximize, Scale::Log);
        assert!((max.objective(0, 100.0) + 2.0).abs() < 1e-12 && (max.metric_value(0, -2.0) - 100.0).abs() < 1e-9);
        let linear = transform(Metric::PeakContactForceN, Sense::Minimize, Scale::Linear);
        assert_eq!((linear.objective(0, 2500.0), linear.metric_value(0, 2500.0)), (2500.0, 2500.0));
        // Life stays log10 drops, capped.
        let life = transform(Metric::LifeDrops, Sense::Maximize, Scale::Log);
        assert_eq!(life.objective(0, 1e4), -4.0);
        assert_eq!(life.objective(0, f64::INFINITY), -LIFE_CAP_DROPS.log10());
    }
}
