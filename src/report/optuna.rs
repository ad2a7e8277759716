//! Export of a study into Optuna's RDB storage (SQLite), so that
//! `optuna-dashboard sqlite:///optuna.db` and `optuna.load_study` open it.
//!
//! One design point is one trial: its parameters are the design variables
//! (Optuna `FloatDistribution`s over the variables' ranges, `log` where the
//! study says so; a categorical variable a `CategoricalDistribution` of its
//! choices, stored as the choice's index as Optuna stores it; a variable
//! inactive under the trial's choice is absent, as Optuna's conditional
//! spaces leave it), its values the study's objectives after the robust
//! aggregate over the uncertain samples (what the optimiser judged), its user
//! attributes every stored metric, and its `constraints` system attribute
//! the constraint values as Optuna reads them (≤ 0 is feasible). A design
//! whose runs all finished is `COMPLETE`; one with a failed run, or without
//! a value for an objective, `FAIL`; one still running `WAITING`.
//! The schema is Optuna 5.1.0's (`optuna_schema.sql`, schema version 12).

use std::path::Path;

use serde_json::{Value, json};
use sqlx::sqlite::{SqliteConnectOptions, SqlitePoolOptions};

use crate::study::StudyError;
use crate::study::aggregate::DesignResult;
use crate::study::metrics::Metric;
use crate::study::spec::{BASELINE_KEY, Sense};
use crate::study::view::StudyView;

const SCHEMA: &str = include_str!("optuna_schema.sql");
/// Optuna's `version_info.schema_version` and alembic revision for the schema above.
pub const OPTUNA_SCHEMA_VERSION: i64 = 12;
pub const OPTUNA_ALEMBIC_REVISION: &str = "v3.2.0.a";
pub const OPTUNA_LIBRARY_VERSION: &str = "5.1.0";

/// What an export wrote.
#[derive(Debug, Clone, serde::Serialize)]
pub struct OptunaExport {
    pub study: String,
    pub trials: usize,
    pub complete: usize,
    pub failed: usize,
    pub waiting: usize,
}

/// The Optuna distribution of each design variable: (path, distribution JSON).
/// A baseline's `at` values widen the range so its trial stays inside it.
fn distributions(view: &StudyView) -> Result<Vec<(String, Value)>, StudyError> {
    let spec = &view.spec;
    spec.design
        .iter()
        .enumerate()
        .map(|(k, v)| {
            if let Some(choices) = &v.choices {
                return Ok((v.path.clone(), json!({"name": "CategoricalDistribution", "attributes": {"choices": choices}})));
            }
            let levels = v.levels_checked(&format!("design[{k}]"), false).unwrap_or_default();
            let (mut low, mut high) = match (v.min, v.max) {
                (Some(lo), Some(hi)) => (lo, hi),
                _ => levels.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x))),
            };
            for b in &spec.baseline {
                if let Some(&at) = b.at.get(k) {
                    (low, high) = (low.min(at), high.max(at));
                }
            }
            let log = v.log && low > 0.0;
            if !(low.is_finite() && high.is_finite()) {
                return Err(StudyError::Query(format!("design[{k}] '{}': no finite range to describe as an Optuna distribution", v.path)));
            }
            Ok((v.path.clone(), json!({"name": "FloatDistribution", "attributes": {"step": null, "low": low, "high": high, "log": log}})))
        })
        .collect()
}

/// Optuna's stored form of an objective value: (value, value_type).
fn stored(v: f64) -> (Option<f64>, &'static str) {
    if v == f64::INFINITY {
        (None, "INF_POS")
    } else if v == f64::NEG_INFINITY {
        (None, "INF_NEG")
    } else {
        (Some(v), "FINITE")
    }
}

/// The trial state of a design.
fn state(d: &DesignResult, objectives: &[Metric]) -> &'static str {
    if d.failed_runs > 0 {
        "FAIL"
    } else if !d.complete {
        "WAITING"
    } else if objectives.iter().any(|&m| d.metrics.get(m).is_none()) {
        "FAIL"
    } else {
        "COMPLETE"
    }
}

