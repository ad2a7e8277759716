//! Beyond one machine, tested without a cluster: shard stores run by
//! separate processes and merged equal one `study run`; a killed shard is
//! rerun alone; the Slurm scripts are valid bash with the array and the
//! dependency; a sharded optimisation (propose, shard, merge, propose) makes
//! the same designs as `study optimize` in one process; and the Optuna export.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn catcher(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_catcher")).args(args).output().unwrap()
}

fn ok(args: &[&str]) -> String {
    let out = catcher(args);
    assert!(out.status.success(), "catcher {args:?}: {}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

fn p(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// `studies/support-friction.toml` shortened to 2 × 2 designs × 2 frictions of `duration` s,
/// written into `dir` beside a copy of its case.
fn short_study(dir: &Path, name: &str, duration: &str) -> PathBuf {
    let out = common::short_support_friction(name, duration);
    std::fs::create_dir_all(dir.join("cases")).unwrap();
    std::fs::copy("studies/cases/ring-soft-mu035.toml", dir.join("cases/ring-soft-mu035.toml")).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, out).unwrap();
    path
}

/// Every run of study `name` in `db`: (design, sample, status, metrics).
fn runs(db: &Path, name: &str) -> Vec<(i64, i64, String, String)> {
    catcher::study::store::blocking(async {
        let store = catcher::study::store::Store::open_existing(db).await.unwrap();
        let id = store.study(name).await.unwrap().id;
        store.runs(id).await.unwrap().into_iter().map(|r| (r.design_index, r.sample_index, r.status, serde_json::to_string(&r.metrics).unwrap())).collect()
    })
}

fn pareto(db: &Path, name: &str) -> Value {
    serde_json::from_str(&ok(&["pareto", name, "--db", p(db), "--json", "--all"])).unwrap()
}

#[test]
fn two_shard_processes_and_a_merge_equal_one_study_run() {
    let dir = tempfile::tempdir().unwrap();
    let study = short_study(dir.path(), "sf-shard", "0.05");
    let single = dir.path().join("single.db");
    ok(&["study", "run", p(&study), "--db", p(&single), "--quiet", "--jobs", "1"]);

    let shards: Vec<PathBuf> = (0..2).map(|i| dir.path().join(format!("shard-{i}.db"))).collect();
    let children: Vec<_> = (0..2)
        .map(|i| {
            Command::new(env!("CARGO_BIN_EXE_catcher"))
                .args(["study", "shard", p(&study), "--index", &i.to_string(), "--of", "2", "--db", p(&shards[i]), "--jobs", "1", "--quiet"])
                .output()
        })
        .collect();
    for c in children {
        let c = c.unwrap();
        assert!(c.status.success(), "{}", String::from_utf8_lossy(&c.stderr));
        assert!(String::from_utf8_lossy(&c.stdout).contains("4 runs in this slice"), "{}", String::from_utf8_lossy(&c.stdout));
    }
    // Each shard simulated only its own slice.
    for (i, s) in shards.iter().enumerate() {
        let done: Vec<_> = runs(s, "sf-shard").into_iter().filter(|r| r.2 == "done").collect();
        assert_eq!(done.len(), 4);
        assert!(done.iter().all(|r| ((r.0 * 2 + r.1) % 2) as usize == i), "shard {i}: {done:?}");
    }
    let merged = dir.path().join("merged.db");
    let out = ok(&["study", "merge", "--into", p(&merged), p(&shards[0]), p(&shards[1])]);
    assert!(out.contains("8 runs added, 0 already there, complete"), "{out}");
    assert_eq!(runs(&merged, "sf-shard"), runs(&single, "sf-shard"));
    assert_eq!(pareto(&merged, "sf-shard"), pareto(&single, "sf-shard"));
    // Idempotent: merging again adds nothing.
    let out = ok(&["study", "merge", "--into", p(&merged), p(&shards[0]), p(&shards[1])]);
    assert!(out.contains("0 runs added, 8 already there, complete"), "{out}");
    assert_eq!(runs(&merged, "sf-shard"), runs(&single, "sf-shard"));

    // A shard whose result differs from the target's is refused.
    let tampered = dir.path().join("tampered.db");
    std::fs::copy(&shards[0], &tampered).unwrap();
    catcher::study::store::blocking(async {
        let pool = sqlx::SqlitePool::connect(&format!("sqlite://{}", tampered.display())).await.unwrap();
        sqlx::query("UPDATE runs SET peak_contact_force_n = peak_contact_force_n * 2 WHERE status = 'done'").execute(&pool).await.unwrap();
    });
    let out = catcher(&["study", "merge", "--into", p(&merged), p(&tampered)]);
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stdout));
    assert!(String::from_utf8_lossy(&out.stderr).contains("with different results"), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(runs(&merged, "sf-shard"), runs(&single, "sf-shard"), "a refused merge changes nothing");

    // A shard of another spec (other duration) is refused.
    let other_dir = dir.path().join("other");
    let other = short_study(&other_dir, "sf-shard", "0.06");
    let other_db = dir.path().join("other.db");
    ok(&["study", "shard", p(&other), "--index", "0", "--of", "4", "--db", p(&other_db), "--quiet"]);
    let out = catcher(&["study", "merge", "--into", p(&merged), p(&other_db)]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("another identity"), "{}", String::from_utf8_lossy(&out.stderr));

    // Bad slices.
    for (i, n) in [("2", "2"), ("0", "0")] {
        let out = catcher(&["study", "shard", p(&study), "--index", i, "--of", n, "--db", p(&dir.path().join("x.db"))]);
        assert_eq!(out.status.code(), Some(2), "--index {i} --of {n}");
    }
}

#[test]
fn a_killed_shard_is_rerun_alone_and_the_merge_then_completes() {
    let dir = tempfile::tempdir().unwrap();
    let study = short_study(dir.path(), "sf-kill", "0.2");
    let (s0, s1) = (dir.path().join("shard-0.db"), dir.path().join("shard-1.db"));
    ok(&["study", "shard", p(&study), "--index", "1", "--of", "2", "--db", p(&s1), "--quiet", "--jobs", "1"]);
    let mut child = Command::new(env!("CARGO_BIN_EXE_catcher"))
        .args(["study", "shard", p(&study), "--index", "0", "--of", "2", "--db", p(&s0), "--quiet", "--jobs", "1"])
        .spawn()
        .unwrap();
    common::wait_for_done_runs(&mut child, &s0, "sf-kill", 1);
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();

    let merged = dir.path().join("merged.db");
    let out = catcher(&["study", "merge", "--into", p(&merged), p(&s0), p(&s1)]);
    assert_eq!(out.status.code(), Some(3), "missing runs: exit 3");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("shard(s) 0 of 2"), "names the shard to rerun: {stderr}");
    let missing = 8 - runs(&merged, "sf-kill").iter().filter(|r| r.2 == "done").count();
    assert!((1..4).contains(&missing), "{missing} runs missing");

    let out = ok(&["study", "shard", p(&study), "--index", "0", "--of", "2", "--db", p(&s0), "--quiet", "--jobs", "2"]);
    assert!(out.contains(&format!("{} simulated now", missing)), "the rerun simulates only what the kill lost: {out}");
    let out = ok(&["study", "merge", "--into", p(&merged), p(&s0), p(&s1)]);
    assert!(out.contains("complete"), "{out}");
    assert!(runs(&merged, "sf-kill").iter().all(|r| r.2 == "done"));
}

