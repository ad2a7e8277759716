//! The ball-by-ball auxiliary bearing (section 2.1): static load sharing and
//! cage kinematics.

use std::path::Path;

use catcher::case::{Override, load};
use catcher::model::bearing::AuxBearing;
use catcher::model::component::Component;
use catcher::sim::{DropStatus, DropSystem};

#[test]
fn at_rest_the_balls_carry_the_bearing_load_and_the_bottom_ball_carries_most() {
    let o: Vec<Override> = ["drop.speed_rpm=0", "amb.0.c_ns_per_m=2e4", "amb.1.c_ns_per_m=2e4"].iter().map(|s| s.parse().unwrap()).collect();
    let c = load(Path::new("studies/cases/ball-fixed-mu035.toml"), &o).unwrap();
    let sys = DropSystem::new(c.model.clone(), c.settings.modal_cutoff_hz);
    struct Last(Vec<f64>);
    impl catcher::sim::StepObserver for Last {
        fn observe(&mut self, s: &catcher::sim::Step) -> catcher::sim::Control {
            self.0.copy_from_slice(s.y1);
            catcher::sim::Control::Continue
        }
    }
    let y0 = sys.initial_state();
    let mut last = Last(y0.clone());
    c.settings.integrator.integrate(&sys, 0.0, &y0, 0.4, &mut last).unwrap();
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

/// Complete elliptic integrals K(e), E(e) of modulus e by the arithmetic–geometric mean,
/// written here on purpose rather than taken from `model::contact`: the check
/// below must not share code with the model it checks.
fn elliptic(e: f64) -> (f64, f64) {
    let (mut a, mut g, mut sum, mut p) = (1.0_f64, (1.0 - e * e).sqrt(), 0.5 * e * e, 0.5);
    for _ in 0..30 {
        let c = 0.5 * (a - g);
        let (a1, g1) = (0.5 * (a + g), (a * g).sqrt());
        p *= 2.0;
        sum += p * c * c;
        a = a1;
        g = g1;
    }
    let k = std::f64::consts::PI / (2.0 * a);
    (k, k * (1.0 - sum))
}

/// Hertz load–deflection constant K = Q/δ^1.5 of an elliptical contact with
/// gap `h = A x² + B y²` (A < B), written from Johnson, *Contact Mechanics*,
/// eqs. (3.64): `A = (p0 b/(E* a² e²))(K − E)`, `B = (p0 b/(E* a² e²))((a²/b²)E − K)`,
/// `δ = (p0 b/E*) K`, with `Q = (2/3)π a b p0` and `1/E* = 2(1 − ν²)/E` for two steel bodies.
fn hertz_constant(a_curv: f64, b_curv: f64, e_mod: f64, nu: f64) -> f64 {
    let e_star = e_mod / (2.0 * (1.0 - nu * nu));
    // B/A = ((1/(1 − e²))E − K)/(K − E) rises with e: bisect on e.
    let ratio = |e: f64| {
        let (k, ee) = elliptic(e);
        (ee / (1.0 - e * e) - k) / (k - ee)
    };
    let (mut lo, mut hi) = (1e-6, 1.0 - 1e-15);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if ratio(mid) < b_curv / a_curv { lo = mid } else { hi = mid }
    }
    let e = 0.5 * (lo + hi);
    let (k, ee) = elliptic(e);
    let q = 1.0;
    // A = 3Q(K − E)/(2π E* a³ e²) (with p0 = 3Q/(2πab)) gives a; then δ = 3Q K/(2π a E*).
    let a = (3.0 * q * (k - ee) / (2.0 * std::f64::consts::PI * e_star * a_curv * e * e)).cbrt();
    let delta = 3.0 * q * k / (2.0 * std::f64::consts::PI * a * e_star);
    q / delta.powf(1.5)
}

