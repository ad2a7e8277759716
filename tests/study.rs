//! Studies end to end: run, resume after SIGKILL, concurrent readers, and
//! maps that agree with the stored runs.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

use catcher::study::metrics::Metric;
use catcher::study::store::{RunRow, Store, blocking};

mod common;

fn catcher() -> Command {
    Command::new(env!("CARGO_BIN_EXE_catcher"))
}

/// A small study of the reference rotor: `n_k` stiffnesses × 2 frictions.
fn write_study(dir: &Path, name: &str, n_k: usize, duration: f64) -> PathBuf {
    let case = std::fs::canonicalize("studies/cases/ring-soft-mu035.toml").unwrap();
    let text = format!(
        r#"
[study]
name = "{name}"
base_case = "{}"
duration_s = {duration}

[[design]]
path = "bearing.support.stiffness_n_per_m"
min = 1e8
max = 1e9
levels = {n_k}

[[uncertain]]
path = "bearing.friction.mu_dynamic"
values = [0.1, 0.35]

[[objective]]
metric = "peak_contact_force_n"
sense = "minimize"

[[objective]]
metric = "max_deflection_ratio"
sense = "minimize"

[[constraint]]
metric = "deflection_ratio"
max = 0.25
"#,
        case.display()
    );
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

fn runs(db: &Path, name: &str) -> Vec<RunRow> {
    blocking(async {
        let store = Store::open_existing(db).await.unwrap();
        let s = store.study(name).await.unwrap();
        store.runs(s.id).await.unwrap()
    })
}

#[test]
fn a_study_runs_and_its_map_agrees_with_the_stored_runs() {
    let dir = tempfile::tempdir().unwrap();
    let study = write_study(dir.path(), "small", 2, 0.03);
    let db = dir.path().join("c.db");
    let out = catcher().args(["study", "run", "--quiet", "--jobs", "2"]).arg(&study).arg("--db").arg(&db).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let rows = runs(&db, "small");
    assert_eq!(rows.len(), 4);
    assert!(rows.iter().all(|r| r.status == "done"));
    assert!(rows.iter().all(|r| r.metrics.get(Metric::PeakContactForceN).unwrap() > 0.0));

    let map_dir = dir.path().join("map");
    let out = catcher()
        .args(["map", "small", "--x", "bearing.support.stiffness_n_per_m", "--y", "bearing.friction.mu_dynamic", "--out"])
        .arg(&map_dir)
        .arg("--db")
        .arg(&db)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let grid: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(map_dir.join("map.json")).unwrap()).unwrap();
    let cells = grid["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 4, "2 stiffnesses × 2 frictions, one run per cell");
    for cell in cells {
        let (x, y) = (cell["x"].as_f64().unwrap(), cell["y"].as_f64().unwrap());
        let run = rows
            .iter()
            .find(|r| r.design.get("bearing.support.stiffness_n_per_m") == Some(x) && r.sample.get("bearing.friction.mu_dynamic") == Some(y))
            .expect("every cell comes from a stored run");
        let stored_f = run.metrics.get(Metric::PeakContactForceN).unwrap();
        let stored_dr = run.metrics.get(Metric::MaxDeflectionRatio).unwrap();
        let cell_metric = |m: &str| {
            cell["metrics"].as_array().unwrap().iter().find(|p| p[0] == m).and_then(|p| p[1].as_f64())
        };
        assert_eq!(cell_metric("peak_contact_force_n"), Some(stored_f));
        assert_eq!(cell["feasible"].as_bool(), Some(stored_dr <= 0.25));
    }
    for f in ["map.svg", "map.png", "map.csv", "field_peak_contact_force_n.png", "pareto.svg", "pareto.png"] {
        assert!(map_dir.join(f).exists(), "{f}");
    }

    let out = catcher().args(["pareto", "small", "--all", "--json", "--db"]).arg(&db).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["designs"].as_array().unwrap().len(), 2);

    // Running it again is a no-op: everything is done.
    let out = catcher().args(["study", "run", "--quiet"]).arg(&study).arg("--db").arg(&db).output().unwrap();
    assert!(String::from_utf8_lossy(&out.stdout).contains("4 already done, 0 simulated now"), "{}", String::from_utf8_lossy(&out.stdout));
}

