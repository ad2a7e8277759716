//! `catcher study run|list|show|delete`, `catcher pareto`, `catcher map`.

use catcher::study::expand::{Assignment, Value};
use std::path::PathBuf;

use anyhow::Context;
use clap::Subcommand;
use indicatif::{ProgressBar, ProgressStyle};

use catcher::report::{write_map_plots, write_pareto_plot};
use catcher::study::metrics::Metric;
use catcher::study::runner::{LoadedStudy, RunOptions, run_study};
use catcher::study::store::{RunRow, Store, blocking};
use catcher::study::view::{StudyView, map_csv};


#[derive(clap::Args, Debug)]
pub struct DbArg {
    /// Study database (SQLite file; created if missing).
    #[arg(long, default_value = "catcher.db")]
    pub db: PathBuf,
}

#[derive(Subcommand, Debug)]
pub enum StudyCommand {
    /// Run (or resume) a study: every design × uncertain sample, on all cores.
    Run {
        /// Study file (TOML).
        study: PathBuf,
        #[command(flatten)]
        db: DbArg,
        /// Worker threads (default: all cores).
        #[arg(long, default_value_t = 0)]
        jobs: usize,
        /// Also rerun runs that failed before.
        #[arg(long)]
        retry_failed: bool,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Let an optimiser choose the design points (the study's [optimizer] section):
    /// `--budget` design evaluations in batches of `--batch`, stored and resumable.
    Optimize(super::optimize::Args),
    /// List the studies in the database.
    List {
        #[command(flatten)]
        db: DbArg,
    },
    /// Status counts, best designs and constraint violations of a study.
    Show {
        name: String,
        #[command(flatten)]
        db: DbArg,
        /// How many designs to list.
        #[arg(long, default_value_t = 10)]
        top: usize,
        #[arg(long)]
        json: bool,
        /// Fidelity level to show in a multi-fidelity study (default: the truth; `all`: every level).
        #[arg(long)]
        fidelity: Option<String>,
    },
    /// Run one slice of a study's runs into its own store (a Slurm array task).
    Shard(super::scale_out::ShardArgs),
    /// Merge shard stores into one; reports missing runs (exit 3 if any).
    Merge(super::scale_out::MergeArgs),
    /// Write a Slurm array job (one shard per task), its merge job and a submit helper.
    Slurm(super::scale_out::SlurmArgs),
    /// Write a study into Optuna's storage (SQLite) for optuna-dashboard and optuna.load_study.
    ExportOptuna(super::scale_out::ExportOptunaArgs),
    /// Delete a study and its runs.
    Delete {
        name: String,
        #[command(flatten)]
        db: DbArg,
    },
}

pub(super) fn load(db: &std::path::Path, name: &str) -> anyhow::Result<StudyView> {
    Ok(StudyView::load(db, name)?)
}

fn fmt(v: Option<f64>) -> String {
    v.map_or("–".into(), |v| if v.abs() >= 1e4 || (v != 0.0 && v.abs() < 1e-3) { format!("{v:.3e}") } else { format!("{v:.4}") })
}

pub(super) fn print_designs(l: &StudyView, top: usize) {
    let params = Assignment::union_keys(l.designs.iter().map(|d| &d.parameters));
    let mut shown: Vec<Metric> = l.spec.goals().unwrap_or_default().iter().map(|g| g.metric).collect();
    for c in l.spec.limits().unwrap_or_default() {
        if !shown.contains(&c.metric) {
            shown.push(c.metric);
        }
    }
    if shown.is_empty() {
        shown = vec![Metric::PeakContactForceN, Metric::MaxDeflectionRatio];
    }
    let header: Vec<String> = std::iter::once("design".to_string())
        .chain(params.iter().cloned())
        .chain(shown.iter().map(|m| m.column().to_string()))
        .chain(["feasible".to_string()])
        .collect();
    println!("  {}", header.join("  "));
    for d in l.best_first().into_iter().take(top) {
        let mut row = vec![format!("{:>6}", d.design_index)];
        row.extend(params.iter().map(|p| match d.parameters.value(p) {
            Some(Value::Number(v)) => fmt(Some(*v)),
            Some(Value::Choice(c)) => c.clone(),
            None => "–".into(),
        }));
        row.extend(shown.iter().map(|&m| fmt(d.metrics.get(m))));
        row.push(if d.feasible { "yes".into() } else { format!("no: {}", d.violations.join("; ")) });
        println!("  {}", row.join("  "));
    }
    print_best_per_choice(l, &shown);
}

/// Each choice's best design, for a study with a categorical variable.
fn print_best_per_choice(l: &StudyView, shown: &[Metric]) {
    let Some((path, best)) = l.best_per_choice() else { return };
    println!("  best per {path}:");
    let width = best.iter().map(|(c, _)| c.len()).max().unwrap_or(0);
    for (c, d) in best {
        match d {
            Some(d) => {
                let values: Vec<String> = shown.iter().map(|&m| format!("{} {}", m.column(), fmt(d.metrics.get(m)))).collect();
                let verdict = if d.feasible { "feasible".to_string() } else { format!("infeasible: {}", d.violations.join("; ")) };
                let level = d.parameters.fidelity().map(|f| format!(" ({f})")).unwrap_or_default();
                println!("    {c:<width$}  design {:>4}{level}  {}  {verdict}", d.design_index, values.join("  "));
            }
            None if l.all_runs.iter().any(|r| r.design.choice(&path) == Some(c.as_str())) => {
                println!("    {c:<width$}  only screened at a cheaper level (`--fidelity all` shows it)")
            }
            None => println!("    {c:<width$}  not evaluated"),
        }
    }
}

pub fn run(cmd: StudyCommand) -> anyhow::Result<()> {
    match cmd {
        StudyCommand::Run { study, db, jobs, retry_failed, quiet } => {
            let loaded = LoadedStudy::read(&study)?;
            for n in &loaded.notes {
                eprintln!("note: {n}");
            }
            let name = loaded.spec.study.name.clone();
            let bar = if quiet { ProgressBar::hidden() } else { ProgressBar::new(0) };
            bar.set_style(
                ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} runs, {elapsed_precise} eta {eta}")
                    .expect("valid template")
                    .progress_chars("=> "),
            );
            bar.set_message(format!("study {name}"));
            let progress = |done: usize, todo: usize| {
                bar.set_length(todo as u64);
                bar.set_position(done as u64);
            };
            let options = RunOptions { db: db.db.clone(), jobs, retry_failed, ..Default::default() };
            let report = run_study(&loaded, &options, &progress)?;
            bar.finish_and_clear();
            println!(
                "study {}: {} runs ({} designs × {} samples); {} already done, {} simulated now ({} failed) in {:.1} s",
                report.study,
                report.total_runs,
                loaded.plan.designs.len(),
                loaded.plan.samples.len(),
                report.already_done,
                report.simulated,
                report.failed,
                report.wall_time_s
            );
            let l = load(&db.db, &name)?;
            let feasible = l.designs.iter().filter(|d| d.feasible).count();
            println!("  {} of {} designs feasible; results in {}", feasible, l.designs.len(), db.db.display());
            print_designs(&l, 5);
            if let Some(p) = l.objective_front() {
                println!("  Pareto front ({} vs {}): {} designs", p.x.0.column(), p.y.0.column(), p.entries.iter().filter(|e| e.on_front).count());
            }
            print_failures(&l.runs, 5);
            if !report.complete && report.held_elsewhere > 0 {
                println!(
                    "  {} runs are being simulated by another process ({}); its results land in the same database",
                    report.held_elsewhere,
                    report.other_owner.as_deref().unwrap_or("?")
                );
                return Ok(());
            }
            if !report.complete {
                anyhow::bail!("study {} is not complete; rerun to resume", report.study);
            }
            Ok(())
        }
        StudyCommand::Optimize(a) => super::optimize::run(a),
        StudyCommand::Shard(a) => super::scale_out::shard(a),
        StudyCommand::Merge(a) => super::scale_out::merge_cmd(a),
        StudyCommand::Slurm(a) => super::scale_out::slurm(a),
        StudyCommand::ExportOptuna(a) => super::scale_out::export(a),
        StudyCommand::List { db } => {
            if !db.db.exists() {
                println!("no studies ({} does not exist)", db.db.display());
                return Ok(());
            }
            let rows = blocking(async { Store::open_existing(&db.db).await?.studies().await })?;
            if rows.is_empty() {
                println!("no studies in {}", db.db.display());
            }
            for s in rows {
                println!(
                    "{:<24} created {}  {}  done {} failed {} pending {} running {}",
                    s.name,
                    s.created_at,
                    s.finished_at.as_ref().map_or("unfinished".to_string(), |f| format!("finished {f}")),
                    s.done,
                    s.failed,
                    s.pending,
                    s.running
                );
            }
            Ok(())
        }
        StudyCommand::Show { name, db, top, json, fidelity } => {
            let mut l = load(&db.db, &name)?;
            l.select_fidelity(fidelity.as_deref())?;
            if json {
                println!("{}", serde_json::to_string_pretty(&l.show_json(top))?);
                return Ok(());
            }
            println!("study {} (created {}, code {})", l.row.name, l.row.created_at, l.row.code_version);
            if !l.spec.study.description.is_empty() {
                println!("  {}", l.spec.study.description);
            }
            println!("  runs: {} done, {} failed, {} pending, {} running", l.row.done, l.row.failed, l.row.pending, l.row.running);
            let feasible = l.designs.iter().filter(|d| d.feasible).count();
            println!("  designs: {} ({} feasible), robust aggregate: {:?}", l.designs.len(), feasible, l.spec.aggregate.robust);
            print_designs(&l, top);
            print_failures(&l.runs, top);
            Ok(())
        }
        StudyCommand::Delete { name, db } => {
            let deleted = blocking(async { Store::open_existing(&db.db).await?.delete(&name).await })?;
            if !deleted {
                return Err(catcher::study::StudyError::UnknownStudy(name).into());
            }
            println!("deleted study {name}");
            Ok(())
        }
    }
}

#[derive(clap::Args, Debug)]
pub struct ParetoArgs {
    /// Study name.
    pub name: String,
    #[command(flatten)]
    pub db: DbArg,
    /// Metric on the x axis (default: the study's first objective).
    #[arg(long)]
    pub x: Option<String>,
    /// Metric on the y axis (default: the study's second objective).
    #[arg(long)]
    pub y: Option<String>,
    /// Include dominated and infeasible designs.
    #[arg(long)]
    pub all: bool,
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,
    #[arg(long)]
    pub csv: bool,
    /// Also write pareto.svg and pareto.png into this directory.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Fidelity level in a multi-fidelity study (default: the truth; `all`: every level).
    #[arg(long)]
    pub fidelity: Option<String>,
}

pub fn pareto(a: ParetoArgs) -> anyhow::Result<()> {
    let mut l = load(&a.db.db, &a.name)?;
    l.select_fidelity(a.fidelity.as_deref())?;
    let p = l.pareto(a.x.as_deref(), a.y.as_deref(), ["--x", "--y"])?;
    let (x, y) = (p.x, p.y);
    if let Some(dir) = &a.plot {
        std::fs::create_dir_all(dir)?;
        for p in write_pareto_plot(dir, &a.name, &p.entries, x.0, y.0).map_err(|e| anyhow::anyhow!("{e}"))? {
            eprintln!("wrote {}", p.display());
        }
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&l.pareto_json(&p, a.all))?);
        return Ok(());
    }
    let shown: Vec<_> = p.entries.iter().filter(|e| a.all || e.on_front).collect();
    let params = Assignment::union_keys(l.designs.iter().map(|d| &d.parameters));
    let sep = if a.csv { "," } else { "  " };
    let mut header = vec!["design".to_string()];
    header.extend(params.iter().cloned());
    header.extend([x.0.column().to_string(), y.0.column().to_string(), "feasible".into(), "rank".into(), "on_front".into()]);
    println!("{}", header.join(sep));
    for e in shown {
        let mut row = vec![e.design.design_index.to_string()];
        row.extend(params.iter().map(|p| e.design.parameters.value(p).map_or(String::new(), |v| v.to_string())));
        row.extend([
            e.x.map_or(String::new(), |v| format!("{v}")),
            e.y.map_or(String::new(), |v| format!("{v}")),
            e.design.feasible.to_string(),
            e.rank.map_or(String::new(), |r| r.to_string()),
            e.on_front.to_string(),
        ]);
        println!("{}", row.join(sep));
    }
    Ok(())
}

