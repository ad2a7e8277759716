//! Validation of a case spec and its conversion to the SI model: every check
//! names the field, the value and what is allowed.

use crate::model::amb::MagneticBearing;
use crate::model::bearing::{AuxBearing, BallBearing, DragTorque, FatigueSettings, RingBearing};
use crate::model::component::Component;
use crate::model::thermal::{BearingThermal, ThermalGeometry};
use crate::model::contact::{LineContact, PointContact, ShaftRaceContact, StribeckFriction};
use crate::model::material::Material;
use crate::model::rotor::{Disk, Imbalance, LinearSupport, RayleighDamping, Rotor, TimoshenkoElement};
use crate::model::support::{LinearMount, Support};
use crate::sim::{ARK436, ARS443, Dopri5, DropModel, ImexArk, Integrator, ROS2, ROS34PW2, Rk4, RosenbrockW, SolverSettings};

/// Default tolerances against a DOPRI5 reference at 1e-8 (docs/validation.md,
/// "Integrators"): DOPRI5 at 1e-7 holds peak force, whirl-phase mean force and
/// minimum whirl frequency within 1 % on every shipped case (at 1e-6 the ball
/// cases were 5–14 % off); ROS34PW2 at 3e-6 does on the whirl cases, not on the
/// bouncing ring-fixed-mu010 (peak force +3.8 %, converged at 1e-7); ARK436
/// at 3e-6 does on every case with a converged answer, the bouncing one
/// included (−0.15 % peak force), at 1.3–2.3× less wall time than DOPRI5.
pub const DOPRI5_TOLERANCE: f64 = 1e-7;
pub const ROS34PW2_TOLERANCE: f64 = 3e-6;
pub const ARK436_TOLERANCE: f64 = 3e-6;
pub const ROS2_TOLERANCE: f64 = 1e-4;

use super::bearing_catalogue::{self, BallGeometry};
use super::error::CaseError;
use super::ranges::{in_range, non_negative, positive};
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
    /// What the user should know about how the inputs were read: ignored
    /// columns of a data file, the accuracy of an interpolated O-ring model.
    pub notes: Vec<String>,
}

fn node(field: &str, n: usize, n_nodes: usize) -> Result<usize, CaseError> {
    if n < n_nodes {
        Ok(n)
    } else {
        Err(CaseError::invalid(field, format!("node {n} is out of range: the rotor has nodes 0..={}", n_nodes - 1)))
    }
}

/// Validates `spec` and builds the model; `default_name` names an unnamed case.
/// Data files named in the case are read relative to the working directory.
pub fn build(spec: &CaseSpec, default_name: &str) -> Result<BuiltCase, CaseError> {
    build_in(spec, default_name, std::path::Path::new("."))
}

