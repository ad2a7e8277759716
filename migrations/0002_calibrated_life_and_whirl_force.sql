-- Issue #10: the calibrated fatigue life is stored beside the uncalibrated
-- life_drops (which studies use), and the whirl-phase mean contact force
-- (mean normal force during counted backward whirl, N) is a metric of its own.
ALTER TABLE runs ADD COLUMN life_drops_calibrated REAL;
ALTER TABLE runs ADD COLUMN whirl_mean_contact_force_n REAL;