#[test]
fn the_slurm_scripts_are_valid_bash_with_the_array_and_the_dependency() {
    let dir = tempfile::tempdir().unwrap();
    let study = short_study(dir.path(), "sf-slurm", "0.05");
    let out_dir = dir.path().join("slurm");
    ok(&["study", "slurm", p(&study), "--array", "3", "--partition", "compute", "--time", "01:30:00", "--cpus-per-task", "8", "--out", p(&out_dir), "--db", p(&dir.path().join("all.db"))]);
    let read = |f: &str| std::fs::read_to_string(out_dir.join(f)).unwrap();
    for f in ["array.sbatch", "merge.sbatch", "submit.sh"] {
        let check = Command::new("bash").args(["-n", p(&out_dir.join(f))]).output().unwrap();
        assert!(check.status.success(), "{f}: {}", String::from_utf8_lossy(&check.stderr));
    }
    let array = read("array.sbatch");
    for line in ["#SBATCH --array=0-2", "#SBATCH --partition=compute", "#SBATCH --time=01:30:00", "#SBATCH --cpus-per-task=8", "--index \"$SLURM_ARRAY_TASK_ID\" --of 3", "study shard"] {
        assert!(array.contains(line), "array.sbatch lacks `{line}`:\n{array}");
    }
    assert!(read("merge.sbatch").contains("study merge --into"), "{}", read("merge.sbatch"));
    let submit = read("submit.sh");
    assert!(submit.contains("sbatch --parsable") && submit.contains("--dependency=afterok:\"$array_job\""), "{submit}");

    // The array task's command, run by hand as Slurm would for task 1 of 3.
    let task = array.lines().skip_while(|l| !l.starts_with("set -euo")).collect::<Vec<_>>().join("\n");
    let run = Command::new("bash").arg("-c").arg(&task).env("SLURM_ARRAY_TASK_ID", "1").env("SLURM_CPUS_PER_TASK", "1").env("CATCHER", env!("CARGO_BIN_EXE_catcher")).output().unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    assert!(out_dir.join("shard-1.db").exists());

    for (flag, value) in [("--time", "90 minutes"), ("--array", "0"), ("--partition", "a b"), ("--cpus-per-task", "0")] {
        let mut args = vec!["study", "slurm", p(&study), "--array", "2", "--out", p(&out_dir)];
        args.retain(|a| *a != flag || flag != "--array");
        if flag == "--array" {
            args.truncate(3);
            args.extend(["--out", p(&out_dir)]);
        }
        args.extend([flag, value]);
        let out = catcher(&args);
        assert_eq!(out.status.code(), Some(2), "{flag} {value}: {}", String::from_utf8_lossy(&out.stderr));
        assert!(String::from_utf8_lossy(&out.stderr).contains(flag), "{flag}: {}", String::from_utf8_lossy(&out.stderr));
    }
}