#[test]
fn a_killed_study_resumes_with_every_run_once_and_the_same_results() {
    let dir = tempfile::tempdir().unwrap();
    let study = write_study(dir.path(), "resume", 6, 0.25);
    let (killed_db, clean_db) = (dir.path().join("killed.db"), dir.path().join("clean.db"));

    let mut child = catcher()
        .args(["study", "run", "--quiet", "--jobs", "1"])
        .arg(&study)
        .arg("--db")
        .arg(&killed_db)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Kill (SIGKILL) once some, but not all, runs are committed.
    common::wait_for_done_runs(&mut child, &killed_db, "resume", 3);
    child.kill().unwrap();
    child.wait().unwrap();
    let partial = runs(&killed_db, "resume");
    let done_before = partial.iter().filter(|r| r.status == "done").count();
    assert!(done_before >= 3 && done_before < 12, "{done_before}");

    let out = catcher().args(["study", "run", "--quiet"]).arg(&study).arg("--db").arg(&killed_db).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = catcher().args(["study", "run", "--quiet"]).arg(&study).arg("--db").arg(&clean_db).output().unwrap();
    assert!(out.status.success());

    let (resumed, clean) = (runs(&killed_db, "resume"), runs(&clean_db, "resume"));
    assert_eq!(resumed.len(), 12);
    assert_eq!(clean.len(), 12);
    let mut keys: Vec<_> = resumed.iter().map(|r| (r.design_index, r.sample_index)).collect();
    keys.dedup();
    assert_eq!(keys.len(), 12, "every run exactly once");
    for (a, b) in resumed.iter().zip(&clean) {
        assert_eq!(a.status, "done");
        assert_eq!((a.design_index, a.sample_index), (b.design_index, b.sample_index));
        assert_eq!(a.metrics, b.metrics, "deterministic results for run {:?}", (a.design_index, a.sample_index));
    }
    // Results committed before the kill were kept as they were.
    for p in partial.iter().filter(|r| r.status == "done") {
        assert_eq!(resumed.iter().find(|r| r.id == p.id).unwrap().metrics, p.metrics);
    }
}

#[test]
fn a_reader_polls_the_database_while_a_study_runs() {
    let dir = tempfile::tempdir().unwrap();
    let study = write_study(dir.path(), "busy", 4, 0.2);
    let db = dir.path().join("busy.db");
    let mut child = catcher()
        .args(["study", "run", "--quiet", "--jobs", "2"])
        .arg(&study)
        .arg("--db")
        .arg(&db)
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let mut polls = 0;
    let mut seen_done = vec![];
    while child.try_wait().unwrap().is_none() {
        if db.exists() {
            let result = blocking(async {
                let store = Store::open_existing(&db).await?;
                match store.study("busy").await {
                    Ok(s) => store.runs(s.id).await.map(|r| r.iter().filter(|x| x.status == "done").count()),
                    Err(catcher::study::StudyError::UnknownStudy(_)) => Ok(0),
                    Err(e) => Err(e),
                }
            });
            let done = result.expect("a reader must never see an error");
            seen_done.push(done);
            polls += 1;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(child.wait().unwrap().success());
    assert!(polls >= 3, "the study finished before the reader could poll it: {polls}");
    assert!(seen_done.windows(2).all(|w| w[0] <= w[1]), "counts only grow: {seen_done:?}");
    assert_eq!(runs(&db, "busy").iter().filter(|r| r.status == "done").count(), 8);
}

#[test]
fn bad_study_files_and_names_give_status_2() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "[study]\nname = \"x\"\nbase_case = \"nope.toml\"\n").unwrap();
    let out = catcher().args(["study", "run"]).arg(&bad).arg("--db").arg(dir.path().join("x.db")).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("nope.toml"));

    let study = write_study(dir.path(), "typo", 2, 0.01);
    let text = std::fs::read_to_string(&study).unwrap().replace("bearing.support.stiffness_n_per_m", "bearing.support.stifness_n_per_m");
    std::fs::write(&study, text).unwrap();
    let out = catcher().args(["study", "run"]).arg(&study).arg("--db").arg(dir.path().join("x.db")).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stderr).contains("stifness_n_per_m"));

    let out = catcher().args(["study", "show", "nosuch", "--db"]).arg(dir.path().join("x.db")).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("does not exist"));
    // An existing database without that study.
    blocking(async { Store::open(&dir.path().join("y.db")).await.unwrap() });
    let out = catcher().args(["study", "show", "nosuch", "--db"]).arg(dir.path().join("y.db")).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no study named 'nosuch'"));
}

