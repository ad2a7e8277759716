//! Helpers shared by the end-to-end tests.

use std::path::Path;
use std::process::Child;
use std::time::{Duration, Instant};

use catcher::study::store::{Store, blocking};

/// Waits until study `name` in `db` has at least `runs` runs done, asserting
/// that `child` is still running (so it can be killed mid-way).
#[allow(dead_code)]
pub fn wait_for_done_runs(child: &mut Child, db: &Path, name: &str, runs: i64) {
    let started = Instant::now();
    loop {
        std::thread::sleep(Duration::from_millis(20));
        let done = if db.exists() {
            blocking(async {
                let Ok(store) = Store::open_existing(db).await else { return 0 };
                store.study(name).await.map_or(0, |s| s.done)
            })
        } else {
            0
        };
        if done >= runs {
            return;
        }
        assert!(child.try_wait().unwrap().is_none(), "'{name}' finished before it could be killed");
        assert!(started.elapsed() < Duration::from_secs(120), "'{name}' made no progress");
    }
}

/// Runs the study `grid` (TOML text) and then `catcher study optimize` on
/// `optimize` (its `[optimizer]` twin) into one store in `dir`. Returns, for
/// the study named `names[0]` and then `names[1]`, the number of runs and
/// the best feasible design (its parameters and its first objective).
#[allow(dead_code)]
pub fn grid_then_optimizer(dir: &Path, grid: &str, optimize: &str, names: [&str; 2]) -> [(usize, Vec<f64>, f64); 2] {
    use catcher::study::aggregate::{Senses, designs};
    use catcher::study::spec::StudySpec;
    let catcher = || std::process::Command::new(env!("CARGO_BIN_EXE_catcher"));
    let db = dir.join("s.db");
    std::fs::write(dir.join("grid.toml"), grid).unwrap();
    std::fs::write(dir.join("opt.toml"), optimize).unwrap();
    let out = catcher().args(["study", "run", "--quiet"]).arg(dir.join("grid.toml")).arg("--db").arg(&db).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = catcher().args(["study", "optimize", "--quiet"]).arg(dir.join("opt.toml")).arg("--db").arg(&db).arg("--out").arg(dir.join("opt")).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    names.map(|name| {
        let (spec, runs) = blocking(async {
            let store = Store::open_existing(&db).await.unwrap();
            let s = store.study(name).await.unwrap();
            (s.spec_toml.clone(), store.runs(s.id).await.unwrap())
        });
        let spec = StudySpec::parse(&spec, name).unwrap();
        let (goals, limits) = (spec.goals().unwrap(), spec.limits().unwrap());
        let (parameters, best) = designs(&runs, spec.aggregate.robust, &Senses::new(&goals, &limits), &limits)
            .into_iter()
            .filter(|d| d.feasible)
            .map(|d| (d.parameters.0.iter().map(|p| p.1.as_number().unwrap_or(f64::NAN)).collect::<Vec<f64>>(), d.metrics.get(goals[0].metric).unwrap()))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .expect("a feasible design");
        (runs.len(), parameters, best)
    })
}

/// `studies/support-friction.toml` shortened to 2 × 2 designs × 2
/// frictions of `duration` s and named `name` (its case path unchanged).
#[allow(dead_code)]
pub fn short_support_friction(name: &str, duration: &str) -> String {
    let text = std::fs::read_to_string("studies/support-friction.toml").unwrap();
    let mut out = text.clone();
    for (from, to) in [
        ("name = \"support-friction\"", format!("name = \"{name}\"")),
        ("duration_s = 0.4", format!("duration_s = {duration}")),
        ("levels = 4", "levels = 2".to_string()),
        ("values = [2e3, 2e4, 1e5]", "values = [2e3, 1e5]".to_string()),
        ("values = [0.1, 0.2, 0.3, 0.35]", "values = [0.1, 0.35]".to_string()),
    ] {
        assert!(out.contains(from), "studies/support-friction.toml no longer has `{from}`");
        out = out.replace(from, &to);
    }
    out
}
