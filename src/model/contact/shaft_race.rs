//! Shaft against the bore of a race: the rotor–AB contact of section 2.2 —
//! Hertzian line contact (eq. 22) with Stribeck friction (eqs. 24–27). Shared
//! by every auxiliary-bearing type whose race the shaft touches.

use crate::model::component::{ContactReport, RotorPort, SlipSaturation, StiffTerm};

use super::line_contact::LineContact;
use super::stribeck::StribeckFriction;

/// Geometry and laws of the shaft–race contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShaftRaceContact {
    /// Radial clearance c between shaft and race bore, m.
    pub clearance: f64,
    /// Shaft surface radius R_r at the bearing, m.
    pub shaft_radius: f64,
    pub contact: LineContact,
    pub friction: StribeckFriction,
}

/// The race as the shaft sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RaceMotion {
    pub position: [f64; 2],
    pub velocity: [f64; 2],
    /// Race spin speed, rad/s.
    pub spin: f64,
}

impl RaceMotion {
    /// The race from the bearing states `[u_y, u_z, v_y, v_z, ω, …]` every race
    /// the shaft touches starts with.
    pub fn from_states(x: &[f64]) -> Self {
        Self { position: [x[0], x[1]], velocity: [x[2], x[3]], spin: x[4] }
    }
}

/// Contact kinematics and forces at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ShaftRaceState {
    pub normal_force: f64,
    /// Friction force magnitude along the tangent (signed), N.
    pub friction_force: f64,
    pub penetration: f64,
    /// Unit normal from race centre to shaft centre (zero when apart).
    pub normal: [f64; 2],
    /// Shaft centre relative to the race centre, m.
    pub relative: [f64; 2],
    /// Slip of the shaft surface over the race bore, m/s (eq. 27).
    pub slip: f64,
}

impl ShaftRaceState {
    /// Force of the race on the shaft: normal push inwards, friction against slip (eqs. 18–20).
    pub fn force_on_shaft(&self) -> [f64; 2] {
        let (n, t) = (self.normal, [-self.normal[1], self.normal[0]]);
        [
            -self.normal_force * n[0] - self.friction_force * t[0],
            -self.normal_force * n[1] - self.friction_force * t[1],
        ]
    }
}

impl ShaftRaceContact {
    /// Race bore radius R_b = R_r + c, m.
    pub fn race_radius(&self) -> f64 {
        self.shaft_radius + self.clearance
    }

    /// Eqs. (18)–(27) for the shaft at `port` and the race motion.
    #[inline]
    pub fn evaluate(&self, port: &RotorPort, race: &RaceMotion) -> ShaftRaceState {
        let relative = [port.position[0] - race.position[0], port.position[1] - race.position[1]];
        let e = (relative[0] * relative[0] + relative[1] * relative[1]).sqrt();
        let penetration = e - self.clearance;
        if penetration <= 0.0 || e == 0.0 {
            return ShaftRaceState { penetration, relative, ..Default::default() };
        }
        let normal = [relative[0] / e, relative[1] / e];
        let tangent = [-normal[1], normal[0]];
        let dv = [port.velocity[0] - race.velocity[0], port.velocity[1] - race.velocity[1]];
        let rate = dv[0] * normal[0] + dv[1] * normal[1];
        let slip = dv[0] * tangent[0] + dv[1] * tangent[1] + port.spin_speed * self.shaft_radius
            - race.spin * self.race_radius();
        let normal_force = self.contact.normal_force(penetration, rate);
        let friction_force = self.friction.coefficient(slip) * normal_force;
        ShaftRaceState { normal_force, friction_force, penetration, normal, relative, slip }
    }

    /// The contact quantities results are made of, for a race at `race`.
    pub fn report(&self, port: &RotorPort, race: &RaceMotion, temperature_rises: Option<[f64; 5]>) -> ContactReport {
        let s = self.evaluate(port, race);
        ContactReport {
            normal_force: s.normal_force,
            penetration: s.penetration,
            relative_position: s.relative,
            race_position: race.position,
            race_speed: race.spin,
            shaft_surface_speed: port.spin_speed * self.shaft_radius,
            race_surface_speed: race.spin * self.race_radius(),
            slip_velocity: s.slip,
            friction_power: (s.friction_force * s.slip).abs(),
            load_drag_power: 0.0,
            viscous_drag_power: 0.0,
            temperature_rises,
            ..Default::default()
        }
    }