/// The optimiser's designs (parameters) and best value in `db`.
fn designs(db: &Path, name: &str) -> Vec<String> {
    catcher::study::store::blocking(async {
        let store = catcher::study::store::Store::open_existing(db).await.unwrap();
        let id = store.study(name).await.unwrap().id;
        let mut d: Vec<String> = store.runs(id).await.unwrap().into_iter().map(|r| format!("{} {} {}", r.design_index, r.design.to_json(), r.status)).collect();
        d.dedup();
        d
    })
}

#[test]
fn a_sharded_optimisation_makes_the_designs_of_one_process() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("cases")).unwrap();
    std::fs::copy("studies/cases/ring-soft-mu035.toml", dir.path().join("cases/ring-soft-mu035.toml")).unwrap();
    let text = std::fs::read_to_string("studies/damper-optimize.toml").unwrap();
    let short = text.replace("duration_s = 0.15", "duration_s = 0.05").replace("budget = 16", "budget = 8").replace("initial = 6", "initial = 4");
    assert_ne!(short, text);
    let study = dir.path().join("opt.toml");
    std::fs::write(&study, short).unwrap();
    let one = dir.path().join("one.db");
    ok(&["study", "optimize", p(&study), "--db", p(&one), "--quiet", "--out", p(&dir.path().join("o1"))]);

    let main = dir.path().join("main.db");
    let mut generations = 0;
    loop {
        let out = ok(&["study", "optimize", p(&study), "--db", p(&main), "--quiet", "--propose-only", "--out", p(&dir.path().join("o2"))]);
        if !out.contains("proposed") {
            break;
        }
        generations += 1;
        assert!(generations <= 8, "the loop does not end:\n{out}");
        let shards: Vec<PathBuf> = (0..2).map(|i| dir.path().join(format!("shard-{i}.db"))).collect();
        for (i, s) in shards.iter().enumerate() {
            ok(&["study", "shard", p(&study), "--index", &i.to_string(), "--of", "2", "--db", p(s), "--from", p(&main), "--quiet", "--jobs", "1"]);
        }
        ok(&["study", "merge", "--into", p(&main), p(&shards[0]), p(&shards[1])]);
    }
    // Initial design (4), then batches of 2 up to the budget of 8: 3 generations.
    assert_eq!(generations, 3);
    assert_eq!(designs(&main, "damper-optimize"), designs(&one, "damper-optimize"));
    assert_eq!(designs(&main, "damper-optimize").len(), 8);
}

/// Optuna's own reading of an export, where Python has optuna
/// (`target/optuna-venv`, which `.ci/run` makes, or `CATCHER_OPTUNA_PYTHON`).
fn optuna_python() -> Result<PathBuf, String> {
    let candidates: Vec<PathBuf> = std::env::var("CATCHER_OPTUNA_PYTHON")
        .ok()
        .map(PathBuf::from)
        .into_iter()
        .chain([PathBuf::from("target/optuna-venv/bin/python"), PathBuf::from("python3")])
        .collect();
    for c in &candidates {
        if Command::new(c).args(["-c", "import optuna"]).output().is_ok_and(|o| o.status.success()) {
            return Ok(c.clone());
        }
    }
    Err(format!("no Python with optuna among {candidates:?} (.ci/run installs it with pip into target/optuna-venv)"))
}