/// As [`build`], with data files relative to `base_dir` (the case file's folder).
pub fn build_in(spec: &CaseSpec, default_name: &str, base_dir: &std::path::Path) -> Result<BuiltCase, CaseError> {
    let rotor = build_rotor(&spec.rotor)?;
    let mut notes = Vec::new();
    let n_nodes = rotor.n_nodes();
    let gravity = non_negative("drop.gravity_m_s2", spec.drop.gravity_m_s2)?;

    let mut bearings = Vec::new();
    for (i, b) in spec.bearing.iter().enumerate() {
        if spec.bearing.iter().take(i).any(|o| o.name() == b.name()) {
            return Err(CaseError::invalid(format!("bearing[{i}] '{}'.name", b.name()), "is used by another bearing; names must be unique"));
        }
        let r = match b {
            BearingSpec::Ring(r) => r,
            BearingSpec::Ball(ball) => {
                bearings.push(AuxBearing::Ball(build_ball(ball, i, &rotor, gravity, base_dir, &mut notes)?));
                continue;
            }
            BearingSpec::Sleeve(sleeve) => {
                let f = |name: &str| format!("bearing[{i}] '{}'.{name}", sleeve.name);
                let at = node(&f("node"), sleeve.node, n_nodes)?;
                bearings.push(AuxBearing::Sleeve(Box::new(super::sleeve::build_sleeve(sleeve, &f, at, rotor.surface_radius(at), gravity)?)));
                continue;
            }
        };
        let f = |name: &str| format!("bearing[{i}] '{}'.{name}", r.name);
        let at = node(&f("node"), r.node, n_nodes)?;
        let material = Material {
            youngs_modulus: positive(&f("e_pa"), r.e_pa)?,
            poisson_ratio: in_range(&f("nu"), r.nu, 0.0, 0.4999)?,
            density: 7850.0,
        };
        let shaft = rotor.elements[at.min(n_nodes - 2)].material;
        let width = positive(&f("width_mm"), r.width_mm)? * MM;
        let friction = build_friction(&r.friction, &f)?;
        let drag = build_drag(r.drag.as_ref(), &f, None)?;
        let support = build_support(&r.support, &f, base_dir, &mut notes, None)?;
        bearings.push(AuxBearing::Ring(RingBearing {
            name: r.name.clone(),
            node: at,
            shaft: ShaftRaceContact {
                clearance: positive(&f("clearance_mm"), r.clearance_mm)? * MM,
                shaft_radius: rotor.surface_radius(at),
                contact: LineContact {
                    stiffness: LineContact::palmgren_stiffness(width, &shaft, &material),
                    damping: non_negative(&f("contact_damping_s_per_m"), r.contact_damping_s_per_m)?,
                },
                friction,
            },
            mass: positive(&f("mass_kg"), r.mass_kg)?,
            spin_inertia: positive(&f("spin_inertia_kg_m2"), r.spin_inertia_kg_m2)?,
            drag,
            support,
            gravity,
        }));
    }
    let max_clearance = bearings.iter().map(|b| b.clearance()).fold(0.0, f64::max);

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
    let tolerance = |default: f64| in_range("solver.tolerance", s.tolerance.unwrap_or(default), 1e-12, 1e-2);
    if !(1..=100).contains(&s.jacobian_reuse_steps) {
        let n = s.jacobian_reuse_steps;
        return Err(CaseError::invalid("solver.jacobian_reuse_steps", format!("must be an integer in [1, 100], got {n}")));
    }
    let rosenbrock = |tableau, default| -> Result<Integrator, CaseError> {
        Ok(Integrator::RosenbrockW(RosenbrockW {
            tableau,
            tolerance: tolerance(default)?,
            max_step: positive("solver.max_step_s", s.max_step_s)?,
            jacobian_reuse_steps: s.jacobian_reuse_steps as usize,
            ..RosenbrockW::default()
        }))
    };
    let integrator = match s.method {
        Method::Dopri5 => Integrator::Dopri5(Dopri5 {
            tolerance: tolerance(DOPRI5_TOLERANCE)?,
            max_step: positive("solver.max_step_s", s.max_step_s)?,
            ..Dopri5::default()
        }),
        Method::Rk4 => Integrator::Rk4(Rk4 { step: positive("solver.rk4_step_s", s.rk4_step_s)? }),
        Method::Ros34pw2 => rosenbrock(ROS34PW2, ROS34PW2_TOLERANCE)?,
        Method::Ros2 => rosenbrock(ROS2, ROS2_TOLERANCE)?,
        Method::Ark436 | Method::Ars443 => Integrator::ImexArk(ImexArk {
            tableau: if s.method == Method::Ars443 { ARS443 } else { ARK436 },
            tolerance: tolerance(ARK436_TOLERANCE)?,
            max_step: positive("solver.max_step_s", s.max_step_s)?,
            jacobian_reuse_steps: s.jacobian_reuse_steps as usize,
            settle_stuck_slips: s.settle_stuck_slips,
            stick_manifold: s.stick_manifold,
            ..ImexArk::default()
        }),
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
        notes,
    })
}

pub(super) fn build_friction(fr: &FrictionSpec, f: &dyn Fn(&str) -> String) -> Result<StribeckFriction, CaseError> {
    let mu_dynamic = in_range(&f("friction.mu_dynamic"), fr.mu_dynamic, 0.0, 10.0)?;
    Ok(StribeckFriction {
        mu_static: fr.mu_static.map_or(Ok(mu_dynamic), |m| in_range(&f("friction.mu_static"), m, 0.0, 10.0))?,
        mu_dynamic,
        epsilon_f: positive(&f("friction.epsilon_f_s_per_m"), fr.epsilon_f_s_per_m)?,
        delta_f: non_negative(&f("friction.delta_f_s_per_m"), fr.delta_f_s_per_m)?,
    })
}

