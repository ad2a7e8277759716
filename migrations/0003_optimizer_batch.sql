-- Issue #14 item 6: the batch an optimisation resolved (from the core count
-- when the study gives none) is stored with it, so a resume on another
-- machine or with other --jobs continues the same sequence of points.
ALTER TABLE studies ADD COLUMN optimizer_batch INTEGER;
