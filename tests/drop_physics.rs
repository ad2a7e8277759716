//! Drop simulator against physics: static equilibrium, energy conservation,
//! convergence in tolerance, step, modal truncation and friction regularisation.

use std::path::Path;

use catcher::case::{BuiltCase, Override, load};
use catcher::model::component::Component;
use catcher::sim::{DropStatus, DropSystem, OdeSystem, Rk4, StepObserver, simulate_drop};

fn case(name: &str, sets: &[&str]) -> BuiltCase {
    let overrides: Vec<Override> = sets.iter().map(|s| s.parse().unwrap()).collect();
    load(Path::new(&format!("studies/cases/{name}.toml")), &overrides).unwrap()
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
    // Scale: the energy released by falling through the clearance, m g c.
    let scale = sys.model.rotor.total_mass() * sys.model.gravity * sys.model.bearings[0].clearance();
    // The default (ARK436) at the case's 1e-8, DOPRI5 at 1e-8, ROS34PW2 at 1e-7.
    assert_eq!(c.settings.integrator.name(), "ark436");
    let dopri5 = catcher::sim::Integrator::Dopri5(catcher::sim::Dopri5 { tolerance: 1e-8, ..Default::default() });
    let ros = catcher::sim::Integrator::RosenbrockW(catcher::sim::RosenbrockW { tolerance: 1e-7, ..Default::default() });
    for integrator in [c.settings.integrator, dopri5, ros] {
        let mut log = EnergyLog { sys: &sys, spin, max_drift: 0.0 };
        let stats = integrator.integrate(&sys, 0.0, &y0, 0.05, &mut log).unwrap();
        assert!(stats.steps > 100);
        let name = integrator.name();
        eprintln!("{name}: energy drift {:.3e} J = {:.3e} of m g c", log.max_drift, log.max_drift / scale);
        assert!(log.max_drift / scale < 1e-3, "{name}: energy drift {:.3e} J of m g c = {scale:.3} J", log.max_drift);
    }
}

fn summary(c: &BuiltCase) -> catcher::sim::DropSummary {
    let r = simulate_drop(&c.name, c.model.clone(), &c.settings, &mut |_| {});
    assert_eq!(r.summary.status, DropStatus::Completed, "{:?}", r.summary.error);
    r.summary
}

/// The drop metrics a study stores agree between two runs: peak and
/// whirl-phase mean contact force and the deflection ratio within `rel`, the
/// minimum whirl frequency within `rel`, the backward-whirl duration within
/// 2 ms (the detector's hold) plus `rel`.
fn assert_same_drop(label: &str, a: &catcher::sim::DropSummary, b: &catcher::sim::DropSummary, rel: f64) {
    eprintln!(
        "{label}: peak {:.1}/{:.1} N, whirl mean {:.1}/{:.1} N, min whirl {:.2}/{:.2} Hz, BW {:.4}/{:.4} s, deflection {:.4}/{:.4}",
        a.peak_contact_force_n,
        b.peak_contact_force_n,
        a.whirl_mean_contact_force_n,
        b.whirl_mean_contact_force_n,
        a.min_whirl_frequency_hz,
        b.min_whirl_frequency_hz,
        a.backward_whirl_duration_s,
        b.backward_whirl_duration_s,
        a.max_deflection_ratio,
        b.max_deflection_ratio
    );
    let close = |x: f64, y: f64| (x / y - 1.0).abs() < rel;
    assert!(a.backward_whirl && b.backward_whirl, "{label}: the span reaches backward whirl");
    assert!(close(a.peak_contact_force_n, b.peak_contact_force_n), "{label}: peak force");
    assert!(close(a.whirl_mean_contact_force_n, b.whirl_mean_contact_force_n), "{label}: whirl-phase mean force");
    assert!(close(a.min_whirl_frequency_hz, b.min_whirl_frequency_hz), "{label}: min whirl frequency");
    assert!(close(a.max_deflection_ratio, b.max_deflection_ratio), "{label}: deflection ratio");
    assert!(
        (a.backward_whirl_duration_s - b.backward_whirl_duration_s).abs() < 2e-3 + rel * b.backward_whirl_duration_s,
        "{label}: backward-whirl duration"
    );
}