/// Runs `tests/optuna/check_export.py` on an export: Optuna must see
/// `trials` trials with catcher's parameters and best trials. Returns false
/// (printing why) where no Python has optuna.
fn optuna_agrees(out_db: &Path, study: &str, expected: &Value, trials: usize, test: &str) -> bool {
    let python = match optuna_python() {
        Ok(p) => p,
        Err(why) => {
            eprintln!("SKIPPED the Optuna half of {test}: {why}");
            return false;
        }
    };
    let check = Command::new(&python).args(["tests/optuna/check_export.py", p(out_db), study, &expected.to_string()]).output().unwrap();
    let log = format!("{}{}", String::from_utf8_lossy(&check.stdout), String::from_utf8_lossy(&check.stderr));
    eprintln!("{log}");
    assert!(check.status.success(), "optuna disagrees with catcher:\n{log}");
    assert!(log.contains(&format!("optuna sees {trials} trials")), "{log}");
    true
}

#[test]
fn the_optuna_export_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    let study = short_study(dir.path(), "sf-optuna", "0.05");
    // A deflection-ratio limit that one design on the unconstrained front
    // violates: Optuna must read the constraints to agree with catcher.
    let text = std::fs::read_to_string(&study).unwrap();
    assert!(text.contains("max = 1.0"));
    std::fs::write(&study, text.replace("max = 1.0", "max = 0.2")).unwrap();
    let db = dir.path().join("c.db");
    ok(&["study", "run", p(&study), "--db", p(&db), "--quiet"]);
    let out_db = dir.path().join("optuna.db");
    let out = ok(&["study", "export-optuna", "sf-optuna", "--db", p(&db), "--out", p(&out_db)]);
    assert!(out.contains("4 trials (4 complete, 0 failed, 0 waiting)"), "{out}");
    let again = catcher(&["study", "export-optuna", "sf-optuna", "--db", p(&db), "--out", p(&out_db)]);
    assert_eq!(again.status.code(), Some(2), "an existing study is not overwritten silently");
    ok(&["study", "export-optuna", "sf-optuna", "--db", p(&db), "--out", p(&out_db), "--replace"]);

    // What catcher says: the designs and the feasible front.
    let front: Value = serde_json::from_str(&ok(&["pareto", "sf-optuna", "--db", p(&db), "--json"])).unwrap();
    let front_designs: Vec<i64> = front["designs"].as_array().unwrap().iter().map(|e| e["design"]["design_index"].as_i64().unwrap()).collect();
    let all: Value = serde_json::from_str(&ok(&["study", "show", "sf-optuna", "--db", p(&db), "--json", "--top", "100"])).unwrap();
    let params: Vec<(i64, Value)> = all["designs"].as_array().unwrap().iter().map(|d| (d["design_index"].as_i64().unwrap(), d["parameters"].clone())).collect();
    let expected = serde_json::json!({"front": front_designs, "params": params});

    if !optuna_agrees(&out_db, "sf-optuna", &expected, 4, "the_optuna_export_round_trips") {
        return;
    }
    assert_eq!(front_designs.len(), 1, "the limit leaves one design on the feasible front: {front_designs:?}");
}