#[test]
fn a_baseline_runs_as_its_own_design_and_sits_where_at_places_it() {
    let dir = tempfile::tempdir().unwrap();
    let study = write_study(dir.path(), "base", 2, 0.05);
    let text = std::fs::read_to_string(&study).unwrap()
        + "\n[[baseline]]\nlabel = \"rigid mount\"\nset = ['bearing.support={type=\"fixed\"}']\nat = [0.0]\n";
    std::fs::write(&study, &text).unwrap();
    let db = dir.path().join("b.db");
    let out = catcher().args(["study", "run", "--quiet"]).arg(&study).arg("--db").arg(&db).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stored = runs(&db, "base");
    assert_eq!(stored.len(), 6, "2 designs + 1 baseline, × 2 frictions");
    let baseline: Vec<&RunRow> = stored.iter().filter(|r| r.design.get("baseline") == Some(1.0)).collect();
    assert_eq!(baseline.len(), 2);
    assert_eq!(baseline[0].design.get("bearing.support.stiffness_n_per_m"), Some(0.0));
    // The baseline run is the base case with its `set`, nothing else.
    let sample = baseline[1].sample.get("bearing.friction.mu_dynamic").unwrap();
    let o: Vec<catcher::case::Override> = ["bearing.support={type=\"fixed\"}".to_string(), "drop.duration_s=0.05".into(), format!("bearing.friction.mu_dynamic={sample}")]
        .iter()
        .map(|s| s.parse().unwrap())
        .collect();
    let c = catcher::case::load(Path::new("studies/cases/ring-soft-mu035.toml"), &o).unwrap();
    let direct = catcher::sim::simulate_drop(&c.name, c.model.clone(), &c.settings, &mut |_| {}).summary;
    assert_eq!(baseline[1].metrics.get(Metric::PeakContactForceN), Some(direct.peak_contact_force_n));
    // and differs from the sprung designs.
    assert!(stored.iter().filter(|r| r.design.get("baseline") == Some(0.0)).all(|r| r.metrics.get(Metric::PeakContactForceN) != Some(direct.peak_contact_force_n)));
    // Maps place it at `at`.
    let out = catcher()
        .args(["map", "base", "--x", "bearing.support.stiffness_n_per_m", "--y", "bearing.friction.mu_dynamic", "--out"])
        .arg(dir.path().join("map"))
        .arg("--db")
        .arg(&db)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let csv = std::fs::read_to_string(dir.path().join("map/map.csv")).unwrap();
    assert_eq!(csv.lines().filter(|l| l.starts_with("0,")).count(), 2, "{csv}");

    let bad = text.replace("at = [0.0]", "at = [0.0, 1.0]");
    std::fs::write(&study, bad).unwrap();
    let out = catcher().args(["study", "run", "--quiet"]).arg(&study).arg("--db").arg(dir.path().join("c.db")).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("baseline[0] 'rigid mount'.at"), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn the_database_is_a_file_path_not_a_url() {
    // `?`, `%41` and `#` are file-name characters: the study lands in exactly
    // that file, and readers find it there.
    let dir = tempfile::tempdir().unwrap();
    let study = write_study(dir.path(), "paths", 2, 0.01);
    for name in ["res?mode=memory", "x%41.db", "a#b.db"] {
        let db = dir.path().join(name);
        let out = catcher().args(["study", "run", "--quiet"]).arg(&study).arg("--db").arg(&db).output().unwrap();
        assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        assert!(db.exists(), "{name}: no file at {}", db.display());
        assert_eq!(runs(&db, "paths").len(), 4, "{name}");
        let out = catcher().args(["study", "show", "paths", "--db"]).arg(&db).output().unwrap();
        assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
    }
    assert!(!dir.path().join("xA.db").exists());
}

#[test]
fn a_metric_the_bearing_model_does_not_compute_is_refused_before_any_run() {
    // life_drops on ring ABs: every run would have no life, and the study
    // (or the optimiser) would silently judge nothing.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(write_study(dir.path(), "ringlife", 2, 0.01))
        .unwrap()
        .replace("metric = \"deflection_ratio\"\nmax = 0.25", "metric = \"life_drops\"\nmin = 10.0");
    let study = dir.path().join("ringlife.toml");
    std::fs::write(&study, text).unwrap();
    let db = dir.path().join("r.db");
    let out = catcher().args(["study", "run", "--quiet"]).arg(&study).arg("--db").arg(&db).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("constraint[0].metric") && e.contains("life_drops") && e.contains("ball"), "{e}");
    assert!(!db.exists() || runs(&db, "ringlife").is_empty());
}

