//! Geometry of the wavy friction spring (Table 6, Figs. 41–45): an open ring
//! of bumps between the bearing's outer race and the housing bore.
//!
//! One bump is six straight elements (Fig. 42). Seen flat, from its first
//! node on the race side: a flank rising at α₁, a short rise at α₂ up to the
//! crest (local node 3, against the housing), a short fall at −α₂, a flank
//! falling at −α₁, and two flat elements on the race (local node 6 between
//! them, against the race). The flat strip is wrapped so that its pitch
//! equals the arc at the crests' radius: n bumps cover the spring's arc φ,
//! and the gap φ_gap = 2π − φ lets the ends slide (docs/assumptions.md).

use super::beam::StripSection;

/// Local nodes of a bump (1-based in the text) that touch the housing and the race.
pub const HOUSING_NODE: usize = 2;
pub const RACE_NODE: usize = 5;
/// Nodes per bump (the seventh is the next bump's first).
pub const NODES_PER_BUMP: usize = 6;

#[derive(Debug, Clone, PartialEq)]
pub struct WavySpringGeometry {
    pub n_bumps: usize,
    pub section: StripSection,
    /// Lengths of a bump's six elements, m (Table 6).
    pub element_lengths: [f64; 6],
    /// Their angles against the strip's base line, rad, rising positive.
    pub element_angles: [f64; 6],
    /// Arc the spring covers, rad (Table 6: 310°).
    pub arc: f64,
    /// Radius of the outer race's surface, m.
    pub race_radius: f64,
    /// Direction of the middle of the gap, rad from +y towards +z.
    pub gap_direction: f64,
}

impl WavySpringGeometry {
    /// The bump seen flat: (run along the base, height above it) of local nodes 0..=6, m.
    pub fn bump_profile(&self) -> [[f64; 2]; 7] {
        let mut p = [[0.0; 2]; 7];
        for k in 0..6 {
            let (s, c) = self.element_angles[k].sin_cos();
            p[k + 1] = [p[k][0] + self.element_lengths[k] * c, p[k][1] + self.element_lengths[k] * s];
        }
        p
    }

    /// Run of one bump along its base (the pitch seen flat), m.
    pub fn pitch(&self) -> f64 {
        self.bump_profile()[6][0]
    }

    /// Crest height of the strip's mid-surface above its base, m.
    pub fn crest_height(&self) -> f64 {
        self.bump_profile()[HOUSING_NODE][1]
    }

    /// Bore radius of a housing the crests touch without preload, m:
    /// race radius + t/2 (base mid-surface) + crest height + t/2.
    pub fn housing_radius(&self) -> f64 {
        self.race_radius + self.section.thickness + self.crest_height()
    }

    /// Radius at which n flat pitches cover the arc, m.
    pub fn pitch_radius(&self) -> f64 {
        self.n_bumps as f64 * self.pitch() / self.arc
    }

    /// What the geometry cannot be: a bump that does not return to its base,
    /// dips below it, or has its crest elsewhere than local node 3.
    pub fn check(&self) -> Result<(), String> {
        let p = self.bump_profile();
        let l: f64 = self.element_lengths.iter().sum();
        if p[6][1].abs() > 1e-9 * l {
            return Err(format!("a bump must return to its base: its last node is {:.4} mm above it", p[6][1] * 1e3));
        }
        if p.iter().any(|q| q[1] < -1e-9 * l) || p.windows(2).any(|w| w[1][0] <= w[0][0]) {
            return Err("each element must advance along the strip and stay above its base".into());
        }
        if p.iter().any(|q| q[1] > p[HOUSING_NODE][1] + 1e-12) {
            return Err("the crest (local node 3) must be the highest node of a bump".into());
        }
        Ok(())
    }

    /// Global node positions [y, z], m: bump after bump from the end of the gap, counter-clockwise.
    pub fn nodes(&self) -> Vec<[f64; 2]> {
        let p = self.bump_profile();
        let start = self.gap_direction + 0.5 * (std::f64::consts::TAU - self.arc);
        let r_base = self.race_radius + 0.5 * self.section.thickness;
        let r_pitch = self.pitch_radius();
        let pitch = self.pitch();
        (0..=self.n_bumps * NODES_PER_BUMP)
            .map(|i| {
                let (b, k) = (i / NODES_PER_BUMP, i % NODES_PER_BUMP);
                let s = b as f64 * pitch + p[k][0];
                let theta = start + s / r_pitch;
                let r = r_base + p[k][1];
                [r * theta.cos(), r * theta.sin()]
            })
            .collect()
    }

