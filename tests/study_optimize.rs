//! `catcher study optimize` on a real damper study (issue #6): the optimiser
//! against a dense grid of the same study, kill-and-resume, and bad input.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use catcher::study::aggregate::{Senses, designs};
use catcher::study::spec::StudySpec;
use catcher::study::store::{Store, blocking};

mod common;

fn catcher() -> Command {
    Command::new(env!("CARGO_BIN_EXE_catcher"))
}

/// (design parameters, feasible, first objective) of every design of a stored study.
fn stored(db: &Path, name: &str) -> Vec<(Vec<f64>, bool, Option<f64>)> {
    let (spec, runs) = blocking(async {
        let store = Store::open_existing(db).await.unwrap();
        let s = store.study(name).await.unwrap();
        (s.spec_toml.clone(), store.runs(s.id).await.unwrap())
    });
    let spec = StudySpec::parse(&spec, name).unwrap();
    let (goals, limits) = (spec.goals().unwrap(), spec.limits().unwrap());
    designs(&runs, spec.aggregate.robust, &Senses::new(&goals, &limits), &limits)
        .into_iter()
        .map(|d| (d.parameters.0.iter().map(|p| p.1.as_number().unwrap()).collect(), d.feasible, d.metrics.get(goals[0].metric)))
        .collect()
}

fn best(d: &[(Vec<f64>, bool, Option<f64>)]) -> (Vec<f64>, f64) {
    d.iter()
        .filter(|x| x.1)
        .map(|x| (x.0.clone(), x.2.unwrap()))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("a feasible design")
}

#[test]
fn optimiser_matches_the_dense_grid_with_a_third_of_the_drops() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("s.db");
    let out = catcher().args(["study", "run", "--quiet", "studies/damper-grid.toml", "--db"]).arg(&db).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = catcher()
        .args(["study", "optimize", "--quiet", "studies/damper-optimize.toml", "--db"])
        .arg(&db)
        .arg("--out")
        .arg(dir.path().join("opt"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("best designs"), "{text}");
    assert!(dir.path().join("opt/convergence.svg").exists() && dir.path().join("opt/convergence.png").exists());

    let grid = stored(&db, "damper-grid");
    let opt = stored(&db, "damper-optimize");
    assert_eq!(grid.len(), 49);
    assert!(opt.len() * 3 <= grid.len(), "{} optimiser drops for {} grid drops", opt.len(), grid.len());
    let (g, g_force) = best(&grid);
    let (o, o_force) = best(&opt);
    // Within one grid step (a factor 100^(1/6) = 2.15 in stiffness and damping, both log-spaced).
    let step = (100f64.log10()) / 6.0;
    for j in 0..2 {
        assert!((o[j].log10() - g[j].log10()).abs() <= step, "optimiser {o:?} vs grid {g:?}");
    }
    assert!(o_force <= g_force * 1.05, "optimiser {o_force} N vs grid {g_force} N");

    // The optimised study reads like any other: show, pareto and map.
    for args in [
        vec!["study", "show", "damper-optimize"],
        vec!["pareto", "damper-optimize", "--x", "peak_contact_force_n", "--y", "max_deflection_ratio"],
    ] {
        let out = catcher().args(&args).arg("--db").arg(&db).output().unwrap();
        assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    }
    // Rerunning with the same budget simulates nothing.
    let out = catcher().args(["study", "optimize", "--quiet", "studies/damper-optimize.toml", "--db"]).arg(&db).arg("--out").arg(dir.path().join("opt")).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("16 from the store, 0 runs simulated now"), "{text}");
}

