//! Ball-by-ball auxiliary bearing (section 2.1, eqs. 3–17): inner race, outer
//! race and each ball are bodies; balls touch the races through Hertzian point
//! contacts (eqs. 13–14) in their own local radial direction (eqs. 3–4, 11–12,
//! contact angle α₀ = 0: a deep-groove bearing under radial load); the shaft
//! touches the inner race bore as in section 2.2.
//!
//! States: inner race `[u_y, u_z, v_y, v_z, ω_i, θ_i]`, outer race
//! `[w_y, w_z, ẇ_y, ẇ_z]`, cage angle θ_c, then `[r_j, ṙ_j]` for each ball
//! (radial displacement from the pitch circle), then the five temperature
//! rises of the thermal network (shaft, inner race, balls, outer race,
//! housing) when it is on, then the support's own.
//! Ball j sits at φ_j = θ_c + 2πj/Z; the cage turns kinematically at
//! `ω_c = ω_i (1 − D cos α₀/d_m)/2` (outer race not turning).

use crate::model::component::{Component, ContactReport, PortLoad, RotorPort, StiffTerm};
use crate::model::contact::{PointContact, RaceMotion, ShaftRaceContact};
use crate::model::support::{RaceStates, Support, SupportLaw};
use crate::model::thermal::BearingThermal;

use super::drag_torque::DragTorque;

const RACE_STATES: usize = 11;
/// Error scale of the balls' and the outer race's displacements, m: a few
/// times the Hertz deflections of a loaded ball.
const BALL_SCALE: f64 = 1e-5;

/// A ball bearing used as auxiliary bearing.
#[derive(Debug, Clone)]
pub struct BallBearing {
    pub name: String,
    pub node: usize,
    /// Shaft against the inner race bore.
    pub shaft: ShaftRaceContact,
    pub n_balls: usize,
    /// Ball diameter D, m.
    pub ball_diameter: f64,
    /// Pitch diameter d_m, m.
    pub pitch_diameter: f64,
    /// Diametral internal clearance P_d, m.
    pub diametral_clearance: f64,
    /// Ball–inner race and ball–outer race Hertz contacts (k_i, k_e of eqs. 13–14).
    pub inner_contact: PointContact,
    pub outer_contact: PointContact,
    /// Hunt–Crossley damping factor β of the ball contacts, s/m.
    pub ball_contact_damping: f64,
    pub ball_mass: f64,
    pub inner_race_mass: f64,
    /// Spin inertia of the inner race ring alone, kg·m².
    pub inner_race_spin_inertia: f64,
    /// Cage mass, kg (its spin inertia is taken as m_c (d_m/2)²).
    pub cage_mass: f64,
    /// Inertia in the race's spin equation, kg·m²: the inner race plus the
    /// balls and cage it drives, referred to the inner race by the rolling
    /// kinematics ([`BallBearing::equivalent_spin_inertia`]).
    pub race_spin_inertia: f64,
    pub outer_race_mass: f64,
    pub drag: DragTorque,
    pub support: Support,
    pub gravity: f64,
    /// Fatigue bookkeeping of the inner race (section 2.4).
    pub fatigue: FatigueSettings,
    /// Lumped thermal network (section 2.3); its expansions enter the ball contacts.
    pub thermal: Option<BearingThermal>,
}

/// Inputs of the inner-race fatigue life, eqs. (37)–(43).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FatigueSettings {
    /// Circumferential segments of the inner race, eq. (41).
    pub n_segments: usize,
    /// Shear S–N curve `τ_a = τ_f' (2N)^b` of the life every result reports
    /// (default: the published bearing-steel curve, `ShearSnCurve::bearing_steel`).
    pub curve: crate::life::ShearSnCurve,
    /// A calibrated coefficient τ_f' (Pa, same exponent), when the case sets
    /// one; its life is reported beside the uncalibrated one, never instead.
    pub calibrated_coefficient_pa: Option<f64>,
    /// Ball–race friction coefficient of the surface shear, eq. (40).
    pub surface_friction: f64,
}

