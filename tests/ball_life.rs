//! Fatigue life of the ball AB's inner race (section 2.4) on the section 2.5
//! and 3.3 cases. The S–N coefficient of the shipped ball cases was fitted
//! (`catcher calibrate-life`) so the fixed case gives 2 drops; the soft case's
//! life is then a prediction.

use std::path::Path;

use catcher::case::load;
use catcher::sim::{DropResult, DropStatus, simulate_drop};

fn run(name: &str) -> DropResult {
    let c = load(Path::new(&format!("studies/cases/{name}.toml")), &[]).unwrap();
    let r = simulate_drop(&c.name, c.model.clone(), &c.settings, &mut |_| {});
    assert_eq!(r.summary.status, DropStatus::Completed);
    r
}

#[test]
fn calibrated_fixed_case_gives_two_drops_and_the_soft_support_lives_longer() {
    let (fixed, soft) = std::thread::scope(|s| {
        let f = s.spawn(|| run("ball-fixed-mu035"));
        let g = s.spawn(|| run("ball-soft-mu035"));
        (f.join().unwrap(), g.join().unwrap())
    });
    let life_fixed = fixed.summary.fatigue_life_drops.unwrap();
    let life_soft = soft.summary.fatigue_life_drops.unwrap();
    // The calibration (4 significant digits in the case file) holds.
    assert!((life_fixed / 2.0 - 1.0).abs() < 0.01, "{life_fixed}");
    // Section 3.3: the soft-mounted outer race gives a longer life than the fixed one.
    assert!(life_soft > life_fixed, "soft {life_soft} vs fixed {life_fixed}");

    // The weakest segment's history is a train of ball passes, counted by rainflow.
    let d = fixed.damage[0].as_ref().unwrap();
    let full_cycles: f64 = d.worst_segment_cycles.iter().map(|c| c.count).sum();
    assert!(full_cycles > 50.0, "{full_cycles}");
    assert!(d.worst_segment_history.len() > 100);
    // Peak pressure of order 2–3 GPa (Figs. 20–22 report stresses of 2.1–2.5 GPa).
    let tau0 = d.max_subsurface_shear_pa;
    assert!(tau0 > 3e8 && tau0 < 1.2e9, "{tau0}");
    assert!(d.max_surface_shear_pa > 0.0);
}

#[test]
fn the_bearing_heats_up_and_its_balls_get_hottest_as_in_fig_19() {
    let o: catcher::case::Override = "drop.duration_s=0.3".parse().unwrap();
    let c = load(Path::new("studies/cases/ball-fixed-mu035.toml"), &[o]).unwrap();
    let r = simulate_drop(&c.name, c.model.clone(), &c.settings, &mut |_| {});
    let rise = r.summary.max_temperature_rise_k.expect("the ball AB models heat");
    assert!(rise > 0.5, "{rise}");
    let last = r.history.last().unwrap().contact[0].temperature_rises.unwrap();
    let balls = last[2];
    assert!(last.iter().all(|&t| t <= balls + 1e-9), "balls are the hottest node: {last:?}");
    // Thermal growth feeds back into the ball contacts: without it the drop differs.
    let o2: Vec<catcher::case::Override> =
        ["drop.duration_s=0.3", "bearing.thermal.expansion_per_k=0"].iter().map(|s| s.parse().unwrap()).collect();
    let c2 = load(Path::new("studies/cases/ball-fixed-mu035.toml"), &o2).unwrap();
    let r2 = simulate_drop(&c2.name, c2.model.clone(), &c2.settings, &mut |_| {});
    assert_ne!(r.summary.max_subsurface_shear_pa, r2.summary.max_subsurface_shear_pa);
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
    let run = |name: &str, sets: &[&str]| {
        let o: Vec<catcher::case::Override> = sets.iter().map(|s| s.parse().unwrap()).collect();
        let c = load(Path::new(&format!("studies/cases/{name}.toml")), &o).unwrap();
        simulate_drop(&c.name, c.model.clone(), &c.settings, &mut |_| {}).summary
    };
    let (oring, fixed) = std::thread::scope(|s| {
        let a = s.spawn(|| run("ball-oring-mu035", &["drop.duration_s=0.3"]));
        let b = s.spawn(|| run("ball-fixed-mu035", &["drop.duration_s=0.3", "drop.speed_rpm=10000"]));
        (a.join().unwrap(), b.join().unwrap())
    });
    assert!(fixed.backward_whirl, "no O-ring, μ_d 0.35: backward whirl (Table 10)");
    assert!(!oring.backward_whirl);
    assert!(oring.peak_contact_force_n < fixed.peak_contact_force_n, "{} vs {}", oring.peak_contact_force_n, fixed.peak_contact_force_n);
    assert!(oring.fatigue_life_drops.unwrap() > 10.0 * fixed.fatigue_life_drops.unwrap());
}
