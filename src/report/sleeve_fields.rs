//! Field plots of a sleeve bearing (Figs. 81, 83, 88, 90): von Mises stress
//! per element and temperature rise over the mesh, at the instant of peak
//! contact force and at the end of the drop, as SVG and PNG.

use std::path::Path;

use plotters::prelude::*;

use crate::case::BuiltCase;
use crate::model::bearing::AuxBearing;
use crate::model::bearing::sleeve::SleeveBearing;
use crate::sim::{BearingSnapshot, DropResult};

use super::png::{PlotResult, save_both};

/// Writes `sleeve_von_mises_<bearing>_{peak,end}` and
/// `sleeve_temperature_<bearing>_{peak,end}` (SVG and PNG) for every sleeve bearing.
pub fn write_sleeve_field_plots(dir: &Path, case: &BuiltCase, result: &DropResult) -> PlotResult {
    let mut written = Vec::new();
    for (b, (peak, end)) in case.model.bearings.iter().zip(&result.snapshots) {
        let AuxBearing::Sleeve(sleeve) = b else { continue };
        for (label, snap) in [("peak", peak), ("end", end)] {
            written.extend(field_plots(dir, &case.name, sleeve, label, snap)?);
        }
    }
    Ok(written)
}

fn field_plots(dir: &Path, case: &str, s: &SleeveBearing, label: &str, snap: &BearingSnapshot) -> PlotResult {
    let fields = s.fields(&snap.port, &snap.states);
    let mesh = &s.structure.mesh;
    let when = if label == "peak" { "peak contact force" } else { "end of the drop" };
    let stress: Vec<f64> = fields.von_mises.iter().map(|v| v * 1e-6).collect();
    let temperature: Vec<f64> = mesh.elements.iter().map(|e| e.iter().map(|&k| fields.temperature_rise[k]).sum::<f64>() / 4.0).collect();
    let mut out = Vec::new();
    let yield_mpa = s.material.yield_strength * 1e-6;
    let peak_stress = stress.iter().copied().fold(0.0, f64::max);
    let flag = if peak_stress > yield_mpa { format!(", above yield ({yield_mpa:.0} MPa)") } else { String::new() };
    out.extend(mesh_plot(
        &dir.join(format!("sleeve_von_mises_{}_{label}.svg", s.name)),
        &format!("{case} '{}': von Mises stress at the {when}, t = {:.4} s (max {peak_stress:.1} MPa{flag})", s.name, snap.t),
        "MPa",
        s,
        &stress,
    )?);
    if s.heat.is_some() {
        let hottest = fields.temperature_rise.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        out.extend(mesh_plot(
            &dir.join(format!("sleeve_temperature_{}_{label}.svg", s.name)),
            &format!("{case} '{}': temperature rise at the {when}, t = {:.4} s (hottest node {hottest:.1} K)", s.name, snap.t),
            "K",
            s,
            &temperature,
        )?);
    }
    Ok(out)
}

/// Viridis-like colour of `v` in [0, 1].
fn colour(v: f64) -> RGBColor {
    const STOPS: [(f64, [u8; 3]); 5] =
        [(0.0, [68, 1, 84]), (0.25, [59, 82, 139]), (0.5, [33, 145, 140]), (0.75, [94, 201, 98]), (1.0, [253, 231, 37])];
    let v = v.clamp(0.0, 1.0);
    let i = STOPS.iter().position(|s| s.0 >= v).unwrap_or(4).max(1);
    let (a, b) = (STOPS[i - 1], STOPS[i]);
    let f = (v - a.0) / (b.0 - a.0);
    let mix = |k: usize| (a.1[k] as f64 + f * (b.1[k] as f64 - a.1[k] as f64)).round() as u8;
    RGBColor(mix(0), mix(1), mix(2))
}

/// The mesh in mm with each element filled by its value, and a colour bar.
fn mesh_plot(path: &Path, title: &str, unit: &str, s: &SleeveBearing, values: &[f64]) -> PlotResult {
    let mesh = &s.structure.mesh;
    let r = mesh.outer_radius * 1e3 * 1.05;
    let (lo, hi) = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let span = if hi > lo { hi - lo } else { 1.0 };
    {
        let root = SVGBackend::new(path, (760, 640)).into_drawing_area();
        root.fill(&WHITE)?;
        let (plot, bar) = root.split_horizontally(640);
        let mut chart = ChartBuilder::on(&plot)
            .caption(title, ("sans-serif", 13))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(45)
            .build_cartesian_2d(-r..r, -r..r)?;
        chart.configure_mesh().x_desc("y [mm]").y_desc("z [mm]").disable_mesh().draw()?;
        for (e, &v) in mesh.elements.iter().zip(values) {
            let corners: Vec<(f64, f64)> = e.iter().map(|&k| (mesh.nodes[k][0] * 1e3, mesh.nodes[k][1] * 1e3)).collect();
            chart.draw_series(std::iter::once(Polygon::new(corners.clone(), colour((v - lo) / span).filled())))?;
            let mut outline = corners;
            outline.push(outline[0]);
            chart.draw_series(std::iter::once(PathElement::new(outline, BLACK.mix(0.25))))?;
        }
        // The colour bar.
        let steps = 40;
        let (top, bottom) = (60, 560);
        for i in 0..steps {
            let f = i as f64 / (steps - 1) as f64;
            let y0 = bottom - ((bottom - top) * i) / steps;
            let y1 = bottom - ((bottom - top) * (i + 1)) / steps;
            bar.draw(&Rectangle::new([(20, y1), (50, y0)], colour(f).filled()))?;
        }
        let style = ("sans-serif", 12).into_font();
        bar.draw(&Text::new(format!("{hi:.3} {unit}"), (10, top - 20), style.clone()))?;
        bar.draw(&Text::new(format!("{lo:.3} {unit}"), (10, bottom + 8), style))?;
        root.present()?;
    }
    save_both(path)
}
