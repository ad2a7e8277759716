//! The optimiser on standard test functions with known optima (issue #6):
//! Branin, Hartmann-6, ZDT1 (two objectives), Gramacy's constrained problem;
//! random search with the same budget as the baseline; failures; determinism.

use argmin::core::{CostFunction, Error};
use rayon::prelude::*;

use catcher::optim::benchmark::{BenchReport, bench_seed};
use catcher::optim::test_functions::ZDT1_REFERENCE;
use catcher::optim::space::Space;
use catcher::optim::{Evaluation, Method, Settings, TestFunction, optimize};

fn regrets(r: &BenchReport) -> Vec<f64> {
    r.runs.iter().map(|run| run.regret.unwrap_or(f64::INFINITY)).collect()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// One seed per rayon task: the seeds are independent.
fn bench_parallel(f: TestFunction, m: Method, seeds: u64, budget: usize) -> BenchReport {
    let runs = (0..seeds).into_par_iter().map(|s| bench_seed(f, m, s, budget, 1).unwrap()).collect();
    BenchReport { function: f, method: m, dim: f.dim(), budget, batch: 1, optimum: f.optimum(), runs }
}

#[test]
fn branin_regret_below_0_01_in_50_evaluations_for_8_of_10_seeds_and_random_search_is_clearly_worse() {
    let bo = bench_parallel(TestFunction::Branin, Method::Bo, 10, 50);
    let hits = regrets(&bo).iter().filter(|r| **r < 0.01).count();
    assert!(hits >= 8, "regrets {:?}", regrets(&bo));
    let random = bench_parallel(TestFunction::Branin, Method::Random, 10, 50);
    let random_hits = regrets(&random).iter().filter(|r| **r < 0.01).count();
    assert!(random_hits <= 2, "random search reached 0.01 in {random_hits} seeds");
    assert!(median(regrets(&random)) > 10.0 * median(regrets(&bo)), "bo {:?} random {:?}", regrets(&bo), regrets(&random));
    for run in &bo.runs {
        assert_eq!(run.evaluations, 50);
        assert_eq!(run.history.len(), 50);
        let h: Vec<f64> = run.history.iter().flatten().copied().collect();
        assert!(h.windows(2).all(|w| w[1] <= w[0]), "best-so-far never rises");
    }
}

#[test]
fn hartmann6_regret_below_0_5_in_100_evaluations_for_most_seeds() {
    let bo = bench_parallel(TestFunction::Hartmann6, Method::Bo, 5, 100);
    let hits = regrets(&bo).iter().filter(|r| **r < 0.5).count();
    assert!(hits >= 3, "regrets {:?}", regrets(&bo));
    let random = bench_parallel(TestFunction::Hartmann6, Method::Random, 5, 100);
    assert!(median(regrets(&random)) > 0.5 && median(regrets(&random)) > 5.0 * median(regrets(&bo)), "bo {:?} random {:?}", regrets(&bo), regrets(&random));
}

#[test]
fn zdt1_hypervolume_within_5_percent_of_the_true_fronts_in_100_evaluations() {
    let hv_star = TestFunction::Zdt1.optimum();
    let bo = bench_parallel(TestFunction::Zdt1, Method::Bo, 3, 100);
    for run in &bo.runs {
        let hv = run.best.unwrap();
        assert!(hv >= 0.95 * hv_star && hv <= hv_star + 1e-9, "seed {}: hypervolume {hv} vs {hv_star}", run.seed);
    }
    let random = bench_parallel(TestFunction::Zdt1, Method::Random, 3, 100);
    assert!(median(regrets(&random)) > 3.0 * median(regrets(&bo)), "bo {:?} random {:?}", regrets(&bo), regrets(&random));
    assert_eq!(ZDT1_REFERENCE, [11.0, 11.0]);
}

#[test]
fn constrained_problem_ends_feasible_near_its_optimum() {
    let bo = bench_parallel(TestFunction::GramacyConstrained, Method::Bo, 5, 40);
    for run in &bo.runs {
        let best = run.best.expect("a feasible point was found");
        let e = TestFunction::GramacyConstrained;
        assert!(best >= e.optimum() - 1e-3, "below the constrained optimum means infeasible: {best}");
    }
    // Nearly every seed gets close to the constrained optimum 0.5998.
    assert!(regrets(&bo).iter().filter(|r| **r < 0.05).count() >= 4, "{:?}", regrets(&bo));
}

#[test]
fn argmin_nelder_mead_and_particle_swarm_run_through_the_same_driver() {
    let nm = bench_parallel(TestFunction::Branin, Method::NelderMead, 4, 60);
    assert!(median(regrets(&nm)) < 0.01, "{:?}", regrets(&nm));
    let pso = bench_parallel(TestFunction::Branin, Method::Pso, 2, 60);
    for run in &pso.runs {
        assert_eq!(run.evaluations, 60);
        assert!(run.best.is_some());
    }
    let e = catcher::optim::optimize(TestFunction::Zdt1, &Settings { method: Method::NelderMead, space: Space::continuous(6), objectives: 2, budget: 5, batch: 1, initial: None, seed: 0, reference: None }, |_| {});
    assert!(e.unwrap_err().to_string().contains("one objective"));
}

/// Branin whose simulation "diverges" (fails) on the right third of the box.
struct FailingBranin;
impl CostFunction for FailingBranin {
    type Param = Vec<f64>;
    type Output = Evaluation;
    fn cost(&self, u: &Vec<f64>) -> Result<Evaluation, Error> {
        Ok(if u[0] > 0.67 { Evaluation::failure() } else { TestFunction::Branin.evaluate(u) })
    }
}

#[test]
fn failed_evaluations_are_infeasible_and_never_stop_the_search() {
    let settings = Settings { method: Method::Bo, space: Space::continuous(2), objectives: 1, budget: 30, batch: 2, initial: None, seed: 4, reference: None };
    let trace = optimize(FailingBranin, &settings, |_| {}).unwrap();
    assert_eq!(trace.len(), 30);
    let failed = trace.0.iter().filter(|r| r.evaluation.failed).count();
    assert!(failed >= 1, "the initial design samples the failing region");
    let best = trace.best().unwrap();
    assert!(best.x[0] <= 0.67);
    // Two Branin minima lie outside the failing region: one of them is found.
    assert!(best.evaluation.objectives[0] < 0.397887 + 0.05, "{:?}", best);
    // Failures steer the search away: later proposals fail less than the initial design.
    let late = trace.0[15..].iter().filter(|r| r.evaluation.failed).count();
    assert!(late <= 3, "{late} failures in the last 15");
}

#[test]
fn same_seed_same_points_and_a_shorter_budget_is_a_prefix() {
    let run = |budget: usize, seed: u64| {
        let s = Settings { method: Method::Bo, space: Space::continuous(2), objectives: 1, budget, batch: 3, initial: Some(6), seed, reference: None };
        optimize(TestFunction::Branin, &s, |_| {}).unwrap()
    };
    let (a, b, long) = (run(15, 1), run(15, 1), run(24, 1));
    assert_eq!(a, b);
    assert_eq!(&long.0[..15], &a.0[..], "resuming with a larger budget continues the same sequence");
    assert_ne!(run(15, 2).0[..6], a.0[..6], "another seed, another initial design");
}

#[test]
fn multi_fidelity_cost_accounting_and_only_truth_evaluations_count_as_found() {
    use catcher::optim::test_functions::{AtFidelity, MultiFidelityFunction};
    let space = Space { continuous: 1, choices: vec![], costs: vec![1.0, 10.0] };
    for budget in [37, 60] {
        let s = Settings { method: Method::Bo, space: space.clone(), objectives: 1, budget, batch: 2, initial: None, seed: 3, reference: None };
        let trace = optimize(AtFidelity { function: MultiFidelityFunction::ForresterMf, space: space.clone() }, &s, |_| {}).unwrap();
        let cost: f64 = trace.0.iter().map(|r| space.cost_of(&r.x)).sum();
        // The run ends at the first point the budget cannot pay for (a shorter
        // run stays a prefix of a longer one): what is left is less than the
        // dearest proposal, a truth point with its cheap run (11).
        assert!(cost <= budget as f64 && cost > budget as f64 - 11.0, "budget {budget}: spent {cost}");
        assert!(trace.0.iter().all(|r| r.screening == space.screening(&r.x)));
        assert!(trace.0.iter().any(|r| r.screening) && trace.0.iter().any(|r| !r.screening), "both levels used");
        // The best is the best truth evaluation, never a (lower, biased) cheap one.
        let best = trace.best().unwrap();
        assert!(!best.screening);
        let truth_min = trace.0.iter().filter(|r| !r.screening).map(|r| r.evaluation.objectives[0]).fold(f64::INFINITY, f64::min);
        assert_eq!(best.evaluation.objectives[0], truth_min);
        assert_eq!(trace.best_history().last().copied().flatten(), Some(truth_min));
        let cheap_min = trace.0.iter().filter(|r| r.screening).map(|r| r.evaluation.objectives[0]).fold(f64::INFINITY, f64::min);
        assert!(cheap_min < truth_min, "Forrester's cheap level lies below the truth: the test can tell them apart");
        // The design stays nested: every truth point has also run at the cheap level, and no point runs twice at a level.
        let at = |r: &catcher::optim::evaluation::Record| (space.surrogate_input(&r.x), r.screening);
        for r in trace.0.iter().filter(|r| !r.screening) {
            let s = space.surrogate_input(&r.x);
            assert!(trace.0.iter().any(|c| c.screening && space.surrogate_input(&c.x) == s), "budget {budget}: truth at {s:?} without its cheap run");
        }
        let points: Vec<_> = trace.0.iter().map(at).collect();
        for (i, p) in points.iter().enumerate() {
            assert!(!points[..i].contains(p), "budget {budget}: {p:?} ran twice");
        }
    }
    // Other methods refuse fidelity levels; Nelder–Mead refuses a categorical variable.
    let s = Settings { method: Method::Random, space: space.clone(), objectives: 1, budget: 30, batch: 1, initial: None, seed: 0, reference: None };
    assert!(optimize(AtFidelity { function: MultiFidelityFunction::ForresterMf, space: space.clone() }, &s, |_| {}).is_err());
    let cat = Space { continuous: 1, choices: vec![vec![true], vec![false]], costs: vec![] };
    let s = Settings { method: Method::NelderMead, space: cat, objectives: 1, budget: 30, batch: 1, initial: None, seed: 0, reference: None };
    let e = optimize(TestFunction::Branin, &s, |_| {}).unwrap_err().to_string();
    assert!(e.contains("categorical"), "{e}");
}

/// The two-fidelity benchmark of issue #19 at the budgets where single-fidelity
/// BO has converged (to the regret floor) in every seed: multi-fidelity BO
/// needs at most half its cost, median over 10 seeds, on Forrester's pair and
/// on Branin with Kandasamy's low fidelity (docs/validation.md, "Design search v2").
#[test]
fn multi_fidelity_bo_matches_converged_single_fidelity_bo_at_under_half_the_cost() {
    use catcher::optim::benchmark::{bench_multi_fidelity_seed, multi_fidelity_report};
    use catcher::optim::test_functions::MultiFidelityFunction;
    for (f, budget) in [(MultiFidelityFunction::ForresterMf, 20), (MultiFidelityFunction::BraninMf, 20)] {
        let runs = (0..10u64).into_par_iter().map(|s| bench_multi_fidelity_seed(f, s, budget).unwrap()).collect();
        let report = multi_fidelity_report(f, budget, runs);
        let ratios: Vec<Option<f64>> = report.runs.iter().map(|r| r.cost_ratio).collect();
        assert_eq!(report.seeds_matched, 10, "{}: {ratios:?}", f.name());
        let m = report.median_cost_ratio.unwrap();
        assert!(m <= 0.5, "{}: median cost ratio {m}, {ratios:?}", f.name());
    }
}

/// A mixed two-fidelity problem for the initial design: choice 0 has no
/// continuous variables (a constant, poor), choice 1 varies u0 (good), choice
/// 2 varies u1 (poor); the cheap level is the truth scaled and shifted.
struct MixedPair {
    space: Space,
}
impl CostFunction for MixedPair {
    type Param = Vec<f64>;
    type Output = Evaluation;
    fn cost(&self, x: &Vec<f64>) -> Result<Evaluation, Error> {
        let p = self.space.decode(x);
        let truth = match p.choice {
            Some(0) => 8.0,
            Some(1) => 1.0 + (p.u[0] - 0.3).powi(2),
            _ => 5.0 + (p.u[1] - 0.6).powi(2),
        };
        Ok(Evaluation::new(vec![if p.level == 0 { 0.8 * truth + 0.5 } else { truth }], vec![]))
    }
}

/// The initial design over a categorical variable (docs/validation.md,
/// "Design search v2"): the cheap level is stratified by choice (a choice
/// without continuous variables runs once, the others in proportion to their
/// active variables plus one), and the truth runs where the cheap level
/// ranked best: at its best point first, then only among the better half.
#[test]
fn a_categorical_initial_design_runs_each_choice_in_proportion_and_confirms_the_cheap_leaders() {
    let space = Space { continuous: 2, choices: vec![vec![false, false], vec![true, false], vec![false, true]], costs: vec![1.0, 5.0] };
    for seed in 0..4 {
        let s = Settings { method: Method::Bo, space: space.clone(), objectives: 1, budget: 30, batch: 2, initial: None, seed, reference: None };
        let trace = optimize(MixedPair { space: space.clone() }, &s, |_| {}).unwrap();
        // 2d + 2 = 8 cheap points (the choice counts as one input), then a quarter of them (2) at the truth.
        let (cheap, truth) = (&trace.0[..8], &trace.0[8..10]);
        assert!(cheap.iter().all(|r| r.screening) && truth.iter().all(|r| !r.screening), "seed {seed}");
        let count = |c: usize| cheap.iter().filter(|r| space.decode(&r.x).choice == Some(c)).count();
        assert_eq!((count(0), count(1), count(2)), (1, 4, 3), "seed {seed}: one constant point, the rest shared 2 : 2 (largest remainder)");
        // Each choice's active variable is a Latin hypercube: one point per stratum.
        for (c, j, n) in [(1usize, 0usize, 4usize), (2, 1, 3)] {
            let mut strata: Vec<usize> = cheap.iter().filter(|r| space.decode(&r.x).choice == Some(c)).map(|r| (space.decode(&r.x).u[j] * n as f64) as usize).collect();
            strata.sort();
            assert_eq!(strata, (0..n).collect::<Vec<_>>(), "seed {seed}, choice {c}");
        }
        let mut order: Vec<usize> = (0..8).collect();
        order.sort_by(|&a, &b| cheap[a].evaluation.objectives[0].total_cmp(&cheap[b].evaluation.objectives[0]));
        let same = |a: &[f64], b: &[f64]| space.surrogate_input(a) == space.surrogate_input(b);
        assert!(same(&truth[0].x, &cheap[order[0]].x), "seed {seed}: the first truth point is the cheap level's best");
        for t in truth {
            assert!(order[..4].iter().any(|&i| same(&t.x, &cheap[i].x)), "seed {seed}: a truth point outside the cheap level's better half");
        }
    }
}
