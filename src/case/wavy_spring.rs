//! Building a wavy friction spring support from its case fields (SI inside).

use crate::model::contact::StribeckFriction;
use crate::model::support::wavy_spring::{Reduction, StripSection, WavySpring, WavySpringGeometry};
use crate::model::thermal::SupportResistance;

use super::error::CaseError;
use super::ranges::{in_range, non_negative, positive};
use super::spec::{ReductionSpec, WavySpringSpec};

const MM: f64 = 1e-3;
/// How far the flat pitch may be from the bore's arc before the strip is said not to close.
const MAX_CLOSURE_MISMATCH: f64 = 0.05;

/// The spring around a race of diameter `race_diameter` (m, the bearing's
/// outer diameter when the case does not give one).
pub fn wavy_spring(s: &WavySpringSpec, f: &dyn Fn(&str) -> String, race_diameter: Option<f64>) -> Result<WavySpring, CaseError> {
    let invalid = |field: &str, message: String| CaseError::invalid(f(&format!("support.{field}")), message);
    if !(1..=200).contains(&s.n_bumps) {
        return Err(invalid("n_bumps", format!("must be in [1, 200], got {}", s.n_bumps)));
    }
    if !(s.arc_deg.is_finite() && s.arc_deg > 0.0 && s.arc_deg < 360.0) {
        return Err(invalid("arc_deg", format!("must be in (0, 360) degrees (an open ring), got {}", s.arc_deg)));
    }
    let six = |field: &str, v: &[f64]| -> Result<[f64; 6], CaseError> {
        <[f64; 6]>::try_from(v).map_err(|_| invalid(field, format!("needs the six elements of a bump (Fig. 42), got {} values", v.len())))
    };
    let lengths = six("element_lengths_mm", &s.element_lengths_mm)?;
    for (k, l) in lengths.iter().enumerate() {
        positive(&f(&format!("support.element_lengths_mm[{k}]")), *l)?;
    }
    let angles = six("element_angles_deg", &s.element_angles_deg)?;
    for (k, a) in angles.iter().enumerate() {
        if !(a.is_finite() && a.abs() < 90.0) {
            return Err(invalid(&format!("element_angles_deg[{k}]"), format!("must be in (−90, 90) degrees, got {a}")));
        }
    }
    let nu = s.nu;
    if !(nu.is_finite() && (0.0..0.5).contains(&nu)) {
        return Err(invalid("nu", format!("must be in [0, 0.5), got {nu}")));
    }
    let race_diameter = match (s.race_diameter_mm, race_diameter) {
        (Some(d), _) => positive(&f("support.race_diameter_mm"), d)? * MM,
        (None, Some(d)) => d,
        (None, None) => return Err(invalid("race_diameter_mm", "missing: a ring AB has no outer diameter of its own".into())),
    };
    let deg = std::f64::consts::PI / 180.0;
    let geometry = WavySpringGeometry {
        n_bumps: s.n_bumps,
        section: StripSection {
            youngs_modulus: positive(&f("support.e_pa"), s.e_pa)?,
            poisson_ratio: nu,
            density: positive(&f("support.density_kg_m3"), s.density_kg_m3)?,
            thickness: positive(&f("support.thickness_mm"), s.thickness_mm)? * MM,
            width: positive(&f("support.width_mm"), s.width_mm)? * MM,
        },
        element_lengths: lengths.map(|l| l * MM),
        element_angles: angles.map(|a| a * deg),
        arc: s.arc_deg * deg,
        race_radius: 0.5 * race_diameter,
        gap_direction: s.gap_direction_deg * deg,
    };
    geometry.check().map_err(|m| invalid("element_angles_deg", format!("{m} (element_lengths_mm and element_angles_deg)")))?;
    // The strip must close on the housing: n flat pitches laid on the bore
    // the crests touch cover the arc (Table 6 does within 0.2 %).
    let mismatch = geometry.pitch_radius() / geometry.housing_radius() - 1.0;
    if mismatch.abs() > MAX_CLOSURE_MISMATCH {
        return Err(invalid(
            "n_bumps",
            format!(
                "{} bumps of pitch {:.2} mm cover {}° on a circle of radius {:.1} mm, but the crests sit on a {:.1} mm bore ({:+.1} %): the strip does not close within {} %; change n_bumps, arc_deg or element_lengths_mm",
                s.n_bumps,
                geometry.pitch() / MM,
                s.arc_deg,
                geometry.pitch_radius() / MM,
                geometry.housing_radius() / MM,
                100.0 * mismatch,
                100.0 * MAX_CLOSURE_MISMATCH
            ),
        ));
    }
    let race_k = positive(&f("support.contact_k_n_per_m"), s.contact_k_n_per_m)?;
    let housing_k = if s.housing_rigid { race_k } else { positive(&f("support.housing_k_n_per_m"), s.housing_k_n_per_m)? };
    let mu_dynamic = in_range(&f("support.mu_dynamic"), s.mu_dynamic, 0.0, 10.0)?;
    let friction = StribeckFriction {
        mu_static: s.mu_static.map_or(Ok(mu_dynamic), |m| in_range(&f("support.mu_static"), m, 0.0, 10.0))?,
        mu_dynamic,
        epsilon_f: positive(&f("support.epsilon_f_s_per_m"), s.epsilon_f_s_per_m)?,
        delta_f: non_negative(&f("support.delta_f_s_per_m"), s.delta_f_s_per_m)?,
    };
    let reduction = match s.reduction {
        ReductionSpec::Guyan => Reduction::Guyan,
        ReductionSpec::Full => Reduction::Full,
    };
    WavySpring::new(
        geometry,
        reduction,
        race_k,
        housing_k,
        non_negative(&f("support.contact_damping_ns_per_m"), s.contact_damping_ns_per_m)?,
        non_negative(&f("support.alpha_k_s"), s.alpha_k_s)?,
        friction,
    )
    .map(|mut spring| {
        spring.implicit_friction = s.implicit_friction;
        spring
    })
    .map_err(|m| invalid("reduction", m))
}


/// Thermal resistance of the strip between the outer race and the housing,
/// K/W: each race contact (local node 6) conducts along the strip to the
/// crests on either side (local node 3 of its bump and of the next), a path
/// of L5 + L4 + L3 (= L6 + L1 + L2 for Table 6's symmetric bump) with
/// cross-section b·t; the last race contact has no next crest, so 2n − 1
/// paths in parallel. Contact resistances and the air around the strip are
/// left out: contact resistance would raise it, conduction and convection
/// through the air would lower it (docs/assumptions.md).
pub fn strip_thermal_resistance(s: &WavySpringSpec, k_steel: f64) -> SupportResistance {
    let l = &s.element_lengths_mm;
    let path = if l.len() == 6 { (l[4] + l[3] + l[2]) * MM } else { f64::NAN };
    let paths = (2 * s.n_bumps).saturating_sub(1).max(1) as f64;
    SupportResistance {
        symbol: "R_WFS",
        between: "outer race – housing, along the wavy spring's strip, in series with R_e",
        formula: "L_path / (k b t (2n − 1)), L_path = L5 + L4 + L3 (race contact to the crests either side)",
        value_k_per_w: path / (k_steel * s.width_mm * MM * s.thickness_mm * MM * paths),
    }
}
