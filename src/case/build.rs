//! Validation of a case spec and its conversion to the SI model: every check
//! names the field, the value and what is allowed.

use crate::model::amb::MagneticBearing;
use crate::model::bearing::{AuxBearing, DragTorque, RingBearing};
use crate::model::contact::{LineContact, StribeckFriction};
use crate::model::material::Material;
use crate::model::rotor::{Disk, Imbalance, LinearSupport, RayleighDamping, Rotor, TimoshenkoElement};
use crate::model::support::{LinearMount, Support};
use crate::sim::{Dopri5, DropModel, Integrator, Rk4, SolverSettings};

use super::error::CaseError;
use super::spec::*;

const MM: f64 = 1e-3;
const RPM: f64 = 2.0 * std::f64::consts::PI / 60.0;

/// A case ready to run.
#[derive(Debug, Clone)]
pub struct BuiltCase {
    pub name: String,
    pub description: String,
    pub model: DropModel,
    pub settings: SolverSettings,
    pub spec: CaseSpec,
}

fn positive(field: &str, v: f64) -> Result<f64, CaseError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(CaseError::invalid(field, format!("must be > 0, got {v}")))
    }
}

fn non_negative(field: &str, v: f64) -> Result<f64, CaseError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(CaseError::invalid(field, format!("must be ≥ 0, got {v}")))
    }
}

fn in_range(field: &str, v: f64, lo: f64, hi: f64) -> Result<f64, CaseError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(v)
    } else {
        Err(CaseError::invalid(field, format!("must be in [{lo}, {hi}], got {v}")))
    }
}

fn node(field: &str, n: usize, n_nodes: usize) -> Result<usize, CaseError> {
    if n < n_nodes {
        Ok(n)
    } else {
        Err(CaseError::invalid(field, format!("node {n} is out of range: the rotor has nodes 0..={}", n_nodes - 1)))
    }
}

