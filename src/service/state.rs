//! What every handler shares: the store, the data directory, the limits, the
//! job that is running and the channel its progress goes out on.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::Instant;

use tokio::sync::broadcast;

use super::summary::StudySummary;
use crate::study::runner::Cancel;
use crate::study::store::Store;

/// The job the worker is running.
#[derive(Debug, Clone)]
pub struct Current {
    pub job_id: i64,
    pub cancel: Cancel,
}

/// Shared server state.
pub struct AppState {
    /// The handlers' connection to the store (the worker has its own).
    pub store: Store,
    pub db: PathBuf,
    /// The server's studies directory (canonical): submitted studies name
    /// cases in its `cases/`, relative to it as a study file in it would.
    pub studies_dir: PathBuf,
    /// The directories a case may read files from (canonical): the studies
    /// directory and the `--data-dir`s.
    pub data_dirs: Vec<PathBuf>,
    pub jobs: usize,
    pub max_queued: usize,
    pub token: Option<String>,
    pub events: broadcast::Sender<StudySummary>,
    pub current: Mutex<Option<Current>>,
    /// Wakes the worker when a job is queued.
    pub wake: Mutex<std::sync::mpsc::Sender<()>>,
    /// When each running study was first seen running, with its runs done then (for the ETA).
    pub seen_running: Mutex<HashMap<String, (Instant, i64)>>,
}

impl AppState {
    pub fn wake_worker(&self) {
        if let Ok(w) = self.wake.lock() {
            let _ = w.send(());
        }
    }

    pub fn current(&self) -> Option<Current> {
        self.current.lock().ok().and_then(|c| c.clone())
    }
}
