//! O-ring model at any squeeze ratio inside the data's range: all data sets
//! are fitted on one common pole grid, and the non-negative moduli are
//! interpolated linearly in squeeze ratio between the two bracketing sets, so
//! the interpolated model is stable and passive too. Outside the range: refused.

use serde::Serialize;

use super::oring_data::OringData;
use super::relaxation_fit::{RelaxationModel, fit_relaxation, fit_relaxation_auto, pole_grid, significant_terms};

/// How well the common-grid model fits one data set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SqueezeSetFit {
    pub squeeze_ratio_percent: f64,
    /// Max and RMS relative error of K(iω) of this set's fit on the common grid.
    pub max_relative_error: f64,
    pub rms_relative_error: f64,
    /// Max relative error against this set's data of the model interpolated
    /// from its two neighbours (leave-one-out; interior sets only). It
    /// interpolates over twice the spacing of the data, so it bounds from
    /// above what interpolation between neighbouring sets costs.
    pub leave_one_out_max_relative_error: Option<f64>,
}

/// The model at one squeeze ratio and what is known of its accuracy.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SqueezeModel {
    #[serde(skip)]
    pub model: RelaxationModel,
    pub squeeze_ratio_percent: f64,
    pub terms: usize,
    /// Poles of the common grid dropped as negligible in every set.
    pub pruned_terms: usize,
    /// Per data set, ascending in squeeze ratio.
    pub sets: Vec<SqueezeSetFit>,
    /// The error to expect at `squeeze_ratio_percent`: the set's own fit error
    /// if the ratio is a data set's, else the largest fit and leave-one-out
    /// error of the two bracketing sets.
    pub estimated_max_relative_error: f64,
}

impl SqueezeModel {
    /// One line for the user: terms, pruning, error per squeeze ratio.
    pub fn summary(&self) -> String {
        let per_set: Vec<String> = self
            .sets
            .iter()
            .map(|s| {
                let loo = s.leave_one_out_max_relative_error.map_or(String::new(), |e| format!(", {:.1} % interpolated from its neighbours", 100.0 * e));
                format!("{} %: {:.1} %{loo}", s.squeeze_ratio_percent, 100.0 * s.max_relative_error)
            })
            .collect();
        format!(
            "O-ring model at squeeze ratio {} %: {} relaxation terms ({} negligible dropped); max error of K(iω) per data set {}; expected here ≤ {:.1} %",
            self.squeeze_ratio_percent,
            self.terms,
            self.pruned_terms,
            per_set.join("; "),
            100.0 * self.estimated_max_relative_error
        )
    }
}