    /// The contact's stiff Jacobian as two rank-one terms, for a race whose states
    /// start `[u_y, u_z, v_y, v_z, ω]` ([`RaceMotion::from_states`]) with radial
    /// mass `race_mass` and spin inertia `race_inertia`:
    /// - the normal force, `∇F_N = k_N ∇δ + c_N ∇δ̇` (eq. 22), pushing the shaft
    ///   along −n and the race along +n;
    /// - the friction force, `∇F_f = μ ∇F_N + μ'(s) F_N ∇s` (eqs. 25–27), with
    ///   the slip `s = t·(v_shaft − v_race) + Ω R_r − ω R_b`, acting on the shaft
    ///   along −t and against its spin, on the race along +t and with its spin.
    ///
    /// The turning of n with the relative position is left out of the normal
    /// force's term (order F_N/e: a W-method keeps its order with any
    /// approximation of the Jacobian) but kept in the friction's, where it is
    /// the slip's position gradient `−(δ̇/e) t` times the slope and grows with ε_f.
    pub fn stiff_terms(&self, port: &RotorPort, x: &[f64], race_mass: f64, race_inertia: f64, out: &mut Vec<StiffTerm>) {
        self.terms(port, x, race_mass, race_inertia, true, out);
    }

    /// The terms an IMEX method treats implicitly: the normal force as in
    /// [`ShaftRaceContact::stiff_terms`], and the friction force's dependence on
    /// the slip alone, `μ'(s) F_N ∇s` (eq. 25's slope, the stiff part), without
    /// the friction's share `μ ∇F_N` of the normal force's gradient, which the
    /// explicit part carries. Any frozen split keeps the IMEX method's order;
    /// this one lets its filtered error estimate (`sim::imex_ark`) see the slip
    /// as the one stiff coordinate of the friction term (docs/validation.md).
    pub fn coupling_stiff_terms(&self, port: &RotorPort, x: &[f64], race_mass: f64, race_inertia: f64, out: &mut Vec<StiffTerm>) {
        self.terms(port, x, race_mass, race_inertia, false, out);
    }

    /// The friction term of [`ShaftRaceContact::coupling_stiff_terms`] alone
    /// (the normal force's partials left unevaluated).
    pub fn friction_stiff_terms(&self, port: &RotorPort, x: &[f64], race_mass: f64, race_inertia: f64, out: &mut Vec<StiffTerm>) {
        self.terms_of(port, x, race_mass, race_inertia, false, false, out);
    }

    /// Both terms; the friction term's gradient holds `μ ∇F_N` only with `normal_share`.
    fn terms(&self, port: &RotorPort, x: &[f64], race_mass: f64, race_inertia: f64, normal_share: bool, out: &mut Vec<StiffTerm>) {
        self.terms_of(port, x, race_mass, race_inertia, normal_share, true, out);
    }

    /// The normal force's term where `normal`, and the friction's.
    #[allow(clippy::too_many_arguments)]
    fn terms_of(&self, port: &RotorPort, x: &[f64], race_mass: f64, race_inertia: f64, normal_share: bool, normal: bool, out: &mut Vec<StiffTerm>) {
        let race = RaceMotion::from_states(x);
        let s = self.evaluate(port, &race);
        self.terms_at(&s, port, &race, race_mass, race_inertia, normal_share, normal, out);
    }

    /// [`ShaftRaceContact::friction_stiff_terms`] with the contact already
    /// evaluated at `s` (for the race at `race`), as the right-hand side has it.
    pub fn friction_term_of(&self, s: &ShaftRaceState, port: &RotorPort, race: &RaceMotion, race_mass: f64, race_inertia: f64, out: &mut Vec<StiffTerm>) {
        self.terms_at(s, port, race, race_mass, race_inertia, false, false, out);
    }

    #[allow(clippy::too_many_arguments)]
    fn terms_at(&self, s: &ShaftRaceState, port: &RotorPort, race: &RaceMotion, race_mass: f64, race_inertia: f64, normal_share: bool, normal: bool, out: &mut Vec<StiffTerm>) {
        if s.normal_force <= 0.0 {
            return;
        }
        let (n, t) = (s.normal, [-s.normal[1], s.normal[0]]);
        let dv = [port.velocity[0] - race.velocity[0], port.velocity[1] - race.velocity[1]];
        let rate = dv[0] * n[0] + dv[1] * n[1];
        let (k_n, c_n) = if normal || normal_share { self.contact.normal_force_partials(s.penetration, rate) } else { (0.0, 0.0) };
        let (r_r, r_b) = (self.shaft_radius, self.race_radius());
        if normal {
        out.push(StiffTerm {
            d_position: [k_n * n[0], k_n * n[1]],
            d_velocity: [c_n * n[0], c_n * n[1]],
            d_spin: 0.0,
            d_states: [(0, -k_n * n[0]), (1, -k_n * n[1]), (2, -c_n * n[0]), (3, -c_n * n[1]), (0, 0.0), (0, 0.0)],
            port_force: [-n[0], -n[1]],
            spin_torque: 0.0,
            rates: [(2, n[0] / race_mass), (3, n[1] / race_mass), (0, 0.0), (0, 0.0), (0, 0.0), (0, 0.0)],
            rate_columns: [(0, 0.0); 2],
            saturation: None,
        });
        }
        let law = SlipSaturation::new(self.friction, s.normal_force, s.slip);
        let mu = if normal_share { law.coefficient() } else { 0.0 };
        let slope = law.slope();
        // The slip's dependence on the relative position: t turns with it, and
        // ∂(t·Δv)/∂r = −(δ̇/e) t, times F_N μ'(s). Unlike the normal force's
        // turning (order F_N/e) it grows with ε_f: ~3e9 N/m in whirl at the
        // text's 1e4, 3e7 at 100 (docs/validation.md, "The friction slope's turning term").
        let turning = -slope * rate / (s.penetration + self.clearance);
        let d_position = [mu * k_n * n[0] + turning * t[0], mu * k_n * n[1] + turning * t[1]];
        out.push(StiffTerm {
            d_position,
            d_velocity: [mu * c_n * n[0] + slope * t[0], mu * c_n * n[1] + slope * t[1]],
            d_spin: slope * r_r,
            d_states: [
                (0, -d_position[0]),
                (1, -d_position[1]),
                (2, -mu * c_n * n[0] - slope * t[0]),
                (3, -mu * c_n * n[1] - slope * t[1]),
                (4, -slope * r_b),
                (0, 0.0),
            ],
            port_force: [-t[0], -t[1]],
            spin_torque: -r_r,
            rates: [(2, t[0] / race_mass), (3, t[1] / race_mass), (4, r_b / race_inertia), (0, 0.0), (0, 0.0), (0, 0.0)],
            rate_columns: [(0, 0.0); 2],
            saturation: (!normal_share).then_some(law),
        });
    }

