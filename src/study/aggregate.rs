//! Robust aggregation of a design's runs over the uncertain samples, and the
//! constraint check on the aggregate.

use serde::Serialize;

use super::expand::Assignment;
use super::metrics::{Metric, MetricValues};
use super::spec::{Goal, Limit, Robust, Sense};
use super::store::RunRow;

/// Which way is worse for each metric, from the study's objectives and
/// constraints (a `max` limit makes larger worse), else the metric's default.
#[derive(Debug, Clone)]
pub struct Senses(Vec<(Metric, Sense)>);

impl Senses {
    pub fn new(goals: &[Goal], limits: &[Limit]) -> Self {
        let sense = |m: Metric| {
            if let Some(g) = goals.iter().find(|g| g.metric == m) {
                return g.sense;
            }
            if let Some(l) = limits.iter().find(|l| l.metric == m) {
                return if l.max.is_some() { Sense::Minimize } else { Sense::Maximize };
            }
            if m.larger_is_better() { Sense::Maximize } else { Sense::Minimize }
        };
        Self(Metric::ALL.iter().map(|&m| (m, sense(m))).collect())
    }
    pub fn of(&self, m: Metric) -> Sense {
        self.0.iter().find(|(k, _)| *k == m).map_or(Sense::Minimize, |(_, s)| *s)
    }
}

/// Aggregates metric values of several runs (all must be done).
pub fn aggregate(runs: &[&MetricValues], robust: Robust, senses: &Senses) -> MetricValues {
    MetricValues(
        Metric::ALL
            .iter()
            .map(|&m| {
                let vals: Option<Vec<f64>> = runs.iter().map(|r| r.get(m)).collect();
                let v = vals.filter(|v| !v.is_empty()).map(|v| match robust {
                    Robust::Mean => v.iter().sum::<f64>() / v.len() as f64,
                    Robust::Worst => match senses.of(m) {
                        Sense::Minimize => v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                        Sense::Maximize => v.iter().copied().fold(f64::INFINITY, f64::min),
                    },
                });
                (m, v)
            })
            .collect(),
    )
}

/// The constraints a set of metrics violates, as readable text.
pub fn violations(metrics: &MetricValues, limits: &[Limit]) -> Vec<String> {
    limits
        .iter()
        .filter(|l| !l.holds(metrics.get(l.metric)))
        .map(|l| {
            let v = metrics.get(l.metric).map_or("not available".to_string(), |v| format!("{v:.4}"));
            let bound = match (l.min, l.max) {
                (Some(lo), Some(hi)) => format!("in [{lo}, {hi}]"),
                (Some(lo), None) => format!("≥ {lo}"),
                (None, Some(hi)) => format!("≤ {hi}"),
                (None, None) => String::new(),
            };
            format!("{} = {v}, required {bound}", l.metric.column())
        })
        .collect()
}

/// A design with its aggregated result.
#[derive(Debug, Clone, Serialize)]
pub struct DesignResult {
    pub design_index: i64,
    pub parameters: Assignment,
    pub metrics: MetricValues,
    /// Every run of the design is done.
    pub complete: bool,
    pub failed_runs: usize,
    pub violations: Vec<String>,
    pub feasible: bool,
}

/// Groups runs by design and aggregates them.
pub fn designs(runs: &[RunRow], robust: Robust, senses: &Senses, limits: &[Limit]) -> Vec<DesignResult> {
    let mut out: Vec<DesignResult> = Vec::new();
    let mut i = 0;
    while i < runs.len() {
        let d = runs[i].design_index;
        let group: Vec<&RunRow> = runs[i..].iter().take_while(|r| r.design_index == d).collect();
        i += group.len();
        let complete = group.iter().all(|r| r.status == "done");
        let failed_runs = group.iter().filter(|r| r.status == "failed").count();
        let metrics = if complete {
            aggregate(&group.iter().map(|r| &r.metrics).collect::<Vec<_>>(), robust, senses)
        } else {
            MetricValues::default()
        };
        let mut v = violations(&metrics, limits);
        if !complete {
            v.insert(0, format!("{failed_runs} failed, {} not done", group.iter().filter(|r| r.status != "done" && r.status != "failed").count()));
        }
        out.push(DesignResult {
            design_index: d,
            parameters: group[0].design.clone(),
            metrics,
            complete,
            failed_runs,
            feasible: complete && v.is_empty(),
            violations: v,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn worst_case_follows_the_sense() {
        let a = MetricValues(vec![(Metric::LifeDrops, Some(10.0)), (Metric::MaxDeflectionRatio, Some(0.5))]);
        let b = MetricValues(vec![(Metric::LifeDrops, Some(3.0)), (Metric::MaxDeflectionRatio, Some(0.9))]);
        let senses = Senses::new(&[], &[]);
        let w = aggregate(&[&a, &b], Robust::Worst, &senses);
        assert_eq!(w.get(Metric::LifeDrops), Some(3.0));
        assert_eq!(w.get(Metric::MaxDeflectionRatio), Some(0.9));
        let m = aggregate(&[&a, &b], Robust::Mean, &senses);
        assert_eq!(m.get(Metric::LifeDrops), Some(6.5));
        assert_eq!(w.get(Metric::PeakContactForceN), None);
        let lim = [Limit { metric: Metric::MaxDeflectionRatio, max: Some(0.8), min: None }];
        assert_eq!(violations(&w, &lim).len(), 1);
        assert!(violations(&a, &lim).is_empty());
    }
}
