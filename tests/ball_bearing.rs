//! The ball-by-ball auxiliary bearing (section 2.1): static load sharing and
//! cage kinematics.

use std::path::Path;

use catcher::case::{Override, load};
use catcher::model::bearing::AuxBearing;
use catcher::sim::{DropStatus, DropSystem, Integrator};

#[test]
fn at_rest_the_balls_carry_the_bearing_load_and_the_bottom_ball_carries_most() {
    let o: Vec<Override> = ["drop.speed_rpm=0", "rotor.damping.zeta=0.02"].iter().map(|s| s.parse().unwrap()).collect();
    let c = load(Path::new("studies/cases/ball-fixed-mu035.toml"), &o).unwrap();
    let sys = DropSystem::new(c.model.clone(), c.settings.modal_cutoff_hz);
    let Integrator::Dopri5(d) = c.settings.integrator else { panic!() };
    struct Last(Vec<f64>);
    impl catcher::sim::StepObserver for Last {
        fn observe(&mut self, s: &catcher::sim::Step) -> catcher::sim::Control {
            self.0.copy_from_slice(s.y1);
            catcher::sim::Control::Continue
        }
    }
    let y0 = sys.initial_state();
    let mut last = Last(y0.clone());
    d.integrate(&sys, 0.0, &y0, 0.4, &mut last).unwrap();
    let y = last.0;
    for (i, b) in sys.model.bearings.iter().enumerate() {
        let AuxBearing::Ball(ball) = b else { panic!("ball case") };
        let x = sys.bearing_states(&y, i);
        let loads = ball.ball_loads(x);
        // Vertical balance of the inner race: balls carry the shaft load plus the race's own weight.
        let shaft = sys.bearing_report(&y, i).normal_force;
        let carried: f64 = loads.iter().map(|l| -l.inner * l.angle.sin()).sum();
        let expected = shaft + ball.inner_race_mass * sys.model.gravity;
        assert!((carried / expected - 1.0).abs() < 0.005, "balls {carried:.2} N vs {expected:.2} N");
        assert!(shaft > 400.0, "the rotor rests on the bearing: {shaft}");
        let top = loads.iter().max_by(|a, b| a.inner.total_cmp(&b.inner)).unwrap();
        let from_bottom = (top.angle.sin_cos().1).atan2(-top.angle.sin()).abs();
        let half_pitch = std::f64::consts::PI / ball.n_balls as f64;
        // Half a pitch, plus the slight creep of the cage under the resting shaft's friction.
        assert!(from_bottom <= half_pitch + 0.01, "most loaded ball {:.1}° from the load line", from_bottom.to_degrees());
        // The upper balls are unloaded (zero clearance: only a few carry load).
        assert!(loads.iter().filter(|l| l.inner > 0.01 * top.inner).count() < ball.n_balls);
    }
}

#[test]
fn cage_turns_at_the_rolling_speed() {
    let c = load(Path::new("studies/cases/ball-fixed-mu035.toml"), &[]).unwrap();
    let AuxBearing::Ball(b) = &c.model.bearings[0] else { panic!() };
    // Rolling without slip: the ball centre moves at the mean of the two race
    // surface speeds at its contacts, ω_i (d_m − D)/2 and 0 (outer race fixed).
    let omega_i = 2000.0;
    let centre_speed = 0.5 * (omega_i * (b.pitch_diameter - b.ball_diameter) / 2.0 + 0.0);
    assert!((b.cage_speed(omega_i) - centre_speed / (b.pitch_diameter / 2.0)).abs() < 1e-9);
    assert!((b.cage_speed(omega_i) / omega_i - 0.5 * (1.0 - 19.05 / 110.0)).abs() < 1e-12);
    // Masses and Hertz constants come from the geometry: inner race 0.254 kg.
    assert!((b.inner_race_mass - 0.254).abs() < 0.002, "{}", b.inner_race_mass);
    // Load–deflection constants of order Harris's (209 bearing, D = 12.7 mm: K ≈ 1.7e10 N/m^1.5, ∝ √D).
    for k in [b.inner_contact.stiffness, b.outer_contact.stiffness] {
        assert!(k > 1e10 && k < 5e10, "{k:e}");
    }
}

