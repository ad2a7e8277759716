//! `catcher study optimize STUDY.toml --budget N [--batch B] [--seed S]`.

use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressStyle};

use catcher::report::{Series, write_convergence_plot};
use catcher::study::optimizer::{OptimizeEvent, OptimizeOptions, optimize_study};
use catcher::study::runner::LoadedStudy;

use super::study::{DbArg, load, print_designs};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Study file (TOML) with design variables as `min`/`max` ranges.
    pub study: PathBuf,
    #[command(flatten)]
    pub db: DbArg,
    /// Design evaluations in all (a rerun with a larger budget continues).
    #[arg(long)]
    pub budget: Option<usize>,
    /// Designs per iteration (default: enough for every core).
    #[arg(long)]
    pub batch: Option<usize>,
    /// Random seed (default: the study file's, else 0).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads (default: all cores).
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// Directory for the convergence plot and report.json.
    #[arg(long, default_value = "optimize")]
    pub out: PathBuf,
    /// No progress bar or per-iteration lines.
    #[arg(long)]
    pub quiet: bool,
    /// Store the next batch's designs (with pending runs) and stop, instead of
    /// simulating them: run them with `study shard … --from DB`, merge, and
    /// propose again (README, "Beyond one machine").
    #[arg(long)]
    pub propose_only: bool,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let study = LoadedStudy::read(&a.study)?;
    for n in &study.notes {
        eprintln!("note: {n}");
    }
    let name = study.spec.study.name.clone();
    let options = OptimizeOptions {
        db: a.db.db.clone(),
        jobs: a.jobs,
        budget: a.budget,
        batch: a.batch,
        seed: a.seed,
        propose_only: a.propose_only,
        ..Default::default()
    };
    let (_, resolved) = catcher::study::optimizer::resolve(&study, &options)?;
    let goal = study.spec.goals()?[0];
    let levels: Vec<String> = study.spec.fidelity.iter().map(|f| format!("{} (cost {})", f.name, f.cost)).collect();
    let budget = if levels.is_empty() {
        format!("budget {} designs × {} runs", resolved.budget, study.plan.samples.len())
    } else {
        format!("budget {} cost units over fidelities {} (the last is the truth), × {} runs", resolved.budget, levels.join(", "), study.plan.samples.len())
    };
    println!(
        "optimising {name}: {} over {} design variable(s), {budget}, batch {}, seed {}",
        resolved.method,
        study.spec.design.len(),
        resolved.batch,
        resolved.seed
    );
    let multi_fidelity = !levels.is_empty();
    let bar = if a.quiet { ProgressBar::hidden() } else { ProgressBar::new(0) };
    bar.set_style(ProgressStyle::with_template("  batch [{bar:30}] {pos}/{len} runs {elapsed}").expect("valid template").progress_chars("=> "));
    let quiet = a.quiet;
    let unit = goal.metric.column();
    let mut on_event = |e: OptimizeEvent| match e {
        OptimizeEvent::Runs(done, todo) => {
            bar.set_length(todo as u64);
            bar.set_position(done as u64);
        }
        OptimizeEvent::Iteration(r) => {
            if !quiet {
                let best = r.best.map_or("none feasible yet".to_string(), |b| format!("best feasible {unit} {b:.4}"));
                let hv = r.hypervolume.map_or(String::new(), |h| format!(", hypervolume {h:.4}"));
                let line = if multi_fidelity {
                    format!("  iteration {:>3}: {} evaluations, cost {:.1}/{}, {} feasible at the truth, {best}{hv}", r.iteration, r.evaluations, r.cost, r.budget, r.feasible)
                } else {
                    format!("  iteration {:>3}: {}/{} evaluations, {} feasible, {best}{hv}", r.iteration, r.evaluations, r.budget, r.feasible)
                };
                if bar.is_hidden() { println!("{line}") } else { bar.println(line) }
            }
        }
    };
    let report = match optimize_study(&study, &options, &mut on_event) {
        Err(catcher::study::StudyError::Proposed { designs, runs, .. }) => {
            bar.finish_and_clear();
            let db = a.db.db.display();
            let file = a.study.display();
            println!("proposed {designs} design(s): {runs} run(s) pending in {db}");
            println!("  run them in N shards:  catcher study shard {file} --index I --of N --db shard-I.db --from {db}");
            println!("  (or on Slurm:          catcher study slurm {file} --array N --from {db})");
            println!("  merge them:            catcher study merge --into {db} shard-*.db");
            println!("  then propose again:    catcher study optimize {file} --db {db} --propose-only");
            return Ok(());
        }
        r => r?,
    };
    bar.finish_and_clear();
    println!(
        "{}: {} evaluations ({} from the store, {} runs simulated now, {} failed) in {:.1} s",
        report.study, report.evaluations, report.reused, report.simulated_runs, report.failed_evaluations, report.wall_time_s
    );
    let l = load(&a.db.db, &name)?;
    println!("  best designs:");
    print_designs(&l, 5);
    if let Some(p) = l.objective_front() {
        println!("  Pareto front ({} vs {}): {} designs; `catcher pareto {name}` lists them", p.x.0.column(), p.y.0.column(), p.entries.iter().filter(|e| e.on_front).count());
    }
    std::fs::create_dir_all(&a.out)?;
    std::fs::write(a.out.join("report.json"), serde_json::to_string_pretty(&report)?)?;
    let plotted = match &report.hypervolume_history {
        Some(hv) => {
            let v: Vec<Option<f64>> = hv.iter().map(|h| Some(*h)).collect();
            write_convergence_plot(&a.out, &format!("{name}: hypervolume"), "hypervolume (log10 life × objective 2)", &[Series { name: resolved.method, values: &v }], false)
        }
        None => write_convergence_plot(
            &a.out,
            &format!("{name}: best feasible {}", report.first_objective),
            &report.first_objective,
            &[Series { name: resolved.method, values: &report.best_history }],
            goal.metric.is_life(),
        ),
    };
    match plotted {
        Ok(files) => println!("  convergence plot: {}", files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>().join(", ")),
        Err(e) => println!("  no convergence plot: {e}"),
    }
    Ok(())
}
