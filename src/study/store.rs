//! The study store: SQLite through sqlx, migrations from `migrations/` applied
//! on open, WAL journal so readers never block the writer, and one writer
//! that commits results in batches. Simulations never touch the database.

use std::path::{Path, PathBuf};
use std::time::Duration;

use sqlx::sqlite::{SqliteConnectOptions, SqliteJournalMode, SqlitePoolOptions, SqliteSynchronous};
use sqlx::{Row, SqlitePool};

use super::error::StudyError;
use super::expand::{Assignment, Plan};
use super::metrics::{Metric, MetricValues};
use crate::sim::DropSummary;

/// Code version recorded with every study.
pub const CODE_VERSION: &str = env!("CARGO_PKG_VERSION");

/// An open study database.
#[derive(Debug, Clone)]
pub struct Store {
    pub(super) pool: SqlitePool,
    path: PathBuf,
}

/// A run still to be simulated.
#[derive(Debug, Clone)]
pub struct RunTask {
    pub id: i64,
    pub design_index: i64,
    pub sample_index: i64,
    pub design: Assignment,
    pub sample: Assignment,
}

/// What a worker reports to the writer.
#[derive(Debug, Clone)]
pub enum RunEvent {
    Started { id: i64 },
    Finished { id: i64, outcome: RunOutcome },
}

#[derive(Debug, Clone)]
pub struct RunOutcome {
    /// `None`: the run failed before producing a summary (e.g. an invalid case).
    pub summary: Option<DropSummary>,
    pub error: Option<String>,
    pub history_csv: Option<(f64, String)>,
    pub wall_time_s: f64,
}

/// A stored study.
#[derive(Debug, Clone, serde::Serialize)]
pub struct StudyRow {
    pub id: i64,
    pub name: String,
    pub spec_toml: String,
    pub created_at: String,
    pub finished_at: Option<String>,
    pub code_version: String,
    pub pending: i64,
    pub running: i64,
    pub done: i64,
    pub failed: i64,
}

/// A stored run with its parameters and metrics.
#[derive(Debug, Clone, serde::Serialize)]
pub struct RunRow {
    pub id: i64,
    pub design_index: i64,
    pub sample_index: i64,
    pub design: Assignment,
    pub sample: Assignment,
    pub status: String,
    pub error: Option<String>,
    pub metrics: MetricValues,
    pub backward_whirl: Option<bool>,
    pub wall_time_s: Option<f64>,
}

/// One run with what is needed to show or recompute it.
#[derive(Debug, Clone)]
pub struct RunDetail {
    pub run: RunRow,
    pub study_name: String,
    pub spec_toml: String,
    pub base_case_toml: String,
    /// The drop's `summary.json` as stored (absent if the run failed before one).
    pub summary_json: Option<String>,
}

/// Who simulates a run: `host:pid:start-nanoseconds`, unique per process.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Owner(pub String);

impl Owner {
    /// This process.
    pub fn this_process() -> Self {
        let start = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos());
        Self(format!("{}:{}:{start}", host_name(), std::process::id()))
    }

    /// Whether `other` is a process of this host that no longer runs (Linux:
    /// no `/proc/PID`). Owners on other hosts are judged by their lease only.
    fn knows_dead(&self, other: &str) -> bool {
        let mut parts = other.rsplitn(3, ':');
        let (_, pid, host) = (parts.next(), parts.next(), parts.next());
        let (Some(pid), Some(host)) = (pid, host) else { return false };
        if other == self.0 || host != host_name() || !Path::new("/proc/self").exists() {
            return false;
        }
        !Path::new("/proc").join(pid).exists()
    }
}

fn host_name() -> String {
    std::fs::read_to_string("/etc/hostname")
        .ok()
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_else(|| "localhost".into())
}

fn unix_now() -> f64 {
    std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0.0, |d| d.as_secs_f64())
}

fn db_err(path: &Path) -> impl Fn(sqlx::Error) -> StudyError + '_ {
    move |e| StudyError::Database { path: path.display().to_string(), message: e.to_string() }
}