/// Kinematics and loads of one ball's two contacts at one instant.
#[derive(Debug, Clone, Copy)]
struct BallContact {
    /// Unit radial vector e_j and tangent t_j at the ball.
    e: [f64; 2],
    t: [f64; 2],
    /// Cage speed, rad/s.
    omega_c: f64,
    /// Inner and outer penetrations, m.
    penetration: (f64, f64),
    /// Inner and outer penetration rates, m/s.
    rates: (f64, f64),
    load: BallLoad,
}

/// Forces of one ball on the races at one instant.
#[derive(Debug, Clone, Copy, Default)]
pub struct BallLoad {
    /// Ball angle φ_j, rad.
    pub angle: f64,
    /// Inner and outer contact loads Q_i, Q_e, N.
    pub inner: f64,
    pub outer: f64,
}

impl BallBearing {
    /// Cage speed for inner-race speed ω_i (outer race fixed, α₀ = 0), rad/s.
    pub fn cage_speed(&self, inner_speed: f64) -> f64 {
        0.5 * inner_speed * (1.0 - self.ball_diameter / self.pitch_diameter)
    }

    /// Radial ringing frequency of a ball pressed `deflection` (m) into both
    /// races, rad/s: `√((k_i + k_e)/m_b)` with the Hertz stiffness
    /// `dQ/dδ = 1.5 K δ^(1/2)` of each contact (eqs. 13–14).
    ///
    /// It sets the ball velocities' error scale: for an oscillator ringing at
    /// ω, an error δ in displacement and one of ω δ in velocity carry the same
    /// energy, so a velocity scale of d·ω weighs both alike (docs/assumptions.md).
    pub fn ball_ringing_frequency(&self, deflection: f64) -> f64 {
        let k = 1.5 * (self.inner_contact.stiffness + self.outer_contact.stiffness) * deflection.sqrt();
        (k / self.ball_mass).sqrt()
    }

    /// Spin inertia of the inner race with the balls and cage it drives, kg·m².
    ///
    /// The cage turns at `ω_c = ω_i (1 − γ)/2` and each ball spins about its own
    /// axis at `ω_b = ω_i (d_m/2D)(1 − γ²)` (γ = D/d_m, α₀ = 0, outer race
    /// fixed, rolling without slip; Harris, *Rolling Bearing Analysis*, ch. 8).
    /// Their kinetic energy is then `½ J_eq ω_i²` with
    /// `J_eq = J_i + (J_cage + Z m_b (d_m/2)²)((1 − γ)/2)² + Z (2/5) m_b (D/2)² ((d_m/2D)(1 − γ²))²`
    /// (Lagrange: a kinematically slaved body adds `J (dω/dω_i)²`).
    pub fn equivalent_spin_inertia(&self) -> f64 {
        let (d, dm, z) = (self.ball_diameter, self.pitch_diameter, self.n_balls as f64);
        let gamma = d / dm;
        let cage_ratio = 0.5 * (1.0 - gamma);
        let ball_ratio = dm / (2.0 * d) * (1.0 - gamma * gamma);
        let orbit = (self.cage_mass + z * self.ball_mass) * (0.5 * dm).powi(2);
        let ball_spin = z * 0.4 * self.ball_mass * (0.5 * d).powi(2);
        self.inner_race_spin_inertia + orbit * cage_ratio * cage_ratio + ball_spin * ball_ratio * ball_ratio
    }

