//! Named ball bearings a case can ask for with `preset = "…"`: their
//! geometry in the case file's units (mm). Fields given in the case override
//! the preset's. Where each number comes from is stated with it and in
//! docs/assumptions.md.

/// Geometry of a named deep-groove ball bearing, mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallGeometry {
    pub bore_mm: f64,
    pub outer_diameter_mm: f64,
    pub width_mm: f64,
    pub pitch_diameter_mm: f64,
    pub ball_diameter_mm: f64,
    pub n_balls: usize,
    /// Set where the outer diameter cannot give the outer-ring wall.
    pub outer_ring_thickness_mm: Option<f64>,
}

/// The presets by name.
pub const NAMES: [&str; 3] = ["table2", "6016", "7009"];

/// The geometry of preset `name`.
pub fn ball_bearing(name: &str) -> Option<BallGeometry> {
    match name {
        // Table 2 of the dissertation (section 2.5 case): bore 80, OD 125, width
        // 22, pitch 110, 10 balls of 19.05 mm. Its OD is smaller than pitch +
        // ball (129.05 mm), so the outer ring gets the inner ring's wall, 5.5 mm.
        "table2" => Some(BallGeometry {
            bore_mm: 80.0,
            outer_diameter_mm: 125.0,
            width_mm: 22.0,
            pitch_diameter_mm: 110.0,
            ball_diameter_mm: 19.05,
            n_balls: 10,
            outer_ring_thickness_mm: Some(5.5),
        }),
        // 6016 (Tables 7 and 9): ISO 15 boundary dimensions 80 × 125 × 22 mm.
        // The ball complement is not printed in catalogues; it is estimated:
        // pitch (d + D)/2 = 102.5 mm; 12 balls of 5/8" (15.875 mm), the
        // complement that reproduces a 6016's catalogue dynamic rating of about
        // 44.9 kN through ISO 281 (45.1 kN with f_c = 59.4) and fits the Conrad
        // assembly limit (≈ 0.55 π d_m / D_w + 1 = 12 balls).
        "6016" => Some(BallGeometry {
            bore_mm: 80.0,
            outer_diameter_mm: 125.0,
            width_mm: 22.0,
            pitch_diameter_mm: 102.5,
            ball_diameter_mm: 15.875,
            n_balls: 12,
            outer_ring_thickness_mm: None,
        }),
        // 7009 (the chapter VII test rig's AB, Table 15): ISO 15 boundary
        // dimensions of the 70 series at d = 45 mm, 45 × 75 × 16 mm. An angular
        // contact bearing; catcher's ball model has contact angle 0, which under
        // a purely radial drop load changes the radial stiffness by cos^(3/2)α
        // at most. The complement is an **estimate**, not catalogue data:
        // pitch (d + D)/2 = 60 mm; ball diameter from the design proportion
        // D_w ≈ (0.265–0.345)(D − d) = 8.0–10.4 mm, taken as the standard 3/8"
        // ball (9.525 mm); ball count from the angular-contact filling
        // z = ⌊π d_m / D_w⌋ − 1 = 18.
        "7009" => Some(BallGeometry {
            bore_mm: 45.0,
            outer_diameter_mm: 75.0,
            width_mm: 16.0,
            pitch_diameter_mm: 60.0,
            ball_diameter_mm: 9.525,
            n_balls: 18,
            outer_ring_thickness_mm: None,
        }),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ISO 281 basic dynamic load rating of a single-row radial ball bearing,
    /// C = f_c Z^(2/3) D_w^1.8 (N, D_w ≤ 25.4 mm), f_c interpolated in ISO 281 Table 2.
    fn iso281_rating(g: &BallGeometry) -> f64 {
        let table = [(0.10, 55.5), (0.12, 57.5), (0.14, 58.8), (0.16, 59.6), (0.18, 59.9)];
        let gamma = g.ball_diameter_mm / g.pitch_diameter_mm;
        let w = table.windows(2).find(|w| gamma >= w[0].0 && gamma <= w[1].0).expect("γ inside the table");
        let fc = w[0].1 + (w[1].1 - w[0].1) * (gamma - w[0].0) / (w[1].0 - w[0].0);
        fc * (g.n_balls as f64).powf(2.0 / 3.0) * g.ball_diameter_mm.powf(1.8)
    }

    #[test]
    fn the_6016_estimate_reproduces_its_rating_and_fits_its_envelope() {
        let g = ball_bearing("6016").unwrap();
        let c = iso281_rating(&g);
        assert!((c - 44.9e3).abs() < 0.02 * 44.9e3, "C = {c} N");
        assert_eq!(g.pitch_diameter_mm, (g.bore_mm + g.outer_diameter_mm) / 2.0);
        // Rings keep walls: inner raceway above the bore, outer raceway inside the OD.
        assert!(g.pitch_diameter_mm - g.ball_diameter_mm > g.bore_mm + 2.0);
        assert!(g.pitch_diameter_mm + g.ball_diameter_mm < g.outer_diameter_mm - 2.0);
        // Balls do not overlap on the pitch circle.
        let gap = std::f64::consts::PI * g.pitch_diameter_mm / g.n_balls as f64 - g.ball_diameter_mm;
        assert!(gap > 0.3 * g.ball_diameter_mm, "gap {gap} mm");
        for name in NAMES {
            assert!(ball_bearing(name).is_some());
        }
        assert!(ball_bearing("6017").is_none());
    }

    #[test]
    fn the_7009_estimate_fits_its_envelope_and_its_filling_rule() {
        let g = ball_bearing("7009").unwrap();
        assert_eq!((g.bore_mm, g.outer_diameter_mm, g.width_mm), (45.0, 75.0, 16.0));
        assert_eq!(g.pitch_diameter_mm, (g.bore_mm + g.outer_diameter_mm) / 2.0);
        let section = g.outer_diameter_mm - g.bore_mm;
        assert!(g.ball_diameter_mm >= 0.265 * section && g.ball_diameter_mm <= 0.345 * section);
        let z = (std::f64::consts::PI * g.pitch_diameter_mm / g.ball_diameter_mm).floor() as usize - 1;
        assert_eq!(g.n_balls, z);
        assert!(g.pitch_diameter_mm - g.ball_diameter_mm > g.bore_mm + 2.0);
        assert!(g.pitch_diameter_mm + g.ball_diameter_mm < g.outer_diameter_mm - 2.0);
        let gap = std::f64::consts::PI * g.pitch_diameter_mm / g.n_balls as f64 - g.ball_diameter_mm;
        assert!(gap > 0.05 * g.ball_diameter_mm, "gap {gap} mm");
    }
}
