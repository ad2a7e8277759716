//! Lumped thermal network of a ball bearing (section 2.3): five thermal masses
//! — shaft, inner race, balls, outer race, housing — joined by the
//! resistances of Table 1, losing heat to the ambient through the shaft and
//! the housing. `M_c Ṫ = A_c T + H` (eq. 33), written for the temperature rise
//! θ = T − T_ambient. The expansions of eqs. (34)–(36) feed the ball contacts.

use std::f64::consts::PI;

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
    /// Thermal expansion coefficient ξ, 1/K; Poisson's ratio ν.
    pub expansion: f64,
    pub poisson: f64,
}

/// The assembled network.
#[derive(Debug, Clone, PartialEq)]
pub struct BearingThermal {
    pub geometry: ThermalGeometry,
    /// Conductance between node pairs (1/R), W/K.
    pub links: Vec<(Node, Node, f64)>,
    /// Conductance of each node to the ambient, W/K.
    pub to_ambient: [f64; 5],
}

fn parallel(a: f64, b: f64) -> f64 {
    a * b / (a + b)
}

impl BearingThermal {
    /// Resistances of Table 1.
    pub fn new(g: ThermalGeometry) -> Self {
        let (rs, ri, re, ro, rh) = (g.shaft_radius, g.inner_raceway_radius, g.outer_raceway_radius, g.outer_radius, g.housing_radius);
        let (w, rb, n, k, kl) = (g.width, g.ball_radius, g.n_balls as f64, g.k_steel, g.k_lubricant);
        let r_li = rb / (kl * (2.0 * PI * ri * w - PI * n * rb * rb).max(1e-12));
        let r_le = rb / (kl * (2.0 * PI * re * w - PI * n * rb * rb).max(1e-12));
        let r_b = rb / (n * k * PI * rb);
        let r_2 = parallel(r_li, r_b / 2.0); // inner race – balls
        let r_1 = parallel(r_le, r_b / 2.0); // balls – outer race
        let r_i = (ri / rs).ln() / (2.0 * PI * k * w); // shaft – inner race
        let r_e = (ro / re).ln() / (2.0 * PI * k * w); // outer race – housing
        let (lh, hh) = (g.housing_length, g.h_housing);
        let r_hr = (rh / ro).ln() / (2.0 * PI * k * lh) + 1.0 / (hh * 2.0 * PI * rh * lh);
        let r_ha = lh / (2.0 * PI * k * (rh * rh - ro * ro)) + 1.0 / (hh * PI * (rh * rh - ro * ro));
        let r_h = parallel(r_hr, r_ha);
        let r_sa = g.shaft_length / (k * PI * rs * rs) + 1.0 / (g.h_shaft * PI * rs * rs);
        let links = vec![
            (Node::Shaft, Node::InnerRace, 1.0 / r_i),
            (Node::InnerRace, Node::Balls, 1.0 / r_2),
            (Node::Balls, Node::OuterRace, 1.0 / r_1),
            (Node::OuterRace, Node::Housing, 1.0 / r_e),
        ];
        let mut to_ambient = [0.0; 5];
        to_ambient[Node::Shaft as usize] = 1.0 / r_sa;
        to_ambient[Node::Housing as usize] = 1.0 / r_h;
        Self { geometry: g, links, to_ambient }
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
            expansion: 11.7e-6,
            poisson: 0.3,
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
    fn expansions_grow_with_temperature() {
        let net = BearingThermal::new(table2_geometry());
        let (ei, ee, eb) = net.expansions(&[10.0, 10.0, 10.0, 10.0, 10.0]);
        assert!(ei > 0.0 && ee > 0.0 && eb > 0.0);
        assert!((eb - 11.7e-6 * 0.009525 * 10.0).abs() < 1e-15);
    }
}
