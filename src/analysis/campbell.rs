//! Natural frequencies, damping and whirl direction of the rotor on its
//! linear supports versus spin speed (Campbell data), and the critical speeds
//! where a forward mode meets the 1X line.
//!
//! State-space form of eq. (28) with supports: `ż = A z`, `z = [X, Ẋ]`,
//! `A = [[0, I], [−M⁻¹K, −M⁻¹(C + ΩG)]]`. Each eigenvalue pair λ = σ ± iω_d is a
//! mode with damped frequency ω_d and damping ratio ζ = −σ/|λ|. Its whirl
//! direction comes from the eigenvector: forward when, summed over nodes,
//! the z motion lags the y motion (`Im(ȳ z) < 0`), so the orbit turns with the spin.

use nalgebra::{Complex, DMatrix};
use serde::Serialize;

use crate::model::rotor::{Dof, Rotor, dof_index};

/// Whirl direction of a mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Whirl {
    Forward,
    Backward,
    /// Straight-line motion (degenerate pair at standstill).
    Planar,
}

/// One mode at one speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Mode {
    pub frequency_hz: f64,
    pub damping_ratio: f64,
    pub whirl: Whirl,
}

/// All modes at one spin speed, ascending in frequency.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CampbellPoint {
    /// Spin speed, rad/s.
    pub speed: f64,
    pub modes: Vec<Mode>,
}

/// Modes whose eigenvalue is below this (rad/s) are rigid-body modes and left out.
const RIGID_BODY_LIMIT: f64 = 2.0 * std::f64::consts::PI * 0.01;

/// Campbell data at each speed (rad/s).
pub fn campbell(rotor: &Rotor, speeds: &[f64]) -> Vec<CampbellPoint> {
    let linear = LinearRotor::new(rotor);
    speeds.iter().map(|&s| CampbellPoint { speed: s, modes: linear.modes(s) }).collect()
}

/// Critical speeds up to `max_speed` (rad/s): the speeds at which a forward
/// mode's frequency equals the spin frequency, found by bracketing on a grid
/// of `n_grid` speeds and bisection. Returned in rad/s, ascending.
pub fn critical_speeds(rotor: &Rotor, max_speed: f64, n_grid: usize) -> Vec<f64> {
    let linear = LinearRotor::new(rotor);
    let forward = |s: f64| -> Vec<f64> {
        linear
            .modes(s)
            .into_iter()
            .filter(|m| m.whirl == Whirl::Forward)
            .map(|m| 2.0 * std::f64::consts::PI * m.frequency_hz)
            .collect()
    };
    // Forward mode k at speed s minus the spin speed; gyroscopic stiffening keeps the order.
    let gap = |s: f64, k: usize| forward(s).get(k).map(|w| w - s);
    let mut found = Vec::new();
    // Frequencies of forward modes rise with speed, so only modes below the
    // top speed at the top speed can cross the 1X line.
    let n_candidates = forward(max_speed).iter().filter(|&&w| w < max_speed).count();
    for k in 0..n_candidates {
        let mut lo = max_speed * 1e-3;
        let Some(mut g_lo) = gap(lo, k) else { continue };
        for i in 1..=n_grid {
            let hi = max_speed * i as f64 / n_grid as f64;
            let Some(g_hi) = gap(hi, k) else { break };
            if g_lo > 0.0 && g_hi <= 0.0 {
                let (mut a, mut b) = (lo, hi);
                for _ in 0..30 {
                    let mid = 0.5 * (a + b);
                    match gap(mid, k) {
                        Some(g) if g > 0.0 => a = mid,
                        _ => b = mid,
                    }
                }
                found.push(0.5 * (a + b));
                break;
            }
            lo = hi;
            g_lo = g_hi;
        }
    }
    found.sort_by(f64::total_cmp);
    found
}

/// The rotor's linear matrices, ready for eigen-analysis at any speed.
struct LinearRotor {
    m_inv_k: DMatrix<f64>,
    m_inv_c: DMatrix<f64>,
    m_inv_g: DMatrix<f64>,
    n_nodes: usize,
}

