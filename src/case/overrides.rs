//! `--set PATH=VALUE` overrides of case fields by dotted path — the same paths
//! a study varies. A path segment that meets an array of tables applies to
//! every element unless the next segment is an index (`bearing.0.clearance_mm`).

use std::str::FromStr;

use super::error::CaseError;

/// One override: dotted path and TOML value.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    pub path: Vec<String>,
    pub value: toml::Value,
    text: String,
}

impl Override {
    /// Builds an override from a path and a value.
    pub fn new(path: &str, value: toml::Value) -> Self {
        Self { path: path.split('.').map(str::to_string).collect(), text: format!("{path}={value}"), value }
    }
}

impl FromStr for Override {
    type Err = CaseError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let err = |m: &str| CaseError::Override { text: s.to_string(), message: m.to_string() };
        let (path, raw) = s.split_once('=').ok_or_else(|| err("expected PATH=VALUE"))?;
        let path = path.trim();
        if path.is_empty() || path.split('.').any(str::is_empty) {
            return Err(err("the path is empty or has an empty segment"));
        }
        let raw = raw.trim();
        // A TOML literal (number, bool, array, quoted string), else a bare string.
        let value = toml::from_str::<toml::Table>(&format!("v = {raw}"))
            .ok()
            .and_then(|mut t| t.remove("v"))
            .unwrap_or_else(|| toml::Value::String(raw.to_string()));
        Ok(Self { path: path.split('.').map(str::to_string).collect(), value, text: s.to_string() })
    }
}

/// Applies overrides in order.
pub fn apply_overrides(root: &mut toml::Value, overrides: &[Override]) -> Result<(), CaseError> {
    for o in overrides {
        let hits = set(root, &o.path, &o.value)
            .map_err(|m| CaseError::Override { text: o.text.clone(), message: m })?;
        if hits == 0 {
            return Err(CaseError::Override { text: o.text.clone(), message: "matched nothing".into() });
        }
    }
    Ok(())
}

fn set(node: &mut toml::Value, path: &[String], value: &toml::Value) -> Result<usize, String> {
    let (head, rest) = path.split_first().expect("paths are non-empty");
    match node {
        toml::Value::Table(t) => {
            if rest.is_empty() {
                t.insert(head.clone(), value.clone());
                return Ok(1);
            }
            let child = t.entry(head.clone()).or_insert_with(|| toml::Value::Table(Default::default()));
            set(child, rest, value)
        }
        toml::Value::Array(items) => {
            if let Ok(i) = head.parse::<usize>() {
                let n = items.len();
                let item = items.get_mut(i).ok_or_else(|| format!("index {i} is out of range (0..{n})"))?;
                if rest.is_empty() {
                    *item = value.clone();
                    return Ok(1);
                }
                set(item, rest, value)
            } else {
                let mut hits = 0;
                for item in items.iter_mut() {
                    hits += set(item, path, value)?;
                }
                Ok(hits)
            }
        }
        _ => Err(format!("'{head}' is inside a value that is not a table")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_scalars_in_tables_and_every_array_element() {
        let mut v: toml::Value = toml::from_str(
            "[drop]\nspeed_rpm = 1\n[[bearing]]\nname='a'\n[bearing.support]\nk = 1\n[[bearing]]\nname='b'\n[bearing.support]\nk = 1\n",
        )
        .unwrap();
        let o: Vec<Override> = ["drop.speed_rpm=2e4", "bearing.support.k=5e8", "bearing.1.name=right"]
            .iter()
            .map(|s| s.parse().unwrap())
            .collect();
        apply_overrides(&mut v, &o).unwrap();
        assert_eq!(v["drop"]["speed_rpm"].as_float(), Some(2e4));
        assert_eq!(v["bearing"][0]["support"]["k"].as_float(), Some(5e8));
        assert_eq!(v["bearing"][1]["support"]["k"].as_float(), Some(5e8));
        assert_eq!(v["bearing"][1]["name"].as_str(), Some("right"));
    }

    #[test]
    fn bad_overrides_are_named() {
        assert!("drop.speed_rpm".parse::<Override>().is_err());
        let mut v: toml::Value = toml::from_str("[[bearing]]\nname='a'\n").unwrap();
        let e = apply_overrides(&mut v, &["bearing.3.name=x".parse().unwrap()]).unwrap_err();
        assert!(e.to_string().contains("out of range"), "{e}");
    }
}