/// A categorical design variable (the support type) reaches Optuna as a
/// `CategoricalDistribution`, and a variable inactive under a trial's choice
/// is absent from that trial, as in Optuna's conditional spaces.
#[test]
fn the_optuna_export_carries_a_categorical_choice() {
    let dir = tempfile::tempdir().unwrap();
    let text = common::short_support_friction("choice-optuna", "0.02");
    let start = text.find("[[design]]").unwrap();
    let end = text.find("[doe]").unwrap();
    let design = r#"[[design]]
path = "bearing.support.type"
choices = ["fixed", "spring"]

[design.set]
spring = ["bearing.support={ type = 'spring', stiffness_n_per_m = 1e8, damping_ns_per_m = 1e4 }"]

[[design]]
path = "bearing.support.stiffness_n_per_m"
values = [5e7, 2e8]
when = "spring"

"#;
    let study_text = format!("{}{design}{}", &text[..start], &text[end..]);
    std::fs::create_dir_all(dir.path().join("cases")).unwrap();
    std::fs::copy("studies/cases/ring-soft-mu035.toml", dir.path().join("cases/ring-soft-mu035.toml")).unwrap();
    let study = dir.path().join("choice.toml");
    std::fs::write(&study, study_text).unwrap();
    let db = dir.path().join("c.db");
    ok(&["study", "run", p(&study), "--db", p(&db), "--quiet"]);
    let out_db = dir.path().join("optuna.db");
    let out = ok(&["study", "export-optuna", "choice-optuna", "--db", p(&db), "--out", p(&out_db)]);
    assert!(out.contains("3 trials (3 complete"), "{out}");
    let front: Value = serde_json::from_str(&ok(&["pareto", "choice-optuna", "--db", p(&db), "--json"])).unwrap();
    let front_designs: Vec<i64> = front["designs"].as_array().unwrap().iter().map(|e| e["design"]["design_index"].as_i64().unwrap()).collect();
    let all: Value = serde_json::from_str(&ok(&["study", "show", "choice-optuna", "--db", p(&db), "--json", "--top", "100"])).unwrap();
    let params: Vec<(i64, Value)> = all["designs"].as_array().unwrap().iter().map(|d| (d["design_index"].as_i64().unwrap(), d["parameters"].clone())).collect();
    assert!(params.iter().any(|(_, ps)| ps.to_string().contains("\"fixed\"")), "{params:?}");
    let expected = serde_json::json!({"front": front_designs, "params": params});
    optuna_agrees(&out_db, "choice-optuna", &expected, 3, "the_optuna_export_carries_a_categorical_choice");
}

/// The generated scripts submitted for real to a one-node Slurm cluster
/// (Debian's slurmctld/slurmd/munge, started by tests/slurm/single-node.sh;
/// `.ci/run` installs them). Skipped, with the reason printed, where they are
/// not installed or the test is not root (the daemons run as root here).
#[test]
fn the_slurm_scripts_run_on_a_one_node_cluster() {
    let root = Command::new("id").arg("-u").output().is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0");
    let installed = ["/usr/sbin/slurmctld", "/usr/sbin/slurmd", "/usr/sbin/munged", "/usr/bin/sbatch"].iter().all(|p| Path::new(p).exists());
    if !root || !installed {
        eprintln!("SKIPPED the_slurm_scripts_run_on_a_one_node_cluster: {}", if root { "slurmctld, slurmd, munge or sbatch not installed (apt-get install slurmctld slurmd slurm-client munge)" } else { "not root" });
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let cluster = dir.path().join("cluster");
    let up = Command::new("bash").args(["tests/slurm/single-node.sh", "start", p(&cluster)]).output().unwrap();
    assert!(up.status.success(), "the one-node cluster did not start: {}", String::from_utf8_lossy(&up.stderr));
    struct Stop(PathBuf);
    impl Drop for Stop {
        fn drop(&mut self) {
            let _ = Command::new("bash").args(["tests/slurm/single-node.sh", "stop", self.0.to_str().unwrap()]).output();
        }
    }
    let _stop = Stop(cluster.clone());
    let conf = cluster.join("slurm.conf");

    let study = short_study(dir.path(), "sf-sbatch", "0.05");
    let out_dir = dir.path().join("slurm");
    let db = dir.path().join("merged.db");
    ok(&["study", "slurm", p(&study), "--array", "2", "--partition", "debug", "--time", "00:10:00", "--cpus-per-task", "1", "--out", p(&out_dir), "--db", p(&db)]);
    let submit = Command::new("bash").arg(out_dir.join("submit.sh")).env("SLURM_CONF", &conf).output().unwrap();
    assert!(submit.status.success(), "submit.sh: {}", String::from_utf8_lossy(&submit.stderr));
    let started = std::time::Instant::now();
    loop {
        let q = Command::new("squeue").args(["-h", "-o", "%i %T"]).env("SLURM_CONF", &conf).output().unwrap();
        if String::from_utf8_lossy(&q.stdout).trim().is_empty() {
            break;
        }
        assert!(started.elapsed().as_secs() < 180, "the jobs did not finish: {}", String::from_utf8_lossy(&q.stdout));
        std::thread::sleep(std::time::Duration::from_millis(500));
    }
    let merge_log = std::fs::read_to_string(out_dir.join("logs/merge.out")).unwrap_or_default();
    assert!(merge_log.contains("8 runs added") && merge_log.contains("complete"), "the merge job ran after the array: {merge_log}");
    let single = dir.path().join("single.db");
    ok(&["study", "run", p(&study), "--db", p(&single), "--quiet"]);
    assert_eq!(runs(&db, "sf-sbatch"), runs(&single, "sf-sbatch"));
}