fn write_study(dir: &Path) -> PathBuf {
    let case = std::fs::canonicalize("studies/cases/ring-soft-mu035.toml").unwrap();
    let text = std::fs::read_to_string("studies/damper-optimize.toml")
        .unwrap()
        .replace("name = \"damper-optimize\"", "name = \"kill\"")
        .replace("base_case = \"cases/ring-soft-mu035.toml\"", &format!("base_case = \"{}\"", case.display()))
        .replace("duration_s = 0.15", "duration_s = 0.3")
        .replace("budget = 16", "budget = 12")
        .replace("batch = 2", "batch = 1")
        .replace("initial = 6", "initial = 4");
    let path = dir.join("kill.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_killed_optimisation_resumes_with_the_points_of_an_uninterrupted_run() {
    let dir = tempfile::tempdir().unwrap();
    let study = write_study(dir.path());
    let (killed, clean) = (dir.path().join("killed.db"), dir.path().join("clean.db"));
    let mut child = catcher()
        .args(["study", "optimize", "--quiet", "--jobs", "1"])
        .arg(&study)
        .arg("--db")
        .arg(&killed)
        .arg("--out")
        .arg(dir.path().join("o1"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    common::wait_for_done_runs(&mut child, &killed, "kill", 6);
    child.kill().unwrap();
    child.wait().unwrap();
    let partial = stored(&killed, "kill");
    assert!(partial.len() < 12, "killed after {} designs", partial.len());
    // A stored design whose runs are not all done must be simulated again, not
    // counted as "from the store": make the last completed design pending again
    // (as a kill in the middle of its runs leaves it).
    blocking(async {
        let options = sqlx::sqlite::SqliteConnectOptions::new().filename(&killed);
        let pool = sqlx::SqlitePool::connect_with(options).await.unwrap();
        sqlx::query("UPDATE runs SET status = 'pending' WHERE design_index = (SELECT MAX(design_index) FROM runs WHERE status = 'done')")
            .execute(&pool)
            .await
            .unwrap();
        pool.close().await;
    });
    // Designs whose runs are all done: what the resumed run takes from the store.
    let complete = blocking(async {
        let store = Store::open_existing(&killed).await.unwrap();
        let runs = store.runs(store.study("kill").await.unwrap().id).await.unwrap();
        let mut by_design: std::collections::BTreeMap<i64, bool> = Default::default();
        for r in &runs {
            *by_design.entry(r.design_index).or_insert(true) &= r.status == "done";
        }
        by_design.values().filter(|&&done| done).count()
    });

    for db in [&killed, &clean] {
        let out = catcher().args(["study", "optimize", "--quiet"]).arg(&study).arg("--db").arg(db).arg("--out").arg(dir.path().join("o2")).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        if db == &killed {
            let text = String::from_utf8_lossy(&out.stdout);
            let expected = format!("({complete} from the store,");
            assert!(text.contains(&expected), "expected '{expected}' (designs complete at the kill) in: {text}");
        }
    }
    let (resumed, uninterrupted) = (stored(&killed, "kill"), stored(&clean, "kill"));
    assert_eq!(resumed.len(), 12);
    assert_eq!(uninterrupted.len(), 12);
    for (i, (a, b)) in resumed.iter().zip(&uninterrupted).enumerate() {
        for (x, y) in a.0.iter().zip(&b.0) {
            assert!((x - y).abs() <= 1e-9 * x.abs(), "design {i}: {:?} vs {:?}", a.0, b.0);
        }
        assert_eq!(a.2, b.2, "design {i}: same result");
    }
    // Another seed does not silently mix with the stored sequence.
    let out = catcher().args(["study", "optimize", "--quiet", "--seed", "9"]).arg(&study).arg("--db").arg(&killed).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stderr).contains("optimizer settings"));
}

#[test]
fn bad_optimiser_input_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string("studies/damper-optimize.toml").unwrap();
    let case = std::fs::canonicalize("studies/cases/ring-soft-mu035.toml").unwrap();
    let base = base.replace("base_case = \"cases/ring-soft-mu035.toml\"", &format!("base_case = \"{}\"", case.display()));
    let cases = [
        (base.replace("method = \"bo\"", "method = \"genetic\""), "unknown method 'genetic'"),
        (base.replace("budget = 16", "budget = 0"), "optimizer.budget"),
        (base.replace("min = 1e3\nmax = 1e5", "values = [1e3, 1e5]"), "give `min` and `max`"),
    ];
    for (text, needle) in cases {
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, text).unwrap();
        let out = catcher().args(["study", "optimize", "--quiet"]).arg(&path).arg("--db").arg(dir.path().join("b.db")).output().unwrap();
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "'{needle}' not in: {err}");
    }
    // An optimised study is not a grid study.
    let out = catcher().args(["study", "run", "--quiet", "studies/damper-optimize.toml", "--db"]).arg(dir.path().join("c.db")).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("catcher study optimize"));
}

