//! Structured mutations of a shipped input file: the shapes of mistakes a user
//! makes (a number replaced by 0, a negative, 1e308, NaN, inf, a denormal, a
//! huge count, a string; a key removed or written twice; a file cut short).

use rand::Rng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use toml::Value;

/// One step into a TOML document.
#[derive(Debug, Clone)]
enum Seg {
    Key(String),
    Index(usize),
}

/// A mutated input and what the error should name if it is refused.
#[derive(Debug, Clone)]
pub struct Mutant {
    pub text: String,
    pub description: String,
    /// Field names of which a refusal must mention at least one (empty: any message).
    pub names: Vec<String>,
}

fn all_paths(v: &Value, prefix: &mut Vec<Seg>, out: &mut Vec<Vec<Seg>>) {
    match v {
        Value::Table(t) => {
            for (k, x) in t {
                prefix.push(Seg::Key(k.clone()));
                out.push(prefix.clone());
                all_paths(x, prefix, out);
                prefix.pop();
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                prefix.push(Seg::Index(i));
                out.push(prefix.clone());
                all_paths(x, prefix, out);
                prefix.pop();
            }
        }
        _ => {}
    }
}

fn at<'a>(v: &'a mut Value, path: &[Seg]) -> Option<&'a mut Value> {
    let mut cur = v;
    for s in path {
        cur = match (s, cur) {
            (Seg::Key(k), Value::Table(t)) => t.get_mut(k)?,
            (Seg::Index(i), Value::Array(a)) => a.get_mut(*i)?,
            _ => return None,
        };
    }
    Some(cur)
}

/// The field a message about `path` should name: its last key.
fn name_of(path: &[Seg]) -> Option<String> {
    path.iter().rev().find_map(|s| if let Seg::Key(k) = s { Some(k.clone()) } else { None })
}

fn show(path: &[Seg]) -> String {
    path.iter()
        .map(|s| match s {
            Seg::Key(k) => format!(".{k}"),
            Seg::Index(i) => format!("[{i}]"),
        })
        .collect()
}

/// Values a careless or hostile edit puts in place of `current`.
fn replacement(rng: &mut ChaCha8Rng, current: &Value) -> Value {
    let mut pool = vec![
        Value::Float(0.0),
        Value::Float(1e308),
        Value::Float(-1e308),
        Value::Float(f64::NAN),
        Value::Float(f64::INFINITY),
        Value::Float(f64::NEG_INFINITY),
        Value::Float(1e-320),
        Value::Float(-1.0),
        Value::Integer(0),
        Value::Integer(-1),
        Value::Integer(1_000_000_000),
        Value::Integer(i64::MAX),
        Value::Integer(i64::MIN),
        Value::String(String::new()),
        Value::String("x".into()),
        Value::Boolean(true),
        Value::Array(vec![]),
        Value::Table(toml::map::Map::new()),
    ];
    match current {
        Value::Float(x) => pool.extend([Value::Float(-x), Value::Float(x * 1e6), Value::Float(x * 1e-6)]),
        Value::Integer(n) => pool.extend([Value::Integer(n.saturating_neg()), Value::Integer(n.saturating_mul(1000)), Value::Integer(n.saturating_add(1))]),
        Value::Array(a) if !a.is_empty() => {
            let mut doubled = a.clone();
            doubled.extend(a.iter().cloned());
            pool.push(Value::Array(doubled));
        }
        _ => {}
    }
    pool.choose(rng).unwrap().clone()
}

/// What a refusal of a mutation must name.
enum Expect {
    /// The mutated field.
    Name(String),
    /// Nothing checkable: a removed list element shifts what the rest refers
    /// to (a node index, a bearing), so the error may rightly name another field.
    Unchecked,
}

/// One value-level mutation of `doc`; returns its description and what a refusal must name.
fn mutate_value(rng: &mut ChaCha8Rng, doc: &mut Value) -> Option<(String, Expect)> {
    let mut paths = Vec::new();
    all_paths(doc, &mut Vec::new(), &mut paths);
    let path = paths.choose(rng)?.clone();
    let (last, parent) = path.split_last()?;
    if rng.gen_bool(0.2) {
        // Remove the key or the element.
        let parent = at(doc, parent)?;
        match (last, parent) {
            (Seg::Key(k), Value::Table(t)) => {
                t.remove(k);
                Some((format!("removed {}", show(&path)), Expect::Name(k.clone())))
            }
            (Seg::Index(i), Value::Array(a)) => {
                a.remove(*i);
                Some((format!("removed {}", show(&path)), Expect::Unchecked))
            }
            _ => None,
        }
    } else {
        let slot = at(doc, &path)?;
        let new = replacement(rng, slot);
        let description = format!("{} = {new} (was {})", show(&path), short(slot));
        *slot = new;
        Some((description, name_of(&path).map_or(Expect::Unchecked, Expect::Name)))
    }
}