    /// Loads (Q_i, Q_e) of one ball on the inner and outer race, N, eqs. (11)–(14)
    /// with α₀ = 0: `δ_i = u_r − r − P_d/4 + ε_i + ε_b`, `δ_e = r − w_r − P_d/4 + ε_b − ε_e`,
    /// for the inner and outer race displacements u_r, w_r along the ball's
    /// direction, its radial position r (m), the growths (ε_i, ε_e, ε_b) of
    /// eqs. (34)–(36) and the penetration rates (m/s) of the damping term.
    #[inline]
    pub fn race_loads(&self, u_r: f64, r: f64, w_r: f64, growth: (f64, f64, f64), rates: (f64, f64)) -> (f64, f64) {
        let (d_i, d_e) = self.penetrations(u_r, r, w_r, growth);
        let beta = self.ball_contact_damping;
        (
            Self::hertz(self.inner_contact.stiffness, beta, d_i, rates.0),
            Self::hertz(self.outer_contact.stiffness, beta, d_e, rates.1),
        )
    }

    /// Penetrations (δ_i, δ_e) of the ball into the inner and outer race, m (eqs. 11–12).
    #[inline]
    fn penetrations(&self, u_r: f64, r: f64, w_r: f64, growth: (f64, f64, f64)) -> (f64, f64) {
        let (eps_i, eps_e, eps_b) = growth;
        let qd = 0.25 * self.diametral_clearance;
        (u_r - r - qd + eps_i + eps_b, r - w_r - qd + eps_b - eps_e)
    }

    fn hertz(stiffness: f64, damping: f64, delta: f64, rate: f64) -> f64 {
        if delta <= 0.0 {
            return 0.0;
        }
        (stiffness * delta * delta.sqrt() * (1.0 + 1.5 * damping * rate)).max(0.0)
    }

    /// Partials (∂Q/∂δ, ∂Q/∂δ̇) of the damped Hertz point contact `Q = k δ^1.5 (1 + 1.5 β δ̇)`;
    /// zero where Q is zero.
    fn hertz_partials(stiffness: f64, damping: f64, delta: f64, rate: f64) -> (f64, f64) {
        let factor = 1.0 + 1.5 * damping * rate;
        if delta <= 0.0 || factor <= 0.0 {
            return (0.0, 0.0);
        }
        let elastic = stiffness * delta * delta.sqrt();
        (1.5 * elastic / delta * factor, 1.5 * damping * elastic)
    }

    fn n_thermal(&self) -> usize {
        if self.thermal.is_some() { 5 } else { 0 }
    }

    fn thermal_offset(&self) -> usize {
        RACE_STATES + 2 * self.n_balls
    }

    /// The support's friction terms on the outer race (states 6–9).
    fn support_friction_terms(&self, x: &[f64], out: &mut Vec<StiffTerm>) {
        let n = self.thermal_offset() + self.n_thermal();
        let race = RaceStates { mass: self.outer_race_mass, position: [6, 7], velocity: [8, 9], internal: n };
        self.support.friction_stiff_terms([x[6], x[7]], [x[8], x[9]], &x[n..], &race, out);
    }

    /// Temperature rises of the network nodes, K (`None` without the network).
    pub fn temperature_rises(&self, x: &[f64]) -> Option<[f64; 5]> {
        self.thermal.as_ref().map(|_| {
            let o = self.thermal_offset();
            [x[o], x[o + 1], x[o + 2], x[o + 3], x[o + 4]]
        })
    }

