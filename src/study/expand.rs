//! Expands a study into design points and, for each, the uncertain samples:
//! the runs a study consists of.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::error::StudyError;
use super::spec::{BASELINE_KEY, Doe, MAX_POINTS, StudySpec, Variable};

/// Values of the varied case fields, by dotted path, in the study's order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Assignment(pub Vec<(String, f64)>);

impl Assignment {
    pub fn get(&self, path: &str) -> Option<f64> {
        self.0.iter().find(|(p, _)| p == path).map(|(_, v)| *v)
    }
    pub fn to_json(&self) -> String {
        let map: serde_json::Map<String, serde_json::Value> =
            self.0.iter().map(|(p, v)| (p.clone(), serde_json::json!(v))).collect();
        serde_json::Value::Object(map).to_string()
    }
    pub fn from_json(text: &str) -> Result<Self, String> {
        let v: serde_json::Map<String, serde_json::Value> = serde_json::from_str(text).map_err(|e| e.to_string())?;
        Ok(Self(v.into_iter().map(|(k, x)| (k, x.as_f64().unwrap_or(f64::NAN))).collect()))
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
                    b.0.push((v.path.clone(), x));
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
        vars.iter()
            .zip(u)
            .map(|(v, &s)| {
                let (lo, hi) = (v.min.unwrap_or(0.0), v.max.unwrap_or(1.0));
                (v.path.clone(), if v.log { lo * (hi / lo).powf(s) } else { lo + s * (hi - lo) })
            })
            .collect(),
    )
}

/// Design points and uncertain samples of a study.
pub fn plan(spec: &StudySpec) -> Result<Plan, StudyError> {
    let designs = match &spec.doe {
        Doe::Grid => cartesian(&spec.design, "design")?,
        Doe::LatinHypercube { samples, seed } => latin_hypercube(&spec.design, *samples, *seed),
        Doe::List { points } => points
            .iter()
            .map(|p| Assignment(spec.design.iter().zip(p).map(|(v, x)| (v.path.clone(), *x)).collect()))
            .collect(),
    };
    // Baselines follow the DOE; every design then carries the baseline key.
    let designs = if spec.baseline.is_empty() {
        designs
    } else {
        let tag = |mut a: Assignment, k: usize| {
            a.0.push((BASELINE_KEY.to_string(), k as f64));
            a
        };
        let baselines = spec.baseline.iter().enumerate().map(|(k, b)| {
            tag(Assignment(spec.design.iter().zip(&b.at).map(|(v, x)| (v.path.clone(), *x)).collect()), k + 1)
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
        Variable { path: path.into(), values: Some(values.to_vec()), min: None, max: None, levels: None, log: false }
    }

    #[test]
    fn grid_is_the_full_product() {
        let d = cartesian(&[var("a", &[1.0, 2.0]), var("b", &[10.0, 20.0, 30.0])], "design").unwrap();
        assert_eq!(d.len(), 6);
        assert_eq!(d[0].0, vec![("a".to_string(), 1.0), ("b".to_string(), 10.0)]);
        assert_eq!(d[5].get("b"), Some(30.0));
        assert_eq!(cartesian(&[], "uncertain").unwrap().len(), 1, "no uncertain parameters: one sample");
    }

    #[test]
    fn latin_hypercube_fills_every_stratum_once_and_is_reproducible() {
        let v = Variable { path: "x".into(), values: None, min: Some(0.0), max: Some(1.0), levels: None, log: false };
        let a = latin_hypercube(&[v.clone(), Variable { path: "y".into(), ..v.clone() }], 10, 7);
        for k in 0..2 {
            let mut strata: Vec<usize> = a.iter().map(|p| (p.0[k].1 * 10.0) as usize).collect();
            strata.sort_unstable();
            assert_eq!(strata, (0..10).collect::<Vec<_>>());
        }
        assert_eq!(a, latin_hypercube(&[v.clone(), Variable { path: "y".into(), ..v }], 10, 7));
    }

    #[test]
    fn assignments_round_trip_through_json() {
        let a = Assignment(vec![("bearing.friction.mu_dynamic".into(), 0.35)]);
        assert_eq!(Assignment::from_json(&a.to_json()).unwrap(), a);
    }
}