/// Palmgren drag; `bearing_pitch_mm` (a ball bearing's) is the default pitch diameter.
fn build_drag(d: Option<&DragSpec>, f: &dyn Fn(&str) -> String, bearing_pitch_mm: Option<f64>) -> Result<DragTorque, CaseError> {
    Ok(match d {
        None => DragTorque::none(),
        Some(d) => DragTorque {
            f0: in_range(&f("drag.f0"), d.f0, 0.0, 1e3)?,
            f1: in_range(&f("drag.f1"), d.f1, 0.0, 1.0)?,
            viscosity_cst: non_negative(&f("drag.viscosity_cst"), d.viscosity_cst)?,
            pitch_diameter: match d.pitch_diameter_mm.or(bearing_pitch_mm) {
                Some(p) => positive(&f("drag.pitch_diameter_mm"), p)? * MM,
                None => return Err(CaseError::invalid(f("drag.pitch_diameter_mm"), "missing: the ring AB has no pitch diameter of its own")),
            },
        },
    })
}

/// `race_diameter`: the outer diameter of the race the support holds, m, where the bearing model knows it.
fn build_support(
    s: &SupportSpec,
    f: &dyn Fn(&str) -> String,
    base_dir: &std::path::Path,
    notes: &mut Vec<String>,
    race_diameter: Option<f64>,
) -> Result<Support, CaseError> {
    Ok(match s {
        SupportSpec::Oring(OringSpec { data, model, squeeze_ratio_percent, n_rings, terms, target_error }) => {
            let model = match (data.is_empty(), model) {
                (false, None) => {
                    let squeeze = squeeze_ratio_percent.ok_or_else(|| {
                        CaseError::invalid(f("support.squeeze_ratio_percent"), "missing: the data are interpolated at this squeeze ratio")
                    })?;
                    let sets = data
                        .iter()
                        .map(|p| crate::fit::OringData::read(&base_dir.join(p)))
                        .collect::<Result<Vec<_>, _>>()
                        .map_err(|m| CaseError::invalid(f("support.data"), m))?;
                    if let Some(n) = terms.filter(|n| !(1..=crate::fit::MAX_POLE_GRID).contains(n)) {
                        return Err(CaseError::invalid(f("support.terms"), format!("must be in [1, {}], got {n}", crate::fit::MAX_POLE_GRID)));
                    }
                    notes.extend(sets.iter().flat_map(|s| s.warnings.iter().cloned()));
                    let at = crate::fit::model_at_squeeze(&sets, squeeze, *terms, positive(&f("support.target_error"), *target_error)?)
                        .map_err(|m| CaseError::invalid(f("support.squeeze_ratio_percent"), m))?;
                    notes.push(format!("{}: {}", f("support"), at.summary()));
                    at.model
                }
                (true, Some(path)) => fitted_model(&base_dir.join(path), *squeeze_ratio_percent, &|m| CaseError::invalid(f("support.model"), m))?,
                _ => {
                    return Err(CaseError::invalid(
                        f("support"),
                        "give `data` (O-ring CSV files, interpolated at squeeze_ratio_percent) or `model` (a fitted model.json), not both",
                    ));
                }
            };
            Support::Oring(crate::model::support::OringMount {
                residues: model.residues(),
                direct: model.direct(),
                rates: model.rates,
                n_rings: in_range(&f("support.n_rings"), *n_rings, 1.0, 100.0)?,
            })
        }
        SupportSpec::Sfd(sfd) => Support::Sfd(super::damper::squeeze_film_damper(sfd, f)?),
        SupportSpec::WavySpring(w) => Support::WavySpring(super::wavy_spring::wavy_spring(w, f, race_diameter)?),
        SupportSpec::Fixed(FixedSpec { stiffness_n_per_m, damping_ns_per_m, horizontal_stiffness_n_per_m, vertical_stiffness_n_per_m }) => {
            Support::Fixed(linear_mount(f, *stiffness_n_per_m, *horizontal_stiffness_n_per_m, *vertical_stiffness_n_per_m, *damping_ns_per_m)?)
        }
        SupportSpec::Spring(SpringSpec { stiffness_n_per_m, damping_ns_per_m, horizontal_stiffness_n_per_m, vertical_stiffness_n_per_m }) => {
            Support::Spring(linear_mount(f, *stiffness_n_per_m, *horizontal_stiffness_n_per_m, *vertical_stiffness_n_per_m, *damping_ns_per_m)?)
        }
    })
}