impl Store {
    async fn connect(path: &Path, create: bool) -> Result<SqlitePool, StudyError> {
        let err = db_err(path);
        // By path, never through a URL: `?`, `%` and `#` are ordinary file-name characters here.
        let options = SqliteConnectOptions::new()
            .filename(path)
            .create_if_missing(create)
            .journal_mode(SqliteJournalMode::Wal)
            .synchronous(SqliteSynchronous::Normal)
            .busy_timeout(Duration::from_secs(30))
            .foreign_keys(true);
        // Two processes opening a new file at once race for its first write
        // (the switch to WAL), which SQLite may answer with "busy" before the
        // busy timeout is in force: retry for a few seconds.
        let mut attempt = 0;
        loop {
            match SqlitePoolOptions::new().max_connections(1).connect_with(options.clone()).await {
                Ok(pool) => return Ok(pool),
                Err(e) if attempt < 50 && is_busy(&e) => {
                    attempt += 1;
                    tokio::time::sleep(Duration::from_millis(20 + 10 * attempt)).await;
                }
                Err(e) => return Err(err(e)),
            }
        }
    }

    /// Opens (creating if needed) the database and applies the migrations: the
    /// writer's way in. A migration that races another process creating the
    /// same file (database busy or locked, or the other process's migration
    /// row already there) is retried once that process is done; any other
    /// migration error (a database from a newer catcher, an edited migration)
    /// cannot succeed on retry and fails at once with its message.
    pub async fn open(path: &Path) -> Result<Self, StudyError> {
        let pool = Self::connect(path, true).await?;
        let mut attempt = 0;
        loop {
            match sqlx::migrate!("./migrations").run(&pool).await {
                Ok(()) => break,
                Err(e) if attempt < 10 && is_race(&e) => {
                    attempt += 1;
                    tokio::time::sleep(Duration::from_millis(100)).await;
                }
                Err(e) => {
                    return Err(StudyError::Database {
                        path: path.display().to_string(),
                        message: format!("cannot apply the store's migrations: {e}"),
                    });
                }
            }
        }
        Ok(Self { pool, path: path.to_path_buf() })
    }

    /// Opens an existing database without changing it: the readers' way in
    /// (`study list/show`, `pareto`, `map`, a poller). A file whose schema is
    /// not created yet reads as holding no studies.
    pub async fn open_existing(path: &Path) -> Result<Self, StudyError> {
        if !path.exists() {
            return Err(StudyError::Query(format!(
                "database '{}' does not exist (run `catcher study run` first, or pass --db)",
                path.display()
            )));
        }
        let pool = Self::connect(path, false).await?;
        Ok(Self { pool, path: path.to_path_buf() })
    }

    /// Whether the schema exists yet.
    async fn has_schema(&self) -> Result<bool, StudyError> {
        let n: i64 = sqlx::query("SELECT COUNT(*) AS n FROM sqlite_master WHERE type = 'table' AND name = 'runs'")
            .fetch_one(&self.pool)
            .await
            .map_err(self.err())?
            .get("n");
        Ok(n > 0)
    }

