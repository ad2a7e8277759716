//! Studies: many drops over design variables and uncertain parameters, run
//! in parallel, stored in SQLite, queried as Pareto fronts and design maps.
//!
//! Pipeline: [`spec`] (the study file) → [`expand`] (design points × samples)
//! → [`runner`] (rayon workers, one writer) → [`store`] (sqlx/SQLite) →
//! [`aggregate`], [`pareto`], [`map`] (queries) → [`view`] (the answers the
//! CLI and the service give).

pub mod aggregate;
mod error;
pub mod expand;
pub mod jobs;
pub mod map;
pub mod merge;
pub mod metrics;
pub mod optimizer;
pub mod pareto;
pub mod runner;
mod shard;
pub mod slurm;
pub mod spec;
pub mod store;
pub mod view;

pub use error::StudyError;
