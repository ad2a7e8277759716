//! The job worker: one thread that takes the oldest queued job and runs it on
//! the study runner or the optimiser (`--jobs` worker threads), exactly as
//! `catcher study run`/`optimize` would; and the monitor that turns the
//! store's progress into server-sent events.

use std::collections::HashMap;
use std::sync::Arc;
use std::time::Duration;

use super::state::{AppState, Current};
use super::submit::load_job;
use super::summary::{StudySummary, summaries};
use crate::study::StudyError;
use crate::study::jobs::{Job, JobKind, JobStatus};
use crate::study::optimizer::{OptimizeOptions, optimize_study};
use crate::study::runner::{Cancel, RunOptions, run_study};
use crate::study::store::Store;

/// Runs queued jobs until the process ends.
pub fn run_worker(state: Arc<AppState>, wake: std::sync::mpsc::Receiver<()>) {
    let runtime = match tokio::runtime::Builder::new_current_thread().enable_all().build() {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: the job worker cannot start: {e}");
            return;
        }
    };
    let store = match runtime.block_on(Store::open(&state.db)) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: the job worker cannot open the store: {e}");
            return;
        }
    };
    loop {
        let job = match runtime.block_on(store.next_job()) {
            Ok(j) => j,
            Err(e) => {
                eprintln!("warning: cannot read the job queue: {e}");
                None
            }
        };
        let Some(job) = job else {
            let _ = wake.recv_timeout(Duration::from_secs(1));
            continue;
        };
        let cancel = Cancel::default();
        if let Ok(mut c) = state.current.lock() {
            *c = Some(Current { job_id: job.id, cancel: cancel.clone() });
        }
        eprintln!("job {}: {} study {}", job.id, if job.kind == JobKind::Optimize { "optimising" } else { "running" }, job.study_name);
        // A panic (a bug) fails the job, not the worker: the queue goes on.
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run_job(&state, &job, &cancel)));
        let (status, error) = match outcome {
            Ok(Ok(())) => (JobStatus::Done, None),
            Ok(Err(StudyError::Cancelled(_))) => (JobStatus::Cancelled, None),
            Ok(Err(e)) => (JobStatus::Failed, Some(e.to_string())),
            Err(_) => (JobStatus::Failed, Some("the job panicked (a bug: please report it); its finished runs are kept".into())),
        };
        if let Ok(mut c) = state.current.lock() {
            *c = None;
        }
        eprintln!("job {}: {} {}", job.id, status.as_str(), error.as_deref().unwrap_or(""));
        if let Err(e) = runtime.block_on(store.finish_job(job.id, status, error.as_deref())) {
            eprintln!("warning: cannot record the end of job {}: {e}", job.id);
        }
    }
}

fn run_job(state: &AppState, job: &Job, cancel: &Cancel) -> Result<(), StudyError> {
    let study = load_job(job, &state.data_dirs)?;
    match job.kind {
        JobKind::Run => {
            let options = RunOptions { db: state.db.clone(), jobs: state.jobs, cancel: cancel.clone(), ..Default::default() };
            let report = run_study(&study, &options, &|_, _| {})?;
            if !report.complete {
                return Err(StudyError::Query(format!(
                    "{} runs are held by another process ({}); submit the study again when it is done",
                    report.held_elsewhere,
                    report.other_owner.as_deref().unwrap_or("?")
                )));
            }
            Ok(())
        }
        JobKind::Optimize => {
            let o = &job.options;
            let options =
                OptimizeOptions { db: state.db.clone(), jobs: state.jobs, budget: o.budget, batch: o.batch, seed: o.seed, cancel: cancel.clone(), ..Default::default() };
            optimize_study(&study, &options, &mut |_| {})?;
            Ok(())
        }
    }
}

/// How often the monitor looks at the store.
const MONITOR_PERIOD: Duration = Duration::from_millis(250);

/// Sends a study's summary on the event channel whenever it changes.
pub async fn run_monitor(state: Arc<AppState>) {
    let mut last: HashMap<String, StudySummary> = HashMap::new();
    let mut interval = tokio::time::interval(MONITOR_PERIOD);
    loop {
        interval.tick().await;
        let Ok(now) = summaries(&state).await else { continue };
        for s in now {
            let changed = last.get(&s.name).is_none_or(|old| {
                let mut a = old.clone();
                a.progress.eta_s = None;
                let mut b = s.clone();
                b.progress.eta_s = None;
                a != b
            });
            if changed {
                let _ = state.events.send(s.clone());
                last.insert(s.name.clone(), s);
            }
        }
    }
}