    pub(super) fn err(&self) -> impl Fn(sqlx::Error) -> StudyError + '_ {
        db_err(&self.path)
    }

    /// Registers a study and its design points and runs. An existing study of
    /// the same name is reused if its spec hash matches (resume); otherwise it
    /// is an error, so results of different specs never mix.
    pub async fn register(
        &self,
        name: &str,
        spec_toml: &str,
        spec_hash: &str,
        base_case: &str,
        plan: &Plan,
    ) -> Result<i64, StudyError> {
        let err = self.err();
        // Registration inside the writing transaction: a second process that
        // registers the same study at the same instant finds the first one's row.
        let mut tx = self.pool.begin_with("BEGIN IMMEDIATE").await.map_err(&err)?;
        sqlx::query(
            "INSERT INTO studies (name, spec_toml, spec_hash, base_case, code_version, created_at) \
             VALUES (?, ?, ?, ?, ?, strftime('%Y-%m-%dT%H:%M:%SZ', 'now')) ON CONFLICT(name) DO NOTHING",
        )
        .bind(name)
        .bind(spec_toml)
        .bind(spec_hash)
        .bind(base_case)
        .bind(CODE_VERSION)
        .execute(&mut *tx)
        .await
        .map_err(&err)?;
        let row = sqlx::query("SELECT id, spec_hash FROM studies WHERE name = ?").bind(name).fetch_one(&mut *tx).await.map_err(&err)?;
        let hash: String = row.get("spec_hash");
        if hash != spec_hash {
            return Err(StudyError::invalid(
                "study.name",
                format!(
                    "a study named '{name}' with a different spec, base case, input data, optimizer settings or physics revision is already in {}; \
                     rename the study or delete it with `catcher study delete {name}`",
                    self.path.display()
                ),
            ));
        }
        let id: i64 = row.get("id");
        insert_designs(&mut tx, id, 0, &plan.designs, &plan.samples, "INSERT OR IGNORE").await.map_err(&err)?;
        tx.commit().await.map_err(&err)?;
        Ok(id)
    }

    /// Adds design points `first_index, first_index + 1, …` with one pending
    /// run per uncertain sample, in one transaction (the optimiser's batches).
    pub async fn append_designs(
        &self,
        study_id: i64,
        first_index: usize,
        designs: &[Assignment],
        samples: &[Assignment],
    ) -> Result<(), StudyError> {
        let err = self.err();
        let mut tx = self.pool.begin_with("BEGIN IMMEDIATE").await.map_err(&err)?;
        insert_designs(&mut tx, study_id, first_index, designs, samples, "INSERT").await.map_err(|e| match &e {
            sqlx::Error::Database(d) if d.is_unique_violation() => StudyError::Query(format!(
                "design {first_index} of this study was just stored by another process: two `catcher study optimize` \
                 of one study cannot run at once (the sequence of points is one); let the other finish, then rerun to continue"
            )),
            _ => err(e),
        })?;
        // A resumed optimisation that adds runs is no longer finished.
        sqlx::query("UPDATE studies SET finished_at = NULL WHERE id = ?").bind(study_id).execute(&mut *tx).await.map_err(&err)?;
        tx.commit().await.map_err(&err)?;
        Ok(())
    }

    /// The batch size a stored optimisation resolved, if the study exists and has one.
    pub async fn optimizer_batch(&self, name: &str) -> Result<Option<usize>, StudyError> {
        let err = self.err();
        let row = sqlx::query("SELECT optimizer_batch FROM studies WHERE name = ?").bind(name).fetch_optional(&self.pool).await.map_err(&err)?;
        Ok(row.and_then(|r| r.get::<Option<i64>, _>("optimizer_batch")).map(|b| b as usize))
    }

    /// Stores the batch size an optimisation resolved.
    pub async fn set_optimizer_batch(&self, study_id: i64, batch: usize) -> Result<(), StudyError> {
        let err = self.err();
        sqlx::query("UPDATE studies SET optimizer_batch = ? WHERE id = ?")
            .bind(batch as i64)
            .bind(study_id)
            .execute(&self.pool)
            .await
            .map_err(&err)?;
        Ok(())
    }

    /// Runs left to do: pending ones, those that were running when a previous
    /// process died, and failed ones when `retry_failed`.
    pub async fn pending(&self, study_id: i64, retry_failed: bool) -> Result<Vec<RunTask>, StudyError> {
        let todo = |status: &str| status == "pending" || status == "running" || (retry_failed && status == "failed");
        Ok(self
            .runs(study_id)
            .await?
            .into_iter()
            .filter(|r| todo(&r.status))
            .map(|r| RunTask { id: r.id, design_index: r.design_index, sample_index: r.sample_index, design: r.design, sample: r.sample })
            .collect())
    }

    /// Claims up to `limit` runs for `owner` until `lease_s` from now, in one
    /// statement (two processes never claim the same run): pending runs,
    /// failed ones when `retry_failed`, and running ones whose owner's lease
    /// ran out or whose owner is a process of this host that is gone.
    /// With `slice`, only the runs of that slice (with the study's samples per design).
    pub async fn claim(
        &self,
        study_id: i64,
        owner: &Owner,
        retry_failed: bool,
        limit: usize,
        lease_s: f64,
        slice: Option<(super::runner::Slice, usize)>,
    ) -> Result<Vec<RunTask>, StudyError> {
        let in_slice = slice.map_or(String::new(), |(s, samples)| format!(" AND ((design_index * {samples} + sample_index) % {}) = {}", s.count, s.index));
        let err = self.err();
        let now = unix_now();
        // One write transaction, the lock taken first: no other process claims
        // between reading the owners and taking the runs.
        let mut tx = self.pool.begin_with("BEGIN IMMEDIATE").await.map_err(&err)?;
        let holders: Vec<String> = sqlx::query("SELECT DISTINCT owner FROM runs WHERE study_id = ? AND status = 'running' AND owner IS NOT NULL")
            .bind(study_id)
            .fetch_all(&mut *tx)
            .await
            .map_err(&err)?
            .into_iter()
            .map(|r| r.get("owner"))
            .collect();
        let dead: Vec<String> = holders.into_iter().filter(|h| owner.knows_dead(h)).collect();
        let dead_json = serde_json::to_string(&dead).unwrap_or_else(|_| "[]".into());
        let ids: Vec<i64> = sqlx::query(&format!(
            "UPDATE runs SET status = 'running', owner = ?, lease_until = ?, started_at = strftime('%Y-%m-%dT%H:%M:%SZ', 'now') \
             WHERE id IN (SELECT id FROM runs WHERE study_id = ? AND (status = 'pending' OR (? AND status = 'failed') \
               OR (status = 'running' AND (lease_until IS NULL OR lease_until < ? OR owner IN (SELECT value FROM json_each(?))))){in_slice} \
               ORDER BY design_index, sample_index LIMIT ?) RETURNING id",
        ))
        .bind(&owner.0)
        .bind(now + lease_s)
        .bind(study_id)
        .bind(retry_failed)
        .bind(now)
        .bind(&dead_json)
        .bind(limit as i64)
        .fetch_all(&mut *tx)
        .await
        .map_err(&err)?
        .into_iter()
        .map(|r| r.get("id"))
        .collect();
        tx.commit().await.map_err(&err)?;
        Ok(self
            .runs(study_id)
            .await?
            .into_iter()
            .filter(|r| ids.contains(&r.id))
            .map(|r| RunTask { id: r.id, design_index: r.design_index, sample_index: r.sample_index, design: r.design, sample: r.sample })
            .collect())
    }

    /// Makes failed runs pending again (`--retry-failed`).
    pub async fn reset_failed(&self, study_id: i64) -> Result<(), StudyError> {
        sqlx::query("UPDATE runs SET status = 'pending', owner = NULL, lease_until = NULL WHERE study_id = ? AND status = 'failed'")
            .bind(study_id)
            .execute(&self.pool)
            .await
            .map_err(self.err())?;
        Ok(())
    }

    /// Gives back the runs of a study that `owner` claimed and holds as
    /// running: after its workers stopped (a cancelled study), every such run
    /// was never started, and another process may take it at once.
    pub async fn release(&self, study_id: i64, owner: &Owner) -> Result<(), StudyError> {
        sqlx::query("UPDATE runs SET status = 'pending', owner = NULL, lease_until = NULL, started_at = NULL WHERE study_id = ? AND owner = ? AND status = 'running'")
            .bind(study_id)
            .bind(&owner.0)
            .execute(&self.pool)
            .await
            .map_err(self.err())?;
        Ok(())
    }

    /// The identity hash a study is stored under, if it is stored.
    pub async fn spec_hash(&self, name: &str) -> Result<Option<String>, StudyError> {
        if !self.has_schema().await? {
            return Ok(None);
        }
        let row = sqlx::query("SELECT spec_hash FROM studies WHERE name = ?").bind(name).fetch_optional(&self.pool).await.map_err(self.err())?;
        Ok(row.map(|r| r.get("spec_hash")))
    }

    /// Extends the lease of every run `owner` is simulating.
    pub async fn renew(&self, owner: &Owner, lease_s: f64) -> Result<(), StudyError> {
        sqlx::query("UPDATE runs SET lease_until = ? WHERE owner = ? AND status = 'running'")
            .bind(unix_now() + lease_s)
            .bind(&owner.0)
            .execute(&self.pool)
            .await
            .map_err(self.err())?;
        Ok(())
    }

    /// Runs another live process holds: (count, one owner's name).
    pub async fn held_elsewhere(&self, study_id: i64, owner: &Owner) -> Result<(i64, Option<String>), StudyError> {
        let row = sqlx::query(
            "SELECT COUNT(*) AS n, MAX(owner) AS who FROM runs WHERE study_id = ? AND status = 'running' AND owner IS NOT NULL AND owner != ? AND lease_until >= ?",
        )
        .bind(study_id)
        .bind(&owner.0)
        .bind(unix_now())
        .fetch_one(&self.pool)
        .await
        .map_err(self.err())?;
        Ok((row.get("n"), row.get("who")))
    }

    /// Writes a batch of worker events in one transaction.
    pub async fn write(&self, events: &[RunEvent]) -> Result<(), StudyError> {
        let err = self.err();
        let mut tx = self.pool.begin_with("BEGIN IMMEDIATE").await.map_err(&err)?;
        for e in events {
            match e {
                RunEvent::Started { id } => {
                    sqlx::query(
                        "UPDATE runs SET status = 'running', started_at = strftime('%Y-%m-%dT%H:%M:%SZ', 'now') \
                         WHERE id = ? AND status != 'done'",
                    )
                    .bind(id)
                    .execute(&mut *tx)
                    .await
                    .map_err(&err)?;
                }
                RunEvent::Finished { id, outcome } => {
                    // A failed run (a diverged drop) keeps its summary for
                    // inspection but no metrics: a diverged drop's numbers are not results.
                    let s = outcome.summary.as_ref().filter(|_| outcome.error.is_none());
                    let summary_json = outcome.summary.as_ref().map(|s| serde_json::to_string(s).unwrap_or_default());
                    let status = if outcome.error.is_some() { "failed" } else { "done" };
                    let m = |metric: Metric| s.and_then(|s| metric.of(s));
                    sqlx::query(
                        "UPDATE runs SET status = ?, error = ?, life_drops = ?, peak_contact_force_n = ?, \
                         max_deflection_ratio = ?, max_penetration_m = ?, backward_whirl = ?, \
                         backward_whirl_duration_s = ?, min_whirl_frequency_hz = ?, max_temperature_rise_k = ?, \
                         race_spin_up_time_s = ?, final_rotor_speed_rpm = ?, simulated_time_s = ?, steps = ?, \
                         rhs_evaluations = ?, wall_time_s = ?, summary_json = ?, \
                         life_drops_calibrated = ?, whirl_mean_contact_force_n = ?, \
                         max_excursion_m = ?, max_von_mises_pa = ?, \
                         finished_at = strftime('%Y-%m-%dT%H:%M:%SZ', 'now') WHERE id = ?",
                    )
                    .bind(status)
                    .bind(&outcome.error)
                    .bind(m(Metric::LifeDrops))
                    .bind(m(Metric::PeakContactForceN))
                    .bind(m(Metric::MaxDeflectionRatio))
                    .bind(m(Metric::MaxPenetrationM))
                    .bind(s.map(|s| s.backward_whirl))
                    .bind(m(Metric::BackwardWhirlDurationS))
                    .bind(m(Metric::MinWhirlFrequencyHz))
                    .bind(m(Metric::MaxTemperatureRiseK))
                    .bind(s.and_then(|s| s.race_spin_up_time_s))
                    .bind(s.map(|s| s.final_rotor_speed_rpm))
                    .bind(s.map(|s| s.simulated_time_s))
                    .bind(s.map(|s| s.steps as i64))
                    .bind(s.map(|s| s.rhs_evaluations as i64))
                    .bind(outcome.wall_time_s)
                    .bind(summary_json)
                    .bind(m(Metric::LifeDropsCalibrated))
                    .bind(m(Metric::WhirlMeanContactForceN))
                    .bind(m(Metric::MaxExcursionM))
                    .bind(m(Metric::MaxVonMisesPa))
                    .bind(id)
                    .execute(&mut *tx)
                    .await
                    .map_err(&err)?;
                    if let Some((rate, csv)) = &outcome.history_csv {
                        sqlx::query("INSERT OR REPLACE INTO histories (run_id, sample_rate_hz, csv) VALUES (?, ?, ?)")
                            .bind(id)
                            .bind(rate)
                            .bind(csv)
                            .execute(&mut *tx)
                            .await
                            .map_err(&err)?;
                    }
                }
            }
        }
        tx.commit().await.map_err(&err)?;
        Ok(())
    }

    /// Marks a study finished when no run is left pending or running.
    pub async fn finish_if_complete(&self, study_id: i64) -> Result<bool, StudyError> {
        let err = self.err();
        let left: i64 = sqlx::query("SELECT COUNT(*) AS n FROM runs WHERE study_id = ? AND status IN ('pending','running')")
            .bind(study_id)
            .fetch_one(&self.pool)
            .await
            .map_err(&err)?
            .get("n");
        if left == 0 {
            sqlx::query("UPDATE studies SET finished_at = strftime('%Y-%m-%dT%H:%M:%SZ', 'now') WHERE id = ?")
                .bind(study_id)
                .execute(&self.pool)
                .await
                .map_err(&err)?;
        }
        Ok(left == 0)
    }

    /// Every study with its run counts by status.
    pub async fn studies(&self) -> Result<Vec<StudyRow>, StudyError> {
        if !self.has_schema().await? {
            return Ok(Vec::new());
        }
        let err = self.err();
        let rows = sqlx::query(
            "SELECT s.id, s.name, s.spec_toml, s.created_at, s.finished_at, s.code_version, \
             SUM(r.status = 'pending') AS pending, SUM(r.status = 'running') AS running, \
             SUM(r.status = 'done') AS done, SUM(r.status = 'failed') AS failed \
             FROM studies s LEFT JOIN runs r ON r.study_id = s.id GROUP BY s.id ORDER BY s.created_at, s.id",
        )
        .fetch_all(&self.pool)
        .await
        .map_err(&err)?;
        Ok(rows
            .into_iter()
            .map(|r| StudyRow {
                id: r.get("id"),
                name: r.get("name"),
                spec_toml: r.get("spec_toml"),
                created_at: r.get("created_at"),
                finished_at: r.get("finished_at"),
                code_version: r.get("code_version"),
                pending: r.try_get::<Option<i64>, _>("pending").ok().flatten().unwrap_or(0),
                running: r.try_get::<Option<i64>, _>("running").ok().flatten().unwrap_or(0),
                done: r.try_get::<Option<i64>, _>("done").ok().flatten().unwrap_or(0),
                failed: r.try_get::<Option<i64>, _>("failed").ok().flatten().unwrap_or(0),
            })
            .collect())
    }

    /// The study called `name`.
    pub async fn study(&self, name: &str) -> Result<StudyRow, StudyError> {
        self.studies().await?.into_iter().find(|s| s.name == name).ok_or_else(|| StudyError::UnknownStudy(name.to_string()))
    }

    /// How many design points of study `name` are at fidelity level `level`
    /// (the `fidelity` column of `design_points`, migration 0008).
    pub async fn count_design_fidelity(&self, name: &str, level: &str) -> Result<i64, StudyError> {
        let id = self.study(name).await?.id;
        let n: i64 = sqlx::query_scalar("SELECT count(*) FROM design_points WHERE study_id = ? AND fidelity = ?")
            .bind(id)
            .bind(level)
            .fetch_one(&self.pool)
            .await
            .map_err(|e| StudyError::Query(e.to_string()))?;
        Ok(n)
    }

    /// Every run of a study with parameters and metrics.
    pub async fn runs(&self, study_id: i64) -> Result<Vec<RunRow>, StudyError> {
        let err = self.err();
        let cols: Vec<String> = Metric::ALL.iter().map(|m| format!("r.{}", m.column())).collect();
        let rows = sqlx::query(&format!(
            "SELECT r.id, r.design_index, r.sample_index, r.uncertain_json, d.parameters_json, r.status, r.error, \
             r.backward_whirl, r.wall_time_s, {} FROM runs r JOIN design_points d \
             ON d.study_id = r.study_id AND d.design_index = r.design_index \
             WHERE r.study_id = ? ORDER BY r.design_index, r.sample_index",
            cols.join(", ")
        ))
        .bind(study_id)
        .fetch_all(&self.pool)
        .await
        .map_err(&err)?;
        rows.into_iter()
            .map(|r| {
                Ok(RunRow {
                    id: r.get("id"),
                    design_index: r.get("design_index"),
                    sample_index: r.get("sample_index"),
                    design: Assignment::from_json(r.get("parameters_json")).map_err(StudyError::Query)?,
                    sample: Assignment::from_json(r.get("uncertain_json")).map_err(StudyError::Query)?,
                    status: r.get("status"),
                    error: r.get("error"),
                    metrics: MetricValues(Metric::ALL.iter().map(|&m| (m, r.get::<Option<f64>, _>(m.column()))).collect()),
                    backward_whirl: r.get::<Option<bool>, _>("backward_whirl"),
                    wall_time_s: r.get("wall_time_s"),
                })
            })
            .collect()
    }

    /// The run with id `id`, if stored.
    pub async fn run_detail(&self, id: i64) -> Result<Option<RunDetail>, StudyError> {
        if !self.has_schema().await? {
            return Ok(None);
        }
        let err = self.err();
        let Some(r) = sqlx::query("SELECT r.study_id, r.summary_json, s.name, s.spec_toml, s.base_case FROM runs r JOIN studies s ON s.id = r.study_id WHERE r.id = ?")
            .bind(id)
            .fetch_optional(&self.pool)
            .await
            .map_err(&err)?
        else {
            return Ok(None);
        };
        let run = self.runs(r.get("study_id")).await?.into_iter().find(|x| x.id == id);
        Ok(run.map(|run| RunDetail {
            run,
            study_name: r.get("name"),
            spec_toml: r.get("spec_toml"),
            base_case_toml: r.get("base_case"),
            summary_json: r.get("summary_json"),
        }))
    }

    /// The decimated history of a run as stored (CSV with a header).
    pub async fn history(&self, run_id: i64) -> Result<Option<String>, StudyError> {
        let row = sqlx::query("SELECT csv FROM histories WHERE run_id = ?").bind(run_id).fetch_optional(&self.pool).await.map_err(self.err())?;
        Ok(row.map(|r| r.get("csv")))
    }

    /// Deletes a study and everything stored with it.
    pub async fn delete(&self, name: &str) -> Result<bool, StudyError> {
        let err = self.err();
        let id = match sqlx::query("SELECT id FROM studies WHERE name = ?").bind(name).fetch_optional(&self.pool).await.map_err(&err)? {
            Some(r) => r.get::<i64, _>("id"),
            None => return Ok(false),
        };
        let mut tx = self.pool.begin_with("BEGIN IMMEDIATE").await.map_err(&err)?;
        for table in ["histories WHERE run_id IN (SELECT id FROM runs WHERE study_id = ?)", "runs WHERE study_id = ?", "design_points WHERE study_id = ?", "studies WHERE id = ?"] {
            sqlx::query(&format!("DELETE FROM {table}")).bind(id).execute(&mut *tx).await.map_err(&err)?;
        }
        tx.commit().await.map_err(&err)?;
        Ok(true)
    }
}

