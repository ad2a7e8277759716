-- Issue #16: a shard store (`catcher study shard --index I --of N`) records
-- which slice of its study's runs it holds, so a merge can name the shards
-- whose runs are missing. A run's position is design_index × samples + sample_index.
CREATE TABLE shards (
    study_id     INTEGER PRIMARY KEY REFERENCES studies(id) ON DELETE CASCADE,
    shard_index  INTEGER NOT NULL,
    shard_count  INTEGER NOT NULL,
    samples      INTEGER NOT NULL
);
