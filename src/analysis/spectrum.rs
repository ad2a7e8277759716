//! Spectra of a drop's history (section 7.2, Figs. 106 and 113): the
//! amplitude spectrum of one signal, the full spectrum of an orbit (forward
//! whirl at positive, backward at negative frequencies) and a spectrogram
//! for coast-downs. FFTs by rustfft; a Hann window by default, with the
//! amplitude corrected for the window's coherent gain so a sine of
//! amplitude A reads A.

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

/// Taper applied before the FFT.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Window {
    /// Hann (raised cosine): low leakage, for drops that do not hold a whole number of periods.
    Hann,
    /// Rectangular (no taper).
    None,
}

impl Window {
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "hann" => Some(Window::Hann),
            "none" | "rectangular" => Some(Window::None),
            _ => None,
        }
    }

    fn weights(self, n: usize) -> Vec<f64> {
        match self {
            Window::None => vec![1.0; n],
            Window::Hann => (0..n).map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / n as f64).cos()).collect(),
        }
    }
}

/// A one-sided amplitude spectrum: `amplitude[k]` at `frequency_hz[k]`.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Spectrum {
    pub frequency_hz: Vec<f64>,
    pub amplitude: Vec<f64>,
}

impl Spectrum {
    /// The frequency of the largest amplitude above `min_hz` (the mean, at 0 Hz, excluded).
    pub fn dominant_frequency(&self, min_hz: f64) -> Option<f64> {
        let k = (1..self.amplitude.len()).filter(|&k| self.frequency_hz[k] >= min_hz).max_by(|&a, &b| self.amplitude[a].total_cmp(&self.amplitude[b]))?;
        Some(refine_peak(&self.frequency_hz, &self.amplitude, k))
    }
}

/// The peak's frequency between bins, by a parabola through the log
/// amplitudes of the bin and its neighbours (exact for a Gaussian peak,
/// close for a Hann-windowed sine).
fn refine_peak(f: &[f64], a: &[f64], k: usize) -> f64 {
    if k == 0 || k + 1 >= a.len() || a[k - 1] <= 0.0 || a[k + 1] <= 0.0 {
        return f[k];
    }
    let (l, c, r) = (a[k - 1].ln(), a[k].ln(), a[k + 1].ln());
    let denom = l - 2.0 * c + r;
    if denom.abs() < 1e-300 {
        return f[k];
    }
    let shift = 0.5 * (l - r) / denom;
    f[k] + shift.clamp(-0.5, 0.5) * (f[1] - f[0])
}

fn fft(data: &mut [Complex<f64>]) {
    FftPlanner::new().plan_fft_forward(data.len()).process(data);
}

/// The amplitude spectrum of `signal` sampled every `dt` s, its mean removed.
pub fn amplitude_spectrum(signal: &[f64], dt: f64, window: Window) -> Spectrum {
    let n = signal.len();
    let mean = signal.iter().sum::<f64>() / n.max(1) as f64;
    let w = window.weights(n);
    let gain: f64 = w.iter().sum::<f64>() / n.max(1) as f64;
    let mut data: Vec<Complex<f64>> = signal.iter().zip(&w).map(|(x, w)| Complex::new((x - mean) * w, 0.0)).collect();
    fft(&mut data);
    let half = n / 2 + 1;
    let scale = |k: usize| if k == 0 || (n % 2 == 0 && k == n / 2) { 1.0 } else { 2.0 };
    Spectrum {
        frequency_hz: (0..half).map(|k| k as f64 / (n as f64 * dt)).collect(),
        amplitude: (0..half).map(|k| scale(k) * data[k].norm() / (n as f64 * gain)).collect(),
    }
}

/// The full spectrum of an orbit (y, z): the FFT of y + i z. Positive
/// frequencies are forward whirl (the spin's sense, y → z), negative ones
/// backward whirl; the amplitude is the radius of that circular component.
pub fn full_spectrum(y: &[f64], z: &[f64], dt: f64, window: Window) -> Spectrum {
    let n = y.len().min(z.len());
    let (my, mz) = (y[..n].iter().sum::<f64>() / n.max(1) as f64, z[..n].iter().sum::<f64>() / n.max(1) as f64);
    let w = window.weights(n);
    let gain: f64 = w.iter().sum::<f64>() / n.max(1) as f64;
    let mut data: Vec<Complex<f64>> = (0..n).map(|i| Complex::new((y[i] - my) * w[i], (z[i] - mz) * w[i])).collect();
    fft(&mut data);
    // Reorder to ascending frequency: −fs/2 … fs/2.
    let order: Vec<usize> = (0..n).map(|i| (i + n.div_ceil(2)) % n).collect();
    let freq = |k: usize| if k < n.div_ceil(2) { k as f64 } else { k as f64 - n as f64 } / (n as f64 * dt);
    Spectrum {
        frequency_hz: order.iter().map(|&k| freq(k)).collect(),
        amplitude: order.iter().map(|&k| data[k].norm() / (n as f64 * gain)).collect(),
    }
}

/// A spectrogram: amplitude spectra of `window_s`-long segments, one every `step_s`.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Spectrogram {
    /// Segment centres, s.
    pub time_s: Vec<f64>,
    pub frequency_hz: Vec<f64>,
    /// `amplitude[segment][bin]`.
    pub amplitude: Vec<Vec<f64>>,
}

