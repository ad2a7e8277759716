//! The sleeve auxiliary bearing (chapter VI) in drops: energy conservation,
//! statics, convergence in the penalty and the modal cut-off, and the
//! section 6.4 friction findings.

use std::path::Path;

use catcher::case::{BuiltCase, Override, load};
use catcher::model::bearing::AuxBearing;
use catcher::model::component::Component;
use catcher::sim::{Control, DropStatus, DropSummary, DropSystem, Step, StepObserver, simulate_drop};

fn case(name: &str, sets: &[&str]) -> BuiltCase {
    let overrides: Vec<Override> = sets.iter().map(|s| s.parse().unwrap()).collect();
    load(Path::new(&format!("studies/cases/{name}.toml")), &overrides).unwrap()
}

fn summary(c: &BuiltCase) -> DropSummary {
    let r = simulate_drop(&c.name, c.model.clone(), &c.settings, &mut |_| {});
    assert_eq!(r.summary.status, DropStatus::Completed, "{:?}", r.summary.error);
    r.summary
}

struct EnergyLog<'a> {
    sys: &'a DropSystem,
    start: f64,
    max_drift: f64,
    max_force: f64,
}
impl StepObserver for EnergyLog<'_> {
    fn observe(&mut self, s: &Step) -> Control {
        self.max_drift = self.max_drift.max((self.sys.energy(s.y1) - self.start).abs());
        self.max_force = self.max_force.max(self.sys.bearing_report(s.y1, 0).normal_force);
        Control::Continue
    }
}

/// Frictionless, undamped and without heat, the rotor falling onto the
/// sleeves and bouncing conserves energy: the rotor's, the sleeve's dynamic
/// modes', the quasi-static give's ½ fᵀ W f and the penalty springs'
/// (leaving the give out drifts by 10 % of m g c).
#[test]
fn without_friction_or_damping_a_sleeve_drop_conserves_energy() {
    let c = case(
        "sleeve-bronze-mu015",
        &[
            "bearing.friction.mu_dynamic=0",
            "bearing.damping.alpha_m_per_s=0",
            "bearing.support.damping_ns_per_m=0",
            "bearing.thermal.enabled=false",
            "rotor.damping.zeta=0",
            "rotor.imbalance.amount_kg_m=0",
            "solver.tolerance=1e-9",
        ],
    );
    let sys = DropSystem::new(c.model.clone(), c.settings.modal_cutoff_hz);
    let y0 = sys.initial_state();
    let scale = sys.model.rotor.total_mass() * sys.model.gravity * sys.model.bearings[0].clearance();
    let mut log = EnergyLog { sys: &sys, start: sys.energy(&y0), max_drift: 0.0, max_force: 0.0 };
    c.settings.integrator.integrate(&sys, 0.0, &y0, 0.03, &mut log).unwrap();
    eprintln!("energy drift {:.3e} J = {:.3e} of m g c; peak force {:.0} N", log.max_drift, log.max_drift / scale, log.max_force);
    assert!(log.max_force > 1e3, "the rotor hits the sleeve");
    assert!(log.max_drift / scale < 1e-3, "energy drift {:.3e} J of m g c = {scale:.3} J", log.max_drift);
}

/// At rest on the sleeves (0 rpm, the AMBs as dashpots) the rotor's weight is
/// carried half by each, and it sits where the sleeve's static solution puts
/// it: its weight share on the bottom bore node plus the sleeve's own weight,
/// through the mount springs and the ring's elasticity.
#[test]
fn at_rest_the_rotor_sits_on_the_sleeves_static_solution() {
    let c = case(
        "sleeve-bronze-mu015",
        &["drop.speed_rpm=0", "drop.duration_s=0.4", "amb.0.c_ns_per_m=2e4", "amb.1.c_ns_per_m=2e4", "bearing.thermal.enabled=false"],
    );
    let r = simulate_drop(&c.name, c.model.clone(), &c.settings, &mut |_| {});
    assert_eq!(r.summary.status, DropStatus::Completed);
    let weight = c.model.rotor.total_mass() * c.model.gravity;
    let last = r.history.last().unwrap();
    let AuxBearing::Sleeve(s) = &c.model.bearings[0] else { panic!("sleeve case") };
    let mesh = &s.structure.mesh;
    let bottom = mesh.bore_nodes()[3 * mesh.n_circumferential / 4];
    let mut f = s.structure.weight(c.model.gravity);
    f[2 * bottom + 1] -= 0.5 * weight;
    let u = s.structure.static_displacement(&f);
    let expected = -u[2 * bottom + 1] + 0.5 * weight / s.contact.penalty;
    let z = -last.shaft_position[0][1] - s.contact.clearance;
    let force: f64 = last.contact.iter().map(|ct| ct.normal_force).sum();
    eprintln!("contact {force:.1} N vs weight {weight:.1} N; excursion {:.3} µm vs static {:.3} µm", z * 1e6, expected * 1e6);
    assert!((force / weight - 1.0).abs() < 5e-3);
    assert!((z / expected - 1.0).abs() < 5e-3);
}

