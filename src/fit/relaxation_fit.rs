//! Stable, passive rational fit of complex stiffness data (eqs. 77–78) by a
//! non-negative sum of relaxation terms on a fixed, log-spaced pole grid:
//!
//! `K(s) = k₀ + Σ_j k_j s/(s + p_j)`, p_j > 0, k_j ≥ 0.
//!
//! Every pole −p_j lies in the open left half-plane (stable), and
//! `Im K(iω) = Σ k_j ω p_j/(p_j² + ω²) ≥ 0` for every ω > 0 (passive: the
//! O-ring never gives energy back) — both by construction. The moduli come
//! from a convex QP solved with Clarabel: least squares on the relative
//! complex error, `x ≥ 0`, scaled to O(1).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus};
use serde::Serialize;
use thiserror::Error;

use super::oring_data::OringData;

#[derive(Debug, Error, PartialEq)]
pub enum FitError {
    #[error("the QP solver stopped with status {0:?}")]
    Solver(String),
    #[error("{0}")]
    Input(String),
}

/// A fitted model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RelaxationModel {
    /// Relaxation rates p_j, rad/s (poles at −p_j).
    pub rates: Vec<f64>,
    /// Moduli k_j ≥ 0, N/m.
    pub moduli: Vec<f64>,
    /// Static stiffness k₀ ≥ 0, N/m.
    pub static_stiffness: f64,
}

/// Fit quality.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FitReport {
    pub terms: usize,
    /// Terms of the pole grid dropped because their modulus was negligible
    /// (below [`PRUNE_RELATIVE`] × K(∞)): each would add two fast states per
    /// direction to a drop and change K(iω) by less than that fraction.
    pub pruned_terms: usize,
    /// Max and RMS relative error of K(iω) over the data.
    pub max_relative_error: f64,
    pub rms_relative_error: f64,
    /// Max absolute loss-factor error.
    pub max_loss_factor_error: f64,
}

impl RelaxationModel {
    /// K(iω), (real, imaginary), N/m.
    pub fn stiffness(&self, omega: f64) -> (f64, f64) {
        let mut re = self.static_stiffness;
        let mut im = 0.0;
        for (p, k) in self.rates.iter().zip(&self.moduli) {
            let d = p * p + omega * omega;
            re += k * omega * omega / d;
            im += k * omega * p / d;
        }
        (re, im)
    }

    /// Direct term D = K(∞) = k₀ + Σ k_j, N/m.
    pub fn direct(&self) -> f64 {
        self.static_stiffness + self.moduli.iter().sum::<f64>()
    }

    /// Residues r_j = −k_j p_j of `K(s) = D + Σ r_j/(s + p_j)`.
    pub fn residues(&self) -> Vec<f64> {
        self.rates.iter().zip(&self.moduli).map(|(p, k)| -k * p).collect()
    }

    /// Interpolates two models on the same pole grid: moduli blend linearly, so
    /// they stay non-negative and the blend stays stable and passive.
    pub fn blend(&self, other: &Self, t: f64) -> Self {
        Self {
            rates: self.rates.clone(),
            moduli: self.moduli.iter().zip(&other.moduli).map(|(a, b)| (1.0 - t) * a + t * b).collect(),
            static_stiffness: (1.0 - t) * self.static_stiffness + t * other.static_stiffness,
        }
    }

    /// `model.json` form: poles, residues as [re, im], direct, state space {a, b, c, d}.
    pub fn to_json(&self) -> serde_json::Value {
        let n = self.rates.len();
        let a: Vec<Vec<f64>> = (0..n).map(|i| (0..n).map(|j| if i == j { -self.rates[i] } else { 0.0 }).collect()).collect();
        serde_json::json!({
            "poles": self.rates.iter().map(|p| [-p, 0.0]).collect::<Vec<_>>(),
            "residues": self.residues().iter().map(|r| [*r, 0.0]).collect::<Vec<_>>(),
            "direct": self.direct(),
            "state_space": {
                "a": a,
                "b": (0..n).map(|_| vec![1.0]).collect::<Vec<_>>(),
                "c": vec![self.residues()],
                "d": vec![vec![self.direct()]],
            },
        })
    }