#[test]
fn a_migration_error_that_cannot_succeed_fails_at_once_with_its_message() {
    // A store written by a newer catcher (a migration this one does not know):
    // retrying cannot help, so opening fails at once and says why.
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("newer.db");
    blocking(async {
        drop(Store::open(&db).await.unwrap());
        let options = sqlx::sqlite::SqliteConnectOptions::new().filename(&db);
        let pool = sqlx::SqlitePool::connect_with(options).await.unwrap();
        sqlx::query(
            "INSERT INTO _sqlx_migrations (version, description, success, checksum, execution_time) \
             VALUES (9999, 'from a newer catcher', 1, x'00', 0)",
        )
        .execute(&pool)
        .await
        .unwrap();
        pool.close().await;
    });
    let started = std::time::Instant::now();
    let err = blocking(async { Store::open(&db).await.err().expect("a newer store must be refused") });
    let waited = started.elapsed();
    let message = err.to_string();
    assert!(message.contains("migration") && message.contains("9999"), "{message}");
    // The race retries wait 10 × 100 ms; an error that cannot succeed must not.
    assert!(waited < Duration::from_millis(900), "waited {waited:?} before failing: {message}");
}

/// A study's identity includes the content of the files its case reads:
/// editing an O-ring data set under a finished study is refused like an edited
/// study, not answered "already done" with results of the old data.
#[test]
fn editing_a_data_file_the_case_reads_changes_the_study_identity() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("cases")).unwrap();
    std::fs::create_dir_all(dir.path().join("data")).unwrap();
    for s in ["05", "10", "20", "30"] {
        let name = format!("synthetic-viton70-squeeze{s}.csv");
        std::fs::copy(format!("data/oring/{name}"), dir.path().join("data").join(&name)).unwrap();
    }
    let case = std::fs::read_to_string("studies/cases/ball-oring-mu035.toml").unwrap().replace("../../data/oring/", "../data/");
    std::fs::write(dir.path().join("cases/oring.toml"), case).unwrap();
    let study = dir.path().join("study.toml");
    std::fs::write(
        &study,
        "[study]\nname = \"data\"\nbase_case = \"cases/oring.toml\"\nduration_s = 0.002\n\n[[design]]\npath = \"bearing.support.n_rings\"\nvalues = [2.0]\n\n[[objective]]\nmetric = \"peak_contact_force_n\"\nsense = \"minimize\"\n",
    )
    .unwrap();
    let db = dir.path().join("s.db");
    let run = || catcher().args(["study", "run", "--quiet"]).arg(&study).arg("--db").arg(&db).output().unwrap();
    let out = run();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = run();
    assert!(out.status.success() && String::from_utf8_lossy(&out.stdout).contains("1 already done"), "{}", String::from_utf8_lossy(&out.stdout));
    // Edit one data point of one set.
    let csv = dir.path().join("data/synthetic-viton70-squeeze20.csv");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let last = lines.len() - 1;
    let mut cells: Vec<String> = lines[last].split(',').map(String::from).collect();
    let v: f64 = cells[1].trim().parse().unwrap();
    cells[1] = format!("{}", v * 1.1);
    lines[last] = cells.join(",");
    std::fs::write(&csv, lines.join("\n") + "\n").unwrap();
    let out = run();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("input data") && err.contains("data"), "{err}");
}

