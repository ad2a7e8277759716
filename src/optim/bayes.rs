//! Bayesian optimisation as an argmin [`Solver`]: a Gaussian-process
//! surrogate of every objective and constraint, proposals that maximise the
//! constrained log expected improvement, in batches for the cores.
//!
//! - Initial design: a maximin Latin hypercube of `initial` points (per
//!   choice with a categorical variable).
//! - A run ends after the batch in which the budget cannot pay for a point,
//!   so a run with a smaller budget is a prefix of one with a larger.
//! - One objective: EI of the GP of that objective.
//! - Two or more: ParEGO (Knowles 2006) — each proposal draws weights λ on
//!   the simplex and minimises the augmented Chebyshev scalarisation
//!   max_j λ_j f̂_j + 0.05 Σ_j λ_j f̂_j of the objectives normalised to [0, 1]
//!   over the data, so successive proposals spread along the Pareto front.
//! - Batches: the Kriging believer — each chosen point joins the surrogates
//!   with its predicted value before the next one is chosen.
//! - Failed evaluations are infeasible: they are left out of the objective
//!   and constraint surrogates and a success surrogate steers away from them.
//!
//! - Mixed spaces ([`Space`]): a categorical variable enters the surrogates
//!   through the exchangeable kernel of [`super::kernel`]; the acquisition is
//!   maximised over each choice's active variables and the best choice wins.
//! - Multi-fidelity: every surrogate is the co-kriging chain of
//!   [`super::cokriging`]. The next point x* maximises the acquisition of
//!   the truth's prediction; the level follows the rule of BOCA (Kandasamy
//!   et al. 2017, ICML): evaluate x* at the cheapest level l whose
//!   prediction there is still uncertain, σ_l(x*) > γ_l with
//!   γ_l = 0.1 √(c_l / c_T) × the spread of level l's data, else at the
//!   truth. Cheap drops screen a candidate; once the cheap level is known
//!   at x*, and x* still wins, an expensive drop confirms it. The incumbent
//!   is the best feasible truth evaluation: screening evaluations never
//!   count as found. The design stays nested: the initial design is a
//!   maximin Latin hypercube at the cheapest level (per choice with a
//!   categorical variable), each higher level a subset of the one below
//!   that starts at its best point (`run_initial_design`),
//!   and an evaluation at level l later on
//!   also runs the levels below l that have not run at that point (for one
//!   cheap drop per expensive one at most). Only then is the recursive
//!   co-kriging exact, the truth's predicted variance zero at its own data;
//!   without it the cheap level's uncertainty at a truth point, ρ²σ²_{l−1},
//!   stays in the truth's prediction there and the acquisition keeps coming
//!   back to points already run. The budget is in cost units.
//!
//! Every proposal depends only on the data, the seed and the index of the
//! next evaluation (its random stream), so a run replayed from stored
//! evaluations proposes the same points again: that is how a killed study
//! resumes.

use argmin::core::{CostFunction, Error, IterState, KV, Problem, Solver, TerminationReason, TerminationStatus};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::acquisition::{Surrogates, maximise_mixed};
use super::cokriging::{LevelData, MultiFidelityGp};
use super::evaluation::{Evaluation, Record, best_feasible};
use super::gp::{FitOptions, GaussianProcess, Hyperparameters};
use super::space::Space;
use super::unit_box::{self, maximin_latin_hypercube, uniform};

/// The argmin state of the unit-box optimisers: the best point and its value.
pub type BoxState = IterState<Vec<f64>, (), (), (), (), f64>;

/// γ_l of the level rule, as a fraction of level l's data spread at the cost ratio 1.
const SCREEN_FRACTION: f64 = 0.1;

/// Random stream of the initial design.
const INITIAL_STREAM: u64 = u64::MAX;

/// Bayesian optimiser over a [`Space`] (by default `[0, 1]^dim`).
#[derive(Debug, Clone)]
pub struct BayesianOptimizer {
    space: Space,
    /// In cost units (evaluations at a single fidelity).
    budget: f64,
    batch: usize,
    initial: usize,
    seed: u64,
    fit: FitOptions,
    records: Vec<Record>,
    /// Last fitted hyperparameters per surrogate (objective, each constraint, success) and level.
    warm: Vec<Vec<Option<Hyperparameters>>>,
    /// The last proposal met a point the budget cannot pay for: the run ends after its batch.
    last_batch: bool,
}

