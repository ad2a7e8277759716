//! Multi-fidelity Gaussian process: the autoregressive co-kriging of
//! Kennedy & O'Hagan (2000) in the recursive form of Le Gratiet & Garnier
//! (2014). Level 0 is the cheapest simulation, the last level the truth:
//!
//!   f_l(x) = ρ_l f̂_{l−1}(x) + δ_l(x),   δ_l ~ GP independent of f̂_{l−1},
//!
//! where f̂_{l−1} is the posterior of the level below. Predictions recurse:
//!   μ_l(x)  = ρ_l μ_{l−1}(x) + μ_δl(x),
//!   σ²_l(x) = ρ_l² σ²_{l−1}(x) + σ²_δl(x),
//! exact for nested designs (every level-l point also run at l − 1) with
//! noise-free data, which is how the optimiser places its points; for a
//! design that is not nested the formula is the usual recursive
//! approximation (the level-(l−1) uncertainty at X_l is ignored).
//!
//! ρ_l and a linear trend of δ_l are the coefficients β of a Bayesian
//! regression on the basis [μ_{l−1}(x), 1, x] with a Gaussian prior
//! (universal co-kriging with an informative prior, Le Gratiet 2013): δ_l's
//! hyperparameters maximise the evidence with β integrated out
//! ([`GaussianProcess::fit_marginal`]), β is then its posterior mean, and the
//! prediction carries β's posterior covariance. From the first truth point
//! on the model is proper: with fewer truth points than coefficients it
//! says how little it knows about ρ instead of fitting one (a likelihood
//! over ρ from two truth points gave ρ anywhere in −1.4 … 18.7 on
//! Forrester's pair, where the truth is 2), and with many it is the
//! generalised least-squares fit. With a categorical variable (the damper
//! type) each choice has its own ρ ([`Basis`]). The levels below the truth
//! interpolate their data. With one level this is a plain GP.
//!
//!   μ_l(x)  = h(x)ᵀβ̂ + μ_δl(x),
//!   σ²_l(x) = E[ρ²] σ²_{l−1}(x) + σ²_δl(x) + uᵀA⁻¹u   (see [`Regression`]).

use rand_chacha::ChaCha8Rng;

use nalgebra::{DMatrix, DVector};

use super::gp::{FitOptions, GaussianProcess, GpError, Hyperparameters, Prediction};

/// Noise-variance bound of the levels below the truth (standardised outputs).
const CHEAP_NOISE_VARIANCE: f64 = 1e-6;

/// One level's data: surrogate inputs and outputs.
#[derive(Debug, Clone, Default)]
pub struct LevelData {
    pub x: Vec<Vec<f64>>,
    pub y: Vec<f64>,
}

#[derive(Debug, Clone)]
struct Level {
    data: LevelData,
    /// GP of f_0 (level 0) or of δ_l.
    gp: GaussianProcess,
    /// Levels above the first: the posterior of [ρ…, trend] (`None`: level 0).
    regression: Option<Regression>,
}

/// The fitted chain of levels.
#[derive(Debug, Clone)]
pub struct MultiFidelityGp {
    levels: Vec<Level>,
}

impl MultiFidelityGp {
    /// Fits every level in turn. `data` lists the levels cheapest first; each
    /// needs at least one point. With `choices` > 0 each point's last
    /// coordinate is its choice of a categorical variable, (k + ½)/choices,
    /// and each choice has its own ρ. `warm[l]` seeds level l's hyperparameter fit.
    pub fn fit(
        data: Vec<LevelData>,
        choices: usize,
        options: FitOptions,
        warm: &[Option<Hyperparameters>],
        rng: &mut ChaCha8Rng,
    ) -> Result<Self, GpError> {
        let categorical = choices > 0;
        let mut levels: Vec<Level> = Vec::with_capacity(data.len());
        let top = data.len().saturating_sub(1);
        for (l, d) in data.into_iter().enumerate() {
            let warm_l = warm.get(l).and_then(Option::as_ref);
            // The levels below the truth interpolate their data (σ_n ≤ 1e-3 of
            // their spread): the recursion takes them as known at the points
            // above, and a noise-fitted cheap level would leave its noise in
            // the truth's variance at the truth's own data.
            let options = if l < top { FitOptions { max_noise_variance: options.max_noise_variance.min(CHEAP_NOISE_VARIANCE), ..options } } else { options };
            let level = if l == 0 {
                let gp = GaussianProcess::fit_mixed(d.x.clone(), &d.y, categorical, options, warm_l, rng)?;
                Level { data: d, gp, regression: None }
            } else {
                let below = Self { levels: levels.clone() };
                let n_cont = d.x.first().map_or(0, |x| x.len() - usize::from(categorical));
                let m: Vec<f64> = d.x.iter().map(|x| below.predict(x).mean).collect();
                let spec = Basis { n_cont, choices };
                let prior = Prior::new(&d.y, &m, spec, below.output_scale());
                let basis = spec.matrix(&d.x, &m);
                // δ's hyperparameters maximise the evidence with β integrated
                // out (y − Hb ~ N(0, K_δ + HΣHᵀ)), so a ρ the data cannot
                // pin down is neither fixed at a guess nor fitted to noise;
                // then β's posterior follows under that δ.
                let prior_residual = residuals(&d.y, &basis, &prior.mean);
                let extra = &basis * DMatrix::from_diagonal(&prior.variance) * basis.transpose();
                let gp0 = GaussianProcess::fit_marginal(d.x.clone(), &prior_residual, &extra, categorical, options, warm_l, rng)?;
                let (regression, gp) = Regression::fit(prior, spec, basis, &gp0, &d)?;
                Level { data: d, gp, regression: Some(regression) }
            };
            levels.push(level);
        }
        if levels.is_empty() {
            return Err(GpError::NoData);
        }
        Ok(Self { levels })
    }