impl LinearRotor {
    fn new(rotor: &Rotor) -> Self {
        let m = rotor.matrices();
        let (ks, cs) = rotor.support_matrices();
        let k = &m.stiffness + ks;
        let c = rotor.damping.elastic_matrix(&m.mass, &m.stiffness) + cs;
        let lu = m.mass.clone().lu();
        Self {
            m_inv_k: lu.solve(&k).expect("rotor mass matrix must be invertible"),
            m_inv_c: lu.solve(&c).expect("rotor mass matrix must be invertible"),
            m_inv_g: lu.solve(&m.gyroscopic).expect("rotor mass matrix must be invertible"),
            n_nodes: rotor.n_nodes(),
        }
    }

    fn state_matrix(&self, speed: f64) -> DMatrix<f64> {
        let n = self.m_inv_k.nrows();
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.view_mut((0, n), (n, n)).fill_with_identity();
        a.view_mut((n, 0), (n, n)).copy_from(&(-&self.m_inv_k));
        a.view_mut((n, n), (n, n)).copy_from(&(-(&self.m_inv_c + &self.m_inv_g * speed)));
        a
    }

    fn modes(&self, speed: f64) -> Vec<Mode> {
        let eigenvalues = self.state_matrix(speed).complex_eigenvalues();
        let damping = &self.m_inv_c + &self.m_inv_g * speed;
        let mut modes: Vec<Mode> = eigenvalues
            .iter()
            .filter(|l| l.im > 0.0 && l.norm() > RIGID_BODY_LIMIT)
            .map(|l| Mode {
                frequency_hz: l.im / (2.0 * std::f64::consts::PI),
                damping_ratio: -l.re / l.norm(),
                whirl: self.whirl(&damping, *l),
            })
            .collect();
        modes.sort_by(|p, q| p.frequency_hz.total_cmp(&q.frequency_hz));
        modes
    }