impl BayesianOptimizer {
    /// `initial` space-filling points, then batches of `batch` until `budget` evaluations.
    pub fn new(dim: usize, budget: usize, batch: usize, initial: usize, seed: u64) -> Self {
        Self::over(Space::continuous(dim), budget as f64, batch, initial, seed)
    }

    /// Over a mixed or multi-fidelity space with a budget in cost units;
    /// `initial` points at the cheapest level.
    pub fn over(space: Space, budget: f64, batch: usize, initial: usize, seed: u64) -> Self {
        let max_initial = (budget / space.cost(0)).floor().max(1.0) as usize;
        // Co-kriging levels and the choice correlation add local optima to the
        // likelihood (a level fitted as noise instead of interpolated): more starts.
        let fit = if space.multi_fidelity() || space.categorical() { FitOptions { restarts: 8, warm_restarts: 3, max_iters: 60, ..FitOptions::default() } } else { FitOptions::default() };
        Self { space, budget, batch: batch.max(1), initial: initial.clamp(1, max_initial), seed, fit, records: Vec::new(), warm: Vec::new(), last_batch: false }
    }

    /// The default initial design size for `dim` inputs: 2d + 2, at least 4.
    pub fn default_initial(dim: usize) -> usize {
        (2 * dim + 2).max(4)
    }

    /// The default initial design of a space: 2d + 2 points at the cheapest
    /// level (a categorical variable counting as one input, and at least one
    /// point per choice).
    pub fn default_initial_for(space: &Space) -> usize {
        let d = space.continuous + usize::from(space.categorical());
        Self::default_initial(d).max(space.choices.len())
    }

    /// Starts from evaluations already made (for timing a proposal at a given data size).
    pub fn with_records(mut self, records: Vec<Record>) -> Self {
        self.records = records;
        self
    }

    pub fn records(&self) -> &[Record] {
        &self.records
    }

    /// Cost spent so far.
    pub fn spent(&self) -> f64 {
        self.records.iter().map(|r| self.space.cost_of(&r.x)).sum()
    }

    fn remaining(&self) -> f64 {
        self.budget - self.spent() + 1e-9
    }

    fn rng(&self, stream: u64) -> ChaCha8Rng {
        unit_box::stream(self.seed, stream)
    }

    fn warm(&self, slot: usize) -> &[Option<Hyperparameters>] {
        self.warm.get(slot).map_or(&[], Vec::as_slice)
    }

    fn set_warm(&mut self, slot: usize, model: &MultiFidelityGp) {
        if self.warm.len() <= slot {
            self.warm.resize(slot + 1, Vec::new());
        }
        self.warm[slot] = (0..model.n_levels()).map(|l| Some(model.hyperparameters(l).clone())).collect();
    }

    /// The co-kriging surrogate of `values` (one per record of `ok`); levels
    /// above the first one without data are left out.
    fn fit_output(&mut self, ok: &[&Record], values: &[f64], slot: usize, rng: &mut ChaCha8Rng) -> Option<MultiFidelityGp> {
        let mut data = vec![LevelData::default(); self.space.levels()];
        for (r, v) in ok.iter().zip(values) {
            let d = &mut data[self.space.decode(&r.x).level];
            d.x.push(self.space.surrogate_input(&r.x));
            d.y.push(*v);
        }
        let filled = data.iter().take_while(|d| !d.y.is_empty()).count();
        data.truncate(filled);
        if data.is_empty() {
            return None;
        }
        let model = MultiFidelityGp::fit(data, self.space.choices.len(), self.fit, self.warm(slot), rng).ok()?;
        self.set_warm(slot, &model);
        Some(model)
    }

