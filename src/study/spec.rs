//! The study file (`studies/*.toml`): a base case, design variables with
//! their ranges, a design of experiments, uncertain parameters evaluated for
//! every design, a robust aggregate, objectives and constraints.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::error::StudyError;
use super::metrics::Metric;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySpec {
    pub study: StudyInfo,
    /// Design variables (`[[design]]`): case fields by dotted path.
    #[serde(default)]
    pub design: Vec<Variable>,
    #[serde(default)]
    pub doe: Doe,
    /// Uncertain parameters (`[[uncertain]]`), every combination evaluated for each design.
    #[serde(default)]
    pub uncertain: Vec<Variable>,
    #[serde(default)]
    pub aggregate: Aggregate,
    #[serde(default)]
    pub objective: Vec<Objective>,
    #[serde(default)]
    pub constraint: Vec<Constraint>,
    /// Present for studies run by `catcher study optimize` instead of a DOE.
    pub optimizer: Option<OptimizerSpec>,
    /// Reference designs outside the design variables' space (e.g. "no
    /// O-ring"), run with every uncertain sample after the DOE's designs.
    #[serde(default)]
    pub baseline: Vec<Baseline>,
    /// Fidelity levels (`[[fidelity]]`) of a multi-fidelity optimisation,
    /// cheapest first; the last is the truth.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fidelity: Vec<Fidelity>,
}

/// `[[fidelity]]`: one way of simulating a design, with its relative cost,
/// e.g. `name = "ring-0.1s", set = ["bearing.type=ring", "drop.duration_s=0.1"], cost = 1`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fidelity {
    pub name: String,
    /// A base case of this level's own (e.g. ring ABs for a cheap level under
    /// a ball-by-ball truth), relative to the study file; default: the study's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_case: Option<PathBuf>,
    /// Overrides of the base case at this level, applied before the design's values.
    #[serde(default)]
    pub set: Vec<String>,
    /// Cost of one design evaluation at this level, in any unit (only ratios matter).
    pub cost: f64,
}

/// One choice name or several.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum OneOrMany {
    One(String),
    Many(Vec<String>),
}

impl OneOrMany {
    pub fn names(&self) -> Vec<&str> {
        match self {
            Self::One(s) => vec![s.as_str()],
            Self::Many(v) => v.iter().map(String::as_str).collect(),
        }
    }
}

/// `[[baseline]]`: a design made by overriding the base case (`set`), not by
/// the design variables, such as the bearing without its damper. `at` places
/// it among the design points in tables and maps (one value per design
/// variable, e.g. squeeze ratio 0 for "no O-ring"); those values are labels,
/// not applied to the case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Baseline {
    pub label: String,
    pub set: Vec<String>,
    pub at: Vec<f64>,
}

/// Design-point key of a baseline: 0 for the DOE's designs, k for the k-th baseline.
pub const BASELINE_KEY: &str = "baseline";

/// `[optimizer]`: how `catcher study optimize` searches the design variables'
/// `[min, max]` boxes. Objectives, constraints, uncertain parameters and the
/// robust aggregate are the study's own sections, so `pareto` and `map`
/// judge optimised designs exactly as the optimiser did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptimizerSpec {
    /// `bo` (default), `nelder-mead`, `pso` or `random`.
    #[serde(default = "default_method")]
    pub method: String,
    /// Design evaluations (each one design point with all its uncertain runs); `--budget` overrides.
    pub budget: Option<usize>,
    /// Designs proposed per iteration; `--batch` overrides. Default: enough to keep every core busy.
    pub batch: Option<usize>,
    /// Random seed; `--seed` overrides.
    #[serde(default)]
    pub seed: u64,
    /// Initial space-filling designs (Bayesian optimisation); default 2d + 2.
    pub initial: Option<usize>,
    /// Hypervolume reference point, one value per objective in the metric's
    /// units; default: the bound of the constraint on that metric.
    pub reference: Option<Vec<f64>>,
}

fn default_method() -> String {
    "bo".into()
}

