//! Design search v2 (issue #19): the damper type as a categorical design
//! variable with conditional settings, and multi-fidelity optimisation
//! (short drops screen, full drops confirm), through the real CLI and store.

use std::path::Path;
use std::process::Command;

use catcher::study::expand::plan;
use catcher::study::spec::StudySpec;
use catcher::study::store::{Store, blocking};
use catcher::study::view::StudyView;

fn catcher() -> Command {
    Command::new(env!("CARGO_BIN_EXE_catcher"))
}

const GRID: &str = r#"
[study]
name = "g"
base_case = "cases/ring-fixed-mu035.toml"

[[design]]
path = "bearing.support.type"
choices = ["fixed", "spring"]

[design.set]
spring = ["bearing.support={ type = 'spring', stiffness_n_per_m = 1e8 }"]

[[design]]
path = "bearing.support.stiffness_n_per_m"
values = [1e7, 1e8, 1e9]
when = "spring"

[[design]]
path = "bearing.friction.mu_dynamic"
values = [0.1, 0.35]
"#;

#[test]
fn a_grid_is_a_full_factorial_per_choice_over_its_active_variables() {
    let spec = StudySpec::parse(GRID, "t").unwrap();
    let p = plan(&spec).unwrap();
    let fixed: Vec<_> = p.designs.iter().filter(|d| d.choice("bearing.support.type") == Some("fixed")).collect();
    let spring: Vec<_> = p.designs.iter().filter(|d| d.choice("bearing.support.type") == Some("spring")).collect();
    assert_eq!((fixed.len(), spring.len(), p.designs.len()), (2, 6, 8));
    assert!(fixed.iter().all(|d| d.get("bearing.support.stiffness_n_per_m").is_none()), "inactive under fixed");
    assert!(spring.iter().all(|d| d.get("bearing.support.stiffness_n_per_m").is_some()));
}

#[test]
fn bad_categorical_and_fidelity_input_is_refused_naming_the_field() {
    let text = std::fs::read_to_string("studies/damper-choice.toml").unwrap();
    StudySpec::parse(&text, "t").unwrap();
    let cases = [
        (text.replace("when = \"sfd\"", "when = \"squeeze\""), "is active under no choice"),
        (GRID.replace("when = \"spring\"", "when = []"), "active under no choice"),
        (text.replace("cost = 4.5", ""), "missing field `cost`"),
        (text.replace("cost = 4.5", "cost = 0.5"), "cheapest first"),
        (text.replace("cost = 4.5", "cost = -1"), "must be a finite number > 0"),
        (text.replace("choices = [\"fixed\", \"spring\", \"oring\", \"sfd\"]", "choices = [\"fixed\", \"fixed\"]"), "listed twice"),
        (GRID.replace("path = \"bearing.friction.mu_dynamic\"", "path = \"bearing.friction.mu_dynamic\"\nwhen = \"sfd\""), "'sfd' is not a choice"),
        (format!("{GRID}\n[[fidelity]]\nname = \"a\"\ncost = 1\n[[fidelity]]\nname = \"b\"\ncost = 2\n"), "belong to optimised studies"),
        (text.replace("method = \"bo\"", "method = \"nelder-mead\""), "multi-fidelity search needs bo"),
        // The log scale needs a positive metric; a life is searched on no other.
        (text.replace("metric = \"peak_contact_force_n\"", "metric = \"min_whirl_frequency_hz\""), "objective[0].scale"),
        (text.replace("metric = \"peak_contact_force_n\"", "metric = \"life_drops\"").replace("scale = \"log\"", "scale = \"linear\""), "log scale only"),
        (text.replace("scale = \"log\"", "scale = \"ln\""), "unknown variant `ln`"),
    ];
    for (t, needle) in cases {
        let e = StudySpec::parse(&t, "t").unwrap_err().to_string();
        assert!(e.contains(needle), "'{needle}' not in: {e}");
    }
    // Through the CLI: exit 2, the field named.
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, text.replace("when = \"sfd\"", "when = \"squeeze\"").replace("cases/", &format!("{}/studies/cases/", env!("CARGO_MANIFEST_DIR")))).unwrap();
    let out = catcher().args(["study", "optimize"]).arg(&bad).arg("--db").arg(dir.path().join("x.db")).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("film_clearance_mm") && err.contains("when"), "{err}");
    // A level's own base case that does not exist: exit 2, the field named.
    std::fs::write(&bad, text.replace("base_case = \"cases/ring-fixed-mu035.toml\"", "base_case = \"cases/no-such-case.toml\"").replace("cases/", &format!("{}/studies/cases/", env!("CARGO_MANIFEST_DIR")))).unwrap();
    let out = catcher().args(["study", "optimize"]).arg(&bad).arg("--db").arg(dir.path().join("x.db")).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("no-such-case.toml") && err.contains("fidelity[0].base_case"), "{err}");
}