/// A drop that diverges is a failed run with its reason, in the store and in
/// `study show`, with no metrics stored; the study goes on and completes.
#[test]
fn a_diverging_drop_is_a_failed_run_with_its_reason_and_the_study_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    // RK4 at a fixed step: 1 ms is far beyond its stability limit on the contact
    // (every input in range, so the case is accepted and the drop diverges).
    let case = dir.path().join("rk4.toml");
    std::fs::write(&case, std::fs::read_to_string("studies/cases/ring-soft-mu035.toml").unwrap() + "\n[solver]\nmethod = \"rk4\"\n").unwrap();
    let study = dir.path().join("div.toml");
    std::fs::write(
        &study,
        format!(
            "[study]\nname = \"div\"\nbase_case = \"{}\"\nduration_s = 0.01\n\n[[design]]\npath = \"solver.rk4_step_s\"\nvalues = [2e-6, 1e-3, 4e-6]\n\n[[objective]]\nmetric = \"peak_contact_force_n\"\nsense = \"minimize\"\n",
            case.display()
        ),
    )
    .unwrap();
    let db = dir.path().join("s.db");
    let out = catcher().args(["study", "run", "--quiet"]).arg(&study).arg("--db").arg(&db).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(text.contains("(1 failed)") && text.contains("failed run (design 1, sample 0)") && text.contains("diverged"), "{text}");
    let out = catcher().args(["study", "show", "div", "--db"]).arg(&db).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("2 done, 1 failed") && text.contains("failed run (design 1, sample 0)") && text.contains("diverged"), "{text}");
    let rows = runs(&db, "div");
    let failed: Vec<_> = rows.iter().filter(|r| r.status == "failed").collect();
    assert_eq!(failed.len(), 1);
    assert!(failed[0].error.as_deref().unwrap().contains("diverged"));
    assert!(failed[0].metrics.get(catcher::study::metrics::Metric::PeakContactForceN).is_none(), "a diverged drop stores no metrics");
    assert_eq!(rows.iter().filter(|r| r.status == "done").count(), 2);
}

fn simulated_now(stdout: &[u8]) -> usize {
    let text = String::from_utf8_lossy(stdout);
    let at = text.find(" simulated now").unwrap_or_else(|| panic!("no count in: {text}"));
    text[..at].rsplit(' ').next().unwrap().parse().unwrap()
}