#[test]
fn ball_race_contact_constants_match_hertz_within_2_percent() {
    let c = load(Path::new("studies/cases/ball-fixed-mu035.toml"), &[]).unwrap();
    let AuxBearing::Ball(b) = &c.model.bearings[0] else { panic!() };
    let catcher::case::BearingSpec::Ball(spec) = &c.spec.bearing[0] else { panic!() };
    let (r, dm, d) = (b.ball_diameter / 2.0, b.pitch_diameter, b.ball_diameter);
    // Inner: ball on the convex raceway (d_m − D)/2 along rolling, in the concave groove f_i D across.
    let inner = hertz_constant(0.5 * (1.0 / r - 1.0 / (spec.f_inner * d)), 0.5 * (1.0 / r + 2.0 / (dm - d)), spec.e_pa, spec.nu);
    // Outer: concave raceway (d_m + D)/2 along rolling, concave groove f_o D across.
    let outer = hertz_constant(0.5 * (1.0 / r - 1.0 / (spec.f_outer * d)), 0.5 * (1.0 / r - 2.0 / (dm + d)), spec.e_pa, spec.nu);
    eprintln!("k_i {:.4e} (Hertz {inner:.4e}), k_e {:.4e} (Hertz {outer:.4e})", b.inner_contact.stiffness, b.outer_contact.stiffness);
    assert!((b.inner_contact.stiffness / inner - 1.0).abs() < 0.02, "{:.4e} vs {inner:.4e}", b.inner_contact.stiffness);
    assert!((b.outer_contact.stiffness / outer - 1.0).abs() < 0.02, "{:.4e} vs {outer:.4e}", b.outer_contact.stiffness);
    // A sphere on a flat (e → 0) is Hertz's Q = (4/3) E* √R δ^1.5.
    let sphere = hertz_constant(0.5 / 0.01, 0.5 / 0.01 * (1.0 + 1e-9), 2.08e11, 0.3);
    let closed = 4.0 / 3.0 * 2.08e11 / (2.0 * (1.0 - 0.09)) * 0.01_f64.sqrt();
    assert!((sphere / closed - 1.0).abs() < 1e-4, "{sphere} vs {closed}");
}

#[test]
fn cage_turns_at_the_rolling_speed_and_the_race_drives_the_balls_and_cage_inertia() {
    let c = load(Path::new("studies/cases/ball-fixed-mu035.toml"), &[]).unwrap();
    let AuxBearing::Ball(b) = &c.model.bearings[0] else { panic!() };
    // Rolling without slip: the ball centre moves at the mean of the two race
    // surface speeds at its contacts, ω_i (d_m − D)/2 and 0 (outer race fixed).
    let omega_i = 2000.0;
    let (ri, r) = ((b.pitch_diameter - b.ball_diameter) / 2.0, b.ball_diameter / 2.0);
    let centre_speed = 0.5 * (omega_i * ri + 0.0);
    let omega_c = b.cage_speed(omega_i);
    assert!((omega_c - centre_speed / (b.pitch_diameter / 2.0)).abs() < 1e-9);
    assert!((omega_c / omega_i - 0.5 * (1.0 - 19.05 / 110.0)).abs() < 1e-12);
    assert!((b.inner_race_mass - 0.254).abs() < 0.002, "{}", b.inner_race_mass);
    // Kinetic energy of the parts at these speeds: each ball rolls on the inner
    // raceway without slip, so relative to the cage its surface speed
    // (ω_i − ω_c) R_i equals its spin ω_b r.
    let omega_b = (omega_i - omega_c) * ri / r;
    let z = b.n_balls as f64;
    let energy = 0.5 * b.inner_race_spin_inertia * omega_i * omega_i
        + 0.5 * b.cage_mass * (b.pitch_diameter / 2.0).powi(2) * omega_c * omega_c
        + z * 0.5 * b.ball_mass * (omega_c * b.pitch_diameter / 2.0).powi(2)
        + z * 0.5 * (0.4 * b.ball_mass * r * r) * omega_b * omega_b;
    let j_eq = 2.0 * energy / (omega_i * omega_i);
    assert!((b.race_spin_inertia / j_eq - 1.0).abs() < 1e-9, "{} vs {j_eq}", b.race_spin_inertia);
    // The balls and cage add about half again to the ring's own inertia.
    assert!(b.race_spin_inertia > 1.4 * b.inner_race_spin_inertia);
}