    /// Ball loads and their rates of change, eqs. (9)–(14), for states `x`,
    /// with the thermal growths of eqs. (34)–(36) in the penetrations.
    /// Calls `each(j, contact)` for every ball.
    #[inline]
    fn balls(&self, x: &[f64], mut each: impl FnMut(usize, &BallContact)) {
        let growth = match &self.thermal {
            Some(t) => t.expansions(&x[self.thermal_offset()..self.thermal_offset() + 5]),
            None => (0.0, 0.0, 0.0),
        };
        let (ui, vi, wo, omega_c) = ([x[0], x[1]], [x[2], x[3]], [x[6], x[7]], self.cage_speed(x[4]));
        let theta_c = x[10];
        let pitch = 2.0 * std::f64::consts::PI / self.n_balls as f64;
        // Ball j sits at θ_c + j·pitch: its direction is ball j−1's turned by
        // the pitch (two sin_cos per call instead of one per ball, which was
        // half of a ball-AB right-hand side; the recurrence's rounding, ~Z·1e-16,
        // is far below the integrator's tolerance).
        let (sin_pitch, cos_pitch) = pitch.sin_cos();
        let (mut s, mut c) = theta_c.sin_cos();
        for j in 0..self.n_balls {
            if j > 0 {
                (s, c) = (s * cos_pitch + c * sin_pitch, c * cos_pitch - s * sin_pitch);
            }
            let angle = theta_c + pitch * j as f64;
            let e = [c, s];
            let t = [-s, c];
            let (r, r_dot) = (x[RACE_STATES + 2 * j], x[RACE_STATES + 2 * j + 1]);
            let u_r = ui[0] * e[0] + ui[1] * e[1];
            // d(u·e)/dt = u̇·e + ω_c u·t.
            let u_rate = vi[0] * e[0] + vi[1] * e[1] + omega_c * (ui[0] * t[0] + ui[1] * t[1]);
            let w_r = wo[0] * e[0] + wo[1] * e[1];
            let w_rate = x[8] * e[0] + x[9] * e[1] + omega_c * (wo[0] * t[0] + wo[1] * t[1]);
            let rates = (u_rate - r_dot, r_dot - w_rate);
            let penetration = self.penetrations(u_r, r, w_r, growth);
            let (inner, outer) = self.race_loads(u_r, r, w_r, growth, rates);
            each(j, &BallContact { e, t, omega_c, penetration, rates, load: BallLoad { angle, inner, outer } });
        }
    }

    /// Load of every ball at states `x` (for results and life bookkeeping).
    pub fn ball_loads(&self, x: &[f64]) -> Vec<BallLoad> {
        let mut out = Vec::with_capacity(self.n_balls);
        self.ball_loads_into(x, &mut out);
        out
    }

    /// The same into `out` (cleared first), for callers that keep the buffer.
    pub fn ball_loads_into(&self, x: &[f64], out: &mut Vec<BallLoad>) {
        out.clear();
        self.balls(x, |_, b| out.push(b.load));
    }
}

impl Component for BallBearing {
    fn name(&self) -> &str {
        &self.name
    }
    fn node(&self) -> usize {
        self.node
    }
    fn clearance(&self) -> f64 {
        self.shaft.clearance
    }
    fn n_states(&self) -> usize {
        RACE_STATES + 2 * self.n_balls + self.n_thermal() + self.support.n_states()
    }
    fn initial_state(&self, x: &mut [f64]) {
        let n = RACE_STATES + 2 * self.n_balls + self.n_thermal();
        x[..n].fill(0.0);
        self.support.initial_state(&mut x[n..]);
    }
    fn state_scales(&self, scale: &mut [f64]) {
        let c = self.shaft.clearance;
        scale[..RACE_STATES].copy_from_slice(&[c, c, c * 1e3, c * 1e3, 1e3, 1e9, BALL_SCALE, BALL_SCALE, BALL_SCALE * 1e3, BALL_SCALE * 1e3, 1e9]);
        let ball_velocity = BALL_SCALE * self.ball_ringing_frequency(BALL_SCALE);
        for j in 0..self.n_balls {
            scale[RACE_STATES + 2 * j] = BALL_SCALE;
            scale[RACE_STATES + 2 * j + 1] = ball_velocity;
        }
        let o = self.thermal_offset();
        scale[o..o + self.n_thermal()].fill(1.0);
        let n = o + self.n_thermal();
        self.support.state_scales(&mut scale[n..]);
    }

