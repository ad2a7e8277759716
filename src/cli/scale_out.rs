//! `catcher study shard|merge|slurm|export-optuna`: a study beyond one
//! machine (Slurm array jobs over shard stores) and in Optuna's dashboard.

use std::path::PathBuf;

use catcher::report::optuna::export_optuna;
use catcher::study::merge::merge;
use catcher::study::runner::{LoadedStudy, RunOptions, Slice, run_study};
use catcher::study::slurm::SlurmJob;
use catcher::study::view::StudyView;

use super::UsageError;

#[derive(clap::Args, Debug)]
pub struct ShardArgs {
    /// Study file (TOML).
    pub study: PathBuf,
    /// This shard's index, 0 ≤ I < N.
    #[arg(long)]
    pub index: usize,
    /// Number of shards N.
    #[arg(long)]
    pub of: usize,
    /// This shard's own store (one writer per file).
    #[arg(long)]
    pub db: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// Take the study's design points and pending runs from this store first
    /// (an optimiser's batch proposed with `study optimize --propose-only`).
    #[arg(long)]
    pub from: Option<PathBuf>,
    #[arg(long)]
    pub quiet: bool,
}

pub fn shard(a: ShardArgs) -> anyhow::Result<()> {
    let slice = Slice::new(a.index, a.of).map_err(|e| UsageError(e.to_string()))?;
    let study = LoadedStudy::read(&a.study)?;
    let options = RunOptions { db: a.db.clone(), jobs: a.jobs, slice: Some(slice), from: a.from.clone(), ..Default::default() };
    let report = run_study(&study, &options, &|_, _| {})?;
    println!(
        "shard {} of {} of study {}: {} runs in this slice; {} already done, {} simulated now ({} failed) in {:.1} s; store {}",
        a.index,
        a.of,
        report.study,
        report.total_runs,
        report.already_done,
        report.simulated,
        report.failed,
        report.wall_time_s,
        a.db.display()
    );
    if !report.complete {
        anyhow::bail!("shard {} of study {} is not complete; rerun the same command to resume", a.index, report.study);
    }
    Ok(())
}

#[derive(clap::Args, Debug)]
pub struct MergeArgs {
    /// The store to merge into (created if missing).
    #[arg(long)]
    pub into: PathBuf,
    /// Shard stores.
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
    #[arg(long)]
    pub json: bool,
}

pub fn merge_cmd(a: MergeArgs) -> anyhow::Result<()> {
    let merged = merge(&a.into, &a.shards)?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&merged)?);
    }
    let mut incomplete = false;
    for m in &merged {
        if !a.json {
            println!(
                "study {}: {} runs added, {} already there{}",
                m.study,
                m.added_runs,
                m.already_present,
                if m.missing.is_empty() { ", complete".to_string() } else { format!(", {} runs missing", m.missing.len()) }
            );
        }
        if !m.missing.is_empty() {
            incomplete = true;
            if let Some(n) = m.shard_count {
                eprintln!(
                    "  missing runs belong to shard(s) {} of {n}: rerun those alone (`catcher study shard STUDY --index I --of {n} --db shard-I.db`), then merge again",
                    m.missing_shards.iter().map(|s| s.to_string()).collect::<Vec<_>>().join(", ")
                );
            }
        }
    }
    if incomplete {
        std::process::exit(3);
    }
    Ok(())
}

#[derive(clap::Args, Debug)]
pub struct SlurmArgs {
    /// Study file (TOML).
    pub study: PathBuf,
    /// Array tasks (shards).
    #[arg(long)]
    pub array: usize,
    #[arg(long)]
    pub partition: Option<String>,
    /// Time limit per task, HH:MM:SS or D-HH:MM:SS.
    #[arg(long, default_value = "04:00:00")]
    pub time: String,
    #[arg(long, default_value_t = 4)]
    pub cpus_per_task: usize,
    /// Folder for the scripts, shard stores and logs (on the shared file system).
    #[arg(long, default_value = "slurm")]
    pub out: PathBuf,
    /// The store the merge job writes.
    #[arg(long, default_value = "catcher.db")]
    pub db: PathBuf,
    /// For an optimiser's batch: the store it was proposed into (`study optimize --propose-only`).
    #[arg(long)]
    pub from: Option<PathBuf>,
}

pub fn slurm(a: SlurmArgs) -> anyhow::Result<()> {
    let study = LoadedStudy::read(&a.study)?;
    if study.spec.optimizer.is_some() && a.from.is_none() {
        return Err(UsageError(format!(
            "study '{}' has an [optimizer] section: propose a batch first (`catcher study optimize {} --propose-only --db DB`), then give --from DB",
            study.spec.study.name,
            a.study.display()
        ))
        .into());
    }
    let abs = |p: &PathBuf| std::path::absolute(p).unwrap_or_else(|_| p.clone()).display().to_string();
    let catcher = std::env::current_exe().map(|p| p.display().to_string()).unwrap_or_else(|_| "catcher".into());
    let job = SlurmJob {
        study_file: abs(&a.study),
        study_name: study.spec.study.name.clone(),
        array: a.array,
        partition: a.partition,
        time: a.time,
        cpus_per_task: a.cpus_per_task,
        out_dir: abs(&a.out),
        db: abs(&a.db),
        catcher,
        workdir: abs(&std::env::current_dir()?),
        from: a.from.as_ref().map(abs),
    };
    job.check().map_err(|e| UsageError(e.to_string()))?;
    for f in job.write()? {
        println!("wrote {f}");
    }
    println!("submit with: bash {}/submit.sh", job.out_dir);
    Ok(())
}

#[derive(clap::Args, Debug)]
pub struct ExportOptunaArgs {
    /// Study name.
    pub name: String,
    #[command(flatten)]
    pub db: super::study::DbArg,
    /// Optuna storage to write (SQLite; created if missing).
    #[arg(long, default_value = "optuna.db")]
    pub out: PathBuf,
    /// Overwrite a study of the same name already in --out.
    #[arg(long)]
    pub replace: bool,
}

pub fn export(a: ExportOptunaArgs) -> anyhow::Result<()> {
    let view = StudyView::load(&a.db.db, &a.name)?;
    let r = export_optuna(&view, &a.out, a.replace)?;
    println!(
        "exported study {} to {}: {} trials ({} complete, {} failed, {} waiting)",
        r.study,
        a.out.display(),
        r.trials,
        r.complete,
        r.failed,
        r.waiting
    );
    println!("  optuna-dashboard sqlite:///{}", std::path::absolute(&a.out).unwrap_or(a.out.clone()).display());
    Ok(())
}
