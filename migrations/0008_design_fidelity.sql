-- Multi-fidelity studies (#19): each design point's fidelity level is the
-- "fidelity" key of its parameters; this column shows it to SQL readers
-- (NULL in single-fidelity studies), e.g.
--   SELECT fidelity, count(*) FROM design_points GROUP BY fidelity;
ALTER TABLE design_points ADD COLUMN fidelity TEXT
    GENERATED ALWAYS AS (json_extract(parameters_json, '$.fidelity')) VIRTUAL;
