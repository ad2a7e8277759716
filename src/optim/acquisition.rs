//! The acquisition function of the Bayesian optimiser and its maximisation.
//!
//! ln a(x) = ln EI(x) + Σ_c ln P(g_c(x) ≤ 0) + ln P(success(x)):
//! expected improvement over the best feasible value (in log form, finite
//! far from the incumbent), times the probability of feasibility of each
//! constraint (Gardner et al. 2014) and, once a simulation has failed, the
//! probability that one at x succeeds. Before any point is feasible, only
//! the feasibility terms count: the search first looks for feasibility.

use argmin::core::{CostFunction, Error, Executor};
use argmin::solver::neldermead::NelderMead;
use rand::Rng;

use super::cokriging::MultiFidelityGp;
use super::gp::GaussianProcess;
use super::normal::{ln_cdf, ln_h};
use super::space::Space;
use super::unit_box::{clamp, uniform};

/// Smallest predictive standard deviation used, relative to the output scale
/// of the GP's data ([`GaussianProcess::output_scale`]).
const MIN_STD: f64 = 1e-9;

/// The floor of a GP's predictive standard deviation, in its outputs' units.
fn std_floor(gp: &GaussianProcess) -> f64 {
    MIN_STD * gp.output_scale()
}

/// The surrogates of one proposal.
pub struct Surrogates {
    pub space: Space,
    /// The (scalarised) objective to minimise.
    pub objective: MultiFidelityGp,
    /// One surrogate per constraint, feasible where g ≤ 0.
    pub constraints: Vec<MultiFidelityGp>,
    /// GP of a ±1 success label, present once a run has failed.
    pub success: Option<GaussianProcess>,
    /// Best feasible (truth) objective value so far (`None`: nothing feasible yet).
    pub incumbent: Option<f64>,
}

impl Surrogates {
    /// ln a(x) at the optimiser's vector x (its level included).
    pub fn ln_acquisition(&self, x: &[f64]) -> f64 {
        let s = self.space.surrogate_input(x);
        let mut a = 0.0;
        if let Some(best) = self.incumbent {
            let p = self.objective.predict(&s);
            let sd = p.std_dev().max(MIN_STD * self.objective.output_scale());
            a += sd.ln() + ln_h((best - p.mean) / sd);
        }
        for g in &self.constraints {
            let p = g.predict(&s);
            a += ln_cdf(-p.mean / p.std_dev().max(MIN_STD * g.output_scale()));
        }
        if let Some(g) = &self.success {
            let p = g.predict(&s);
            a += ln_cdf(p.mean / p.std_dev().max(std_floor(g)));
        }
        a
    }
}

/// Maximises `f` (of the optimiser's vector) over a mixed space: for each
/// choice and each of the `levels` allowed, [`maximise`] over the choice's
/// active variables (the others at the centre), anchors of the same choice
/// projected onto them; the best of all wins. A choice whose best point is
/// one of `taken` (surrogate inputs, e.g. a choice without continuous
/// variables already evaluated) is passed over while another remains.
pub fn maximise_mixed(f: &dyn Fn(&[f64]) -> f64, space: &Space, levels: &[usize], anchors: &[Vec<f64>], taken: &[Vec<f64>], rng: &mut impl Rng) -> Vec<f64> {
    let choices: Vec<Option<usize>> = if space.categorical() { (0..space.choices.len()).map(Some).collect() } else { vec![None] };
    let mut best: Option<(f64, Vec<f64>)> = None;
    for &choice in &choices {
        let dims = space.active_dims(choice);
        for &level in levels {
            let embed = |v: &[f64]| {
                let mut u = vec![super::space::INACTIVE; space.continuous];
                for (k, &j) in dims.iter().enumerate() {
                    u[j] = v[k];
                }
                space.encode(&super::space::Point { u, choice, level })
            };
            let own: Vec<Vec<f64>> = anchors
                .iter()
                .filter(|a| space.decode(a).choice == choice)
                .map(|a| dims.iter().map(|&j| a[j]).collect())
                .collect();
            let x = if dims.is_empty() { embed(&[]) } else { embed(&maximise(&|v: &[f64]| f(&embed(v)), dims.len(), &own, rng)) };
            let v = f(&x);
            let s = space.surrogate_input(&x);
            let repeat = taken.iter().any(|t| t.len() == s.len() && t.iter().zip(&s).all(|(a, b)| (a - b).abs() < 1e-9));
            let v = if v.is_nan() { f64::NEG_INFINITY } else if repeat { f64::MIN } else { v };
            if best.as_ref().is_none_or(|(b, _)| v > *b) {
                best = Some((v, x));
            }
        }
    }
    best.map(|(_, x)| x).unwrap_or_else(|| space.encode(&super::space::Point { u: vec![0.5; space.continuous], choice: choices[0], level: levels[0] }))
}

