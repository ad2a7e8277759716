//! Gaussian-process regression: the surrogate of the Bayesian optimiser.
//!
//! Inputs live in the unit box, outputs are standardised (zero mean, unit
//! variance) before fitting. Hyperparameters (ℓ_j, σ², σ_n²) maximise the log
//! marginal likelihood
//!   ln p(y | θ) = −½ yᵀK⁻¹y − ½ ln|K| − (n/2) ln 2π,
//! with its analytic gradient ½ tr((ααᵀ − K⁻¹) ∂K/∂θ), α = K⁻¹y (Rasmussen &
//! Williams 2006, eq. 5.9), by argmin's L-BFGS from several starts. The
//! bounds are imposed by a logistic map of the unconstrained variables.

use std::cell::RefCell;

use argmin::core::{CostFunction, Error, Executor, Gradient};
use argmin::solver::linesearch::MoreThuenteLineSearch;
use argmin::solver::quasinewton::LBFGS;
use nalgebra::{DMatrix, DVector};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

pub use super::kernel::Hyperparameters;

/// Bounds of ln ℓ, ln σ², ln σ_n² (unit-box inputs, standardised outputs).
const LN_LENGTH: (f64, f64) = (-4.605170185988091, 2.995732273553991); // 0.01 … 20
const LN_SIGNAL: (f64, f64) = (-2.995732273553991, 2.995732273553991); // 0.05 … 20
const LN_NOISE: (f64, f64) = (-18.420680743952367, 0.0); // 1e-8 … 1

/// How hard the hyperparameter search works.
#[derive(Debug, Clone, Copy)]
pub struct FitOptions {
    /// Random starts besides the default start when there is no warm start.
    pub restarts: usize,
    /// Random starts besides a warm start (the previous fit is usually close).
    pub warm_restarts: usize,
    /// L-BFGS iterations per start.
    pub max_iters: u64,
    /// Upper bound of the noise variance σ_n² (standardised outputs; at most
    /// 1). A small bound makes the GP interpolate its data: the cheap levels
    /// of a multi-fidelity model, whose data the levels above take as known.
    pub max_noise_variance: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self { restarts: 3, warm_restarts: 1, max_iters: 40, max_noise_variance: 1.0 }
    }
}

/// Mean and variance of the latent function at a point, in output units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prediction {
    pub mean: f64,
    pub variance: f64,
}

impl Prediction {
    pub fn std_dev(&self) -> f64 {
        self.variance.max(0.0).sqrt()
    }
}

/// A GP conditioned on data.
#[derive(Debug, Clone)]
pub struct GaussianProcess {
    x: Vec<Vec<f64>>,
    /// Outputs as given.
    y: Vec<f64>,
    y_mean: f64,
    y_scale: f64,
    hyper: Hyperparameters,
    /// Lower Cholesky factor of K (standardised units).
    l: DMatrix<f64>,
    alpha: DVector<f64>,
    ln_likelihood: f64,
}

#[derive(Debug, thiserror::Error)]
pub enum GpError {
    #[error("a Gaussian process needs at least one data point")]
    NoData,
    #[error("data point {0} has {1} inputs, expected {2}")]
    Dimension(usize, usize, usize),
    #[error("output {0} is not finite")]
    NotFinite(usize),
    #[error("the covariance matrix is not positive definite even with jitter")]
    NotPositiveDefinite,
}

/// Covariance of data with itself, with the noise on the diagonal and `jitter` added.
fn covariance_matrix(x: &[Vec<f64>], h: &Hyperparameters, jitter: f64) -> DMatrix<f64> {
    let n = x.len();
    let mut k = DMatrix::zeros(n, n);
    for a in 0..n {
        k[(a, a)] = h.signal_variance + h.noise_variance + jitter;
        for b in 0..a {
            let v = h.covariance(&x[a], &x[b]);
            k[(a, b)] = v;
            k[(b, a)] = v;
        }
    }
    k
}