// 0.1 s: the first impacts, the onset of backward whirl and 0.07 s of it.
const SPAN: &str = "drop.duration_s=0.1";

#[test]
fn halving_the_tolerance_keeps_every_drop_metric() {
    let a = summary(&case("ring-fixed-mu035", &[SPAN, "solver.tolerance=1e-6"]));
    let b = summary(&case("ring-fixed-mu035", &[SPAN, "solver.tolerance=2.5e-7"]));
    assert_same_drop("tolerance 1e-6 vs 2.5e-7", &a, &b, 0.01);
}

#[test]
fn rk4_converges_in_its_step_and_agrees_with_dopri5() {
    // A fixed-step method shows step convergence directly (DOPRI5's step is held by stability).
    let base = [SPAN, "solver.method=\"rk4\""];
    let h2 = summary(&case("ring-fixed-mu035", &[&base[..], &["solver.rk4_step_s=2e-6"]].concat()));
    let h1 = summary(&case("ring-fixed-mu035", &[&base[..], &["solver.rk4_step_s=1e-6"]].concat()));
    assert_same_drop("RK4 h = 2 µs vs 1 µs", &h2, &h1, 0.01);
    let d = summary(&case("ring-fixed-mu035", &[SPAN, "solver.method=\"dopri5\""]));
    assert_same_drop("DOPRI5 vs RK4 1 µs", &d, &h1, 0.01);
    // The default, the IMEX ARK436 at its default tolerance.
    let ark = summary(&case("ring-fixed-mu035", &[SPAN]));
    assert_eq!(ark.integrator, "ark436");
    assert_same_drop("ARK436 vs RK4 1 µs", &ark, &h1, 0.01);
    // The linearly implicit ROS34PW2 at its default tolerance.
    let ros = summary(&case("ring-fixed-mu035", &[SPAN, "solver.method=\"ros34pw2\""]));
    assert_eq!(ros.integrator, "ros34pw2");
    assert_same_drop("ROS34PW2 vs RK4 1 µs", &ros, &h1, 0.01);
    // Work, counted (not timed): the friction slope no longer holds the step,
    // nor the race ringing on the housing (1e9 N/m, in T since issue #13's
    // second round: 58,766 RHS; 78,939 with the housing explicit).
    eprintln!("RHS evaluations: ROS34PW2 {}, ARK436 {}, DOPRI5 {}", ros.rhs_evaluations, ark.rhs_evaluations, d.rhs_evaluations);
    assert!(ros.rhs_evaluations * 4 < d.rhs_evaluations, "ROS34PW2 {} RHS against DOPRI5 {}", ros.rhs_evaluations, d.rhs_evaluations);
    // ARK436 takes as many RHS per step as DOPRI5; with the friction slope
    // implicit, half the steps or fewer (without T its explicit part is held as DOPRI5 is).
    assert!(ark.rhs_evaluations * 2 < d.rhs_evaluations, "ARK436 {} RHS against DOPRI5 {}", ark.rhs_evaluations, d.rhs_evaluations);
}

#[test]
fn modal_truncation_at_the_default_cutoff_matches_the_full_model() {
    let reduced = summary(&case("ring-fixed-mu035", &[SPAN]));
    let doubled = summary(&case("ring-fixed-mu035", &[SPAN, "solver.modal_cutoff_hz=10000"]));
    let full = summary(&case("ring-fixed-mu035", &[SPAN, "solver.full_model=true"]));
    assert_same_drop("5 kHz cut-off vs full", &reduced, &full, 0.02);
    assert_same_drop("10 kHz cut-off vs full", &doubled, &full, 0.02);
}

