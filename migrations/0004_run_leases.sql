-- Issue #14 item 3: a run is claimed by one process (owner "host:pid:start")
-- until lease_until (unix seconds), renewed while it is simulated; a run whose
-- owner died is reclaimed once its lease ran out (at once on the owner's host).
ALTER TABLE runs ADD COLUMN owner TEXT;
ALTER TABLE runs ADD COLUMN lease_until REAL;