/// Lower Cholesky factor of K, adding diagonal jitter (1e-10 … 1e-5) until it exists.
fn cholesky_with_jitter(mut k: DMatrix<f64>) -> Option<DMatrix<f64>> {
    let mut added = 0.0;
    for jitter in [0.0, 1e-10, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5] {
        for a in 0..k.nrows() {
            k[(a, a)] += jitter - added;
        }
        added = jitter;
        if let Some(c) = k.clone().cholesky() {
            return Some(c.unpack());
        }
    }
    None
}

/// Cholesky factor of the data's K.
fn factor(x: &[Vec<f64>], h: &Hyperparameters) -> Result<DMatrix<f64>, GpError> {
    cholesky_with_jitter(covariance_matrix(x, h, 0.0)).ok_or(GpError::NotPositiveDefinite)
}

impl GaussianProcess {
    /// Conditions on `(x, y)` with given hyperparameters, standardising y.
    pub fn new(x: Vec<Vec<f64>>, y: &[f64], hyper: Hyperparameters) -> Result<Self, GpError> {
        let (mean, scale) = standardisation(y)?;
        Self::with_standardisation(x, y, hyper, mean, scale)
    }

    fn with_standardisation(x: Vec<Vec<f64>>, y: &[f64], hyper: Hyperparameters, y_mean: f64, y_scale: f64) -> Result<Self, GpError> {
        check(&x, y, hyper.length_scales.len() + usize::from(hyper.category_correlation.is_some()))?;
        let ys = DVector::from_iterator(y.len(), y.iter().map(|v| (v - y_mean) / y_scale));
        let l = factor(&x, &hyper)?;
        let alpha = solve_cholesky(&l, &ys);
        let n = y.len() as f64;
        let ln_det: f64 = 2.0 * l.diagonal().iter().map(|d| d.ln()).sum::<f64>();
        let ln_likelihood = -0.5 * ys.dot(&alpha) - 0.5 * ln_det - 0.5 * n * (2.0 * std::f64::consts::PI).ln();
        Ok(Self { x, y: y.to_vec(), y_mean, y_scale, hyper, l, alpha, ln_likelihood })
    }

    /// Fits the hyperparameters by maximum marginal likelihood, then conditions.
    /// `warm` (e.g. the previous iteration's fit) is tried first.
    pub fn fit(
        x: Vec<Vec<f64>>,
        y: &[f64],
        options: FitOptions,
        warm: Option<&Hyperparameters>,
        rng: &mut ChaCha8Rng,
    ) -> Result<Self, GpError> {
        Self::fit_mixed(x, y, false, options, warm, rng)
    }

    /// [`Self::fit`] where, if `categorical`, each point's last coordinate is
    /// its choice of a categorical variable (the exchangeable kernel of
    /// [`super::kernel`], with θ fitted too).
    pub fn fit_mixed(
        x: Vec<Vec<f64>>,
        y: &[f64],
        categorical: bool,
        options: FitOptions,
        warm: Option<&Hyperparameters>,
        rng: &mut ChaCha8Rng,
    ) -> Result<Self, GpError> {
        Self::fit_inner(x, y, None, categorical, options, warm, rng)
    }

    /// [`Self::fit_mixed`] for y = f + g, where g is a Gaussian term of known
    /// covariance `extra` (in y's units², e.g. HΣHᵀ of a regression on a
    /// basis H with coefficients β ~ N(0, Σ)): the hyperparameters maximise
    /// the evidence of y under K + `extra`, so g is integrated out, not
    /// estimated. f has mean zero (a constant belongs in g). The GP returned
    /// is f's alone, conditioned on y.
    pub fn fit_marginal(
        x: Vec<Vec<f64>>,
        y: &[f64],
        extra: &DMatrix<f64>,
        categorical: bool,
        options: FitOptions,
        warm: Option<&Hyperparameters>,
        rng: &mut ChaCha8Rng,
    ) -> Result<Self, GpError> {
        Self::fit_inner(x, y, Some(extra), categorical, options, warm, rng)
    }

