//! `catcher simulate CASE --out DIR [--set PATH=VALUE]...`

use std::path::PathBuf;

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};

use catcher::report;
use catcher::sim::{DropStatus, simulate_drop};

use super::CaseArgs;

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub case: CaseArgs,
    /// Output directory for summary.json, history.csv and the SVG plots.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let case = a.case.load()?;
    for n in &case.notes {
        eprintln!("note: {n}");
    }
    std::fs::create_dir_all(&a.out).with_context(|| format!("cannot create output directory {}", a.out.display()))?;
    let duration = case.settings.duration;
    let bar = if a.quiet { ProgressBar::hidden() } else { ProgressBar::new(1000) };
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {percent:>3}% {elapsed_precise} eta {eta}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_message(format!("simulating {} ({duration} s)", case.name));
    let mut progress = |t: f64| bar.set_position((t / duration * 1000.0) as u64);
    let result = simulate_drop(&case.name, case.model.clone(), &case.settings, &mut progress);
    bar.finish_and_clear();

    report::write_drop(&a.out, &case, &result).context("cannot write results")?;
    let s = &result.summary;
    println!(
        "{}: {} — {:.4} s simulated in {:.2} s wall ({} steps, {} RHS evaluations)",
        s.case,
        match s.status {
            DropStatus::Completed => "completed",
            DropStatus::Diverged => "DIVERGED",
        },
        s.simulated_time_s,
        s.wall_time_s,
        s.steps,
        s.rhs_evaluations
    );
    for b in &s.bearings {
        println!(
            "  bearing {:<8} peak force {:>9.1} N  max penetration {:>7.2} µm  backward whirl {} ({:.3} s, min whirl {:.1} Hz)  race spin-up {}",
            b.name,
            b.peak_contact_force_n,
            b.max_penetration_m * 1e6,
            if b.backward_whirl { "YES" } else { "no" },
            b.backward_whirl_duration_s,
            b.min_whirl_frequency_hz,
            b.race_spin_up_time_s.map_or("not reached".to_string(), |t| format!("{t:.4} s")),
        );
    }
    if let Some(life) = s.fatigue_life_drops {
        let calibrated = s.fatigue_life_drops_calibrated.map_or(String::new(), |c| format!("; calibrated S–N curve: {c:.4e} drops"));
        println!(
            "  fatigue life {:.4e} drops of {} s, published S–N curve{calibrated} (max sub-surface shear {:.0} MPa)",
            life,
            s.drop_duration_s,
            s.max_subsurface_shear_pa.unwrap_or(0.0) * 1e-6
        );
    }
    for b in &s.bearings {
        if let Some(rise) = b.max_temperature_rise_k {
            println!(
                "  bearing {:<8} heat: shaft sliding {:.1} J, load drag {:.1} J, viscous drag {:.1} J; max temperature rise {:.2} K",
                b.name, b.friction_energy_j, b.load_drag_energy_j, b.viscous_drag_energy_j, rise
            );
        }
    }
    for b in &s.bearings {
        if let (Some(stress), Some(y)) = (b.max_von_mises_pa, b.yield_strength_pa) {
            let flag = if stress > y { "ABOVE yield: the sleeve yields, its elastic model no longer holds there" } else { "below yield" };
            println!(
                "  bearing {:<8} sleeve: max excursion {:.2} µm, max von Mises {:.1} MPa ({flag}, {:.0} MPa)",
                b.name,
                b.max_excursion_m * 1e6,
                stress * 1e-6,
                y * 1e-6
            );
        }
    }
    println!("  max deflection ratio {:.3}, final rotor speed {:.0} rpm", s.max_deflection_ratio, s.final_rotor_speed_rpm);
    println!("  results in {}", a.out.display());
    if let Some(e) = &s.error {
        anyhow::bail!("simulation diverged: {e}");
    }
    Ok(())
}