#[test]
fn friction_regularisation_of_the_cases_matches_the_texts_value() {
    // The shipped cases use ε_f = 100 s/m; the text's 1e4 must give the same drop.
    let ours = summary(&case("ring-fixed-mu035", &[SPAN]));
    let text = summary(&case("ring-fixed-mu035", &[SPAN, "bearing.friction.epsilon_f_s_per_m=1e4"]));
    assert_same_drop("ε_f 100 vs 1e4", &ours, &text, 0.02);
}

#[test]
fn a_free_rotor_keeps_its_lateral_momentum_with_the_shipped_damping_on() {
    // No gravity, no imbalance, no contact: the rotor translates at 1 mm/s
    // (50 µm in 0.05 s, inside the 300 µm clearance). Structural damping acts
    // on the deformation only, so the momentum Σ M ẏ must stay; damping the
    // rigid-body modes (α_M M, ≈ 120 N·s/m to ground) would lose 6 % of it.
    let c = case("ring-fixed-mu035", &["drop.gravity_m_s2=0", "rotor.imbalance.amount_kg_m=0"]);
    assert!(c.model.rotor.damping.alpha_m > 0.0, "the shipped damping has a mass term");
    let sys = DropSystem::new(c.model.clone(), c.settings.modal_cutoff_hz);
    let mass = sys.model.rotor.matrices().mass;
    let n = sys.model.rotor.n_dof();
    let m = sys.n_modes();
    let ones_y = nalgebra::DVector::from_fn(n, |i, _| if i % 4 == 0 { 1.0 } else { 0.0 });
    let mut y0 = sys.initial_state();
    let eta_dot = sys.basis.shapes.transpose() * &mass * (&ones_y * 1e-3);
    y0[m..2 * m].copy_from_slice(eta_dot.as_slice());
    let momentum = |y: &[f64]| {
        let v = &sys.basis.shapes * nalgebra::DVector::from_column_slice(&y[m..2 * m]);
        (ones_y.transpose() * &mass * v)[(0, 0)]
    };
    let p0 = momentum(&y0);
    struct Last(Vec<f64>);
    impl StepObserver for Last {
        fn observe(&mut self, s: &catcher::sim::Step) -> catcher::sim::Control {
            self.0.copy_from_slice(s.y1);
            catcher::sim::Control::Continue
        }
    }
    let mut last = Last(y0.clone());
    c.settings.integrator.integrate(&sys, 0.0, &y0, 0.05, &mut last).unwrap();
    let p1 = momentum(&last.0);
    assert!((p0 - sys.model.rotor.total_mass() * 1e-3).abs() < 1e-9);
    assert!(sys.bearing_report(&last.0, 0).normal_force == 0.0, "no contact");
    assert!((p1 / p0 - 1.0).abs() < 1e-6, "momentum {p0:.6e} → {p1:.6e}");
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

/// At the text's ε_f = 1e4 (eq. 25, Fig. 8) a rolling shaft's slip relaxes
/// within any step (hλ ~ 1e3), and ARK436's step, whose explicit weights are
/// not its last row, ends off its quasi-steady value: the slip chatters about
/// the stick branch and the error estimate holds the step (1.45× the steps of
/// ε_f = 100 over the whirling ring drop's first 0.1 s, with the stage Newton
/// and T fresh after it). Settled at each step's end (`sim::slip_settle`, the
/// default) it takes no more steps than ε_f = 100 (8,754 against 8,896
/// measured), and on the stick manifold (the default, `sim::stick_projection`)
/// fewer still (7,319); its whirl-phase force agrees with ε_f = 100's within
/// 0.5 % (the regularisation is converged). The runs without settling and
/// off the manifold are the mutations, kept in the test.
#[test]
fn the_texts_friction_regularisation_costs_no_more_than_the_shipped_one() {
    let run = |eps: &str, settle: &str, manifold: &str| {
        let c = case(
            "ring-fixed-mu035",
            &[
                "drop.duration_s=0.1",
                &format!("bearing.0.friction.epsilon_f_s_per_m={eps}"),
                &format!("bearing.1.friction.epsilon_f_s_per_m={eps}"),
                &format!("solver.settle_stuck_slips={settle}"),
                &format!("solver.stick_manifold={manifold}"),
            ],
        );
        let r = simulate_drop(&c.name, c.model.clone(), &c.settings, &mut |_| {});
        assert_eq!(r.summary.status, DropStatus::Completed);
        r.summary
    };
    let (shipped, text, off, plain) = (run("100", "true", "true"), run("1e4", "true", "true"), run("1e4", "true", "false"), run("1e4", "false", "false"));
    eprintln!("steps {} at 1e4 on the manifold, {} settled off it, {} plain, {} at 100; whirl force {} vs {}", text.steps, off.steps, plain.steps, shipped.steps, text.whirl_mean_contact_force_n, shipped.whirl_mean_contact_force_n);
    assert!(text.backward_whirl && shipped.backward_whirl && plain.backward_whirl && off.backward_whirl);
    assert!((text.steps as f64) < 0.9 * shipped.steps as f64, "{} steps at 1e4 against {} at 100", text.steps, shipped.steps);
    assert!((text.steps as f64) < 0.9 * off.steps as f64, "{} steps on the stick manifold against {} off it", text.steps, off.steps);
    assert!((off.steps as f64) < 1.1 * shipped.steps as f64, "{} steps at 1e4 settled against {} at 100", off.steps, shipped.steps);
    assert!((plain.steps as f64) > 1.3 * shipped.steps as f64, "without settling {} steps at 1e4 against {} at 100", plain.steps, shipped.steps);
    let (a, b) = (text.whirl_mean_contact_force_n, shipped.whirl_mean_contact_force_n);
    assert!((a / b - 1.0).abs() < 5e-3, "whirl force {a} vs {b}");
}

/// The stick manifold reads each stage's friction terms off its right-hand
/// side's own contact evaluations (`OdeSystem::rhs_with_friction_terms`); they
/// must be the rates and the terms of the two calls apart, at a state in
/// contact with the shaft rolling on the race (ring AB, its own fused path)
/// and on a ball AB (the default path).
#[test]
fn the_friction_terms_read_off_the_right_hand_side_are_those_built_apart() {
    use catcher::sim::LowRankJacobian;
    for name in ["ring-fixed-mu035", "ball-fixed-mu035"] {
        let c = case(name, &["bearing.0.friction.epsilon_f_s_per_m=1e4", "bearing.1.friction.epsilon_f_s_per_m=1e4"]);
        let sys = DropSystem::new(c.model.clone(), c.settings.modal_cutoff_hz);
        // The first millisecond's end with both shafts in contact.
        struct Last(Vec<f64>);
        impl StepObserver for Last {
            fn observe(&mut self, s: &catcher::sim::Step) -> catcher::sim::Control {
                self.0.copy_from_slice(s.y1);
                catcher::sim::Control::Continue
            }
        }
        let mut y = sys.initial_state();
        let mut last = Last(y.clone());
        let (mut t, mut contact) = (0.0, false);
        while !contact && t < 0.05 {
            Rk4 { step: 2e-7 }.integrate(&sys, t, &y, t + 1e-3, &mut last).expect("integrates");
            t += 1e-3;
            y.copy_from_slice(&last.0);
            let mut probe = LowRankJacobian::new(y.len());
            sys.friction_stiff_jacobian(t, &y, &mut probe);
            contact = probe.rank() == 2;
        }
        assert!(contact, "{name}: no state with both shafts in contact");
        let n = y.len();
        let (mut f_apart, mut f_fused) = (vec![0.0; n], vec![0.0; n]);
        let (mut apart, mut fused) = (LowRankJacobian::new(n), LowRankJacobian::new(n));
        sys.rhs(t, &y, &mut f_apart);
        sys.friction_stiff_jacobian(t, &y, &mut apart);
        sys.rhs_with_friction_terms(t, &y, &mut f_fused, &mut fused);
        assert_eq!(f_apart, f_fused, "{name}: rates");
        assert_eq!(apart.rank(), fused.rank());
        let probe: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let (mut qa, mut qf) = (vec![0.0; apart.rank()], vec![0.0; fused.rank()]);
        apart.project(&probe, &mut qa);
        fused.project(&probe, &mut qf);
        assert_eq!(qa, qf, "{name}: gradients");
        let (mut ea, mut ef) = (vec![0.0; n], vec![0.0; n]);
        apart.expand_add(&[1.0, -0.5], &mut ea);
        fused.expand_add(&[1.0, -0.5], &mut ef);
        assert_eq!(ea, ef, "{name}: effects");
        assert!((0..fused.rank()).all(|k| fused.is_saturating(k)), "{name}: only friction terms");
    }
}

/// On the stick manifold (`sim::stick_projection`) a step holds the stuck
/// slips by their constraint, with each stage's own contact geometry; over
/// the whole ring drop at the text's ε_f = 1e4 it must agree with the law's
/// settled step at a tolerance ten times tighter (within 0.004 % of DOPRI5 at
/// 1e-9, docs/validation.md) to 0.02 % in peak force, maximum penetration and
/// AMB deflection ratio, and 0.05 % in whirl-phase force, minimum whirl
/// frequency and backward-whirl duration (measured: 0.001–0.012 %). The
/// mutation with each stage projected along the geometry at the step's start
/// (first-order consistent: the tangent turns with the whirl) is 0.066 % off
/// in peak force and fails.
#[test]
fn the_stick_manifold_step_agrees_with_the_laws_step_at_the_texts_friction_slope() {
    let run = |extra: &[&str]| {
        let mut set = vec!["bearing.0.friction.epsilon_f_s_per_m=1e4", "bearing.1.friction.epsilon_f_s_per_m=1e4"];
        set.extend_from_slice(extra);
        let c = case("ring-fixed-mu035", &set);
        let r = simulate_drop(&c.name, c.model.clone(), &c.settings, &mut |_| {});
        assert_eq!(r.summary.status, DropStatus::Completed);
        r.summary
    };
    let (manifold, reference) = (run(&[]), run(&["solver.stick_manifold=false", "solver.tolerance=3e-7"]));
    eprintln!("steps {} on the manifold, {} reference", manifold.steps, reference.steps);
    assert!(manifold.backward_whirl && reference.backward_whirl);
    let close = |name: &str, a: f64, b: f64, tol: f64| assert!((a / b - 1.0).abs() < tol, "{name}: {a} against {b}");
    close("peak force", manifold.peak_contact_force_n, reference.peak_contact_force_n, 2e-4);
    close("max penetration", manifold.max_penetration_m, reference.max_penetration_m, 2e-4);
    close("deflection ratio", manifold.max_deflection_ratio, reference.max_deflection_ratio, 2e-4);
    close("whirl force", manifold.whirl_mean_contact_force_n, reference.whirl_mean_contact_force_n, 5e-4);
    close("min whirl", manifold.min_whirl_frequency_hz, reference.min_whirl_frequency_hz, 5e-4);
    close("whirl duration", manifold.backward_whirl_duration_s, reference.backward_whirl_duration_s, 5e-4);
}

/// ARS443 ends each step on its last stage, whose friction terms satisfy
/// their own implicit equation, so the slip at a step's end lies on the
/// friction law's stick branch: the text's ε_f = 1e4 then costs it no more
/// steps than ε_f = 100 over the whirling ring drop's first 0.1 s (16,931
/// against 19,366 measured). ARK436, whose explicit weights are not its last
/// row, takes 1.45× (12,916 against 8,896) and fails the ratio (mutation:
/// the method swapped). Its drop agrees with ARK436's at 1e4 (within 0.03 %
/// of DOPRI5 at 1e-9) to 0.5 % in peak force, whirl-phase force and minimum
/// whirl frequency.
#[test]
fn a_step_that_ends_on_its_implicit_stage_makes_the_texts_friction_slope_free() {
    let run = |method: &str, eps: &str| {
        let c = case(
            "ring-fixed-mu035",
            &[
                "drop.duration_s=0.1",
                &format!("solver.method=\"{method}\""),
                &format!("bearing.0.friction.epsilon_f_s_per_m={eps}"),
                &format!("bearing.1.friction.epsilon_f_s_per_m={eps}"),
            ],
        );
        let r = simulate_drop(&c.name, c.model.clone(), &c.settings, &mut |_| {});
        assert_eq!(r.summary.status, DropStatus::Completed);
        r.summary
    };
    let (shipped, text, reference) = (run("ars443", "100"), run("ars443", "1e4"), run("ark436", "1e4"));
    eprintln!("ars443 steps {} at 1e4 vs {} at 100; ark436 at 1e4 {}", text.steps, shipped.steps, reference.steps);
    assert!(text.backward_whirl && shipped.backward_whirl);
    assert!((text.steps as f64) < 1.1 * shipped.steps as f64, "{} steps at 1e4 against {} at 100", text.steps, shipped.steps);
    for (what, a, b) in [
        ("peak force", text.peak_contact_force_n, reference.peak_contact_force_n),
        ("whirl force", text.whirl_mean_contact_force_n, reference.whirl_mean_contact_force_n),
        ("min whirl frequency", text.min_whirl_frequency_hz, reference.min_whirl_frequency_hz),
    ] {
        assert!((a / b - 1.0).abs() < 5e-3, "{what}: ars443 {a} against ark436 {b}");
    }
}

/// The peak contact force and the deepest penetration are the trajectory's,
/// not its step ends': no point of the drop's own history, sampled at 1 MHz
/// from the steps' interpolants (about 18 samples per step here), may exceed
/// them, and the samples come within 5e-4 of them (1 µs apart, they under-read
/// this impact's crest by 1.2e-4). The sleeve case's step ends under-read it by
/// 0.27 % (docs/validation.md, "Peaks read inside the step").
#[test]
fn the_peak_force_is_read_between_the_step_ends() {
    let c = case("sleeve-bronze-mu030", &["drop.duration_s=0.03", "output.sample_rate_hz=1e6"]);
    let r = simulate_drop(&c.name, c.model.clone(), &c.settings, &mut |_| {});
    assert_eq!(r.summary.status, DropStatus::Completed);
    for (i, b) in r.summary.bearings.iter().enumerate() {
        let sampled = |g: &dyn Fn(&catcher::model::component::ContactReport) -> f64| {
            r.history.iter().map(|h| g(&h.contact[i])).fold(f64::NEG_INFINITY, f64::max)
        };
        let (force, depth) = (sampled(&|c| c.normal_force), sampled(&|c| c.penetration));
        eprintln!("{}: peak {} N against {} N sampled; penetration {:e} against {:e} m", b.name, b.peak_contact_force_n, force, b.max_penetration_m, depth);
        assert!(force > 0.0 && depth > 0.0, "{}: the span holds an impact", b.name);
        for (what, peak, sampled) in [("peak force", b.peak_contact_force_n, force), ("penetration", b.max_penetration_m, depth)] {
            assert!(peak >= sampled * (1.0 - 1e-9), "{}: {what} {peak} below a history sample's {sampled}", b.name);
            assert!(peak <= sampled * (1.0 + 5e-4), "{}: {what} {peak} beyond the history's {sampled}", b.name);
        }
    }
}
