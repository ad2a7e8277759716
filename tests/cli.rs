//! The `catcher` command as a user runs it.

use std::process::Command;

fn catcher() -> Command {
    Command::new(env!("CARGO_BIN_EXE_catcher"))
}

#[test]
fn simulate_writes_summary_history_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let out = catcher()
        .args(["simulate", "studies/cases/ring-fixed-mu010.toml", "--quiet", "--set", "drop.duration_s=0.02", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap()).unwrap();
    for key in [
        "peak_contact_force_n", "max_penetration_m", "max_deflection_ratio", "backward_whirl",
        "backward_whirl_duration_s", "min_whirl_frequency_hz", "simulated_time_s", "steps",
        "rhs_evaluations", "wall_time_s", "bearings",
    ] {
        assert!(summary.get(key).is_some(), "summary.json lacks {key}");
    }
    assert!((summary["simulated_time_s"].as_f64().unwrap() - 0.02).abs() < 1e-9);
    assert_eq!(summary["bearings"].as_array().unwrap().len(), 2);
    let history = std::fs::read_to_string(dir.path().join("history.csv")).unwrap();
    let rows = history.lines().count();
    assert!((200..=203).contains(&rows), "10 kHz over 0.02 s: {rows} rows");
    assert!(history.lines().next().unwrap().contains("left_contact_force_n"));
    for plot in ["orbit_left.svg", "orbit_right.svg", "contact_force.svg", "whirl_frequency.svg", "speeds.svg"] {
        let svg = std::fs::read_to_string(dir.path().join(plot)).unwrap();
        assert!(svg.contains("<svg") && svg.len() > 2000, "{plot}");
    }
}

#[test]
fn modes_json_has_the_documented_shape() {
    let out = catcher()
        .args(["modes", "studies/cases/ring-soft-mu035.toml", "--speeds-rpm", "0,10000,20000", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 3);
    assert_eq!(modes[1]["speed_rpm"].as_f64(), Some(10000.0));
    let f: Vec<f64> = modes[0]["frequencies_hz"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert!(f.windows(2).all(|w| w[0] <= w[1]), "ascending");
    assert!(f[0] > 1.0, "rigid-body zero modes are left out");
}

fn expect_bad_input(case_text: &str, needle: &str) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, case_text).unwrap();
    let out = catcher().arg("simulate").arg(&path).arg("--out").arg(dir.path()).arg("--quiet").output().unwrap();
    assert_eq!(out.status.code(), Some(2), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(needle), "expected '{needle}' in: {err}");
    assert!(!err.contains("panicked"));
}

fn reference() -> String {
    std::fs::read_to_string("studies/cases/ring-fixed-mu035.toml").unwrap()
}

#[test]
fn bad_case_files_give_a_clear_error_and_status_2() {
    expect_bad_input(&reference().replacen("clearance_mm = 0.3", "clearance_mm = -0.3", 1), "clearance_mm: must be > 0, got -0.3");
    expect_bad_input(&reference().replacen("node = 0\ntype", "node = 40\ntype", 1), "node 40 is out of range");
    expect_bad_input(&reference().replacen("[drop]", "[drop]\nspeed_rmp = 3", 1), "unknown field `speed_rmp`");
    expect_bad_input(&reference().replacen("duration_s = 0.5", "", 1), "missing field `duration_s`");
    expect_bad_input(&reference().replacen("type = \"ring\"", "type = \"bushing\"", 1), "unknown variant `bushing`, expected one of `ring`, `ball`, `sleeve`");
    expect_bad_input("this is not toml = = =", "bad.toml");
    expect_bad_input(
        &format!("{}\n[solver]\njacobian_reuse_steps = 0\n", reference()),
        "solver.jacobian_reuse_steps: must be an integer in [1, 100], got 0",
    );
}

