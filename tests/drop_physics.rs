//! Drop simulator against physics: static equilibrium, energy conservation,
//! convergence in tolerance, step, modal truncation and friction regularisation.

use std::path::Path;

use catcher::case::{BuiltCase, Override, load};
use catcher::model::component::Component;
use catcher::sim::{DropStatus, DropSystem, Integrator, OdeSystem, Rk4, StepObserver, simulate_drop};

fn case(name: &str, sets: &[&str]) -> BuiltCase {
    let overrides: Vec<Override> = sets.iter().map(|s| s.parse().unwrap()).collect();
    load(Path::new(&format!("studies/cases/{name}.toml")), &overrides).unwrap()
}

fn peak_force(c: &BuiltCase) -> f64 {
    let r = simulate_drop(&c.name, c.model.clone(), &c.settings, &mut |_| {});
    assert_eq!(r.summary.status, DropStatus::Completed, "{:?}", r.summary.error);
    r.summary.peak_contact_force_n
}

#[test]
fn at_zero_speed_the_rotor_settles_on_the_abs_and_they_carry_its_weight() {
    // The AMBs act as dashpots (2e4 N·s/m) so the rotor settles: the shaft's own damping no longer damps its rigid-body motion.
    let c = case("ring-fixed-mu035", &["drop.speed_rpm=0", "drop.duration_s=0.6", "amb.0.c_ns_per_m=2e4", "amb.1.c_ns_per_m=2e4"]);
    let weight = c.model.rotor.total_mass() * c.model.gravity;
    let r = simulate_drop(&c.name, c.model.clone(), &c.settings, &mut |_| {});
    assert_eq!(r.summary.status, DropStatus::Completed);
    // Mean over the last 0.1 s of the vertical contact force components.
    let tail: Vec<_> = r.history.iter().filter(|h| h.t > 0.5).collect();
    let mean: f64 = tail
        .iter()
        .map(|h| {
            h.contact
                .iter()
                .map(|ct| {
                    let p = ct.relative_position;
                    ct.normal_force * (-p[1] / p[0].hypot(p[1]))
                })
                .sum::<f64>()
        })
        .sum::<f64>()
        / tail.len() as f64;
    eprintln!("static: contact {mean:.2} N, weight {weight:.2} N");
    assert!((mean / weight - 1.0).abs() < 0.005, "contact forces {mean:.2} N vs weight {weight:.2} N");
}

/// Records the lateral energy (total minus spin) at every step.
struct EnergyLog<'a> {
    sys: &'a DropSystem,
    spin: f64,
    max_drift: f64,
}
impl StepObserver for EnergyLog<'_> {
    fn observe(&mut self, s: &catcher::sim::Step) -> catcher::sim::Control {
        let e = self.sys.energy(s.y1) - self.spin;
        self.max_drift = self.max_drift.max(e.abs());
        catcher::sim::Control::Continue
    }
}

#[test]
fn without_friction_or_damping_a_drop_conserves_energy() {
    let c = case(
        "ring-fixed-mu035",
        &[
            "bearing.friction.mu_static=0",
            "bearing.friction.mu_dynamic=0",
            "bearing.contact_damping_s_per_m=0",
            "bearing.support.damping_ns_per_m=0",
            "rotor.damping.zeta=0",
            "rotor.imbalance.amount_kg_m=0",
            "solver.tolerance=1e-8",
        ],
    );
    let mut model = c.model.clone();
    for b in &mut model.bearings {
        let catcher::model::bearing::AuxBearing::Ring(r) = b else { panic!("ring case") };
        r.drag = catcher::model::bearing::DragTorque::none();
    }
    let sys = DropSystem::new(model, c.settings.modal_cutoff_hz);
    let y0 = sys.initial_state();
    assert_eq!(sys.energy(&y0), sys.energy(&y0));
    let spin = sys.energy(&y0); // rotor at rest laterally, centred: only spin energy
    let Integrator::Dopri5(d) = c.settings.integrator else { panic!() };
    let mut log = EnergyLog { sys: &sys, spin, max_drift: 0.0 };
    let stats = d.integrate(&sys, 0.0, &y0, 0.05, &mut log).unwrap();
    // Scale: the energy released by falling through the clearance, m g c.
    let scale = sys.model.rotor.total_mass() * sys.model.gravity * sys.model.bearings[0].clearance();
    assert!(stats.steps > 100);
    eprintln!("energy drift {:.3e} J = {:.3e} of m g c", log.max_drift, log.max_drift / scale);
    assert!(log.max_drift / scale < 1e-3, "energy drift {:.3e} J of m g c = {scale:.3} J", log.max_drift);
}

