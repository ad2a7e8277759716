//! Physically meaningful magnitudes, by the unit a field name ends in.
//!
//! A case value far outside any machine (a 1e308 mm element, a 1e-300 kg
//! race, E = 1e-300 Pa) passes "finite and positive" yet overflows or
//! underflows the model's matrices: an infinite mass matrix, a NaN first
//! derivative. Each bound below is orders of magnitude beyond real rotors and
//! bearings, and inside what f64 arithmetic of the model carries
//! (docs/assumptions.md, "Input ranges").

use super::error::CaseError;

/// (suffix, smallest positive value, largest value, unit shown). The longest
/// matching suffix wins (`_kg_m2` before `_kg`).
const RANGES: &[(&str, f64, f64, &str)] = &[
    ("_mm", 1e-3, 1e5, "mm"),
    ("_pa", 1e3, 1e13, "Pa"),
    ("_kg_m3", 1.0, 1e5, "kg/m³"),
    ("_kg_m2", 1e-12, 1e6, "kg·m²"),
    ("_kg_m", 1e-15, 1.0, "kg·m"),
    ("_kg", 1e-6, 1e6, "kg"),
    ("_hz", 1e-3, 1e7, "Hz"),
    ("_rpm", 1e-3, 1e6, "rpm"),
    ("_n_per_m", 1e-3, 1e15, "N/m"),
    ("_ns_per_m", 1e-6, 1e12, "N·s/m"),
    ("_s_per_m", 1e-6, 1e9, "s/m"),
    ("_m_per_s", 1e-9, 1e6, "1/s"),
    ("_m_s2", 1e-3, 1e4, "m/s²"),
    ("_w_per_m_k", 1e-3, 1e4, "W/(m·K)"),
    ("_w_per_m2_k", 1e-3, 1e7, "W/(m²·K)"),
    ("_j_per_kg_k", 1.0, 1e5, "J/(kg·K)"),
    ("_per_k", 1e-9, 1e-2, "1/K"),
    ("_cst", 1e-3, 1e6, "cSt"),
    ("_um", 1e-3, 1e5, "µm"),
    ("_s", 1e-12, 1e4, "s"),
];

/// The range of a field, from the unit its name ends in (an index such as
/// `frequencies_hz[0]` is ignored).
pub fn range_of(field: &str) -> Option<(f64, f64, &'static str)> {
    let name = field.strip_suffix(']').and_then(|f| f.rsplit_once('[')).map_or(field, |(name, _)| name);
    RANGES.iter().filter(|(s, ..)| name.ends_with(s)).max_by_key(|(s, ..)| s.len()).map(|&(_, lo, hi, unit)| (lo, hi, unit))
}

/// A value > 0, within its unit's range.
pub fn positive(field: &str, v: f64) -> Result<f64, CaseError> {
    match range_of(field) {
        _ if !(v.is_finite() && v > 0.0) => Err(CaseError::invalid(field, format!("must be > 0, got {}", show(v)))),
        Some((lo, hi, unit)) if !(v >= lo && v <= hi) => Err(out_of_range(field, v, lo, hi, unit)),
        _ => Ok(v),
    }
}

/// A value ≥ 0, at most its unit's largest (any small value is harmless where zero is allowed).
pub fn non_negative(field: &str, v: f64) -> Result<f64, CaseError> {
    match range_of(field) {
        _ if !(v.is_finite() && v >= 0.0) => Err(CaseError::invalid(field, format!("must be ≥ 0, got {}", show(v)))),
        Some((_, hi, unit)) if v > hi => Err(out_of_range(field, v, 0.0, hi, unit)),
        _ => Ok(v),
    }
}

/// A value in `[lo, hi]` (a ratio, a coefficient: no unit to take the range from).
pub fn in_range(field: &str, v: f64, lo: f64, hi: f64) -> Result<f64, CaseError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(v)
    } else {
        Err(CaseError::invalid(field, format!("must be in [{lo}, {hi}], got {}", show(v))))
    }
}

fn out_of_range(field: &str, v: f64, lo: f64, hi: f64, unit: &str) -> CaseError {
    CaseError::invalid(field, format!("must be in [{lo:e}, {hi:e}] {unit} (the physically meaningful range), got {}", show(v)))
}

/// A value as a user wrote it, short: `80`, `0.45`, `1e308`, `1e-320`.
pub fn show(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e7).contains(&v.abs()) { format!("{v:e}") } else { format!("{v}") }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_longest_unit_suffix_decides_and_errors_name_the_field_and_range() {
        assert_eq!(range_of("bearing[0] 'left'.spin_inertia_kg_m2").unwrap().2, "kg·m²");
        assert_eq!(range_of("rotor.damping.frequencies_hz[1]").unwrap().2, "Hz");
        assert_eq!(range_of("bearing[0] 'left'.mass_kg").unwrap().2, "kg");
        assert_eq!(range_of("support.viscosity_pa_s").unwrap().2, "s", "viscosity is checked by the damper");
        assert!(range_of("rotor.nu").is_none());
        assert_eq!(range_of("rotor.element[7].length_mm").unwrap().2, "mm");
        let e = positive("rotor.element[3].length_mm", 1e308).unwrap_err().to_string();
        assert!(e.contains("rotor.element[3].length_mm") && e.contains("[1e-3, 1e5] mm") && e.contains("1e308"), "{e}");
        assert!(positive("bearing[0] 'x'.mass_kg", 1e-300).is_err());
        assert_eq!(non_negative("rotor.imbalance[0].amount_kg_m", 1e-300).unwrap(), 1e-300);
        assert!(non_negative("rotor.imbalance[0].amount_kg_m", 1e300).is_err());
        assert_eq!(positive("rotor.e_pa", 2.1e11).unwrap(), 2.1e11);
        assert_eq!((show(80.0), show(0.45), show(-1e308), show(f64::NAN)), ("80".into(), "0.45".into(), "-1e308".into(), "NaN".into()));
    }
}
