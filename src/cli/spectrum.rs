//! `catcher spectrum RUN_DIR [--bearing NAME | --node N] [--window hann|none] [--from-s T] [--to-s T] [--waterfall] [--json]`.

use std::path::PathBuf;

use anyhow::Context;

use catcher::analysis::spectrum::{Spectrum, Window, amplitude_spectrum, full_spectrum, spectrogram};
use catcher::report::{parse_history_csv, write_spectrum_plot, write_waterfall_plot};

use super::UsageError;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// A drop's output directory (`catcher simulate --out DIR`): history.csv and summary.json.
    pub run_dir: PathBuf,
    /// Bearing by name (default: the first).
    #[arg(long, conflicts_with = "node")]
    pub bearing: Option<String>,
    /// Bearing by rotor node.
    #[arg(long)]
    pub node: Option<usize>,
    /// Taper: hann or none.
    #[arg(long, default_value = "hann")]
    pub window: String,
    /// Start of the analysed span, s (e.g. after the first bounces).
    #[arg(long, default_value_t = 0.0)]
    pub from_s: f64,
    /// End of the analysed span, s (default: the end).
    #[arg(long)]
    pub to_s: Option<f64>,
    /// Also the waterfall (spectrogram vs time, with the rotor's 1X and ½X): waterfall.svg/png/csv.
    #[arg(long)]
    pub waterfall: bool,
    /// Segment length of the waterfall, s.
    #[arg(long, default_value_t = 0.5)]
    pub segment_s: f64,
    /// Output directory (default: RUN_DIR).
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[arg(long)]
    pub json: bool,
}

/// The analysed bearing's signals.
pub struct Signals {
    pub bearing: String,
    pub node: Option<usize>,
    pub dt: f64,
    pub time: Vec<f64>,
    pub speed_hz: Vec<f64>,
    pub horizontal: Vec<f64>,
    pub vertical: Vec<f64>,
    pub force: Vec<f64>,
}