    /// Reads the `model.json` form back (`catcher fit-oring`'s output, or a
    /// model fitted elsewhere in the same form). Refuses a model that is not
    /// stable (every pole real and negative) or not passive (every relaxation
    /// modulus k_j = −r_j/p_j and the static stiffness D − Σk_j non-negative).
    pub fn from_json(v: &serde_json::Value) -> Result<Self, String> {
        let pairs = |key: &str| -> Result<Vec<(f64, f64)>, String> {
            let list = v.get(key).and_then(|x| x.as_array()).ok_or_else(|| format!("`{key}`: missing, expected a list of [re, im]"))?;
            list.iter()
                .enumerate()
                .map(|(j, x)| match x.as_array().map(|a| a.iter().map(|c| c.as_f64()).collect::<Option<Vec<f64>>>()) {
                    Some(Some(c)) if c.len() == 2 && c.iter().all(|v| v.is_finite()) => Ok((c[0], c[1])),
                    _ => Err(format!("`{key}[{j}]`: expected [re, im] with finite numbers, got {x}")),
                })
                .collect()
        };
        let (poles, residues) = (pairs("poles")?, pairs("residues")?);
        if poles.is_empty() || poles.len() != residues.len() {
            return Err(format!("`poles` and `residues` must be non-empty lists of equal length, got {} and {}", poles.len(), residues.len()));
        }
        let direct = v.get("direct").and_then(|x| x.as_f64()).filter(|d| d.is_finite()).ok_or("`direct`: missing or not a number")?;
        let mut model = Self { rates: Vec::new(), moduli: Vec::new(), static_stiffness: 0.0 };
        for (j, ((pr, pi), (rr, ri))) in poles.iter().zip(&residues).enumerate() {
            if !(*pr < 0.0) || *pi != 0.0 {
                return Err(format!("`poles[{j}]` = [{pr}, {pi}]: a relaxation model needs real poles in the open left half-plane (stable)"));
            }
            // Pole −p_j and residue r_j = −k_j p_j of a relaxation term.
            let k = rr / pr;
            if *ri != 0.0 || k < 0.0 {
                return Err(format!("`residues[{j}]` = [{rr}, {ri}]: gives relaxation modulus {k} N/m; it must be real and ≤ 0 (passive)"));
            }
            model.rates.push(-pr);
            model.moduli.push(k);
        }
        model.static_stiffness = direct - model.moduli.iter().sum::<f64>();
        if model.static_stiffness < -1e-9 * direct.abs() {
            return Err(format!("`direct` = {direct} N/m is below the sum of the moduli: static stiffness {} N/m < 0 (not passive)", model.static_stiffness));
        }
        model.static_stiffness = model.static_stiffness.max(0.0);
        Ok(model)
    }

    pub fn report(&self, data: &OringData) -> FitReport {
        let (mut max, mut sum, mut max_gamma) = (0.0f64, 0.0, 0.0f64);
        for p in &data.points {
            let (re, im) = self.stiffness(2.0 * std::f64::consts::PI * p.frequency_hz);
            let (dre, dim) = (p.stiffness, p.stiffness * p.loss_factor);
            let rel = ((re - dre).powi(2) + (im - dim).powi(2)).sqrt() / (dre * dre + dim * dim).sqrt();
            max = max.max(rel);
            sum += rel * rel;
            max_gamma = max_gamma.max((im / re - p.loss_factor).abs());
        }
        FitReport {
            terms: self.rates.len(),
            pruned_terms: 0,
            max_relative_error: max,
            rms_relative_error: (sum / data.points.len() as f64).sqrt(),
            max_loss_factor_error: max_gamma,
        }
    }
}

/// Largest pole grid the automatic choice tries and a fixed choice may ask for.
pub const MAX_POLE_GRID: usize = 24;

/// A relaxation modulus below this fraction of K(∞) is negligible: it changes
/// |K(iω)| by at most that fraction at any frequency, 500× below the default
/// 5 % fit target and 200× below the 2 % scatter of the data. The QP leaves
/// moduli of unneeded poles at 1e-10–1e-5 of K(∞), not at zero.
pub const PRUNE_RELATIVE: f64 = 1e-4;

/// Indices of the terms whose modulus is at least `PRUNE_RELATIVE` × K(∞) in
/// at least one of `models` (all on the same pole grid).
pub fn significant_terms(models: &[&RelaxationModel]) -> Vec<usize> {
    let n = models.first().map_or(0, |m| m.rates.len());
    (0..n).filter(|&j| models.iter().any(|m| m.moduli[j] >= PRUNE_RELATIVE * m.direct())).collect()
}

