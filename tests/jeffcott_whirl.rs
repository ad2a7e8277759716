//! Dry-friction backward whirl of a Jeffcott rotor in a rigid ring against the
//! closed form.
//!
//! **Closed form (Black 1968; Jiang & Ulbrich 2005).** A shaft of radius R
//! rolling without slip inside a fixed ring of clearance c whirls backwards at
//! `ω_w = −Ω R / e`, where `e = c + δ` is the orbit radius (δ the contact
//! penetration). Rolling needs the normal force to stay positive,
//! `N = (m ω_w² − k) e > 0`, i.e. `|ω_w| > ω_n = √(k/m)`; δ follows from N
//! through the line-contact law. The test puts the rotor in that regime
//! (|ω_w| ≈ 2 ω_n) and starts it sliding faster than rolling speed: friction
//! must bring it to rolling, and the whirl must settle at the closed form.

use catcher::model::amb::MagneticBearing;
use catcher::model::bearing::{AuxBearing, DragTorque, RingBearing};
use catcher::model::component::Component;
use catcher::model::contact::{LineContact, ShaftRaceContact, StribeckFriction};
use catcher::model::material::Material;
use catcher::model::rotor::{Disk, Dof, RayleighDamping, Rotor, TimoshenkoElement, dof_index};
use catcher::model::support::{LinearMount, Support};
use catcher::sim::{Dopri5, DropModel, DropSystem, ImexArk, Integrator, RosenbrockW, SolverSettings, run_drop};

const MASS: f64 = 10.0;
const K_EACH: f64 = 5e5;
const RADIUS: f64 = 0.02;
const CLEARANCE: f64 = 2e-4;
const SHAFT_DENSITY: f64 = 7850.0;

fn jeffcott(spin: f64) -> DropModel {
    // A light, very stiff shaft: the rotor is the disk on the two AMB springs.
    let shaft = Material { youngs_modulus: 2e13, poisson_ratio: 0.3, density: SHAFT_DENSITY };
    let e = TimoshenkoElement {
        length: 0.1,
        outer_diameter: 2.0 * RADIUS,
        inner_diameter: 0.0,
        material: shaft,
        shear_coefficient: None,
    };
    let rotor = Rotor {
        elements: vec![e.clone(), e],
        // Large polar inertia: the spin hardly changes while the whirl settles.
        disks: vec![Disk { node: 1, mass: MASS, polar_inertia: 100.0, diametral_inertia: 50.0 }],
        damping: RayleighDamping::default(),
        supports: vec![],
    };
    let contact = LineContact { stiffness: LineContact::palmgren_stiffness(0.02, &Material::steel(), &Material::steel()), damping: 0.0 };
    let ring = RingBearing {
        name: "ring".into(),
        node: 1,
        shaft: ShaftRaceContact {
            clearance: CLEARANCE,
            shaft_radius: RADIUS,
            contact,
            friction: StribeckFriction { mu_static: 0.3, mu_dynamic: 0.3, epsilon_f: 1e3, delta_f: 0.0 },
        },
        mass: 5.0,
        spin_inertia: 1e6, // a ring that does not turn: a stator
        drag: DragTorque::none(),
        support: Support::Fixed(LinearMount::isotropic(1e10, 1e4)),
        gravity: 0.0,
    };
    let amb = |node| MagneticBearing { node, clearance: 1e-3, stiffness: K_EACH, damping: 0.0 };
    DropModel {
        rotor,
        bearings: vec![AuxBearing::Ring(ring)],
        ambs: vec![amb(0), amb(2)],
        imbalances: vec![],
        gravity: 0.0,
        drop_speed: spin,
    }
}

/// Closed-form rolling whirl rate (rad/s, negative) and normal force (N), with
/// the penetration from the normal force solved by fixed-point iteration.
fn rolling_whirl(spin: f64, contact: &LineContact) -> (f64, f64) {
    let m = MASS + 2.0 * 0.1 * SHAFT_DENSITY * std::f64::consts::PI * RADIUS * RADIUS; // disk + shaft
    let k = 2.0 * K_EACH;
    let mut delta = 0.0;
    let mut w = 0.0;
    for _ in 0..50 {
        let e = CLEARANCE + delta;
        w = -spin * RADIUS / e;
        let n = (m * w * w - k) * e;
        delta = (n / contact.stiffness).powf(0.9);
    }
    let e = CLEARANCE + delta;
    (w, (m * w * w - k) * e)
}

