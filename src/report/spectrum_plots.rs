//! Plots of spectra (Figs. 106, 113), the coast-down waterfall with its 1X
//! and ½X lines, and the Mathieu–Hill stability chart (Fig. 111). SVG and PNG.

use std::path::Path;

use plotters::prelude::*;

use super::png::{PlotResult, save_both};
use crate::analysis::hill::HillChart;
use crate::analysis::spectrum::{Spectrogram, Spectrum};

fn band(s: &Spectrum, lo: f64, hi: f64) -> Vec<(f64, f64)> {
    s.frequency_hz.iter().zip(&s.amplitude).filter(|(f, _)| **f >= lo && **f <= hi).map(|(f, a)| (*f, *a)).collect()
}

/// `spectrum.svg/png`: vertical and horizontal displacement, contact force, and the orbit's full spectrum.
pub fn write_spectrum_plot(dir: &Path, title: &str, panels: &[(&str, &Spectrum, f64, f64)], marks: &[(String, f64)]) -> PlotResult {
    let path = dir.join("spectrum.svg");
    let root = SVGBackend::new(&path, (900, 300 * panels.len() as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    let areas = root.split_evenly((panels.len(), 1));
    for (k, ((label, s, lo, hi), area)) in panels.iter().zip(areas.iter()).enumerate() {
        let pts = band(s, *lo, *hi);
        let top = pts.iter().map(|p| p.1).fold(0.0, f64::max).max(1e-300) * 1.1;
        let mut chart = ChartBuilder::on(area)
            .caption(if k == 0 { title.to_string() } else { String::new() }, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(80)
            .build_cartesian_2d(*lo..*hi, 0.0..top)?;
        chart.configure_mesh().x_desc("frequency [Hz]").y_desc(*label).y_label_formatter(&|v| format!("{v:.2e}")).draw()?;
        chart.draw_series(LineSeries::new(pts, RGBColor(31, 119, 180).stroke_width(1)))?;
        for (name, f) in marks {
            for sign in [1.0, -1.0] {
                let x = sign * f;
                if x >= *lo && x <= *hi {
                    chart.draw_series([PathElement::new(vec![(x, 0.0), (x, top)], RGBColor(200, 60, 50).mix(0.6))])?;
                    chart.draw_series([Text::new(name.clone(), (x, top * 0.95), ("sans-serif", 12).into_font().color(&RGBColor(200, 60, 50)))])?;
                }
            }
        }
    }
    root.present()?;
    save_both(&path)
}

/// `waterfall.svg/png`: the spectrogram (log amplitude) with the rotor's 1X and ½X.
pub fn write_waterfall_plot(dir: &Path, title: &str, sg: &Spectrogram, speed_hz: &[(f64, f64)], max_hz: f64) -> PlotResult {
    let path = dir.join("waterfall.svg");
    let root = SVGBackend::new(&path, (900, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let (t0, t1) = (sg.time_s.first().copied().unwrap_or(0.0), sg.time_s.last().copied().unwrap_or(1.0).max(1e-9));
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(t0..t1 + 1e-9, 0.0..max_hz)?;
    chart.configure_mesh().x_desc("time [s]").y_desc("frequency [Hz]").draw()?;
    let peak = sg.amplitude.iter().flatten().cloned().fold(0.0, f64::max).max(1e-300);
    let dt = if sg.time_s.len() > 1 { sg.time_s[1] - sg.time_s[0] } else { 1.0 };
    let df = if sg.frequency_hz.len() > 1 { sg.frequency_hz[1] - sg.frequency_hz[0] } else { 1.0 };
    for (i, &t) in sg.time_s.iter().enumerate() {
        for (k, &f) in sg.frequency_hz.iter().enumerate().filter(|(_, f)| **f <= max_hz) {
            let level = ((sg.amplitude[i][k] / peak).max(1e-4).log10() / 4.0 + 1.0).clamp(0.0, 1.0);
            if level <= 0.0 {
                continue;
            }
            let c = RGBColor((255.0 * level) as u8, (255.0 * (1.0 - (level - 0.5).abs() * 2.0)) as u8, (255.0 * (1.0 - level)) as u8);
            chart.draw_series([Rectangle::new([(t - dt / 2.0, f - df / 2.0), (t + dt / 2.0, f + df / 2.0)], c.mix(level).filled())])?;
        }
    }
    for (name, factor, color) in [("1X", 1.0, BLACK), ("½X", 0.5, RGBColor(90, 90, 90))] {
        chart
            .draw_series(LineSeries::new(speed_hz.iter().map(|(t, f)| (*t, f * factor)).filter(|p| p.1 <= max_hz), color.stroke_width(2)))?
            .label(name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2)));
    }
    chart.configure_series_labels().border_style(BLACK).background_style(WHITE.mix(0.85)).draw()?;
    root.present()?;
    save_both(&path)
}

/// `hill.svg/png`: the largest Floquet multiplier over speed ratio and loose
/// fraction, unstable cells in red, with the operating points.
pub fn write_hill_plot(dir: &Path, title: &str, chart_data: &HillChart, points: &[(String, f64, f64)]) -> PlotResult {
    let path = dir.join("hill.svg");
    let root = SVGBackend::new(&path, (900, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let (xs, ys) = (&chart_data.speed_ratio, &chart_data.loose_fraction);
    let (x0, x1) = (xs[0], *xs.last().unwrap_or(&1.0));
    let (y0, y1) = (ys[0], *ys.last().unwrap_or(&1.0));
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart.configure_mesh().x_desc("spin / natural frequency  ω/ω_n").y_desc("fraction of a revolution out of contact").draw()?;
    let dx = (x1 - x0) / (xs.len().max(2) - 1) as f64;
    let dy = (y1 - y0) / (ys.len().max(2) - 1) as f64;
    for (iy, &y) in ys.iter().enumerate() {
        for (ix, &x) in xs.iter().enumerate() {
            let m = chart_data.max_multiplier[iy][ix];
            let color = if m > 1.0 {
                let s = ((m.ln() / 1.0).min(1.0) * 155.0) as u8;
                RGBColor(255, 155 - s, 155 - s)
            } else {
                let s = ((1.0 - m) * 120.0).min(120.0) as u8;
                RGBColor(235 - s / 2, 245 - s / 4, 255)
            };
            chart.draw_series([Rectangle::new([(x - dx / 2.0, y - dy / 2.0), (x + dx / 2.0, y + dy / 2.0)], color.filled())])?;
        }
    }
    for (name, x, y) in points {
        chart.draw_series([Circle::new((*x, *y), 6, BLACK.filled())])?;
        chart.draw_series([Text::new(name.clone(), (*x + 0.02 * (x1 - x0), *y + 0.02 * (y1 - y0)), ("sans-serif", 13).into_font())])?;
    }
    root.present()?;
    save_both(&path)
}