    /// Signed gap, m: positive while apart.
    pub fn gap(&self, port: &RotorPort, race_position: [f64; 2]) -> f64 {
        let r = [port.position[0] - race_position[0], port.position[1] - race_position[1]];
        self.clearance - (r[0] * r[0] + r[1] * r[1]).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The friction term's position gradient is the slip's, `F_N μ'(s) ∂s/∂r`:
    /// checked against a central difference of `F_N μ(s(r))` for the shaft and
    /// the race, in stick at the text's ε_f = 1e4 with the shaft approaching
    /// the race (δ̇ ≠ 0), where it is a stiffness of order 1e9 N/m. Leaving the
    /// turning of t out, or its sign or factor wrong, fails the test.
    #[test]
    fn the_friction_terms_position_gradient_is_the_slips() {
        let contact = ShaftRaceContact {
            clearance: 3e-4,
            shaft_radius: 0.0397,
            contact: LineContact { stiffness: 1e10, damping: 0.2 },
            friction: StribeckFriction { mu_static: 0.45, mu_dynamic: 0.35, epsilon_f: 1e4, delta_f: 1.0 },
        };
        let angle = 40f64.to_radians();
        let (n, t) = ([angle.cos(), angle.sin()], [-angle.sin(), angle.cos()]);
        let e = contact.clearance + 2e-5;
        // Backward orbit at 0.3 m/s, approaching at 0.02 m/s; the race spins so that the slip is 1 µm/s.
        let velocity = [-0.3 * t[0] + 0.02 * n[0], -0.3 * t[1] + 0.02 * n[1]];
        let spin_speed = 2000.0;
        let race_spin = (-0.3 + spin_speed * contact.shaft_radius - 1e-6) / contact.race_radius();
        let port = |dy: f64, dz: f64| RotorPort { position: [e * n[0] + dy, e * n[1] + dz], velocity, spin_speed };
        let race = [0.0, 0.0, 0.0, 0.0, race_spin];
        let base = contact.evaluate(&port(0.0, 0.0), &RaceMotion::from_states(&race));
        assert!((base.slip - 1e-6).abs() < 1e-9, "slip {}", base.slip);

        let mut terms = Vec::new();
        contact.coupling_stiff_terms(&port(0.0, 0.0), &race, 0.82, 7e-4, &mut terms);
        let friction = &terms[1];
        let h = 1e-9;
        let force = |p: RotorPort, race_position: [f64; 2]| {
            let r = [race_position[0], race_position[1], 0.0, 0.0, race_spin];
            base.normal_force * contact.friction.coefficient(contact.evaluate(&p, &RaceMotion::from_states(&r)).slip)
        };
        for k in 0..2 {
            let d = if k == 0 { [h, 0.0] } else { [0.0, h] };
            let shaft = (force(port(d[0], d[1]), [0.0; 2]) - force(port(-d[0], -d[1]), [0.0; 2])) / (2.0 * h);
            let race = (force(port(0.0, 0.0), d) - force(port(0.0, 0.0), [-d[0], -d[1]])) / (2.0 * h);
            assert!(shaft.abs() > 1e8, "a stiffness that matters: {shaft:.3e} N/m");
            assert!((friction.d_position[k] / shaft - 1.0).abs() < 1e-4, "shaft {k}: {:.6e} vs {shaft:.6e}", friction.d_position[k]);
            let (index, value) = friction.d_states[k];
            assert_eq!(index, k);
            assert!((value / race - 1.0).abs() < 1e-4, "race {k}: {value:.6e} vs {race:.6e}");
        }
    }
}