/// The contact forces converge as the penalty grows (eq. 107): the first
/// impacts at the text's 10⁴ × the largest stiffness entry and at 10² agree
/// within 0.5 % in peak force and excursion; at 1 they do not (the penalty's
/// own compliance is then that of an element).
#[test]
fn the_contact_converges_in_the_penalty() {
    let run = |factor: &str| summary(&case("sleeve-bronze-mu015", &["drop.duration_s=0.03", &format!("bearing.penalty_factor={factor}")]));
    let (text, lower, one) = (run("1e4"), run("1e2"), run("1"));
    let (a, b, o) = (&text.bearings[0], &lower.bearings[0], &one.bearings[0]);
    eprintln!(
        "peak {:.1} / {:.1} / {:.1} N, excursion {:.3} / {:.3} / {:.3} µm",
        a.peak_contact_force_n,
        b.peak_contact_force_n,
        o.peak_contact_force_n,
        a.max_excursion_m * 1e6,
        b.max_excursion_m * 1e6,
        o.max_excursion_m * 1e6
    );
    assert!((b.peak_contact_force_n / a.peak_contact_force_n - 1.0).abs() < 5e-3);
    assert!((b.max_excursion_m / a.max_excursion_m - 1.0).abs() < 5e-3);
    assert!((o.max_excursion_m / a.max_excursion_m - 1.0).abs() > 2e-2);
}

/// The sleeve's modes above the cut-off are quasi-static; moving the cut-off
/// from 10 to 40 kHz keeps the first impact's peak force within 6 %, its
/// excursion within 0.5 % and its peak stress within 8 %. Keeping every mode
/// brings back the bore nodes' mass on the penalty springs: the peak force
/// is then several times larger and grows with the penalty (docs/validation.md).
#[test]
fn the_first_impact_holds_as_the_modal_cut_off_moves() {
    let run = |hz: &str| summary(&case("sleeve-bronze-mu015", &["drop.duration_s=0.03", &format!("bearing.modal_cutoff_hz={hz}")]));
    let runs: Vec<DropSummary> = ["1e4", "2e4", "4e4"].iter().map(|h| run(h)).collect();
    let base = &runs[1].bearings[0];
    for (hz, r) in ["10 kHz", "20 kHz", "40 kHz"].iter().zip(&runs) {
        let b = &r.bearings[0];
        eprintln!(
            "{hz}: peak {:.1} N, excursion {:.3} µm, von Mises {:.2} MPa",
            b.peak_contact_force_n,
            b.max_excursion_m * 1e6,
            b.max_von_mises_pa.unwrap() * 1e-6
        );
        assert!((b.peak_contact_force_n / base.peak_contact_force_n - 1.0).abs() < 0.06, "{hz}");
        assert!((b.max_excursion_m / base.max_excursion_m - 1.0).abs() < 5e-3, "{hz}");
        assert!((b.max_von_mises_pa.unwrap() / base.max_von_mises_pa.unwrap() - 1.0).abs() < 0.08, "{hz}");
    }
}