fn optimize(db: &Path, budget: &str) -> String {
    let out = catcher().args(["study", "optimize", "studies/damper-choice.toml", "--quiet", "--budget", budget, "--db"]).arg(db).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn damper_choice_screens_cheaply_confirms_at_the_truth_stores_fidelities_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("dc.db");
    optimize(&db, "30");
    let view = StudyView::load(&db, "damper-choice").unwrap();
    // Every evaluation is stored with its level; the cost is spent as declared
    // (what is left is less than the dearest proposal: a ball drop with its ring drop, 5.5).
    let cost: f64 = view.all_runs.iter().map(|r| if r.design.fidelity() == Some("ring-0.1s") { 1.0 } else { 4.5 }).sum();
    assert!(cost <= 30.0 + 1e-9 && cost > 30.0 - 5.5, "cost {cost}");
    let cheap = view.all_runs.iter().filter(|r| r.design.fidelity() == Some("ring-0.1s")).count();
    let truth = view.all_runs.iter().filter(|r| r.design.fidelity() == Some("ball-0.2s")).count();
    assert!(cheap > truth && truth >= 2, "cheap {cheap}, truth {truth}");
    assert!(view.all_runs.iter().all(|r| r.status == "done"), "every choice's case builds and runs");
    // The cheap level runs its own base case (ring ABs: no fatigue life), the truth ball ABs (a life).
    for r in &view.all_runs {
        let life = r.metrics.get(catcher::study::metrics::Metric::LifeDrops);
        assert_eq!(life.is_some(), r.design.fidelity() == Some("ball-0.2s"), "{:?}", r.design);
    }
    // Readers default to the truth; every choice was tried at the cheap level.
    assert_eq!(view.designs.len(), truth);
    assert!(view.designs.iter().all(|d| d.parameters.fidelity() == Some("ball-0.2s")));
    for c in ["fixed", "spring", "oring", "sfd"] {
        assert!(view.all_runs.iter().any(|r| r.design.choice("bearing.support.type") == Some(c)), "choice {c} never evaluated");
    }
    // A choice's inactive variables are absent, its active ones present.
    for r in &view.all_runs {
        let has = |p: &str| r.design.get(p).is_some();
        match r.design.choice("bearing.support.type") {
            Some("fixed") => assert!(!has("bearing.support.stiffness_n_per_m") && !has("bearing.support.film_clearance_mm")),
            Some("spring") => assert!(has("bearing.support.stiffness_n_per_m") && !has("bearing.support.film_clearance_mm")),
            Some("sfd") => assert!(has("bearing.support.film_clearance_mm") && !has("bearing.support.damping_ns_per_m")),
            Some("oring") => assert!(has("bearing.support.squeeze_ratio_percent") && !has("bearing.support.stiffness_n_per_m")),
            other => panic!("choice {other:?}"),
        }
    }
    // Each damper type's best truth design, beside the overall ranking.
    let out = catcher().args(["study", "show", "damper-choice", "--json", "--db"]).arg(&db).output().unwrap();
    let shown: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let per = &shown["best_per_choice"];
    assert_eq!(per["path"], "bearing.support.type");
    let per = per["choices"].as_array().unwrap();
    assert_eq!(per.iter().map(|c| c["choice"].as_str().unwrap()).collect::<Vec<_>>(), ["fixed", "spring", "oring", "sfd"]);
    let force = |d: &catcher::study::aggregate::DesignResult| d.metrics.get(catcher::study::metrics::Metric::PeakContactForceN).unwrap();
    for c in per {
        let name = c["choice"].as_str().unwrap();
        let of_choice: Vec<_> = view.designs.iter().filter(|d| d.parameters.choice("bearing.support.type") == Some(name)).collect();
        if of_choice.is_empty() {
            assert!(c["design"].is_null(), "{name}: {c}");
            continue;
        }
        let any_feasible = of_choice.iter().any(|d| d.feasible);
        let best = of_choice.iter().filter(|d| d.feasible == any_feasible).map(|d| force(d)).fold(f64::INFINITY, f64::min);
        let design = of_choice.iter().find(|d| d.design_index as u64 == c["design"]["design_index"].as_u64().unwrap()).expect("a design of that choice");
        assert_eq!((force(design), design.feasible), (best, any_feasible), "{name}");
    }
    let out = catcher().args(["study", "show", "damper-choice", "--db"]).arg(&db).output().unwrap();
    assert!(String::from_utf8_lossy(&out.stdout).contains("best per bearing.support.type:"));
    // The SQL column shows the level.
    let n: i64 = blocking(async {
        let store = Store::open_existing(&db).await.unwrap();
        store.count_design_fidelity("damper-choice", "ball-0.2s").await.unwrap()
    });
    assert_eq!(n as usize, truth);
    // Resume by replay: a larger budget continues; the first 30 cost units come from the store.
    let more = optimize(&db, "38");
    assert!(more.contains("from the store"), "{more}");
    let again = StudyView::load(&db, "damper-choice").unwrap();
    let reused = view.all_runs.iter().all(|r| again.all_runs.iter().any(|s| s.design == r.design && s.design_index == r.design_index));
    assert!(reused, "the stored evaluations are the prefix of the resumed run");
    assert!(again.all_runs.len() > view.all_runs.len());
}

