//! The wavy friction spring support (chapter IV) through the CLI: the static
//! check, bad input, and a short drop.

use std::process::Command;

mod common;

fn catcher() -> Command {
    Command::new(env!("CARGO_BIN_EXE_catcher"))
}

const CASE: &str = "studies/cases/ball-wfs-mu035.toml";

#[test]
fn wfs_static_prints_the_geometry_and_a_balanced_solution() {
    let out = catcher().args(["wfs-static", CASE, "--load-n", "500", "--json"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let s = &v[0];
    assert_eq!(s["geometry"]["nodes"].as_array().unwrap().len(), 73);
    assert_eq!(s["geometry"]["elements"].as_array().unwrap().len(), 72);
    assert_eq!(s["node_displacements_m"].as_array().unwrap().len(), 73);
    // The race contacts carry the load: their normal forces, resolved, balance 500 N downwards.
    let nodes = s["geometry"]["nodes"].as_array().unwrap();
    let race_nodes = s["geometry"]["race_nodes"].as_array().unwrap();
    let forces = s["race_contact_forces_n"].as_array().unwrap();
    let mut net = [0.0, 0.0];
    for (n, f) in race_nodes.iter().zip(forces) {
        let p = &nodes[n.as_u64().unwrap() as usize];
        let (y, z) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
        let r = y.hypot(z);
        net[0] += f.as_f64().unwrap() * y / r;
        net[1] += f.as_f64().unwrap() * z / r;
    }
    assert!((net[1] + 500.0).abs() < 1e-3 && net[0].abs() < 1e-3, "{net:?}");
    let k = s["radial_stiffness_n_per_m"].as_f64().unwrap();
    let bump = s["bump_foil_stiffness_per_bump_n_per_m"].as_f64().unwrap();
    assert!(k > bump && k < 20.0 * bump, "{k} vs one bump {bump}");
    // Text form names the housing bore the geometry implies.
    let out = catcher().args(["wfs-static", CASE, "--load-n", "500"]).output().unwrap();
    assert!(String::from_utf8_lossy(&out.stdout).contains("housing bore radius 67.957 mm"));
}

#[test]
fn bad_wavy_spring_input_is_named() {
    for (set, needle) in [
        ("bearing.support.n_bumps=0", "support.n_bumps: must be in [1, 200]"),
        ("bearing.support.arc_deg=360", "support.arc_deg: must be in (0, 360)"),
        ("bearing.support.thickness_mm=0", "support.thickness_mm: must be > 0"),
        ("bearing.support.element_lengths_mm=[9.87, 3.25]", "needs the six elements of a bump"),
        ("bearing.support.element_lengths_mm=[9.87, 3.25, 3.25, 8.0, 3.25, 3.25]", "must return to its base"),
        ("bearing.support.n_bumps=40", "support.n_bumps: 40 bumps of pitch"),
        ("bearing.support.mu_dynamic=-0.1", "support.mu_dynamic: must be in [0, 10]"),
        ("bearing.support.reduction=\"modal\"", "reduction"),
    ] {
        let out = catcher().args(["wfs-static", CASE, "--load-n", "100", "--set", set]).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{set}: {err}");
        assert!(err.contains(needle), "{set}: {err}");
    }
    let out = catcher().args(["wfs-static", "studies/cases/ball-fixed-mu035.toml", "--load-n", "100"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no bearing has a `wavy_spring` support"));
}

/// A short drop on the spring completes, and the race moves on the spring
/// (its sag under its own weight before the rotor lands is the spring's).
#[test]
fn a_drop_on_the_wavy_spring_runs() {
    let dir = tempfile::tempdir().unwrap();
    let out = catcher().args(["simulate", CASE, "--quiet", "--set", "drop.duration_s=0.004", "--out"]).arg(dir.path()).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "completed");
    let history = std::fs::read_to_string(dir.path().join("history.csv")).unwrap();
    let header: Vec<&str> = history.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "left_race_z_m").unwrap();
    let last: Vec<&str> = history.lines().last().unwrap().split(',').collect();
    let sag: f64 = last[col].parse().unwrap();
    assert!(sag < -1e-6 && sag > -5e-5, "race z {sag} m");
}

/// The spring's friction at eq. (63)'s ε_f = 1e4, held implicitly by the
/// integrator (the default), gives the drop the explicit law gives, at a
/// tenth of the steps: over the first impact (15 ms) the maximum deflection
/// ratio agrees within a tenth of what ε_f = 100 moves it by (measured:
/// 6e-5 against 0.018).
#[test]
fn the_springs_friction_held_implicitly_gives_the_explicit_laws_drop() {
    let run = |sets: &[&str]| {
        let dir = tempfile::tempdir().unwrap();
        let mut cmd = catcher();
        cmd.args(["simulate", CASE, "--quiet", "--set", "drop.duration_s=0.015"]);
        for s in sets {
            cmd.args(["--set", s]);
        }
        let out = cmd.arg("--out").arg(dir.path()).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap()).unwrap();
        (summary["max_deflection_ratio"].as_f64().unwrap(), summary["steps"].as_u64().unwrap())
    };
    let (implicit, implicit_steps) = run(&[]);
    let (explicit, explicit_steps) = run(&["bearing.support.implicit_friction=false"]);
    let (coarse, _) = run(&["bearing.support.epsilon_f_s_per_m=100"]);
    eprintln!("deflection ratio: implicit {implicit} ({implicit_steps} steps), explicit {explicit} ({explicit_steps}), ε_f 100 {coarse}");
    assert!((coarse - explicit).abs() > 5e-3, "ε_f 100 {coarse} against 1e4 {explicit}: the test would not tell them apart");
    assert!((implicit - explicit).abs() < 0.1 * (coarse - explicit).abs(), "implicit {implicit} against explicit {explicit} (ε_f 100: {coarse})");
    assert!(implicit_steps * 5 < explicit_steps, "{implicit_steps} steps against {explicit_steps}");
}

/// Section 4.5 takes μ_s = μ_d: a case that leaves `mu_static` out gets it,
/// and a study varying `mu_dynamic` moves both.
#[test]
fn mu_static_left_out_follows_mu_dynamic() {
    use catcher::model::bearing::AuxBearing;
    let load = |sets: &[&str]| {
        let o: Vec<catcher::case::Override> = sets.iter().map(|s| s.parse().unwrap()).collect();
        let c = catcher::case::load(std::path::Path::new(CASE), &o).unwrap();
        let AuxBearing::Ball(b) = &c.model.bearings[0] else { panic!("ball case") };
        (b.shaft.friction.mu_static, b.shaft.friction.mu_dynamic)
    };
    assert_eq!(load(&[]), (0.35, 0.35));
    assert_eq!(load(&["bearing.friction.mu_dynamic=0.4"]), (0.4, 0.4));
    assert_eq!(load(&["bearing.friction.mu_static=0.5"]), (0.5, 0.35));
}

/// `studies/wfs-optimize.toml` on shortened (0.05 s) drops: the optimiser,
/// with 8 designs, reaches the best life of the study's 5 × 5 grid (same
/// variables, same judgement) with under a third of its drops, at the grid's
/// thickness within one grid step. The life is nearly flat in μ_w once the
/// whirl is gone, so μ_w itself is not pinned.
#[test]
fn the_optimiser_finds_the_grids_best_spring_with_a_third_of_the_drops() {
    let dir = tempfile::tempdir().unwrap();
    let case = std::fs::canonicalize(CASE).unwrap();
    let text = std::fs::read_to_string("studies/wfs-optimize.toml")
        .unwrap()
        .replace("base_case = \"cases/ball-wfs-mu035.toml\"", &format!("base_case = \"{}\"", case.display()))
        .replace("duration_s = 0.5", "duration_s = 0.05")
        .replace("budget = 12", "budget = 8");
    let grid = text.replace("name = \"wfs-optimize\"", "name = \"wfs-grid\"").replace("max = 0.4\n", "max = 0.4\nlevels = 5\n").replace("max = 1.5\n", "max = 1.5\nlevels = 5\n");
    let grid = &grid[..grid.find("[optimizer]").unwrap()];
    let [(grid_runs, g, g_life), (opt_runs, o, o_life)] = common::grid_then_optimizer(dir.path(), grid, &text, ["wfs-grid", "wfs-optimize"]);
    eprintln!("grid {grid_runs} runs, best {g:?} {g_life:.4e}; optimiser {opt_runs} runs, best {o:?} {o_life:.4e}");
    assert_eq!(grid_runs, 50);
    assert!(opt_runs * 3 <= grid_runs, "{opt_runs} optimiser runs for {grid_runs} grid runs");
    assert!((o[1] - g[1]).abs() <= 0.25 + 1e-9, "thickness: optimiser {o:?} vs grid {g:?}");
    assert!(o_life >= 0.95 * g_life, "optimiser {o_life} vs grid {g_life}");
}

/// The strip is the outer race's thermal path to the housing: R_WFS along the
/// strip, in series with R_e, printed by `catcher thermal-network`.
#[test]
fn the_spring_is_a_thermal_resistance_between_race_and_housing() {
    use catcher::model::bearing::AuxBearing;
    let c = catcher::case::load(std::path::Path::new(CASE), &[]).unwrap();
    let AuxBearing::Ball(b) = &c.model.bearings[0] else { panic!("ball case") };
    let g = &b.thermal.as_ref().expect("thermal network").geometry;
    let r = g.support_resistance.expect("R_WFS");
    // 23 paths of 3.25 + 9.87 + 3.25 mm of a 16 mm × 0.5 mm strip.
    let expected = 16.37e-3 / (g.k_steel * 16e-3 * 0.5e-3 * 23.0);
    assert_eq!(r.symbol, "R_WFS");
    assert!((r.value_k_per_w / expected - 1.0).abs() < 1e-9, "{} vs {expected}", r.value_k_per_w);
    let out = catcher().args(["thermal-network", CASE]).output().unwrap();
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("R_WFS"));
}

/// The text's own check (Figs. 46–47): a load on the spring at node 42.
#[test]
fn wfs_static_loads_node_42_as_the_text_does() {
    let out = catcher().args(["wfs-static", CASE, "--load-n", "50", "--at-node", "42", "--json"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let d = |n: usize| {
        let p = &v[0]["node_displacements_m"][n - 1];
        p[0].as_f64().unwrap().hypot(p[1].as_f64().unwrap())
    };
    assert_eq!(v[0]["at_node"], 42);
    assert!(d(42) > 3.0 * d(72), "node 42 {} m, node 72 {} m", d(42), d(72));
    assert!(v[0]["race_contact_forces_n"].as_array().unwrap().iter().all(|f| f.as_f64() == Some(0.0)));
    for bad in ["0", "99"] {
        let out = catcher().args(["wfs-static", CASE, "--load-n", "50", "--at-node", bad]).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "--at-node {bad}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("--at-node"));
    }
}