/// Reads the bearing's columns of RUN_DIR/history.csv between `from_s` and `to_s`.
pub fn read_signals(dir: &std::path::Path, bearing: Option<&str>, node: Option<usize>, from_s: f64, to_s: Option<f64>) -> anyhow::Result<Signals> {
    let path = dir.join("history.csv");
    if !dir.is_dir() {
        return Err(UsageError(format!("RUN_DIR: {} is not a directory (give the --out directory of `catcher simulate`)", dir.display())).into());
    }
    if !path.is_file() {
        return Err(UsageError(format!("RUN_DIR: {} has no history.csv (give the --out directory of `catcher simulate`)", dir.display())).into());
    }
    let text = std::fs::read_to_string(&path).with_context(|| format!("cannot read {}", path.display()))?;
    let cols = parse_history_csv(&text).map_err(|e| UsageError(format!("{}: {e}", path.display())))?;
    let col = |name: &str| cols.iter().find(|(h, _)| h == name).map(|(_, v)| v.clone());
    let names: Vec<String> = cols.iter().filter_map(|(h, _)| h.strip_suffix("_shaft_y_m").map(String::from)).collect();
    let summary: Option<serde_json::Value> = std::fs::read_to_string(dir.join("summary.json")).ok().and_then(|t| serde_json::from_str(&t).ok());
    let node_of = |b: &str| {
        summary.as_ref()?["bearings"].as_array()?.iter().find(|x| x["name"] == b)?["node"].as_u64().map(|n| n as usize)
    };
    let bearing = match (bearing, node) {
        (Some(b), _) => names.iter().find(|n| *n == b).cloned().ok_or_else(|| UsageError(format!("--bearing: no bearing '{b}' in {} (bearings: {})", path.display(), names.join(", "))))?,
        (None, Some(n)) => names.iter().find(|b| node_of(b) == Some(n)).cloned().ok_or_else(|| {
            let nodes: Vec<String> = names.iter().map(|b| format!("{b} at node {}", node_of(b).map_or("?".into(), |n| n.to_string()))).collect();
            UsageError(format!("--node: no bearing at node {n} ({})", nodes.join(", ")))
        })?,
        (None, None) => names.first().cloned().ok_or_else(|| UsageError(format!("{}: no bearing columns", path.display())))?,
    };
    let time = col("time_s").ok_or_else(|| UsageError(format!("{}: no time_s column", path.display())))?;
    let keep: Vec<usize> = (0..time.len()).filter(|&i| time[i] >= from_s && to_s.is_none_or(|t| time[i] <= t)).collect();
    if keep.len() < 16 {
        return Err(UsageError(format!("--from-s {from_s} --to-s {to_s:?}: {} samples in the span, need at least 16", keep.len())).into());
    }
    let pick = |v: Vec<f64>| keep.iter().map(|&i| v[i]).collect::<Vec<f64>>();
    let get = |suffix: &str| col(&format!("{bearing}_{suffix}")).map(pick).ok_or_else(|| UsageError(format!("{}: no column {bearing}_{suffix}", path.display())));
    let t = pick(time.clone());
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    Ok(Signals {
        node: node_of(&bearing),
        dt,
        speed_hz: col("rotor_speed_rpm").map(pick).unwrap_or_default().iter().map(|r| r / 60.0).collect(),
        horizontal: get("shaft_y_m")?,
        vertical: get("shaft_z_m")?,
        force: get("contact_force_n")?,
        time: t,
        bearing,
    })
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let window = Window::parse(&a.window).ok_or_else(|| UsageError(format!("--window: '{}', expected hann or none", a.window)))?;
    if !(a.segment_s.is_finite() && a.segment_s > 0.0) {
        return Err(UsageError(format!("--segment-s: {} must be > 0", a.segment_s)).into());
    }
    if !(a.from_s.is_finite() && a.from_s >= 0.0) || a.to_s.is_some_and(|t| !(t > a.from_s)) {
        let to = a.to_s.map_or("the end".to_string(), |t| format!("{t}"));
        return Err(UsageError(format!("--from-s {} --to-s {to}: need 0 ≤ from-s < to-s", a.from_s)).into());
    }
    let s = read_signals(&a.run_dir, a.bearing.as_deref(), a.node, a.from_s, a.to_s)?;
    let out = a.out.clone().unwrap_or_else(|| a.run_dir.clone());
    std::fs::create_dir_all(&out)?;
    let vertical = amplitude_spectrum(&s.vertical, s.dt, window);
    let horizontal = amplitude_spectrum(&s.horizontal, s.dt, window);
    let force = amplitude_spectrum(&s.force, s.dt, window);
    let full = full_spectrum(&s.horizontal, &s.vertical, s.dt, window);
    let signed_peak = |sp: &Spectrum| {
        let k = (0..sp.amplitude.len()).filter(|&k| sp.frequency_hz[k].abs() >= 1.0).max_by(|&x, &y| sp.amplitude[x].total_cmp(&sp.amplitude[y]));
        k.map(|k| sp.frequency_hz[k])
    };
    let mean_speed = if s.speed_hz.is_empty() { None } else { Some(s.speed_hz.iter().sum::<f64>() / s.speed_hz.len() as f64) };
    let mut csv = String::from("frequency_hz,vertical_amplitude_m,horizontal_amplitude_m,contact_force_amplitude_n\n");
    for k in 0..vertical.frequency_hz.len() {
        csv.push_str(&format!("{},{:.6e},{:.6e},{:.6e}\n", vertical.frequency_hz[k], vertical.amplitude[k], horizontal.amplitude[k], force.amplitude[k]));
    }
    std::fs::write(out.join("spectrum.csv"), csv)?;
    let nyquist = 0.5 / s.dt;
    let top = mean_speed.map_or(nyquist, |f| (4.0 * f).max(200.0)).min(nyquist);
    let marks: Vec<(String, f64)> = mean_speed.filter(|f| *f > 0.0).map_or(vec![], |f| vec![("1X".into(), f), ("½X".into(), f / 2.0)]);
    let title = format!("{}: bearing {}, {:.3}–{:.3} s, {:?} window", a.run_dir.display(), s.bearing, s.time[0], s.time[s.time.len() - 1], window);
    let mut written = write_spectrum_plot(
        &out,
        &title,
        &[
            ("vertical displacement [m]", &vertical, 0.0, top),
            ("horizontal displacement [m]", &horizontal, 0.0, top),
            ("contact force [N]", &force, 0.0, top),
            ("full spectrum (+ forward, − backward) [m]", &full, -top, top),
        ],
        &marks,
    )
    .map_err(|e| anyhow::anyhow!("{e}"))?;
    if a.waterfall {
        let sg = spectrogram(&s.vertical, s.dt, a.segment_s, a.segment_s / 2.0, window);
        if sg.time_s.is_empty() {
            let span = s.time[s.time.len() - 1] - s.time[0];
            return Err(UsageError(format!(
                "--segment-s {}: a segment must hold at least 8 samples ({:.2e} s) and fit in the analysed span ({span:.3} s)",
                a.segment_s,
                8.0 * s.dt
            ))
            .into());
        }
        let speed: Vec<(f64, f64)> = s.time.iter().zip(&s.speed_hz).map(|(t, f)| (*t, *f)).collect();
        let mut wcsv = String::from("time_s");
        for f in &sg.frequency_hz {
            wcsv.push_str(&format!(",{f}"));
        }
        wcsv.push('\n');
        for (i, t) in sg.time_s.iter().enumerate() {
            wcsv.push_str(&format!("{t}"));
            for v in &sg.amplitude[i] {
                wcsv.push_str(&format!(",{v:.4e}"));
            }
            wcsv.push('\n');
        }
        std::fs::write(out.join("waterfall.csv"), wcsv)?;
        written.extend(write_waterfall_plot(&out, &format!("{}: vertical displacement, bearing {}", a.run_dir.display(), s.bearing), &sg, &speed, top).map_err(|e| anyhow::anyhow!("{e}"))?);
    }
    let report = serde_json::json!({
        "bearing": s.bearing,
        "node": s.node,
        "window": window,
        "samples": s.vertical.len(),
        "sample_rate_hz": 1.0 / s.dt,
        "from_s": s.time[0],
        "to_s": s.time[s.time.len() - 1],
        "resolution_hz": 1.0 / (s.vertical.len() as f64 * s.dt),
        "dominant_frequency_hz": vertical.dominant_frequency(1.0),
        "horizontal_dominant_frequency_hz": horizontal.dominant_frequency(1.0),
        "contact_force_dominant_frequency_hz": force.dominant_frequency(1.0),
        "whirl_frequency_hz": signed_peak(&full),
        "mean_rotor_speed_hz": mean_speed,
    });
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!(
            "bearing {}: dominant vertical frequency {} Hz, whirl {} Hz (full spectrum; < 0 backward), rotor 1X {} Hz; resolution {:.3} Hz",
            s.bearing,
            report["dominant_frequency_hz"].as_f64().map_or("–".into(), |f| format!("{f:.2}")),
            report["whirl_frequency_hz"].as_f64().map_or("–".into(), |f| format!("{f:.2}")),
            mean_speed.map_or("–".into(), |f| format!("{f:.2}")),
            report["resolution_hz"].as_f64().unwrap_or(0.0)
        );
        for p in written {
            println!("  wrote {}", p.display());
        }
        println!("  wrote {}", out.join("spectrum.csv").display());
    }
    Ok(())
}