/// A linear mount: `stiffness_n_per_m` in both directions unless
/// `horizontal_`/`vertical_stiffness_n_per_m` (y / z, gravity along −z) set one.
fn linear_mount(f: &dyn Fn(&str) -> String, k: f64, horizontal: Option<f64>, vertical: Option<f64>, c: f64) -> Result<LinearMount, CaseError> {
    let k = positive(&f("support.stiffness_n_per_m"), k)?;
    let ky = horizontal.map(|h| positive(&f("support.horizontal_stiffness_n_per_m"), h)).transpose()?.unwrap_or(k);
    let kz = vertical.map(|v| positive(&f("support.vertical_stiffness_n_per_m"), v)).transpose()?.unwrap_or(k);
    Ok(LinearMount { stiffness: [ky, kz], damping: non_negative(&f("support.damping_ns_per_m"), c)? })
}

/// A fitted O-ring model from its `model.json`; a squeeze ratio the case
/// states must be the one the model's data were measured at.
fn fitted_model(
    path: &std::path::Path,
    squeeze_ratio_percent: Option<f64>,
    err: &dyn Fn(String) -> CaseError,
) -> Result<crate::fit::RelaxationModel, CaseError> {
    let text = std::fs::read_to_string(path).map_err(|e| err(format!("cannot read '{}': {e}", path.display())))?;
    let json: serde_json::Value = serde_json::from_str(&text).map_err(|e| err(format!("'{}' is not JSON: {e}", path.display())))?;
    let model = crate::fit::RelaxationModel::from_json(&json).map_err(|m| err(format!("'{}': {m}", path.display())))?;
    if let Some(q) = squeeze_ratio_percent {
        let stated = json.pointer("/metadata/squeeze_ratio_percent").and_then(|v| v.as_str()).and_then(|s| s.trim().parse::<f64>().ok());
        match stated {
            Some(m) if (m - q).abs() > 1e-9 => {
                return Err(err(format!(
                    "'{}' was fitted at squeeze_ratio_percent {m}, the case asks for {q}: give the data files to interpolate",
                    path.display()
                )));
            }
            _ => {}
        }
    }
    Ok(model)
}

/// The ball bearing's geometry: the case's fields, else its preset's.
fn ball_geometry(b: &BallSpec, f: &dyn Fn(&str) -> String) -> Result<BallGeometry, CaseError> {
    let preset = match &b.preset {
        None => None,
        Some(name) => Some(bearing_catalogue::ball_bearing(name).ok_or_else(|| {
            CaseError::invalid(f("preset"), format!("unknown bearing '{name}', expected one of {}", bearing_catalogue::NAMES.join(", ")))
        })?),
    };
    let pick = |field: &str, own: Option<f64>, from: fn(&BallGeometry) -> f64| {
        own.or(preset.as_ref().map(from)).ok_or_else(|| {
            CaseError::invalid(f(field), format!("missing: give it, or a `preset` ({})", bearing_catalogue::NAMES.join(", ")))
        })
    };
    let bore_mm = pick("bore_mm", b.bore_mm, |g| g.bore_mm)?;
    let (pitch_diameter_mm, ball_diameter_mm) = (
        pick("pitch_diameter_mm", b.pitch_diameter_mm, |g| g.pitch_diameter_mm)?,
        pick("ball_diameter_mm", b.ball_diameter_mm, |g| g.ball_diameter_mm)?,
    );
    // An outer diameter given in the case is used as given; else the preset's wall, if it has one.
    let outer_ring_thickness_mm = b.outer_ring_thickness_mm.or_else(|| {
        if b.outer_diameter_mm.is_some() { None } else { preset.as_ref().and_then(|g| g.outer_ring_thickness_mm) }
    });
    let outer_diameter_mm = match outer_ring_thickness_mm {
        Some(t) => pitch_diameter_mm + ball_diameter_mm + 2.0 * t,
        None => pick("outer_diameter_mm", b.outer_diameter_mm, |g| g.outer_diameter_mm)?,
    };
    Ok(BallGeometry {
        bore_mm,
        outer_diameter_mm,
        width_mm: pick("width_mm", b.width_mm, |g| g.width_mm)?,
        pitch_diameter_mm,
        ball_diameter_mm,
        n_balls: match b.n_balls {
            Some(n) => n,
            None => pick("n_balls", None, |g| g.n_balls as f64)? as usize,
        },
        outer_ring_thickness_mm,
    })
}

