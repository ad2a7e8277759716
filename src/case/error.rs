//! Errors of the case layer: each names the file, field or override at fault.

use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum CaseError {
    #[error("cannot read case file '{path}': {message}")]
    Io { path: String, message: String },
    #[error("case '{origin}': {message}")]
    Parse { origin: String, message: String },
    #[error("{field}: {message}")]
    Invalid { field: String, message: String },
    #[error("--set '{text}': {message}")]
    Override { text: String, message: String },
}

impl CaseError {
    pub(crate) fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        CaseError::Invalid { field: field.into(), message: message.into() }
    }
}