/// Inserts design points from `first_index` on, each with one pending run per
/// sample; `verb` is `INSERT` or `INSERT OR IGNORE` (re-registering a grid).
async fn insert_designs(
    tx: &mut sqlx::Transaction<'_, sqlx::Sqlite>,
    study_id: i64,
    first_index: usize,
    designs: &[Assignment],
    samples: &[Assignment],
    verb: &str,
) -> Result<(), sqlx::Error> {
    for (k, design) in designs.iter().enumerate() {
        let d = (first_index + k) as i64;
        sqlx::query(&format!("{verb} INTO design_points (study_id, design_index, parameters_json) VALUES (?, ?, ?)"))
            .bind(study_id)
            .bind(d)
            .bind(design.to_json())
            .execute(&mut **tx)
            .await?;
        for (s, sample) in samples.iter().enumerate() {
            sqlx::query(&format!(
                "{verb} INTO runs (study_id, design_index, sample_index, uncertain_json, status) VALUES (?, ?, ?, ?, 'pending')"
            ))
            .bind(study_id)
            .bind(d)
            .bind(s as i64)
            .bind(sample.to_json())
            .execute(&mut **tx)
            .await?;
        }
    }
    Ok(())
}

/// Runs a store future to completion on a private current-thread runtime,
/// for callers (the CLI) that are not async.
pub fn blocking<T>(future: impl std::future::Future<Output = T>) -> T {
    tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .expect("a current-thread tokio runtime can always be built")
        .block_on(future)
}

/// Whether a migration error comes from another process migrating the same file.
/// SQLite's "database is busy / locked" (codes 5 and 6).
fn is_busy(e: &sqlx::Error) -> bool {
    let text = e.to_string().to_lowercase();
    text.contains("locked") || text.contains("busy")
}

fn is_race(e: &sqlx::migrate::MigrateError) -> bool {
    use sqlx::migrate::MigrateError;
    let transient = |err: &sqlx::Error| {
        let text = err.to_string().to_lowercase();
        // A second process that read the list of applied migrations before the
        // first one committed re-applies a `CREATE TABLE` or `ADD COLUMN`.
        text.contains("locked")
            || text.contains("busy")
            || text.contains("unique constraint failed: _sqlx_migrations")
            || text.contains("duplicate column name")
            || text.contains("already exists")
    };
    match e {
        MigrateError::Execute(err) | MigrateError::ExecuteMigration(err, _) => transient(err),
        _ => false,
    }
}
