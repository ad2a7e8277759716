//! Rotor finite elements against closed forms: free–free uniform beam bending
//! frequencies (Euler–Bernoulli for a slender beam, below it for a thick one),
//! and the reference rotor's first critical speed (section 3.3).

use catcher::analysis::{campbell, critical_speeds};
use catcher::model::material::Material;
use catcher::model::rotor::{RayleighDamping, Rotor, TimoshenkoElement};

fn uniform_beam(length: f64, diameter: f64, n: usize) -> Rotor {
    let e = TimoshenkoElement {
        length: length / n as f64,
        outer_diameter: diameter,
        inner_diameter: 0.0,
        material: Material::steel(),
        shear_coefficient: None,
    };
    Rotor { elements: vec![e; n], disks: vec![], damping: RayleighDamping::default(), supports: vec![] }
}

/// Free–free Euler–Bernoulli: f_n = (β_n L)² / (2π L²) √(EI/ρA), β_n L = 4.7300, 7.8532, 10.9956.
fn euler_bernoulli(length: f64, diameter: f64) -> [f64; 3] {
    let m = Material::steel();
    let radius_of_gyration = diameter / 4.0;
    let c = (m.youngs_modulus / m.density).sqrt() * radius_of_gyration / (2.0 * std::f64::consts::PI * length * length);
    [4.730_041_f64, 7.853_205, 10.995_608].map(|b| b * b * c)
}

fn bending_frequencies(rotor: &Rotor) -> Vec<f64> {
    // Modes come in y/z pairs of equal frequency: take one of each pair.
    campbell(rotor, &[0.0])[0].modes.iter().step_by(2).map(|m| m.frequency_hz).collect()
}

#[test]
fn slender_free_free_beam_matches_euler_bernoulli_within_1_percent() {
    let (l, d) = (1.0, 0.02);
    let fe = bending_frequencies(&uniform_beam(l, d, 20));
    let eb = euler_bernoulli(l, d);
    for k in 0..3 {
        let err = fe[k] / eb[k] - 1.0;
        eprintln!("slender mode {}: FE {:.3} Hz, EB {:.3} Hz ({:+.3} %)", k + 1, fe[k], eb[k], 100.0 * err);
        assert!(err.abs() < 0.01, "mode {}: FE {:.3} Hz vs EB {:.3} Hz ({:+.3} %)", k + 1, fe[k], eb[k], 100.0 * err);
    }
}

#[test]
fn thick_beam_is_below_euler_bernoulli_as_timoshenko_theory_says() {
    let (l, d) = (1.0, 0.2);
    let fe = bending_frequencies(&uniform_beam(l, d, 20));
    let eb = euler_bernoulli(l, d);
    for k in 0..3 {
        eprintln!("thick mode {}: FE {:.1} Hz, EB {:.1} Hz ({:+.2} %)", k + 1, fe[k], eb[k], 100.0 * (fe[k] / eb[k] - 1.0));
        assert!(fe[k] < 0.99 * eb[k], "mode {}: {:.1} Hz not below EB {:.1} Hz", k + 1, fe[k], eb[k]);
    }
    // Shear and rotary inertia matter more for higher modes.
    assert!(fe[2] / eb[2] < fe[0] / eb[0]);
}

#[test]
fn mesh_refinement_converges_from_above() {
    let (l, d) = (1.0, 0.05);
    let coarse = bending_frequencies(&uniform_beam(l, d, 5));
    let fine = bending_frequencies(&uniform_beam(l, d, 40));
    assert!(coarse[2] > fine[2], "consistent-mass FE converges from above");
    assert!((coarse[0] / fine[0] - 1.0).abs() < 0.005);
}

#[test]
fn reference_rotor_first_critical_speed_is_near_11690_rpm_on_soft_supports() {
    let case = catcher::case::load(std::path::Path::new("studies/cases/ring-soft-mu035.toml"), &[]).unwrap();
    let rpm = 2.0 * std::f64::consts::PI / 60.0;
    let crit = critical_speeds(&case.model.rotor, 15_000.0 * rpm, 15);
    let first = crit[0] / rpm;
    assert!((first / 11_690.0 - 1.0).abs() < 0.01, "first critical speed {first:.0} rpm");
}

/// Simply supported Timoshenko beam, mode n (k = nπ/L): with w = W sin kx and
/// ψ = Ψ cos kx, Timoshenko's equations `κGA(w'' − ψ') + ρAω²w = 0`,
/// `EIψ'' + κGA(w' − ψ) + ρIω²ψ = 0` give
/// `(ρAω² − κGAk²)(ρIω² − EIk² − κGA) − (κGAk)² = 0`; the flexural frequency is
/// the lower root in ω².
fn timoshenko_simply_supported(length: f64, diameter: f64, kappa: f64, n: usize) -> f64 {
    let m = Material::steel();
    let (e, rho) = (m.youngs_modulus, m.density);
    let g = e / (2.0 * (1.0 + m.poisson_ratio));
    let area = std::f64::consts::PI * diameter * diameter / 4.0;
    let i = area * diameter * diameter / 16.0;
    let k = n as f64 * std::f64::consts::PI / length;
    let s = kappa * g * area;
    // a ω⁴ + b ω² + c = 0 in ω².
    let a = rho * area * rho * i;
    let b = -(rho * area * (e * i * k * k + s) + s * k * k * rho * i);
    let c = s * k * k * (e * i * k * k + s) - (s * k) * (s * k);
    let w2 = (-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
    w2.sqrt() / (2.0 * std::f64::consts::PI)
}

#[test]
fn thick_simply_supported_beam_matches_the_timoshenko_closed_form_within_1_percent() {
    // L/d = 5: shear and rotary inertia lower mode 3 by about a third against
    // Euler–Bernoulli, so the closed form can tell them apart.
    let (l, d, kappa) = (1.0, 0.2, 0.886);
    let mut rotor = uniform_beam(l, d, 40);
    for e in &mut rotor.elements {
        e.shear_coefficient = Some(kappa);
    }
    // Pinned ends: lateral springs far stiffer than the beam (k L³/EI ≈ 1e6).
    rotor.supports = [0, 40]
        .iter()
        .map(|&node| catcher::model::rotor::LinearSupport { node, stiffness: 1e15, damping: 0.0, in_drop: false })
        .collect();
    let fe = bending_frequencies(&rotor);
    for n in 1..=3 {
        let closed = timoshenko_simply_supported(l, d, kappa, n);
        let err = fe[n - 1] / closed - 1.0;
        eprintln!("simply supported mode {n}: FE {:.2} Hz, Timoshenko {closed:.2} Hz ({:+.3} %)", fe[n - 1], 100.0 * err);
        assert!(err.abs() < 0.01, "mode {n}: FE {:.2} Hz vs {closed:.2} Hz", fe[n - 1]);
    }
}
