//! The squeeze-film damper support (chapter III) as a user meets it: the
//! coefficients command against closed forms, bad input, the film only
//! dissipating in a drop, mesh convergence of a drop, and the damper against
//! the squirrel cage alone (section 3.3).

use std::path::Path;
use std::process::Command;

use catcher::case::{BuiltCase, Override, load};
use catcher::sim::{DropSystem, StepObserver, simulate_drop};

mod common;

fn catcher() -> Command {
    Command::new(env!("CARGO_BIN_EXE_catcher"))
}

fn case(name: &str, sets: &[&str]) -> BuiltCase {
    let overrides: Vec<Override> = sets.iter().map(|s| s.parse().unwrap()).collect();
    load(Path::new(&format!("studies/cases/{name}.toml")), &overrides).unwrap()
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = catcher().args(args).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// A plain full-film damper on a small centred orbit: damping and added mass
/// within 2 % of the exact finite-length solution, and that solution between
/// the short- and long-damper formulas' limits.
#[test]
fn coefficients_of_a_plain_damper_match_the_exact_solution() {
    for length in ["15", "63.5", "254"] {
        let v = json(&["sfd-coefficients", "--groove-length-mm", "0", "--length-mm", length, "--groove-ratio", "1", "--json"]);
        let row = &v["rows"][0];
        let exact = &v["plain_land_exact"];
        for (model, closed) in [("damping_ns_per_m", "damping_ns_per_m"), ("added_mass_kg", "added_mass_kg")] {
            let (a, b) = (row[model].as_f64().unwrap(), exact[closed].as_f64().unwrap());
            assert!((a / b - 1.0).abs() < 0.02, "L {length} mm, {model}: {a} vs exact {b}");
        }
        // Short limit overestimates the damping, long limit the added mass; both tend to the exact.
        let c = exact["damping_ns_per_m"].as_f64().unwrap();
        assert!(v["short_damper"]["damping_ns_per_m"].as_f64().unwrap() > c);
        assert!(v["long_damper"]["added_mass_kg"].as_f64().unwrap() > exact["added_mass_kg"].as_f64().unwrap());
    }
}

/// Fig. 27's sweep: a deeper groove carries less damping (the lands are
/// decoupled) and the model's damping follows the zone closed form of eq. (44).
#[test]
fn groove_ratio_sweep_follows_the_closed_form() {
    let v = json(&["sfd-coefficients", "--json", "--groove-ratio", "1,5,20"]);
    let rows = v["rows"].as_array().unwrap();
    let c: Vec<f64> = rows.iter().map(|r| r["damping_ns_per_m"].as_f64().unwrap()).collect();
    assert!(c[0] > 1.5 * c[1] && c[1] > 2.0 * c[2], "{c:?}");
    for r in rows {
        let (a, b) = (r["damping_ns_per_m"].as_f64().unwrap(), r["eq44_closed_form"]["damping_ns_per_m"].as_f64().unwrap());
        assert!((a / b - 1.0).abs() < 0.02, "{r}");
        let (a, b) = (r["added_mass_kg"].as_f64().unwrap(), r["eq44_closed_form"]["added_mass_kg"].as_f64().unwrap());
        assert!((a / b - 1.0).abs() < 0.03, "{r}");
    }
}

#[test]
fn bad_damper_input_is_named_with_its_allowed_range() {
    for (set, field, allowed) in [
        ("bearing.support.film_clearance_mm=-0.1", "support.film_clearance_mm", "must be in [1e-3, 1e1] mm"),
        ("bearing.support.length_mm=0", "support.length_mm", "must be in [1e-1, 1e4] mm"),
        ("bearing.support.diameter_mm=-5", "support.diameter_mm", "must be in [1e0, 1e4] mm"),
        ("bearing.support.viscosity_pa_s=0", "support.viscosity_pa_s", "must be in [1e-6, 1e3] Pa·s"),
        ("bearing.support.density_kg_m3=-1", "support.density_kg_m3", "must be in [1e-2, 2e4] kg/m³"),
        ("bearing.support.groove_length_mm=70", "support.groove_length_mm", "or in [1e-3 mm, length_mm = "),
        ("bearing.support.groove_clearance_ratio=0.5", "support.groove_clearance_ratio", "must be in [1, 1000]"),
        ("bearing.support.mesh_axial_groove=0", "support.mesh_axial_groove", "groove must be resolved"),
        ("bearing.support.mesh_circumferential=6", "support.mesh_circumferential", "must be in [12, 720]"),
        ("bearing.support.cavitation=\"swift\"", "swift", "expected `gumbel` or `none`"),
    ] {
        let out = catcher()
            .args(["simulate", "studies/cases/ring-sfd-mu035.toml", "--quiet", "--out", "/tmp/catcher-sfd-bad", "--set", set])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{set}: {err}");
        assert!(err.contains(field) && err.contains(allowed), "{set}: {err}");
        assert!(!err.contains("panicked"), "{set}: {err}");
    }
    let out = catcher().args(["sfd-coefficients", "--groove-length-mm", "40", "--length-mm", "30"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--groove-length-mm"));
}

/// Records the largest rise of the lateral energy above its start.
struct EnergyRise<'a> {
    sys: &'a DropSystem,
    start: f64,
    max_rise: f64,
    last: f64,
}
impl StepObserver for EnergyRise<'_> {
    fn observe(&mut self, s: &catcher::sim::Step) -> catcher::sim::Control {
        self.last = self.sys.energy(s.y1) - self.start;
        self.max_rise = self.max_rise.max(self.last);
        catcher::sim::Control::Continue
    }
}

/// Without friction or any other damping, a drop onto the damper only loses
/// energy (the film's squeeze force dissipates), and loses much more than the
/// same drop on the squirrel cage alone, which conserves it.
#[test]
fn in_a_frictionless_drop_the_film_only_dissipates() {
    let sets = [
        "bearing.friction.mu_static=0",
        "bearing.friction.mu_dynamic=0",
        "bearing.contact_damping_s_per_m=0",
        "bearing.support.fluid_inertia=false",
        "rotor.damping.zeta=0",
        "rotor.imbalance.amount_kg_m=0",
        "drop.duration_s=0.05",
        "solver.tolerance=1e-8",
    ];
    let run = |cage_only: bool| {
        let c = case("ring-sfd-mu035", &sets);
        let mut model = c.model.clone();
        for b in &mut model.bearings {
            let catcher::model::bearing::AuxBearing::Ring(r) = b else { panic!("ring case") };
            r.drag = catcher::model::bearing::DragTorque::none();
            if cage_only {
                let catcher::model::support::Support::Sfd(d) = &r.support else { panic!("sfd case") };
                r.support = catcher::model::support::Support::Spring(d.cage);
            }
        }
        let sys = DropSystem::new(model.clone(), c.settings.modal_cutoff_hz);
        let start = sys.energy(&sys.initial_state());
        let mut log = EnergyRise { sys: &sys, start, max_rise: 0.0, last: 0.0 };
        c.settings.integrator.integrate(&sys, 0.0, &sys.initial_state(), 0.05, &mut log).unwrap();
        let scale = model.rotor.total_mass() * model.gravity * 0.3e-3;
        (log.max_rise / scale, -log.last / scale)
    };
    let (rise, loss) = run(false);
    let (cage_rise, cage_loss) = run(true);
    eprintln!("film: rise {rise:.2e}, loss {loss:.3} m g c; cage alone: rise {cage_rise:.2e}, loss {cage_loss:.2e}");
    assert!(rise < 1e-3, "energy rose by {rise} m g c with the film");
    assert!(cage_loss.abs() < 1e-3, "the cage alone should conserve energy: {cage_loss}");
    assert!(loss > 0.05, "the film should dissipate: lost {loss} m g c");
}

fn summary(name: &str, sets: &[&str]) -> catcher::sim::DropSummary {
    let c = case(name, sets);
    simulate_drop(&c.name, c.model.clone(), &c.settings, &mut |_| {}).summary
}

/// Race motion (displacement, velocity) of bearing 0 at every 20th step.
struct RaceTrack<'a> {
    sys: &'a DropSystem,
    n: usize,
    states: Vec<([f64; 2], [f64; 2])>,
}
impl StepObserver for RaceTrack<'_> {
    fn observe(&mut self, s: &catcher::sim::Step) -> catcher::sim::Control {
        self.n += 1;
        if self.n % 20 == 0 {
            let x = self.sys.bearing_states(s.y1, 0);
            self.states.push(([x[0], x[1]], [x[2], x[3]]));
        }
        catcher::sim::Control::Continue
    }
}

