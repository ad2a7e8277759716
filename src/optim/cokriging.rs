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
//! noise-free data, which is how the optimiser places its initial design;
//! later points need not be nested, and the formula is then the usual
//! recursive approximation (the level-(l−1) uncertainty at X_l is ignored).
//!
//! ρ_l maximises the profile likelihood of the residuals y_l − ρ μ_{l−1}(X_l)
//! (golden section about the least-squares slope), with δ_l's
//! hyperparameters fitted by [`GaussianProcess::fit_mixed`] at the slope and
//! again at the chosen ρ_l. With one level this is a plain GP.

use rand_chacha::ChaCha8Rng;

use super::gp::{FitOptions, GaussianProcess, GpError, Hyperparameters, Prediction};

/// One level's data: surrogate inputs and outputs.
#[derive(Debug, Clone, Default)]
pub struct LevelData {
    pub x: Vec<Vec<f64>>,
    pub y: Vec<f64>,
}

#[derive(Debug, Clone)]
struct Level {
    data: LevelData,
    /// ρ_l (1 for level 0, unused).
    rho: f64,
    /// GP of f_0 (level 0) or of δ_l less its trend.
    gp: GaussianProcess,
    /// δ_l's linear trend β₀ + Σ β_j x_j over the continuous inputs (empty: none).
    trend: Vec<f64>,
}

impl Level {
    fn trend_at(&self, x: &[f64]) -> f64 {
        linear_trend(&self.trend, x)
    }
}

/// β₀ + Σ β_j x_j (0 without coefficients); a categorical coordinate after the continuous ones is not reached.
fn linear_trend(beta: &[f64], x: &[f64]) -> f64 {
    match beta.split_first() {
        Some((b0, b)) => b0 + b.iter().zip(x).map(|(b, x)| b * x).sum::<f64>(),
        None => 0.0,
    }
}

/// The fitted chain of levels.
#[derive(Debug, Clone)]
pub struct MultiFidelityGp {
    levels: Vec<Level>,
}

