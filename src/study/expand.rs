//! Expands a study into design points and, for each, the uncertain samples:
//! the runs a study consists of.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::error::StudyError;
use super::spec::{BASELINE_KEY, Doe, MAX_POINTS, StudySpec, Variable};

/// One varied field's value: a number, or a choice of a categorical
/// variable (the damper type) or of the fidelity level.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Value {
    Number(f64),
    Choice(String),
}

impl Value {
    pub fn as_number(&self) -> Option<f64> {
        match self {
            Self::Number(v) => Some(*v),
            Self::Choice(_) => None,
        }
    }

    pub fn as_choice(&self) -> Option<&str> {
        match self {
            Self::Choice(c) => Some(c),
            Self::Number(_) => None,
        }
    }

    /// The case override's TOML value.
    pub fn to_toml(&self) -> toml::Value {
        match self {
            Self::Number(v) => toml::Value::Float(*v),
            Self::Choice(c) => toml::Value::String(c.clone()),
        }
    }
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Number(v) => write!(f, "{v}"),
            Self::Choice(c) => f.write_str(c),
        }
    }
}

impl From<f64> for Value {
    fn from(v: f64) -> Self {
        Self::Number(v)
    }
}

/// Key of a design's fidelity level in multi-fidelity studies.
pub const FIDELITY_KEY: &str = "fidelity";

/// Values of the varied case fields, by dotted path, in the study's order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Assignment(pub Vec<(String, Value)>);

impl Assignment {
    /// A numeric field's value.
    pub fn get(&self, path: &str) -> Option<f64> {
        self.value(path).and_then(Value::as_number)
    }
    /// A choice field's value.
    pub fn choice(&self, path: &str) -> Option<&str> {
        self.value(path).and_then(Value::as_choice)
    }
    pub fn value(&self, path: &str) -> Option<&Value> {
        self.0.iter().find(|(p, _)| p == path).map(|(_, v)| v)
    }
    /// The design's fidelity level (`None` in single-fidelity studies).
    pub fn fidelity(&self) -> Option<&str> {
        self.choice(FIDELITY_KEY)
    }
    pub fn to_json(&self) -> String {
        let map: serde_json::Map<String, serde_json::Value> = self
            .0
            .iter()
            .map(|(p, v)| {
                let j = match v {
                    Value::Number(x) => serde_json::json!(x),
                    Value::Choice(c) => serde_json::json!(c),
                };
                (p.clone(), j)
            })
            .collect();
        serde_json::Value::Object(map).to_string()
    }
    pub fn from_json(text: &str) -> Result<Self, String> {
        let v: serde_json::Map<String, serde_json::Value> = serde_json::from_str(text).map_err(|e| e.to_string())?;
        Ok(Self(
            v.into_iter()
                .map(|(k, x)| {
                    let value = match x {
                        serde_json::Value::String(s) => Value::Choice(s),
                        other => Value::Number(other.as_f64().unwrap_or(f64::NAN)),
                    };
                    (k, value)
                })
                .collect(),
        ))
    }
    /// Every field any of `assignments` sets, in first-seen order (designs of
    /// different choices set different fields).
    pub fn union_keys<'a>(assignments: impl IntoIterator<Item = &'a Assignment>) -> Vec<String> {
        let mut keys: Vec<String> = Vec::new();
        for a in assignments {
            for (p, _) in &a.0 {
                if !keys.contains(p) {
                    keys.push(p.clone());
                }
            }
        }
        keys
    }
}

/// The expanded study.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    pub designs: Vec<Assignment>,
    pub samples: Vec<Assignment>,
}

impl Plan {
    pub fn n_runs(&self) -> usize {
        self.designs.len() * self.samples.len()
    }
}

