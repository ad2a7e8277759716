//! Internally tagged tables (`type = "ball"`, `type = "sfd"`) read so that an
//! error inside the chosen variant keeps its field path. Serde's own tagged
//! enums buffer the table first and then report only "invalid type: string,
//! expected f64" at the enum, naming no field.

use serde::de::{DeserializeOwned, Error};
use serde::{Deserialize, Deserializer};

/// Splits off the tag: the variant's name (one of `variants`) and the rest of the table.
pub(crate) fn split<'de, D: Deserializer<'de>>(d: D, tag: &str, variants: &[&str]) -> Result<(String, toml::Table), D::Error> {
    let mut table = toml::Table::deserialize(d)?;
    let expected = variants.iter().map(|v| format!("`{v}`")).collect::<Vec<_>>().join(", ");
    let value = table.remove(tag).ok_or_else(|| D::Error::custom(format!("missing field `{tag}`: one of {expected}")))?;
    match value.as_str() {
        Some(name) if variants.contains(&name) => Ok((name.to_string(), table)),
        Some(name) => Err(D::Error::custom(format!("`{tag}`: unknown variant `{name}`, expected one of {expected}"))),
        None => Err(D::Error::custom(format!("`{tag}` = {value}: expected a string, one of {expected}"))),
    }
}

/// The variant's body, with the path of an error inside it.
pub(crate) fn body<T: DeserializeOwned, E: Error>(table: toml::Table) -> Result<T, E> {
    serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        if path.is_empty() || path == "." { E::custom(inner) } else { E::custom(format!("at `{path}`: {inner}")) }
    })
}