impl Default for OptimizerSpec {
    fn default() -> Self {
        Self { method: default_method(), budget: None, batch: None, seed: 0, initial: None, reference: None }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyInfo {
    /// Names the study in every command.
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Base case file, relative to the study file.
    pub base_case: PathBuf,
    /// Overrides `drop.duration_s` of the base case, s.
    pub duration_s: Option<f64>,
    /// Further fixed overrides of the base case, `"path=value"`.
    #[serde(default)]
    pub set: Vec<String>,
}

/// A varied case field: explicit `values`, or `min`/`max` with `levels`
/// (grid), or — categorical — `choices`, e.g. the damper type
/// `path = "bearing.support.type", choices = ["fixed", "oring", "sfd"]`.
/// A variable with `when` is active only under those choices of the
/// categorical variable (a film clearance only for `sfd`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Variable {
    /// Dotted case path, e.g. `bearing.support.stiffness_n_per_m`.
    pub path: String,
    /// The choices of a categorical variable (text values of `path`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub choices: Option<Vec<String>>,
    /// Per choice, overrides applied before `path = choice` (e.g. a whole
    /// support table: `sfd = ["bearing.support={ type = 'sfd', ... }"]`).
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub set: std::collections::BTreeMap<String, Vec<String>>,
    /// Active only under these choices of the categorical variable.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub when: Option<OneOrMany>,
    pub values: Option<Vec<f64>>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// Grid levels between min and max (inclusive), default 5.
    pub levels: Option<usize>,
    /// Space levels logarithmically (positive ranges only).
    #[serde(default)]
    pub log: bool,
}

/// How design points are drawn from the design variables.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Doe {
    /// Every combination of the variables' values or levels.
    #[default]
    Grid,
    /// Latin hypercube over `[min, max]` of each variable.
    LatinHypercube {
        samples: usize,
        #[serde(default)]
        seed: u64,
    },
    /// Explicit design points, one value per design variable, in order.
    List { points: Vec<Vec<f64>> },
}

/// Robust aggregate of a design's runs over the uncertain samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Robust {
    /// The worst value in the objective's sense (default).
    #[default]
    Worst,
    Mean,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Aggregate {
    #[serde(default)]
    pub robust: Robust,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Sense {
    Minimize,
    Maximize,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Objective {
    pub metric: String,
    pub sense: Sense,
    /// How the optimiser's surrogate sees the metric (default: `log` for
    /// fatigue life, `linear` otherwise). `log` suits a positive metric that
    /// spans decades over the search space, such as the peak contact force
    /// across damper types (2 kN on a soft cage, 50 kN on a stiff film).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<Scale>,
}

/// The scale of an objective in the optimiser's surrogate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Scale {
    Linear,
    /// log10 of the value: relative differences weigh alike at every level.
    Log,
}

/// `metric ≤ max` and/or `metric ≥ min`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Constraint {
    pub metric: String,
    pub max: Option<f64>,
    pub min: Option<f64>,
}

/// A validated objective.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Goal {
    pub metric: Metric,
    pub sense: Sense,
    pub scale: Scale,
}

/// A validated constraint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limit {
    pub metric: Metric,
    pub max: Option<f64>,
    pub min: Option<f64>,
}

impl Limit {
    /// Whether `value` satisfies the limit; a missing value does not.
    pub fn holds(&self, value: Option<f64>) -> bool {
        let Some(v) = value else { return false };
        self.max.is_none_or(|m| v <= m) && self.min.is_none_or(|m| v >= m)
    }
}

fn metric(field: &str, name: &str) -> Result<Metric, StudyError> {
    Metric::parse(name).ok_or_else(|| {
        let names: Vec<&str> = Metric::ALL.iter().map(|m| m.column()).collect();
        StudyError::invalid(field, format!("unknown metric '{name}', expected one of {}", names.join(", ")))
    })
}