    #[inline]
    fn rhs(&self, port: &RotorPort, x: &[f64], dx: &mut [f64]) -> PortLoad {
        let s = self.shaft.evaluate(port, &RaceMotion::from_states(x));
        let on_shaft = s.force_on_shaft();
        let n = self.thermal_offset() + self.n_thermal();
        // Balls, eq. (17): m_b r̈ = Q_i − Q_e + m_b (d_m/2 + r) ω_c² (centrifugal).
        let (mut f_inner, mut f_outer) = ([0.0, 0.0], [0.0, 0.0]);
        let half_pitch = 0.5 * self.pitch_diameter;
        self.balls(x, |j, b| {
            let (e, l, omega_c) = (b.e, b.load, b.omega_c);
            let r = x[RACE_STATES + 2 * j];
            dx[RACE_STATES + 2 * j] = x[RACE_STATES + 2 * j + 1];
            dx[RACE_STATES + 2 * j + 1] = (l.inner - l.outer) / self.ball_mass + (half_pitch + r) * omega_c * omega_c;
            f_inner[0] -= l.inner * e[0];
            f_inner[1] -= l.inner * e[1];
            f_outer[0] += l.outer * e[0];
            f_outer[1] += l.outer * e[1];
        });
        // Inner race, eq. (15): shaft contact reaction plus the balls.
        dx[0] = x[2];
        dx[1] = x[3];
        dx[2] = (f_inner[0] - on_shaft[0]) / self.inner_race_mass;
        dx[3] = (f_inner[1] - on_shaft[1]) / self.inner_race_mass - self.gravity;
        let (load_drag, viscous_drag) = self.drag.torques(x[4], s.normal_force);
        let torque = self.shaft.race_radius() * s.friction_force + load_drag + viscous_drag;
        dx[4] = torque / self.race_spin_inertia;
        // Heat, eqs. (29)–(32): bearing losses H_p + H_v shared by the ball contacts
        // (¼ inner race, ½ balls, ¼ outer race), shaft sliding H_s shared by shaft and inner race.
        if let Some(t) = &self.thermal {
            let bearing_loss = ((load_drag + viscous_drag) * x[4]).abs();
            let sliding = (s.friction_force * s.slip).abs();
            let heat = [0.5 * sliding, 0.5 * sliding + 0.25 * bearing_loss, 0.5 * bearing_loss, 0.25 * bearing_loss, 0.0];
            let o = self.thermal_offset();
            t.rates(&x[o..o + 5], &heat, &mut dx[o..o + 5]);
        }
        dx[5] = x[4];
        // Outer race, eq. (16): balls plus the support.
        let housing = self.support.evaluate([x[6], x[7]], [x[8], x[9]], &x[n..], &mut dx[n..]);
        dx[6] = x[8];
        dx[7] = x[9];
        // (M_OR + M_a) a = F_balls + F_support − M_OR g, eq. (55).
        let m_o = self.outer_race_mass;
        let net = [f_outer[0] + housing.force[0], f_outer[1] + housing.force[1] - m_o * self.gravity];
        [dx[8], dx[9]] = housing.acceleration(m_o, net);
        dx[10] = self.cage_speed(x[4]);
        PortLoad { force: on_shaft, spin_torque: -self.shaft.shaft_radius * s.friction_force }
    }

    fn gap(&self, port: &RotorPort, x: &[f64]) -> f64 {
        self.shaft.gap(port, [x[0], x[1]])
    }

    fn report(&self, port: &RotorPort, x: &[f64]) -> ContactReport {
        let mut r = self.shaft.report(port, &RaceMotion::from_states(x), self.temperature_rises(x));
        (r.load_drag_power, r.viscous_drag_power) = self.drag.losses(x[4], r.normal_force);
        r
    }

    fn energy(&self, port: &RotorPort, x: &[f64]) -> f64 {
        let s = self.shaft.evaluate(port, &RaceMotion::from_states(x));
        let n = self.thermal_offset() + self.n_thermal();
        let mut e = 0.5 * self.inner_race_mass * (x[2] * x[2] + x[3] * x[3])
            + 0.5 * self.race_spin_inertia * x[4] * x[4]
            + 0.5 * self.outer_race_mass * (x[8] * x[8] + x[9] * x[9])
            + self.gravity * (self.inner_race_mass * x[1] + self.outer_race_mass * x[7])
            + self.shaft.contact.potential_energy(s.penetration)
            + self.support.potential_energy([x[6], x[7]], &x[n..]);
        for j in 0..self.n_balls {
            e += 0.5 * self.ball_mass * x[RACE_STATES + 2 * j + 1].powi(2);
        }
        e
    }