    /// The next `k` points (fewer if the budget allows fewer).
    pub fn propose(&mut self, k: usize) -> Vec<Vec<f64>> {
        let mut rng = self.rng(self.records.len() as u64);
        let records = self.records.clone();
        let ok: Vec<&Record> = records.iter().filter(|r| !r.evaluation.failed).collect();
        let width = self.space.width();
        let top = self.space.top();
        if ok.len() < 2 {
            return self.random(k, &mut rng);
        }
        let n_obj = ok[0].evaluation.objectives.len();
        let n_con = ok[0].evaluation.constraints.len();

        let mut constraints = Vec::new();
        for c in 0..n_con {
            let y: Vec<f64> = ok.iter().map(|r| r.evaluation.constraints[c]).collect();
            match self.fit_output(&ok, &y, 1 + c, &mut rng) {
                Some(m) => constraints.push(m),
                None => return self.random(k, &mut rng),
            }
        }
        let success = if ok.len() < records.len() {
            let x_all: Vec<Vec<f64>> = records.iter().map(|r| self.space.surrogate_input(&r.x)).collect();
            let y: Vec<f64> = records.iter().map(|r| if r.evaluation.failed { -1.0 } else { 1.0 }).collect();
            let warm = self.warm(1 + n_con).first().cloned().flatten();
            match GaussianProcess::fit_mixed(x_all, &y, self.space.categorical(), self.fit, warm.as_ref(), &mut rng) {
                Ok(gp) => {
                    if self.warm.len() <= 1 + n_con {
                        self.warm.resize(2 + n_con, Vec::new());
                    }
                    self.warm[1 + n_con] = vec![Some(gp.hyperparameters().clone())];
                    Some(gp)
                }
                Err(_) => None,
            }
        } else {
            None
        };
        // Only truth evaluations count as found.
        let truth: Vec<bool> = ok.iter().map(|r| self.space.decode(&r.x).level == top).collect();
        let feasible: Vec<bool> = ok.iter().zip(&truth).map(|(r, t)| *t && r.evaluation.feasible()).collect();

        let mut chosen: Vec<(Vec<f64>, usize)> = Vec::new();
        let mut single: Option<MultiFidelityGp> = None;
        let mut budget_left = self.remaining();
        for _ in 0..k {
            if budget_left < self.space.cost(0) {
                break;
            }
            let targets = if n_obj == 1 { ok.iter().map(|r| r.evaluation.objectives[0]).collect() } else { parego(&ok, &mut rng) };
            let base = match (&single, n_obj) {
                (Some(m), 1) => m.clone(),
                _ => match self.fit_output(&ok, &targets, 0, &mut rng) {
                    Some(m) => {
                        if n_obj == 1 {
                            single = Some(m.clone());
                        }
                        m
                    }
                    None => return self.random(k, &mut rng),
                },
            };
            let incumbent = targets.iter().zip(&feasible).filter(|(_, f)| **f).map(|(t, _)| *t).reduce(f64::min);
            let surrogates = Surrogates {
                space: self.space.clone(),
                objective: believe(&base, &self.space, &chosen),
                constraints: constraints.iter().map(|g| believe(g, &self.space, &chosen)).collect(),
                success: success.as_ref().map(|g| believe_gp(g, &self.space, &chosen)),
                incumbent,
            };
            let mut order: Vec<usize> = (0..ok.len()).filter(|&i| feasible[i]).collect();
            order.sort_by(|&a, &b| targets[a].total_cmp(&targets[b]));
            let anchors: Vec<Vec<f64>> = order.iter().take(3).map(|&i| ok[i].x.clone()).chain(chosen.iter().map(|c| c.0.clone())).collect();
            // Points already evaluated or chosen (a choice without continuous
            // variables has a single point): a deterministic drop is not rerun.
            let taken: Vec<Vec<f64>> = records.iter().map(|r| self.space.surrogate_input(&r.x)).chain(chosen.iter().map(|c| self.space.surrogate_input(&c.0))).collect();
            let x = maximise_mixed(&|x: &[f64]| surrogates.ln_acquisition(x), &self.space, &[top], &anchors, &taken, &mut rng);
            debug_assert_eq!(x.len(), width);
            let s = self.space.surrogate_input(&x);
            // The level does not depend on the budget left, so a run with a
            // larger budget proposes the same points first (resume by replay);
            // a point the budget cannot pay for ends the run instead.
            let screen = (0..top.min(surrogates.objective.n_levels())).find(|&l| {
                let gamma = SCREEN_FRACTION * (self.space.cost(l) / self.space.cost(top)).sqrt() * surrogates.objective.spread(l);
                // A deterministic simulation is never repeated at the same point and level.
                !evaluated(&records, &chosen, &self.space, &s, l) && surrogates.objective.predict_level(&s, l).std_dev() > gamma
            });
            let level = screen.unwrap_or(top);
            // Nested: the levels below that have not yet run at x run there too.
            let below: Vec<usize> = (0..level).filter(|&l| !evaluated(&records, &chosen, &self.space, &s, l)).collect();
            let cost = self.space.cost(level) + below.iter().map(|&l| self.space.cost(l)).sum::<f64>();
            if cost > budget_left {
                // The run ends after this batch: a later proposal round would
                // see other data than a run with a larger budget, whose batch
                // goes on with this point, and resume by replay needs the
                // shorter run to be a prefix of the longer.
                self.last_batch = true;
                break;
            }
            budget_left -= cost;
            chosen.extend(below.into_iter().chain([level]).map(|l| (self.space.at_level(&x, l), l)));
        }
        chosen.into_iter().map(|(x, _)| x).collect()
    }

