//! Linearised radial stiffness of a ball AB versus speed (Fig. 14), by
//! numerical perturbation of the ball-by-ball model at its static equilibrium.
//!
//! At inner-race speed ω_i the cage turns at ω_c and each ball is pushed
//! outwards by `m_b (d_m/2 + r) ω_c²`. For an inner-race displacement u (outer
//! race held), every ball's radial position r_j solves its force balance
//! `Q_i(u·e_j − r_j) − Q_e(r_j) + m_b (d_m/2 + r_j) ω_c² = 0` (eqs. 11–14, 17).
//! The inner-race displacement under the radial load F is found by bisection,
//! and `k = −dF_z/du_z` by a central difference, averaged over cage positions.

use crate::model::bearing::BallBearing;

/// Radial force of the balls on the inner race (upwards positive) for an
/// inner-race displacement `u_z` (downwards negative), at inner-race speed ω and
/// cage offset `phase`.
fn ball_force(b: &BallBearing, u_z: f64, omega: f64, phase: f64) -> f64 {
    let omega_c = b.cage_speed(omega);
    let loads = |u_r: f64, r: f64| b.race_loads(u_r, r, 0.0, (0.0, 0.0, 0.0), (0.0, 0.0));
    let mut fz = 0.0;
    for j in 0..b.n_balls {
        let angle = phase + 2.0 * std::f64::consts::PI * j as f64 / b.n_balls as f64;
        let u_r = u_z * angle.sin();
        let g = |r: f64| {
            let (qi, qe) = loads(u_r, r);
            qi - qe + b.ball_mass * (0.5 * b.pitch_diameter + r) * omega_c * omega_c
        };
        let (mut lo, mut hi) = (-1e-3, 1e-3);
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if g(mid) > 0.0 { lo = mid } else { hi = mid }
        }
        let r = 0.5 * (lo + hi);
        fz -= loads(u_r, r).0 * angle.sin();
    }
    fz
}

/// Linearised radial stiffness (N/m) under radial load `load` (N) at inner-race speed ω (rad/s).
pub fn radial_stiffness(b: &BallBearing, omega: f64, load: f64) -> f64 {
    let positions = 8;
    let pitch = 2.0 * std::f64::consts::PI / b.n_balls as f64;
    let mut sum = 0.0;
    for p in 0..positions {
        let phase = -std::f64::consts::FRAC_PI_2 + pitch * p as f64 / positions as f64;
        let (mut lo, mut hi) = (-1e-3, 0.0);
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if ball_force(b, mid, omega, phase) > load { lo = mid } else { hi = mid }
        }
        let u = 0.5 * (lo + hi);
        let h = 1e-8;
        sum += (ball_force(b, u - h, omega, phase) - ball_force(b, u + h, omega, phase)) / (2.0 * h);
    }
    sum / positions as f64
}