/// Empty when a segment would hold fewer than 8 samples or more than the signal.
pub fn spectrogram(signal: &[f64], dt: f64, window_s: f64, step_s: f64, window: Window) -> Spectrogram {
    let len = (window_s / dt).round() as usize;
    let step = ((step_s / dt).round() as usize).max(1);
    let mut out = Spectrogram { time_s: vec![], frequency_hz: vec![], amplitude: vec![] };
    if len < 8 || len > signal.len() {
        return out;
    }
    let mut start = 0;
    while start + len <= signal.len() {
        let s = amplitude_spectrum(&signal[start..start + len], dt, window);
        if out.frequency_hz.is_empty() {
            out.frequency_hz = s.frequency_hz.clone();
        }
        out.time_s.push((start as f64 + len as f64 / 2.0) * dt);
        out.amplitude.push(s.amplitude);
        start += step;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine(f: f64, a: f64, dt: f64, n: usize) -> Vec<f64> {
        (0..n).map(|i| a * (2.0 * std::f64::consts::PI * f * i as f64 * dt).sin() + 0.3).collect()
    }

    #[test]
    fn a_sine_reads_its_frequency_and_amplitude() {
        let dt = 1e-3;
        for window in [Window::Hann, Window::None] {
            // 55.94 Hz is not a bin of a 2 s record (0.5 Hz bins): the peak is refined between bins.
            let s = amplitude_spectrum(&sine(55.94, 2e-5, dt, 2000), dt, window);
            let f = s.dominant_frequency(1.0).unwrap();
            assert!((f - 55.94).abs() < 0.05, "{window:?}: {f}");
            let on_bin = amplitude_spectrum(&sine(50.0, 2e-5, dt, 2000), dt, window);
            let peak = on_bin.amplitude.iter().cloned().fold(0.0, f64::max);
            assert!((peak - 2e-5).abs() < 1e-3 * 2e-5, "{window:?}: amplitude {peak}");
        }
    }

    /// A rig-like signal of three tones (½X at 48 Hz, 1X at 96 Hz and the bounce
    /// at 56 Hz, all on bins of the 4 s record): each reads its own amplitude,
    /// and the largest is the dominant one.
    #[test]
    fn a_multi_tone_signal_reads_each_tone() {
        let (dt, n) = (1e-3, 4000);
        let tones = [(48.0, 1e-4), (96.0, 4e-5), (56.0, 2e-5)];
        let x: Vec<f64> = (0..n)
            .map(|i| tones.iter().map(|&(f, a)| a * (2.0 * std::f64::consts::PI * f * i as f64 * dt).sin()).sum::<f64>() - 1e-5)
            .collect();
        for window in [Window::Hann, Window::None] {
            let s = amplitude_spectrum(&x, dt, window);
            for &(f, a) in &tones {
                let k = s.frequency_hz.iter().position(|&v| (v - f).abs() < 1e-9).expect("the tone is a bin");
                assert!((s.amplitude[k] / a - 1.0).abs() < 1e-3, "{window:?} at {f} Hz: {} vs {a}", s.amplitude[k]);
            }
            // Within half a bin (0.125 Hz): without a taper the on-bin peak's
            // neighbours hold only the other tones' leakage, which moves the refinement.
            let f = s.dominant_frequency(1.0).unwrap();
            assert!((f - 48.0).abs() < 0.125, "{window:?}: {f}");
        }
    }

    #[test]
    fn the_full_spectrum_tells_forward_from_backward_whirl() {
        let (dt, n, r) = (1e-4, 4000, 1e-4);
        let t = |i: usize| i as f64 * dt;
        // Backward whirl at 170 Hz (a bin of the 0.4 s record): y = r cos(−ωt), z = r sin(−ωt).
        let w = 2.0 * std::f64::consts::PI * 170.0;
        let y: Vec<f64> = (0..n).map(|i| r * (w * t(i)).cos()).collect();
        let z: Vec<f64> = (0..n).map(|i| -r * (w * t(i)).sin()).collect();
        let s = full_spectrum(&y, &z, dt, Window::Hann);
        let k = (0..s.amplitude.len()).max_by(|&a, &b| s.amplitude[a].total_cmp(&s.amplitude[b])).unwrap();
        assert!((s.frequency_hz[k] + 170.0).abs() < 1e-9, "{}", s.frequency_hz[k]);
        assert!((s.amplitude[k] - r).abs() < 1e-3 * r, "radius {}", s.amplitude[k]);
        let zb: Vec<f64> = z.iter().map(|v| -v).collect();
        let fwd = full_spectrum(&y, &zb, dt, Window::Hann);
        let k = (0..fwd.amplitude.len()).max_by(|&a, &b| fwd.amplitude[a].total_cmp(&fwd.amplitude[b])).unwrap();
        assert!((fwd.frequency_hz[k] - 170.0).abs() < 1e-9);
    }

    #[test]
    fn a_spectrogram_follows_a_chirp() {
        let dt = 1e-3;
        // Frequency falls linearly from 100 to 50 Hz over 10 s (a coast-down's 1X).
        let n = 10_000;
        let phase = |t: f64| 2.0 * std::f64::consts::PI * (100.0 * t - 2.5 * t * t);
        let x: Vec<f64> = (0..n).map(|i| phase(i as f64 * dt).sin()).collect();
        let sg = spectrogram(&x, dt, 1.0, 0.5, Window::Hann);
        for (i, &tc) in sg.time_s.iter().enumerate() {
            let s = Spectrum { frequency_hz: sg.frequency_hz.clone(), amplitude: sg.amplitude[i].clone() };
            let f = s.dominant_frequency(1.0).unwrap();
            assert!((f - (100.0 - 5.0 * tc)).abs() < 1.0, "at {tc} s: {f}");
        }
    }
}