/// Two processes on one study split its runs: every run is simulated once,
/// by one of them, and the study completes.
#[test]
fn two_processes_on_one_study_split_the_runs() {
    let dir = tempfile::tempdir().unwrap();
    let study = write_study(dir.path(), "pair", 8, 0.05);
    let db = dir.path().join("s.db");
    let spawn = || {
        catcher()
            .args(["study", "run", "--quiet", "--jobs", "1"])
            .arg(&study)
            .arg("--db")
            .arg(&db)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (a, b) = (spawn(), spawn());
    let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
    assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
    assert!(b.status.success(), "{}", String::from_utf8_lossy(&b.stderr));
    let (na, nb) = (simulated_now(&a.stdout), simulated_now(&b.stdout));
    eprintln!("process a simulated {na}, process b {nb}");
    assert_eq!(na + nb, 16, "each of the 16 runs once: a {na}, b {nb}");
    assert!(runs(&db, "pair").iter().all(|r| r.status == "done"));
}

/// A run claimed by a process on another host is left alone while its lease
/// lasts (and reported), and taken over once the lease ran out.
#[test]
fn a_run_held_by_another_host_is_reclaimed_after_its_lease() {
    let dir = tempfile::tempdir().unwrap();
    let study = write_study(dir.path(), "lease", 2, 0.02);
    let db = dir.path().join("s.db");
    let run = || catcher().args(["study", "run", "--quiet"]).arg(&study).arg("--db").arg(&db).output().unwrap();
    assert!(run().status.success());
    let set = |sql: &str| {
        blocking(async {
            let options = sqlx::sqlite::SqliteConnectOptions::new().filename(&db);
            let pool = sqlx::SqlitePool::connect_with(options).await.unwrap();
            sqlx::query(sql).execute(&pool).await.unwrap();
            pool.close().await;
        })
    };
    let future = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap().as_secs_f64() + 3600.0;
    set(&format!("UPDATE runs SET status = 'running', owner = 'elsewhere:12345:1', lease_until = {future} WHERE design_index = 0 AND sample_index = 0"));
    let out = run();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(text.contains("0 simulated now") && text.contains("1 runs are being simulated by another process (elsewhere:12345:1)"), "{text}");
    set("UPDATE runs SET lease_until = 0 WHERE owner = 'elsewhere:12345:1'");
    let out = run();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("1 simulated now"), "{text}");
    assert!(runs(&db, "lease").iter().all(|r| r.status == "done"));
}

/// A write that fails mid-study (here a trigger standing in for a full disk)
/// ends the study with the error, status 1 and promptly; what was committed
/// stays, and the rerun, once the disk is fixed, finishes every run once.
#[test]
fn a_write_error_stops_the_study_with_its_message_and_the_rerun_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let study = write_study(dir.path(), "wfail", 4, 0.02);
    let db = dir.path().join("s.db");
    let sql = |statement: &str| {
        blocking(async {
            drop(Store::open(&db).await.unwrap());
            let options = sqlx::sqlite::SqliteConnectOptions::new().filename(&db);
            let pool = sqlx::SqlitePool::connect_with(options).await.unwrap();
            sqlx::query(statement).execute(&pool).await.unwrap();
            pool.close().await;
        })
    };
    sql("CREATE TRIGGER disk_full BEFORE UPDATE OF status ON runs \
         WHEN NEW.status = 'done' AND (SELECT COUNT(*) FROM runs WHERE status = 'done') >= 2 \
         BEGIN SELECT RAISE(ABORT, 'test: database or disk is full'); END");
    let started = std::time::Instant::now();
    let out = catcher().args(["study", "run", "--quiet", "--jobs", "2"]).arg(&study).arg("--db").arg(&db).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "a write error is a runtime failure: {stderr}");
    assert!(stderr.contains("database or disk is full"), "{stderr}");
    assert!(started.elapsed() < Duration::from_secs(60), "the study must stop, not hang");
    let rows = runs(&db, "wfail");
    let done_before = rows.iter().filter(|r| r.status == "done").count();
    assert!(done_before <= 2, "{done_before}");
    assert!(rows.iter().filter(|r| r.status == "done").all(|r| r.metrics.get(Metric::PeakContactForceN).is_some()));

    sql("DROP TRIGGER disk_full");
    let out = catcher().args(["study", "run", "--quiet"]).arg(&study).arg("--db").arg(&db).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(simulated_now(&out.stdout), 8 - done_before, "{}", String::from_utf8_lossy(&out.stdout));
    assert!(runs(&db, "wfail").iter().all(|r| r.status == "done"));
}