/// The fit on `rates` with negligible terms dropped and the rest refitted, and
/// how many were dropped. At least one term is kept.
pub fn fit_relaxation_pruned(data: &OringData, rates: &[f64]) -> Result<(RelaxationModel, usize), FitError> {
    let model = fit_relaxation(data, rates)?;
    let mut keep = significant_terms(&[&model]);
    if keep.len() == rates.len() {
        return Ok((model, 0));
    }
    if keep.is_empty() {
        keep.push(0);
    }
    let kept: Vec<f64> = keep.iter().map(|&j| rates[j]).collect();
    Ok((fit_relaxation(data, &kept)?, rates.len() - kept.len()))
}

/// `n` relaxation rates log-spaced over the data band widened by a decade on each side.
pub fn pole_grid(data: &OringData, n: usize) -> Vec<f64> {
    let two_pi = 2.0 * std::f64::consts::PI;
    let lo = (two_pi * data.points[0].frequency_hz / 10.0).ln();
    let hi = (two_pi * data.points.last().unwrap().frequency_hz * 10.0).ln();
    if n == 1 {
        return vec![((lo + hi) / 2.0).exp()];
    }
    (0..n).map(|j| (lo + (hi - lo) * j as f64 / (n - 1) as f64).exp()).collect()
}

/// Fits the moduli on the given relaxation rates.
pub fn fit_relaxation(data: &OringData, rates: &[f64]) -> Result<RelaxationModel, FitError> {
    if rates.is_empty() || rates.iter().any(|p| !(p.is_finite() && *p > 0.0)) {
        return Err(FitError::Input("relaxation rates must be finite and > 0".into()));
    }
    let n = rates.len() + 1;
    let scale = {
        let mut k: Vec<f64> = data.points.iter().map(|p| p.stiffness).collect();
        k.sort_by(f64::total_cmp);
        k[k.len() / 2]
    };
    // Rows: relative real and imaginary residuals, unknowns x = [k0, k_1..k_N]/scale.
    let mut rows: Vec<(Vec<f64>, f64)> = Vec::new();
    for p in &data.points {
        let omega = 2.0 * std::f64::consts::PI * p.frequency_hz;
        let (dre, dim) = (p.stiffness, p.stiffness * p.loss_factor);
        let w = scale / (dre * dre + dim * dim).sqrt();
        let mut re = vec![w];
        let mut im = vec![0.0];
        for q in rates {
            let d = q * q + omega * omega;
            re.push(w * omega * omega / d);
            im.push(w * omega * q / d);
        }
        rows.push((re, w * dre / scale));
        rows.push((im, w * dim / scale));
    }
    // QP: min ½ xᵀ P x + qᵀ x with P = 2 AᵀA, q = −2 Aᵀ b, subject to x ≥ 0.
    let mut p_dense = vec![vec![0.0; n]; n];
    let mut q = vec![0.0; n];
    for (a, b) in &rows {
        for i in 0..n {
            q[i] -= 2.0 * a[i] * b;
            for j in i..n {
                p_dense[i][j] += 2.0 * a[i] * a[j];
            }
        }
    }
    // Upper triangle in CSC.
    let (mut colptr, mut rowval, mut nzval) = (vec![0usize], Vec::new(), Vec::new());
    for j in 0..n {
        for (i, row) in p_dense.iter().enumerate().take(j + 1) {
            rowval.push(i);
            nzval.push(row[j]);
        }
        colptr.push(rowval.len());
    }
    let p_csc = CscMatrix::new(n, n, colptr, rowval, nzval);
    let a_csc = CscMatrix::new(n, n, (0..=n).collect(), (0..n).collect(), vec![-1.0; n]);
    let b = vec![0.0; n];
    let cones = [NonnegativeConeT(n)];
    // Tight tolerances first; data spanning many decades of weight can stall
    // the interior point there, and a looser solve is then the honest answer
    // (the fit report states its error either way).
    let mut last = None;
    for tol in [1e-12, 1e-8] {
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(200)
            .tol_gap_abs(tol)
            .tol_gap_rel(tol)
            .tol_feas(tol)
            .build()
            .map_err(|e| FitError::Solver(format!("{e:?}")))?;
        let mut solver = DefaultSolver::new(&p_csc, &q, &a_csc, &b, &cones, settings).map_err(|e| FitError::Solver(format!("{e:?}")))?;
        solver.solve();
        match solver.solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                let x: Vec<f64> = solver.solution.x.iter().map(|v| v.max(0.0) * scale).collect();
                return Ok(RelaxationModel { rates: rates.to_vec(), static_stiffness: x[0], moduli: x[1..].to_vec() });
            }
            other => last = Some(other),
        }
    }
    Err(FitError::Solver(format!("{:?}", last.expect("two attempts"))))
}