#[test]
fn section_2_5_drop_whirls_backwards_and_spins_the_inner_race_up() {
    let o: Override = "drop.duration_s=0.1".parse().unwrap();
    let c = load(Path::new("studies/cases/ball-fixed-mu035.toml"), &[o]).unwrap();
    let r = catcher::sim::simulate_drop(&c.name, c.model.clone(), &c.settings, &mut |_| {});
    assert_eq!(r.summary.status, DropStatus::Completed);
    assert!(r.summary.backward_whirl);
    let spin_up = r.summary.race_spin_up_time_s.expect("the inner race spins up");
    assert!(spin_up > 0.01 && spin_up < 0.1, "{spin_up}");
}

#[test]
fn zero_speed_stiffness_matches_the_zero_clearance_load_zone_closed_form() {
    // Harris: for zero clearance the load zone spans 180° (ε = 0.5) and
    // F_r = Z K_n δ_r^(3/2) J_r(0.5), J_r = 0.2288, with K_n the series
    // constant of the two contacts; so k = dF/dδ = 1.5 F_r / δ_r.
    let c = load(Path::new("studies/cases/ball-fixed-mu035.toml"), &[]).unwrap();
    let AuxBearing::Ball(b) = &c.model.bearings[0] else { panic!() };
    let kn = (b.inner_contact.stiffness.powf(-2.0 / 3.0) + b.outer_contact.stiffness.powf(-2.0 / 3.0)).powf(-1.5);
    for f in [500.0, 5000.0] {
        let delta = (f / (b.n_balls as f64 * kn * 0.2288)).powf(2.0 / 3.0);
        let closed = 1.5 * f / delta;
        let k = catcher::analysis::radial_stiffness(b, 0.0, f);
        assert!((k / closed - 1.0).abs() < 0.05, "F = {f}: {k:.4e} vs {closed:.4e}");
    }
    // Centrifugal ball loads change the stiffness with speed (Fig. 14).
    let k0 = catcher::analysis::radial_stiffness(b, 0.0, 500.0);
    let k20 = catcher::analysis::radial_stiffness(b, 20_000.0 * std::f64::consts::PI / 30.0, 500.0);
    assert!((k20 / k0 - 1.0).abs() > 0.05);
}

fn ball_bearings(sets: &[&str]) -> Result<Vec<catcher::model::bearing::BallBearing>, String> {
    let o: Vec<Override> = sets.iter().map(|s| s.parse().unwrap()).collect();
    let c = load(Path::new("studies/cases/ball-fixed-mu035.toml"), &o).map_err(|e| e.to_string())?;
    Ok(c.model.bearings.into_iter().map(|b| if let AuxBearing::Ball(b) = b { b } else { panic!("ball case") }).collect())
}

#[test]
fn named_bearings_fill_the_geometry_and_fields_of_the_case_override_them() {
    // The shipped case names "table2"; spelling its fields out builds the same bearing.
    let preset = ball_bearings(&[]).unwrap();
    let explicit = ball_bearings(&[
        "bearing.bore_mm=80.0",
        "bearing.outer_ring_thickness_mm=5.5",
        "bearing.width_mm=22.0",
        "bearing.pitch_diameter_mm=110.0",
        "bearing.ball_diameter_mm=19.05",
        "bearing.n_balls=10",
        "bearing.drag.pitch_diameter_mm=110.0",
    ])
    .unwrap();
    assert_eq!(format!("{preset:?}"), format!("{explicit:?}"));
    assert_eq!(preset[0].n_balls, 10);
    assert!((preset[0].ball_diameter - 19.05e-3).abs() < 1e-12);

    let b6016 = ball_bearings(&["bearing.preset=6016"]).unwrap();
    assert_eq!(b6016[0].n_balls, 12);
    assert!((b6016[0].ball_diameter - 15.875e-3).abs() < 1e-12 && (b6016[0].pitch_diameter - 102.5e-3).abs() < 1e-12);
    assert_eq!(ball_bearings(&["bearing.preset=6016", "bearing.n_balls=11"]).unwrap()[1].n_balls, 11);

    let e = ball_bearings(&["bearing.preset=6017"]).unwrap_err();
    assert!(e.contains("preset") && e.contains("unknown bearing '6017'") && e.contains("6016"), "{e}");
    // Without a preset every geometry field is required, by name.
    let text = std::fs::read_to_string("studies/cases/ball-fixed-mu035.toml").unwrap().replace("preset = \"table2\"\n", "");
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("c.toml"), text).unwrap();
    let e = load(&dir.path().join("c.toml"), &[]).unwrap_err().to_string();
    assert!(e.contains("bore_mm") && e.contains("missing"), "{e}");
}
