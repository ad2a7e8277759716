//! O-ring data files: CSV with columns `frequency_hz, stiffness_n_per_m,
//! loss_factor` (K_s of eq. 72 and γ of eq. 76), preceded by `# key: value`
//! metadata lines (material, squeeze_ratio_percent, cross_section_mm,
//! temperature_c, source, synthetic).

use std::path::Path;

/// Accepted ranges: wider than any elastomer test (DMA runs 0.01 Hz–10 kHz,
/// O-rings are 1e3–1e9 N/m) and narrow enough for the fit's weights and pole
/// grid (a decade beyond the data) to stay finite.
pub const FREQUENCY_RANGE_HZ: (f64, f64) = (1e-6, 1e8);
pub const STIFFNESS_RANGE_N_PER_M: (f64, f64) = (1e-3, 1e13);
pub const LOSS_FACTOR_RANGE: (f64, f64) = (0.0, 100.0);

/// One measured point: complex stiffness `K* = K_s (1 + iγ)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OringPoint {
    pub frequency_hz: f64,
    pub stiffness: f64,
    pub loss_factor: f64,
}

/// A data set with its metadata.
#[derive(Debug, Clone, PartialEq)]
pub struct OringData {
    pub metadata: Vec<(String, String)>,
    pub points: Vec<OringPoint>,
    /// What was read but not used (extra columns), for the user to see.
    pub warnings: Vec<String>,
}

impl OringData {
    pub fn meta(&self, key: &str) -> Option<&str> {
        self.metadata.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }

    /// Squeeze ratio of the data set, %, from its metadata.
    pub fn squeeze_ratio_percent(&self) -> Option<f64> {
        self.meta("squeeze_ratio_percent").and_then(|v| v.parse().ok())
    }