/// Issue #19's damper study: the multi-fidelity search reaches the ball-drop
/// grid's best region (within 10 % of its best peak force, or better) with at
/// most a fifth of its ball drops, in most seeds, and the median seed finds a
/// design at least as good as the grid's best. Measured: 4 of seeds 0–4 within
/// 10 %, 8 of 0–9 (docs/validation.md, "Design search v2"); before the initial
/// design confirmed the cheap level's leaders, 0 of 5.
#[test]
fn damper_choice_reaches_the_ball_grids_best_region_with_a_fifth_of_its_ball_drops() {
    let dir = tempfile::tempdir().unwrap();
    let best = |db: &Path, name: &str| {
        let view = StudyView::load(db, name).unwrap();
        let d = view.best_first().into_iter().find(|d| d.feasible).expect("a feasible design");
        (view.designs.len(), d.metrics.get(catcher::study::metrics::Metric::PeakContactForceN).unwrap())
    };
    let grid_db = dir.path().join("grid.db");
    let out = catcher().args(["study", "run", "studies/damper-choice-grid.toml", "--quiet", "--db"]).arg(&grid_db).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let (grid_drops, grid_best) = best(&grid_db, "damper-choice-grid");
    assert_eq!(grid_drops, 51);
    let mut reached = Vec::new();
    for seed in 0..5 {
        let db = dir.path().join(format!("dc{seed}.db"));
        let out = catcher().args(["study", "optimize", "studies/damper-choice.toml", "--quiet", "--seed", &seed.to_string(), "--db"]).arg(&db).arg("--out").arg(dir.path().join("out")).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let (ball_drops, found) = best(&db, "damper-choice");
        assert!(ball_drops * 5 <= grid_drops, "seed {seed}: {ball_drops} ball drops for the grid's {grid_drops}");
        reached.push((seed, found / grid_best - 1.0));
    }
    let within = reached.iter().filter(|(_, excess)| *excess <= 0.10).count();
    assert!(within >= 3, "within 10 % of the grid's best ({grid_best:.0} N) in {within} of 5 seeds: {reached:?}");
    // The median seed does at least as well as the grid (measured −12 %; +5 %
    // without the leaders in the initial truth points, +46 % before).
    let mut excess: Vec<f64> = reached.iter().map(|r| r.1).collect();
    excess.sort_by(f64::total_cmp);
    assert!(excess[2] <= 0.0, "median seed {:+.0} % from the grid's best: {reached:?}", 100.0 * excess[2]);
}
