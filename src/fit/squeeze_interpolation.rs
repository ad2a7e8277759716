//! O-ring model at any squeeze ratio inside the data's range: all data sets
//! are fitted on one common pole grid, and the non-negative moduli are
//! interpolated linearly in squeeze ratio between the two bracketing sets, so
//! the interpolated model is stable and passive too. Outside the range: refused.

use super::oring_data::OringData;
use super::relaxation_fit::{RelaxationModel, fit_relaxation, fit_relaxation_auto, pole_grid};

/// The model at `squeeze_percent` from data sets that each state their squeeze
/// ratio. `terms`: fixed number of relaxation terms, else the fewest that meet
/// `target_error` on every set.
pub fn model_at_squeeze(
    sets: &[OringData],
    squeeze_percent: f64,
    terms: Option<usize>,
    target_error: f64,
) -> Result<RelaxationModel, String> {
    if sets.is_empty() {
        return Err("no O-ring data sets given".into());
    }
    let mut tagged: Vec<(f64, &OringData)> = Vec::new();
    for (i, s) in sets.iter().enumerate() {
        let q = s.squeeze_ratio_percent().ok_or_else(|| format!("data set {i} has no `# squeeze_ratio_percent:` line"))?;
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
            .map(|(_, s)| fit_relaxation_auto(s, target_error, 24).map(|(m, _)| m.rates.len()))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| e.to_string())?
            .into_iter()
            .max()
            .unwrap_or(1),
    };
    let grid = pole_grid(&all, n);
    let models: Vec<RelaxationModel> =
        tagged.iter().map(|(_, s)| fit_relaxation(s, &grid)).collect::<Result<_, _>>().map_err(|e| e.to_string())?;
    let k = tagged.iter().position(|(q, _)| *q >= squeeze_percent - 1e-9).unwrap_or(tagged.len() - 1);
    if k == 0 || (tagged[k].0 - squeeze_percent).abs() < 1e-9 {
        return Ok(models[k].clone());
    }
    let (q0, q1) = (tagged[k - 1].0, tagged[k].0);
    Ok(models[k - 1].blend(&models[k], (squeeze_percent - q0) / (q1 - q0)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fit::synthetic_viton;

    #[test]
    fn interpolates_inside_and_refuses_outside_the_range() {
        let sets: Vec<OringData> = [5.0, 10.0, 20.0, 30.0].iter().enumerate().map(|(i, s)| synthetic_viton(*s, i as u64)).collect();
        let m15 = model_at_squeeze(&sets, 15.0, None, 0.05).unwrap();
        let m10 = model_at_squeeze(&sets, 10.0, None, 0.05).unwrap();
        let m20 = model_at_squeeze(&sets, 20.0, None, 0.05).unwrap();
        let w = 2.0 * std::f64::consts::PI * 100.0;
        let (k10, k15, k20) = (m10.stiffness(w).0, m15.stiffness(w).0, m20.stiffness(w).0);
        assert!(k10 < k15 && k15 < k20, "{k10} {k15} {k20}");
        assert!(m15.moduli.iter().all(|k| *k >= 0.0) && m15.rates.iter().all(|p| *p > 0.0));
        let e = model_at_squeeze(&sets, 40.0, None, 0.05).unwrap_err();
        assert!(e.contains("outside the data's range [5, 30]"), "{e}");
    }
}