    /// Uniform points at the truth level (a fallback when a surrogate cannot be fitted).
    fn random(&self, k: usize, rng: &mut ChaCha8Rng) -> Vec<Vec<f64>> {
        let n = ((self.remaining() / self.space.cost(self.space.top())).floor().max(0.0) as usize).min(k);
        uniform(n, self.space.width(), rng).into_iter().map(|x| self.space.at_level(&x, self.space.top())).collect()
    }

    /// The cheap level's initial design: `initial` maximin points (per choice
    /// with a categorical variable), as unit vectors without the level.
    fn initial_design(&self) -> Vec<Vec<f64>> {
        let mut rng = self.rng(INITIAL_STREAM);
        if self.space.categorical() {
            per_choice_design(&self.space, self.initial, &mut rng)
        } else {
            maximin_latin_hypercube(self.initial, self.space.continuous, 50, &mut rng)
        }
    }

    /// `raw` (a unit vector without its level) at `level`.
    fn at(&self, raw: &[f64], level: usize) -> Vec<f64> {
        let mut x = raw.to_vec();
        if self.space.multi_fidelity() {
            x.push(0.0);
        }
        self.space.at_level(&x, level)
    }

    /// The nested initial design, level by level: the cheap level maps the
    /// space, then each level above runs a quarter of the points below (at
    /// least two): the best of them as that level ranked them (feasible
    /// first, then by objective), then a maximin subset — of the better half
    /// with a categorical variable (each choice has its own ρ, so a truth
    /// point on a choice already ruled out calibrates only that choice), of
    /// all of them otherwise (δ's trend is global). The truth thus calibrates
    /// the cheap level where the search will look.
    fn run_initial_design<O>(&mut self, problem: &mut Problem<O>) -> Result<(), Error>
    where
        O: CostFunction<Param = Vec<f64>, Output = Evaluation>,
    {
        let raw = self.initial_design();
        let first = self.records.len();
        self.evaluate(problem, raw.iter().map(|v| self.at(v, 0)).collect())?;
        // Per point of `previous` (indices into `raw`), its record at the level below.
        let mut previous: Vec<(usize, usize)> = (0..raw.len()).map(|i| (i, first + i)).collect();
        let mut spent = self.spent();
        for level in 1..self.space.levels() {
            let want = (previous.len() / 4).max(2).min(previous.len());
            let affordable = ((self.budget - spent) / self.space.cost(level)).floor().max(0.0) as usize;
            let ranked = rank(&self.records, &previous);
            let keep = if self.space.categorical() { previous.len().div_ceil(2).max(want) } else { ranked.len() };
            let promising: Vec<usize> = ranked.iter().take(keep).copied().collect();
            let subset = maximin_subset(&raw, &promising, want.min(affordable));
            spent += subset.len() as f64 * self.space.cost(level);
            let at = self.records.len();
            self.evaluate(problem, subset.iter().map(|&i| self.at(&raw[i], level)).collect())?;
            previous = subset.iter().enumerate().map(|(k, &i)| (i, at + k)).collect();
        }
        Ok(())
    }

    fn evaluate<O>(&mut self, problem: &mut Problem<O>, points: Vec<Vec<f64>>) -> Result<(), Error>
    where
        O: CostFunction<Param = Vec<f64>, Output = Evaluation>,
    {
        let evaluations = problem.bulk_cost(&points)?;
        let space = &self.space;
        self.records.extend(points.into_iter().zip(evaluations).map(|(x, evaluation)| Record { screening: space.screening(&x), x, evaluation }));
        Ok(())
    }

    /// The state after new evaluations: best feasible point by the first objective.
    fn update(&self, state: BoxState) -> (BoxState, Option<KV>) {
        let best = best_feasible(&self.records);
        let kv = argmin::kv!("evaluations" => self.records.len() as u64; "cost" => self.spent(););
        match best {
            Some(r) => (state.param(r.x.clone()).cost(r.evaluation.objectives[0]), Some(kv)),
            None => (state, Some(kv)),
        }
    }
}