/// Without an explicit batch the optimiser takes it from the cores; the batch
/// it resolved is stored, so a resume with another `--jobs` (another machine)
/// continues the same study instead of being refused. A resume that adds runs
/// clears `finished_at` until they are done.
#[test]
fn a_resume_with_other_jobs_keeps_the_stored_batch_and_reopens_the_study() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(write_study(dir.path()))
        .unwrap()
        .replace("batch = 1\n", "")
        .replace("duration_s = 0.3", "duration_s = 0.02")
        .replace("budget = 12", "budget = 4");
    let study = dir.path().join("nobatch.toml");
    std::fs::write(&study, text).unwrap();
    let db = dir.path().join("s.db");
    let optimize = |jobs: &str, budget: &str| {
        catcher().args(["study", "optimize", "--quiet", "--jobs", jobs, "--budget", budget]).arg(&study).arg("--db").arg(&db).arg("--out").arg(dir.path().join("o")).output().unwrap()
    };
    let out = optimize("1", "4");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let finished = || blocking(async { Store::open_existing(&db).await.unwrap().study("kill").await.unwrap().finished_at });
    assert!(finished().is_some());
    let out = optimize("2", "6");
    assert!(out.status.success(), "resume with --jobs 2 refused: {}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("batch 1") && text.contains("4 from the store"), "{text}");
    assert_eq!(stored(&db, "kill").len(), 6);
    // Appending designs reopens the study.
    blocking(async {
        let store = Store::open(&db).await.unwrap();
        let s = store.study("kill").await.unwrap();
        assert!(s.finished_at.is_some());
        let runs = store.runs(s.id).await.unwrap();
        store.append_designs(s.id, 6, &[runs[0].design.clone()], &[runs[0].sample.clone()]).await.unwrap();
        assert!(store.study("kill").await.unwrap().finished_at.is_none(), "finished_at kept while runs were added");
    });
}

/// A second optimiser that stores the same design index as another process
/// is refused with a message saying what happened, not a raw UNIQUE error.
#[test]
fn a_second_optimiser_on_one_study_gets_a_clear_message() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(write_study(dir.path())).unwrap().replace("duration_s = 0.3", "duration_s = 0.02").replace("budget = 12", "budget = 2");
    let study = dir.path().join("two.toml");
    std::fs::write(&study, text).unwrap();
    let db = dir.path().join("s.db");
    let out = catcher().args(["study", "optimize", "--quiet"]).arg(&study).arg("--db").arg(&db).arg("--out").arg(dir.path().join("o")).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    blocking(async {
        let store = Store::open(&db).await.unwrap();
        let s = store.study("kill").await.unwrap();
        let runs = store.runs(s.id).await.unwrap();
        let e = store.append_designs(s.id, 0, &[runs[0].design.clone()], &[runs[0].sample.clone()]).await.unwrap_err().to_string();
        assert!(e.contains("another process") && e.contains("cannot run at once") && !e.contains("UNIQUE"), "{e}");
    });
}

/// A design whose runs all finished without the objective's value is an error
/// of the study (the model does not compute it), not an infeasible design the
/// optimiser silently steps over. (Validation refuses such studies up front;
/// here the store is made to hold one.)
#[test]
fn a_missing_objective_at_run_time_is_an_error_of_the_study() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(write_study(dir.path())).unwrap().replace("duration_s = 0.3", "duration_s = 0.02").replace("budget = 12", "budget = 4");
    let study = dir.path().join("null.toml");
    std::fs::write(&study, text).unwrap();
    let db = dir.path().join("s.db");
    let optimize = |budget: &str| {
        catcher().args(["study", "optimize", "--quiet", "--budget", budget]).arg(&study).arg("--db").arg(&db).arg("--out").arg(dir.path().join("o")).output().unwrap()
    };
    assert!(optimize("4").status.success());
    blocking(async {
        let options = sqlx::sqlite::SqliteConnectOptions::new().filename(&db);
        let pool = sqlx::SqlitePool::connect_with(options).await.unwrap();
        sqlx::query("UPDATE runs SET peak_contact_force_n = NULL WHERE design_index = 1").execute(&pool).await.unwrap();
        pool.close().await;
    });
    let out = optimize("6");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{}", String::from_utf8_lossy(&out.stdout));
    assert!(err.contains("peak_contact_force_n") && err.contains("without a value"), "{err}");
}