impl StudySpec {
    /// Reads and parses a study file.
    pub fn read(path: &Path) -> Result<(Self, String), StudyError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| StudyError::Io { path: path.display().to_string(), message: e.to_string() })?;
        let spec = Self::parse(&text, &path.display().to_string())?;
        Ok((spec, text))
    }

    /// Parses study text; errors name the field and line.
    pub fn parse(text: &str, origin: &str) -> Result<Self, StudyError> {
        let de = toml::Deserializer::new(text);
        let spec: Self = serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner().to_string();
            let message = if path.is_empty() || path == "." { inner } else { format!("at `{path}`: {inner}") };
            StudyError::Parse { origin: origin.to_string(), message: message.trim_end().to_string() }
        })?;
        spec.validate()?;
        Ok(spec)
    }

    pub fn goals(&self) -> Result<Vec<Goal>, StudyError> {
        self.objective
            .iter()
            .enumerate()
            .map(|(i, o)| {
                let metric = metric(&format!("objective[{i}].metric"), &o.metric)?;
                let scale = match o.scale {
                    None if metric.is_life() => Scale::Log,
                    None => Scale::Linear,
                    Some(Scale::Linear) if metric.is_life() => {
                        return Err(StudyError::invalid(
                            format!("objective[{i}].scale"),
                            format!("'{}' is searched on the log scale only (lives span decades and may be unbounded): remove `scale` or give \"log\"", o.metric),
                        ));
                    }
                    Some(Scale::Log) if !metric.is_positive() => {
                        let positive: Vec<&str> = Metric::ALL.iter().filter(|m| m.is_positive()).map(|m| m.column()).collect();
                        return Err(StudyError::invalid(
                            format!("objective[{i}].scale"),
                            format!("\"log\" needs a metric that is always positive, and '{}' can be zero or negative; log is allowed for {}", o.metric, positive.join(", ")),
                        ));
                    }
                    Some(s) => s,
                };
                Ok(Goal { metric, sense: o.sense, scale })
            })
            .collect()
    }

    pub fn limits(&self) -> Result<Vec<Limit>, StudyError> {
        self.constraint
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let f = format!("constraint[{i}]");
                if c.max.is_none() && c.min.is_none() {
                    return Err(StudyError::invalid(f, "give `max`, `min` or both"));
                }
                Ok(Limit { metric: metric(&format!("{f}.metric"), &c.metric)?, max: c.max, min: c.min })
            })
            .collect()
    }

    /// Checks what serde cannot: names, ranges, the DOE against the variables.
    pub fn validate(&self) -> Result<(), StudyError> {
        let name = &self.study.name;
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c)) {
            return Err(StudyError::invalid(
                "study.name",
                format!("'{name}' must be non-empty and use only letters, digits, '-', '_' and '.'"),
            ));
        }
        if let Some(d) = self.study.duration_s {
            if !(d.is_finite() && d > 0.0) {
                return Err(StudyError::invalid("study.duration_s", format!("must be > 0, got {d}")));
            }
        }
        self.validate_choices()?;
        for (kind, vars) in [("design", &self.design), ("uncertain", &self.uncertain)] {
            for (i, v) in vars.iter().enumerate() {
                if v.choices.is_some() {
                    continue;
                }
                v.levels_checked(&format!("{kind}[{i}]"), matches!(self.doe, Doe::LatinHypercube { .. }) && kind == "design")?;
            }
        }
        let mut paths: Vec<&str> = self.design.iter().chain(&self.uncertain).map(|v| v.path.as_str()).collect();
        paths.sort_unstable();
        if let Some(w) = paths.windows(2).find(|w| w[0] == w[1]) {
            return Err(StudyError::invalid("design/uncertain", format!("path '{}' is varied twice", w[0])));
        }
        match &self.doe {
            Doe::Grid => {}
            Doe::LatinHypercube { samples, .. } => {
                if *samples == 0 || *samples > MAX_POINTS {
                    return Err(StudyError::invalid("doe.samples", format!("must be in [1, {MAX_POINTS}], got {samples}")));
                }
            }
            Doe::List { points } => {
                for (i, p) in points.iter().enumerate() {
                    if p.len() != self.design.len() {
                        return Err(StudyError::invalid(
                            format!("doe.points[{i}]"),
                            format!("has {} values for {} design variables", p.len(), self.design.len()),
                        ));
                    }
                }
            }
        }
        self.goals()?;
        self.limits()?;
        for (i, b) in self.baseline.iter().enumerate() {
            let f = format!("baseline[{i}] '{}'", b.label);
            if b.at.len() != self.design.len() || b.at.iter().any(|v| !v.is_finite()) {
                return Err(StudyError::invalid(
                    format!("{f}.at"),
                    format!("needs one finite value per design variable ({}), got {:?}", self.design.len(), b.at),
                ));
            }
            if b.set.is_empty() {
                return Err(StudyError::invalid(format!("{f}.set"), "a baseline overrides the base case: give at least one \"path=value\""));
            }
            if self.optimizer.is_some() {
                return Err(StudyError::invalid(f, "baselines belong to grid studies, not to optimised ones"));
            }
        }
        self.validate_fidelities()?;
        if let Some(o) = &self.optimizer {
            self.validate_optimizer(o)?;
        }
        Ok(())
    }

    /// The categorical design variable, if any, with its index.
    pub fn categorical(&self) -> Option<(usize, &Variable)> {
        self.design.iter().enumerate().find(|(_, v)| v.choices.is_some())
    }

    /// The continuous design variables, in order.
    pub fn continuous(&self) -> Vec<&Variable> {
        self.design.iter().filter(|v| v.choices.is_none()).collect()
    }

    /// Whether `v` is active under `choice` (always, without a categorical variable or `when`).
    pub fn active(v: &Variable, choice: Option<&str>) -> bool {
        match (&v.when, choice) {
            (Some(w), Some(c)) => w.names().contains(&c),
            _ => true,
        }
    }

    fn validate_choices(&self) -> Result<(), StudyError> {
        let categorical: Vec<(usize, &Variable)> = self.design.iter().enumerate().filter(|(_, v)| v.choices.is_some()).collect();
        if let Some((i, v)) = self.uncertain.iter().enumerate().find(|(_, v)| v.choices.is_some() || v.when.is_some()) {
            return Err(StudyError::invalid(format!("uncertain[{i}] '{}'", v.path), "uncertain parameters are numbers: `choices` and `when` belong to [[design]]"));
        }
        if categorical.len() > 1 {
            return Err(StudyError::invalid(format!("design[{}] '{}'.choices", categorical[1].0, categorical[1].1.path), "a study takes one categorical design variable"));
        }
        let names: Vec<&str> = categorical.first().map_or(vec![], |(_, v)| v.choices.iter().flatten().map(String::as_str).collect());
        if let Some((i, v)) = categorical.first() {
            let f = format!("design[{i}] '{}'", v.path);
            if v.values.is_some() || v.min.is_some() || v.max.is_some() || v.levels.is_some() || v.log || v.when.is_some() {
                return Err(StudyError::invalid(f, "a categorical variable takes `choices` (and `set`), not values, min, max, levels, log or when"));
            }
            if names.is_empty() || names.iter().any(|c| c.is_empty()) {
                return Err(StudyError::invalid(format!("{f}.choices"), "give at least one non-empty choice"));
            }
            let mut sorted = names.clone();
            sorted.sort_unstable();
            if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
                return Err(StudyError::invalid(format!("{f}.choices"), format!("choice '{}' is listed twice", w[0])));
            }
            if let Some(k) = v.set.keys().find(|k| !names.contains(&k.as_str())) {
                return Err(StudyError::invalid(format!("{f}.set.{k}"), format!("'{k}' is not one of the choices {names:?}")));
            }
            if !matches!(self.doe, Doe::Grid) {
                return Err(StudyError::invalid("doe", "a categorical design variable needs the grid DOE (a full factorial per choice) or the optimiser"));
            }
            if !self.baseline.is_empty() {
                return Err(StudyError::invalid("baseline", "with a categorical design variable, make the reference design one of its choices"));
            }
        }
        for (i, v) in self.design.iter().enumerate() {
            if v.choices.is_none() && !v.set.is_empty() {
                return Err(StudyError::invalid(format!("design[{i}] '{}'.set", v.path), "`set` belongs to a categorical variable (with `choices`)"));
            }
            let Some(w) = &v.when else { continue };
            let f = format!("design[{i}] '{}'.when", v.path);
            if names.is_empty() {
                return Err(StudyError::invalid(f, "`when` needs a categorical design variable (one with `choices`)"));
            }
            let given = w.names();
            if given.is_empty() {
                return Err(StudyError::invalid(f, "the variable would be active under no choice: name at least one"));
            }
            if let Some(bad) = given.iter().find(|g| !names.contains(g)) {
                return Err(StudyError::invalid(f, format!("'{bad}' is not a choice, so the variable is active under no choice it names; the choices are {names:?}")));
            }
        }
        Ok(())
    }

    fn validate_fidelities(&self) -> Result<(), StudyError> {
        if self.fidelity.is_empty() {
            return Ok(());
        }
        if self.optimizer.is_none() {
            return Err(StudyError::invalid("fidelity", "fidelity levels belong to optimised studies (with [optimizer]); a grid runs at one fidelity"));
        }
        if self.fidelity.len() < 2 {
            return Err(StudyError::invalid("fidelity", "give two or more levels, the truth last (one level is a plain study: put its `set` in [study])"));
        }
        for (i, f) in self.fidelity.iter().enumerate() {
            let field = format!("fidelity[{i}] '{}'", f.name);
            if f.name.is_empty() || self.fidelity[..i].iter().any(|g| g.name == f.name) {
                return Err(StudyError::invalid(format!("{field}.name"), "names must be non-empty and distinct"));
            }
            if !(f.cost.is_finite() && f.cost > 0.0) {
                return Err(StudyError::invalid(format!("{field}.cost"), format!("must be a finite number > 0, got {}", f.cost)));
            }
            if i > 0 && f.cost <= self.fidelity[i - 1].cost {
                return Err(StudyError::invalid(
                    format!("{field}.cost"),
                    format!("levels go cheapest first, the truth last: cost {} is not above the previous level's {}", f.cost, self.fidelity[i - 1].cost),
                ));
            }
            for s in &f.set {
                s.parse::<crate::case::Override>().map_err(|e| StudyError::invalid(format!("{field}.set"), e.to_string()))?;
            }
        }
        Ok(())
    }

    /// The optimiser's search space of this study.
    pub fn search_space(&self) -> crate::optim::space::Space {
        let continuous = self.continuous();
        let choices = match self.categorical() {
            Some((_, c)) => c.choices.iter().flatten().map(|name| continuous.iter().map(|v| Self::active(v, Some(name))).collect()).collect(),
            None => Vec::new(),
        };
        crate::optim::space::Space { continuous: continuous.len(), choices, costs: self.fidelity.iter().map(|f| f.cost).collect() }
    }

    /// Checks a study for `catcher study optimize` with optimizer settings `o`.
    pub fn validate_optimizer(&self, o: &OptimizerSpec) -> Result<(), StudyError> {
        if crate::optim::Method::parse(&o.method).is_none() {
            return Err(StudyError::invalid(
                "optimizer.method",
                format!("unknown method '{}', expected one of {}", o.method, crate::optim::Method::NAMES.join(", ")),
            ));
        }
        for (field, v) in [("optimizer.budget", o.budget), ("optimizer.batch", o.batch), ("optimizer.initial", o.initial)] {
            if v == Some(0) {
                return Err(StudyError::invalid(field, "must be ≥ 1"));
            }
        }
        if self.design.is_empty() {
            return Err(StudyError::invalid("design", "an optimised study needs at least one [[design]] variable with min and max"));
        }
        for (i, v) in self.design.iter().enumerate() {
            if v.choices.is_some() {
                continue;
            }
            if v.min.is_none() || v.max.is_none() || v.values.is_some() {
                return Err(StudyError::invalid(
                    format!("design[{i}] '{}'", v.path),
                    "the optimiser searches a range: give `min` and `max` (not `values`)",
                ));
            }
            v.levels_checked(&format!("design[{i}]"), true)?;
        }
        if self.objective.is_empty() || self.objective.len() > 2 {
            return Err(StudyError::invalid("objective", format!("the optimiser takes one or two objectives, got {}", self.objective.len())));
        }
        if !self.fidelity.is_empty() {
            if self.objective.len() != 1 {
                return Err(StudyError::invalid("objective", "a multi-fidelity optimisation takes one objective: give the other as a constraint"));
            }
            if o.method != "bo" {
                return Err(StudyError::invalid("optimizer.method", format!("multi-fidelity search needs bo, got '{}'", o.method)));
            }
        }
        if self.categorical().is_some() && matches!(o.method.as_str(), "nelder-mead" | "pso") {
            return Err(StudyError::invalid("optimizer.method", format!("'{}' searches continuous variables only; a categorical variable needs bo or random", o.method)));
        }
        if let Some(r) = &o.reference {
            if r.len() != self.objective.len() || r.iter().any(|v| !v.is_finite()) {
                return Err(StudyError::invalid(
                    "optimizer.reference",
                    format!("needs one finite value per objective ({}), got {r:?}", self.objective.len()),
                ));
            }
        }
        Ok(())
    }
}