#[derive(clap::Args, Debug)]
pub struct MapArgs {
    /// Study name.
    pub name: String,
    #[command(flatten)]
    pub db: DbArg,
    /// Parameter (design or uncertain path) on the x axis.
    #[arg(long)]
    pub x: String,
    /// Parameter on the y axis.
    #[arg(long)]
    pub y: String,
    /// Output directory.
    #[arg(long, default_value = "map")]
    pub out: PathBuf,
    /// Fidelity level in a multi-fidelity study (default: the truth; `all`: every level).
    #[arg(long)]
    pub fidelity: Option<String>,
}

pub fn map(a: MapArgs) -> anyhow::Result<()> {
    let mut l = load(&a.db.db, &a.name)?;
    l.select_fidelity(a.fidelity.as_deref())?;
    let grid = l.map(&a.x, &a.y)?;
    std::fs::create_dir_all(&a.out).with_context(|| format!("cannot create {}", a.out.display()))?;
    let fields = l.map_fields(&grid);
    std::fs::write(a.out.join("map.json"), serde_json::to_string_pretty(&grid)? + "\n")?;
    std::fs::write(a.out.join("map.csv"), map_csv(&grid))?;
    let mut written = write_map_plots(&a.out, &grid, &fields).map_err(|e| anyhow::anyhow!("{e}"))?;
    if let Some(p) = l.objective_front() {
        if let Ok(files) = write_pareto_plot(&a.out, &a.name, &p.entries, p.x.0, p.y.0) {
            written.extend(files);
        }
    }
    let feasible = grid.cells.iter().flatten().filter(|c| c.feasible).count();
    let cells = grid.cells.iter().flatten().count();
    println!("map of {} over {} × {}: {} of {} cells meet every constraint", a.name, a.x, a.y, feasible, cells);
    println!("  wrote {}/map.json, {}/map.csv", a.out.display(), a.out.display());
    for p in written {
        println!("  wrote {}", p.display());
    }
    Ok(())
}

/// The first `n` failed runs with their reasons (a diverged drop, a case that
/// did not build), and how many more there are.
fn print_failures(runs: &[RunRow], n: usize) {
    let failures: Vec<&RunRow> = runs.iter().filter(|r| r.status == "failed").collect();
    for r in failures.iter().take(n) {
        println!("  failed run (design {}, sample {}): {}", r.design_index, r.sample_index, r.error.as_deref().unwrap_or("?"));
    }
    if failures.len() > n {
        println!("  … and {} more failed runs (`catcher study show NAME --json` lists all)", failures.len() - n);
    }
}