    /// A one-level chain: the GP itself.
    pub fn single(gp: GaussianProcess) -> Self {
        let (x, y) = gp.data();
        let data = LevelData { x: x.to_vec(), y: y.to_vec() };
        Self { levels: vec![Level { data, gp, regression: None }] }
    }

    pub fn n_levels(&self) -> usize {
        self.levels.len()
    }

    /// ρ_1 … ρ_top (with a categorical variable, the mean over its choices).
    pub fn rho(&self) -> Vec<f64> {
        self.levels.iter().skip(1).map(|l| l.regression.as_ref().map_or(1.0, Regression::mean_rho)).collect()
    }

    pub fn hyperparameters(&self, level: usize) -> &Hyperparameters {
        self.levels[level].gp.hyperparameters()
    }

    /// The truth level's prediction.
    pub fn predict(&self, x: &[f64]) -> Prediction {
        self.predict_level(x, self.levels.len() - 1)
    }

    /// Mean and variance of level `level` at x.
    pub fn predict_level(&self, x: &[f64], level: usize) -> Prediction {
        let mut p = self.levels[0].gp.predict(x);
        for lv in &self.levels[1..=level] {
            let d = lv.gp.predict(x);
            let r = lv.regression.as_ref().expect("a level above the first has its regression");
            let h = r.spec.row(x, p.mean);
            let k = r.spec.rho_index(x);
            let (rho, rho_var) = (r.beta[k], r.covariance[(k, k)]);
            // E[ρ²] σ²_{l−1}: ρ's own uncertainty times the level below's.
            p = Prediction { mean: h.dot(&r.beta) + d.mean, variance: (rho * rho + rho_var) * p.variance + d.variance + r.variance(&lv.gp, x, &h) };
        }
        p
    }

    /// Standard deviation of level `level`'s data (1 where it does not vary).
    pub fn spread(&self, level: usize) -> f64 {
        let sd = population_sd(&self.levels[level].data.y);
        if sd > 0.0 { sd } else { 1.0 }
    }

    /// Scale of the truth level's data, for floors of predictive deviations.
    pub fn output_scale(&self) -> f64 {
        let top = &self.levels[self.levels.len() - 1];
        let rho = top.regression.as_ref().map_or(1.0, Regression::mean_rho);
        top.gp.output_scale().max(self.levels[0].gp.output_scale() * rho.abs())
    }

    /// The same model (hyperparameters, ρ) conditioned on extra points at
    /// `level` too: the Kriging believer of batch proposals. Levels above are
    /// reconditioned, their residuals depending on the level below.
    pub fn with_extra(&self, level: usize, x: &[Vec<f64>], y: &[f64]) -> Result<Self, GpError> {
        let mut levels = self.levels.clone();
        levels[level].data.x.extend_from_slice(x);
        levels[level].data.y.extend_from_slice(y);
        for l in level..levels.len() {
            if l == 0 {
                levels[0].gp = levels[0].gp.conditioned(levels[0].data.x.clone(), &levels[0].data.y)?;
                continue;
            }
            let below = Self { levels: levels[..l].to_vec() };
            let lv = &levels[l];
            let m: Vec<f64> = lv.data.x.iter().map(|x| below.predict(x).mean).collect();
            let regression = lv.regression.as_ref().expect("a level above the first has its regression");
            let basis = regression.spec.matrix(&lv.data.x, &m);
            // K depends on the points only: condition on them first.
            let gp = lv.gp.conditioned(lv.data.x.clone(), &lv.data.y)?;
            let (regression, gp) = Regression::fit(regression.prior.clone(), regression.spec, basis, &gp, &lv.data)?;
            let lv = &mut levels[l];
            lv.gp = gp;
            lv.regression = Some(regression);
        }
        Ok(Self { levels })
    }
}

