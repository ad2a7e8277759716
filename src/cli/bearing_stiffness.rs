//! `catcher bearing-stiffness CASE --speeds-rpm ... [--load-n F] [--json]` (Fig. 14).

use catcher::analysis::radial_stiffness;
use catcher::model::bearing::AuxBearing;
use catcher::model::component::Component;

use super::{CaseArgs, UsageError, parse_list};

const RPM: f64 = 2.0 * std::f64::consts::PI / 60.0;

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub case: CaseArgs,
    /// Inner-race speeds, rpm.
    #[arg(long, default_value = "0,5000,10000,15000,20000")]
    pub speeds_rpm: String,
    /// Radial load on the bearing, N (default: the rotor's weight shared by the bearings).
    #[arg(long)]
    pub load_n: Option<f64>,
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let case = a.case.load()?;
    let speeds = parse_list("--speeds-rpm", &a.speeds_rpm)?;
    let n_b = case.model.bearings.len().max(1) as f64;
    let load = a.load_n.unwrap_or(case.model.rotor.total_mass() * case.model.gravity / n_b);
    if !(load.is_finite() && load > 0.0) {
        return Err(UsageError(format!("--load-n must be > 0, got {load}")).into());
    }
    let mut out = Vec::new();
    for b in &case.model.bearings {
        let AuxBearing::Ball(ball) = b else { continue };
        let k: Vec<f64> = speeds.iter().map(|s| radial_stiffness(ball, s * RPM, load)).collect();
        out.push(serde_json::json!({"bearing": b.name(), "load_n": load, "speeds_rpm": speeds, "stiffness_n_per_m": k}));
    }
    if out.is_empty() {
        return Err(UsageError("the case has no ball bearing (type = \"ball\")".into()).into());
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&serde_json::json!({"case": case.name, "bearings": out}))?);
        return Ok(());
    }
    for o in &out {
        println!("bearing '{}' under {:.1} N:", o["bearing"].as_str().unwrap_or(""), load);
        for (s, k) in speeds.iter().zip(o["stiffness_n_per_m"].as_array().into_iter().flatten()) {
            println!("  {s:>8.0} rpm  {:.4e} N/m", k.as_f64().unwrap_or(f64::NAN));
        }
    }
    Ok(())
}
