//! Merging study stores: the shards of a Slurm array job (`catcher study
//! shard`) into one store, or a store's registration into a shard. A study
//! merges only into a study of the same identity (spec, case, input data and
//! physics revision: the same hash). A run finished in the source fills the
//! target's pending run; a run finished in both must agree on its status and
//! every metric, or the merge is refused. Merging twice adds nothing.

use std::path::{Path, PathBuf};

use serde::Serialize;
use sqlx::Row;

use super::error::StudyError;
use super::metrics::Metric;
use super::store::Store;

/// One study of a merge.
#[derive(Debug, Clone, Serialize)]
pub struct MergedStudy {
    pub study: String,
    /// Runs the sources finished that the target did not have finished.
    pub added_runs: usize,
    /// Runs finished in both, with the same results.
    pub already_present: usize,
    /// Runs of the target still not finished, `(design_index, sample_index)`.
    pub missing: Vec<(i64, i64)>,
    /// `Some(N)` when the sources are shards of N.
    pub shard_count: Option<usize>,
    /// The shards whose runs are missing (rerun those alone).
    pub missing_shards: Vec<usize>,
    /// Samples per design, as the shards count positions.
    #[serde(skip)]
    samples: Option<i64>,
}

/// Columns of a run copied between stores: all but the row id, the study id
/// and the claim of the process that simulated it.
async fn run_columns(store: &Store) -> Result<Vec<String>, StudyError> {
    let rows = sqlx::query("SELECT name FROM pragma_table_info('runs')").fetch_all(&store.pool).await.map_err(store.err())?;
    Ok(rows.into_iter().map(|r| r.get::<String, _>("name")).filter(|c| !["id", "study_id", "owner", "lease_until"].contains(&c.as_str())).collect())
}

async fn migrations(store: &Store, schema: &str) -> Result<Vec<i64>, StudyError> {
    let rows = sqlx::query(&format!("SELECT version FROM {schema}._sqlx_migrations ORDER BY version")).fetch_all(&store.pool).await.map_err(store.err())?;
    Ok(rows.into_iter().map(|r| r.get("version")).collect())
}

/// Merges study `name` of the store file `source` into `target` (the study
/// is registered there if absent). Returns (added, already present).
pub async fn merge_study(target: &Store, source: &Path, name: &str) -> Result<(usize, usize), StudyError> {
    let err = target.err();
    let src = source.display().to_string();
    sqlx::query("ATTACH DATABASE ? AS src").bind(&src).execute(&target.pool).await.map_err(&err)?;
    let result = merge_attached(target, &src, name).await;
    sqlx::query("DETACH DATABASE src").execute(&target.pool).await.map_err(&err)?;
    result
}