/// The prior of β = [ρ (one per choice), β₀, β₁ … β_d] of a level above the first, in the
/// level's own output units. The levels simulate the same quantity, so ρ is
/// about 1 (ρ ~ N(1, 1)); the intercept is centred on the mean of y − μ_{l−1}
/// with a deviation of 10 S, practically flat; each slope over the unit box
/// has a deviation of 2 S, where S is the spread of the level's data. With
/// fewer points than coefficients the posterior is proper and the truth's
/// predictive variance carries what the data leave open about ρ and the trend.
#[derive(Debug, Clone)]
struct Prior {
    mean: DVector<f64>,
    /// Diagonal of the prior covariance.
    variance: DVector<f64>,
}

impl Prior {
    fn new(y: &[f64], m: &[f64], spec: Basis, below_scale: f64) -> Self {
        let n = y.len() as f64;
        let spread = population_sd(y);
        let scale = if spread > 0.0 { spread } else if below_scale > 0.0 { below_scale } else { 1.0 };
        let offset = y.iter().zip(m).map(|(y, m)| y - m).sum::<f64>() / n;
        let r = spec.n_rho();
        let mean = DVector::from_fn(spec.width(), |j, _| if j < r { 1.0 } else if j == r { offset } else { 0.0 });
        let variance = DVector::from_fn(spec.width(), |j, _| if j < r { 1.0 } else if j == r { (10.0 * scale).powi(2) } else { (2.0 * scale).powi(2) });
        Self { mean, variance }
    }

    /// β's posterior given Hᵀ K⁻¹ H and Hᵀ K⁻¹ y: (mean, covariance).
    fn posterior(&self, hkh: DMatrix<f64>, hky: DVector<f64>) -> Result<(DVector<f64>, DMatrix<f64>), GpError> {
        let precision = hkh + DMatrix::from_diagonal(&self.variance.map(|v| 1.0 / v));
        let rhs = hky + self.mean.component_div(&self.variance);
        let chol = precision.cholesky().ok_or(GpError::NotPositiveDefinite)?;
        Ok((chol.solve(&rhs), chol.inverse()))
    }
}

/// The Bayesian regression part of a level above the first (universal
/// co-kriging with an informative prior, Le Gratiet 2013, SIAM/ASA J. UQ 1:
/// 244–269): y_l(x) = h(x)ᵀβ + δ(x), h(x) = [μ_{l−1}(x), 1, x₁ … x_d],
/// β ~ N(b, Σ) and δ the level's GP. Given δ's hyperparameters,
///   β | y ~ N(β̂, A⁻¹),  A = Σ⁻¹ + HᵀK⁻¹H,  β̂ = A⁻¹(Σ⁻¹b + HᵀK⁻¹y),
/// and the prediction adds uᵀA⁻¹u, u = h(x) − HᵀK⁻¹k(x), to δ's variance:
/// β's uncertainty where the data have not pinned it down.
#[derive(Debug, Clone)]
struct Regression {
    prior: Prior,
    spec: Basis,
    /// H at the level's data, n × p.
    basis: DMatrix<f64>,
    beta: DVector<f64>,
    /// A⁻¹.
    covariance: DMatrix<f64>,
}

impl Regression {
    /// β's posterior under `gp`'s covariance (its hyperparameters and data
    /// points; its outputs do not enter), and δ's GP: `gp` conditioned on
    /// the residuals y − Hβ̂ of `data`.
    fn fit(prior: Prior, spec: Basis, basis: DMatrix<f64>, gp: &GaussianProcess, data: &LevelData) -> Result<(Self, GaussianProcess), GpError> {
        let k_inv_h = DMatrix::from_columns(&(0..basis.ncols()).map(|j| gp.solve(&basis.column(j).into_owned())).collect::<Vec<_>>());
        let k_inv_y = gp.solve(&DVector::from_column_slice(&data.y));
        let (beta, covariance) = prior.posterior(basis.transpose() * &k_inv_h, basis.transpose() * k_inv_y)?;
        let delta = gp.conditioned(data.x.clone(), &residuals(&data.y, &basis, &beta))?;
        Ok((Self { prior, spec, basis, beta, covariance }, delta))
    }

