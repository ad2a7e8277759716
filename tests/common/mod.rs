//! Helpers shared by the end-to-end tests.

use std::path::Path;
use std::process::Child;
use std::time::{Duration, Instant};

use catcher::study::store::{Store, blocking};

/// Waits until study `name` in `db` has at least `runs` runs done, asserting
/// that `child` is still running (so it can be killed mid-way).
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