async fn merge_attached(target: &Store, src: &str, name: &str) -> Result<(usize, usize), StudyError> {
    let err = target.err();
    if migrations(target, "src").await.map_err(|e| StudyError::Query(format!("{src}: not a catcher store ({e})")))? != migrations(target, "main").await? {
        return Err(StudyError::Query(format!("{src} was written by another catcher version (other store migrations): merge with that version")));
    }
    let cols = run_columns(target).await?;
    let mut tx = target.pool.begin_with("BEGIN IMMEDIATE").await.map_err(&err)?;
    let source = sqlx::query("SELECT id, spec_hash FROM src.studies WHERE name = ?").bind(name).fetch_optional(&mut *tx).await.map_err(&err)?;
    let Some(source) = source else { return Err(StudyError::Query(format!("{src} has no study '{name}'"))) };
    let (sid, hash): (i64, String) = (source.get("id"), source.get("spec_hash"));
    let existing = sqlx::query("SELECT id, spec_hash FROM main.studies WHERE name = ?").bind(name).fetch_optional(&mut *tx).await.map_err(&err)?;
    let tid: i64 = match existing {
        Some(row) => {
            if row.get::<String, _>("spec_hash") != hash {
                return Err(StudyError::Query(format!(
                    "study '{name}' in {src} has another identity (spec, case, input data or catcher's physics) than the one in the target store: \
                     shards of one study are run from the same study file and data"
                )));
            }
            row.get("id")
        }
        None => sqlx::query_scalar(
            "INSERT INTO main.studies (name, spec_toml, spec_hash, base_case, code_version, created_at, optimizer_batch) \
             SELECT name, spec_toml, spec_hash, base_case, code_version, created_at, optimizer_batch FROM src.studies WHERE id = ? RETURNING id",
        )
        .bind(sid)
        .fetch_one(&mut *tx)
        .await
        .map_err(&err)?,
    };
    let clash: Option<i64> = sqlx::query_scalar(
        "SELECT s.design_index FROM src.design_points s JOIN main.design_points t ON t.study_id = ? AND t.design_index = s.design_index \
         WHERE s.study_id = ? AND t.parameters_json != s.parameters_json LIMIT 1",
    )
    .bind(tid)
    .bind(sid)
    .fetch_optional(&mut *tx)
    .await
    .map_err(&err)?;
    if let Some(d) = clash {
        return Err(StudyError::Query(format!("design point {d} of study '{name}' has other parameters in {src} than in the target store")));
    }
    sqlx::query("INSERT OR IGNORE INTO main.design_points (study_id, design_index, parameters_json) SELECT ?, design_index, parameters_json FROM src.design_points WHERE study_id = ?")
        .bind(tid)
        .bind(sid)
        .execute(&mut *tx)
        .await
        .map_err(&err)?;

    // Runs finished on both sides must agree.
    let same_result: String = std::iter::once("t.status = s.status".to_string())
        .chain(["error", "backward_whirl"].iter().map(|c| format!("t.{c} IS s.{c}")))
        .chain(Metric::ALL.iter().map(|m| format!("t.{0} IS s.{0}", m.column())))
        .collect::<Vec<_>>()
        .join(" AND ");
    let both = "FROM src.runs s JOIN main.runs t ON t.study_id = ?1 AND t.design_index = s.design_index AND t.sample_index = s.sample_index \
                WHERE s.study_id = ?2 AND s.status IN ('done', 'failed') AND t.status IN ('done', 'failed')";
    let conflict = sqlx::query(&format!("SELECT s.design_index, s.sample_index, t.status AS ts, s.status AS ss {both} AND NOT ({same_result}) LIMIT 1"))
        .bind(tid)
        .bind(sid)
        .fetch_optional(&mut *tx)
        .await
        .map_err(&err)?;
    if let Some(c) = conflict {
        return Err(StudyError::Query(format!(
            "run (design {}, sample {}) of study '{name}' is finished in both {src} ({}) and the target store ({}) with different results: \
             refusing to choose; delete the wrong shard and rerun it",
            c.get::<i64, _>("design_index"),
            c.get::<i64, _>("sample_index"),
            c.get::<String, _>("ss"),
            c.get::<String, _>("ts")
        )));
    }
    let present: i64 = sqlx::query_scalar(&format!("SELECT COUNT(*) {both}")).bind(tid).bind(sid).fetch_one(&mut *tx).await.map_err(&err)?;

    const FINISHED: &str = "SELECT COUNT(*) FROM main.runs WHERE study_id = ? AND status IN ('done', 'failed')";
    let before: i64 = sqlx::query_scalar(FINISHED).bind(tid).fetch_one(&mut *tx).await.map_err(&err)?;
    let list = cols.join(", ");
    let from_s = cols.iter().map(|c| format!("s.{c}")).collect::<Vec<_>>().join(", ");
    // Fill the target's unfinished runs from finished source runs ...
    sqlx::query(&format!(
        "UPDATE main.runs AS t SET ({list}) = (SELECT {from_s} FROM src.runs s WHERE s.study_id = ?2 AND s.design_index = t.design_index AND s.sample_index = t.sample_index), \
         owner = NULL, lease_until = NULL \
         WHERE t.study_id = ?1 AND t.status IN ('pending', 'running') AND EXISTS (SELECT 1 FROM src.runs s WHERE s.study_id = ?2 \
         AND s.design_index = t.design_index AND s.sample_index = t.sample_index AND s.status IN ('done', 'failed'))"
    ))
    .bind(tid)
    .bind(sid)
    .execute(&mut *tx)
    .await
    .map_err(&err)?;
    // ... and add the runs the target does not have (as they are: a pending run stays pending).
    sqlx::query(&format!(
        "INSERT INTO main.runs (study_id, {list}) SELECT ?1, {from_s} FROM src.runs s WHERE s.study_id = ?2 AND NOT EXISTS \
         (SELECT 1 FROM main.runs t WHERE t.study_id = ?1 AND t.design_index = s.design_index AND t.sample_index = s.sample_index)"
    ))
    .bind(tid)
    .bind(sid)
    .execute(&mut *tx)
    .await
    .map_err(&err)?;
    sqlx::query(&format!(
        "UPDATE main.runs SET status = 'pending', started_at = NULL WHERE study_id = ? AND status = 'running' AND owner IS NULL"
    ))
    .bind(tid)
    .execute(&mut *tx)
    .await
    .map_err(&err)?;
    sqlx::query(
        "INSERT INTO main.histories (run_id, sample_rate_hz, csv) SELECT t.id, h.sample_rate_hz, h.csv FROM src.histories h \
         JOIN src.runs s ON s.id = h.run_id JOIN main.runs t ON t.study_id = ?1 AND t.design_index = s.design_index AND t.sample_index = s.sample_index \
         WHERE s.study_id = ?2 AND NOT EXISTS (SELECT 1 FROM main.histories x WHERE x.run_id = t.id)",
    )
    .bind(tid)
    .bind(sid)
    .execute(&mut *tx)
    .await
    .map_err(&err)?;
    let after: i64 = sqlx::query_scalar(FINISHED).bind(tid).fetch_one(&mut *tx).await.map_err(&err)?;
    tx.commit().await.map_err(&err)?;
    Ok(((after - before) as usize, present as usize))
}