#[test]
fn bad_overrides_and_arguments_give_status_2() {
    let out = catcher().args(["simulate", "studies/cases/ring-fixed-mu035.toml", "--set", "drop.speed_rpm"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("expected PATH=VALUE"));
    let out = catcher().args(["modes", "studies/cases/ring-fixed-mu035.toml", "--speeds-rpm", "0,fast"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = catcher().args(["simulate", "no/such/case.toml"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read case file"));
}

#[test]
fn fit_oring_writes_a_stable_passive_model() {
    let dir = tempfile::tempdir().unwrap();
    let out = catcher().args(["fit-oring", "data/oring/synthetic-viton70-squeeze20.csv", "--out"]).arg(dir.path()).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let m: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.path().join("model.json")).unwrap()).unwrap();
    let poles = m["poles"].as_array().unwrap();
    assert!(!poles.is_empty());
    assert!(poles.iter().all(|p| p[0].as_f64().unwrap() < 0.0), "stable");
    assert!(m["residues"].as_array().unwrap().iter().all(|r| r[0].as_f64().unwrap() <= 0.0), "passive: non-negative moduli");
    assert!(m["direct"].as_f64().unwrap() > 0.0);
    let ss = &m["state_space"];
    assert_eq!(ss["a"].as_array().unwrap().len(), poles.len());
    assert!(m["fit"]["max_relative_error"].as_f64().unwrap() <= 0.05);
    assert!(dir.path().join("fit.svg").exists() && dir.path().join("fit.png").exists());
    let bad = catcher().args(["fit-oring", "no/such.csv"]).output().unwrap();
    assert_eq!(bad.status.code(), Some(2));
}

/// Several data sets and a squeeze ratio: the interpolated model a case would
/// use, with its error per squeeze ratio printed and stored.
#[test]
fn fit_oring_interpolates_data_sets_and_reports_the_error_per_squeeze_ratio() {
    let dir = tempfile::tempdir().unwrap();
    let sets: Vec<String> = [5, 10, 20, 30].iter().map(|q| format!("data/oring/synthetic-viton70-squeeze{q:02}.csv")).collect();
    let out = catcher().arg("fit-oring").args(&sets).args(["--squeeze-ratio-percent", "15", "--out"]).arg(dir.path()).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("leave-one-out") && stdout.contains("expected here"), "{stdout}");
    let model = dir.path().join("model.json");
    let m: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&model).unwrap()).unwrap();
    let per_set = m["interpolation"]["sets"].as_array().unwrap();
    assert_eq!(per_set.len(), 4);
    assert!(per_set.iter().all(|s| s["max_relative_error"].as_f64().unwrap() <= 0.05), "{per_set:?}");
    assert!(per_set[1]["leave_one_out_max_relative_error"].as_f64().is_some() && per_set[0]["leave_one_out_max_relative_error"].is_null());
    // The stored model is the one a case interpolating the same data builds.
    let from_model = oring_mount(&["bearing.support.data=[]".into(), format!("bearing.support.model=\"{}\"", model.display()), "bearing.support.squeeze_ratio_percent=15".into()]).unwrap();
    let abs: Vec<String> = sets.iter().map(|p| format!("\"{}\"", std::fs::canonicalize(p).unwrap().display())).collect();
    let from_data = oring_mount(&[format!("bearing.support.data=[{}]", abs.join(",")), "bearing.support.squeeze_ratio_percent=15".into()]).unwrap();
    assert_eq!(from_model.rates.len(), from_data.rates.len());
    assert!((from_model.direct / from_data.direct - 1.0).abs() < 1e-9);
    // Several files without a squeeze ratio: refused with the way out.
    let bad = catcher().arg("fit-oring").args(&sets).arg("--out").arg(dir.path()).output().unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--squeeze-ratio-percent"));
}

/// The O-ring mount of the chapter V case built with `sets` overrides.
fn oring_mount(sets: &[String]) -> Result<catcher::model::support::OringMount, String> {
    let o: Vec<catcher::case::Override> = sets.iter().map(|s| s.parse().unwrap()).collect();
    let c = catcher::case::load(std::path::Path::new("studies/cases/ball-oring-mu035.toml"), &o).map_err(|e| e.to_string())?;
    let catcher::model::bearing::AuxBearing::Ball(b) = &c.model.bearings[0] else { panic!("ball case") };
    let catcher::model::support::Support::Oring(m) = &b.support else { panic!("O-ring support") };
    Ok(m.clone())
}

#[test]
fn a_fitted_model_json_is_a_support_input_equal_to_its_data() {
    let dir = tempfile::tempdir().unwrap();
    let csv = std::fs::canonicalize("data/oring/synthetic-viton70-squeeze20.csv").unwrap();
    let out = catcher().arg("fit-oring").arg(&csv).args(["--terms", "8", "--out"]).arg(dir.path()).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let model = dir.path().join("model.json");
    let from_model = oring_mount(&["bearing.support.data=[]".into(), format!("bearing.support.model=\"{}\"", model.display())]).unwrap();
    let from_data = oring_mount(&[format!("bearing.support.data=[\"{}\"]", csv.display()), "bearing.support.terms=8".into()]).unwrap();
    // An 8-pole grid less the terms negligible in this set, the same both ways.
    let n = from_data.rates.len();
    assert!(n <= 8 && n > 1 && from_model.rates.len() == n, "{n} vs {}", from_model.rates.len());
    assert_eq!(from_model.n_rings, 2.0);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs());
    assert!(close(from_model.direct, from_data.direct));
    for j in 0..n {
        assert!(close(from_model.rates[j], from_data.rates[j]) && close(from_model.residues[j], from_data.residues[j]), "term {j}");
    }

    // A squeeze ratio the model was not fitted at is refused, and so is a model that is not stable or passive.
    let wrong = oring_mount(&["bearing.support.data=[]".into(), format!("bearing.support.model=\"{}\"", model.display()), "bearing.support.squeeze_ratio_percent=10".into()]).unwrap_err();
    assert!(wrong.contains("support.model") && wrong.contains("fitted at squeeze_ratio_percent 20"), "{wrong}");
    let both = oring_mount(&[format!("bearing.support.model=\"{}\"", model.display())]).unwrap_err();
    assert!(both.contains("not both"), "{both}");
    let text = std::fs::read_to_string(&model).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&text).unwrap();
    json["poles"][0][0] = serde_json::json!(5.0);
    std::fs::write(dir.path().join("unstable.json"), json.to_string()).unwrap();
    let e = oring_mount(&["bearing.support.data=[]".into(), format!("bearing.support.model=\"{}\"", dir.path().join("unstable.json").display())]).unwrap_err();
    assert!(e.contains("poles[0]") && e.contains("stable"), "{e}");
    let mut json: serde_json::Value = serde_json::from_str(&text).unwrap();
    json["residues"][1][0] = serde_json::json!(1e6);
    std::fs::write(dir.path().join("active.json"), json.to_string()).unwrap();
    let e = oring_mount(&["bearing.support.data=[]".into(), format!("bearing.support.model=\"{}\"", dir.path().join("active.json").display())]).unwrap_err();
    assert!(e.contains("residues[1]") && e.contains("passive"), "{e}");
}