/// Ball bearing from its geometry (section 2.1): masses, spin inertia and the
/// Hertz constants of both ball contacts.
fn build_ball(
    b: &BallSpec,
    i: usize,
    rotor: &Rotor,
    gravity: f64,
    base_dir: &std::path::Path,
    notes: &mut Vec<String>,
) -> Result<BallBearing, CaseError> {
    let f = |name: &str| format!("bearing[{i}] '{}'.{name}", b.name);
    let n_nodes = rotor.n_nodes();
    let at = node(&f("node"), b.node, n_nodes)?;
    let pi = std::f64::consts::PI;
    let material = Material {
        youngs_modulus: positive(&f("e_pa"), b.e_pa)?,
        poisson_ratio: in_range(&f("nu"), b.nu, 0.0, 0.4999)?,
        density: positive(&f("density_kg_m3"), b.density_kg_m3)?,
    };
    let clearance = positive(&f("clearance_mm"), b.clearance_mm)? * MM;
    let g = ball_geometry(b, &f)?;
    let bore = positive(&f("bore_mm"), g.bore_mm)? * MM;
    let shaft_radius = rotor.surface_radius(at);
    check_bore(&f("bore_mm"), at, shaft_radius, clearance, g.bore_mm)?;
    let d = positive(&f("ball_diameter_mm"), g.ball_diameter_mm)? * MM;
    let dm = positive(&f("pitch_diameter_mm"), g.pitch_diameter_mm)? * MM;
    let width = positive(&f("width_mm"), g.width_mm)? * MM;
    if g.n_balls < 3 {
        return Err(CaseError::invalid(f("n_balls"), format!("must be ≥ 3, got {}", g.n_balls)));
    }
    let inner_raceway = dm - d;
    if inner_raceway <= bore {
        return Err(CaseError::invalid(f("pitch_diameter_mm"), format!("pitch minus ball diameter ({:.2} mm) must exceed the bore", inner_raceway / MM)));
    }
    let outer_raceway = dm + d;
    let outer_diameter = match g.outer_ring_thickness_mm {
        Some(t) => outer_raceway + 2.0 * positive(&f("outer_ring_thickness_mm"), t)? * MM,
        None => {
            let od = positive(&f("outer_diameter_mm"), g.outer_diameter_mm)? * MM;
            if od <= outer_raceway {
                return Err(CaseError::invalid(
                    f("outer_diameter_mm"),
                    format!(
                        "{} mm is not larger than the outer raceway (pitch + ball = {:.2} mm); give outer_ring_thickness_mm",
                        g.outer_diameter_mm,
                        outer_raceway / MM
                    ),
                ));
            }
            od
        }
    };
    let f_i = in_range(&f("f_inner"), b.f_inner, 0.5001, 0.6)?;
    let f_o = in_range(&f("f_outer"), b.f_outer, 0.5001, 0.6)?;
    let ring = |outer: f64, inner: f64| material.density * pi / 4.0 * (outer * outer - inner * inner) * width;
    let inner_race_mass = ring(inner_raceway, bore);
    let inner_race_spin_inertia = inner_race_mass * ((inner_raceway / 2.0).powi(2) + (bore / 2.0).powi(2)) / 2.0;
    let shaft = rotor.elements[at.min(n_nodes - 2)].material;
    let ball_mass = material.density * pi * d.powi(3) / 6.0;
    // A damper journal wider than the bearing's OD is a steel sleeve on the
    // outer race, moving with it (docs/assumptions.md, "Squeeze film").
    let sleeve_mass = match &b.support {
        SupportSpec::Sfd(sfd) if sfd.diameter_mm * MM > outer_diameter => {
            material.density * pi / 4.0 * ((sfd.diameter_mm * MM).powi(2) - outer_diameter.powi(2)) * (sfd.length_mm * MM)
        }
        _ => 0.0,
    };
    let outer_race_mass = ring(outer_diameter, outer_raceway) + sleeve_mass;
    let cage_mass = match b.cage_mass_kg {
        Some(m) => non_negative(&f("cage_mass_kg"), m)?,
        None => 0.1 * g.n_balls as f64 * ball_mass,
    };
    let th = &b.thermal;
    let thermal = if th.enabled {
        let housing_d = th.housing_diameter_mm.map_or(outer_diameter + 0.040, |v| v * MM);
        if housing_d <= outer_diameter {
            return Err(CaseError::invalid(f("thermal.housing_diameter_mm"), format!("must exceed the outer diameter ({:.2} mm), got {}", outer_diameter / MM, housing_d / MM)));
        }
        let housing_l = th.housing_length_mm.map_or(2.0 * width, |v| v * MM);
        let shaft_l = positive(&f("thermal.shaft_length_mm"), th.shaft_length_mm)? * MM;
        let cp = positive(&f("thermal.specific_heat_j_per_kg_k"), th.specific_heat_j_per_kg_k)?;
        let rho = material.density;
        let k_steel = positive(&f("thermal.k_steel_w_per_m_k"), th.k_steel_w_per_m_k)?;
        let capacities = [
            rho * pi * (bore / 2.0).powi(2) * shaft_l * cp,
            inner_race_mass * cp,
            g.n_balls as f64 * ball_mass * cp,
            outer_race_mass * cp,
            rho * pi / 4.0 * (housing_d * housing_d - outer_diameter * outer_diameter) * housing_l * cp,
        ];
        Some(BearingThermal::new(ThermalGeometry {
            shaft_radius: bore / 2.0,
            inner_raceway_radius: inner_raceway / 2.0,
            outer_raceway_radius: outer_raceway / 2.0,
            outer_radius: outer_diameter / 2.0,
            housing_radius: housing_d / 2.0,
            housing_length: positive(&f("thermal.housing_length_mm"), housing_l / MM)? * MM,
            width,
            ball_radius: d / 2.0,
            n_balls: g.n_balls,
            shaft_length: shaft_l,
            k_steel,
            k_lubricant: positive(&f("thermal.k_lubricant_w_per_m_k"), th.k_lubricant_w_per_m_k)?,
            h_housing: positive(&f("thermal.h_housing_w_per_m2_k"), th.h_housing_w_per_m2_k)?,
            h_shaft: positive(&f("thermal.h_shaft_w_per_m2_k"), th.h_shaft_w_per_m2_k)?,
            capacities,
            specific_heat: cp,
            expansion: non_negative(&f("thermal.expansion_per_k"), th.expansion_per_k)?,
            poisson: material.poisson_ratio,
            support_resistance: match &b.support {
                SupportSpec::Sfd(sfd) => Some(super::damper::film_thermal_resistance(sfd, &f)?),
                SupportSpec::WavySpring(w) => Some(super::wavy_spring::strip_thermal_resistance(w, k_steel)),
                _ => None,
            },
        }))
    } else {
        None
    };
    let mut bearing = BallBearing {
        thermal,
        name: b.name.clone(),
        node: at,
        shaft: ShaftRaceContact {
            clearance,
            shaft_radius,
            contact: LineContact {
                stiffness: LineContact::palmgren_stiffness(width, &shaft, &material),
                damping: non_negative(&f("contact_damping_s_per_m"), b.contact_damping_s_per_m)?,
            },
            friction: build_friction(&b.friction, &f)?,
        },
        n_balls: g.n_balls,
        ball_diameter: d,
        pitch_diameter: dm,
        diametral_clearance: non_negative(&f("diametral_clearance_um"), b.diametral_clearance_um)? * 1e-6,
        inner_contact: PointContact::new(d / 2.0, d / 2.0, inner_raceway / 2.0, -f_i * d, &material, &material),
        outer_contact: PointContact::new(d / 2.0, d / 2.0, -outer_raceway / 2.0, -f_o * d, &material, &material),
        ball_contact_damping: non_negative(&f("ball_contact_damping_s_per_m"), b.ball_contact_damping_s_per_m)?,
        ball_mass,
        inner_race_mass,
        inner_race_spin_inertia,
        cage_mass,
        race_spin_inertia: 0.0,
        outer_race_mass,
        drag: build_drag(b.drag.as_ref(), &f, Some(g.pitch_diameter_mm))?,
        support: build_support(&b.support, &f, base_dir, notes, Some(outer_diameter))?,
        gravity,
        fatigue: {
            let fs = &b.fatigue;
            if fs.n_segments < 1 {
                return Err(CaseError::invalid(f("fatigue.n_segments"), "must be ≥ 1, got 0"));
            }
            let curve = crate::life::ShearSnCurve {
                coefficient_pa: fs.sn_coefficient_pa,
                exponent: fs.sn_exponent,
                endurance_limit_pa: fs.sn_endurance_limit_pa,
            };
            curve.validate().map_err(|m| CaseError::invalid(f("fatigue"), m))?;
            let calibrated_coefficient_pa =
                fs.calibrated_sn_coefficient_pa.map(|c| positive(&f("fatigue.calibrated_sn_coefficient_pa"), c)).transpose()?;
            FatigueSettings {
                n_segments: fs.n_segments,
                curve,
                calibrated_coefficient_pa,
                surface_friction: in_range(&f("fatigue.surface_friction"), fs.surface_friction, 0.0, 10.0)?,
            }
        },
    };
    bearing.race_spin_inertia = bearing.equivalent_spin_inertia();
    Ok(bearing)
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
            in_drop: s.in_drop,
        });
    }
    let damping = match &r.damping {
        None => RayleighDamping::default(),
        Some(d) => rayleigh("rotor.damping", d)?,
    };
    Ok(Rotor { elements, disks, damping, supports })
}