/// Section 6.4 with the expansion decoupled: at μ 0.15 the rotor slides at
/// the bottom without reverse whirl and the bronze stays far below yield, at
/// μ 0.4 it whirls backward and its excursion passes the clearance (the text:
/// "the penetration becomes very large (0.3 mm)"; here the sleeve's soft
/// mount lets it reach millimetres, docs/validation.md).
#[test]
fn lubricated_bronze_does_not_whirl_and_mu_0_4_does() {
    // 0.065 s of μ 0.4: the whirl sets in at about 0.05 s.
    let low = summary(&case("sleeve-bronze-mu015", &["bearing.expansion_per_k=0"]));
    let high = summary(&case("sleeve-bronze-mu040", &["bearing.expansion_per_k=0", "drop.duration_s=0.065"]));
    let (l, h) = (&low.bearings[0], &high.bearings[0]);
    eprintln!(
        "mu 0.15: whirl {} excursion {:.1} µm peak {:.0} N σ {:.1} MPa; mu 0.4: whirl {} ({:.3} s, min {:.0} Hz) excursion {:.1} µm peak {:.0} N σ {:.1} MPa",
        l.backward_whirl,
        l.max_excursion_m * 1e6,
        l.peak_contact_force_n,
        l.max_von_mises_pa.unwrap() * 1e-6,
        h.backward_whirl,
        h.backward_whirl_duration_s,
        h.min_whirl_frequency_hz,
        h.max_excursion_m * 1e6,
        h.peak_contact_force_n,
        h.max_von_mises_pa.unwrap() * 1e-6
    );
    assert!(!low.backward_whirl);
    assert!(l.max_excursion_m < 0.1 * l.clearance_m);
    assert_eq!(l.above_yield, Some(false));
    assert!(high.backward_whirl);
    assert!(h.max_excursion_m > h.clearance_m);
    assert!(h.peak_contact_force_n > 10.0 * l.peak_contact_force_n, "the text: more than 10 times the forces without reverse whirl");
}

/// The field plots and the sleeve's lines in summary.json come out of a drop.
#[test]
fn a_sleeve_drop_writes_its_field_plots() {
    let c = case("sleeve-bronze-mu015", &["drop.duration_s=0.012"]);
    let r = simulate_drop(&c.name, c.model.clone(), &c.settings, &mut |_| {});
    let dir = tempfile::tempdir().unwrap();
    catcher::report::write_drop(dir.path(), &c, &r).unwrap();
    for f in ["sleeve_von_mises_left_peak.svg", "sleeve_von_mises_left_end.png", "sleeve_temperature_right_peak.svg"] {
        assert!(dir.path().join(f).exists(), "{f}");
    }
    let b = &r.summary.bearings[0];
    assert!(b.max_von_mises_pa.unwrap() > 1e6 && b.yield_strength_pa == Some(144e6));
    assert!(b.max_temperature_rise_k.unwrap() > 0.0);
    let AuxBearing::Sleeve(s) = &c.model.bearings[0] else { panic!() };
    let (peak, _) = &r.snapshots[0];
    let fields = s.fields(&peak.port, &peak.states);
    assert_eq!(fields.von_mises.len(), 48);
}

/// Bad sleeve input names the field, the value and what is allowed; a
/// material swap brings its own friction and yield strength.
#[test]
fn bad_sleeve_input_names_the_field_and_a_material_swap_takes_its_friction() {
    let err = |sets: &[&str]| {
        let overrides: Vec<Override> = sets.iter().map(|s| s.parse().unwrap()).collect();
        load(Path::new("studies/cases/sleeve-bronze-mu030.toml"), &overrides).unwrap_err().to_string()
    };
    let cases = [
        ("bearing.material=brass", "'left'.material: unknown material `brass`, expected one of bronze, steel, aluminium"),
        ("bearing.mesh.circumferential=4", "'left'.mesh.circumferential: must be an integer in [8, 400], got 4"),
        ("bearing.bore_mm=81", "'left'.bore_mm: must equal the shaft diameter at node 0 (79.400 mm) plus twice clearance_mm"),
        ("bearing.outer_diameter_mm=70", "'left'.outer_diameter_mm: must exceed the bore (80.000 mm), got 70"),
        ("bearing.support.springs=0", "'left'.support.springs: must be a positive integer, got 0"),
        ("bearing.penalty_factor=0", "'left'.penalty_factor"),
    ];
    for (set, expected) in cases {
        let e = err(&[set]);
        assert!(e.contains(expected), "{set}: {e}");
    }
    let c = case("sleeve-bronze-mu030", &["bearing.material=steel"]);
    let AuxBearing::Sleeve(s) = &c.model.bearings[0] else { panic!("sleeve case") };
    assert_eq!((s.contact.friction.mu_dynamic, s.material.yield_strength, s.material.e), (0.5, 206e6, 189.6e9));
}
