//! `catcher bench optimizer --function F --seeds N --budget B [--method M] [--json]`:
//! the optimiser on a standard test function, seed by seed.

use catcher::optim::benchmark::{bench, iteration_cost};
use catcher::optim::{Method, TestFunction};

use super::UsageError;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Test function: branin, hartmann6, zdt1 (two objectives) or gramacy (constrained).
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
    /// Evaluations per seed.
    #[arg(long, default_value_t = 50)]
    pub budget: usize,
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
    let name = a.function.unwrap_or_default();
    let function = TestFunction::parse(&name).ok_or_else(|| {
        UsageError(format!("--function: unknown test function '{name}', expected one of {}", TestFunction::NAMES.join(", ")))
    })?;
    let method = Method::parse(&a.method)
        .ok_or_else(|| UsageError(format!("--method: unknown method '{}', expected one of {}", a.method, Method::NAMES.join(", "))))?;
    if a.budget == 0 || a.seeds == 0 || a.batch == 0 {
        return Err(UsageError("--budget, --seeds and --batch must be ≥ 1".into()).into());
    }
    let report = bench(function, method, a.seeds, a.budget, a.batch).map_err(|e| UsageError(e.to_string()))?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    let what = if function.objectives() == 2 { "hypervolume" } else { "best" };
    println!("{} ({}-D) by {}, budget {}, batch {}; optimum {}", function.name(), report.dim, method.name(), a.budget, a.batch, report.optimum);
    println!("{:>5} {:>12} {:>10} {:>6} {:>10}", "seed", what, "regret", "evals", "s/iter");
    for r in &report.runs {
        let f = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.6}"));
        println!("{:>5} {:>12} {:>10} {:>6} {:>10.4}", r.seed, f(r.best), f(r.regret), r.evaluations, r.seconds_per_iteration);
    }
    let regrets: Vec<f64> = report.runs.iter().map(|r| r.regret.unwrap_or(f64::INFINITY)).collect();
    println!("median regret {:.6}", catcher::optim::benchmark::median(&regrets));
    Ok(())
}
