//! Green-region design maps (Fig. 62): metric fields over two parameters
//! (design or uncertain), each cell aggregated over the runs that share its
//! two values, and marked feasible when it meets every constraint.

use serde::Serialize;

use super::aggregate::{Senses, aggregate, violations};
use super::error::StudyError;
use super::metrics::MetricValues;
use super::spec::{Limit, Robust};
use super::store::RunRow;

/// One cell of the map.
#[derive(Debug, Clone, Serialize)]
pub struct MapCell {
    pub x: f64,
    pub y: f64,
    pub metrics: MetricValues,
    pub runs: usize,
    pub failed_runs: usize,
    pub feasible: bool,
    pub violations: Vec<String>,
}

/// The map grid.
#[derive(Debug, Clone, Serialize)]
pub struct MapGrid {
    pub study: String,
    pub x_param: String,
    pub y_param: String,
    pub x_values: Vec<f64>,
    pub y_values: Vec<f64>,
    /// For a categorical axis (the damper type), the choice at each value 0, 1, …; empty otherwise.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub x_labels: Vec<String>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub y_labels: Vec<String>,
    /// Row-major: `cells[iy * x_values.len() + ix]`; `None` where no run has both values.
    pub cells: Vec<Option<MapCell>>,
}

/// A run's value of `path`; a choice (the damper type) is its index in `labels`.
fn value(run: &RunRow, path: &str, labels: &[String]) -> Option<f64> {
    if let Some(c) = run.design.choice(path) {
        return labels.iter().position(|l| l == c).map(|i| i as f64);
    }
    run.design.get(path).or_else(|| run.sample.get(path))
}

/// The sorted choices of `path` among the runs (empty for a numeric parameter).
fn choice_labels(runs: &[RunRow], path: &str) -> Vec<String> {
    let mut v: Vec<String> = runs.iter().filter_map(|r| r.design.choice(path).map(str::to_string)).collect();
    v.sort();
    v.dedup();
    v
}

fn sorted_unique(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * a.abs().max(b.abs()));
    v
}

/// Builds the map of `runs` over parameters `x` and `y`.
pub fn build_map(
    study: &str,
    runs: &[RunRow],
    x: &str,
    y: &str,
    robust: Robust,
    senses: &Senses,
    limits: &[Limit],
) -> Result<MapGrid, StudyError> {
    let params = crate::study::expand::Assignment::union_keys(runs.iter().flat_map(|r| [&r.design, &r.sample]));
    for p in [x, y] {
        if !params.iter().any(|q| q == p) {
            return Err(StudyError::Query(format!(
                "'{p}' is not a parameter of study '{study}'; its parameters are: {}",
                params.join(", ")
            )));
        }
    }
    if x == y {
        return Err(StudyError::Query("--x and --y must be different parameters".into()));
    }
    let (x_labels, y_labels) = (choice_labels(runs, x), choice_labels(runs, y));
    let xs = sorted_unique(runs.iter().filter_map(|r| value(r, x, &x_labels)).collect());
    let ys = sorted_unique(runs.iter().filter_map(|r| value(r, y, &y_labels)).collect());
    let index = |vals: &[f64], v: f64| vals.iter().position(|&u| (u - v).abs() <= 1e-12 * u.abs().max(v.abs()));
    let mut groups: Vec<Vec<&RunRow>> = vec![Vec::new(); xs.len() * ys.len()];
    for r in runs {
        if let (Some(ix), Some(iy)) = (value(r, x, &x_labels).and_then(|v| index(&xs, v)), value(r, y, &y_labels).and_then(|v| index(&ys, v))) {
            groups[iy * xs.len() + ix].push(r);
        }
    }
    let cells = groups
        .iter()
        .enumerate()
        .map(|(k, g)| {
            if g.is_empty() {
                return None;
            }
            let done: Vec<&MetricValues> = g.iter().filter(|r| r.status == "done").map(|r| &r.metrics).collect();
            let failed_runs = g.iter().filter(|r| r.status == "failed").count();
            let complete = done.len() == g.len();
            let metrics = if done.is_empty() { MetricValues::default() } else { aggregate(&done, robust, senses) };
            let mut v = violations(&metrics, limits);
            if !complete {
                v.insert(0, format!("{} of {} runs not done", g.len() - done.len(), g.len()));
            }
            Some(MapCell {
                x: xs[k % xs.len()],
                y: ys[k / xs.len()],
                metrics,
                runs: g.len(),
                failed_runs,
                feasible: complete && v.is_empty(),
                violations: v,
            })
        })
        .collect();
    Ok(MapGrid { study: study.to_string(), x_param: x.into(), y_param: y.into(), x_values: xs, y_values: ys, x_labels, y_labels, cells })
}