/// Validates `spec` and builds the model; `default_name` names an unnamed case.
pub fn build(spec: &CaseSpec, default_name: &str) -> Result<BuiltCase, CaseError> {
    let rotor = build_rotor(&spec.rotor)?;
    let n_nodes = rotor.n_nodes();
    let gravity = non_negative("drop.gravity_m_s2", spec.drop.gravity_m_s2)?;

    let mut bearings = Vec::new();
    for (i, b) in spec.bearing.iter().enumerate() {
        let BearingSpec::Ring(r) = b;
        let f = |name: &str| format!("bearing[{i}] '{}'.{name}", r.name);
        if spec.bearing.iter().take(i).any(|o| o.name() == r.name) {
            return Err(CaseError::invalid(f("name"), "is used by another bearing; names must be unique"));
        }
        let at = node(&f("node"), r.node, n_nodes)?;
        let material = Material {
            youngs_modulus: positive(&f("e_pa"), r.e_pa)?,
            poisson_ratio: in_range(&f("nu"), r.nu, 0.0, 0.4999)?,
            density: 7850.0,
        };
        let shaft = rotor.elements[at.min(n_nodes - 2)].material;
        let width = positive(&f("width_mm"), r.width_mm)? * MM;
        let fr = &r.friction;
        let friction = StribeckFriction {
            mu_static: non_negative(&f("friction.mu_static"), fr.mu_static)?,
            mu_dynamic: non_negative(&f("friction.mu_dynamic"), fr.mu_dynamic)?,
            epsilon_f: positive(&f("friction.epsilon_f_s_per_m"), fr.epsilon_f_s_per_m)?,
            delta_f: non_negative(&f("friction.delta_f_s_per_m"), fr.delta_f_s_per_m)?,
        };
        let drag = match &r.drag {
            None => DragTorque::none(),
            Some(d) => DragTorque {
                f0: non_negative(&f("drag.f0"), d.f0)?,
                f1: non_negative(&f("drag.f1"), d.f1)?,
                viscosity_cst: non_negative(&f("drag.viscosity_cst"), d.viscosity_cst)?,
                pitch_diameter: positive(&f("drag.pitch_diameter_mm"), d.pitch_diameter_mm)? * MM,
            },
        };
        let support = match &r.support {
            SupportSpec::Fixed { stiffness_n_per_m, damping_ns_per_m } => Support::Fixed(LinearMount {
                stiffness: positive(&f("support.stiffness_n_per_m"), *stiffness_n_per_m)?,
                damping: non_negative(&f("support.damping_ns_per_m"), *damping_ns_per_m)?,
            }),
            SupportSpec::Spring { stiffness_n_per_m, damping_ns_per_m } => Support::Spring(LinearMount {
                stiffness: positive(&f("support.stiffness_n_per_m"), *stiffness_n_per_m)?,
                damping: non_negative(&f("support.damping_ns_per_m"), *damping_ns_per_m)?,
            }),
        };
        bearings.push(AuxBearing::Ring(RingBearing {
            name: r.name.clone(),
            node: at,
            clearance: positive(&f("clearance_mm"), r.clearance_mm)? * MM,
            shaft_radius: rotor.surface_radius(at),
            mass: positive(&f("mass_kg"), r.mass_kg)?,
            spin_inertia: positive(&f("spin_inertia_kg_m2"), r.spin_inertia_kg_m2)?,
            contact: LineContact {
                stiffness: LineContact::palmgren_stiffness(width, &shaft, &material),
                damping: non_negative(&f("contact_damping_s_per_m"), r.contact_damping_s_per_m)?,
            },
            friction,
            drag,
            support,
            gravity,
        }));
    }
    let max_clearance = bearings.iter().map(|b| match b {
        AuxBearing::Ring(r) => r.clearance,
    });
    let max_clearance = max_clearance.fold(0.0, f64::max);

    let mut ambs = Vec::new();
    for (i, a) in spec.amb.iter().enumerate() {
        let f = |name: &str| format!("amb[{i}].{name}");
        let clearance = positive(&f("clearance_mm"), a.clearance_mm)? * MM;
        if clearance <= max_clearance {
            return Err(CaseError::invalid(
                f("clearance_mm"),
                format!(
                    "must exceed the auxiliary-bearing clearance ({} mm) for the deflection ratio (eq. 79), got {}",
                    max_clearance / MM,
                    a.clearance_mm
                ),
            ));
        }
        ambs.push(MagneticBearing {
            node: node(&f("node"), a.node, n_nodes)?,
            clearance,
            stiffness: non_negative(&f("k_n_per_m"), a.k_n_per_m)?,
            damping: non_negative(&f("c_ns_per_m"), a.c_ns_per_m)?,
        });
    }

    let mut imbalances = Vec::new();
    for (i, u) in spec.rotor.imbalance.iter().enumerate() {
        let f = |name: &str| format!("rotor.imbalance[{i}].{name}");
        imbalances.push(Imbalance {
            node: node(&f("node"), u.node, n_nodes)?,
            amount: non_negative(&f("amount_kg_m"), u.amount_kg_m)?,
            phase: u.phase_deg.to_radians(),
        });
    }

    let drop_speed = non_negative("drop.speed_rpm", spec.drop.speed_rpm)? * RPM;
    let duration = positive("drop.duration_s", spec.drop.duration_s)?;
    let s = &spec.solver;
    let integrator = match s.method {
        Method::Dopri5 => Integrator::Dopri5(Dopri5 {
            tolerance: in_range("solver.tolerance", s.tolerance, 1e-12, 1e-2)?,
            max_step: positive("solver.max_step_s", s.max_step_s)?,
            ..Dopri5::default()
        }),
        Method::Rk4 => Integrator::Rk4(Rk4 { step: positive("solver.rk4_step_s", s.rk4_step_s)? }),
    };
    let settings = SolverSettings {
        integrator,
        modal_cutoff_hz: if s.full_model { None } else { Some(positive("solver.modal_cutoff_hz", s.modal_cutoff_hz)?) },
        duration,
        sample_rate_hz: positive("output.sample_rate_hz", spec.output.sample_rate_hz)?,
    };

    Ok(BuiltCase {
        name: spec.case.name.clone().unwrap_or_else(|| default_name.to_string()),
        description: spec.case.description.clone(),
        model: DropModel { rotor, bearings, ambs, imbalances, gravity, drop_speed },
        settings,
        spec: spec.clone(),
    })
}

