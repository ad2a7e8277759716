//! `catcher modes CASE --speeds-rpm 0,10000,20000 [--json]`

use catcher::analysis::{Whirl, campbell, critical_speeds};

use super::{CaseArgs, UsageError, parse_list};

const RPM: f64 = 2.0 * std::f64::consts::PI / 60.0;

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub case: CaseArgs,
    /// Spin speeds, rpm, comma-separated.
    #[arg(long, default_value = "0,10000,20000")]
    pub speeds_rpm: String,
    /// Also find critical speeds (forward modes meeting 1X) up to this speed, rpm.
    #[arg(long)]
    pub critical_up_to_rpm: Option<f64>,
    /// How many modes to print in the table.
    #[arg(long, default_value_t = 8)]
    pub count: usize,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let case = a.case.load()?;
    let speeds = parse_list("--speeds-rpm", &a.speeds_rpm)?;
    if let Some(s) = speeds.iter().find(|s| !s.is_finite() || **s < 0.0) {
        return Err(UsageError(format!("--speeds-rpm: speeds must be ≥ 0, got {s}")).into());
    }
    let rotor = &case.model.rotor;
    let points = campbell(rotor, &speeds.iter().map(|s| s * RPM).collect::<Vec<_>>());
    let critical: Option<Vec<f64>> = match a.critical_up_to_rpm {
        Some(max) if max > 0.0 => Some(critical_speeds(rotor, max * RPM, 40).iter().map(|w| w / RPM).collect()),
        Some(max) => return Err(UsageError(format!("--critical-up-to-rpm must be > 0, got {max}")).into()),
        None => None,
    };
    if a.json {
        let modes: Vec<_> = points
            .iter()
            .zip(&speeds)
            .map(|(p, rpm)| {
                serde_json::json!({
                    "speed_rpm": rpm,
                    "frequencies_hz": p.modes.iter().map(|m| m.frequency_hz).collect::<Vec<_>>(),
                    "damping_ratios": p.modes.iter().map(|m| m.damping_ratio).collect::<Vec<_>>(),
                    "whirl": p.modes.iter().map(|m| m.whirl).collect::<Vec<_>>(),
                })
            })
            .collect();
        let mut out = serde_json::json!({ "case": case.name, "modes": modes });
        if let Some(c) = critical {
            out["critical_speeds_rpm"] = serde_json::json!(c);
        }
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!("case {}: {} nodes, {:.2} kg, {} linear supports", case.name, rotor.n_nodes(), rotor.total_mass(), rotor.supports.len());
    for (p, rpm) in points.iter().zip(&speeds) {
        println!("\nspeed {rpm:.0} rpm");
        println!("  {:>4} {:>12} {:>10} {:>9}", "mode", "freq [Hz]", "zeta", "whirl");
        for (i, m) in p.modes.iter().take(a.count).enumerate() {
            let w = match m.whirl {
                Whirl::Forward => "forward",
                Whirl::Backward => "backward",
                Whirl::Planar => "-",
            };
            println!("  {:>4} {:>12.2} {:>10.5} {:>9}", i + 1, m.frequency_hz, m.damping_ratio, w);
        }
    }
    if let Some(c) = critical {
        println!("\ncritical speeds [rpm]: {}", c.iter().map(|v| format!("{v:.0}")).collect::<Vec<_>>().join(", "));
    }
    Ok(())
}
