//! Shard stores: which slice of a study's runs a store holds (migration
//! 0006), so that a merge can name the shards whose runs are missing.

use sqlx::Row;

use super::error::StudyError;
use super::runner::Slice;
use super::store::Store;

impl Store {
    /// Records that this store holds `slice` of study `study_id`. A store
    /// holds one slice of a study: another one is refused.
    pub async fn set_shard(&self, study_id: i64, slice: Slice, samples: usize) -> Result<(), StudyError> {
        let err = self.err();
        let row = sqlx::query("SELECT shard_index, shard_count FROM shards WHERE study_id = ?").bind(study_id).fetch_optional(&self.pool).await.map_err(&err)?;
        if let Some(r) = row {
            let (i, n): (i64, i64) = (r.get("shard_index"), r.get("shard_count"));
            if (i as usize, n as usize) != (slice.index, slice.count) {
                return Err(StudyError::Query(format!(
                    "this store holds shard {i} of {n} of the study, not {} of {}: give each shard its own --db",
                    slice.index, slice.count
                )));
            }
            return Ok(());
        }
        sqlx::query("INSERT INTO shards (study_id, shard_index, shard_count, samples) VALUES (?, ?, ?, ?)")
            .bind(study_id)
            .bind(slice.index as i64)
            .bind(slice.count as i64)
            .bind(samples as i64)
            .execute(&self.pool)
            .await
            .map_err(&err)?;
        Ok(())
    }

    /// (study name, shard count, samples per design) of every study this store holds a shard of.
    pub async fn shard_counts(&self) -> Result<Vec<(String, usize, i64)>, StudyError> {
        let rows = sqlx::query("SELECT s.name, h.shard_count, h.samples FROM shards h JOIN studies s ON s.id = h.study_id")
            .fetch_all(&self.pool)
            .await
            .map_err(self.err())?;
        Ok(rows.into_iter().map(|r| (r.get("name"), r.get::<i64, _>("shard_count") as usize, r.get("samples"))).collect())
    }
}