    fn fit_inner(
        x: Vec<Vec<f64>>,
        y: &[f64],
        extra: Option<&DMatrix<f64>>,
        categorical: bool,
        options: FitOptions,
        warm: Option<&Hyperparameters>,
        rng: &mut ChaCha8Rng,
    ) -> Result<Self, GpError> {
        let width = x.first().map_or(0, Vec::len);
        check(&x, y, width)?;
        let d = width - usize::from(categorical && width > 0);
        let (mean, scale) = standardisation(y)?;
        // With a regression term its intercept is the mean: f has mean zero.
        let mean = if extra.is_some() { 0.0 } else { mean };
        let ys: Vec<f64> = y.iter().map(|v| (v - mean) / scale).collect();
        let ln_noise_max = options.max_noise_variance.ln();
        let mut objective = NegLnLikelihood::new(&x, &ys, d, categorical, ln_noise_max);
        objective.extra = extra.map(|c| c / (scale * scale));
        let n_hyper = d + 2 + usize::from(categorical);
        let mut starts: Vec<Vec<f64>> = Vec::new();
        starts.push(match warm {
            Some(h) if h.length_scales.len() == d && h.category_correlation.is_some() == categorical => to_unconstrained(h, ln_noise_max),
            _ => to_unconstrained(&Hyperparameters {
                length_scales: vec![0.3; d],
                signal_variance: 1.0,
                noise_variance: 1e-4,
                category_correlation: categorical.then_some(0.5),
            }, ln_noise_max),
        });
        let restarts = if warm.is_some() { options.warm_restarts } else { options.restarts };
        for _ in 0..restarts {
            starts.push((0..n_hyper).map(|_| rng.gen_range(-2.5..2.5)).collect());
        }
        let mut best: Option<(f64, Vec<f64>)> = None;
        for u0 in starts {
            let (cost, u) = objective.minimise(u0, options.max_iters);
            if cost.is_finite() && best.as_ref().is_none_or(|(c, _)| cost < *c) {
                best = Some((cost, u));
            }
        }
        let hyper = match best {
            Some((_, u)) => from_unconstrained(&u, d, ln_noise_max),
            None => return Err(GpError::NotPositiveDefinite),
        };
        Self::with_standardisation(x, y, hyper, mean, scale)
    }

    /// The same GP (hyperparameters and output scaling) conditioned on extra
    /// points too: the "Kriging believer" step of batch proposals.
    pub fn with_extra(&self, x: &[Vec<f64>], y: &[f64]) -> Result<Self, GpError> {
        let mut xs = self.x.clone();
        xs.extend_from_slice(x);
        let mut ys = self.y.clone();
        ys.extend_from_slice(y);
        Self::with_standardisation(xs, &ys, self.hyper.clone(), self.y_mean, self.y_scale)
    }

    /// The same hyperparameters and output scaling conditioned on other data.
    pub fn conditioned(&self, x: Vec<Vec<f64>>, y: &[f64]) -> Result<Self, GpError> {
        Self::with_standardisation(x, y, self.hyper.clone(), self.y_mean, self.y_scale)
    }

    /// Predictive mean and latent variance at `x`.
    pub fn predict(&self, x: &[f64]) -> Prediction {
        let h = &self.hyper;
        let k = DVector::from_iterator(self.x.len(), self.x.iter().map(|xi| h.covariance(x, xi)));
        let mean = k.dot(&self.alpha);
        let v = self.l.solve_lower_triangular(&k).unwrap_or_else(|| DVector::zeros(self.x.len()));
        let variance = (h.signal_variance - v.norm_squared()).max(0.0);
        Prediction { mean: self.y_mean + self.y_scale * mean, variance: self.y_scale * self.y_scale * variance }
    }

    /// Covariances k(x, x_i) with the data, in output units².
    pub fn cross_covariance(&self, x: &[f64]) -> DVector<f64> {
        let s2 = self.y_scale * self.y_scale;
        DVector::from_iterator(self.x.len(), self.x.iter().map(|xi| s2 * self.hyper.covariance(x, xi)))
    }

