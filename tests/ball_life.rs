//! Fatigue life and heat of the ball AB's inner race (sections 2.3–2.4) on the
//! section 2.5 and 3.3 cases, and the life bookkeeping against hand
//! calculations on known stress histories.

use std::path::Path;

use catcher::case::{Override, load};
use catcher::life::{InnerRaceDamage, ShearSnCurve};
use catcher::model::bearing::{AuxBearing, BallBearing, BallLoad};
use catcher::sim::{DropResult, DropStatus, simulate_drop};

fn case(name: &str, sets: &[&str]) -> catcher::case::BuiltCase {
    let o: Vec<Override> = sets.iter().map(|s| s.parse().unwrap()).collect();
    load(Path::new(&format!("studies/cases/{name}.toml")), &o).unwrap()
}

fn run(name: &str, sets: &[&str]) -> DropResult {
    let c = case(name, sets);
    let r = simulate_drop(&c.name, c.model.clone(), &c.settings, &mut |_| {});
    assert_eq!(r.summary.status, DropStatus::Completed, "{:?}", r.summary.error);
    r
}

fn ball_bearing(sets: &[&str]) -> BallBearing {
    match case("ball-fixed-mu035", sets).model.bearings.remove(0) {
        AuxBearing::Ball(b) => b,
        _ => panic!("ball case"),
    }
}

#[test]
fn a_train_of_ball_passes_gives_the_hand_calculated_life_with_the_published_curve() {
    // One ball at a constant 5 kN sweeps the inner race three times (race turning
    // under a fixed ball): every segment sees three passes, each a reversal
    // +τ0 → −τ0 of the orthogonal shear, i.e. one cycle of amplitude τ0.
    let b = ball_bearing(&["bearing.fatigue.n_segments=20"]);
    let q = 5000.0;
    let mut tracker = InnerRaceDamage::new(&b);
    let steps_per_turn = 20 * 40;
    for i in 0..3 * steps_per_turn {
        let race_angle = -(i as f64) * 2.0 * std::f64::consts::PI / steps_per_turn as f64;
        tracker.record(i as f64 * 1e-5, race_angle, &[BallLoad { angle: 1e-6, inner: q, outer: q }]);
    }
    let report = tracker.report();
    // Hand: the segment's history is 0, +τ0, −τ0, +τ0, −τ0, +τ0, −τ0, 0. ASTM
    // rainflow: two full cycles of range 2τ0, and the residue 0, +τ0, −τ0, 0 as
    // half cycles of ranges τ0, 2τ0, τ0 — so 2.5 cycles of amplitude τ0 and one
    // of amplitude τ0/2. τ0 from Hertz at Q; Basquin on the published curve
    // τ_f' = 2.58 GPa, b = −1/10.1: N = ½ (τ_a/τ_f')^(1/b).
    let tau0 = b.inner_contact.under_load(q).orthogonal_shear;
    let curve = ShearSnCurve::bearing_steel();
    let n = |amp: f64| 0.5 * (amp / curve.coefficient_pa).powf(1.0 / curve.exponent);
    let hand_life = 1.0 / (2.5 / n(tau0) + 1.0 / n(0.5 * tau0));
    assert!((report.fatigue_life_drops / hand_life - 1.0).abs() < 1e-6, "{} vs hand {hand_life}", report.fatigue_life_drops);
    let counted: f64 = report.worst_segment_cycles.iter().filter(|c| (c.range / (2.0 * tau0) - 1.0).abs() < 1e-9).map(|c| c.count).sum();
    assert!((counted - 2.5).abs() < 1e-9, "{:?}", report.worst_segment_cycles);
    // The calibrated figure stands beside it, from the same histories.
    let cal = report.fatigue_life_drops_calibrated.expect("the shipped case sets a calibration");
    let tau_cal = b.fatigue.calibrated_coefficient_pa.unwrap();
    let expected = hand_life * (tau_cal / curve.coefficient_pa).powf(-1.0 / curve.exponent);
    assert!((cal / expected - 1.0).abs() < 1e-6, "{cal} vs {expected}");
}

