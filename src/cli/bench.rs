//! `catcher bench [CASE] [--duration-s T]`: wall time per simulated second,
//! steps and RHS evaluations per simulated second, and the cost of one RHS.

use std::path::PathBuf;
use std::time::Instant;

use catcher::case::Override;
use catcher::sim::{DropSystem, OdeSystem, simulate_drop};

use super::UsageError;

#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Args {
    #[command(subcommand)]
    pub what: Option<BenchCommand>,
    /// Case to measure.
    #[arg(default_value = "studies/cases/ring-fixed-mu035.toml")]
    pub case: PathBuf,
    /// Simulated span, s (default: the case's duration).
    #[arg(long)]
    pub duration_s: Option<f64>,
    /// Override case fields, as for `simulate`.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub overrides: Vec<String>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(clap::Subcommand, Debug)]
pub enum BenchCommand {
    /// The optimiser on standard test functions (Branin, Hartmann-6, ZDT1, Gramacy).
    Optimizer(super::bench_optimizer::Args),
}

pub fn run(a: Args) -> anyhow::Result<()> {
    if let Some(BenchCommand::Optimizer(o)) = a.what {
        return super::bench_optimizer::run(o);
    }
    let mut overrides: Vec<Override> = a.overrides.iter().map(|s| s.parse()).collect::<Result<_, _>>()?;
    if let Some(d) = a.duration_s {
        if !(d > 0.0) {
            return Err(UsageError(format!("--duration-s must be > 0, got {d}")).into());
        }
        overrides.push(Override::new("drop.duration_s", toml::Value::Float(d)));
    }
    let case = catcher::case::load(&a.case, &overrides)?;

    // The drop itself, then the cost of one right-hand side measured in isolation
    // at its last state (in contact for the whirl cases), and its split: the rotor
    // alone, with the bearings' mechanics, with heat.
    let system = DropSystem::new(case.model.clone(), case.settings.modal_cutoff_hz);
    let result = simulate_drop(&case.name, case.model.clone(), &case.settings, &mut |_| {});
    let y_end = result.final_state.clone();
    let rhs_cost = |model: catcher::sim::DropModel, at_end: bool| {
        let sys = DropSystem::new(model, case.settings.modal_cutoff_hz);
        let y = if at_end { y_end.clone() } else { sys.initial_state() };
        let mut dy = vec![0.0; sys.dim()];
        let n_rhs = if std::env::var_os("X_PROFILE").is_some() { 10 } else { 50_000 };
        let t0 = Instant::now();
        for i in 0..n_rhs {
            sys.rhs(i as f64 * 1e-9, std::hint::black_box(&y), &mut dy);
            std::hint::black_box(&dy);
        }
        t0.elapsed().as_secs_f64() / n_rhs as f64 * 1e9
    };
    let rhs_ns = rhs_cost(case.model.clone(), true);
    let rest_ns = rhs_cost(case.model.clone(), false);
    let rotor_ns = rhs_cost(catcher::sim::DropModel { bearings: vec![], ..case.model.clone() }, false);
    let mut cold = case.model.clone();
    let mut has_heat = false;
    for b in &mut cold.bearings {
        if let catcher::model::bearing::AuxBearing::Ball(ball) = b {
            has_heat |= ball.thermal.is_some();
            ball.thermal = None;
        }
    }
    let mechanics_ns = if has_heat { rhs_cost(cold, false) } else { rest_ns };
    // Life bookkeeping per accepted step.
    let mut life_ns = 0.0;
    for (i, b) in case.model.bearings.iter().enumerate() {
        if let Some(mut tracker) = catcher::life::damage_tracker(b) {
            let x = system.bearing_states(&y_end, i).to_vec();
            let n = 100_000;
            let t0 = Instant::now();
            for k in 0..n {
                tracker.update(k as f64 * 1e-6, std::hint::black_box(&x));
            }
            life_ns += t0.elapsed().as_secs_f64() / n as f64 * 1e9;
        }
    }

    let s = &result.summary;
    let per_s = |v: f64| v / s.simulated_time_s;
    let figures = serde_json::json!({
        "case": s.case,
        "integrator": s.integrator,
        "modes_kept": s.modes_kept,
        "states": system.dim(),
        "simulated_time_s": s.simulated_time_s,
        "wall_time_s": s.wall_time_s,
        "wall_s_per_simulated_s": per_s(s.wall_time_s),
        "steps_per_simulated_s": per_s(s.steps as f64),
        "rhs_evaluations_per_simulated_s": per_s(s.rhs_evaluations as f64),
        "rhs_time_ns": rhs_ns,
        "rhs_time_at_drop_ns": rest_ns,
        "rhs_share_of_wall": s.rhs_evaluations as f64 * rhs_ns * 1e-9 / s.wall_time_s,
        "rhs_split_ns": {"rotor": rotor_ns, "bearing_mechanics": mechanics_ns - rotor_ns, "thermal": rest_ns - mechanics_ns},
        "life_bookkeeping_ns_per_step": life_ns,
        "status": s.status,
    });
    if a.json {
        println!("{}", serde_json::to_string_pretty(&figures)?);
    } else {
        println!("case                      {}", s.case);
        println!("integrator                {} ({} rotor modes, {} states)", s.integrator, s.modes_kept, system.dim());
        println!("simulated                 {:.4} s in {:.3} s wall", s.simulated_time_s, s.wall_time_s);
        println!("wall per simulated second {:.3} s", per_s(s.wall_time_s));
        println!("steps per simulated s     {:.0}", per_s(s.steps as f64));
        println!("RHS evals per simulated s {:.0}", per_s(s.rhs_evaluations as f64));
        println!("time per RHS evaluation   {rhs_ns:.0} ns (at the last state; {rest_ns:.0} ns at the drop)");
        println!("RHS share of wall time    {:.0} %", 100.0 * figures["rhs_share_of_wall"].as_f64().unwrap_or(0.0));
        println!(
            "RHS split at the drop     rotor {:.0} ns, bearing mechanics {:.0} ns, thermal {:.0} ns",
            rotor_ns,
            mechanics_ns - rotor_ns,
            rest_ns - mechanics_ns
        );
        println!(
            "life bookkeeping          {:.0} ns per step ({:.0} % of wall)",
            life_ns,
            100.0 * life_ns * 1e-9 * s.steps as f64 / s.wall_time_s
        );
    }
    Ok(())
}