/// The cheap level's initial design over a categorical variable, stratified
/// by choice: a choice without continuous variables is one point (a
/// deterministic simulation gains nothing from a second), the other choices
/// share the rest in proportion to their active variables plus one (largest
/// remainder), each a maximin Latin hypercube of its own active variables.
/// Vectors are `[u…, choice]` with the inactive variables at the centre.
fn per_choice_design(space: &Space, n: usize, rng: &mut ChaCha8Rng) -> Vec<Vec<f64>> {
    let m = space.choices.len();
    let dims: Vec<Vec<usize>> = (0..m).map(|c| space.active_dims(Some(c))).collect();
    let mut count: Vec<usize> = dims.iter().map(|d| usize::from(d.is_empty())).collect();
    let weight: Vec<f64> = dims.iter().map(|d| if d.is_empty() { 0.0 } else { d.len() as f64 + 1.0 }).collect();
    let total: f64 = weight.iter().sum();
    let rest = n.saturating_sub(count.iter().sum());
    if total > 0.0 {
        let share: Vec<f64> = weight.iter().map(|w| rest as f64 * w / total).collect();
        for c in 0..m {
            count[c] += share[c].floor() as usize;
        }
        let mut order: Vec<usize> = (0..m).filter(|&c| weight[c] > 0.0).collect();
        order.sort_by(|&a, &b| (share[b] - share[b].floor()).total_cmp(&(share[a] - share[a].floor())).then(a.cmp(&b)));
        let short = n.saturating_sub(count.iter().sum());
        for &c in order.iter().cycle().take(short) {
            count[c] += 1;
        }
    }
    let mut points = Vec::new();
    for c in 0..m {
        let lhs = if dims[c].is_empty() { vec![Vec::new(); count[c]] } else { maximin_latin_hypercube(count[c], dims[c].len(), 50, rng) };
        for v in lhs {
            let mut x = vec![super::space::INACTIVE; space.continuous];
            for (k, &j) in dims[c].iter().enumerate() {
                x[j] = v[k];
            }
            x.push((c as f64 + 0.5) / m as f64);
            points.push(x);
        }
    }
    points
}

/// Whether surrogate input `s` has run, or is chosen to run, at `level`.
fn evaluated(records: &[Record], chosen: &[(Vec<f64>, usize)], space: &Space, s: &[f64], level: usize) -> bool {
    records.iter().any(|r| space.decode(&r.x).level == level && same_point(&space.surrogate_input(&r.x), s))
        || chosen.iter().any(|c| c.1 == level && same_point(&space.surrogate_input(&c.0), s))
}

/// Equal up to round-off.
fn same_point(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9)
}

/// The points of `of` (pairs of an index into the initial design and its
/// record) from best to worst: feasible before infeasible before failed, then
/// by the objective (with several, by the sum of each normalised to [0, 1]
/// over these records); ties keep the design's order.
fn rank(records: &[Record], of: &[(usize, usize)]) -> Vec<usize> {
    let evals: Vec<&Evaluation> = of.iter().map(|&(_, r)| &records[r].evaluation).collect();
    let n_obj = evals.iter().find(|e| !e.failed).map_or(0, |e| e.objectives.len());
    let range: Vec<(f64, f64)> = (0..n_obj)
        .map(|j| {
            let v = evals.iter().filter(|e| !e.failed).map(|e| e.objectives[j]);
            (v.clone().fold(f64::INFINITY, f64::min), v.fold(f64::NEG_INFINITY, f64::max))
        })
        .collect();
    let score = |e: &Evaluation| -> f64 { range.iter().enumerate().map(|(j, (lo, hi))| (e.objectives[j] - lo) / (hi - lo).max(f64::MIN_POSITIVE)).sum() };
    let class = |e: &Evaluation| if e.failed { 2 } else if e.feasible() { 0 } else { 1 };
    let mut order: Vec<usize> = (0..of.len()).collect();
    order.sort_by(|&a, &b| {
        let (ea, eb) = (evals[a], evals[b]);
        class(ea).cmp(&class(eb)).then_with(|| if ea.failed || eb.failed { std::cmp::Ordering::Equal } else { score(ea).total_cmp(&score(eb)) })
    });
    order.into_iter().map(|k| of[k].0).collect()
}

