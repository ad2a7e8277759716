//! The service's job queue, in the study store: a submitted study waits as a
//! `queued` job, one worker takes the oldest, and the job ends `done`,
//! `failed` (with the reason) or `cancelled`. The job keeps the study's and
//! the case's text, so a server restarted after a crash resumes its queued
//! and interrupted jobs on the runs already stored.

use serde::{Deserialize, Serialize};
use sqlx::Row;

use super::error::StudyError;
use super::store::Store;

/// What a job does with its study.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum JobKind {
    /// `study run`: every design of the grid.
    Run,
    /// `study optimize`: the optimiser chooses the designs.
    Optimize,
}

impl JobKind {
    fn as_str(self) -> &'static str {
        match self {
            JobKind::Run => "run",
            JobKind::Optimize => "optimize",
        }
    }
}

/// Where a job is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum JobStatus {
    Queued,
    Running,
    Done,
    Failed,
    Cancelled,
}

impl JobStatus {
    pub fn as_str(self) -> &'static str {
        match self {
            JobStatus::Queued => "queued",
            JobStatus::Running => "running",
            JobStatus::Done => "done",
            JobStatus::Failed => "failed",
            JobStatus::Cancelled => "cancelled",
        }
    }

    fn parse(s: &str) -> Self {
        match s {
            "queued" => JobStatus::Queued,
            "running" => JobStatus::Running,
            "done" => JobStatus::Done,
            "cancelled" => JobStatus::Cancelled,
            _ => JobStatus::Failed,
        }
    }

    /// Whether the job is waiting or running (it holds its study's name).
    pub fn is_active(self) -> bool {
        matches!(self, JobStatus::Queued | JobStatus::Running)
    }
}

/// The optimiser's settings of a job (`None`: the study file's).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct JobOptions {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub budget: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub batch: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
}

/// A job to enqueue.
#[derive(Debug, Clone)]
pub struct NewJob {
    pub study_name: String,
    pub kind: JobKind,
    pub spec_toml: String,
    pub base_case_path: String,
    pub base_case_toml: String,
    pub options: JobOptions,
}

/// A stored job.
#[derive(Debug, Clone, Serialize)]
pub struct Job {
    pub id: i64,
    pub study_name: String,
    pub kind: JobKind,
    #[serde(skip)]
    pub spec_toml: String,
    #[serde(skip)]
    pub base_case_path: String,
    #[serde(skip)]
    pub base_case_toml: String,
    pub options: JobOptions,
    pub status: JobStatus,
    pub error: Option<String>,
    pub submitted_at: String,
    pub started_at: Option<String>,
    pub finished_at: Option<String>,
}

const COLUMNS: &str = "id, study_name, kind, spec_toml, base_case_path, base_case_toml, options_json, status, error, submitted_at, started_at, finished_at";

fn job(r: sqlx::sqlite::SqliteRow) -> Job {
    let kind: String = r.get("kind");
    let options: String = r.get("options_json");
    Job {
        id: r.get("id"),
        study_name: r.get("study_name"),
        kind: if kind == "optimize" { JobKind::Optimize } else { JobKind::Run },
        spec_toml: r.get("spec_toml"),
        base_case_path: r.get("base_case_path"),
        base_case_toml: r.get("base_case_toml"),
        options: serde_json::from_str(&options).unwrap_or_default(),
        status: JobStatus::parse(r.get::<String, _>("status").as_str()),
        error: r.get("error"),
        submitted_at: r.get("submitted_at"),
        started_at: r.get("started_at"),
        finished_at: r.get("finished_at"),
    }
}

