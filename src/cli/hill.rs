//! `catcher hill CASE.toml [--natural-frequency-hz F] [--damping-ratio Z] [--loose-fraction F] [--speeds-rpm A,B] [--json]`.

use std::path::PathBuf;

use catcher::analysis::hill::{HillChart, rotor_ab_multiplier, text_alpha_gamma};
use catcher::analysis::spectrum::{Window, amplitude_spectrum};
use catcher::case::Override;
use catcher::report::{parse_history_csv, write_hill_plot};
use catcher::sim::{history_table, simulate_drop};

use super::{CaseArgs, UsageError, parse_list};

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub case: CaseArgs,
    /// Natural frequency of the rotor resting on its AB, Hz. Default: measured
    /// as the text did (section 7.3), from a 0 rpm drop of the case.
    #[arg(long)]
    pub natural_frequency_hz: Option<f64>,
    /// Damping ratio ζ of the rotor on the AB (eq. 119). It narrows the tongues' tips, not their places.
    #[arg(long, default_value_t = 0.02)]
    pub damping_ratio: f64,
    /// Fraction of each revolution the rotor is out of contact (Fig. 110: 0.3).
    #[arg(long, default_value_t = 0.3)]
    pub loose_fraction: f64,
    /// Further operating points, rpm (the case's drop speed is always one).
    #[arg(long)]
    pub speeds_rpm: Option<String>,
    /// Span of the 0 rpm drop that measures the natural frequency, s.
    #[arg(long, default_value_t = 0.6)]
    pub bounce_duration_s: f64,
    /// Output directory for hill.svg/png and hill.json.
    #[arg(long, default_value = "hill")]
    pub out: PathBuf,
    #[arg(long)]
    pub json: bool,
}

/// The rotor's natural frequency on the AB from a 0 rpm drop: the dominant
/// frequency of the first bearing's vertical displacement after the first
/// bounces (from a third of the span on), as the text measured 55.94 Hz (Fig. 113).
fn bounce_frequency(a: &Args) -> anyhow::Result<(f64, String)> {
    let mut overrides: Vec<Override> = a.case.overrides.iter().map(|s| s.parse()).collect::<Result<_, catcher::case::CaseError>>()?;
    overrides.push(Override::new("drop.speed_rpm", toml::Value::Float(0.0)));
    overrides.push(Override::new("drop.duration_s", toml::Value::Float(a.bounce_duration_s)));
    let case = catcher::case::load(&a.case.case, &overrides)?;
    let result = simulate_drop(&case.name, case.model.clone(), &case.settings, &mut |_| {});
    if let Some(e) = &result.summary.error {
        anyhow::bail!("the 0 rpm drop that measures the natural frequency failed: {e} (give --natural-frequency-hz)");
    }
    let cols = parse_history_csv(&history_table(&case.model, &result.history, 1)).map_err(|e| anyhow::anyhow!(e))?;
    let t = &cols.iter().find(|(h, _)| h == "time_s").ok_or_else(|| anyhow::anyhow!("no time column"))?.1;
    let (name, z) = cols.iter().find(|(h, _)| h.ends_with("_shaft_z_m")).ok_or_else(|| anyhow::anyhow!("the case has no bearing"))?;
    let from = a.bounce_duration_s / 3.0;
    let keep: Vec<f64> = t.iter().zip(z).filter(|(t, _)| **t >= from).map(|(_, z)| *z).collect();
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    let f = amplitude_spectrum(&keep, dt, Window::Hann)
        .dominant_frequency(2.0)
        .ok_or_else(|| anyhow::anyhow!("no vibration in the 0 rpm drop to measure"))?;
    Ok((f, format!("dominant frequency of {} after {from:.2} s of a {:.2} s drop at 0 rpm", name, a.bounce_duration_s)))
}