#[test]
fn fixed_and_soft_section_3_3_lives_and_the_stress_of_the_whirl() {
    let (fixed, soft) = std::thread::scope(|s| {
        let f = s.spawn(|| run("ball-fixed-mu035", &[]));
        let g = s.spawn(|| run("ball-soft-mu035", &[]));
        (f.join().unwrap(), g.join().unwrap())
    });
    let (lf, ls) = (fixed.summary.fatigue_life_drops.unwrap(), soft.summary.fatigue_life_drops.unwrap());
    eprintln!("life fixed {lf:.4e}, soft {ls:.4e} drops of {} s", fixed.summary.drop_duration_s);
    assert_eq!(fixed.summary.drop_duration_s, 0.5);
    // Section 3.3: the soft mount without a damper whirls backwards too, with
    // a larger vibration amplitude than the fixed race. (Its life, 5 against 2
    // drops in the text, is about the fixed one's here: docs/validation.md.)
    assert!(soft.summary.backward_whirl && fixed.summary.backward_whirl);
    // Converged (DOPRI5 at 1e-7, the ball cases' default since issue #13) the
    // ratio is 1.13; the earlier 1e-6 runs, 5–14 % off in peak force, gave 1.2.
    assert!(
        soft.summary.max_deflection_ratio > 1.1 * fixed.summary.max_deflection_ratio,
        "{} vs {}",
        soft.summary.max_deflection_ratio,
        fixed.summary.max_deflection_ratio
    );

    // Peak τ0 against Stribeck's load sharing: the most loaded ball of a
    // zero-clearance bearing carries Q_max = 4.37 F_r / Z (Harris), so at the
    // peak shaft force τ0 = Hertz τ0(Q_max).
    let AuxBearing::Ball(b) = &case("ball-fixed-mu035", &[]).model.bearings[0] else { panic!() };
    let d = fixed.damage[0].as_ref().unwrap();
    let q_max = 4.37 * fixed.summary.bearings[0].peak_contact_force_n / b.n_balls as f64;
    let tau_stribeck = b.inner_contact.under_load(q_max).orthogonal_shear;
    let peak = fixed.damage.iter().flatten().map(|d| d.max_subsurface_shear_pa).fold(0.0, f64::max);
    assert!((peak / tau_stribeck - 1.0).abs() < 0.05, "τ0 {peak:.4e} vs Stribeck {tau_stribeck:.4e}");

    // Each ball pass over the weakest segment reverses τ0: every counted cycle
    // joins a positive and a negative turning point, so the largest range is
    // twice the largest |τ| of the history, and there is one full cycle per
    // reversal + → − of the history.
    let hist = &d.worst_segment_history;
    let max_abs = hist.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
    let max_range = d.worst_segment_cycles.iter().map(|c| c.range).fold(0.0, f64::max);
    assert!(max_range > 1.9 * max_abs && max_range <= 2.0 * max_abs * (1.0 + 1e-12), "range {max_range:.4e} vs |τ| {max_abs:.4e}");
    // Damage against counts without rainflow, Miner on the published curve. A
    // pass is a + run of the history followed by a − run (largest |τ| a and b).
    // Rainflow pairs halves of passes, each half once, so by convexity of the
    // damage in the amplitude it lies between one cycle of (a + b)/2 per pass and
    // half a cycle each of a and b per pass. Counting passes as 0 → τ0 → 0
    // (half the range) would fall a thousand times below the lower figure.
    let curve = ShearSnCurve::bearing_steel();
    let mut runs: Vec<f64> = Vec::new();
    for &(_, v) in hist.iter().filter(|p| p.1 != 0.0) {
        match runs.last_mut() {
            Some(last) if last.signum() == v.signum() => *last = if v > 0.0 { last.max(v) } else { last.min(v) },
            _ => runs.push(v),
        }
    }
    let damage = |amp: f64| 1.0 / curve.cycles_to_failure(amp);
    let passes: Vec<(f64, f64)> = runs.windows(2).filter(|w| w[0] > 0.0 && w[1] < 0.0).map(|w| (w[0], -w[1])).collect();
    let lower: f64 = passes.iter().map(|&(a, b)| damage(0.5 * (a + b))).sum();
    let upper: f64 = passes.iter().map(|&(a, b)| 0.5 * (damage(a) + damage(b))).sum();
    eprintln!("damage: rainflow {:.4e}, per-pass bounds {lower:.4e} … {upper:.4e}", d.damage_per_drop);
    assert!(d.damage_per_drop > 0.95 * lower && d.damage_per_drop < 1.05 * upper, "rainflow {:.4e} outside {lower:.4e} … {upper:.4e}", d.damage_per_drop);
}

#[test]
fn the_heat_of_the_sources_is_stored_in_the_network_and_the_balls_get_hottest_as_in_fig_19() {
    let c = case("ball-fixed-mu035", &["drop.duration_s=0.3"]);
    let r = simulate_drop(&c.name, c.model.clone(), &c.settings, &mut |_| {});
    assert_eq!(r.summary.status, DropStatus::Completed);
    for (i, b) in c.model.bearings.iter().enumerate() {
        let AuxBearing::Ball(ball) = b else { panic!() };
        let net = ball.thermal.as_ref().unwrap();
        let s = &r.summary.bearings[i];
        // Energy balance of eq. (33): heat in (eqs. 30–32) = heat stored + heat lost
        // to the ambient. Over 0.3 s the loss is below 0.1 % (conductance to
        // ambient < 1 W/K at rises of a few K), so stored ≈ in.
        let heat_in = s.friction_energy_j + s.load_drag_energy_j + s.viscous_drag_energy_j;
        let last = r.history.last().unwrap().contact[i].temperature_rises.unwrap();
        let stored: f64 = net.geometry.capacities.iter().zip(last).map(|(c, t)| c * t).sum();
        eprintln!("bearing {i}: heat in {heat_in:.1} J, stored {stored:.1} J, rises {last:?}");
        assert!(heat_in > 100.0);
        assert!((stored / heat_in - 1.0).abs() < 0.01, "stored {stored:.2} J vs sources {heat_in:.2} J");
        // The balls take half of the bearing losses into a small thermal mass:
        // far hotter than the outer race, shaft and housing. (Early in the drop
        // the inner race is hotter still: it takes half of the spin-up sliding
        // heat, eq. 32; docs/validation.md follows the balls to 3 s, Fig. 19.)
        let balls = last[2];
        for k in [0, 3, 4] {
            assert!(balls > 1.5 * last[k], "balls {balls:.3} K vs node {k} {:.3} K", last[k]);
        }
    }
}