impl MultiFidelityGp {
    /// Fits every level in turn. `data` lists the levels cheapest first; each
    /// needs at least one point. `warm[l]` seeds level l's hyperparameter fit.
    pub fn fit(
        data: Vec<LevelData>,
        categorical: bool,
        options: FitOptions,
        warm: &[Option<Hyperparameters>],
        rng: &mut ChaCha8Rng,
    ) -> Result<Self, GpError> {
        let mut levels: Vec<Level> = Vec::with_capacity(data.len());
        for (l, d) in data.into_iter().enumerate() {
            let warm_l = warm.get(l).and_then(Option::as_ref);
            let level = if l == 0 {
                let gp = GaussianProcess::fit_mixed(d.x.clone(), &d.y, categorical, options, warm_l, rng)?;
                Level { data: d, rho: 1.0, gp, trend: Vec::new() }
            } else {
                let below = Self { levels: levels.clone() };
                let m: Vec<f64> = d.x.iter().map(|x| below.predict(x).mean).collect();
                let n_cont = d.x.first().map_or(0, |x| x.len() - usize::from(categorical));
                if let Some(beta) = (d.y.len() > n_cont + 2).then(|| trend_regression(&d, &m, n_cont)).flatten() {
                    // Enough points: ρ and a linear trend of δ by least squares on
                    // [μ_{l−1}(x), 1, x] (universal co-kriging, Le Gratiet 2013),
                    // so a cheap level off by a slope and an offset is recognised
                    // from a handful of truth points; δ's GP models what is left.
                    let rho = beta[0];
                    let trend = beta[1..].to_vec();
                    let r: Vec<f64> = d.y.iter().zip(&m).zip(&d.x).map(|((y, m), x)| y - rho * m - linear_trend(&trend, x)).collect();
                    let gp = GaussianProcess::fit_mixed(d.x.clone(), &r, categorical, options, warm_l, rng)?;
                    Level { data: d, rho, gp, trend }
                } else {
                    let rho0 = least_squares_slope(&m, &d.y);
                    let fit_at = |rho: f64, warm: Option<&Hyperparameters>, options: FitOptions, rng: &mut ChaCha8Rng| {
                        let r: Vec<f64> = d.y.iter().zip(&m).map(|(y, m)| y - rho * m).collect();
                        GaussianProcess::fit_mixed(d.x.clone(), &r, categorical, options, warm, rng)
                    };
                    // Too few points for a trend: ρ by the likelihood of a full δ
                    // fit at each of 13 values about the least-squares slope, then
                    // refined by the profile likelihood under the best fit's
                    // hyperparameters.
                    let w = 4.0 * rho0.abs().max(1.0);
                    let mut best: Option<(f64, f64, GaussianProcess)> = None;
                    let mut warm = warm_l.cloned();
                    for i in 0..=12 {
                        let rho = rho0 - w + 2.0 * w * i as f64 / 12.0;
                        let quick = FitOptions { restarts: options.restarts.min(2), warm_restarts: 1, ..options };
                        let Ok(gp) = fit_at(rho, warm.as_ref(), quick, rng) else { continue };
                        let score = gp.ln_marginal_likelihood() - d.y.len() as f64 * gp.output_scale().ln();
                        warm = Some(gp.hyperparameters().clone());
                        if best.as_ref().is_none_or(|b| score > b.0) {
                            best = Some((score, rho, gp));
                        }
                    }
                    let (_, rho_grid, gp_grid) = best.ok_or(GpError::NotPositiveDefinite)?;
                    let hyper = gp_grid.hyperparameters().clone();
                    let rho = profile_rho(&d, &m, &hyper, rho_grid, w / 6.0);
                    let gp = if rho == rho_grid { gp_grid } else { fit_at(rho, Some(&hyper), options, rng)? };
                    Level { data: d, rho, gp, trend: Vec::new() }
                }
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
        Self { levels: vec![Level { data, rho: 1.0, gp, trend: Vec::new() }] }
    }

    pub fn n_levels(&self) -> usize {
        self.levels.len()
    }

    /// ρ_1 … ρ_top.
    pub fn rho(&self) -> Vec<f64> {
        self.levels.iter().skip(1).map(|l| l.rho).collect()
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
            p = Prediction { mean: lv.rho * p.mean + d.mean + lv.trend_at(x), variance: lv.rho * lv.rho * p.variance + d.variance };
        }
        p
    }

    /// corr(f_level(x), f_top(x)) under the model, in [0, 1]: how much an
    /// evaluation at `level` tells about the truth at x (Huang et al. 2006).
    pub fn correlation(&self, x: &[f64], level: usize) -> f64 {
        let top = self.levels.len() - 1;
        if level >= top {
            return 1.0;
        }
        let low = self.predict_level(x, level);
        let truth = self.predict(x);
        let gain: f64 = self.levels[level + 1..].iter().map(|l| l.rho).product();
        if truth.variance <= 0.0 {
            return 0.0;
        }
        (gain.abs() * low.variance.max(0.0).sqrt() / truth.variance.sqrt()).clamp(0.0, 1.0)
    }

    /// Standard deviation of level `level`'s data (1 where it does not vary).
    pub fn spread(&self, level: usize) -> f64 {
        let y = &self.levels[level].data.y;
        let n = y.len().max(1) as f64;
        let mean = y.iter().sum::<f64>() / n;
        let sd = (y.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
        if sd > 0.0 { sd } else { 1.0 }
    }

    /// Scale of the truth level's data, for floors of predictive deviations.
    pub fn output_scale(&self) -> f64 {
        let top = &self.levels[self.levels.len() - 1];
        top.gp.output_scale().max(self.levels[0].gp.output_scale() * top.rho.abs())
    }

    /// The same model (hyperparameters, ρ) conditioned on extra points at
    /// `level` too: the Kriging believer of batch proposals. Levels above are
    /// reconditioned, their residuals depending on the level below.
    pub fn with_extra(&self, level: usize, x: &[Vec<f64>], y: &[f64]) -> Result<Self, GpError> {
        let mut levels = self.levels.clone();
        levels[level].data.x.extend_from_slice(x);
        levels[level].data.y.extend_from_slice(y);
        for l in level..levels.len() {
            let residual: Vec<f64> = if l == 0 {
                levels[0].data.y.clone()
            } else {
                let below = Self { levels: levels[..l].to_vec() };
                let lv = &levels[l];
                lv.data.y.iter().zip(&lv.data.x).map(|(y, x)| y - lv.rho * below.predict(x).mean - lv.trend_at(x)).collect()
            };
            let gp = levels[l].gp.conditioned(levels[l].data.x.clone(), &residual)?;
            levels[l].gp = gp;
        }
        Ok(Self { levels })
    }
}

/// Least-squares [ρ, β₀, β₁ … β_d] of y ≈ ρ m + β₀ + Σ β_j x_j; `None` if
/// the basis is rank-deficient (e.g. the truth points on a line).
fn trend_regression(d: &LevelData, m: &[f64], n_cont: usize) -> Option<Vec<f64>> {
    let n = d.y.len();
    let p = n_cont + 2;
    let h = nalgebra::DMatrix::from_fn(n, p, |i, j| match j {
        0 => m[i],
        1 => 1.0,
        _ => d.x[i][j - 2],
    });
    let svd = h.clone().svd(true, true);
    let s = &svd.singular_values;
    if s.min() <= 1e-9 * s.max() {
        return None;
    }
    let beta = svd.solve(&nalgebra::DVector::from_column_slice(&d.y), 1e-12).ok()?;
    Some(beta.iter().copied().collect())
}

/// Slope of the least-squares line of y on m; 1 where m does not vary.
fn least_squares_slope(m: &[f64], y: &[f64]) -> f64 {
    let n = m.len() as f64;
    if m.len() < 2 {
        return 1.0;
    }
    let (mm, my) = (m.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxx: f64 = m.iter().map(|v| (v - mm).powi(2)).sum();
    let sxy: f64 = m.iter().zip(y).map(|(a, b)| (a - mm) * (b - my)).sum();
    if sxx > 1e-12 * (1.0 + mm * mm) * n { sxy / sxx } else { 1.0 }
}

/// ρ maximising the likelihood of y − ρ m under δ's hyperparameters, by
/// golden section on [ρ0 − w, ρ0 + w]. The likelihood includes the Jacobian
/// −n ln s of the residuals' standardisation, so different ρ are compared in
/// the same units.
fn profile_rho(d: &LevelData, m: &[f64], hyper: &Hyperparameters, rho0: f64, w: f64) -> f64 {
    let score = |rho: f64| -> f64 {
        let r: Vec<f64> = d.y.iter().zip(m).map(|(y, m)| y - rho * m).collect();
        match GaussianProcess::new(d.x.clone(), &r, hyper.clone()) {
            Ok(gp) => gp.ln_marginal_likelihood() - r.len() as f64 * gp.output_scale().ln(),
            Err(_) => f64::NEG_INFINITY,
        }
    };
    let (mut a, mut b) = (rho0 - w, rho0 + w);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut e) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fe) = (score(c), score(e));
    for _ in 0..30 {
        if fc > fe {
            b = e;
            e = c;
            fe = fc;
            c = b - g * (b - a);
            fc = score(c);
        } else {
            a = c;
            c = e;
            fc = fe;
            e = a + g * (b - a);
            fe = score(e);
        }
    }
    let best = 0.5 * (a + b);
    if score(best) > score(rho0) { best } else { rho0 }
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
        let mf = MultiFidelityGp::fit(vec![low, high], false, FitOptions::default(), &[], &mut rng).unwrap();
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
    fn correlation_falls_where_the_cheap_level_is_already_known() {
        let xl: Vec<Vec<f64>> = (0..6).map(|i| vec![i as f64 / 5.0]).collect();
        let xh = vec![vec![0.0], vec![0.4], vec![1.0]];
        let f = |x: f64| (4.0 * x).sin();
        let low = LevelData { y: xl.iter().map(|x| f(x[0]) + 0.2 * x[0]).collect(), x: xl };
        let high = LevelData { y: xh.iter().map(|x| f(x[0])).collect(), x: xh };
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mf = MultiFidelityGp::fit(vec![low, high], false, FitOptions::default(), &[], &mut rng).unwrap();
        assert_eq!(mf.correlation(&[0.5], 1), 1.0);
        let (at_data, between) = (mf.correlation(&[0.6], 0), mf.correlation(&[0.7], 0));
        assert!(at_data < between, "{at_data} vs {between}");
        // The believer at a new low point makes the low level known there.
        let more = mf.with_extra(0, &[vec![0.7]], &[mf.predict_level(&[0.7], 0).mean]).unwrap();
        assert!(more.correlation(&[0.7], 0) < 0.5 * between, "{}", more.correlation(&[0.7], 0));
        assert!((more.predict(&[0.7]).mean - mf.predict(&[0.7]).mean).abs() < 1e-3 * mf.output_scale());
    }
}
