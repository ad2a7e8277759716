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
    // Sustained whirl well below the first rotor–support mode (≈ 195 Hz), see docs/validation.md.
    assert!(s.min_whirl_frequency_hz < -100.0 && s.min_whirl_frequency_hz > -195.0, "{}", s.min_whirl_frequency_hz);
    // Backward whirl loads the bearing far more than the first impacts (Fig. 17).
    let first_impacts = run("ring-fixed-mu035", "0.025").peak_contact_force_n;
    assert!(s.peak_contact_force_n > 2.0 * first_impacts, "{} vs {first_impacts}", s.peak_contact_force_n);
}

#[test]
fn soft_support_without_damper_also_whirls_backwards_with_lower_force() {
    let soft = run("ring-soft-mu035", "0.1");
    let fixed = run("ring-fixed-mu035", "0.1");
    assert!(soft.backward_whirl);
    assert!(soft.peak_contact_force_n < fixed.peak_contact_force_n);
    // The soft support lets the rotor move further towards the AMB.
    assert!(soft.max_deflection_ratio > 0.0);
}