/// Every combination of the variables' values (the first varies slowest).
fn cartesian(vars: &[Variable], kind: &str) -> Result<Vec<Assignment>, StudyError> {
    let all_levels = vars.iter().enumerate().map(|(i, v)| v.levels_checked(&format!("{kind}[{i}]"), false)).collect::<Result<Vec<_>, _>>()?;
    let points = all_levels.iter().try_fold(1usize, |n, l| n.checked_mul(l.len()).filter(|&p| p <= MAX_POINTS));
    if points.is_none() {
        let counts: Vec<String> = all_levels.iter().map(|l| l.len().to_string()).collect();
        return Err(StudyError::invalid(kind, format!("the grid has {} points, more than the {MAX_POINTS} a study may expand to", counts.join(" × "))));
    }
    let mut out = vec![Assignment(vec![])];
    for (v, levels) in vars.iter().zip(all_levels) {
        out = out
            .into_iter()
            .flat_map(|a| {
                levels.iter().map(move |&x| {
                    let mut b = a.clone();
                    b.0.push((v.path.clone(), Value::Number(x)));
                    b
                })
            })
            .collect();
    }
    Ok(out)
}

/// Latin hypercube: each variable's range cut into `n` strata, one sample per
/// stratum, strata paired by independent random permutations.
fn latin_hypercube(vars: &[Variable], n: usize, seed: u64) -> Vec<Assignment> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    crate::optim::unit_box::latin_hypercube(n, vars.len(), &mut rng).iter().map(|u| from_unit_box(vars, u)).collect()
}

/// The design point at `u` in the unit box: each variable's `[min, max]`,
/// linear or logarithmic.
pub fn from_unit_box(vars: &[Variable], u: &[f64]) -> Assignment {
    Assignment(
        vars.iter().zip(u).map(|(v, &s)| (v.path.clone(), Value::Number(scaled(v, s)))).collect(),
    )
}

/// Unit-box coordinate `s` on a variable's `[min, max]`, linear or logarithmic.
fn scaled(v: &Variable, s: f64) -> f64 {
    let (lo, hi) = (v.min.unwrap_or(0.0), v.max.unwrap_or(1.0));
    if v.log { lo * (hi / lo).powf(s) } else { lo + s * (hi - lo) }
}

/// The design point of the optimiser's vector `x` over the study's
/// [`StudySpec::search_space`]: the choice, the continuous variables active
/// under it (in the study's order) and, with fidelity levels, the level.
pub fn from_search_point(spec: &StudySpec, x: &[f64]) -> Assignment {
    let space = spec.search_space();
    let p = space.decode(x);
    let choice_name = spec.categorical().and_then(|(_, c)| c.choices.as_ref()?.get(p.choice?).cloned());
    let mut out = Vec::new();
    let mut j = 0;
    for v in &spec.design {
        if v.choices.is_some() {
            out.push((v.path.clone(), Value::Choice(choice_name.clone().unwrap_or_default())));
            continue;
        }
        if StudySpec::active(v, choice_name.as_deref()) {
            out.push((v.path.clone(), Value::Number(scaled(v, p.u[j]))));
        }
        j += 1;
    }
    if let Some(f) = spec.fidelity.get(p.level).filter(|_| space.multi_fidelity()) {
        out.push((FIDELITY_KEY.to_string(), Value::Choice(f.name.clone())));
    }
    Assignment(out)
}

/// The grid of a study: every combination of the variables' levels or, with
/// a categorical variable, a full factorial per choice over the variables
/// active under it.
fn design_grid(spec: &StudySpec) -> Result<Vec<Assignment>, StudyError> {
    let Some((_, categorical)) = spec.categorical() else { return cartesian(&spec.design, "design") };
    let mut out = Vec::new();
    for choice in categorical.choices.iter().flatten() {
        let active: Vec<Variable> = spec.design.iter().filter(|v| v.choices.is_none() && StudySpec::active(v, Some(choice))).cloned().collect();
        for point in cartesian(&active, "design")? {
            let a = spec
                .design
                .iter()
                .filter_map(|v| {
                    if v.choices.is_some() {
                        Some((v.path.clone(), Value::Choice(choice.clone())))
                    } else {
                        point.value(&v.path).map(|x| (v.path.clone(), x.clone()))
                    }
                })
                .collect();
            out.push(Assignment(a));
        }
        if out.len() > MAX_POINTS {
            return Err(StudyError::invalid("design", format!("the grid has more than the {MAX_POINTS} points a study may expand to")));
        }
    }
    Ok(out)
}

