//! A study as the service lists it: its job's status and its runs' progress.

use std::collections::BTreeMap;
use std::time::Instant;

use serde::Serialize;
use utoipa::ToSchema;

use super::state::AppState;
use crate::study::StudyError;
use crate::study::jobs::{Job, JobStatus};
use crate::study::store::StudyRow;

/// Runs of a study by status, and the expected time to finish.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct Progress {
    pub done: i64,
    pub failed: i64,
    pub pending: i64,
    pub running: i64,
    /// Every run registered so far (an optimisation adds runs as it goes).
    pub total: i64,
    /// Seconds to finish at the rate seen since the job started; absent until a run finished.
    pub eta_s: Option<f64>,
}

/// One study: `status` is `queued`, `running`, `done`, `failed` or `cancelled`.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct StudySummary {
    pub name: String,
    /// `run` (grid) or `optimize`; absent for a study stored by the CLI.
    pub kind: Option<String>,
    pub status: String,
    /// Why the job failed.
    pub error: Option<String>,
    pub progress: Progress,
    pub submitted_at: Option<String>,
    pub started_at: Option<String>,
    pub finished_at: Option<String>,
}

/// The status of a study without a job (run by the CLI on the same store).
fn status_without_job(row: &StudyRow) -> &'static str {
    if row.finished_at.is_some() {
        "done"
    } else if row.running > 0 {
        "running"
    } else {
        "cancelled"
    }
}

fn summary(state: &AppState, row: Option<&StudyRow>, job: Option<&Job>, name: &str) -> StudySummary {
    let (done, failed, pending, running) = row.map_or((0, 0, 0, 0), |r| (r.done, r.failed, r.pending, r.running));
    let status = match (job, row) {
        (Some(j), _) => j.status.as_str().to_string(),
        (None, Some(r)) => status_without_job(r).to_string(),
        (None, None) => "queued".into(),
    };
    let finished = done + failed;
    let eta_s = if status == "running" {
        let mut seen = state.seen_running.lock().ok();
        let entry = seen.as_mut().map(|s| *s.entry(name.to_string()).or_insert((Instant::now(), finished)));
        entry.and_then(|(t0, done0)| {
            let rate = (finished - done0) as f64 / t0.elapsed().as_secs_f64().max(1e-3);
            (finished > done0).then(|| (pending + running) as f64 / rate)
        })
    } else {
        if let Ok(mut s) = state.seen_running.lock() {
            s.remove(name);
        }
        None
    };
    StudySummary {
        name: name.to_string(),
        kind: job.map(|j| if j.kind == crate::study::jobs::JobKind::Optimize { "optimize".into() } else { "run".into() }),
        status,
        error: job.and_then(|j| j.error.clone()),
        progress: Progress { done, failed, pending, running, total: done + failed + pending + running, eta_s },
        submitted_at: job.map(|j| j.submitted_at.clone()),
        started_at: job.and_then(|j| j.started_at.clone()),
        finished_at: job.and_then(|j| j.finished_at.clone()).or_else(|| row.and_then(|r| r.finished_at.clone())),
    }
}

/// Every study of the store and every job, by name.
pub async fn summaries(state: &AppState) -> Result<Vec<StudySummary>, StudyError> {
    let rows = state.store.studies().await?;
    let mut latest: BTreeMap<String, Job> = BTreeMap::new();
    for j in state.store.jobs().await? {
        latest.insert(j.study_name.clone(), j);
    }
    let mut out: Vec<StudySummary> = rows.iter().map(|r| summary(state, Some(r), latest.get(&r.name), &r.name)).collect();
    for (name, j) in &latest {
        if !rows.iter().any(|r| &r.name == name) && j.status != JobStatus::Done {
            out.push(summary(state, None, Some(j), name));
        }
    }
    Ok(out)
}

/// One study by name, `None` if neither stored nor submitted.
pub async fn study_summary(state: &AppState, name: &str) -> Result<Option<StudySummary>, StudyError> {
    Ok(summaries(state).await?.into_iter().find(|s| s.name == name))
}
