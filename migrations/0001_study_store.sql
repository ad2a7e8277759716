-- catcher study store. One row per study, per design point, per run
-- (design × uncertain sample). Metrics are plain columns so the sqlite3 shell
-- can query them; NULL means "not computed by this model" (e.g. life_drops for
-- a bearing type without a fatigue model).

CREATE TABLE studies (
    id            INTEGER PRIMARY KEY,
    name          TEXT NOT NULL UNIQUE,
    spec_toml     TEXT NOT NULL,          -- the study file as given
    spec_hash     TEXT NOT NULL,          -- sha256 of spec + base case text
    base_case     TEXT NOT NULL,          -- the base case file as read
    code_version  TEXT NOT NULL,
    created_at    TEXT NOT NULL,          -- RFC 3339 UTC
    finished_at   TEXT
);

CREATE TABLE design_points (
    study_id        INTEGER NOT NULL REFERENCES studies(id) ON DELETE CASCADE,
    design_index    INTEGER NOT NULL,
    parameters_json TEXT NOT NULL,        -- {"bearing.support.stiffness_n_per_m": 5e8, ...}
    PRIMARY KEY (study_id, design_index)
);

CREATE TABLE runs (
    id                         INTEGER PRIMARY KEY,
    study_id                   INTEGER NOT NULL REFERENCES studies(id) ON DELETE CASCADE,
    design_index               INTEGER NOT NULL,
    sample_index               INTEGER NOT NULL,
    uncertain_json             TEXT NOT NULL,   -- {"bearing.friction.mu_dynamic": 0.35}
    status                     TEXT NOT NULL CHECK (status IN ('pending', 'running', 'done', 'failed')),
    error                      TEXT,
    life_drops                 REAL,
    peak_contact_force_n       REAL,
    max_deflection_ratio       REAL,
    max_penetration_m          REAL,
    backward_whirl             INTEGER,
    backward_whirl_duration_s  REAL,
    min_whirl_frequency_hz     REAL,
    max_temperature_rise_k     REAL,
    race_spin_up_time_s        REAL,
    final_rotor_speed_rpm      REAL,
    simulated_time_s           REAL,
    steps                      INTEGER,
    rhs_evaluations            INTEGER,
    wall_time_s                REAL,
    summary_json               TEXT,
    started_at                 TEXT,
    finished_at                TEXT,
    UNIQUE (study_id, design_index, sample_index),
    FOREIGN KEY (study_id, design_index) REFERENCES design_points(study_id, design_index)
);
CREATE INDEX runs_by_status ON runs(study_id, status);

-- Decimated time series of a run, for plotting later: CSV text with a header.
CREATE TABLE histories (
    run_id          INTEGER PRIMARY KEY REFERENCES runs(id) ON DELETE CASCADE,
    sample_rate_hz  REAL NOT NULL,
    csv             TEXT NOT NULL
);