/// Along the race's path in a drop, the film force of the default mesh is
/// within 1 % (of its largest value) of a mesh refined 2× in every direction.
/// (Drop metrics themselves are compared in docs/validation.md: near the
/// Table 5 viscosity a 2 % change of the film's damping moves the peak contact
/// force by 20 %, a physical sensitivity, so they cannot judge the mesh.)
#[test]
fn film_force_along_a_drop_converges_in_the_mesh() {
    use catcher::model::squeeze_film::{FilmTable, ReynoldsSolver};
    let c = case("ring-sfd-mu035", &["drop.duration_s=0.1"]);
    let sys = DropSystem::new(c.model.clone(), c.settings.modal_cutoff_hz);
    let mut track = RaceTrack { sys: &sys, n: 0, states: Vec::new() };
    c.settings.integrator.integrate(&sys, 0.0, &sys.initial_state(), 0.1, &mut track).unwrap();
    let catcher::model::bearing::AuxBearing::Ring(r) = &c.model.bearings[0] else { panic!("ring case") };
    let catcher::model::support::Support::Sfd(d) = &r.support else { panic!("sfd case") };
    let catcher::model::support::FilmSolver::Table(table) = &d.film else { panic!("table by default") };
    let mut fine = table.film.clone();
    fine.n_theta *= 2;
    for z in &mut fine.zones {
        z.elements *= 2;
    }
    let fine = FilmTable::new(&ReynoldsSolver::new(fine), catcher::case::FILM_TABLE_POINTS);
    let (mut worst, mut largest, mut worst_mass) = (0.0f64, 0.0f64, 0.0f64);
    for (u, v) in &track.states {
        let (a, b) = (table.force(*u, *v), fine.force(*u, *v));
        worst = worst.max((a.damping[0] - b.damping[0]).hypot(a.damping[1] - b.damping[1]));
        largest = largest.max(b.damping[0].hypot(b.damping[1]));
        worst_mass = worst_mass.max((a.added_mass[0][0] - b.added_mass[0][0]).abs() / b.added_mass[0][0]);
    }
    eprintln!("{} states: worst film-force difference {worst:.1} N of {largest:.1} N; added mass {worst_mass:.2e}", track.states.len());
    assert!(track.states.len() > 100 && largest > 100.0);
    assert!(worst < 0.01 * largest, "film force differs by {worst} N of {largest} N");
    assert!(worst_mass < 0.01, "added mass differs by {worst_mass}");
}