pub fn run(a: Args) -> anyhow::Result<()> {
    if !(a.damping_ratio.is_finite() && (0.0..1.0).contains(&a.damping_ratio)) {
        return Err(UsageError(format!("--damping-ratio: {} is not in [0, 1)", a.damping_ratio)).into());
    }
    if !(a.loose_fraction.is_finite() && (0.0..1.0).contains(&a.loose_fraction)) {
        return Err(UsageError(format!("--loose-fraction: {} is not in [0, 1)", a.loose_fraction)).into());
    }
    if let Some(f) = a.natural_frequency_hz.filter(|f| !(f.is_finite() && *f > 0.0)) {
        return Err(UsageError(format!("--natural-frequency-hz: {f} must be > 0")).into());
    }
    if !(a.bounce_duration_s.is_finite() && a.bounce_duration_s > 0.05) {
        return Err(UsageError(format!("--bounce-duration-s: {} must be > 0.05", a.bounce_duration_s)).into());
    }
    let extra = a.speeds_rpm.as_deref().map(|s| parse_list("--speeds-rpm", s)).transpose()?.unwrap_or_default();
    if let Some(s) = extra.iter().find(|s| !(s.is_finite() && **s > 0.0)) {
        return Err(UsageError(format!("--speeds-rpm: {s} must be > 0")).into());
    }
    let case = a.case.load()?;
    let (fn_hz, source) = match a.natural_frequency_hz {
        Some(f) => (f, "given (--natural-frequency-hz)".to_string()),
        None => bounce_frequency(&a)?,
    };
    let drop_rpm = case.model.drop_speed * 60.0 / (2.0 * std::f64::consts::PI);
    let mut points: Vec<(String, f64)> = vec![(format!("drop {drop_rpm:.0} rpm"), drop_rpm)];
    points.extend(extra.iter().map(|s| (format!("{s:.0} rpm"), *s)));
    let ratio = |rpm: f64| rpm / 60.0 / fn_hz;
    // The chart spans the tongues (below ω/ω_n = 2) and every operating point.
    let top = points.iter().map(|(_, rpm)| ratio(*rpm) * 1.1).fold(3.0, f64::max).min(30.0);
    let speed: Vec<f64> = (0..=400).map(|i| 0.3 + (top - 0.3) * i as f64 / 400.0).collect();
    let loose: Vec<f64> = (0..=60).map(|i| 0.01 * i as f64).collect();
    let chart = HillChart::compute(a.damping_ratio, speed, loose);
    let at_f = HillChart::compute(a.damping_ratio, (0..=4000).map(|i| 0.3 + (top - 0.3) * i as f64 / 4000.0).collect(), vec![a.loose_fraction]);
    let bands = at_f.unstable_bands(0);
    let judged: Vec<serde_json::Value> = points
        .iter()
        .map(|(label, rpm)| {
            let s = ratio(*rpm);
            let m = rotor_ab_multiplier(s, a.damping_ratio, a.loose_fraction);
            let (alpha, gamma) = text_alpha_gamma(s, a.loose_fraction);
            serde_json::json!({"label": label, "speed_rpm": rpm, "speed_ratio": s, "max_multiplier": m, "stable": m <= 1.0, "alpha": alpha, "gamma": gamma})
        })
        .collect();
    std::fs::create_dir_all(&a.out)?;
    let marks: Vec<(String, f64, f64)> = points.iter().map(|(l, rpm)| (l.clone(), ratio(*rpm), a.loose_fraction)).collect();
    let title = format!("Mathieu–Hill stability of the rotor on its AB: f_n {fn_hz:.2} Hz, ζ {}", a.damping_ratio);
    let written = write_hill_plot(&a.out, &title, &chart, &marks).map_err(|e| anyhow::anyhow!("{e}"))?;
    let report = serde_json::json!({
        "case": case.name,
        "natural_frequency_hz": fn_hz,
        "natural_frequency_source": source,
        "damping_ratio": a.damping_ratio,
        "loose_fraction": a.loose_fraction,
        "unstable_speed_ratio_bands": bands,
        "unstable_speed_rpm_bands": bands.iter().map(|(lo, hi)| [lo * fn_hz * 60.0, hi * fn_hz * 60.0]).collect::<Vec<_>>(),
        "points": judged,
        "chart": chart,
    });
    std::fs::write(a.out.join("hill.json"), serde_json::to_string_pretty(&report)? + "\n")?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    println!("natural frequency on the AB: {fn_hz:.2} Hz ({source})");
    println!("unstable (parametric resonance) at {:.0} % of each revolution out of contact, ζ = {}:", a.loose_fraction * 100.0, a.damping_ratio);
    for (lo, hi) in &bands {
        println!("  ω/ω_n {lo:.3} – {hi:.3}  ({:.0} – {:.0} rpm)", lo * fn_hz * 60.0, hi * fn_hz * 60.0);
    }
    for p in &judged {
        println!(
            "  {}: ω/ω_n {:.3}, largest Floquet multiplier {:.4} → {}",
            p["label"].as_str().unwrap_or(""),
            p["speed_ratio"].as_f64().unwrap_or(0.0),
            p["max_multiplier"].as_f64().unwrap_or(0.0),
            if p["stable"].as_bool() == Some(true) { "stable" } else { "UNSTABLE" }
        );
    }
    for f in written {
        println!("  wrote {}", f.display());
    }
    println!("  wrote {}", a.out.join("hill.json").display());
    Ok(())
}