    /// K⁻¹ v with K the data's covariance (noise included) in output units².
    pub fn solve(&self, v: &DVector<f64>) -> DVector<f64> {
        solve_cholesky(&self.l, v) / (self.y_scale * self.y_scale)
    }

    /// Scale of the outputs the GP was standardised by (their standard deviation), in y's units.
    pub fn output_scale(&self) -> f64 {
        self.y_scale
    }

    pub fn hyperparameters(&self) -> &Hyperparameters {
        &self.hyper
    }

    /// ln p(y | θ) of the standardised data.
    pub fn ln_marginal_likelihood(&self) -> f64 {
        self.ln_likelihood
    }

    /// The data as given.
    pub fn data(&self) -> (&[Vec<f64>], &[f64]) {
        (&self.x, &self.y)
    }

    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
}

fn check(x: &[Vec<f64>], y: &[f64], d: usize) -> Result<(), GpError> {
    if x.is_empty() || y.len() != x.len() {
        return Err(GpError::NoData);
    }
    if let Some((i, p)) = x.iter().enumerate().find(|(_, p)| p.len() != d) {
        return Err(GpError::Dimension(i, p.len(), d));
    }
    if let Some(i) = y.iter().position(|v| !v.is_finite()) {
        return Err(GpError::NotFinite(i));
    }
    Ok(())
}