#[test]
fn thermal_network_prints_every_resistance_and_capacity_with_its_formula() {
    let out = catcher().args(["thermal-network", "studies/cases/ball-fixed-mu035.toml", "--json"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let b = &v["bearings"][0];
    let symbols: Vec<&str> = b["resistances"].as_array().unwrap().iter().map(|r| r["symbol"].as_str().unwrap()).collect();
    for s in ["R_Li", "R_Le", "R_b", "R_1", "R_2", "R_i", "R_s", "R_e", "R_hr", "R_ha", "R_h", "R_sa"] {
        assert!(symbols.contains(&s), "{s} missing from {symbols:?}");
    }
    for r in b["resistances"].as_array().unwrap() {
        assert!(r["value_k_per_w"].as_f64().unwrap() > 0.0 && !r["formula"].as_str().unwrap().is_empty());
    }
    // The balls' capacity is n m_b c_p: 10 × 0.0284 kg × 460 J/(kg·K).
    let balls = b["capacities"].as_array().unwrap().iter().find(|c| c["node"] == "balls").unwrap();
    assert!((balls["capacity_j_per_k"].as_f64().unwrap() / (10.0 * 7850.0 * std::f64::consts::PI / 6.0 * 0.01905_f64.powi(3) * 460.0) - 1.0).abs() < 1e-9);
    assert!(!symbols.contains(&"R_SFD"));
    // A squeeze-film damper adds its film, eq. (56), lands and groove side by
    // side (Table 5: two 25.4 mm lands at 0.254 mm, a 12.7 mm groove at 5.08 mm, oil 0.13 W/(m·K)).
    let out = catcher().args(["thermal-network", "studies/cases/ball-sfd-mu035.toml", "--json"]).output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let r_sfd = v["bearings"][0]["resistances"].as_array().unwrap().iter().find(|r| r["symbol"] == "R_SFD").unwrap()["value_k_per_w"].as_f64().unwrap();
    let g = |l: f64, c: f64| 2.0 * std::f64::consts::PI * 0.13 * l / ((0.0635 + c) / 0.0635f64).ln();
    let expected = 1.0 / (g(0.0508, 0.254e-3) + g(0.0127, 5.08e-3));
    assert!((r_sfd / expected - 1.0).abs() < 1e-9, "{r_sfd} vs {expected}");
    // A ring-AB case has no network: a clear error, exit status 2.
    let out = catcher().args(["thermal-network", "studies/cases/ring-fixed-mu035.toml"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no ball bearing"));
}

#[test]
fn a_ball_drop_reports_both_lives_its_duration_and_its_heat_sources() {
    let dir = tempfile::tempdir().unwrap();
    let out = catcher()
        .args(["simulate", "studies/cases/ball-fixed-mu035.toml", "--quiet", "--set", "drop.duration_s=0.05", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let s: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["drop_duration_s"].as_f64(), Some(0.05));
    let (life, calibrated) = (s["fatigue_life_drops"].as_f64().unwrap(), s["fatigue_life_drops_calibrated"].as_f64().unwrap());
    assert!(life > calibrated, "the calibration shortens the life: {life} vs {calibrated}");
    let b = &s["bearings"][0];
    for key in ["friction_energy_j", "load_drag_energy_j", "viscous_drag_energy_j", "whirl_mean_contact_force_n"] {
        assert!(b[key].as_f64().is_some(), "{key}");
    }
    assert_eq!(b["final_temperature_rises_k"].as_array().unwrap().len(), 5);
    // A bad calibration is refused with its field named, exit status 2.
    let out = catcher()
        .args(["simulate", "studies/cases/ball-fixed-mu035.toml", "--quiet", "--set", "bearing.fatigue.calibrated_sn_coefficient_pa=-1", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("fatigue.calibrated_sn_coefficient_pa") && e.contains("-1"), "{e}");
}