impl Store {
    /// Queues a job unless `limit` jobs are queued already or its study has
    /// an active job. `Ok(Err(reason))` when refused.
    pub async fn enqueue(&self, new: &NewJob, limit: usize) -> Result<Result<Job, Refused>, StudyError> {
        let err = self.err();
        let mut tx = self.pool.begin_with("BEGIN IMMEDIATE").await.map_err(&err)?;
        let active: i64 = sqlx::query("SELECT COUNT(*) AS n FROM jobs WHERE study_name = ? AND status IN ('queued','running')")
            .bind(&new.study_name)
            .fetch_one(&mut *tx)
            .await
            .map_err(&err)?
            .get("n");
        if active > 0 {
            return Ok(Err(Refused::Active));
        }
        let queued: i64 = sqlx::query("SELECT COUNT(*) AS n FROM jobs WHERE status = 'queued'").fetch_one(&mut *tx).await.map_err(&err)?.get("n");
        if queued as usize >= limit {
            return Ok(Err(Refused::QueueFull(queued as usize)));
        }
        let row = sqlx::query(&format!(
            "INSERT INTO jobs (study_name, kind, spec_toml, base_case_path, base_case_toml, options_json, status, submitted_at) \
             VALUES (?, ?, ?, ?, ?, ?, 'queued', strftime('%Y-%m-%dT%H:%M:%SZ', 'now')) RETURNING {COLUMNS}"
        ))
        .bind(&new.study_name)
        .bind(new.kind.as_str())
        .bind(&new.spec_toml)
        .bind(&new.base_case_path)
        .bind(&new.base_case_toml)
        .bind(serde_json::to_string(&new.options).unwrap_or_else(|_| "{}".into()))
        .fetch_one(&mut *tx)
        .await
        .map_err(&err)?;
        tx.commit().await.map_err(&err)?;
        Ok(Ok(job(row)))
    }

    /// Puts jobs left `running` by a server that stopped back in the queue,
    /// ahead of newer ones (they keep their ids). Returns how many.
    pub async fn requeue_interrupted(&self) -> Result<u64, StudyError> {
        let done = sqlx::query("UPDATE jobs SET status = 'queued' WHERE status = 'running'").execute(&self.pool).await.map_err(self.err())?;
        Ok(done.rows_affected())
    }

    /// Takes the oldest queued job and marks it running.
    pub async fn next_job(&self) -> Result<Option<Job>, StudyError> {
        let row = sqlx::query(&format!(
            "UPDATE jobs SET status = 'running', started_at = COALESCE(started_at, strftime('%Y-%m-%dT%H:%M:%SZ', 'now')) \
             WHERE id = (SELECT id FROM jobs WHERE status = 'queued' ORDER BY id LIMIT 1) RETURNING {COLUMNS}"
        ))
        .fetch_optional(&self.pool)
        .await
        .map_err(self.err())?;
        Ok(row.map(job))
    }

    /// Ends a job.
    pub async fn finish_job(&self, id: i64, status: JobStatus, error: Option<&str>) -> Result<(), StudyError> {
        sqlx::query("UPDATE jobs SET status = ?, error = ?, finished_at = strftime('%Y-%m-%dT%H:%M:%SZ', 'now') WHERE id = ?")
            .bind(status.as_str())
            .bind(error)
            .bind(id)
            .execute(&self.pool)
            .await
            .map_err(self.err())?;
        Ok(())
    }

    /// Cancels a queued job at once; a running one is the worker's to stop.
    /// Returns the job as it is now.
    pub async fn cancel_queued(&self, id: i64) -> Result<(), StudyError> {
        sqlx::query("UPDATE jobs SET status = 'cancelled', finished_at = strftime('%Y-%m-%dT%H:%M:%SZ', 'now') WHERE id = ? AND status = 'queued'")
            .bind(id)
            .execute(&self.pool)
            .await
            .map_err(self.err())?;
        Ok(())
    }

    /// Every job, oldest first.
    pub async fn jobs(&self) -> Result<Vec<Job>, StudyError> {
        let rows = sqlx::query(&format!("SELECT {COLUMNS} FROM jobs ORDER BY id")).fetch_all(&self.pool).await.map_err(self.err())?;
        Ok(rows.into_iter().map(job).collect())
    }

    /// The latest job of a study.
    pub async fn latest_job(&self, study_name: &str) -> Result<Option<Job>, StudyError> {
        let row = sqlx::query(&format!("SELECT {COLUMNS} FROM jobs WHERE study_name = ? ORDER BY id DESC LIMIT 1"))
            .bind(study_name)
            .fetch_optional(&self.pool)
            .await
            .map_err(self.err())?;
        Ok(row.map(job))
    }

    /// Forgets a study's jobs (with `study delete`).
    pub async fn delete_jobs(&self, study_name: &str) -> Result<(), StudyError> {
        sqlx::query("DELETE FROM jobs WHERE study_name = ?").bind(study_name).execute(&self.pool).await.map_err(self.err())?;
        Ok(())
    }
}

/// Why a job was not queued.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Refused {
    /// The study has a queued or running job.
    Active,
    /// This many jobs are queued, the server's limit.
    QueueFull(usize),
}
