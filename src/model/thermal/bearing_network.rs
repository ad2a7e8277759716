//! Lumped thermal network of a ball bearing (section 2.3): five thermal masses
//! — shaft, inner race, balls, outer race, housing — joined by the
//! resistances of Table 1, losing heat to the ambient through the shaft and
//! the housing. `M_c Ṫ = A_c T + H` (eq. 33), written for the temperature rise
//! θ = T − T_ambient. The expansions of eqs. (34)–(36) feed the ball contacts.
//!
//! Two entries of Table 1 are corrected (docs/assumptions.md, "Thermal network"):
//! - the ball resistance is printed `R_b = r_b/(n k_b π r_b)`, which is K·m/W,
//!   not K/W; conduction through n balls of cross-section π r_b² over a length
//!   r_b is `R_b = r_b/(n k_b π r_b²)`, used here;
//! - the second inner race/shaft entry `R_s = 1/(π k_s W_i)` (shaft-side
//!   constriction) sits in series with `R_i` between shaft and inner race.

use std::f64::consts::PI;

use serde::Serialize;

/// Network nodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Node {
    Shaft = 0,
    InnerRace = 1,
    Balls = 2,
    OuterRace = 3,
    Housing = 4,
}

pub const NODE_NAMES: [&str; 5] = ["shaft", "inner_race", "balls", "outer_race", "housing"];

/// What the network is built from (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThermalGeometry {
    /// Shaft radius r_s (= inner race bore radius), m.
    pub shaft_radius: f64,
    /// Inner raceway radius r_i, outer raceway radius r_e, outer race outer radius r_o, m.
    pub inner_raceway_radius: f64,
    pub outer_raceway_radius: f64,
    pub outer_radius: f64,
    /// Housing outer radius r_h and length L_h, m.
    pub housing_radius: f64,
    pub housing_length: f64,
    /// Bearing width W, m; ball radius r_b, m; number of balls n.
    pub width: f64,
    pub ball_radius: f64,
    pub n_balls: usize,
    /// Shaft length carrying heat to the ambient L_s, m.
    pub shaft_length: f64,
    /// Conductivities: steel k (races, balls, shaft, housing), lubricant k_l, W/(m·K).
    pub k_steel: f64,
    pub k_lubricant: f64,
    /// Convection coefficients at the housing and the shaft end, W/(m²·K).
    pub h_housing: f64,
    pub h_shaft: f64,
    /// Heat capacities m·c_p of the five nodes, J/K.
    pub capacities: [f64; 5],
    /// Specific heat c_p the capacities were made with, J/(kg·K).
    pub specific_heat: f64,
    /// Thermal expansion coefficient ξ, 1/K; Poisson's ratio ν.
    pub expansion: f64,
    pub poisson: f64,
    /// Resistance of the race's support between the outer race and the
    /// housing, in series with R_e (a squeeze film's eq. 56, a wavy spring's
    /// strip; none for a fit).
    pub support_resistance: Option<SupportResistance>,
}

/// A support's thermal resistance, with what `catcher thermal-network` prints of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportResistance {
    pub symbol: &'static str,
    pub between: &'static str,
    pub formula: &'static str,
    pub value_k_per_w: f64,
}

/// The assembled network.
#[derive(Debug, Clone, PartialEq)]
pub struct BearingThermal {
    pub geometry: ThermalGeometry,
    /// Conductance between node pairs (1/R), W/K.
    pub links: Vec<(Node, Node, f64)>,
    /// Conductance of each node to the ambient, W/K.
    pub to_ambient: [f64; 5],
    /// Every resistance of Table 1 with its formula and value, for inspection
    /// (`catcher thermal-network`).
    pub resistances: Vec<Resistance>,
}

/// One thermal resistance of Table 1 as built.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Resistance {
    /// Table 1's symbol (`R_Li`, `R_b`, …).
    pub symbol: &'static str,
    /// What it joins.
    pub between: &'static str,
    /// The formula used (with the corrections of the module docs).
    pub formula: &'static str,
    /// Value, K/W.
    pub value_k_per_w: f64,
}

fn parallel(a: f64, b: f64) -> f64 {
    a * b / (a + b)
}

