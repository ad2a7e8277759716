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
        let at_load = ball.inner_contact.under_load(load);
        out.push(serde_json::json!({
            "bearing": b.name(),
            "load_n": load,
            "speeds_rpm": speeds,
            "stiffness_n_per_m": k,
            "hertz_inner_n_per_m1_5": ball.inner_contact.stiffness,
            "hertz_outer_n_per_m1_5": ball.outer_contact.stiffness,
            "ball_mass_kg": ball.ball_mass,
            "inner_race_mass_kg": ball.inner_race_mass,
            "outer_race_mass_kg": ball.outer_race_mass,
            "cage_mass_kg": ball.cage_mass,
            "inner_race_spin_inertia_kg_m2": ball.inner_race_spin_inertia,
            "race_spin_inertia_with_balls_and_cage_kg_m2": ball.race_spin_inertia,
            "sigma_max_pa_per_cbrt_n": at_load.max_pressure / load.cbrt(),
            "tau0_over_sigma_max": at_load.orthogonal_shear / at_load.max_pressure,
        }));
    }
    if out.is_empty() {
        return Err(UsageError("the case has no ball bearing (type = \"ball\")".into()).into());
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&serde_json::json!({"case": case.name, "bearings": out}))?);
        return Ok(());
    }
    for o in &out {
        let f = |k: &str| o[k].as_f64().unwrap_or(f64::NAN);
        println!(
            "bearing '{}': Hertz k_i {:.4e}, k_e {:.4e} N/m^1.5; masses: ball {:.4} kg, inner race {:.4} kg, outer race {:.4} kg, cage {:.4} kg",
            o["bearing"].as_str().unwrap_or(""),
            f("hertz_inner_n_per_m1_5"),
            f("hertz_outer_n_per_m1_5"),
            f("ball_mass_kg"),
            f("inner_race_mass_kg"),
            f("outer_race_mass_kg"),
            f("cage_mass_kg")
        );
        println!(
            "  spin inertia: inner race {:.4e} kg·m², with balls and cage {:.4e} kg·m²; ball–inner race σ_max = {:.4e} Pa × (Q/N)^(1/3), τ0/σ_max = {:.4}",
            f("inner_race_spin_inertia_kg_m2"),
            f("race_spin_inertia_with_balls_and_cage_kg_m2"),
            f("sigma_max_pa_per_cbrt_n"),
            f("tau0_over_sigma_max")
        );
        println!("  linearised radial stiffness under {load:.1} N:");
        for (s, k) in speeds.iter().zip(o["stiffness_n_per_m"].as_array().into_iter().flatten()) {
            println!("  {s:>8.0} rpm  {:.4e} N/m", k.as_f64().unwrap_or(f64::NAN));
        }
    }
    Ok(())
}