/// Maximises `f` over the unit box: random candidates plus perturbations of
/// `anchors` (the best points so far), then Nelder–Mead from the best few.
pub fn maximise(f: &dyn Fn(&[f64]) -> f64, d: usize, anchors: &[Vec<f64>], rng: &mut impl Rng) -> Vec<f64> {
    let mut candidates = uniform(512 + 128 * d, d, rng);
    for a in anchors {
        for &scale in &[0.01, 0.05, 0.15] {
            for _ in 0..8 {
                candidates.push(a.iter().map(|&v| (v + scale * (rng.r#gen::<f64>() * 2.0 - 1.0)).clamp(0.0, 1.0)).collect());
            }
        }
    }
    // A NaN score (a surrogate failing at x) ranks last, never first under `total_cmp`.
    let score = |x: &[f64]| {
        let v = f(x);
        if v.is_nan() { f64::NEG_INFINITY } else { v }
    };
    let mut scored: Vec<(f64, Vec<f64>)> = candidates.into_iter().map(|x| (score(&x), x)).collect();
    scored.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut best = scored[0].clone();
    for (_, x0) in scored.iter().take(3) {
        let (v, x) = refine(f, x0);
        if v > best.0 {
            best = (v, x);
        }
    }
    best.1
}

struct Negated<'a> {
    f: &'a dyn Fn(&[f64]) -> f64,
}

impl CostFunction for Negated<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, Error> {
        let v = (self.f)(&clamp(x));
        Ok(if v.is_finite() { -v } else { f64::MAX })
    }
}

/// Nelder–Mead (argmin) on −f from `x0`, kept in the box by clamping.
fn refine(f: &dyn Fn(&[f64]) -> f64, x0: &[f64]) -> (f64, Vec<f64>) {
    let start = (f(x0), x0.to_vec());
    let d = x0.len();
    let mut simplex = vec![x0.to_vec()];
    for i in 0..d {
        let mut v = x0.to_vec();
        v[i] += if v[i] > 0.5 { -0.02 } else { 0.02 };
        simplex.push(v);
    }
    let Ok(solver) = NelderMead::new(simplex).with_sd_tolerance(1e-12) else { return start };
    match Executor::new(Negated { f }, solver).configure(|s| s.max_iters(40 * d as u64)).run() {
        Ok(r) => match r.state.best_param {
            Some(x) if -r.state.best_cost > start.0 => (-r.state.best_cost, clamp(&x)),
            _ => start,
        },
        Err(_) => start,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn the_standard_deviation_floor_is_relative_to_the_data() {
        // A constraint measured in tiny units (1e-12): at a training point that is
        // clearly infeasible, the probability of feasibility must be ~0 whatever the
        // units. An absolute floor of 1e-9 would swamp the 1e-12 values and give ~½.
        let hyper = super::super::gp::Hyperparameters { length_scales: vec![0.2], signal_variance: 1.0, noise_variance: 1e-10, category_correlation: None };
        let x: Vec<Vec<f64>> = (0..6).map(|i| vec![i as f64 / 5.0]).collect();
        let g = |unit: f64| -> Vec<f64> { (0..6).map(|i| unit * (i as f64 - 1.5)).collect() };
        let objective = GaussianProcess::new(x.clone(), &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0], hyper.clone()).unwrap();
        let ln_p = |unit: f64| {
            let s = Surrogates {
                space: Space::continuous(1),
                objective: MultiFidelityGp::single(objective.clone()),
                constraints: vec![MultiFidelityGp::single(GaussianProcess::new(x.clone(), &g(unit), hyper.clone()).unwrap())],
                success: None,
                incumbent: None,
            };
            s.ln_acquisition(&[1.0]) // g = +3.5 units there: infeasible
        };
        let (small, large) = (ln_p(1e-12), ln_p(1.0));
        assert!(large < -10.0, "{large}");
        assert!((small - large).abs() < 1e-6 * large.abs(), "units change the acquisition: {small} vs {large}");
    }

    #[test]
    fn maximiser_finds_an_interior_peak() {
        let f = |x: &[f64]| -((x[0] - 0.3).powi(2) + (x[1] - 0.77).powi(2));
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        let x = maximise(&f, 2, &[], &mut rng);
        assert!((x[0] - 0.3).abs() < 1e-3 && (x[1] - 0.77).abs() < 1e-3, "{x:?}");
    }

    #[test]
    fn nan_scores_never_win() {
        // NaN over the right half of the box, a peak at (0.3, 0.77) on the left.
        let f = |x: &[f64]| if x[0] > 0.5 { f64::NAN } else { -((x[0] - 0.3).powi(2) + (x[1] - 0.77).powi(2)) };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let x = maximise(&f, 2, &[], &mut rng);
        assert!(x[0] <= 0.5 && (x[0] - 0.3).abs() < 1e-2, "{x:?}");
    }
}