fn short(v: &Value) -> String {
    let s = v.to_string();
    if s.len() > 40 { format!("{}…", &s[..s.char_indices().nth(40).map_or(s.len(), |(i, _)| i)]) } else { s }
}

/// A mutant of `text` (a TOML file).
pub fn toml_mutant(rng: &mut ChaCha8Rng, text: &str) -> Mutant {
    let roll: f64 = rng.r#gen();
    if roll < 0.08 {
        return truncated(rng, text);
    }
    if roll < 0.16 {
        // A `key = value` line written twice.
        let lines: Vec<&str> = text.lines().collect();
        let candidates: Vec<usize> = (0..lines.len())
            .filter(|&i| {
                let l = lines[i].trim_start();
                l.split_once('=').is_some_and(|(k, _)| !k.trim().is_empty() && k.trim().chars().all(|c| c.is_alphanumeric() || c == '_'))
            })
            .collect();
        if let Some(&i) = candidates.choose(rng) {
            let key = lines[i].split_once('=').unwrap().0.trim().to_string();
            let mut out: Vec<&str> = lines.clone();
            out.insert(i + 1, lines[i]);
            return Mutant { text: out.join("\n"), description: format!("line {} duplicated", i + 1), names: vec![key] };
        }
    }
    let mut doc: Value = toml::from_str(text).expect("the base files parse");
    let n = if rng.gen_bool(0.7) { 1 } else { rng.gen_range(2..=3) };
    let mut descriptions = Vec::new();
    let mut names = Vec::new();
    let mut checkable = true;
    for _ in 0..n {
        if let Some((d, expect)) = mutate_value(rng, &mut doc) {
            descriptions.push(d);
            match expect {
                Expect::Name(name) => names.push(name),
                Expect::Unchecked => checkable = false,
            }
        }
    }
    if !checkable {
        names.clear();
    }
    match toml::to_string(&doc) {
        Ok(text) => Mutant { text, description: descriptions.join("; "), names },
        Err(_) => truncated(rng, text),
    }
}

/// The file cut at a random character.
pub fn truncated(rng: &mut ChaCha8Rng, text: &str) -> Mutant {
    let cuts: Vec<usize> = text.char_indices().map(|(i, _)| i).collect();
    let at = cuts[rng.gen_range(0..cuts.len())];
    Mutant { text: text[..at].to_string(), description: format!("cut at byte {at}"), names: vec![] }
}

/// A mutant of a CSV-like text: a field replaced, a line removed or doubled,
/// a column added, a BOM, or the file cut short.
pub fn csv_mutant(rng: &mut ChaCha8Rng, text: &str) -> Mutant {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut descriptions = Vec::new();
    let n = if rng.gen_bool(0.7) { 1 } else { rng.gen_range(2..=4) };
    for _ in 0..n {
        if lines.is_empty() {
            break;
        }
        let i = rng.gen_range(0..lines.len());
        match rng.gen_range(0..8) {
            0 => {
                lines.remove(i);
                descriptions.push(format!("line {} removed", i + 1));
            }
            1 => {
                let l = lines[i].clone();
                lines.insert(i, l);
                descriptions.push(format!("line {} doubled", i + 1));
            }
            2 => {
                lines[i].push_str(",7");
                descriptions.push(format!("line {} got a column", i + 1));
            }
            3 => {
                lines[0].insert(0, '\u{feff}');
                descriptions.push("BOM".into());
            }
            _ => {
                let tokens = ["0", "-1", "1e308", "-1e308", "NaN", "inf", "-inf", "1e-320", "", "x", "1,2", "5e-324", "1e400"];
                let mut fields: Vec<String> = lines[i].split(',').map(str::to_string).collect();
                let k = rng.gen_range(0..fields.len());
                let t = tokens.choose(rng).unwrap();
                descriptions.push(format!("line {} field {} = '{t}'", i + 1, k + 1));
                fields[k] = t.to_string();
                lines[i] = fields.join(",");
            }
        }
    }
    let mut text = lines.join("\n");
    if rng.gen_bool(0.05) {
        let m = truncated(rng, &text);
        descriptions.push(m.description);
        text = m.text;
    }
    Mutant { text, description: descriptions.join("; "), names: vec![] }
}