/// The result of the automatic choice of the term count.
#[derive(Debug, Clone, PartialEq)]
pub struct AutoFit {
    pub model: RelaxationModel,
    pub report: FitReport,
    /// Term counts at which the QP solver failed, with its message: skipped,
    /// the best fit of the others is kept.
    pub solver_failures: Vec<(usize, String)>,
}

/// The smallest grid (1..=max_terms poles) whose pruned fit meets `target`
/// max relative error, else the best fit found. A solver failure at one grid
/// size skips that size; only when every size fails is it an error.
pub fn fit_relaxation_auto(data: &OringData, target: f64, max_terms: usize) -> Result<AutoFit, FitError> {
    fit_auto_with(data, target, max_terms, fit_relaxation_pruned)
}

fn fit_auto_with(
    data: &OringData,
    target: f64,
    max_terms: usize,
    mut fit: impl FnMut(&OringData, &[f64]) -> Result<(RelaxationModel, usize), FitError>,
) -> Result<AutoFit, FitError> {
    let mut best: Option<(RelaxationModel, FitReport)> = None;
    let mut solver_failures = Vec::new();
    for n in 1..=max_terms {
        let (model, pruned) = match fit(data, &pole_grid(data, n)) {
            Ok(m) => m,
            Err(e) => {
                solver_failures.push((n, e.to_string()));
                continue;
            }
        };
        let report = FitReport { pruned_terms: pruned, ..model.report(data) };
        let better = best.as_ref().is_none_or(|(_, r)| report.max_relative_error < r.max_relative_error);
        if better {
            best = Some((model, report));
        }
        if report.max_relative_error <= target {
            break;
        }
    }
    match best {
        Some((model, report)) => Ok(AutoFit { model, report, solver_failures }),
        None => Err(match solver_failures.pop() {
            Some((n, e)) => FitError::Solver(format!("{e} at every grid size 1..={n}")),
            None => FitError::Input("max_terms must be ≥ 1".into()),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fit::{OringPoint, synthetic_viton};

    fn dense_check(m: &RelaxationModel) {
        assert!(m.rates.iter().all(|p| *p > 0.0), "poles in the open left half-plane");
        for i in 0..400 {
            let omega = 2.0 * std::f64::consts::PI * 1e-2 * 10f64.powf(i as f64 / 50.0); // 0.01 Hz … 1 MHz
            assert!(m.stiffness(omega).1 >= 0.0, "passive at {omega}");
        }
    }

    #[test]
    fn recovers_a_known_rational_model() {
        let truth = RelaxationModel { rates: vec![], moduli: vec![], static_stiffness: 1.5e6 };
        let base = OringData {
            metadata: vec![],
            warnings: vec![],
            points: (0..30).map(|i| OringPoint { frequency_hz: 10.0 * 100f64.powf(i as f64 / 29.0), stiffness: 1.0, loss_factor: 0.0 }).collect(),
        };
        let rates = pole_grid(&base, 7);
        let mut truth = RelaxationModel { rates: rates.clone(), moduli: vec![0.0, 2e6, 0.0, 5e6, 0.0, 1e6, 0.0], ..truth };
        truth.static_stiffness = 1.5e6;
        let data = OringData {
            metadata: vec![],
            warnings: vec![],
            points: base
                .points
                .iter()
                .map(|p| {
                    let (re, im) = truth.stiffness(2.0 * std::f64::consts::PI * p.frequency_hz);
                    OringPoint { frequency_hz: p.frequency_hz, stiffness: re, loss_factor: im / re }
                })
                .collect(),
        };
        let fit = fit_relaxation(&data, &rates).unwrap();
        let r = fit.report(&data);
        assert!(r.max_relative_error < 1e-6, "{r:?}");
        for (a, b) in fit.moduli.iter().zip(&truth.moduli) {
            assert!((a - b).abs() < 1e-3 * 5e6, "{:?} vs {:?}", fit.moduli, truth.moduli);
        }
        dense_check(&fit);
    }

    #[test]
    fn fits_fractional_data_within_5_percent_and_stays_passive() {
        let data = synthetic_viton(10.0, 1);
        let AutoFit { model: m, report: r, .. } = fit_relaxation_auto(&data, 0.05, 20).unwrap();
        assert!(r.max_relative_error <= 0.05, "{r:?}");
        assert!(r.terms <= 12, "{r:?}");
        dense_check(&m);
        // State space reproduces K(iω): D + Σ r/(iω + p).
        let omega = 2.0 * std::f64::consts::PI * 200.0;
        let (re, im) = m.stiffness(omega);
        let mut k = nalgebra::Complex::new(m.direct(), 0.0);
        for (p, r) in m.rates.iter().zip(m.residues()) {
            k += r / nalgebra::Complex::new(*p, omega);
        }
        assert!((k.re - re).abs() < 1e-6 * re && (k.im - im).abs() < 1e-6 * re);
    }

    /// Data from a model with three live terms on a seven-pole grid.
    fn three_term_data() -> (OringData, Vec<f64>) {
        let base = OringData {
            metadata: vec![],
            warnings: vec![],
            points: (0..30).map(|i| OringPoint { frequency_hz: 10.0 * 100f64.powf(i as f64 / 29.0), stiffness: 1.0, loss_factor: 0.0 }).collect(),
        };
        let rates = pole_grid(&base, 7);
        let truth = RelaxationModel { rates: rates.clone(), moduli: vec![0.0, 2e6, 0.0, 5e6, 0.0, 1e6, 0.0], static_stiffness: 1.5e6 };
        let points = base
            .points
            .iter()
            .map(|p| {
                let (re, im) = truth.stiffness(2.0 * std::f64::consts::PI * p.frequency_hz);
                OringPoint { frequency_hz: p.frequency_hz, stiffness: re, loss_factor: im / re }
            })
            .collect();
        (OringData { points, ..base }, rates)
    }

    #[test]
    fn negligible_terms_are_pruned_and_counted_without_losing_accuracy() {
        let (data, rates) = three_term_data();
        let (m, pruned) = fit_relaxation_pruned(&data, &rates).unwrap();
        assert_eq!((m.rates.len(), pruned), (3, 4), "{:?}", m.moduli);
        assert_eq!(m.rates, vec![rates[1], rates[3], rates[5]]);
        assert!(m.report(&data).max_relative_error < 1e-6, "{:?}", m.report(&data));
        // The automatic search reports the dropped terms.
        let auto = fit_relaxation_auto(&data, 1e-9, 7).unwrap();
        assert!(auto.report.pruned_terms > 0 && auto.report.terms + auto.report.pruned_terms <= 7, "{:?}", auto.report);
        assert!(auto.model.moduli.iter().all(|k| *k >= PRUNE_RELATIVE * auto.model.direct()), "{:?}", auto.model.moduli);
    }

    #[test]
    fn a_solver_failure_at_one_grid_size_keeps_the_best_fit_of_the_others() {
        let data = synthetic_viton(10.0, 1);
        let fit = |d: &OringData, r: &[f64]| if r.len() == 3 { Err(FitError::Solver("MaxIterations".into())) } else { fit_relaxation_pruned(d, r) };
        // An unreachable target: every size is tried, the third fails.
        let auto = fit_auto_with(&data, 1e-12, 5, fit).unwrap();
        assert_eq!(auto.solver_failures, vec![(3, "the QP solver stopped with status \"MaxIterations\"".to_string())]);
        let best = (1..=5).filter(|n| *n != 3).map(|n| fit_relaxation_pruned(&data, &pole_grid(&data, n)).unwrap().0.report(&data).max_relative_error);
        assert_eq!(auto.report.max_relative_error, best.fold(f64::INFINITY, f64::min));
        let all_fail = fit_auto_with(&data, 0.05, 2, |_: &OringData, _: &[f64]| Err(FitError::Solver("NumericalError".into()))).unwrap_err();
        assert!(all_fail.to_string().contains("every grid size 1..=2"), "{all_fail}");
    }
}