/// Most design points (or uncertain samples, or runs) a study may expand to:
/// a million drops is years on a workstation and gigabytes of plan; beyond it
/// a study is a typo, refused before anything is allocated.
pub const MAX_POINTS: usize = 1_000_000;

impl Variable {
    /// The values a grid takes; `continuous` only checks min/max (for Latin hypercubes).
    pub fn levels_checked(&self, field: &str, continuous: bool) -> Result<Vec<f64>, StudyError> {
        if self.path.is_empty() {
            return Err(StudyError::invalid(format!("{field}.path"), "must not be empty"));
        }
        let f = |s: &str| format!("{field} '{}'.{s}", self.path);
        match (&self.values, self.min, self.max) {
            (Some(v), None, None) if !continuous => {
                if v.is_empty() || v.iter().any(|x| !x.is_finite()) {
                    return Err(StudyError::invalid(f("values"), "must be a non-empty list of finite numbers"));
                }
                Ok(v.clone())
            }
            (None, Some(lo), Some(hi)) => {
                if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                    return Err(StudyError::invalid(f("min"), format!("min must be < max, got {lo} and {hi}")));
                }
                if self.log && lo <= 0.0 {
                    return Err(StudyError::invalid(f("min"), format!("log spacing needs min > 0, got {lo}")));
                }
                let n = self.levels.unwrap_or(5);
                if (n < 2 && !continuous) || n > MAX_POINTS {
                    return Err(StudyError::invalid(f("levels"), format!("must be in [2, {MAX_POINTS}], got {n}")));
                }
                Ok((0..n)
                    .map(|i| {
                        let s = i as f64 / (n.max(2) - 1) as f64;
                        if self.log { lo * (hi / lo).powf(s) } else { lo + s * (hi - lo) }
                    })
                    .collect())
            }
            _ if continuous => Err(StudyError::invalid(f("min"), "a Latin hypercube needs `min` and `max`")),
            _ => Err(StudyError::invalid(f("values"), "give either `values = [...]` or `min`, `max` (and `levels`)")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
[study]
name = "s1"
base_case = "cases/ring-soft-mu035.toml"
duration_s = 0.1

[[design]]
path = "bearing.support.stiffness_n_per_m"
min = 1e8
max = 1e9
levels = 3
log = true

[[uncertain]]
path = "bearing.friction.mu_dynamic"
values = [0.1, 0.35]

[[objective]]
metric = "peak_contact_force_n"
sense = "minimize"

[[constraint]]
metric = "deflection_ratio"
max = 1.0
"#;

    #[test]
    fn valid_file_round_trips() {
        let spec = StudySpec::parse(GOOD, "t").unwrap();
        let again = StudySpec::parse(&toml::to_string(&spec).unwrap(), "t").unwrap();
        assert_eq!(spec, again);
        let levels = spec.design[0].levels_checked("d", false).unwrap();
        assert!((levels[1] - 1e8 * 10f64.sqrt()).abs() < 1.0);
        assert_eq!(spec.limits().unwrap()[0].metric, Metric::MaxDeflectionRatio);
    }

    #[test]
    fn each_kind_of_bad_input_is_named() {
        let cases = [
            (GOOD.replace("name = \"s1\"", "name = \"bad name\""), "study.name"),
            (GOOD.replace("levels = 3", "levels = 1"), "levels"),
            (GOOD.replace("min = 1e8", "min = 2e9"), "min must be < max"),
            (GOOD.replace("metric = \"deflection_ratio\"", "metric = \"deflection\""), "unknown metric 'deflection'"),
            (GOOD.replace("sense = \"minimize\"", "sense = \"smallest\""), "unknown variant `smallest`"),
            (GOOD.replace("duration_s = 0.1", "duration_s = 0.1\nspeed = 3"), "unknown field `speed`"),
            (GOOD.replace("max = 1.0\n", ""), "give `max`, `min` or both"),
            (GOOD.replace("path = \"bearing.friction.mu_dynamic\"", "path = \"bearing.support.stiffness_n_per_m\""), "varied twice"),
        ];
        for (text, needle) in cases {
            let e = StudySpec::parse(&text, "t").unwrap_err().to_string();
            assert!(e.contains(needle), "'{needle}' not in: {e}");
        }
        let line = StudySpec::parse(&GOOD.replace("duration_s = 0.1", "duration_s = \"long\""), "t").unwrap_err().to_string();
        assert!(line.contains("line 5"), "{line}");
    }
}