    /// Elements as node-index pairs.
    pub fn elements(&self) -> Vec<(usize, usize)> {
        (0..self.n_bumps * NODES_PER_BUMP).map(|i| (i, i + 1)).collect()
    }

    /// Nodes touching the race (local node 6 of each bump).
    pub fn race_nodes(&self) -> Vec<usize> {
        (0..self.n_bumps).map(|b| b * NODES_PER_BUMP + RACE_NODE).collect()
    }

    /// Nodes touching the housing (local node 3 of each bump).
    pub fn housing_nodes(&self) -> Vec<usize> {
        (0..self.n_bumps).map(|b| b * NODES_PER_BUMP + HOUSING_NODE).collect()
    }

    /// Table 6 around the 6016 race (Table 7): 12 bumps of 0.5 mm × 16 mm steel,
    /// elements 9.87, 3.25, 3.25, 9.87, 3.25, 3.25 mm at 25°, 14°, −14°, −25°, 0°, 0°,
    /// over 310°, the gap at the top.
    pub fn table6() -> Self {
        let deg = std::f64::consts::PI / 180.0;
        Self {
            n_bumps: 12,
            section: StripSection { youngs_modulus: 2e11, poisson_ratio: 0.3, density: 7800.0, thickness: 5e-4, width: 1.6e-2 },
            element_lengths: [9.87e-3, 3.25e-3, 3.25e-3, 9.87e-3, 3.25e-3, 3.25e-3],
            element_angles: [25.0 * deg, 14.0 * deg, -14.0 * deg, -25.0 * deg, 0.0, 0.0],
            arc: 310.0 * deg,
            race_radius: 62.5e-3,
            gap_direction: 90.0 * deg,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Table 6 read as above closes on the 6016 race: the crests touch a
    /// 135.9 mm bore, and the flat pitch laid on that bore covers 310° within
    /// 0.2 % (on the crests' mid-surface within 0.6 %).
    #[test]
    fn table6_closes_on_the_6016_race() {
        let g = WavySpringGeometry::table6();
        g.check().unwrap();
        assert!((g.crest_height() - 4.957e-3).abs() < 1e-6, "{}", g.crest_height());
        assert!((g.housing_radius() - 67.957e-3).abs() < 1e-5, "{}", g.housing_radius());
        let crest_radius = g.housing_radius() - 0.5 * g.section.thickness;
        let on_bore = g.pitch_radius() / g.housing_radius() - 1.0;
        assert!(on_bore.abs() < 2e-3, "pitch radius {} vs bore {}", g.pitch_radius(), g.housing_radius());
        assert!((g.pitch_radius() / crest_radius - 1.0).abs() < 6e-3);
        let nodes = g.nodes();
        assert_eq!(nodes.len(), 73, "the text's node 72 is the last race node, 73 the free end");
        for &i in &g.housing_nodes() {
            assert!(((nodes[i][0].hypot(nodes[i][1])) - crest_radius).abs() < 1e-9);
        }
        for &i in &g.race_nodes() {
            assert!(((nodes[i][0].hypot(nodes[i][1])) - g.race_radius - 0.5 * g.section.thickness).abs() < 1e-9);
        }
        assert_eq!((g.race_nodes()[6], g.race_nodes()[11]), (41, 71), "1-based 42 and 72: the text's load and end nodes");
        // The gap is centred at the top.
        let (first, last) = (nodes[0], nodes[72]);
        assert!((first[0] + last[0]).abs() < 1e-9 && first[1] > 0.0 && (first[1] - last[1]).abs() < 1e-9, "{first:?} {last:?}");
    }

    #[test]
    fn a_bump_that_does_not_close_is_refused() {
        let mut g = WavySpringGeometry::table6();
        g.element_lengths[3] = 8e-3;
        assert!(g.check().unwrap_err().contains("return to its base"));
    }
}