/// Design points and uncertain samples of a study.
pub fn plan(spec: &StudySpec) -> Result<Plan, StudyError> {
    let designs = match &spec.doe {
        Doe::Grid => design_grid(spec)?,
        Doe::LatinHypercube { samples, seed } => latin_hypercube(&spec.design, *samples, *seed),
        Doe::List { points } => points
            .iter()
            .map(|p| Assignment(spec.design.iter().zip(p).map(|(v, x)| (v.path.clone(), Value::Number(*x))).collect()))
            .collect(),
    };
    // Baselines follow the DOE; every design then carries the baseline key.
    let designs = if spec.baseline.is_empty() {
        designs
    } else {
        let tag = |mut a: Assignment, k: usize| {
            a.0.push((BASELINE_KEY.to_string(), Value::Number(k as f64)));
            a
        };
        let baselines = spec.baseline.iter().enumerate().map(|(k, b)| {
            tag(Assignment(spec.design.iter().zip(&b.at).map(|(v, x)| (v.path.clone(), Value::Number(*x))).collect()), k + 1)
        });
        designs.into_iter().map(|a| tag(a, 0)).chain(baselines).collect()
    };
    let samples = cartesian(&spec.uncertain, "uncertain")?;
    if designs.len().saturating_mul(samples.len()) > MAX_POINTS {
        return Err(StudyError::invalid(
            "design/uncertain",
            format!("{} designs × {} samples is more than the {MAX_POINTS} runs a study may have", designs.len(), samples.len()),
        ));
    }
    Ok(Plan { designs, samples })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn var(path: &str, values: &[f64]) -> Variable {
        Variable { path: path.into(), values: Some(values.to_vec()), ..Default::default() }
    }

    #[test]
    fn grid_is_the_full_product() {
        let d = cartesian(&[var("a", &[1.0, 2.0]), var("b", &[10.0, 20.0, 30.0])], "design").unwrap();
        assert_eq!(d.len(), 6);
        assert_eq!(d[0].0, vec![("a".to_string(), Value::Number(1.0)), ("b".to_string(), Value::Number(10.0))]);
        assert_eq!(d[5].get("b"), Some(30.0));
        assert_eq!(cartesian(&[], "uncertain").unwrap().len(), 1, "no uncertain parameters: one sample");
    }

    #[test]
    fn latin_hypercube_fills_every_stratum_once_and_is_reproducible() {
        let v = Variable { path: "x".into(), min: Some(0.0), max: Some(1.0), ..Default::default() };
        let a = latin_hypercube(&[v.clone(), Variable { path: "y".into(), ..v.clone() }], 10, 7);
        for k in 0..2 {
            let mut strata: Vec<usize> = a.iter().map(|p| (p.0[k].1.as_number().unwrap() * 10.0) as usize).collect();
            strata.sort_unstable();
            assert_eq!(strata, (0..10).collect::<Vec<_>>());
        }
        assert_eq!(a, latin_hypercube(&[v.clone(), Variable { path: "y".into(), ..v }], 10, 7));
    }

    #[test]
    fn assignments_round_trip_through_json() {
        let a = Assignment(vec![("bearing.friction.mu_dynamic".into(), Value::Number(0.35)), ("bearing.support.type".into(), Value::Choice("sfd".into()))]);
        assert_eq!(Assignment::from_json(&a.to_json()).unwrap(), a);
    }
}