    /// Parses the CSV text; errors name the line. A UTF-8 byte-order mark
    /// (spreadsheet exports) is skipped; columns after the third are ignored
    /// with a warning.
    pub fn parse(text: &str, origin: &str) -> Result<Self, String> {
        const EXPECTED: [&str; 3] = ["frequency_hz", "stiffness_n_per_m", "loss_factor"];
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut metadata = Vec::new();
        let mut points = Vec::new();
        let mut warnings = Vec::new();
        let mut header_seen = false;
        let mut extra_fields_line = None;
        for (i, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() {
                continue;
            }
            if let Some(m) = line.strip_prefix('#') {
                if let Some((k, v)) = m.split_once(':') {
                    metadata.push((k.trim().to_string(), v.trim().to_string()));
                }
                continue;
            }
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            if !header_seen && fields.first().is_some_and(|f| f.parse::<f64>().is_err()) {
                if fields.len() < 3 || fields[..3] != EXPECTED {
                    return Err(format!("{origin}: line {}: header must be {}, got {}", i + 1, EXPECTED.join(","), fields.join(",")));
                }
                if fields.len() > 3 {
                    warnings.push(format!("{origin}: line {}: columns {} are ignored (only {} are read)", i + 1, fields[3..].join(","), EXPECTED.join(",")));
                }
                header_seen = true;
                continue;
            }
            if fields.len() > 3 && extra_fields_line.is_none() {
                extra_fields_line = Some(i + 1);
            }
            let num = |k: usize, name: &str| -> Result<f64, String> {
                fields.get(k).and_then(|f| f.parse::<f64>().ok()).filter(|v| v.is_finite()).ok_or_else(|| {
                    format!("{origin}: line {}: {name} missing or not a number", i + 1)
                })
            };
            let p = OringPoint { frequency_hz: num(0, "frequency_hz")?, stiffness: num(1, "stiffness_n_per_m")?, loss_factor: num(2, "loss_factor")? };
            for (name, v, (lo, hi)) in [
                ("frequency_hz", p.frequency_hz, FREQUENCY_RANGE_HZ),
                ("stiffness_n_per_m", p.stiffness, STIFFNESS_RANGE_N_PER_M),
                ("loss_factor", p.loss_factor, LOSS_FACTOR_RANGE),
            ] {
                if !(v >= lo && v <= hi) {
                    return Err(format!("{origin}: line {}: {name} must be in [{lo:e}, {hi:e}], got {v}", i + 1));
                }
            }
            points.push(p);
        }
        if points.len() < 3 {
            return Err(format!("{origin}: needs at least 3 data points, got {}", points.len()));
        }
        if let Some(line) = extra_fields_line.filter(|_| warnings.is_empty()) {
            warnings.push(format!("{origin}: line {line}: fields after the third ({}) are ignored", EXPECTED.join(",")));
        }
        points.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
        Ok(Self { metadata, points, warnings })
    }

    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read '{}': {e}", path.display()))?;
        Self::parse(&text, &path.display().to_string())
    }

    /// CSV text of the data set.
    pub fn to_csv(&self) -> String {
        let mut s: String = self.metadata.iter().map(|(k, v)| format!("# {k}: {v}\n")).collect();
        s.push_str("frequency_hz,stiffness_n_per_m,loss_factor\n");
        for p in &self.points {
            s.push_str(&format!("{},{:.6e},{:.5}\n", p.frequency_hz, p.stiffness, p.loss_factor));
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_metadata_and_points_and_names_bad_lines() {
        let text = "# material: Viton 70\n# squeeze_ratio_percent: 10\nfrequency_hz,stiffness_n_per_m,loss_factor\n100,2e6,0.4\n10,1e6,0.3\n1000,4e6,0.5\n";
        let d = OringData::parse(text, "t").unwrap();
        assert_eq!(d.points[0].frequency_hz, 10.0);
        assert_eq!(d.squeeze_ratio_percent(), Some(10.0));
        assert_eq!(OringData::parse(&d.to_csv(), "t").unwrap().points.len(), 3);
        let e = OringData::parse(&text.replace("100,2e6", "100,-2e6"), "t").unwrap_err();
        assert!(e.contains("line 4"), "{e}");
        let e = OringData::parse(&text.replace("10,1e6,0.3", "10,NaN,0.3"), "t").unwrap_err();
        assert!(e.contains("line 5") && e.contains("stiffness_n_per_m"), "{e}");
        let e = OringData::parse(&text.replace("1000,4e6,0.5", "1000,4e6"), "t").unwrap_err();
        assert!(e.contains("line 6") && e.contains("loss_factor"), "{e}");
        let e = OringData::parse(&text.replace("100,2e6,0.4", "0,2e6,0.4"), "t").unwrap_err();
        assert!(e.contains("line 4: frequency_hz must be in [1e-6, 1e8], got 0"), "{e}");
        let e = OringData::parse(&text.replace("100,2e6,0.4", "100,1e-320,0.4"), "t").unwrap_err();
        assert!(e.contains("stiffness_n_per_m must be in"), "{e}");
        let e = OringData::parse(&text.replace("frequency_hz,stiffness_n_per_m,loss_factor", "frequency_hz,stiffness"), "t").unwrap_err();
        assert!(e.contains("header"), "{e}");
    }

    #[test]
    fn a_byte_order_mark_is_skipped_and_extra_columns_are_warned_about() {
        let text = "frequency_hz,stiffness_n_per_m,loss_factor\n10,1e6,0.3\n100,2e6,0.4\n1000,4e6,0.5\n";
        let d = OringData::parse(&format!("\u{feff}{text}"), "t").unwrap();
        assert_eq!((d.points.len(), d.warnings.len()), (3, 0));
        let wide = text.replace("loss_factor\n", "loss_factor,temperature_c\n").replace("0.3\n", "0.3,23\n");
        let d = OringData::parse(&wide, "t").unwrap();
        assert_eq!(d.points[0].loss_factor, 0.3);
        assert!(d.warnings.len() == 1 && d.warnings[0].contains("temperature_c"), "{:?}", d.warnings);
        let d = OringData::parse(&text.replace("0.4\n", "0.4,x\n"), "t").unwrap();
        assert!(d.warnings.len() == 1 && d.warnings[0].contains("line 3"), "{:?}", d.warnings);
    }
}