fn standardisation(y: &[f64]) -> Result<(f64, f64), GpError> {
    if y.is_empty() {
        return Err(GpError::NoData);
    }
    if let Some(i) = y.iter().position(|v| !v.is_finite()) {
        return Err(GpError::NotFinite(i));
    }
    let n = y.len() as f64;
    let mean = y.iter().sum::<f64>() / n;
    let sd = (y.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
    Ok((mean, if sd > 1e-12 * mean.abs().max(1.0) { sd } else { 1.0 }))
}

fn solve_cholesky(l: &DMatrix<f64>, b: &DVector<f64>) -> DVector<f64> {
    let z = l.solve_lower_triangular(b).expect("a Cholesky factor has a non-zero diagonal");
    l.transpose().solve_upper_triangular(&z).expect("a Cholesky factor has a non-zero diagonal")
}

/// K⁻¹ = L⁻ᵀ L⁻¹ from the lower Cholesky factor, using the triangular
/// structure of L⁻¹ (n³/3 flops instead of a general solve and product).
fn inverse_from_cholesky(l: &DMatrix<f64>) -> DMatrix<f64> {
    let n = l.nrows();
    // X = L⁻¹, lower triangular, column by column (column-major access only).
    let mut x = DMatrix::<f64>::zeros(n, n);
    for j in 0..n {
        x[(j, j)] = 1.0;
        for k in j..n {
            let xk = x[(k, j)] / l[(k, k)];
            x[(k, j)] = xk;
            if xk != 0.0 {
                let (lc, mut xc) = (l.column(k), x.column_mut(j));
                for i in k + 1..n {
                    xc[i] -= lc[i] * xk;
                }
            }
        }
    }
    let mut inv = DMatrix::<f64>::zeros(n, n);
    for a in 0..n {
        for b in 0..=a {
            let v: f64 = x.column(a).rows(a, n - a).dot(&x.column(b).rows(a, n - a));
            inv[(a, b)] = v;
            inv[(b, a)] = v;
        }
    }
    inv
}

fn logistic(u: f64) -> f64 {
    1.0 / (1.0 + (-u).exp())
}

fn bounded(u: f64, (lo, hi): (f64, f64)) -> (f64, f64) {
    let s = logistic(u);
    (lo + (hi - lo) * s, (hi - lo) * s * (1.0 - s))
}

fn unbounded(v: f64, (lo, hi): (f64, f64)) -> f64 {
    let s = ((v - lo) / (hi - lo)).clamp(1e-6, 1.0 - 1e-6);
    (s / (1.0 - s)).ln()
}

/// θ, the exchangeable correlation of distinct choices, lies in (0, 0.999):
/// distinct choices may be unrelated but never identical.
const CATEGORY: (f64, f64) = (0.0, 0.999);

fn bounds(i: usize, d: usize, ln_noise_max: f64) -> (f64, f64) {
    if i < d {
        LN_LENGTH
    } else if i == d {
        LN_SIGNAL
    } else if i == d + 1 {
        (LN_NOISE.0, ln_noise_max.clamp(LN_NOISE.0 + 1.0, LN_NOISE.1))
    } else {
        CATEGORY
    }
}

/// The hyperparameters of unconstrained `u` with `d` length scales (and θ last if `u` has d + 3 entries).
fn from_unconstrained(u: &[f64], d: usize, ln_noise_max: f64) -> Hyperparameters {
    let v: Vec<f64> = u.iter().enumerate().map(|(i, &ui)| bounded(ui, bounds(i, d, ln_noise_max)).0).collect();
    Hyperparameters {
        length_scales: v[..d].iter().map(|l| l.exp()).collect(),
        signal_variance: v[d].exp(),
        noise_variance: v[d + 1].exp(),
        category_correlation: v.get(d + 2).copied(),
    }
}

fn to_unconstrained(h: &Hyperparameters, ln_noise_max: f64) -> Vec<f64> {
    let d = h.length_scales.len();
    let mut v: Vec<f64> = h.length_scales.iter().map(|l| l.ln()).collect();
    v.push(h.signal_variance.ln());
    v.push(h.noise_variance.ln());
    v.extend(h.category_correlation);
    v.iter().enumerate().map(|(i, x)| unbounded(*x, bounds(i, d, ln_noise_max))).collect()
}

/// −ln p(y | θ(u)) and its gradient, evaluated together and cached: L-BFGS
/// asks for the cost and the gradient at the same point.
struct NegLnLikelihood<'a> {
    x: &'a [Vec<f64>],
    y: DVector<f64>,
    /// Continuous dimensions (length scales).
    d: usize,
    /// Whether coordinate `d` is a choice (θ is then the last hyperparameter).
    categorical: bool,
    /// ln of the noise variance's upper bound.
    ln_noise_max: f64,
    /// A fixed covariance added to K (standardised units), see [`GaussianProcess::fit_marginal`].
    extra: Option<DMatrix<f64>>,
    /// (x_a,j − x_b,j)² per dimension j, row-major n×n.
    sq_diff: Vec<Vec<f64>>,
    cache: RefCell<Option<(Vec<f64>, f64, Vec<f64>)>>,
}

impl<'a> NegLnLikelihood<'a> {
    fn new(x: &'a [Vec<f64>], y: &[f64], d: usize, categorical: bool, ln_noise_max: f64) -> Self {
        let n = x.len();
        let sq_diff = (0..d)
            .map(|j| (0..n * n).map(|ab| (x[ab / n][j] - x[ab % n][j]).powi(2)).collect())
            .collect();
        Self { x, y: DVector::from_column_slice(y), d, categorical, ln_noise_max, extra: None, sq_diff, cache: RefCell::new(None) }
    }

    /// Cost and gradient at u; +∞ where K cannot be factored.
    fn evaluate(&self, u: &[f64]) -> (f64, Vec<f64>) {
        if let Some((cu, c, g)) = self.cache.borrow().as_ref() {
            if cu.as_slice() == u {
                return (*c, g.clone());
            }
        }
        let result = self.compute(u);
        *self.cache.borrow_mut() = Some((u.to_vec(), result.0, result.1.clone()));
        result
    }

