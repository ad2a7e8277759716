//! A stored study as its readers see it: the spec, the runs, the designs
//! aggregated over their uncertain samples, and the answers built from them
//! (`study show --json`, the Pareto front, the green-region map). The CLI and
//! the HTTP service both answer from here, so they give the same JSON.

use std::path::Path;

use serde_json::{Value, json};

use super::aggregate::{DesignResult, Senses, designs};
use super::error::StudyError;
use super::map::{MapGrid, build_map};
use super::metrics::Metric;
use super::pareto::{ParetoEntry, front};
use super::spec::{Sense, StudySpec};
use super::store::{RunRow, Store, StudyRow, blocking};

/// The study's stored spec, designs and runs.
pub struct StudyView {
    pub row: StudyRow,
    pub spec: StudySpec,
    pub runs: Vec<RunRow>,
    pub designs: Vec<DesignResult>,
    pub senses: Senses,
    /// The fidelity level shown (`None`: single-fidelity, or all levels).
    pub fidelity: Option<String>,
    /// Every run, whatever its fidelity.
    pub all_runs: Vec<RunRow>,
}

/// A Pareto front on two metrics.
pub struct ParetoView {
    pub x: (Metric, Sense),
    pub y: (Metric, Sense),
    pub entries: Vec<ParetoEntry>,
}

impl StudyView {
    /// Reads the study called `name` from an open store.
    pub async fn read(store: &Store, name: &str) -> Result<Self, StudyError> {
        let row = store.study(name).await?;
        let runs = store.runs(row.id).await?;
        let spec = StudySpec::parse(&row.spec_toml, name)?;
        let (goals, limits) = (spec.goals()?, spec.limits()?);
        let senses = Senses::new(&goals, &limits);
        let designs = designs(&runs, spec.aggregate.robust, &senses, &limits);
        let mut view = Self { row, spec, all_runs: runs.clone(), runs, designs, senses, fidelity: None };
        view.select_fidelity(None)?;
        Ok(view)
    }

    /// Keeps the designs and runs of one fidelity level: `None`, the truth
    /// (the default of every reader); `"all"`, every level; else the level
    /// of that name. Single-fidelity studies are unchanged.
    pub fn select_fidelity(&mut self, which: Option<&str>) -> Result<(), StudyError> {
        let levels: Vec<&str> = self.spec.fidelity.iter().map(|f| f.name.as_str()).collect();
        if levels.is_empty() {
            return match which {
                None | Some("all") => Ok(()),
                Some(w) => Err(StudyError::Query(format!("--fidelity: study '{}' has no fidelity levels (got '{w}')", self.row.name))),
            };
        }
        let keep = match which {
            Some("all") => None,
            None => Some(levels[levels.len() - 1].to_string()),
            Some(w) if levels.contains(&w) => Some(w.to_string()),
            Some(w) => {
                return Err(StudyError::Query(format!("--fidelity: '{w}' is not a level of study '{}'; its levels are {} (or all)", self.row.name, levels.join(", "))));
            }
        };
        let runs: Vec<RunRow> = self.all_runs.iter().filter(|r| keep.is_none() || r.design.fidelity() == keep.as_deref()).cloned().collect();
        self.designs = designs(&runs, self.spec.aggregate.robust, &self.senses, &self.spec.limits()?);
        self.runs = runs;
        self.fidelity = keep;
        Ok(())
    }

    /// Reads the study called `name` from the database file `db` (for callers that are not async).
    pub fn load(db: &Path, name: &str) -> Result<Self, StudyError> {
        blocking(async { Self::read(&Store::open_existing(db).await?, name).await })
    }

    /// Designs best-first: feasible first, then by the first objective.
    pub fn best_first(&self) -> Vec<&DesignResult> {
        let goal = self.spec.goals().ok().and_then(|g| g.first().copied());
        let mut d: Vec<&DesignResult> = self.designs.iter().collect();
        d.sort_by(|a, b| {
            b.feasible.cmp(&a.feasible).then_with(|| match goal {
                Some(g) => {
                    let key = |x: &DesignResult| {
                        let v = x.metrics.get(g.metric).unwrap_or(f64::NAN);
                        if g.sense == Sense::Minimize { v } else { -v }
                    };
                    key(a).total_cmp(&key(b))
                }
                None => a.design_index.cmp(&b.design_index),
            })
        });
        d
    }

    /// `catcher study show NAME --json`: run counts and the best `top` designs.
    pub fn show_json(&self, top: usize) -> Value {
        let l = &self.row;
        let mut v = json!({
            "study": l.name, "created_at": l.created_at, "finished_at": l.finished_at,
            "code_version": l.code_version,
            "runs": {"done": l.done, "failed": l.failed, "pending": l.pending, "running": l.running},
            "designs": self.best_first().into_iter().take(top).collect::<Vec<_>>(),
        });
        if let Some((path, best)) = self.best_per_choice() {
            let per: Vec<Value> = best.iter().map(|(c, d)| json!({"choice": c, "design": d})).collect();
            v["best_per_choice"] = json!({"path": path, "choices": per});
        }
        v
    }