#[test]
fn halving_the_tolerance_changes_peak_force_by_less_than_1_percent() {
    // 0.06 s: the first impacts and the onset of backward whirl, where the peak force occurs.
    let f1 = peak_force(&case("ring-fixed-mu035", &["drop.duration_s=0.06", "solver.tolerance=1e-6"]));
    let f2 = peak_force(&case("ring-fixed-mu035", &["drop.duration_s=0.06", "solver.tolerance=5e-7"]));
    assert!((f1 / f2 - 1.0).abs() < 0.01, "{f1} vs {f2}");
}

#[test]
fn rk4_reference_converges_and_agrees_with_dopri5() {
    let base = ["drop.duration_s=0.06", "solver.method=\"rk4\""];
    let f_a = peak_force(&case("ring-fixed-mu035", &[&base[..], &["solver.rk4_step_s=2e-6"]].concat()));
    let f_b = peak_force(&case("ring-fixed-mu035", &[&base[..], &["solver.rk4_step_s=1e-6"]].concat()));
    assert!((f_a / f_b - 1.0).abs() < 0.01, "RK4 h vs h/2: {f_a} vs {f_b}");
    let f_d = peak_force(&case("ring-fixed-mu035", &["drop.duration_s=0.06"]));
    assert!((f_d / f_b - 1.0).abs() < 0.01, "DOPRI5 {f_d} vs RK4 {f_b}");
}

#[test]
fn modal_truncation_at_the_default_cutoff_matches_the_full_model() {
    let span = "drop.duration_s=0.06";
    let reduced = peak_force(&case("ring-fixed-mu035", &[span]));
    let doubled = peak_force(&case("ring-fixed-mu035", &[span, "solver.modal_cutoff_hz=10000"]));
    let full = peak_force(&case("ring-fixed-mu035", &[span, "solver.full_model=true"]));
    assert!((reduced / full - 1.0).abs() < 0.02, "reduced {reduced} vs full {full}");
    assert!((doubled / full - 1.0).abs() < 0.02, "2x cutoff {doubled} vs full {full}");
}

#[test]
fn friction_regularisation_of_the_cases_matches_the_texts_value() {
    // The shipped cases use ε_f = 100 s/m; the text's 1e4 must give the same drop.
    let span = "drop.duration_s=0.06";
    let c = case("ring-fixed-mu035", &[span]);
    let ours = simulate_drop("a", c.model.clone(), &c.settings, &mut |_| {});
    let c = case("ring-fixed-mu035", &[span, "bearing.friction.epsilon_f_s_per_m=1e4"]);
    let text = simulate_drop("b", c.model.clone(), &c.settings, &mut |_| {});
    let (a, b) = (&ours.summary, &text.summary);
    assert!((a.peak_contact_force_n / b.peak_contact_force_n - 1.0).abs() < 0.01);
    assert!((a.min_whirl_frequency_hz / b.min_whirl_frequency_hz - 1.0).abs() < 0.02);
    assert!(a.backward_whirl && b.backward_whirl, "the span reaches backward whirl");
}

#[test]
fn the_system_reports_its_dimension_and_scales_consistently() {
    let c = case("ring-fixed-mu035", &[]);
    let sys = DropSystem::new(c.model.clone(), c.settings.modal_cutoff_hz);
    assert_eq!(sys.scales().len(), sys.dim());
    assert_eq!(sys.initial_state().len(), sys.dim());
    assert!(sys.n_modes() >= 8, "the reduced rotor keeps rigid-body and the first bending modes");
    let _ = Rk4 { step: 1e-6 };
}

#[test]
fn a_partial_drop_with_the_amb_still_acting_deflects_less() {
    // Table 13 style: the AMBs keep 7.15e6 N/m and 1e4 N·s/m during the drop.
    let span = "drop.duration_s=0.05";
    let failed = simulate_drop("f", case("ring-fixed-mu010", &[span]).model, &case("ring-fixed-mu010", &[span]).settings, &mut |_| {});
    let c = case("ring-fixed-mu010", &[span, "amb.k_n_per_m=7.15e6", "amb.c_ns_per_m=1e4"]);
    let partial = simulate_drop("p", c.model.clone(), &c.settings, &mut |_| {});
    assert_eq!(partial.summary.status, DropStatus::Completed);
    // The AMB springs carry part of the weight: the rotor lands later and softer.
    let first = |s: &catcher::sim::DropSummary| s.bearings[0].first_contact_time_s.unwrap_or(f64::INFINITY);
    assert!(first(&partial.summary) > first(&failed.summary));
    assert!(partial.summary.peak_contact_force_n < failed.summary.peak_contact_force_n);
    assert!(partial.summary.max_deflection_ratio < failed.summary.max_deflection_ratio);
    // Static sag on the AMBs alone: m g / (2 k) = 1003 N / 1.43e7 N/m = 70 µm < 300 µm clearance: no contact at all.
    assert!(partial.summary.peak_contact_force_n == 0.0, "{}", partial.summary.peak_contact_force_n);
}
