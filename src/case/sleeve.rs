//! Builds a sleeve bearing (chapter VI) from its case table: the Table 14
//! material by name with field-by-field overrides, the ring mesh, the mount,
//! the reduction, the heat model and the penalty contact.

use crate::model::bearing::sleeve::{
    NodeContact, RingMesh, SleeveBearing, SleeveHeat, SleeveMaterial, SleeveMount, SleeveReduction, SleeveStructure, MATERIALS,
};

use super::build::{build_friction, check_bore, rayleigh};
use super::error::CaseError;
use super::ranges::{in_range, non_negative, positive};
use super::spec::{FrictionSpec, ReductionSpec, SleeveSpec, SleeveSupportSpec};

const MM: f64 = 1e-3;

/// The named material with the case's overrides.
fn material(s: &SleeveSpec, f: &dyn Fn(&str) -> String) -> Result<SleeveMaterial, CaseError> {
    let base = SleeveMaterial::named(&s.material).ok_or_else(|| {
        CaseError::invalid(f("material"), format!("unknown material `{}`, expected one of {}", s.material, MATERIALS.join(", ")))
    })?;
    let or = |v: Option<f64>, d: f64| v.unwrap_or(d);
    Ok(SleeveMaterial {
        e: positive(&f("e_pa"), or(s.e_pa, base.e))?,
        nu: in_range(&f("nu"), or(s.nu, base.nu), 0.0, 0.4999)?,
        density: positive(&f("density_kg_m3"), or(s.density_kg_m3, base.density))?,
        specific_heat: positive(&f("specific_heat_j_per_kg_k"), or(s.specific_heat_j_per_kg_k, base.specific_heat))?,
        conductivity: positive(&f("conductivity_w_per_m_k"), or(s.conductivity_w_per_m_k, base.conductivity))?,
        expansion: non_negative(&f("expansion_per_k"), or(s.expansion_per_k, base.expansion))?,
        mu_dynamic: base.mu_dynamic,
        yield_strength: positive(&f("yield_strength_pa"), or(s.yield_strength_pa, base.yield_strength))?,
    })
}

pub(super) fn build_sleeve(
    s: &SleeveSpec,
    f: &dyn Fn(&str) -> String,
    at: usize,
    shaft_radius: f64,
    gravity: f64,
) -> Result<SleeveBearing, CaseError> {
    let clearance = positive(&f("clearance_mm"), s.clearance_mm)? * MM;
    let bore = shaft_radius + clearance;
    if let Some(b) = s.bore_mm {
        check_bore(&f("bore_mm"), at, shaft_radius, clearance, b)?;
    }
    let outer = positive(&f("outer_diameter_mm"), s.outer_diameter_mm)? * MM / 2.0;
    if outer <= bore {
        return Err(CaseError::invalid(
            f("outer_diameter_mm"),
            format!("must exceed the bore ({:.3} mm), got {}", 2.0 * bore / MM, s.outer_diameter_mm),
        ));
    }
    let width = positive(&f("width_mm"), s.width_mm)? * MM;
    let mat = material(s, f)?;
    let (n_r, n_c) = (s.mesh.radial, s.mesh.circumferential);
    if !(1..=40).contains(&n_r) {
        return Err(CaseError::invalid(f("mesh.radial"), format!("must be an integer in [1, 40], got {n_r}")));
    }
    if !(8..=400).contains(&n_c) {
        return Err(CaseError::invalid(f("mesh.circumferential"), format!("must be an integer in [8, 400], got {n_c}")));
    }
    let mesh = RingMesh::new(bore, outer, n_r, n_c).map_err(|e| CaseError::invalid(f("mesh"), e))?;
    let mount = match &s.support {
        SleeveSupportSpec::Fixed(_) => SleeveMount::Fixed,
        SleeveSupportSpec::Springs(sp) => {
            if sp.springs == 0 {
                return Err(CaseError::invalid(f("support.springs"), "must be a positive integer, got 0"));
            }
            let share = sp.springs as f64 / n_c as f64;
            SleeveMount::Springs {
                stiffness: positive(&f("support.stiffness_n_per_m"), sp.stiffness_n_per_m)? * share,
                damping: non_negative(&f("support.damping_ns_per_m"), sp.damping_ns_per_m)? * share,
            }
        }
    };
    let damping = rayleigh(&f("damping"), &s.damping)?;
    let reduction = match s.reduction {
        ReductionSpec::Guyan => SleeveReduction::Guyan,
        ReductionSpec::Full => SleeveReduction::Full,
    };
    let cutoff = positive(&f("modal_cutoff_hz"), s.modal_cutoff_hz)?;
    let structure = SleeveStructure::new(mesh, mat.plane_strain(width), mount, damping, reduction, Some(cutoff))
        .map_err(|e| CaseError::invalid(f("mesh"), e))?;
    let heat = if s.thermal.enabled {
        let h = non_negative(&f("thermal.bore_convection_w_per_m2_k"), s.thermal.bore_convection_w_per_m2_k)?;
        Some(SleeveHeat::new(&structure, &mat.conduction(width), h, mat.expansion).map_err(|e| CaseError::invalid(f("thermal"), e))?)
    } else {
        None
    };
    let friction_spec = FrictionSpec {
        mu_static: s.friction.mu_static,
        mu_dynamic: s.friction.mu_dynamic.unwrap_or(mat.mu_dynamic),
        epsilon_f_s_per_m: s.friction.epsilon_f_s_per_m.unwrap_or(1e4),
        delta_f_s_per_m: s.friction.delta_f_s_per_m.unwrap_or(1.0),
    };
    let factor = in_range(&f("penalty_factor"), s.penalty_factor, 1e-2, 1e8)?;
    let contact = NodeContact {
        penalty: factor * structure.largest_stiffness,
        clearance,
        shaft_radius,
        friction: build_friction(&friction_spec, f)?,
    };
    Ok(SleeveBearing::new(s.name.clone(), at, contact, structure, heat, mat, gravity))
}