    fn coupling_stiff_terms(&self, port: &RotorPort, x: &[f64], out: &mut Vec<StiffTerm>) {
        // Of the terms `stiff_terms` builds the shaft contact's reach the
        // rotor; the support's friction terms are the others an IMEX step takes implicitly.
        self.shaft.coupling_stiff_terms(port, x, self.inner_race_mass, self.race_spin_inertia, out);
        self.support_friction_terms(x, out);
    }

    fn rate_columns(&self) -> Vec<(usize, Vec<f64>)> {
        let n = self.thermal_offset() + self.n_thermal();
        self.support.rate_columns().into_iter().map(|(start, values)| (n + start, values)).collect()
    }

    /// The shaft contact's two terms, and one term per loaded ball contact: the
    /// ball's radial mode between two Hertz contacts (k ∝ Q^(1/3) with a ball of
    /// a few grams) is the stiffest part of the bearing after the friction slope.
    /// Inner contact: `∇Q_i = k(e·∇u + ω_c t·∇u − ∇r) + c(e·∇u̇ − ∇ṙ)`, pushing the
    /// inner race along −e and the ball outwards; outer contact likewise with the
    /// outer race (eqs. 13–17).
    fn stiff_terms(&self, port: &RotorPort, x: &[f64], out: &mut Vec<StiffTerm>) {
        self.shaft.stiff_terms(port, x, self.inner_race_mass, self.race_spin_inertia, out);
        self.support_friction_terms(x, out);
        let n = self.thermal_offset() + self.n_thermal();
        crate::model::support::damping_stiff_terms(&self.support, [x[6], x[7]], [x[8], x[9]], &x[n..], self.outer_race_mass, [6, 7], [8, 9], out);
        let beta = self.ball_contact_damping;
        let (m_i, m_o, m_b) = (self.inner_race_mass, self.outer_race_mass, self.ball_mass);
        self.balls(x, |j, b| {
            let (r, rd) = (RACE_STATES + 2 * j, RACE_STATES + 2 * j + 1);
            let (e, t, wc) = (b.e, b.t, b.omega_c);
            if b.load.inner > 0.0 {
                let (k, c) = Self::hertz_partials(self.inner_contact.stiffness, beta, b.penetration.0, b.rates.0);
                out.push(StiffTerm {
                    d_states: [
                        (0, k * e[0] + c * wc * t[0]),
                        (1, k * e[1] + c * wc * t[1]),
                        (2, c * e[0]),
                        (3, c * e[1]),
                        (r, -k),
                        (rd, -c),
                    ],
                    rates: [(2, -e[0] / m_i), (3, -e[1] / m_i), (rd, 1.0 / m_b), (0, 0.0), (0, 0.0), (0, 0.0)],
                    ..StiffTerm::default()
                });
            }
            if b.load.outer > 0.0 {
                let (k, c) = Self::hertz_partials(self.outer_contact.stiffness, beta, b.penetration.1, b.rates.1);
                out.push(StiffTerm {
                    d_states: [
                        (r, k),
                        (rd, c),
                        (6, -k * e[0] - c * wc * t[0]),
                        (7, -k * e[1] - c * wc * t[1]),
                        (8, -c * e[0]),
                        (9, -c * e[1]),
                    ],
                    rates: [(rd, -1.0 / m_b), (8, e[0] / m_o), (9, e[1] / m_o), (0, 0.0), (0, 0.0), (0, 0.0)],
                    ..StiffTerm::default()
                });
            }
        });
    }
}
