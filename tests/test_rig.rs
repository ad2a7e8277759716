//! Chapter VII tools: `catcher spectrum` on drops and `catcher hill`, the
//! Mathieu–Hill stability chart, against the text's numbers.

use std::path::Path;
use std::process::{Command, Output};

use serde_json::Value;

fn catcher(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_catcher")).args(args).output().unwrap()
}

fn json(args: &[&str]) -> Value {
    let out = catcher(args);
    assert!(out.status.success(), "catcher {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

fn p(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// `catcher simulate CASE --out RUN --quiet` with `--set` overrides; the run must succeed.
fn simulate(case: &str, run: &Path, sets: &[&str]) {
    let mut args = vec!["simulate", case, "--out", p(run), "--quiet"];
    for s in sets {
        args.extend(["--set", s]);
    }
    let out = catcher(&args);
    assert!(out.status.success(), "catcher {args:?}: {}", String::from_utf8_lossy(&out.stderr));
}

/// Section 7.3: with the measured 55.94 Hz and 30 % of each revolution out of
/// contact, the rig is parametrically unstable where it whirled (½X while
/// passing 5700 rpm, 1X near 3000 rpm) and stable between.
#[test]
fn hill_finds_the_rigs_whirls_at_its_natural_frequency() {
    let dir = tempfile::tempdir().unwrap();
    let r = json(&["hill", "studies/cases/ring-fixed-mu035.toml", "--natural-frequency-hz", "55.94", "--speeds-rpm", "5700,3000,4200", "--out", p(dir.path()), "--json"]);
    let point = |rpm: f64| r["points"].as_array().unwrap().iter().find(|x| x["speed_rpm"].as_f64() == Some(rpm)).unwrap().clone();
    assert_eq!(point(5700.0)["stable"], false, "{}", point(5700.0));
    assert_eq!(point(3000.0)["stable"], false, "{}", point(3000.0));
    assert_eq!(point(4200.0)["stable"], true, "{}", point(4200.0));
    let bands: Vec<(f64, f64)> = r["unstable_speed_ratio_bands"].as_array().unwrap().iter().map(|b| (b[0].as_f64().unwrap(), b[1].as_f64().unwrap())).collect();
    let inside = |x: f64| bands.iter().any(|(lo, hi)| *lo <= x && x <= *hi);
    assert!(inside(1.7) && inside(1.0 / 1.19), "the text's 1.7 ω_n and ω_n/1.19 are in tongues: {bands:?}");
    assert!(!inside(1.25) && !inside(2.5));
    // The text's α of eq. 125: 0.7 ω_n²/ω².
    let alpha = point(5700.0)["alpha"].as_f64().unwrap();
    let s = point(5700.0)["speed_ratio"].as_f64().unwrap();
    assert!((alpha - 0.7 / (s * s)).abs() < 1e-12);
    for f in ["hill.svg", "hill.png", "hill.json"] {
        assert!(dir.path().join(f).exists(), "{f}");
    }
}

/// Without --natural-frequency-hz, hill measures it as the text did, from a
/// 0 rpm drop of the rig: the same number `catcher spectrum` reads off that
/// drop. (On the reference rotor's ring ABs the 0 rpm drop is no bounce
/// measurement: after 0.2 s the rotor still settles into the bottom of the
/// clearance, and that slow motion dominates the spectrum.)
#[test]
fn hill_measures_the_natural_frequency_from_a_0_rpm_drop() {
    let dir = tempfile::tempdir().unwrap();
    let case = "studies/cases/rig-0rpm.toml";
    let r = json(&["hill", case, "--out", p(&dir.path().join("hill")), "--json"]);
    let fn_hz = r["natural_frequency_hz"].as_f64().unwrap();
    let run = dir.path().join("bounce");
    simulate(case, &run, &["drop.speed_rpm=0", "drop.duration_s=0.6"]);
    let s = json(&["spectrum", p(&run), "--from-s", "0.2", "--json"]);
    assert!((s["dominant_frequency_hz"].as_f64().unwrap() - fn_hz).abs() < 1e-6 * fn_hz, "{fn_hz} vs {}", s["dominant_frequency_hz"]);
    assert!((20.0..500.0).contains(&fn_hz), "a rotor bouncing on its AB: {fn_hz} Hz");
}

/// The full spectrum's whirl frequency against eq. 113's time-domain whirl
/// (the `whirl_hz` history column): two independent readings of one orbit.
#[test]
fn the_full_spectrum_reads_the_backward_whirl_of_eq_113() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("drop");
    simulate("studies/cases/ring-fixed-mu035.toml", &run, &["drop.duration_s=0.35"]);
    let s = json(&["spectrum", p(&run), "--from-s", "0.1", "--node", "0", "--waterfall", "--segment-s", "0.1", "--json"]);
    assert_eq!(s["bearing"], "left");
    let whirl = s["whirl_frequency_hz"].as_f64().unwrap();
    let resolution = s["resolution_hz"].as_f64().unwrap();
    let csv = std::fs::read_to_string(run.join("history.csv")).unwrap();
    let cols = catcher::report::parse_history_csv(&csv).unwrap();
    let get = |n: &str| cols.iter().find(|(h, _)| h == n).unwrap().1.clone();
    let (t, w) = (get("time_s"), get("left_whirl_hz"));
    let span: Vec<f64> = t.iter().zip(&w).filter(|(t, _)| **t >= 0.1).map(|(_, w)| *w).collect();
    let mean = span.iter().sum::<f64>() / span.len() as f64;
    assert!(whirl < 0.0, "backward whirl: {whirl}");
    assert!((whirl - mean).abs() < 1.5 * resolution, "full spectrum {whirl} Hz vs eq. 113 mean {mean} Hz (resolution {resolution})");
    for f in ["spectrum.svg", "spectrum.png", "spectrum.csv", "waterfall.svg", "waterfall.png", "waterfall.csv"] {
        assert!(run.join(f).exists(), "{f}");
    }
    // Bad input names the option.
    for (args, field) in [
        (vec!["spectrum", p(&run), "--window", "kaiser"], "--window"),
        (vec!["spectrum", p(&run), "--node", "5"], "--node"),
        (vec!["spectrum", p(&run), "--from-s", "9"], "--from-s"),
        (vec!["spectrum", p(&run), "--waterfall", "--segment-s", "5"], "--segment-s"),
        (vec!["spectrum", p(&run.join("nope"))], "RUN_DIR"),
        (vec!["hill", "studies/cases/ring-fixed-mu035.toml", "--natural-frequency-hz", "50", "--speeds-rpm", "0"], "--speeds-rpm"),
        (vec!["hill", "studies/cases/ring-fixed-mu035.toml", "--loose-fraction", "1.5", "--natural-frequency-hz", "50"], "--loose-fraction"),
        (vec!["hill", "studies/cases/ring-fixed-mu035.toml", "--natural-frequency-hz=-3"], "--natural-frequency-hz"),
    ] {
        let out = catcher(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains(field), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    }
}

/// Anisotropic supports (the rig's load cells, Table 17): the rotor bouncing
/// at 0 rpm on soft supports rings at f ∝ √k_z. Four times the vertical
/// stiffness doubles the vertical frequency, less a few per cent from the
/// rotor's own bending compliance in series (its first bending mode lies
/// near 85 Hz on these supports); four times the horizontal stiffness leaves
/// it alone.
#[test]
fn vertical_and_horizontal_support_stiffness_act_on_their_own_axes() {
    let dir = tempfile::tempdir().unwrap();
    let bounce = |extra: &[&str]| -> f64 {
        let run = dir.path().join(format!("run{}", extra.len() + extra.first().map_or(0, |e| e.len())));
        let mut sets = vec!["drop.speed_rpm=0", "drop.duration_s=1.2", "bearing.support.stiffness_n_per_m=5e5", "bearing.support.damping_ns_per_m=20"];
        sets.extend(extra);
        simulate("studies/cases/ring-soft-mu035.toml", &run, &sets);
        json(&["spectrum", p(&run), "--from-s", "0.4", "--json"])["dominant_frequency_hz"].as_f64().unwrap()
    };
    let base = bounce(&[]);
    let stiff_vertical = bounce(&["bearing.support.vertical_stiffness_n_per_m=2e6"]);
    let stiff_horizontal = bounce(&["bearing.support.horizontal_stiffness_n_per_m=2e6"]);
    let ratio = stiff_vertical / base;
    assert!((1.85..2.02).contains(&ratio), "√4 = 2 less the shaft's compliance: {base} → {stiff_vertical} Hz ({ratio})");
    assert!((stiff_horizontal - base).abs() < 0.005 * base, "horizontal stiffness moved the vertical bounce: {base} → {stiff_horizontal}");
    let out = catcher(&["simulate", "studies/cases/ring-soft-mu035.toml", "--out", p(&dir.path().join("bad")), "--set", "bearing.support.vertical_stiffness_n_per_m=-1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("vertical_stiffness_n_per_m"), "{}", String::from_utf8_lossy(&out.stderr));
}

/// The weight the AB carries at rest, from statics: the self-aligning bearing
/// (node 0) and the AB share the rotor's weight by moments about node 0.
fn static_ab_load(case: &str, ab_node: usize) -> f64 {
    let c: toml::Value = toml::from_str(&std::fs::read_to_string(case).unwrap()).unwrap();
    let rho = c["rotor"]["density_kg_m3"].as_float().unwrap();
    let (mut x, mut xs, mut moment) = (0.0, vec![0.0], 0.0);
    for e in c["rotor"]["element"].as_array().unwrap() {
        let (l, d) = (e["length_mm"].as_float().unwrap() / 1e3, e["od_mm"].as_float().unwrap() / 1e3);
        let m = rho * std::f64::consts::PI * d * d / 4.0 * l;
        moment += m * (x + l / 2.0);
        x += l;
        xs.push(x);
    }
    for d in c["rotor"]["disk"].as_array().unwrap() {
        moment += d["mass_kg"].as_float().unwrap() * xs[d["node"].as_integer().unwrap() as usize];
    }
    9.81 * moment / xs[ab_node]
}

fn history_mean(run: &Path, column: &str, from_s: f64) -> f64 {
    let columns = catcher::report::parse_history_csv(&std::fs::read_to_string(run.join("history.csv")).unwrap()).unwrap();
    let get = |name: &str| &columns.iter().find(|(h, _)| h == name).unwrap().1;
    let values: Vec<f64> = get("time_s").iter().zip(get(column)).filter(|(t, _)| **t >= from_s).map(|(_, v)| *v).collect();
    values.iter().sum::<f64>() / values.len() as f64
}

/// The rig rotor (a declared reconstruction of Fig. 101, calibrated on its
/// shaft diameter) bounces on the 7009 AB at the text's 55.94 Hz (Fig. 113),
/// and, held at the drive end by the self-aligning bearing that stays engaged
/// through the drop, rests on the AB with the share of its weight that
/// statics gives (the text: "nearly 60 N", Fig. 99).
#[test]
fn the_rig_rotor_bounces_at_the_texts_frequency_and_rests_its_weight_share_on_the_ab() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("rig0");
    let case = "studies/cases/rig-0rpm.toml";
    simulate(case, &run, &[]);
    let s = json(&["spectrum", p(&run), "--from-s", "0.2", "--json"]);
    let f = s["dominant_frequency_hz"].as_f64().unwrap();
    assert!((f - 55.94).abs() < 0.015 * 55.94, "bounce {f} Hz against the text's 55.94 Hz");
    let statics = static_ab_load(case, 14);
    let mean = history_mean(&run, "ab_contact_force_n", 0.3);
    assert!((mean - statics).abs() < 0.03 * statics, "mean AB force {mean} N against statics {statics} N");
    assert!((50.0..75.0).contains(&statics), "the text's ~60 N: {statics} N");
}

/// Section 7.2: dropped at 5,800 rpm, the rig whirls forward at half its spin
/// (the text: about 48 Hz while passing 5,700 rpm), driven by the cyclic loss
/// of contact and the once-per-revolution imbalance.
///
/// At this speed the rig has two forward states, ½X and 1X, and which one a
/// 1.2 s drop settles in moves with any perturbation of the step sequence (a
/// different tolerance, or the rounding of the ball directions: measured,
/// docs/validation.md, "Rig correlation"). So three drops that differ only in
/// tolerance are run: each must whirl forward in one of the two states, and
/// at least one at ½X.
#[test]
fn the_rig_dropped_at_5800_rpm_whirls_forward_at_half_its_spin() {
    let dir = tempfile::tempdir().unwrap();
    let mut ratios = Vec::new();
    for tolerance in ["5e-8", "1e-7", "2e-7"] {
        let run = dir.path().join(format!("rig5800-{tolerance}"));
        simulate("studies/cases/rig-5800rpm.toml", &run, &["drop.duration_s=1.2", &format!("solver.tolerance={tolerance}")]);
        let s = json(&["spectrum", p(&run), "--from-s", "0.4", "--json"]);
        let (whirl, spin) = (s["whirl_frequency_hz"].as_f64().unwrap(), s["mean_rotor_speed_hz"].as_f64().unwrap());
        assert!(whirl > 0.0, "tolerance {tolerance}: forward: {whirl} Hz");
        let ratio = whirl / spin;
        assert!((ratio - 0.5).abs() < 0.025 || (ratio - 1.0).abs() < 0.025, "tolerance {tolerance}: whirl {whirl} Hz at spin {spin} Hz is neither ½X nor 1X");
        ratios.push(ratio);
    }
    assert!(ratios.iter().any(|r| (r - 0.5).abs() < 0.025), "no drop settled at ½X: whirl/spin {ratios:?}");
}
