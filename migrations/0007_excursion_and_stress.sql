-- Issue #17: the shaft's excursion beyond the clearance (the text's sleeve
-- "penetration", every bearing type) and the largest von Mises stress in a
-- bearing's body (sleeve ABs) are metrics of their own.
ALTER TABLE runs ADD COLUMN max_excursion_m REAL;
ALTER TABLE runs ADD COLUMN max_von_mises_pa REAL;