    /// Whirl direction from the mode shape x, found by inverse iteration on the
    /// quadratic eigenproblem `(λ² I + λ M⁻¹(C + ΩG) + M⁻¹K) x = 0` (size n, not 2n).
    fn whirl(&self, damping: &DMatrix<f64>, lambda: Complex<f64>) -> Whirl {
        let n = self.m_inv_k.nrows();
        let mu = lambda * Complex::new(1.0 + 1e-9, 1e-9);
        let mut d = DMatrix::from_fn(n, n, |i, j| {
            Complex::new(self.m_inv_k[(i, j)], 0.0) + mu * damping[(i, j)]
        });
        for i in 0..n {
            d[(i, i)] += mu * mu;
        }
        let lu = d.lu();
        let mut v = nalgebra::DVector::from_element(n, Complex::new(1.0, 0.3));
        for _ in 0..3 {
            match lu.solve(&v) {
                Some(w) => v = &w / Complex::new(w.norm(), 0.0),
                None => break,
            }
        }
        let mut direction = 0.0;
        let mut size = 0.0;
        for node in 0..self.n_nodes {
            let y = v[dof_index(node, Dof::Y)];
            let z = v[dof_index(node, Dof::Z)];
            direction += (y.conj() * z).im;
            size += y.norm_sqr() + z.norm_sqr();
        }
        if direction.abs() < 1e-3 * size {
            Whirl::Planar
        } else if direction < 0.0 {
            Whirl::Forward
        } else {
            Whirl::Backward
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::material::Material;
    use crate::model::rotor::{Disk, LinearSupport, RayleighDamping, TimoshenkoElement};

    /// Slender, nearly massless shaft, simply supported over L = 1 m, with a disk at a = 0.3 m.
    fn disk_rotor() -> Rotor {
        let shaft = Material { density: 7.85, ..Material::steel() };
        let e = TimoshenkoElement {
            length: 0.1,
            outer_diameter: 0.04,
            inner_diameter: 0.0,
            material: shaft,
            shear_coefficient: None,
        };
        Rotor {
            elements: vec![e; 10],
            disks: vec![Disk { node: 3, mass: 10.0, polar_inertia: 0.2, diametral_inertia: 0.1 }],
            damping: RayleighDamping::default(),
            supports: vec![
                LinearSupport { node: 0, stiffness: 1e12, damping: 0.0, in_drop: false },
                LinearSupport { node: 10, stiffness: 1e12, damping: 0.0, in_drop: false },
            ],
        }
    }

    /// Closed form: Euler–Bernoulli flexibility of a simply supported beam at
    /// x = a (b = L − a), inverted to the 2×2 stiffness of the disk's
    /// (deflection, slope); whirl frequencies ω (forward > 0, backward < 0) are
    /// the roots of `(k11 − mω²)(k22 − Id ω² + Ip Ω ω) − k12² = 0`.
    fn closed_form(speed: f64) -> (Vec<f64>, Vec<f64>) {
        let ei = 2.08e11 * std::f64::consts::PI * 0.04f64.powi(4) / 64.0;
        let (a, b, l) = (0.3, 0.7, 1.0);
        let f11 = a * a * b * b / (3.0 * ei * l);
        let f12 = a * b * (b - a) / (3.0 * ei * l);
        let f22 = (a * a - a * b + b * b) / (3.0 * ei * l);
        let det = f11 * f22 - f12 * f12;
        let (k11, k12, k22) = (f22 / det, -f12 / det, f11 / det);
        let (m, ip, id) = (10.0, 0.2, 0.1);
        let f = |w: f64| (k11 - m * w * w) * (k22 - id * w * w + ip * speed * w) - k12 * k12;
        let roots = |sign: f64| {
            let mut r = Vec::new();
            let mut w0 = 1.0;
            while w0 < 2e4 {
                let w1 = w0 * 1.001;
                if f(sign * w0) * f(sign * w1) < 0.0 {
                    let (mut lo, mut hi) = (w0, w1);
                    for _ in 0..60 {
                        let mid = 0.5 * (lo + hi);
                        if f(sign * lo) * f(sign * mid) <= 0.0 { hi = mid } else { lo = mid }
                    }
                    r.push(0.5 * (lo + hi) / (2.0 * std::f64::consts::PI));
                }
                w0 = w1;
            }
            r
        };
        (roots(1.0), roots(-1.0))
    }

    #[test]
    fn disk_on_massless_shaft_splits_as_the_closed_form() {
        let rotor = disk_rotor();
        for speed in [0.0, 1000.0, 3000.0] {
            let (fw, bw) = closed_form(speed);
            assert_eq!(fw.len(), 2);
            let point = &campbell(&rotor, &[speed])[0];
            let pick = |w: Whirl| -> Vec<f64> {
                point.modes.iter().filter(|m| m.whirl == w || speed == 0.0).map(|m| m.frequency_hz).collect()
            };
            let (f_fe, b_fe) = (pick(Whirl::Forward), pick(Whirl::Backward));
            for (k, f) in fw.iter().enumerate() {
                let fe = if speed == 0.0 { f_fe[2 * k] } else { f_fe[k] };
                assert!((fe / f - 1.0).abs() < 0.01, "Ω={speed}: forward {k}: FE {fe} vs {f}");
            }
            for (k, f) in bw.iter().enumerate() {
                let fe = if speed == 0.0 { b_fe[2 * k + 1] } else { b_fe[k] };
                assert!((fe / f - 1.0).abs() < 0.01, "Ω={speed}: backward {k}: FE {fe} vs {f}");
            }
            if speed > 0.0 {
                assert!(fw[1] > bw[1] * 1.05, "the gyroscopic split must be visible");
            }
        }
    }

    #[test]
    fn critical_speed_of_disk_rotor_meets_1x() {
        let rotor = disk_rotor();
        let crit = critical_speeds(&rotor, 2000.0, 20);
        assert!(!crit.is_empty());
        let (fw, _) = closed_form(crit[0]);
        let w = 2.0 * std::f64::consts::PI * fw[0];
        assert!((w / crit[0] - 1.0).abs() < 0.01, "{} vs {}", w, crit[0]);
    }
}