/// `catcher study merge --into TARGET SOURCES…`: every study of every source.
pub fn merge(into: &Path, sources: &[PathBuf]) -> Result<Vec<MergedStudy>, StudyError> {
    super::store::blocking(async {
        let target = Store::open(into).await?;
        let mut out: Vec<MergedStudy> = Vec::new();
        for source in sources {
            if source.canonicalize().ok() == into.canonicalize().ok() {
                return Err(StudyError::Query(format!("{} is the target itself", source.display())));
            }
            let s = Store::open_existing(source).await?;
            let names: Vec<String> = s.studies().await?.into_iter().map(|r| r.name).collect();
            if names.is_empty() {
                return Err(StudyError::Query(format!("{} holds no study", source.display())));
            }
            let shards = s.shard_counts().await?;
            drop(s);
            for name in names {
                let (added, present) = merge_study(&target, source, &name).await?;
                let entry = match out.iter_mut().position(|m| m.study == name) {
                    Some(k) => &mut out[k],
                    None => {
                        out.push(MergedStudy { study: name.clone(), added_runs: 0, already_present: 0, missing: vec![], shard_count: None, missing_shards: vec![], samples: None });
                        out.last_mut().expect("just pushed")
                    }
                };
                entry.added_runs += added;
                entry.already_present += present;
                if let Some(&(_, n, samples)) = shards.iter().find(|(s, _, _)| *s == name) {
                    entry.shard_count = Some(n);
                    entry.samples = Some(samples);
                }
            }
        }
        for m in &mut out {
            let row = target.study(&m.study).await?;
            target.finish_if_complete(row.id).await?;
            m.missing = target.runs(row.id).await?.into_iter().filter(|r| r.status == "pending" || r.status == "running").map(|r| (r.design_index, r.sample_index)).collect();
            if let (Some(n), Some(samples)) = (m.shard_count, m.samples) {
                let mut shards: Vec<usize> = m.missing.iter().map(|(d, s)| ((d * samples + s) as usize) % n).collect();
                shards.sort_unstable();
                shards.dedup();
                m.missing_shards = shards;
            }
        }
        Ok(out)
    })
}
