//! `catcher rainflow SERIES.csv [--json]`: rainflow cycles (ASTM E1049-85) and
//! Miner damage of a measured or simulated stress history.

use std::path::PathBuf;

use catcher::life::{ShearSnCurve, miner_damage, parse_series, rainflow};

use super::UsageError;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Stress history: one value per line, or `t,value` rows; a header line is skipped.
    pub series: PathBuf,
    /// Shear fatigue strength coefficient τ_f' of the S–N curve, Pa.
    #[arg(long)]
    pub sn_coefficient_pa: Option<f64>,
    /// Basquin exponent b of the S–N curve (negative).
    #[arg(long)]
    pub sn_exponent: Option<f64>,
    /// Endurance limit, Pa.
    #[arg(long)]
    pub sn_endurance_limit_pa: Option<f64>,
    #[arg(long)]
    pub json: bool,
}

fn read_series(path: &PathBuf) -> anyhow::Result<Vec<f64>> {
    let text = std::fs::read_to_string(path).map_err(|e| UsageError(format!("cannot read '{}': {e}", path.display())))?;
    Ok(parse_series(&text, &path.display().to_string()).map_err(UsageError)?)
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let values = read_series(&a.series)?;
    let d = ShearSnCurve::bearing_steel();
    let curve = ShearSnCurve {
        coefficient_pa: a.sn_coefficient_pa.unwrap_or(d.coefficient_pa),
        exponent: a.sn_exponent.unwrap_or(d.exponent),
        endurance_limit_pa: a.sn_endurance_limit_pa.unwrap_or(d.endurance_limit_pa),
    };
    curve.validate().map_err(|e| UsageError(format!("S–N curve: {e}")))?;
    let cycles = rainflow(&values);
    let damage = miner_damage(&cycles, &curve);
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({
                "cycles": cycles, "damage": damage.damage, "repetitions_to_failure": damage.life, "sn_curve": curve,
            }))?
        );
        return Ok(());
    }
    println!("{} values, {} cycles counted ({} full, {} half)", values.len(), cycles.iter().map(|c| c.count).sum::<f64>(),
        cycles.iter().filter(|c| c.count == 1.0).count(), cycles.iter().filter(|c| c.count == 0.5).count());
    println!("{:>14} {:>14} {:>6}", "range", "mean", "count");
    for c in &cycles {
        println!("{:>14.6e} {:>14.6e} {:>6}", c.range, c.mean, c.count);
    }
    println!("Miner damage {:.6e} (shear S–N τ_f' = {:.3e} Pa, b = {}); history repetitions to failure {:.4e}",
        damage.damage, curve.coefficient_pa, curve.exponent, damage.life);
    Ok(())
}
