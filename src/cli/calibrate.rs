//! `catcher calibrate-life CASE --target-drops N`: fits the shear S–N curve's
//! coefficient τ_f' so that the case's fatigue life equals the target.
//!
//! Damage scales as τ_f'^(1/b) in every segment (`N = ½(τ_a/τ_f')^(1/b)`), so
//! one simulation fixes it exactly: `τ_f' = τ_f0' (L_target/L_0)^(−b)`. The
//! stress histories do not depend on the S–N curve, and the weakest segment
//! stays the weakest. A calibration is a last resort: the result goes into the
//! case as `calibrated_sn_coefficient_pa`, and every result then reports the
//! calibrated life *beside* the uncalibrated one (docs/assumptions.md).

use catcher::model::bearing::AuxBearing;
use catcher::sim::{DropStatus, simulate_drop};

use super::{CaseArgs, UsageError};

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub case: CaseArgs,
    /// Drops to failure the case must give (section 2.5: 2).
    #[arg(long, default_value_t = 2.0)]
    pub target_drops: f64,
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    if !(a.target_drops.is_finite() && a.target_drops > 0.0) {
        return Err(UsageError(format!("--target-drops must be > 0, got {}", a.target_drops)).into());
    }
    let case = a.case.load()?;
    let curve = case
        .model
        .bearings
        .iter()
        .find_map(|b| match b {
            AuxBearing::Ball(ball) => Some(ball.fatigue.curve),
            AuxBearing::Ring(_) | AuxBearing::Sleeve(_) => None,
        })
        .ok_or_else(|| UsageError("the case has no bearing with a fatigue model (type = \"ball\")".into()))?;
    eprintln!("simulating {} ({} s) ...", case.name, case.settings.duration);
    let r = simulate_drop(&case.name, case.model.clone(), &case.settings, &mut |_| {});
    if r.summary.status != DropStatus::Completed {
        anyhow::bail!("the calibration case diverged: {}", r.summary.error.unwrap_or_default());
    }
    let life = r.summary.fatigue_life_drops.filter(|l| l.is_finite()).ok_or_else(|| anyhow::anyhow!("the case produced no fatigue damage"))?;
    let coefficient = curve.coefficient_pa * (a.target_drops / life).powf(-curve.exponent);
    let out = serde_json::json!({
        "case": case.name,
        "drop_duration_s": r.summary.drop_duration_s,
        "target_drops": a.target_drops,
        "uncalibrated_life_drops": life,
        "sn_coefficient_pa": curve.coefficient_pa,
        "sn_exponent": curve.exponent,
        "calibrated_sn_coefficient_pa": coefficient,
        "max_subsurface_shear_pa": r.summary.max_subsurface_shear_pa,
    });
    if a.json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!(
            "{}: life {:.4e} drops of {} s with the S–N curve τ_f' = {:.4e} Pa, b = {:.4}",
            case.name, life, r.summary.drop_duration_s, curve.coefficient_pa, curve.exponent
        );
        println!("calibrated: τ_f' = {coefficient:.6e} Pa (same b) gives {} drops", a.target_drops);
        println!(
            "to report it beside the uncalibrated life, put in each ball bearing of your cases:\n  [bearing.fatigue]\n  calibrated_sn_coefficient_pa = {coefficient:.6e}"
        );
    }
    Ok(())
}
