//! The optimiser on the standard test functions over several seeds: regret
//! against the known optimum (hypervolume for two objectives), evaluations
//! used, the best-so-far history, and the optimiser's own time per iteration.

use std::time::Instant;

use serde::Serialize;

use super::bayes::BayesianOptimizer;
use super::driver::{Method, OptimizeError, Settings, optimize};
use super::evaluation::{Evaluation, Record, Trace};
use super::space::Space;
use super::test_functions::{AtFidelity, MultiFidelityFunction, TestFunction, ZDT1_REFERENCE};

#[derive(Debug, Clone, Serialize)]
pub struct BenchRun {
    pub seed: u64,
    /// Best feasible value found (for ZDT1: the hypervolume against (11, 11)); `None`: nothing feasible.
    pub best: Option<f64>,
    /// |best − optimum| (`None` when nothing feasible was found).
    pub regret: Option<f64>,
    pub evaluations: usize,
    /// Best-so-far (or hypervolume) after each evaluation; `null` before the first feasible one.
    pub history: Vec<Option<f64>>,
    /// The optimiser's own wall time per iteration (the test functions cost nothing), s.
    pub seconds_per_iteration: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct BenchReport {
    pub function: TestFunction,
    pub method: Method,
    pub dim: usize,
    pub budget: usize,
    pub batch: usize,
    pub optimum: f64,
    pub runs: Vec<BenchRun>,
}

/// Runs `method` on `function` for seeds `0..seeds`.
pub fn bench(function: TestFunction, method: Method, seeds: u64, budget: usize, batch: usize) -> Result<BenchReport, OptimizeError> {
    let runs = (0..seeds).map(|seed| bench_seed(function, method, seed, budget, batch)).collect::<Result<_, _>>()?;
    Ok(BenchReport { function, method, dim: function.dim(), budget, batch, optimum: function.optimum(), runs })
}

/// One seed of [`bench`].
pub fn bench_seed(function: TestFunction, method: Method, seed: u64, budget: usize, batch: usize) -> Result<BenchRun, OptimizeError> {
    {
        let settings = Settings {
            method,
            space: super::space::Space::continuous(function.dim()),
            objectives: function.objectives(),
            budget,
            batch,
            initial: None,
            seed,
            reference: (function.objectives() == 2).then_some(ZDT1_REFERENCE),
        };
        let started = Instant::now();
        let iterations = std::sync::Arc::new(std::sync::atomic::AtomicU64::new(0));
        let counter = iterations.clone();
        let trace = optimize(function, &settings, move |_| {
            counter.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        })?;
        let wall = started.elapsed().as_secs_f64();
        let history: Vec<Option<f64>> = if function.objectives() == 2 {
            trace.hypervolume_history(ZDT1_REFERENCE).into_iter().map(Some).collect()
        } else {
            trace.best_history()
        };
        let best = history.last().copied().flatten();
        Ok(BenchRun {
            seed,
            best,
            regret: best.map(|b| (b - function.optimum()).abs()),
            evaluations: trace.len(),
            history,
            seconds_per_iteration: wall / iterations.load(std::sync::atomic::Ordering::Relaxed).max(1) as f64,
        })
    }
}

/// Wall time of one Bayesian-optimisation proposal of `batch` points after
/// `evaluations` evaluations in `dim` dimensions with one constraint: the
/// optimiser's own cost per iteration, which the simulations must dominate.
/// Averaged over `REPEATS` data sets (one proposal's cost varies with how
/// many L-BFGS steps the hyperparameter fits happen to take). "Warm" is an
/// iteration of a running optimisation (hyperparameter fits start from the
/// previous iteration's); "cold" the first one, with more random starts.
#[derive(Debug, Clone, Serialize)]
pub struct IterationCost {
    pub evaluations: usize,
    pub dim: usize,
    pub batch: usize,
    /// Mean warm iteration, s.
    pub seconds: f64,
    /// Slowest warm iteration, s.
    pub max_seconds: f64,
    /// Mean cold (first) iteration, s.
    pub cold_seconds: f64,
}

const REPEATS: u64 = 5;

pub fn iteration_cost(evaluations: usize, dim: usize, batch: usize) -> IterationCost {
    use rand::{Rng, SeedableRng};
    let record = |x: Vec<f64>| {
        let f = x.iter().map(|v| (3.0 * v).sin() + v * v).sum::<f64>();
        let g = x.iter().sum::<f64>() - 0.6 * dim as f64;
        Record { evaluation: Evaluation::new(vec![f], vec![g]), x, screening: false }
    };
    let (cold, warm): (Vec<f64>, Vec<f64>) = (0..REPEATS)
        .map(|seed| {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7 + seed);
            let records = (0..evaluations - batch).map(|_| record((0..dim).map(|_| rng.r#gen::<f64>()).collect())).collect();
            let mut bo = BayesianOptimizer::new(dim, evaluations + batch, batch, 1, 1).with_records(records);
            let started = Instant::now();
            let first = bo.propose(batch);
            let cold = started.elapsed().as_secs_f64();
            let mut records = bo.records().to_vec();
            records.extend(first.into_iter().map(record));
            let mut bo = bo.with_records(records);
            let started = Instant::now();
            std::hint::black_box(bo.propose(batch));
            (cold, started.elapsed().as_secs_f64())
        })
        .unzip();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    IterationCost {
        evaluations,
        dim,
        batch,
        seconds: mean(&warm),
        max_seconds: warm.iter().copied().fold(0.0, f64::max),
        cold_seconds: mean(&cold),
    }
}

/// Cost of one truth evaluation in the two-fidelity benchmark (the cheap level costs 1).
pub const TRUTH_COST: f64 = 10.0;

/// Regrets below this fraction of the truth's range over the box count as
/// converged: multi-fidelity BO matches single-fidelity BO once its regret
/// is at most the larger of single-fidelity BO's final regret and this
/// floor. Without it, runs that both found the minimum are ranked by
/// differences of 1e-9 (rounding of the GP's interpolation, not search).
pub const REGRET_FLOOR: f64 = 1e-6;

/// One seed of the two-fidelity benchmark.
#[derive(Debug, Clone, Serialize)]
pub struct MultiFidelityRun {
    pub seed: u64,
    /// Single-fidelity BO's regret after its budget of truth evaluations.
    pub single_regret: f64,
    /// The regret multi-fidelity BO has to reach: `single_regret`, or the
    /// floor of [`REGRET_FLOOR`] × the truth's range if that is larger.
    pub target_regret: f64,
    /// Single-fidelity BO's cost (truth evaluations × 10).
    pub single_cost: f64,
    /// Cost at which multi-fidelity BO first matched `single_regret` (`None`: it did not within the same cost).
    pub multi_cost_to_match: Option<f64>,
    /// (cost / single_cost), `None` as above.
    pub cost_ratio: Option<f64>,
    /// Cost at which single-fidelity BO itself first reached `target_regret`
    /// (at most `single_cost`; less when it converged early).
    pub single_cost_to_target: f64,
    /// multi_cost_to_match / single_cost_to_target: the stricter comparison,
    /// against the cost single-fidelity BO actually needed.
    pub first_reach_ratio: Option<f64>,
    /// Multi-fidelity BO's regret after the same total cost.
    pub multi_regret: f64,
    pub multi_truth_evaluations: usize,
    pub multi_cheap_evaluations: usize,
    /// Regret of the best truth evaluation against cumulative cost: [cost, regret].
    pub single_history: Vec<[f64; 2]>,
    pub multi_history: Vec<[f64; 2]>,
}

/// The two-fidelity benchmark (`catcher bench optimizer --function forrester-mf`).
#[derive(Debug, Clone, Serialize)]
pub struct MultiFidelityReport {
    pub function: MultiFidelityFunction,
    pub dim: usize,
    /// Truth evaluations of single-fidelity BO; multi-fidelity BO gets the same cost.
    pub budget: usize,
    pub cost_ratio_cheap_to_truth: String,
    pub optimum: f64,
    /// Median over the seeds of (cost multi-fidelity BO needed to reach
    /// single-fidelity BO's final regret) / (single-fidelity BO's cost); a
    /// seed that never reached it counts as +∞ (JSON `null` if the median is).
    pub median_cost_ratio: Option<f64>,
    /// The median of `first_reach_ratio` (JSON `null` if infinite).
    pub median_first_reach_ratio: Option<f64>,
    pub seeds_matched: usize,
    pub runs: Vec<MultiFidelityRun>,
}

/// Regret of the best truth evaluation against cumulative cost.
fn regret_by_cost(trace: &Trace, space: &Space, truth_cost: f64, optimum: f64) -> Vec<[f64; 2]> {
    let mut cost = 0.0;
    let mut best = f64::INFINITY;
    trace
        .0
        .iter()
        .map(|r| {
            cost += if space.multi_fidelity() { space.cost_of(&r.x) } else { truth_cost };
            if !r.screening && !r.evaluation.failed {
                best = best.min(r.evaluation.objectives[0] - optimum);
            }
            [cost, best]
        })
        .collect()
}

/// One seed: single-fidelity BO with `budget` truth evaluations, then
/// multi-fidelity BO with the same total cost.
pub fn bench_multi_fidelity_seed(function: MultiFidelityFunction, seed: u64, budget: usize) -> Result<MultiFidelityRun, OptimizeError> {
    let d = function.dim();
    let single_space = Space::continuous(d);
    let truth = AtFidelity { function, space: Space { continuous: d, choices: vec![], costs: vec![TRUTH_COST] } };
    let settings = |space: Space, budget: usize| Settings { method: Method::Bo, space, objectives: 1, budget, batch: 1, initial: None, seed, reference: None };
    let single = optimize(truth, &settings(single_space.clone(), budget), |_| {})?;
    let single_history = regret_by_cost(&single, &single_space, TRUTH_COST, function.optimum());
    let single_regret = single_history.last().map_or(f64::INFINITY, |h| h[1]);
    let single_cost = budget as f64 * TRUTH_COST;
    let space = Space { continuous: d, choices: vec![], costs: vec![1.0, TRUTH_COST] };
    let multi = optimize(AtFidelity { function, space: space.clone() }, &settings(space.clone(), single_cost as usize), |_| {})?;
    let multi_history = regret_by_cost(&multi, &space, TRUTH_COST, function.optimum());
    let target = single_regret.max(REGRET_FLOOR * function.truth_range());
    let multi_cost_to_match = multi_history.iter().find(|h| h[1] <= target).map(|h| h[0]);
    let single_cost_to_target = single_history.iter().find(|h| h[1] <= target).map_or(single_cost, |h| h[0]);
    let truth_evals = multi.0.iter().filter(|r| !r.screening).count();
    Ok(MultiFidelityRun {
        seed,
        single_regret,
        target_regret: target,
        single_cost,
        multi_cost_to_match,
        cost_ratio: multi_cost_to_match.map(|c| c / single_cost),
        single_cost_to_target,
        first_reach_ratio: multi_cost_to_match.map(|c| c / single_cost_to_target),
        multi_regret: multi_history.last().map_or(f64::INFINITY, |h| h[1]),
        multi_truth_evaluations: truth_evals,
        multi_cheap_evaluations: multi.len() - truth_evals,
        single_history,
        multi_history,
    })
}

/// Collects seeds into the report.
pub fn multi_fidelity_report(function: MultiFidelityFunction, budget: usize, runs: Vec<MultiFidelityRun>) -> MultiFidelityReport {
    let ratios: Vec<f64> = runs.iter().map(|r| r.cost_ratio.unwrap_or(f64::INFINITY)).collect();
    let m = median(&ratios);
    let first: Vec<f64> = runs.iter().map(|r| r.first_reach_ratio.unwrap_or(f64::INFINITY)).collect();
    let mf = median(&first);
    MultiFidelityReport {
        function,
        dim: function.dim(),
        budget,
        cost_ratio_cheap_to_truth: format!("1:{TRUTH_COST}"),
        optimum: function.optimum(),
        median_cost_ratio: m.is_finite().then_some(m),
        median_first_reach_ratio: mf.is_finite().then_some(mf),
        seeds_matched: runs.iter().filter(|r| r.cost_ratio.is_some()).count(),
        runs,
    }
}

/// Median of `values` (the mean of the two middle ones for an even count); NaN for none.
pub fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_of_an_even_count_is_the_mean_of_the_middle_two() {
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), 2.5);
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert!(median(&[]).is_nan());
    }
}
