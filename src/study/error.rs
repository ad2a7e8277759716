//! Errors of the study layer.

use thiserror::Error;

use crate::case::CaseError;

#[derive(Debug, Error)]
pub enum StudyError {
    #[error("cannot read study file '{path}': {message}")]
    Io { path: String, message: String },
    #[error("study '{origin}': {message}")]
    Parse { origin: String, message: String },
    #[error("study: {field}: {message}")]
    Invalid { field: String, message: String },
    #[error("study base case: {0}")]
    Case(#[from] CaseError),
    #[error("database '{path}': {message}")]
    Database { path: String, message: String },
    #[error("no study named '{0}' in the database (see `catcher study list`)")]
    UnknownStudy(String),
    #[error("{0}")]
    Query(String),
    #[error("study '{0}' was cancelled; its finished runs are kept, and running it again resumes")]
    Cancelled(String),
    /// `study optimize --propose-only` stored the next batch and stopped.
    #[error("study '{study}': the optimiser proposed {designs} design(s) with {runs} run(s) to simulate; run them (e.g. in shards), merge, and propose again")]
    Proposed { study: String, designs: usize, runs: usize },
}

impl StudyError {
    pub(crate) fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        StudyError::Invalid { field: field.into(), message: message.into() }
    }
    /// Whether the error is the user's input (exit status 2) rather than a failure.
    pub fn is_bad_input(&self) -> bool {
        matches!(
            self,
            StudyError::Io { .. }
                | StudyError::Parse { .. }
                | StudyError::Invalid { .. }
                | StudyError::Case(_)
                | StudyError::UnknownStudy(_)
                | StudyError::Query(_)
        )
    }
}