/// Section 3.3's comparison on the lumped AB: the film lowers the sustained
/// (whirl-phase) contact force and the AMB deflection ratio well below the
/// squirrel cage alone.
#[test]
fn the_damper_lowers_the_sustained_force_below_the_cage_alone() {
    let sets = ["drop.duration_s=0.2"];
    let sfd = summary("ring-sfd-mu035", &sets);
    let soft = summary("ring-soft-mu035", &sets);
    let (a, b) = (sfd.whirl_mean_contact_force_n, soft.whirl_mean_contact_force_n);
    eprintln!("whirl-phase mean force: sfd {a:.0} N, cage alone {b:.0} N; deflection {} vs {}", sfd.max_deflection_ratio, soft.max_deflection_ratio);
    assert!(a < 0.5 * b, "sfd {a} N vs cage alone {b} N");
    assert!(sfd.max_deflection_ratio < 0.8 * soft.max_deflection_ratio);
}

/// `studies/sfd-optimize.toml` on shortened (0.05 s) drops: the optimiser,
/// with 8 designs, finds the region of the best design of the study's dense
/// 6 × 4 grid (same variables, same judgement) with a third of its drops.
#[test]
fn the_optimiser_finds_the_grids_best_damper_with_a_third_of_the_drops() {
    let dir = tempfile::tempdir().unwrap();
    let case = std::fs::canonicalize("studies/cases/ball-sfd-mu035.toml").unwrap();
    let text = std::fs::read_to_string("studies/sfd-optimize.toml")
        .unwrap()
        .replace("base_case = \"cases/ball-sfd-mu035.toml\"", &format!("base_case = \"{}\"", case.display()))
        .replace("duration_s = 0.5", "duration_s = 0.05")
        .replace("budget = 12", "budget = 8");
    let grid = text.replace("name = \"sfd-optimize\"", "name = \"sfd-grid\"").replace("max = 0.381\n", "max = 0.381\nlevels = 6\n").replace("max = 40.0\n", "max = 40.0\nlevels = 4\n");
    let grid = &grid[..grid.find("[optimizer]").unwrap()];
    let [(grid_runs, g, g_life), (opt_runs, o, o_life)] = common::grid_then_optimizer(dir.path(), grid, &text, ["sfd-grid", "sfd-optimize"]);
    eprintln!("grid {grid_runs} runs, best {g:?} {g_life:.4e}; optimiser {opt_runs} runs, best {o:?} {o_life:.4e}");
    assert_eq!(grid_runs, 48);
    assert!(opt_runs * 3 <= grid_runs, "{opt_runs} optimiser runs for {grid_runs} grid runs");
    // Within one grid step: 0.0508 mm of clearance, a factor 2 of groove ratio (log-spaced 5–40 in 4 levels).
    assert!((o[0] - g[0]).abs() <= 0.0508 + 1e-9, "optimiser {o:?} vs grid {g:?}");
    assert!((o[1].log10() - g[1].log10()).abs() <= 8f64.log10() / 3.0 + 1e-9, "optimiser {o:?} vs grid {g:?}");
    assert!(o_life >= 0.95 * g_life, "optimiser {o_life} vs grid {g_life}");
}