#[test]
fn section_2_5_drop_whirls_backwards_and_spins_the_inner_race_up_as_in_fig_18() {
    let o: Override = "drop.duration_s=0.1".parse().unwrap();
    let c = load(Path::new("studies/cases/ball-fixed-mu035.toml"), &[o]).unwrap();
    let r = catcher::sim::simulate_drop(&c.name, c.model.clone(), &c.settings, &mut |_| {});
    assert_eq!(r.summary.status, DropStatus::Completed);
    assert!(r.summary.backward_whirl);
    let spin_up = r.summary.race_spin_up_time_s.expect("the inner race spins up");
    // Fig. 18: the ABIR reaches the rotor's speed after 0.0461 s.
    assert!((spin_up / 0.0461 - 1.0).abs() < 0.15, "{spin_up}");
    // Once spun up, the race turns slightly slower than the shaft (Fig. 18): its bore is larger.
    let last = r.history.last().unwrap().contact[0];
    assert!(last.race_speed > 0.0 && last.race_surface_speed < last.shaft_surface_speed * 1.05);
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
    // Centrifugal ball loads stiffen the bearing with speed (Fig. 14): each ball
    // is pressed onto the outer race by m_b (d_m/2) ω_c² (≈ 1 kN at 20,000 rpm),
    // which stiffens the outer contacts (Hertz stiffness grows as Q^(1/3)) of
    // the balls in series with the loaded inner contacts.
    let k0 = catcher::analysis::radial_stiffness(b, 0.0, 500.0);
    let k20 = catcher::analysis::radial_stiffness(b, 20_000.0 * std::f64::consts::PI / 30.0, 500.0);
    assert!(k20 > 1.1 * k0, "{k20:.4e} vs {k0:.4e}");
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

/// The balls' ringing frequency, which sets their velocities' error scale,
/// is that of a ball on its two Hertz contacts: the small-oscillation
/// frequency of `m r̈ = −(Q_i(δ + r) + Q_e(δ + r)) + Q_i(δ) + Q_e(δ)` about a
/// deflection δ, from the contacts' own load law by a central difference.
#[test]
fn a_balls_ringing_frequency_is_that_of_its_mass_on_both_hertz_contacts() {
    for case in ["ball-fixed-mu035", "ball-wfs-mu035", "rig-1000rpm"] {
        let c = load(Path::new(&format!("studies/cases/{case}.toml")), &[]).unwrap();
        let Some(AuxBearing::Ball(b)) = c.model.bearings.first() else { panic!("{case} has a ball AB") };
        for delta in [2e-6, 1e-5] {
            let h = 1e-3 * delta;
            let load = |x: f64| b.inner_contact.load(x) + b.outer_contact.load(x);
            let k = (load(delta + h) - load(delta - h)) / (2.0 * h);
            let omega = (k / b.ball_mass).sqrt();
            let got = b.ball_ringing_frequency(delta);
            assert!((got / omega - 1.0).abs() < 1e-6, "{case} at {delta:e} m: {got} vs {omega} rad/s");
            // A steel ball of this size rings at tens of kHz.
            assert!((2e4..1e6).contains(&omega), "{case}: {omega} rad/s");
            eprintln!("{case} ({} balls of {:.2} mm): {:.0} rad/s at {delta:e} m", b.n_balls, 1e3 * b.ball_diameter, omega);
        }
        // The error scales: each ball's (r, ṙ) after the 11 race states are (d, d·ω_b(d)).
        let mut scale = vec![0.0; b.n_states()];
        b.state_scales(&mut scale);
        let d = scale[11];
        assert!((scale[12] / (d * b.ball_ringing_frequency(d)) - 1.0).abs() < 1e-12, "{case}: {} vs {d}", scale[12]);
    }
}