    fn compute(&self, u: &[f64]) -> (f64, Vec<f64>) {
        let (n, d) = (self.x.len(), self.d);
        let h = from_unconstrained(u, d, self.ln_noise_max);
        let theta = h.category_correlation.unwrap_or(1.0);
        let inv_l2: Vec<f64> = h.length_scales.iter().map(|l| 1.0 / (l * l)).collect();
        // ρ(r), the length-scale factor and whether the choices differ, for every
        // pair a > b, computed once for K and ∂K.
        let mut pairs = Vec::with_capacity(n * (n - 1) / 2);
        let mut k = DMatrix::zeros(n, n);
        for a in 0..n {
            k[(a, a)] = h.signal_variance + h.noise_variance;
            for b in 0..a {
                let r = (0..d).map(|j| self.sq_diff[j][a * n + b] * inv_l2[j]).sum::<f64>().sqrt();
                let (rho, factor) = Hyperparameters::correlation_and_factor(r);
                let distinct = self.categorical && self.x[a][d] != self.x[b][d];
                let c = if distinct { theta } else { 1.0 };
                k[(a, b)] = h.signal_variance * c * rho;
                k[(b, a)] = h.signal_variance * c * rho;
                pairs.push((rho, factor, distinct));
            }
        }
        if let Some(c) = &self.extra {
            k += c;
        }
        let Some(l) = cholesky_with_jitter(k) else { return (f64::INFINITY, vec![0.0; u.len()]) };
        let alpha = solve_cholesky(&l, &self.y);
        let ln_det: f64 = 2.0 * l.diagonal().iter().map(|v| v.ln()).sum::<f64>();
        let cost = 0.5 * self.y.dot(&alpha) + 0.5 * ln_det + 0.5 * n as f64 * (2.0 * std::f64::consts::PI).ln();
        // W = α αᵀ − K⁻¹; the gradient is ½ Σ_ab W_ab ∂K_ab/∂θ, summed over a > b twice.
        let k_inv = inverse_from_cholesky(&l);
        let mut g_theta = vec![0.0; u.len()];
        let mut p = 0;
        for a in 0..n {
            let w = alpha[a] * alpha[a] - k_inv[(a, a)];
            g_theta[d] += w * h.signal_variance;
            g_theta[d + 1] += w * h.noise_variance;
            for b in 0..a {
                let w = 2.0 * (alpha[a] * alpha[b] - k_inv[(a, b)]);
                let (rho, factor, distinct) = pairs[p];
                p += 1;
                let c = if distinct { theta } else { 1.0 };
                g_theta[d] += w * h.signal_variance * c * rho;
                if distinct {
                    g_theta[d + 2] += w * h.signal_variance * rho;
                }
                let f = w * h.signal_variance * c * factor;
                let ab = a * n + b;
                for j in 0..d {
                    g_theta[j] += f * self.sq_diff[j][ab] * inv_l2[j];
                }
            }
        }
        // d(−ln p)/du = −½ tr(W ∂K/∂θ) · dθ/du (θ itself, not its log, for the choice correlation)
        let grad = u
            .iter()
            .enumerate()
            .map(|(i, &ui)| -0.5 * g_theta[i] * bounded(ui, bounds(i, d, self.ln_noise_max)).1)
            .collect();
        (cost, grad)
    }

    /// L-BFGS from `u0`; returns the best (cost, u) seen.
    fn minimise(&self, u0: Vec<f64>, max_iters: u64) -> (f64, Vec<f64>) {
        let start = (self.evaluate(&u0).0, u0.clone());
        if !start.0.is_finite() {
            return start;
        }
        let solver = LBFGS::new(MoreThuenteLineSearch::new(), 7);
        let Ok(solver) = solver.with_tolerance_grad(1e-7) else { return start };
        match Executor::new(self, solver).configure(|s| s.param(u0).max_iters(max_iters)).run() {
            Ok(res) => {
                let state = res.state;
                match state.best_param {
                    Some(u) if state.best_cost < start.0 => (state.best_cost, u),
                    _ => start,
                }
            }
            Err(_) => {
                // A failed line search still leaves the cached point, which is no worse than the start.
                match self.cache.borrow().as_ref() {
                    Some((u, c, _)) if *c < start.0 => (*c, u.clone()),
                    _ => start,
                }
            }
        }
    }
}