/// Greedy maximin subset of `from` (indices into `points`) of size `n`: the
/// first point, then each time the one farthest from those taken.
fn maximin_subset(points: &[Vec<f64>], from: &[usize], n: usize) -> Vec<usize> {
    let mut taken: Vec<usize> = Vec::new();
    if n == 0 || from.is_empty() {
        return taken;
    }
    taken.push(from[0]);
    let dist = |a: usize, b: usize| points[a].iter().zip(&points[b]).map(|(x, y)| (x - y).powi(2)).sum::<f64>();
    while taken.len() < n.min(from.len()) {
        let next = from
            .iter()
            .filter(|i| !taken.contains(i))
            .max_by(|&&a, &&b| {
                let da = taken.iter().map(|&t| dist(a, t)).fold(f64::INFINITY, f64::min);
                let db = taken.iter().map(|&t| dist(b, t)).fold(f64::INFINITY, f64::min);
                da.total_cmp(&db)
            })
            .copied();
        match next {
            Some(i) => taken.push(i),
            None => break,
        }
    }
    taken
}

/// The believer: the surrogate conditioned also on `pending` at its own
/// predictions, each at the level it will be evaluated at.
fn believe(model: &MultiFidelityGp, space: &Space, pending: &[(Vec<f64>, usize)]) -> MultiFidelityGp {
    let mut m = model.clone();
    for (x, level) in pending {
        let level = (*level).min(m.n_levels() - 1);
        let s = space.surrogate_input(x);
        let y = m.predict_level(&s, level).mean;
        m = m.with_extra(level, &[s], &[y]).unwrap_or(m);
    }
    m
}

/// The believer for the success classifier (one level).
fn believe_gp(gp: &GaussianProcess, space: &Space, pending: &[(Vec<f64>, usize)]) -> GaussianProcess {
    if pending.is_empty() {
        return gp.clone();
    }
    let x: Vec<Vec<f64>> = pending.iter().map(|(x, _)| space.surrogate_input(x)).collect();
    let y: Vec<f64> = x.iter().map(|s| gp.predict(s).mean).collect();
    gp.with_extra(&x, &y).unwrap_or_else(|_| gp.clone())
}

/// ParEGO's augmented Chebyshev scalarisation with random weights.
fn parego(ok: &[&Record], rng: &mut ChaCha8Rng) -> Vec<f64> {
    let m = ok[0].evaluation.objectives.len();
    let raw: Vec<f64> = (0..m).map(|_| -(1.0 - rng.r#gen::<f64>()).ln()).collect();
    let total: f64 = raw.iter().sum();
    let lambda: Vec<f64> = raw.iter().map(|w| w / total).collect();
    let (lo, hi): (Vec<f64>, Vec<f64>) = (0..m)
        .map(|j| {
            let v = ok.iter().map(|r| r.evaluation.objectives[j]);
            (v.clone().fold(f64::INFINITY, f64::min), v.fold(f64::NEG_INFINITY, f64::max))
        })
        .unzip();
    ok.iter()
        .map(|r| {
            let f: Vec<f64> = (0..m).map(|j| (r.evaluation.objectives[j] - lo[j]) / (hi[j] - lo[j]).max(1e-12)).collect();
            let weighted = f.iter().zip(&lambda).map(|(f, l)| f * l);
            weighted.clone().fold(f64::NEG_INFINITY, f64::max) + 0.05 * weighted.sum::<f64>()
        })
        .collect()
}

impl<O> Solver<O, BoxState> for BayesianOptimizer
where
    O: CostFunction<Param = Vec<f64>, Output = Evaluation>,
{
    const NAME: &'static str = "Bayesian optimisation (GP, log-EI, ParEGO, Kriging believer)";

    fn init(&mut self, problem: &mut Problem<O>, state: BoxState) -> Result<(BoxState, Option<KV>), Error> {
        // One bulk call per level: each level's initial points run in parallel.
        self.run_initial_design(problem)?;
        Ok(self.update(state))
    }

    fn next_iter(&mut self, problem: &mut Problem<O>, state: BoxState) -> Result<(BoxState, Option<KV>), Error> {
        let points = self.propose(self.batch);
        let nothing = points.is_empty();
        if !nothing {
            self.evaluate(problem, points)?;
        }
        if nothing || self.last_batch {
            // Nothing affordable is left after this batch: stop rather than loop.
            self.budget = self.spent();
        }
        Ok(self.update(state))
    }

    fn terminate(&mut self, _state: &BoxState) -> TerminationStatus {
        let cheapest = (0..self.space.levels()).map(|l| self.space.cost(l)).fold(f64::INFINITY, f64::min);
        if self.remaining() < cheapest {
            TerminationStatus::Terminated(TerminationReason::SolverConverged)
        } else {
            TerminationStatus::NotTerminated
        }
    }
}
