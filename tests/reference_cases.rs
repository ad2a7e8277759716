//! The shipped reference cases against the dissertation's findings:
//! section 2.5 (backward whirl at μ_d 0.35 on a fixed outer race) and section
//! 3.3 (the soft squirrel-cage support without SFD also whirls backwards, with
//! smaller contact forces than the fixed race); no backward whirl at μ_d 0.1.
//! The whirl frequency differs from the dissertation's "around 250 Hz" because
//! the rotor differs: see docs/validation.md.

use std::path::Path;

use catcher::case::{Override, load};
use catcher::sim::{DropStatus, DropSummary, simulate_drop};

fn run(name: &str, duration: &str) -> DropSummary {
    let o: Override = format!("drop.duration_s={duration}").parse().unwrap();
    let c = load(Path::new(&format!("studies/cases/{name}.toml")), &[o]).unwrap();
    let r = simulate_drop(&c.name, c.model.clone(), &c.settings, &mut |_| {});
    assert_eq!(r.summary.status, DropStatus::Completed, "{:?}", r.summary.error);
    r.summary
}

#[test]
fn low_friction_drop_does_not_whirl_backwards() {
    let s = run("ring-fixed-mu010", "0.3");
    assert!(!s.backward_whirl, "{s:?}");
    assert!(s.max_deflection_ratio < 1.0);
}

#[test]
fn high_friction_drop_on_fixed_race_whirls_backwards() {
    let s = run("ring-fixed-mu035", "0.1");
    assert!(s.backward_whirl);
    assert!(s.backward_whirl_duration_s > 0.05, "{}", s.backward_whirl_duration_s);
    // Dry-friction backward whirl in contact locks onto the rotor's first
    // backward mode on the bearings, lowered by the contact compliance in series
    // with the housing: between 0.6× and 1× that mode's frequency on the
    // housing springs alone (`catcher modes`, computed here from the case).
    let c = load(Path::new("studies/cases/ring-fixed-mu035.toml"), &[]).unwrap();
    let at_speed = catcher::analysis::campbell(&c.model.rotor, &[c.model.drop_speed]);
    let first = at_speed[0].modes.iter().find(|m| m.whirl == catcher::analysis::Whirl::Backward).unwrap().frequency_hz;
    let f = -s.min_whirl_frequency_hz;
    assert!(f > 0.6 * first && f < first, "whirl {f:.1} Hz vs first backward mode {first:.1} Hz");
    // Backward whirl loads the bearing far more than the first impacts (Fig. 17).
    let first_impacts = run("ring-fixed-mu035", "0.025").peak_contact_force_n;
    assert!(s.peak_contact_force_n > 2.0 * first_impacts, "{} vs {first_impacts}", s.peak_contact_force_n);
}

#[test]
fn soft_support_without_damper_also_whirls_backwards_with_lower_sustained_force_and_larger_vibration() {
    let (soft, fixed) = std::thread::scope(|s| {
        let a = s.spawn(|| run("ring-soft-mu035", "0.3"));
        let b = s.spawn(|| run("ring-fixed-mu035", "0.3"));
        (a.join().unwrap(), b.join().unwrap())
    });
    assert!(soft.backward_whirl && fixed.backward_whirl);
    // Section 3.3: "Fixing the AB outer race to ground results in larger
    // sustained contact forces but smaller vibration amplitude".
    assert!(
        soft.whirl_mean_contact_force_n < fixed.whirl_mean_contact_force_n,
        "{} vs {}",
        soft.whirl_mean_contact_force_n,
        fixed.whirl_mean_contact_force_n
    );
    assert!(soft.max_deflection_ratio > 1.1 * fixed.max_deflection_ratio, "{} vs {}", soft.max_deflection_ratio, fixed.max_deflection_ratio);
}