fn build_rotor(r: &RotorSpec) -> Result<Rotor, CaseError> {
    let e = positive("rotor.e_pa", r.e_pa)?;
    let nu = match (r.nu, r.g_pa) {
        (Some(nu), None) => in_range("rotor.nu", nu, 0.0, 0.4999)?,
        (None, Some(g)) => in_range("rotor.g_pa (as ν = E/2G − 1)", e / (2.0 * positive("rotor.g_pa", g)?) - 1.0, 0.0, 0.4999)?,
        (Some(_), Some(_)) => return Err(CaseError::invalid("rotor.nu", "give either nu or g_pa, not both")),
        (None, None) => return Err(CaseError::invalid("rotor.nu", "missing: give nu or g_pa")),
    };
    let material = Material { youngs_modulus: e, poisson_ratio: nu, density: positive("rotor.density_kg_m3", r.density_kg_m3)? };
    if r.element.is_empty() {
        return Err(CaseError::invalid("rotor.element", "the rotor needs at least one [[rotor.element]]"));
    }
    let kappa = r.shear_coefficient.map(|k| positive("rotor.shear_coefficient", k)).transpose()?;
    let mut elements = Vec::new();
    for (i, el) in r.element.iter().enumerate() {
        let f = |name: &str| format!("rotor.element[{i}].{name}");
        let od = positive(&f("od_mm"), el.od_mm)?;
        let id = non_negative(&f("id_mm"), el.id_mm)?;
        if id >= od {
            return Err(CaseError::invalid(f("id_mm"), format!("must be smaller than od_mm ({od}), got {id}")));
        }
        elements.push(TimoshenkoElement {
            length: positive(&f("length_mm"), el.length_mm)? * MM,
            outer_diameter: od * MM,
            inner_diameter: id * MM,
            material,
            shear_coefficient: kappa,
        });
    }
    let n_nodes = elements.len() + 1;
    let mut disks = Vec::new();
    for (i, d) in r.disk.iter().enumerate() {
        let f = |name: &str| format!("rotor.disk[{i}].{name}");
        disks.push(Disk {
            node: node(&f("node"), d.node, n_nodes)?,
            mass: non_negative(&f("mass_kg"), d.mass_kg)?,
            polar_inertia: non_negative(&f("ip_kg_m2"), d.ip_kg_m2)?,
            diametral_inertia: non_negative(&f("id_kg_m2"), d.id_kg_m2)?,
        });
    }
    let mut supports = Vec::new();
    for (i, s) in r.support.iter().enumerate() {
        let f = |name: &str| format!("rotor.support[{i}].{name}");
        supports.push(LinearSupport {
            node: node(&f("node"), s.node, n_nodes)?,
            stiffness: non_negative(&f("k_n_per_m"), s.k_n_per_m)?,
            damping: non_negative(&f("c_ns_per_m"), s.c_ns_per_m)?,
        });
    }
    let damping = match &r.damping {
        None => RayleighDamping::default(),
        Some(d) => match (d.zeta, d.frequencies_hz, d.alpha_m_per_s, d.alpha_k_s) {
            (Some(z), Some([f1, f2]), None, None) => {
                let z = non_negative("rotor.damping.zeta", z)?;
                let f1 = positive("rotor.damping.frequencies_hz[0]", f1)?;
                let f2 = positive("rotor.damping.frequencies_hz[1]", f2)?;
                if f1 == f2 {
                    return Err(CaseError::invalid("rotor.damping.frequencies_hz", "the two frequencies must differ"));
                }
                let w = 2.0 * std::f64::consts::PI;
                RayleighDamping::from_two_frequencies(w * f1, z, w * f2, z)
            }
            (None, None, am, ak) if am.is_some() || ak.is_some() => RayleighDamping {
                alpha_m: non_negative("rotor.damping.alpha_m_per_s", am.unwrap_or(0.0))?,
                alpha_k: non_negative("rotor.damping.alpha_k_s", ak.unwrap_or(0.0))?,
            },
            _ => {
                return Err(CaseError::invalid(
                    "rotor.damping",
                    "give either `zeta` with `frequencies_hz = [f1, f2]` (eq. 87) or `alpha_m_per_s`/`alpha_k_s`",
                ));
            }
        },
    };
    Ok(Rotor { elements, disks, damping, supports })
}