impl BearingThermal {
    /// Resistances of Table 1 (two entries corrected, module docs).
    pub fn new(g: ThermalGeometry) -> Self {
        let (rs, ri, re, ro, rh) = (g.shaft_radius, g.inner_raceway_radius, g.outer_raceway_radius, g.outer_radius, g.housing_radius);
        let (w, rb, n, k, kl) = (g.width, g.ball_radius, g.n_balls as f64, g.k_steel, g.k_lubricant);
        let (lh, hh) = (g.housing_length, g.h_housing);
        let r_li = rb / (kl * (2.0 * PI * ri * w - PI * n * rb * rb).max(1e-12));
        let r_le = rb / (kl * (2.0 * PI * re * w - PI * n * rb * rb).max(1e-12));
        let r_b = rb / (n * k * PI * rb * rb);
        let r_2 = parallel(r_li, r_b / 2.0);
        let r_1 = parallel(r_le, r_b / 2.0);
        let r_i = (ri / rs).ln() / (2.0 * PI * k * w);
        let r_s = 1.0 / (PI * k * w);
        let r_e = (ro / re).ln() / (2.0 * PI * k * w);
        let r_hr = (rh / ro).ln() / (2.0 * PI * k * lh) + 1.0 / (hh * 2.0 * PI * rh * lh);
        let r_ha = lh / (2.0 * PI * k * (rh * rh - ro * ro)) + 1.0 / (hh * PI * (rh * rh - ro * ro));
        let r_h = parallel(r_hr, r_ha);
        let r_sa = g.shaft_length / (k * PI * rs * rs) + 1.0 / (g.h_shaft * PI * rs * rs);
        let mut resistances = vec![
            Resistance { symbol: "R_Li", between: "inner race – balls, through the lubricant", formula: "r_b / (k_l (2π r_i W − π n r_b²))", value_k_per_w: r_li },
            Resistance { symbol: "R_Le", between: "balls – outer race, through the lubricant", formula: "r_b / (k_l (2π r_e W − π n r_b²))", value_k_per_w: r_le },
            Resistance { symbol: "R_b", between: "through the balls (corrected: r_b², not r_b)", formula: "r_b / (n k π r_b²)", value_k_per_w: r_b },
            Resistance { symbol: "R_2", between: "inner race – balls", formula: "R_Li ∥ R_b/2", value_k_per_w: r_2 },
            Resistance { symbol: "R_1", between: "balls – outer race", formula: "R_Le ∥ R_b/2", value_k_per_w: r_1 },
            Resistance { symbol: "R_i", between: "inner race ring (radial conduction)", formula: "ln(r_i/r_s) / (2π k W)", value_k_per_w: r_i },
            Resistance { symbol: "R_s", between: "shaft side of the inner race fit (in series with R_i)", formula: "1 / (π k W)", value_k_per_w: r_s },
            Resistance { symbol: "R_i + R_s", between: "shaft – inner race", formula: "R_i + R_s", value_k_per_w: r_i + r_s },
            Resistance { symbol: "R_e", between: "outer race – housing", formula: "ln(r_o/r_e) / (2π k W)", value_k_per_w: r_e },
            Resistance { symbol: "R_hr", between: "housing – ambient, radial", formula: "ln(r_h/r_o)/(2π k L_h) + 1/(h_h 2π r_h L_h)", value_k_per_w: r_hr },
            Resistance { symbol: "R_ha", between: "housing – ambient, axial", formula: "L_h/(2π k (r_h² − r_o²)) + 1/(h_h π (r_h² − r_o²))", value_k_per_w: r_ha },
            Resistance { symbol: "R_h", between: "housing – ambient", formula: "R_hr ∥ R_ha", value_k_per_w: r_h },
            Resistance { symbol: "R_sa", between: "shaft – ambient", formula: "L_s/(k π r_s²) + 1/(h_s π r_s²)", value_k_per_w: r_sa },
        ];
        if let Some(r) = g.support_resistance {
            resistances.push(Resistance { symbol: r.symbol, between: r.between, formula: r.formula, value_k_per_w: r.value_k_per_w });
        }
        let r_support = g.support_resistance.map_or(0.0, |r| r.value_k_per_w);
        let links = vec![
            (Node::Shaft, Node::InnerRace, 1.0 / (r_i + r_s)),
            (Node::InnerRace, Node::Balls, 1.0 / r_2),
            (Node::Balls, Node::OuterRace, 1.0 / r_1),
            (Node::OuterRace, Node::Housing, 1.0 / (r_e + r_support)),
        ];
        let mut to_ambient = [0.0; 5];
        to_ambient[Node::Shaft as usize] = 1.0 / r_sa;
        to_ambient[Node::Housing as usize] = 1.0 / r_h;
        Self { geometry: g, links, to_ambient, resistances }
    }