/// Writes study `view` into the Optuna storage `out` (created if missing). A
/// study of the same name already there is refused unless `replace`.
pub fn export_optuna(view: &StudyView, out: &Path, replace: bool) -> Result<OptunaExport, StudyError> {
    let name = view.row.name.clone();
    let goals = view.spec.goals()?;
    if goals.is_empty() {
        return Err(StudyError::invalid("objective", format!("study '{name}' has no objective: an Optuna study needs at least one direction")));
    }
    let limits = view.spec.limits()?;
    let objectives: Vec<Metric> = goals.iter().map(|g| g.metric).collect();
    let dists = distributions(view)?;
    let err = |e: sqlx::Error| StudyError::Database { path: out.display().to_string(), message: e.to_string() };
    crate::study::store::blocking(async {
        let fresh = !out.exists();
        let pool = SqlitePoolOptions::new()
            .max_connections(1)
            .connect_with(SqliteConnectOptions::new().filename(out).create_if_missing(true).foreign_keys(true))
            .await
            .map_err(err)?;
        let mut tx = pool.begin().await.map_err(err)?;
        if fresh {
            sqlx::raw_sql(SCHEMA).execute(&mut *tx).await.map_err(err)?;
            sqlx::query("INSERT INTO version_info (version_info_id, schema_version, library_version) VALUES (1, ?, ?)")
                .bind(OPTUNA_SCHEMA_VERSION)
                .bind(OPTUNA_LIBRARY_VERSION)
                .execute(&mut *tx)
                .await
                .map_err(err)?;
            sqlx::query("INSERT INTO alembic_version (version_num) VALUES (?)").bind(OPTUNA_ALEMBIC_REVISION).execute(&mut *tx).await.map_err(err)?;
        } else {
            let version: Option<i64> = sqlx::query_scalar("SELECT schema_version FROM version_info WHERE version_info_id = 1").fetch_optional(&mut *tx).await.map_err(|e| {
                StudyError::Database { path: out.display().to_string(), message: format!("{e} (not an Optuna storage?)") }
            })?;
            if version != Some(OPTUNA_SCHEMA_VERSION) {
                return Err(StudyError::Query(format!(
                    "--out {}: Optuna schema version {version:?}, catcher writes version {OPTUNA_SCHEMA_VERSION} (Optuna {OPTUNA_LIBRARY_VERSION}); use a new file",
                    out.display()
                )));
            }
        }
        let existing: Option<i64> = sqlx::query_scalar("SELECT study_id FROM studies WHERE study_name = ?").bind(&name).fetch_optional(&mut *tx).await.map_err(err)?;
        if let Some(id) = existing {
            if !replace {
                return Err(StudyError::Query(format!("--out {}: already has a study '{name}' (pass --replace to overwrite it)", out.display())));
            }
            for t in [
                "trial_params", "trial_values", "trial_user_attributes", "trial_system_attributes", "trial_intermediate_values", "trial_heartbeats",
            ] {
                sqlx::query(&format!("DELETE FROM {t} WHERE trial_id IN (SELECT trial_id FROM trials WHERE study_id = ?)")).bind(id).execute(&mut *tx).await.map_err(err)?;
            }
            for t in ["trials", "study_directions", "study_user_attributes", "study_system_attributes", "studies"] {
                sqlx::query(&format!("DELETE FROM {t} WHERE study_id = ?")).bind(id).execute(&mut *tx).await.map_err(err)?;
            }
        }
        let study_id: i64 = sqlx::query_scalar("INSERT INTO studies (study_name) VALUES (?) RETURNING study_id").bind(&name).fetch_one(&mut *tx).await.map_err(err)?;
        for (k, g) in goals.iter().enumerate() {
            let direction = if g.sense == Sense::Maximize { "MAXIMIZE" } else { "MINIMIZE" };
            sqlx::query("INSERT INTO study_directions (direction, study_id, objective) VALUES (?, ?, ?)")
                .bind(direction)
                .bind(study_id)
                .bind(k as i64)
                .execute(&mut *tx)
                .await
                .map_err(err)?;
        }
        let study_attrs = [
            ("catcher:objectives", json!(objectives.iter().map(|m| m.column()).collect::<Vec<_>>())),
            ("catcher:constraints", json!(limits.iter().map(|l| json!({"metric": l.metric.column(), "min": l.min, "max": l.max})).collect::<Vec<_>>())),
            ("catcher:description", json!(view.spec.study.description)),
            ("catcher:robust_aggregate", json!(format!("{:?}", view.spec.aggregate.robust).to_lowercase())),
        ];
        for (key, value) in study_attrs {
            sqlx::query("INSERT INTO study_user_attributes (study_id, key, value_json) VALUES (?, ?, ?)")
                .bind(study_id)
                .bind(key)
                .bind(value.to_string())
                .execute(&mut *tx)
                .await
                .map_err(err)?;
        }
        let when = |t: &str| t.replace('T', " ").trim_end_matches('Z').to_string();
        let start = when(&view.row.created_at);
        let end = view.row.finished_at.as_deref().map(when).unwrap_or_else(|| start.clone());
        let mut report = OptunaExport { study: name.clone(), trials: 0, complete: 0, failed: 0, waiting: 0 };
        for (number, d) in view.designs.iter().enumerate() {
            let st = state(d, &objectives);
            let complete = (st != "WAITING").then_some(end.as_str());
            let trial_id: i64 = sqlx::query_scalar(
                "INSERT INTO trials (number, study_id, state, datetime_start, datetime_complete) VALUES (?, ?, ?, ?, ?) RETURNING trial_id",
            )
            .bind(number as i64)
            .bind(study_id)
            .bind(st)
            .bind((st != "WAITING").then_some(start.as_str()))
            .bind(complete)
            .fetch_one(&mut *tx)
            .await
            .map_err(err)?;
            for (path, dist) in &dists {
                let value = match dist["attributes"]["choices"].as_array() {
                    Some(choices) => d.parameters.choice(path).and_then(|c| choices.iter().position(|x| x == c)).map(|i| i as f64),
                    None => d.parameters.get(path),
                };
                let Some(v) = value else { continue };
                sqlx::query("INSERT INTO trial_params (trial_id, param_name, param_value, distribution_json) VALUES (?, ?, ?, ?)")
                    .bind(trial_id)
                    .bind(path)
                    .bind(v)
                    .bind(dist.to_string())
                    .execute(&mut *tx)
                    .await
                    .map_err(err)?;
            }
            if st == "COMPLETE" {
                for (k, &m) in objectives.iter().enumerate() {
                    let (value, kind) = stored(d.metrics.get(m).unwrap_or(f64::NAN));
                    sqlx::query("INSERT INTO trial_values (trial_id, objective, value, value_type) VALUES (?, ?, ?, ?)")
                        .bind(trial_id)
                        .bind(k as i64)
                        .bind(value)
                        .bind(kind)
                        .execute(&mut *tx)
                        .await
                        .map_err(err)?;
                }
                // Optuna's convention: a constraint value ≤ 0 is met. A metric
                // the design lacks violates its constraint (+∞, JSON `Infinity`
                // as Python writes it).
                let constraints: Vec<String> = limits
                    .iter()
                    .flat_map(|l| {
                        let v = d.metrics.get(l.metric);
                        let upper = l.max.map(|hi| v.map_or(f64::INFINITY, |v| v - hi));
                        let lower = l.min.map(|lo| v.map_or(f64::INFINITY, |v| lo - v));
                        upper.into_iter().chain(lower)
                    })
                    .map(|c| if c.is_finite() { json!(c).to_string() } else { "Infinity".into() })
                    .collect();
                if !limits.is_empty() {
                    sqlx::query("INSERT INTO trial_system_attributes (trial_id, key, value_json) VALUES (?, 'constraints', ?)")
                        .bind(trial_id)
                        .bind(format!("[{}]", constraints.join(", ")))
                        .execute(&mut *tx)
                        .await
                        .map_err(err)?;
                }
            }
            let mut attrs: Vec<(String, Value)> = Metric::ALL.iter().filter_map(|&m| Some((m.column().to_string(), json!(d.metrics.get(m)?)))).collect();
            attrs.extend([
                ("design_index".to_string(), json!(d.design_index)),
                ("feasible".to_string(), json!(d.feasible)),
                ("failed_runs".to_string(), json!(d.failed_runs)),
                ("violations".to_string(), json!(d.violations)),
            ]);
            if let Some(b) = d.parameters.get(BASELINE_KEY).filter(|&b| b > 0.0) {
                let label = view.spec.baseline.get(b as usize - 1).map_or(String::new(), |x| x.label.clone());
                attrs.push(("baseline".to_string(), json!(label)));
            }
            for (key, value) in attrs {
                sqlx::query("INSERT INTO trial_user_attributes (trial_id, key, value_json) VALUES (?, ?, ?)")
                    .bind(trial_id)
                    .bind(key)
                    .bind(value.to_string())
                    .execute(&mut *tx)
                    .await
                    .map_err(err)?;
            }
            report.trials += 1;
            match st {
                "COMPLETE" => report.complete += 1,
                "FAIL" => report.failed += 1,
                _ => report.waiting += 1,
            }
        }
        tx.commit().await.map_err(err)?;
        Ok(report)
    })
}
