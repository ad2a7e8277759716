-- Issue #15: the service's persistent job queue. A job is a submitted study
-- (grid run or optimisation) with the texts it was submitted with, so a
-- restarted server rebuilds it without the submitter. Queued and running
-- jobs are resumed after a restart (the runs already stored are kept).
CREATE TABLE jobs (
    id              INTEGER PRIMARY KEY,
    study_name      TEXT NOT NULL,
    kind            TEXT NOT NULL CHECK (kind IN ('run', 'optimize')),
    spec_toml       TEXT NOT NULL,
    base_case_path  TEXT NOT NULL,   -- where the case's relative file names are read from
    base_case_toml  TEXT NOT NULL,
    options_json    TEXT NOT NULL,   -- {"budget": 12, "batch": 4, "seed": 1} for optimisations
    status          TEXT NOT NULL CHECK (status IN ('queued', 'running', 'done', 'failed', 'cancelled')),
    error           TEXT,
    submitted_at    TEXT NOT NULL,
    started_at      TEXT,
    finished_at     TEXT
);
CREATE INDEX jobs_by_status ON jobs(status, id);
CREATE INDEX jobs_by_study ON jobs(study_name, id);