impl CostFunction for &NegLnLikelihood<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, u: &Vec<f64>) -> Result<f64, Error> {
        Ok(self.evaluate(u).0)
    }
}

impl Gradient for &NegLnLikelihood<'_> {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;
    fn gradient(&self, u: &Vec<f64>) -> Result<Vec<f64>, Error> {
        Ok(self.evaluate(u).1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn grid_1d(n: usize) -> Vec<Vec<f64>> {
        (0..n).map(|i| vec![i as f64 / (n - 1) as f64]).collect()
    }

    #[test]
    fn interpolates_noise_free_data_with_variance_vanishing_at_the_data() {
        let x = grid_1d(8);
        let y: Vec<f64> = x.iter().map(|p| (6.0 * p[0]).sin() + 2.0).collect();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let gp = GaussianProcess::fit(x.clone(), &y, FitOptions::default(), None, &mut rng).unwrap();
        for (p, v) in x.iter().zip(&y) {
            let pr = gp.predict(p);
            assert!((pr.mean - v).abs() < 1e-3, "mean {} vs {v} at {p:?}", pr.mean);
            assert!(pr.std_dev() < 1e-2, "std {} at the data", pr.std_dev());
        }
        // Between and beyond the data the variance grows with the distance.
        let (near, mid, far) = (gp.predict(&[1.0 / 7.0 + 0.01]), gp.predict(&[1.5 / 7.0]), gp.predict(&[1.6]));
        assert!(near.variance < mid.variance && mid.variance < far.variance, "{near:?} {mid:?} {far:?}");
        assert!((gp.predict(&[1.5 / 7.0]).mean - ((6.0 * 1.5 / 7.0f64).sin() + 2.0)).abs() < 0.05);
    }

    /// The analytic gradient of −ln p at `u` against central differences.
    fn assert_gradient_matches(x: &[Vec<f64>], y: &[f64], d: usize, categorical: bool, u: &[f64]) {
        let (m, s) = standardisation(y).unwrap();
        let ys: Vec<f64> = y.iter().map(|v| (v - m) / s).collect();
        let f = NegLnLikelihood::new(x, &ys, d, categorical, 0.0);
        let (_, g) = f.compute(u);
        for i in 0..u.len() {
            let mut up = u.to_vec();
            let mut dn = u.to_vec();
            up[i] += 1e-6;
            dn[i] -= 1e-6;
            let numeric = (f.compute(&up).0 - f.compute(&dn).0) / 2e-6;
            assert!((numeric - g[i]).abs() < 1e-5 * numeric.abs().max(1.0), "∂/∂u{i}: {numeric} vs {}", g[i]);
        }
    }

    #[test]
    fn gradient_of_the_likelihood_matches_finite_differences() {
        let x: Vec<Vec<f64>> = (0..12).map(|i| vec![(i as f64 * 0.37) % 1.0, (i as f64 * 0.61) % 1.0]).collect();
        let y: Vec<f64> = x.iter().map(|p| p[0] * p[0] - (3.0 * p[1]).cos()).collect();
        assert_gradient_matches(&x, &y, 2, false, &[-0.3, 0.4, 0.2, -1.0]);
    }

    #[test]
    fn gradient_with_a_categorical_coordinate_matches_finite_differences() {
        let x: Vec<Vec<f64>> = (0..15).map(|i| vec![(i as f64 * 0.37) % 1.0, (i as f64 * 0.61) % 1.0, (i % 3) as f64]).collect();
        let y: Vec<f64> = x.iter().map(|p| p[0] * p[0] - (3.0 * p[1]).cos() + 0.5 * p[2]).collect();
        assert_gradient_matches(&x, &y, 2, true, &[-0.3, 0.4, 0.2, -1.0, 0.3]);
    }

    #[test]
    fn the_choice_correlation_is_learnt_high_for_shifted_copies_and_low_for_unrelated_functions() {
        // Two choices over x ∈ [0, 1]: the same function shifted (θ near 1), or unrelated ones (θ small).
        let xs: Vec<f64> = (0..10).map(|i| i as f64 / 9.0).collect();
        let data = |g: &dyn Fn(f64, usize) -> f64| -> (Vec<Vec<f64>>, Vec<f64>) {
            let x: Vec<Vec<f64>> = xs.iter().flat_map(|&v| [vec![v, 0.0], vec![v, 1.0]]).collect();
            let y = x.iter().map(|p| g(p[0], p[1] as usize)).collect();
            (x, y)
        };
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let (x, y) = data(&|v, c| (5.0 * v).sin() + 0.1 * c as f64);
        let related = GaussianProcess::fit_mixed(x, &y, true, FitOptions::default(), None, &mut rng).unwrap();
        let (x, y) = data(&|v, c| if c == 0 { (5.0 * v).sin() } else { (9.0 * v + 1.0).cos() * (1.0 - 2.0 * v) });
        let unrelated = GaussianProcess::fit_mixed(x, &y, true, FitOptions::default(), None, &mut rng).unwrap();
        let (t1, t2) = (related.hyperparameters().category_correlation.unwrap(), unrelated.hyperparameters().category_correlation.unwrap());
        assert!(t1 > 0.8 && t2 < 0.5, "θ related {t1}, unrelated {t2}");
        // Prediction for choice 1 at an unseen x borrows from choice 0 when related.
        assert!((related.predict(&[0.5 / 9.0, 1.0]).mean - ((5.0 * 0.5 / 9.0f64).sin() + 0.1)).abs() < 0.05);
    }

    #[test]
    fn recovers_the_length_scale_of_samples_from_a_known_gp() {
        let truth = Hyperparameters { length_scales: vec![0.2], signal_variance: 1.0, noise_variance: 1e-6, category_correlation: None };
        let x = grid_1d(60);
        let l = factor(&x, &truth).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut ratios = Vec::new();
        for _ in 0..5 {
            let z = DVector::from_iterator(x.len(), (0..x.len()).map(|_| {
                // Box–Muller
                let (u1, u2): (f64, f64) = (rng.r#gen::<f64>().max(1e-300), rng.r#gen());
                (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
            }));
            let y: Vec<f64> = (&l * z).iter().copied().collect();
            let gp = GaussianProcess::fit(x.clone(), &y, FitOptions::default(), None, &mut rng).unwrap();
            ratios.push(gp.hyperparameters().length_scales[0] / 0.2);
        }
        for r in &ratios {
            assert!((0.5..2.0).contains(r), "fitted/true length scale {r} (all: {ratios:?})");
        }
    }

    #[test]
    fn triangular_inverse_inverts() {
        let x: Vec<Vec<f64>> = (0..9).map(|i| vec![i as f64 / 8.0, (i as f64 * 0.37) % 1.0]).collect();
        let h = Hyperparameters { length_scales: vec![0.4, 0.6], signal_variance: 1.2, noise_variance: 1e-3, category_correlation: None };
        let k = covariance_matrix(&x, &h, 0.0);
        let inv = inverse_from_cholesky(&factor(&x, &h).unwrap());
        let err = (&k * &inv - DMatrix::<f64>::identity(9, 9)).abs().max();
        assert!(err < 1e-9, "{err}");
    }

    #[test]
    fn believer_points_are_interpolated_without_refitting() {
        let x = grid_1d(5);
        let y: Vec<f64> = x.iter().map(|p| p[0]).collect();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let gp = GaussianProcess::fit(x, &y, FitOptions::default(), None, &mut rng).unwrap();
        let more = gp.with_extra(&[vec![0.33]], &[5.0]).unwrap();
        assert_eq!(more.hyperparameters(), gp.hyperparameters());
        assert!((more.predict(&[0.33]).mean - 5.0).abs() < 0.1);
        assert!((more.predict(&[0.0]).mean - 0.0).abs() < 1e-2, "old data kept");
    }
}