    /// The resistance named `symbol` in Table 1, K/W.
    pub fn resistance(&self, symbol: &str) -> Option<f64> {
        self.resistances.iter().find(|r| r.symbol == symbol).map(|r| r.value_k_per_w)
    }

    /// dθ/dt for rises θ (K) and heat inputs (W), eq. (33).
    #[inline]
    pub fn rates(&self, theta: &[f64], heat: &[f64; 5], out: &mut [f64]) {
        let mut q = *heat;
        for (i, g) in self.to_ambient.iter().enumerate() {
            q[i] -= g * theta[i];
        }
        for &(a, b, g) in &self.links {
            let flow = g * (theta[a as usize] - theta[b as usize]);
            q[a as usize] -= flow;
            q[b as usize] += flow;
        }
        for i in 0..5 {
            out[i] = q[i] / self.geometry.capacities[i];
        }
    }

    /// Steady-state rises for constant heat inputs: solves `A θ = −H`.
    pub fn steady_state(&self, heat: &[f64; 5]) -> [f64; 5] {
        let mut a = nalgebra::Matrix5::<f64>::zeros();
        for (i, g) in self.to_ambient.iter().enumerate() {
            a[(i, i)] += g;
        }
        for &(p, q, g) in &self.links {
            let (p, q) = (p as usize, q as usize);
            a[(p, p)] += g;
            a[(q, q)] += g;
            a[(p, q)] -= g;
            a[(q, p)] -= g;
        }
        let theta = a.lu().solve(&nalgebra::Vector5::from_row_slice(heat)).unwrap_or_default();
        [theta[0], theta[1], theta[2], theta[3], theta[4]]
    }

