//! `catcher bench optimizer --function F --seeds N --budget B [--method M] [--json]`:
//! the optimiser on a standard test function, seed by seed.

use catcher::optim::benchmark::{bench, iteration_cost};
use catcher::optim::{Method, TestFunction};

use super::UsageError;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Test function: branin, hartmann6, zdt1 (two objectives), gramacy (constrained),
    /// or the two-fidelity forrester-mf, branin-mf and branin-mf-perdikaris (multi- against single-fidelity BO,
    /// cost ratio 1:10; `--budget` is then single-fidelity BO's truth evaluations, default 10 and 20 for Branin).
    #[arg(long, required_unless_present = "iteration_cost")]
    pub function: Option<String>,
    /// Instead: time one Bayesian-optimisation iteration (fit + acquisition) after
    /// this many evaluations in `--dim` dimensions with one constraint.
    #[arg(long, value_name = "EVALUATIONS")]
    pub iteration_cost: Option<usize>,
    /// Dimensions for --iteration-cost.
    #[arg(long, default_value_t = 4)]
    pub dim: usize,
    /// Number of seeds (0, 1, …).
    #[arg(long, default_value_t = 10)]
    pub seeds: u64,
    /// Evaluations per seed (default 50).
    #[arg(long)]
    pub budget: Option<usize>,
    /// Points per iteration.
    #[arg(long, default_value_t = 1)]
    pub batch: usize,
    /// bo, nelder-mead, pso or random.
    #[arg(long, default_value = "bo")]
    pub method: String,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    if let Some(n) = a.iteration_cost {
        if n < a.batch + 2 || a.dim == 0 || a.batch == 0 {
            return Err(UsageError(format!(
                "--iteration-cost needs --dim, --batch ≥ 1 and at least batch + 2 evaluations (got {n} evaluations, dim {}, batch {})",
                a.dim, a.batch
            ))
            .into());
        }
        let c = iteration_cost(n, a.dim, a.batch);
        if a.json {
            println!("{}", serde_json::to_string_pretty(&c)?);
        } else {
            println!("one BO iteration (GP fits + acquisition, batch {}) after {} evaluations in {} dimensions, 1 constraint: {:.3} s mean, {:.3} s slowest of 5 data sets (first, cold iteration: {:.3} s mean)", c.batch, c.evaluations, c.dim, c.seconds, c.max_seconds, c.cold_seconds);
        }
        return Ok(());
    }
    let name = a.function.clone().unwrap_or_default();
    if let Some(f) = catcher::optim::test_functions::MultiFidelityFunction::parse(&name) {
        return multi_fidelity(f, &a);
    }
    let function = TestFunction::parse(&name).ok_or_else(|| {
        let names: Vec<&str> = TestFunction::NAMES.iter().chain(&catcher::optim::test_functions::MultiFidelityFunction::NAMES).copied().collect();
        UsageError(format!("--function: unknown test function '{name}', expected one of {}", names.join(", ")))
    })?;
    let method = Method::parse(&a.method)
        .ok_or_else(|| UsageError(format!("--method: unknown method '{}', expected one of {}", a.method, Method::NAMES.join(", "))))?;
    let budget = a.budget.unwrap_or(50);
    if budget == 0 || a.seeds == 0 || a.batch == 0 {
        return Err(UsageError("--budget, --seeds and --batch must be ≥ 1".into()).into());
    }
    let report = bench(function, method, a.seeds, budget, a.batch).map_err(|e| UsageError(e.to_string()))?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    let what = if function.objectives() == 2 { "hypervolume" } else { "best" };
    println!("{} ({}-D) by {}, budget {}, batch {}; optimum {}", function.name(), report.dim, method.name(), budget, a.batch, report.optimum);
    println!("{:>5} {:>12} {:>10} {:>6} {:>10}", "seed", what, "regret", "evals", "s/iter");
    for r in &report.runs {
        let f = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.6}"));
        println!("{:>5} {:>12} {:>10} {:>6} {:>10.4}", r.seed, f(r.best), f(r.regret), r.evaluations, r.seconds_per_iteration);
    }
    let regrets: Vec<f64> = report.runs.iter().map(|r| r.regret.unwrap_or(f64::INFINITY)).collect();
    println!("median regret {:.6}", catcher::optim::benchmark::median(&regrets));
    Ok(())
}

/// Multi-fidelity BO against single-fidelity BO at equal cost, seeds in parallel.
fn multi_fidelity(f: catcher::optim::test_functions::MultiFidelityFunction, a: &Args) -> anyhow::Result<()> {
    use catcher::optim::benchmark::{bench_multi_fidelity_seed, multi_fidelity_report};
    use catcher::optim::test_functions::MultiFidelityFunction;
    use rayon::prelude::*;
    let budget = a.budget.unwrap_or(match f {
        MultiFidelityFunction::ForresterMf => 10,
        MultiFidelityFunction::BraninMf | MultiFidelityFunction::BraninMfPerdikaris => 20,
    });
    if budget < 2 || a.seeds == 0 {
        return Err(UsageError(format!("--budget must be ≥ 2 and --seeds ≥ 1 (got {budget} and {})", a.seeds)).into());
    }
    if a.method != "bo" || a.batch != 1 {
        return Err(UsageError("--method and --batch: the two-fidelity benchmark compares bo with batch 1".into()).into());
    }
    let started = std::time::Instant::now();
    let runs = (0..a.seeds).into_par_iter().map(|s| bench_multi_fidelity_seed(f, s, budget)).collect::<Result<Vec<_>, _>>().map_err(|e| UsageError(e.to_string()))?;
    let report = multi_fidelity_report(f, budget, runs);
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    println!(
        "{} ({}-D): single-fidelity BO, {budget} truth evaluations (cost {}), against multi-fidelity BO with the same cost; cheap:truth cost {}",
        f.name(),
        report.dim,
        budget as f64 * catcher::optim::benchmark::TRUTH_COST,
        report.cost_ratio_cheap_to_truth
    );
    println!(
        "{:>5} {:>12} {:>12} {:>12} {:>10} {:>8} {:>8} {:>11} {:>6} {:>6}",
        "seed", "SF regret", "target", "MF regret", "cost ratio", "MF cost", "SF reach", "first-reach", "truth", "cheap"
    );
    let ratio = |v: Option<f64>| v.map_or("never".to_string(), |v| format!("{v:.3}"));
    for r in &report.runs {
        let cost = r.multi_cost_to_match.map_or("-".to_string(), |v| format!("{v:.0}"));
        println!(
            "{:>5} {:>12.3e} {:>12.3e} {:>12.3e} {:>10} {:>8} {:>8.0} {:>11} {:>6} {:>6}",
            r.seed,
            r.single_regret,
            r.target_regret,
            r.multi_regret,
            ratio(r.cost_ratio),
            cost,
            r.single_cost_to_target,
            ratio(r.first_reach_ratio),
            r.multi_truth_evaluations,
            r.multi_cheap_evaluations
        );
    }
    let m = report.median_cost_ratio.map_or("∞ (most seeds never matched)".to_string(), |v| format!("{v:.3}"));
    let first = report.median_first_reach_ratio.map_or("∞".to_string(), |v| format!("{v:.3}"));
    println!(
        "median cost ratio {m} ({} of {} seeds matched single-fidelity BO's final regret, floored at {:e} of the truth's range); against the cost single-fidelity BO needed to reach it: {first}; {:.1} s",
        report.seeds_matched,
        report.runs.len(),
        catcher::optim::benchmark::REGRET_FLOOR,
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