/// Proportional damping from ratios at two frequencies (eq. 87) or from the
/// coefficients; `field` names the table in errors.
pub(super) fn rayleigh(field: &str, d: &DampingSpec) -> Result<RayleighDamping, CaseError> {
    let f = |name: &str| format!("{field}.{name}");
    match (d.zeta, d.frequencies_hz, d.alpha_m_per_s, d.alpha_k_s) {
        (Some(z), Some([f1, f2]), None, None) => {
            let z = in_range(&f("zeta"), z, 0.0, 10.0)?;
            let f1 = positive(&f("frequencies_hz[0]"), f1)?;
            let f2 = positive(&f("frequencies_hz[1]"), f2)?;
            if f1 == f2 {
                return Err(CaseError::invalid(f("frequencies_hz"), "the two frequencies must differ"));
            }
            let w = 2.0 * std::f64::consts::PI;
            Ok(RayleighDamping::from_two_frequencies(w * f1, z, w * f2, z))
        }
        (None, None, am, ak) if am.is_some() || ak.is_some() => Ok(RayleighDamping {
            alpha_m: non_negative(&f("alpha_m_per_s"), am.unwrap_or(0.0))?,
            alpha_k: non_negative(&f("alpha_k_s"), ak.unwrap_or(0.0))?,
        }),
        _ => Err(CaseError::invalid(
            field,
            "give either `zeta` with `frequencies_hz = [f1, f2]` (eq. 87) or `alpha_m_per_s`/`alpha_k_s`",
        )),
    }
}

/// A bore (mm) must equal the shaft's diameter at node `at` plus twice the clearance.
pub(super) fn check_bore(field: &str, at: usize, shaft_radius: f64, clearance: f64, bore_mm: f64) -> Result<(), CaseError> {
    if (bore_mm * MM / 2.0 - (shaft_radius + clearance)).abs() > 1e-6 {
        return Err(CaseError::invalid(
            field,
            format!(
                "must equal the shaft diameter at node {at} ({:.3} mm) plus twice clearance_mm ({:.3} mm) = {:.3} mm, got {}",
                2.0 * shaft_radius / MM,
                clearance / MM,
                2.0 * (shaft_radius + clearance) / MM,
                bore_mm
            ),
        ));
    }
    Ok(())
}