    /// Radial thermal growths (inner raceway ε_i, outer raceway ε_e, ball ε_b), m,
    /// eqs. (35), (34), (36).
    #[inline]
    pub fn expansions(&self, theta: &[f64]) -> (f64, f64, f64) {
        let g = &self.geometry;
        let (xi, nu) = (g.expansion, g.poisson);
        let (re, rh) = (g.outer_raceway_radius, g.housing_radius);
        let eps_i = xi / 3.0 * (1.0 + nu) * g.inner_raceway_radius * (theta[Node::Shaft as usize] + theta[Node::InnerRace as usize]);
        let eps_e = xi / 3.0 * (1.0 + nu) * re / (re + rh)
            * (theta[Node::OuterRace as usize] * (2.0 * re + rh) + theta[Node::Housing as usize] * (2.0 * rh + re));
        let eps_b = xi * g.ball_radius * theta[Node::Balls as usize];
        (eps_i, eps_e, eps_b)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub fn table2_geometry() -> ThermalGeometry {
        ThermalGeometry {
            shaft_radius: 0.040,
            inner_raceway_radius: 0.045475,
            outer_raceway_radius: 0.064525,
            outer_radius: 0.070025,
            housing_radius: 0.090,
            housing_length: 0.044,
            width: 0.022,
            ball_radius: 0.009525,
            n_balls: 10,
            shaft_length: 0.1,
            k_steel: 45.0,
            k_lubricant: 0.13,
            h_housing: 20.0,
            h_shaft: 50.0,
            capacities: [900.0, 117.0, 131.0, 250.0, 400.0],
            specific_heat: 460.0,
            expansion: 11.7e-6,
            poisson: 0.3,
            support_resistance: None,
        }
    }

    #[test]
    fn heat_into_the_balls_reaches_the_analytic_steady_state_with_energy_balance() {
        let net = BearingThermal::new(table2_geometry());
        let h = 100.0;
        let heat = [0.0, 0.0, h, 0.0, 0.0];
        // Analytic: two paths from the balls to the ambient, in parallel.
        let r = |a: Node, b: Node| 1.0 / net.links.iter().find(|l| l.0 == a && l.1 == b).unwrap().2;
        let p1 = r(Node::InnerRace, Node::Balls) + r(Node::Shaft, Node::InnerRace) + 1.0 / net.to_ambient[0];
        let p2 = r(Node::Balls, Node::OuterRace) + r(Node::OuterRace, Node::Housing) + 1.0 / net.to_ambient[4];
        let theta_b = h * p1 * p2 / (p1 + p2);
        let ss = net.steady_state(&heat);
        assert!((ss[2] / theta_b - 1.0).abs() < 1e-9, "{} vs {theta_b}", ss[2]);
        // Integrate the transient (explicit Euler, step well inside the fastest
        // time constant, C_balls/G ≈ 0.05 s) to the same state, keeping the books:
        // heat in = heat stored + heat lost to the ambient.
        let mut theta = [0.0; 5];
        let (dt, mut heat_in, mut lost) = (0.01_f64, 0.0, 0.0);
        let caps = net.geometry.capacities;
        for _ in 0..3_000_000 {
            let mut d = [0.0; 5];
            net.rates(&theta, &heat, &mut d);
            lost += dt * (0..5).map(|i| net.to_ambient[i] * theta[i]).sum::<f64>();
            heat_in += h * dt;
            for i in 0..5 {
                theta[i] += dt * d[i];
            }
        }
        let stored: f64 = (0..5).map(|i| caps[i] * theta[i]).sum();
        assert!((theta[2] / theta_b - 1.0).abs() < 1e-3, "transient {} vs steady {theta_b}", theta[2]);
        assert!(((stored + lost) / heat_in - 1.0).abs() < 1e-9, "energy: in {heat_in}, stored {stored}, lost {lost}");
    }

    #[test]
    fn conduction_resistances_scale_as_one_over_length_and_the_ball_path_is_n_rods() {
        // Every conduction resistance L/(kA) falls as 1/s when every length is
        // scaled by s. The printed R_b = r_b/(n k π r_b) would not change at all.
        let g = table2_geometry();
        let s = 2.0;
        let scaled = ThermalGeometry {
            shaft_radius: s * g.shaft_radius,
            inner_raceway_radius: s * g.inner_raceway_radius,
            outer_raceway_radius: s * g.outer_raceway_radius,
            outer_radius: s * g.outer_radius,
            housing_radius: s * g.housing_radius,
            housing_length: s * g.housing_length,
            width: s * g.width,
            ball_radius: s * g.ball_radius,
            shaft_length: s * g.shaft_length,
            ..g
        };
        let (a, b) = (BearingThermal::new(g), BearingThermal::new(scaled));
        for symbol in ["R_Li", "R_Le", "R_b", "R_i", "R_s", "R_e"] {
            let ratio = b.resistance(symbol).unwrap() / a.resistance(symbol).unwrap();
            assert!((ratio - 1.0 / s).abs() < 1e-12, "{symbol}: ×{ratio}");
        }
        // R_b: n parallel steel rods of length r_b and section π r_b², R = L/(n k A).
        let rods = g.ball_radius / (g.n_balls as f64 * g.k_steel * PI * g.ball_radius * g.ball_radius);
        assert!((a.resistance("R_b").unwrap() / rods - 1.0).abs() < 1e-12);
        // Shaft – inner race: R_i and R_s = 1/(π k W) in series.
        let link = a.links.iter().find(|l| l.0 == Node::Shaft && l.1 == Node::InnerRace).unwrap().2;
        let series = (g.inner_raceway_radius / g.shaft_radius).ln() / (2.0 * PI * g.k_steel * g.width) + 1.0 / (PI * g.k_steel * g.width);
        assert!((1.0 / link / series - 1.0).abs() < 1e-12);
    }

    #[test]
    fn expansions_grow_with_temperature() {
        let net = BearingThermal::new(table2_geometry());
        let (ei, ee, eb) = net.expansions(&[10.0, 10.0, 10.0, 10.0, 10.0]);
        assert!(ei > 0.0 && ee > 0.0 && eb > 0.0);
        assert!((eb - 11.7e-6 * 0.009525 * 10.0).abs() < 1e-15);
    }
}