    /// uᵀA⁻¹u at x with basis row `h`.
    fn variance(&self, gp: &GaussianProcess, x: &[f64], h: &DVector<f64>) -> f64 {
        let w = gp.solve(&gp.cross_covariance(x));
        let u = h - self.basis.transpose() * w;
        (u.transpose() * &self.covariance * &u)[(0, 0)].max(0.0)
    }

    fn mean_rho(&self) -> f64 {
        let r = self.spec.n_rho();
        self.beta.rows(0, r).sum() / r as f64
    }
}

/// The regression basis h(x) = [ρ's column(s), 1, x₁ … x_d]. Without a
/// categorical variable one column μ_{l−1}(x); with m choices m columns, the
/// one of x's choice holding μ_{l−1}(x) and the others 0: each choice (damper
/// type) relates the cheap level to the truth by its own ρ, each with the
/// prior N(1, 1), so a choice whose truth has not run keeps ρ's prior.
#[derive(Debug, Clone, Copy)]
struct Basis {
    n_cont: usize,
    choices: usize,
}

impl Basis {
    fn n_rho(&self) -> usize {
        self.choices.max(1)
    }

    fn width(&self) -> usize {
        self.n_rho() + 1 + self.n_cont
    }

    /// The column of x's ρ.
    fn rho_index(&self, x: &[f64]) -> usize {
        if self.choices == 0 { 0 } else { ((x[self.n_cont] * self.choices as f64).floor() as usize).min(self.choices - 1) }
    }

    fn row(&self, x: &[f64], below_mean: f64) -> DVector<f64> {
        let (r, k) = (self.n_rho(), self.rho_index(x));
        DVector::from_fn(self.width(), |j, _| if j < r { if j == k { below_mean } else { 0.0 } } else if j == r { 1.0 } else { x[j - r - 1] })
    }

    fn matrix(&self, x: &[Vec<f64>], m: &[f64]) -> DMatrix<f64> {
        let mut h = DMatrix::zeros(x.len(), self.width());
        for (i, (x, m)) in x.iter().zip(m).enumerate() {
            h.set_row(i, &self.row(x, *m).transpose());
        }
        h
    }
}

