//! Case files: TOML in, a validated SI model out.
//!
//! A case describes one drop: rotor geometry element by element, the
//! auxiliary bearings and their supports, the AMBs, the drop conditions and
//! the solver. Field names carry their unit (`clearance_mm`, `speed_rpm`);
//! everything is converted to SI once, in [`build`].

pub mod bearing_catalogue;
mod build;
mod damper;
mod error;
mod overrides;
mod ranges;
mod sleeve;
mod spec;
mod tagged;
mod wavy_spring;

pub use build::{BuiltCase, build, build_in};
pub use damper::FILM_TABLE_POINTS;
pub use error::CaseError;
pub use overrides::{Override, apply_overrides};
pub use spec::*;

use std::path::Path;

/// Reads, overrides, parses and validates a case file, and builds its model.
pub fn load(path: &Path, overrides: &[Override]) -> Result<BuiltCase, CaseError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CaseError::Io { path: path.display().to_string(), message: e.to_string() })?;
    let default_name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let spec = parse(&text, overrides, &path.display().to_string())?;
    build_in(&spec, &default_name, path.parent().unwrap_or(Path::new(".")))
}

/// Parses case text (with overrides applied) into a spec, with errors that
/// name the field and, where the text is parsed as written, the line.
pub fn parse(text: &str, overrides: &[Override], origin: &str) -> Result<CaseSpec, CaseError> {
    if overrides.is_empty() {
        let de = toml::Deserializer::new(text);
        return serde_path_to_error::deserialize(de).map_err(|e| parse_error(origin, e));
    }
    let mut value: toml::Value =
        toml::from_str(text).map_err(|e| CaseError::Parse { origin: origin.to_string(), message: e.to_string() })?;
    apply_overrides(&mut value, overrides)?;
    serde_path_to_error::deserialize(value).map_err(|e| parse_error(origin, e))
}

fn parse_error<E: std::fmt::Display>(origin: &str, e: serde_path_to_error::Error<E>) -> CaseError {
    let path = e.path().to_string();
    let inner = e.into_inner().to_string();
    let message = if path.is_empty() || path == "." { inner } else { format!("at `{path}`: {inner}") };
    CaseError::Parse { origin: origin.to_string(), message: message.trim_end().to_string() }
}