    /// With a categorical design variable, its path and each choice's best
    /// design at the selected level (feasible first, then by the first
    /// objective, as [`Self::best_first`]); `None` for a choice never
    /// evaluated there. The designer's first question is which damper type,
    /// and the overall ranking alone hides the runner-up types.
    pub fn best_per_choice(&self) -> Option<(String, Vec<(String, Option<&DesignResult>)>)> {
        let (_, var) = self.spec.categorical()?;
        let ranked = self.best_first();
        let best = var
            .choices
            .iter()
            .flatten()
            .map(|c| (c.clone(), ranked.iter().find(|d| d.parameters.choice(&var.path) == Some(c.as_str())).copied()))
            .collect();
        Some((var.path.clone(), best))
    }

    /// The metric on one axis: `given` by name, else the study's `k`-th
    /// objective. `field` names the option in errors (`--x`, or `x` in a URL).
    pub fn axis(&self, given: Option<&str>, k: usize, field: &str) -> Result<(Metric, Sense), StudyError> {
        let goals = self.spec.goals()?;
        let metric = match given {
            Some(name) => Metric::parse(name).ok_or_else(|| {
                StudyError::Query(format!(
                    "{field}: unknown metric '{name}', expected one of {}",
                    Metric::ALL.iter().map(|m| m.column()).collect::<Vec<_>>().join(", ")
                ))
            })?,
            None => goals
                .get(k)
                .map(|g| g.metric)
                .ok_or_else(|| StudyError::Query(format!("the study has fewer than {} objectives: give {field}", k + 1)))?,
        };
        Ok((metric, self.senses.of(metric)))
    }

    /// The Pareto front on `x` and `y` (default: the first two objectives);
    /// `fields` name the two options in errors.
    pub fn pareto(&self, x: Option<&str>, y: Option<&str>, fields: [&str; 2]) -> Result<ParetoView, StudyError> {
        let x = self.axis(x, 0, fields[0])?;
        let y = self.axis(y, 1, fields[1])?;
        for (m, field) in [(x.0, fields[0]), (y.0, fields[1])] {
            if self.designs.iter().all(|d| d.metrics.get(m).is_none()) {
                return Err(StudyError::Query(format!(
                    "{field}: metric {} is not available in study '{}' (its bearing model does not compute it)",
                    m.column(),
                    self.row.name
                )));
            }
        }
        Ok(ParetoView { x, y, entries: front(&self.designs, x, y) })
    }

    /// The study's objectives' front, if it has two.
    pub fn objective_front(&self) -> Option<ParetoView> {
        let goals = self.spec.goals().ok()?;
        (goals.len() >= 2).then(|| ParetoView {
            x: (goals[0].metric, goals[0].sense),
            y: (goals[1].metric, goals[1].sense),
            entries: front(&self.designs, (goals[0].metric, goals[0].sense), (goals[1].metric, goals[1].sense)),
        })
    }

    /// `catcher pareto NAME --json`: the front's designs (all of them with `all`).
    pub fn pareto_json(&self, p: &ParetoView, all: bool) -> Value {
        let shown: Vec<&ParetoEntry> = p.entries.iter().filter(|e| all || e.on_front).collect();
        json!({"study": self.row.name, "x": p.x.0.column(), "y": p.y.0.column(), "designs": shown})
    }

    /// The green-region map over two parameters.
    pub fn map(&self, x: &str, y: &str) -> Result<MapGrid, StudyError> {
        build_map(&self.row.name, &self.runs, x, y, self.spec.aggregate.robust, &self.senses, &self.spec.limits()?)
    }

    /// The metrics a map shows: objectives, then constrained metrics, those the runs computed.
    pub fn map_fields(&self, grid: &MapGrid) -> Vec<Metric> {
        let mut fields: Vec<Metric> = self.spec.goals().unwrap_or_default().iter().map(|g| g.metric).collect();
        for c in self.spec.limits().unwrap_or_default() {
            if !fields.contains(&c.metric) {
                fields.push(c.metric);
            }
        }
        fields.retain(|&m| grid.cells.iter().flatten().any(|c| c.metrics.get(m).is_some()));
        fields
    }

    /// The runs of one design.
    pub fn design_runs(&self, design_index: i64) -> Vec<&RunRow> {
        self.runs.iter().filter(|r| r.design_index == design_index).collect()
    }
}

/// `map.csv`: one row per cell with every metric and the violations.
pub fn map_csv(grid: &MapGrid) -> String {
    let mut csv = format!("{},{},runs,failed_runs,feasible", grid.x_param, grid.y_param);
    for m in Metric::ALL {
        csv.push_str(&format!(",{}", m.column()));
    }
    csv.push_str(",violations\n");
    for c in grid.cells.iter().flatten() {
        csv.push_str(&format!("{},{},{},{},{}", c.x, c.y, c.runs, c.failed_runs, c.feasible));
        for m in Metric::ALL {
            csv.push_str(&format!(",{}", c.metrics.get(m).map_or(String::new(), |v| v.to_string())));
        }
        csv.push_str(&format!(",\"{}\"\n", c.violations.join("; ").replace('"', "'")));
    }
    csv
}
