//! `catcher thermal-network CASE [--json]`: every resistance and thermal
//! capacity of each ball AB's network (section 2.3, Table 1) with its formula,
//! inputs and value, so the network can be checked by hand.

use catcher::model::bearing::AuxBearing;
use catcher::model::component::Component;
use catcher::model::thermal::NODE_NAMES;

use super::{CaseArgs, UsageError};

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub case: CaseArgs,
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let case = a.case.load()?;
    let mut out = Vec::new();
    for b in &case.model.bearings {
        let AuxBearing::Ball(ball) = b else { continue };
        let Some(net) = &ball.thermal else { continue };
        let g = &net.geometry;
        let inputs = serde_json::json!({
            "r_s_m": g.shaft_radius, "r_i_m": g.inner_raceway_radius, "r_e_m": g.outer_raceway_radius,
            "r_o_m": g.outer_radius, "r_h_m": g.housing_radius, "L_h_m": g.housing_length, "W_m": g.width,
            "r_b_m": g.ball_radius, "n": g.n_balls, "L_s_m": g.shaft_length, "k_w_per_m_k": g.k_steel,
            "k_l_w_per_m_k": g.k_lubricant, "h_h_w_per_m2_k": g.h_housing, "h_s_w_per_m2_k": g.h_shaft,
            "c_p_j_per_kg_k": g.specific_heat,
        });
        let capacities: Vec<_> = NODE_NAMES
            .iter()
            .zip(g.capacities)
            .map(|(name, c)| serde_json::json!({"node": name, "mass_kg": c / g.specific_heat, "formula": "m c_p", "capacity_j_per_k": c}))
            .collect();
        let time_constants: Vec<_> = net
            .links
            .iter()
            .map(|&(p, q, k)| {
                let c = g.capacities[p as usize].min(g.capacities[q as usize]);
                serde_json::json!({"between": format!("{} – {}", NODE_NAMES[p as usize], NODE_NAMES[q as usize]), "conductance_w_per_k": k, "smaller_capacity_over_conductance_s": c / k})
            })
            .collect();
        out.push(serde_json::json!({
            "bearing": b.name(),
            "inputs": inputs,
            "resistances": net.resistances,
            "capacities": capacities,
            "links": time_constants,
            "to_ambient_w_per_k": {"shaft": net.to_ambient[0], "housing": net.to_ambient[4]},
        }));
    }
    if out.is_empty() {
        return Err(UsageError("the case has no ball bearing with a thermal network (type = \"ball\", thermal.enabled)".into()).into());
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&serde_json::json!({"case": case.name, "bearings": out}))?);
        return Ok(());
    }
    for o in &out {
        println!("bearing '{}' — thermal network (section 2.3, Table 1; two entries corrected, docs/assumptions.md)", o["bearing"].as_str().unwrap_or(""));
        let inputs: Vec<String> = o["inputs"]
            .as_object()
            .into_iter()
            .flatten()
            .map(|(k, v)| format!("{k} = {}", v.as_f64().map_or(v.to_string(), |x| ((x * 1e9).round() / 1e9).to_string())))
            .collect();
        println!("  inputs: {}", inputs.join(", "));
        println!("  {:<10} {:>12}  {:<52} {}", "resistance", "K/W", "formula", "between");
        for r in o["resistances"].as_array().into_iter().flatten() {
            println!(
                "  {:<10} {:>12.5e}  {:<52} {}",
                r["symbol"].as_str().unwrap_or(""),
                r["value_k_per_w"].as_f64().unwrap_or(f64::NAN),
                r["formula"].as_str().unwrap_or(""),
                r["between"].as_str().unwrap_or("")
            );
        }
        println!("  {:<10} {:>10} {:>12}", "node", "mass kg", "m c_p J/K");
        for c in o["capacities"].as_array().into_iter().flatten() {
            println!(
                "  {:<10} {:>10.4} {:>12.2}",
                c["node"].as_str().unwrap_or(""),
                c["mass_kg"].as_f64().unwrap_or(f64::NAN),
                c["capacity_j_per_k"].as_f64().unwrap_or(f64::NAN)
            );
        }
        for l in o["links"].as_array().into_iter().flatten() {
            println!(
                "  link {:<24} {:>10.4} W/K   time constant (smaller capacity) {:>9.2} s",
                l["between"].as_str().unwrap_or(""),
                l["conductance_w_per_k"].as_f64().unwrap_or(f64::NAN),
                l["smaller_capacity_over_conductance_s"].as_f64().unwrap_or(f64::NAN)
            );
        }
        println!("  to ambient: shaft {:.4} W/K, housing {:.4} W/K", o["to_ambient_w_per_k"]["shaft"], o["to_ambient_w_per_k"]["housing"]);
    }
    Ok(())
}