#[test]
fn thermal_growth_preloads_the_balls_and_raises_the_contact_stress() {
    let hot = run("ball-fixed-mu035", &["drop.duration_s=0.3"]);
    // With the inner race and balls hotter than the outer race, eqs. (34)–(36)
    // close the internal clearance. At the drop's last state, the same positions and temperatures
    // load the inner race harder with the growth than with it switched off.
    // (The drop's largest τ0 comes from an impact early on, before the balls
    // have warmed; a second drop without growth differs in whirl phase by more
    // than the growth itself, so the effect is isolated on one state.)
    let sys = catcher::sim::DropSystem::new(case("ball-fixed-mu035", &[]).model, Some(5000.0));
    let x = sys.bearing_states(&hot.final_state, 0);
    let with = ball_bearing(&[]);
    let without = ball_bearing(&["bearing.thermal.expansion_per_k=0"]);
    let rises = with.temperature_rises(x).unwrap();
    let (eps_i, eps_e, eps_b) = with.thermal.as_ref().unwrap().expansions(&rises);
    eprintln!("rises {rises:?} K; clearance closed by {:.3e} m", eps_i + 2.0 * eps_b - eps_e);
    assert!(eps_i + 2.0 * eps_b - eps_e > 0.0, "the growth closes the clearance: {rises:?}");
    let load = |b: &BallBearing| -> f64 { b.ball_loads(x).iter().map(|l| l.inner).sum() };
    eprintln!("inner-race ball loads at the end: with growth {:.1} N, without {:.1} N", load(&with), load(&without));
    assert!(load(&with) > load(&without) + 1.0, "{} vs {}", load(&with), load(&without));
}

#[test]
fn softer_o_rings_let_the_rotor_closer_to_the_amb_as_in_fig_61() {
    let run_at = |squeeze: &str| {
        let o: Vec<catcher::case::Override> =
            ["drop.duration_s=0.15", &format!("bearing.support.squeeze_ratio_percent={squeeze}")].iter().map(|s| s.parse().unwrap()).collect();
        let c = load(Path::new("studies/cases/ball-oring-mu035.toml"), &o).unwrap();
        simulate_drop(&c.name, c.model.clone(), &c.settings, &mut |_| {}).summary
    };
    let (soft, stiff) = std::thread::scope(|s| {
        let a = s.spawn(|| run_at("5"));
        let b = s.spawn(|| run_at("30"));
        (a.join().unwrap(), b.join().unwrap())
    });
    assert_eq!(soft.status, DropStatus::Completed);
    assert!(soft.max_deflection_ratio > stiff.max_deflection_ratio, "{} vs {}", soft.max_deflection_ratio, stiff.max_deflection_ratio);
    assert!(soft.peak_contact_force_n < stiff.peak_contact_force_n);
    // Outside the data's squeeze range the case is refused, naming the field.
    let o: catcher::case::Override = "bearing.support.squeeze_ratio_percent=40".parse().unwrap();
    let e = load(Path::new("studies/cases/ball-oring-mu035.toml"), &[o]).unwrap_err().to_string();
    assert!(e.contains("squeeze_ratio_percent") && e.contains("outside"), "{e}");
}

#[test]
fn chapter_v_case_o_rings_lower_the_force_and_without_them_the_rotor_whirls_backwards() {
    let (oring, fixed) = std::thread::scope(|s| {
        let a = s.spawn(|| run("ball-oring-mu035", &["drop.duration_s=0.3"]).summary);
        let b = s.spawn(|| run("ball-fixed-mu035", &["drop.duration_s=0.3", "drop.speed_rpm=10000"]).summary);
        (a.join().unwrap(), b.join().unwrap())
    });
    assert!(fixed.backward_whirl, "no O-ring, μ_d 0.35: backward whirl (Table 10)");
    assert!(!oring.backward_whirl);
    assert!(oring.peak_contact_force_n < fixed.peak_contact_force_n, "{} vs {}", oring.peak_contact_force_n, fixed.peak_contact_force_n);
    assert!(oring.fatigue_life_drops.unwrap() > 10.0 * fixed.fatigue_life_drops.unwrap());
}
