//! `catcher serve`: the design-optimisation service. An HTTP API (axum on
//! tokio) and a web page over the same store, runner and optimiser as the
//! CLI: submitted studies wait in a job queue in the SQLite store and run in
//! the background; a restarted server resumes them.
//!
//! Stages of a request: [`auth`] (token) → [`api`]/[`runs`]/[`events`]
//! (handlers) → [`submit`] (checks a study as the CLI does) → the store's
//! job queue → [`worker`] (the runner) → [`summary`] (status and progress).

mod api;
mod auth;
mod error;
mod events;
mod openapi;
mod page;
mod runs;
mod state;
mod submit;
mod summary;
mod worker;

use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use axum::Router;
use axum::extract::DefaultBodyLimit;
use axum::routing::{get, post};

pub use openapi::ApiDoc;
use state::AppState;

/// How to serve.
#[derive(Debug, Clone)]
pub struct ServeOptions {
    pub db: PathBuf,
    pub bind: SocketAddr,
    /// Worker threads for the runs (0: all cores).
    pub jobs: usize,
    pub token_file: Option<PathBuf>,
    /// The studies directory: submitted studies name cases in its `cases/`.
    pub studies_dir: PathBuf,
    /// Further directories a case may read files from (O-ring data).
    pub data_dirs: Vec<PathBuf>,
    /// Largest request body, bytes (larger: 413).
    pub max_body_bytes: usize,
    /// Most jobs waiting in the queue (more: 429).
    pub max_queued: usize,
}

/// Why the server did not start: bad options (exit 2) or a failure (exit 1).
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    #[error("{0}")]
    Usage(String),
    #[error("{0}")]
    Failed(String),
}

/// The routes, without state.
fn routes() -> Router<Arc<AppState>> {
    Router::new()
        .route("/", get(page::index))
        .route("/assets/{name}", get(page::asset))
        .route("/healthz", get(api::healthz))
        .route("/openapi.json", get(openapi::openapi_json))
        .route("/studies", get(api::list_studies).post(api::submit_run))
        .route("/studies/{name}", get(api::get_study).delete(api::delete_study))
        .route("/studies/{name}/optimize", post(api::submit_optimize))
        .route("/studies/{name}/cancel", post(api::cancel_study))
        .route("/studies/{name}/designs", get(api::designs))
        .route("/studies/{name}/runs", get(api::study_runs))
        .route("/studies/{name}/pareto", get(api::pareto))
        .route("/studies/{name}/pareto.svg", get(api::pareto_svg))
        .route("/studies/{name}/pareto.png", get(api::pareto_png))
        .route("/studies/{name}/map", get(api::map))
        .route("/studies/{name}/map.csv", get(api::map_csv_file))
        .route("/studies/{name}/map.svg", get(api::map_svg))
        .route("/studies/{name}/map.png", get(api::map_png))
        .route("/studies/{name}/events", get(events::study_events))
        .route("/events", get(events::all_events))
        .route("/runs/{id}", get(runs::run_summary))
        .route("/runs/{id}/history.csv", get(runs::run_history))
}

/// Runs the server until the process is stopped (Ctrl-C or SIGTERM).
/// Prints `listening on http://ADDR` once it accepts connections.
pub fn serve(options: ServeOptions) -> Result<(), ServeError> {
    let token = options.token_file.as_deref().map(auth::read_token).transpose().map_err(ServeError::Usage)?;
    auth::check_bind(&options.bind, token.as_deref()).map_err(ServeError::Usage)?;
    let studies_dir = options.studies_dir.canonicalize().map_err(|e| ServeError::Usage(format!("--studies {}: {e}", options.studies_dir.display())))?;
    if !studies_dir.join("cases").is_dir() {
        return Err(ServeError::Usage(format!("--studies {}: has no cases/ folder (the cases studies name)", options.studies_dir.display())));
    }
    let mut data_dirs = vec![studies_dir.clone()];
    for d in &options.data_dirs {
        data_dirs.push(d.canonicalize().map_err(|e| ServeError::Usage(format!("--data-dir {}: {e}", d.display())))?);
    }
    let runtime = tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build().map_err(|e| ServeError::Failed(e.to_string()))?;
    runtime.block_on(async move {
        let failed = |e: &dyn std::fmt::Display| ServeError::Failed(e.to_string());
        let store = crate::study::store::Store::open(&options.db).await.map_err(|e| failed(&e))?;
        let requeued = store.requeue_interrupted().await.map_err(|e| failed(&e))?;
        if requeued > 0 {
            eprintln!("resuming {requeued} interrupted job(s)");
        }
        let (wake_tx, wake_rx) = std::sync::mpsc::channel();
        let (events, _) = tokio::sync::broadcast::channel(256);
        let state = Arc::new(AppState {
            store,
            db: options.db.clone(),
            studies_dir,
            data_dirs,
            jobs: options.jobs,
            max_queued: options.max_queued,
            token,
            events,
            current: Mutex::new(None),
            wake: Mutex::new(wake_tx),
            seen_running: Mutex::new(Default::default()),
        });
        let app = routes()
            .layer(axum::middleware::from_fn_with_state(state.clone(), auth::require_token))
            .layer(DefaultBodyLimit::max(options.max_body_bytes))
            .with_state(state.clone());
        let listener = tokio::net::TcpListener::bind(options.bind).await.map_err(|e| failed(&format!("cannot bind {}: {e}", options.bind)))?;
        let addr = listener.local_addr().map_err(|e| failed(&e))?;
        {
            let state = state.clone();
            std::thread::Builder::new().name("catcher-jobs".into()).spawn(move || worker::run_worker(state, wake_rx)).map_err(|e| failed(&e))?;
        }
        tokio::spawn(worker::run_monitor(state.clone()));
        println!("listening on http://{addr}");
        use std::io::Write;
        let _ = std::io::stdout().flush();
        axum::serve(listener, app).with_graceful_shutdown(shutdown()).await.map_err(|e| failed(&e))?;
        eprintln!("stopped; queued and interrupted jobs resume at the next start");
        Ok(())
    })
}

async fn shutdown() {
    let ctrl_c = tokio::signal::ctrl_c();
    #[cfg(unix)]
    {
        let mut term = match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(t) => t,
            Err(_) => return std::future::pending().await,
        };
        tokio::select! { _ = ctrl_c => {}, _ = term.recv() => {} }
    }
    #[cfg(not(unix))]
    let _ = ctrl_c.await;
}