#[test]
fn rolling_backward_whirl_settles_at_minus_spin_times_r_over_c() {
    let omega_n = (2.0 * K_EACH / MASS).sqrt();
    let spin = 2.0 * omega_n * CLEARANCE / RADIUS; // rolling whirl at about 2 ω_n
    let model = jeffcott(spin);
    let contact = match &model.bearings[0] {
        AuxBearing::Ring(r) => r.shaft.contact,
        _ => unreachable!(),
    };
    let (expected, expected_force) = rolling_whirl(spin, &contact);
    assert!(expected.abs() > 1.5 * omega_n);

    // Rigid-body modes plus residual flexibility at the loaded nodes: the stiff shaft's
    // bending modes (tens of kHz) play no part in this motion.
    let system = DropSystem::new(model, Some(1000.0));
    let mut y = system.initial_state();
    // Start in contact at the bottom, orbiting backwards 1.5× faster than rolling.
    let m = system.n_modes();
    let mass = system.model.rotor.matrices().mass;
    let n = system.model.rotor.n_dof();
    let mut u = nalgebra::DVector::zeros(n);
    let mut v = nalgebra::DVector::zeros(n);
    for node in 0..3 {
        u[dof_index(node, Dof::Z)] = -CLEARANCE;
        v[dof_index(node, Dof::Y)] = 1.5 * expected * CLEARANCE; // ẏ = ψ̇ e at the bottom
    }
    let eta = system.basis.shapes.transpose() * &mass * u;
    let eta_dot = system.basis.shapes.transpose() * &mass * v;
    y[..m].copy_from_slice(eta.as_slice());
    y[m..2 * m].copy_from_slice(eta_dot.as_slice());

    // The explicit integrator, the linearly implicit one and the IMEX one (the default), with ε_f = 1e3 s/m in T.
    let explicit = Integrator::Dopri5(Dopri5 { tolerance: 1e-7, max_step: 2e-5, ..Dopri5::default() });
    let implicit = Integrator::RosenbrockW(RosenbrockW { tolerance: 3e-6, max_step: 2e-5, ..RosenbrockW::default() });
    let imex = Integrator::ImexArk(ImexArk { tolerance: 3e-6, max_step: 2e-5, ..ImexArk::default() });
    for integrator in [explicit, implicit, imex] {
        eprintln!("{}:", integrator.name());
        check_whirl(&system, &y, integrator, spin, expected, expected_force);
    }
}

fn check_whirl(system: &DropSystem, y: &[f64], integrator: Integrator, spin: f64, expected: f64, expected_force: f64) {
    let settings = SolverSettings { integrator, modal_cutoff_hz: Some(1000.0), duration: 0.3, sample_rate_hz: 2e4 };
    let result = run_drop("jeffcott", system, y, &settings, &mut |_| {});
    let b = &result.summary.bearings[0];
    eprintln!("summary: {:?}", b);
    assert!(b.backward_whirl, "the rotor must whirl backwards");
    // Mean whirl rate over the last 0.1 s.
    let tail: Vec<f64> = result.history.iter().filter(|h| h.t > 0.2).map(|h| h.whirl_hz[0]).collect();
    let mean_hz = tail.iter().sum::<f64>() / tail.len() as f64;
    let expected_hz = expected / (2.0 * std::f64::consts::PI);
    eprintln!("whirl {mean_hz:.3} Hz, closed form {expected_hz:.3} Hz");
    assert!(
        (mean_hz / expected_hz - 1.0).abs() < 0.01,
        "whirl {mean_hz:.2} Hz vs closed form {expected_hz:.2} Hz"
    );
    // Rolling: the slip at the contact has died out.
    let last = result.history.last().unwrap();
    assert!(last.contact[0].slip_velocity.abs() < 0.01 * spin * RADIUS + 1e-4, "slip {}", last.contact[0].slip_velocity);
    // The contact carries the whirling rotor's net centrifugal load: N = (m ω_w² − k) e.
    let tail_force: Vec<f64> = result.history.iter().filter(|h| h.t > 0.2).map(|h| h.contact[0].normal_force).collect();
    let mean_force = tail_force.iter().sum::<f64>() / tail_force.len() as f64;
    eprintln!("normal force {mean_force:.2} N, closed form {expected_force:.2} N");
    assert!((mean_force / expected_force - 1.0).abs() < 0.02, "normal force {mean_force:.2} N vs closed form {expected_force:.2} N");
    let _ = system.model.bearings[0].name();
}
