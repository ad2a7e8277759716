//! `catcher calibrate-life CASE --target-drops N`: fits the shear S–N curve's
//! coefficient τ_f' so that the case's fatigue life equals the target.
//!
//! Damage scales as τ_f'^(1/b) in every segment (`N = ½(τ_a/τ_f')^(1/b)`), so
//! one simulation fixes it exactly: `τ_f' = τ_f0' (L_target/L_0)^(−b)`. The
//! stress histories do not depend on the S–N curve, and the weakest segment
//! stays the weakest.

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
    let fatigue = case
        .model
        .bearings
        .iter()
        .find_map(|b| match b {
            AuxBearing::Ball(ball) => Some(ball.fatigue),
            AuxBearing::Ring(_) => None,
        })
        .ok_or_else(|| UsageError("the case has no bearing with a fatigue model (type = \"ball\")".into()))?;
    eprintln!("simulating {} ({} s) ...", case.name, case.settings.duration);
    let r = simulate_drop(&case.name, case.model.clone(), &case.settings, &mut |_| {});
    if r.summary.status != DropStatus::Completed {
        anyhow::bail!("the calibration case diverged: {}", r.summary.error.unwrap_or_default());
    }
    let life = r.summary.fatigue_life_drops.filter(|l| l.is_finite()).ok_or_else(|| anyhow::anyhow!("the case produced no fatigue damage"))?;
    let coefficient = fatigue.sn_coefficient_pa * (a.target_drops / life).powf(-fatigue.sn_exponent);
    let out = serde_json::json!({
        "case": case.name,
        "simulated_time_s": r.summary.simulated_time_s,
        "target_drops": a.target_drops,
        "life_with_given_curve_drops": life,
        "given_sn_coefficient_pa": fatigue.sn_coefficient_pa,
        "sn_exponent": fatigue.sn_exponent,
        "calibrated_sn_coefficient_pa": coefficient,
        "max_subsurface_shear_pa": r.summary.max_subsurface_shear_pa,
    });
    if a.json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!(
            "{}: life {:.4e} drops with τ_f' = {:.4e} Pa over {} s of drop",
            case.name, life, fatigue.sn_coefficient_pa, r.summary.simulated_time_s
        );
        println!("calibrated: τ_f' = {coefficient:.6e} Pa (b = {}) gives {} drops", fatigue.sn_exponent, a.target_drops);
        println!("put in each ball bearing of your cases:\n  [bearing.fatigue]\n  sn_coefficient_pa = {coefficient:.6e}");
    }
    Ok(())
}