/// Standard deviation of `y` about its mean, over n (0 for none).
fn population_sd(y: &[f64]) -> f64 {
    let n = y.len().max(1) as f64;
    let mean = y.iter().sum::<f64>() / n;
    (y.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt()
}

/// y − Hβ.
fn residuals(y: &[f64], basis: &DMatrix<f64>, beta: &DVector<f64>) -> Vec<f64> {
    let fitted = basis * beta;
    y.iter().zip(fitted.iter()).map(|(y, f)| y - f).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn forrester(x: f64) -> f64 {
        (6.0 * x - 2.0).powi(2) * (12.0 * x - 4.0).sin()
    }

    #[test]
    fn recovers_a_known_linear_transform_between_the_levels() {
        // Low = a·high + b exactly: then high = (1/a)·low − b/a, so ρ = 1/a and δ is a constant.
        let (a, b) = (0.5, -3.0);
        let xl: Vec<Vec<f64>> = (0..21).map(|i| vec![i as f64 / 20.0]).collect();
        let xh: Vec<Vec<f64>> = [0.0, 0.3, 0.6, 0.9, 1.0].iter().map(|v| vec![*v]).collect();
        let low = LevelData { y: xl.iter().map(|x| a * forrester(x[0]) + b).collect(), x: xl };
        let high = LevelData { y: xh.iter().map(|x| forrester(x[0])).collect(), x: xh };
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mf = MultiFidelityGp::fit(vec![low, high], 0, FitOptions::default(), &[], &mut rng).unwrap();
        let rho = mf.rho()[0];
        assert!((rho - 1.0 / a).abs() < 0.02 * (1.0 / a), "ρ = {rho}, expected {}", 1.0 / a);
        // The truth predicted between the five high points, from the 21 low
        // ones, within 0.7 % of its range (−6 … 16).
        for i in 0..40 {
            let x = i as f64 / 39.0;
            let p = mf.predict(&[x]);
            assert!((p.mean - forrester(x)).abs() < 0.15, "at {x}: {} vs {}", p.mean, forrester(x));
        }
        // A single-level GP on the five high points alone cannot do that: the test can fail.
        let alone = GaussianProcess::fit(mf.levels[1].data.x.clone(), &mf.levels[1].data.y, FitOptions::default(), None, &mut rng).unwrap();
        let worst = (0..40).map(|i| i as f64 / 39.0).map(|x| (alone.predict(&[x]).mean - forrester(x)).abs()).fold(0.0, f64::max);
        assert!(worst > 1.0, "{worst}");
    }

    #[test]
    fn with_too_few_truth_points_for_rho_and_the_trend_the_truth_stays_within_its_band() {
        // Forrester's pair, 7 cheap points and only 2 truth points: ρ = 2 and
        // the trend −20x + 20 cannot both be read from two points. The model
        // must say so: the truth within 3σ of the prediction everywhere.
        // (A ρ fitted by likelihood instead gave anything from −1.4 to 18.7
        // with a confident band.) Three designs of the two truth points.
        let low_of = |x: f64| 0.5 * forrester(x) + 10.0 * (x - 0.5) - 5.0;
        let xl: Vec<Vec<f64>> = (0..7).map(|i| vec![i as f64 / 6.0]).collect();
        for (k, pair) in [[1.0 / 6.0, 4.0 / 6.0], [0.0, 0.5], [2.0 / 6.0, 1.0]].iter().enumerate() {
            let low = LevelData { y: xl.iter().map(|x| low_of(x[0])).collect(), x: xl.clone() };
            let xh: Vec<Vec<f64>> = pair.iter().map(|v| vec![*v]).collect();
            let high = LevelData { y: xh.iter().map(|x| forrester(x[0])).collect(), x: xh.clone() };
            let mut rng = ChaCha8Rng::seed_from_u64(k as u64);
            let mf = MultiFidelityGp::fit(vec![low, high], 0, FitOptions::default(), &[], &mut rng).unwrap();
            let rho = mf.rho()[0];
            assert!(rho.is_finite() && (rho - 1.0).abs() < 1.5, "design {k}: ρ = {rho}");
            for i in 0..=40 {
                let x = i as f64 / 40.0;
                let p = mf.predict(&[x]);
                let z = (p.mean - forrester(x)).abs() / p.std_dev().max(1e-9);
                assert!(z < 3.0, "design {k} at {x}: truth {} vs {} ± {}", forrester(x), p.mean, p.std_dev());
            }
            // At its own (nested) data the truth is known, to 0.15 % of its range (−6 … 16).
            for x in &xh {
                let p = mf.predict(x);
                assert!((p.mean - forrester(x[0])).abs() < 1e-3 && p.std_dev() < 0.03, "design {k} at {x:?}: {p:?}");
            }
        }
    }

    #[test]
    fn each_choice_relates_the_levels_by_its_own_rho() {
        // Two choices (coordinate 1 at ¼ and ¾): the truth is 2 × the cheap
        // level under the first and 0.5 × under the second, f_L = sin 4u + u.
        let low_of = |u: f64| (4.0 * u).sin() + u;
        let truth = |u: f64, c: usize| if c == 0 { 2.0 * low_of(u) } else { 0.5 * low_of(u) };
        let at = |u: f64, c: usize| vec![u, (c as f64 + 0.5) / 2.0];
        let xl: Vec<Vec<f64>> = (0..2).flat_map(|c| (0..9).map(move |i| at(i as f64 / 8.0, c))).collect();
        let xh: Vec<Vec<f64>> = (0..2).flat_map(|c| [0.0, 0.35, 0.7, 1.0].into_iter().map(move |u| at(u, c))).collect();
        let c_of = |x: &[f64]| usize::from(x[1] > 0.5);
        let low = LevelData { y: xl.iter().map(|x| low_of(x[0])).collect(), x: xl };
        let high = LevelData { y: xh.iter().map(|x| truth(x[0], c_of(x))).collect(), x: xh };
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mf = MultiFidelityGp::fit(vec![low, high], 2, FitOptions::default(), &[], &mut rng).unwrap();
        let beta = &mf.levels[1].regression.as_ref().unwrap().beta;
        assert!((beta[0] - 2.0).abs() < 0.1 && (beta[1] - 0.5).abs() < 0.1, "ρ per choice: {} and {}", beta[0], beta[1]);
        for c in 0..2 {
            for i in 0..=20 {
                let u = i as f64 / 20.0;
                let p = mf.predict(&at(u, c));
                assert!((p.mean - truth(u, c)).abs() < 0.05, "choice {c} at {u}: {} vs {}", p.mean, truth(u, c));
            }
        }
    }
}