/// The model at `squeeze_percent` from data sets that each state their squeeze
/// ratio. `terms`: fixed size of the pole grid, else the smallest that meets
/// `target_error` on every set. Terms negligible in every set are dropped.
pub fn model_at_squeeze(
    sets: &[OringData],
    squeeze_percent: f64,
    terms: Option<usize>,
    target_error: f64,
) -> Result<SqueezeModel, String> {
    if sets.is_empty() {
        return Err("no O-ring data sets given".into());
    }
    let mut tagged: Vec<(f64, &OringData)> = Vec::new();
    for (i, s) in sets.iter().enumerate() {
        let q = s.squeeze_ratio_percent().ok_or_else(|| format!("data set {i} has no `# squeeze_ratio_percent:` line"))?;
        if tagged.iter().any(|(p, _)| *p == q) {
            return Err(format!("two data sets state squeeze_ratio_percent {q}: give one set per squeeze ratio"));
        }
        tagged.push((q, s));
    }
    tagged.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (lo, hi) = (tagged[0].0, tagged[tagged.len() - 1].0);
    if !(squeeze_percent >= lo - 1e-9 && squeeze_percent <= hi + 1e-9) {
        return Err(format!("squeeze_ratio_percent {squeeze_percent} is outside the data's range [{lo}, {hi}]"));
    }
    // The common grid spans every set's band.
    let mut all = tagged[0].1.clone();
    for (_, s) in &tagged[1..] {
        all.points.extend(s.points.iter().copied());
    }
    all.points.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    let n = match terms {
        Some(n) => n,
        None => tagged
            .iter()
            .map(|(_, s)| fit_relaxation_auto(s, target_error, super::relaxation_fit::MAX_POLE_GRID).map(|a| a.report.terms + a.report.pruned_terms))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| e.to_string())?
            .into_iter()
            .max()
            .unwrap_or(1),
    };
    let grid = pole_grid(&all, n);
    let fit_all = |grid: &[f64]| -> Result<Vec<RelaxationModel>, String> {
        tagged.iter().map(|(_, s)| fit_relaxation(s, grid)).collect::<Result<_, _>>().map_err(|e| e.to_string())
    };
    let mut models = fit_all(&grid)?;
    let mut keep = significant_terms(&models.iter().collect::<Vec<_>>());
    if keep.is_empty() {
        keep.push(0);
    }
    let pruned_terms = grid.len() - keep.len();
    if pruned_terms > 0 {
        models = fit_all(&keep.iter().map(|&j| grid[j]).collect::<Vec<_>>())?;
    }
    let blend_at = |k: usize, q: f64| -> RelaxationModel {
        let (q0, q1) = (tagged[k - 1].0, tagged[k].0);
        models[k - 1].blend(&models[k], (q - q0) / (q1 - q0))
    };
    let set_fits: Vec<SqueezeSetFit> = tagged
        .iter()
        .enumerate()
        .map(|(k, (q, s))| {
            let r = models[k].report(s);
            let leave_one_out = (k > 0 && k + 1 < tagged.len()).then(|| {
                let (q0, q2) = (tagged[k - 1].0, tagged[k + 1].0);
                models[k - 1].blend(&models[k + 1], (q - q0) / (q2 - q0)).report(s).max_relative_error
            });
            SqueezeSetFit {
                squeeze_ratio_percent: *q,
                max_relative_error: r.max_relative_error,
                rms_relative_error: r.rms_relative_error,
                leave_one_out_max_relative_error: leave_one_out,
            }
        })
        .collect();
    let k = tagged.iter().position(|(q, _)| *q >= squeeze_percent - 1e-9).unwrap_or(tagged.len() - 1);
    let on_set = k == 0 || (tagged[k].0 - squeeze_percent).abs() < 1e-9;
    let (model, estimated) = if on_set {
        (models[k].clone(), set_fits[k].max_relative_error)
    } else {
        let worst = [&set_fits[k - 1], &set_fits[k]]
            .iter()
            .flat_map(|s| [Some(s.max_relative_error), s.leave_one_out_max_relative_error])
            .flatten()
            .fold(0.0, f64::max);
        (blend_at(k, squeeze_percent), worst)
    };
    Ok(SqueezeModel {
        terms: model.rates.len(),
        model,
        squeeze_ratio_percent: squeeze_percent,
        pruned_terms,
        sets: set_fits,
        estimated_max_relative_error: estimated,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fit::synthetic_viton;

    #[test]
    fn interpolates_inside_and_refuses_outside_the_range() {
        let sets: Vec<OringData> = [5.0, 10.0, 20.0, 30.0].iter().enumerate().map(|(i, s)| synthetic_viton(*s, i as u64)).collect();
        let m15 = model_at_squeeze(&sets, 15.0, None, 0.05).unwrap().model;
        let m10 = model_at_squeeze(&sets, 10.0, None, 0.05).unwrap().model;
        let m20 = model_at_squeeze(&sets, 20.0, None, 0.05).unwrap().model;
        let w = 2.0 * std::f64::consts::PI * 100.0;
        let (k10, k15, k20) = (m10.stiffness(w).0, m15.stiffness(w).0, m20.stiffness(w).0);
        assert!(k10 < k15 && k15 < k20, "{k10} {k15} {k20}");
        assert!(m15.moduli.iter().all(|k| *k >= 0.0) && m15.rates.iter().all(|p| *p > 0.0));
        let e = model_at_squeeze(&sets, 40.0, None, 0.05).unwrap_err();
        assert!(e.contains("outside the data's range [5, 30]"), "{e}");
    }

    /// The reported errors are the errors of the model: the interpolated
    /// model's error against a held-out set is what the report says, and a
    /// midpoint's estimate covers its true error (the synthetic data follow a
    /// known law, so the truth at 15 % is available).
    #[test]
    fn reports_the_error_per_squeeze_ratio_and_the_interpolation_error() {
        let sets: Vec<OringData> = [5.0, 10.0, 20.0, 30.0].iter().enumerate().map(|(i, s)| synthetic_viton(*s, i as u64)).collect();
        let m = model_at_squeeze(&sets, 15.0, None, 0.05).unwrap();
        assert_eq!(m.sets.iter().map(|s| s.squeeze_ratio_percent).collect::<Vec<_>>(), vec![5.0, 10.0, 20.0, 30.0]);
        for s in &m.sets {
            assert!(s.max_relative_error > 0.0 && s.max_relative_error <= 0.05 + 1e-9, "{s:?}");
        }
        assert!(m.sets[0].leave_one_out_max_relative_error.is_none() && m.sets[3].leave_one_out_max_relative_error.is_none());
        // Leave-one-out at 10 %: blend 5 % and 20 % at t = 1/3, compared with the 10 % data.
        let at10 = model_at_squeeze(&[sets[0].clone(), sets[2].clone()], 10.0, Some(m.terms + m.pruned_terms), 0.05).unwrap();
        let loo = m.sets[1].leave_one_out_max_relative_error.unwrap();
        assert!(loo > m.sets[1].max_relative_error, "{loo} vs {:?}", m.sets[1]);
        // The same interpolation done by hand on a two-set model (its own grid) gives an error of the same size.
        let by_hand = at10.model.report(&sets[1]).max_relative_error;
        assert!((by_hand / loo - 1.0).abs() < 0.5, "{by_hand} vs {loo}");
        // The estimate at 15 % bounds the error against noise-free data of the law at 15 %.
        let truth = crate::fit::synthetic::noise_free(15.0);
        let err15 = m.model.report(&truth).max_relative_error;
        assert!(err15 <= m.estimated_max_relative_error, "{err15} > {}", m.estimated_max_relative_error);
        assert!(m.summary().contains("20 %: ") && m.summary().contains("interpolated from its neighbours"), "{}", m.summary());
        let e = model_at_squeeze(&[sets[1].clone(), sets[1].clone()], 10.0, None, 0.05).unwrap_err();
        assert!(e.contains("two data sets state squeeze_ratio_percent 10"), "{e}");
    }
}
