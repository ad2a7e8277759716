//! `catcher serve [--db catcher.db] [--bind 127.0.0.1:8080] [--jobs N] [--token-file F]`.

use std::net::SocketAddr;
use std::path::PathBuf;

use catcher::service::{ServeError, ServeOptions, serve};

use super::UsageError;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Study database (SQLite file; created if missing), shared with the CLI.
    #[arg(long, default_value = "catcher.db")]
    pub db: PathBuf,
    /// Address to listen on. Anything but loopback needs --token-file. Port 0 picks a free port.
    #[arg(long, default_value = "127.0.0.1:8080")]
    pub bind: SocketAddr,
    /// Worker threads for the drops (default: all cores).
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// File whose first line is the bearer token every API request must carry.
    #[arg(long)]
    pub token_file: Option<PathBuf>,
    /// Studies directory: submitted studies name cases in its cases/ (as a study file in it would).
    #[arg(long, default_value = "studies")]
    pub studies: PathBuf,
    /// A further directory cases may read files from (repeatable; default: ./data if it exists).
    /// A case may read files only under these and the studies directory.
    #[arg(long = "data-dir")]
    pub data_dirs: Vec<PathBuf>,
    /// Largest request body, bytes (larger bodies get 413).
    #[arg(long, default_value_t = 1 << 20)]
    pub max_body_bytes: usize,
    /// Most jobs waiting in the queue (more submissions get 429).
    #[arg(long, default_value_t = 16)]
    pub max_queued: usize,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let options = ServeOptions {
        db: a.db,
        bind: a.bind,
        jobs: a.jobs,
        token_file: a.token_file,
        studies_dir: a.studies,
        data_dirs: if a.data_dirs.is_empty() { [PathBuf::from("data")].into_iter().filter(|d| d.is_dir()).collect() } else { a.data_dirs },
        max_body_bytes: a.max_body_bytes,
        max_queued: a.max_queued,
    };
    serve(options).map_err(|e| match e {
        ServeError::Usage(m) => UsageError(m).into(),
        ServeError::Failed(m) => anyhow::anyhow!(m),
    })
}
