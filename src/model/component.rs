//! The one contract through which nonlinear parts (auxiliary bearings, later
//! thermal networks) plug into the drop simulator.
//!
//! A component touches the rotor at one node. The simulator hands it the
//! node's motion and the spin speed, plus the component's own slice of the
//! state vector; the component returns its state rates and the load it puts
//! on the rotor. The simulator never knows which bearing it integrates.

/// Motion of the rotor where a component touches it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RotorPort {
    /// Node displacement `[y, z]`, m.
    pub position: [f64; 2],
    /// Node velocity `[ẏ, ż]`, m/s.
    pub velocity: [f64; 2],
    /// Rotor spin speed Ω, rad/s.
    pub spin_speed: f64,
}

/// Load a component puts on the rotor.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PortLoad {
    /// Force on the node `[F_y, F_z]`, N.
    pub force: [f64; 2],
    /// Torque about the spin axis, N·m (eq. 21).
    pub spin_torque: f64,
}

/// What a bearing reports about its contact at one instant (for results).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactReport {
    /// Normal contact force on the shaft, N (0 when apart).
    pub normal_force: f64,
    /// Radial penetration beyond the clearance, m (negative: the gap).
    pub penetration: f64,
    /// Shaft position relative to the race centre `[y, z]`, m.
    pub relative_position: [f64; 2],
    /// Race (bearing ring) displacement `[y, z]`, m.
    pub race_position: [f64; 2],
    /// Race spin speed, rad/s.
    pub race_speed: f64,
    /// Surface speed of the shaft from its spin, Ω R_r, m/s.
    pub shaft_surface_speed: f64,
    /// Surface speed of the race bore from its spin, ω R_b, m/s.
    pub race_surface_speed: f64,
    /// Slip velocity of the shaft surface over the race at the contact, m/s.
    pub slip_velocity: f64,
    /// Frictional power dissipated at the contact, W (eq. 32, H_s).
    pub friction_power: f64,
    /// Power of the race's load drag torque, W (eqs. 29–30, H_p).
    pub load_drag_power: f64,
    /// Power of the race's viscous drag torque, W (eq. 31, H_v).
    pub viscous_drag_power: f64,
    /// Temperature rises of the thermal network's nodes, K (shaft, inner race,
    /// balls, outer race, housing), for bearings that model heat.
    pub temperature_rises: Option<[f64; 5]>,
    /// Largest von Mises stress in the bearing's body, Pa, for bearings with
    /// an elastic body (the sleeve).
    pub peak_von_mises_pa: Option<f64>,
    /// Hottest temperature rise of the bearing's body, K, for bearings with a
    /// temperature field (the sleeve).
    pub hottest_rise_k: Option<f64>,
}

impl ContactReport {
    /// Hottest temperature rise the report carries, K, whichever model it comes from.
    pub fn hottest(&self) -> Option<f64> {
        let network = self.temperature_rises.map(|t| t.iter().copied().fold(f64::NEG_INFINITY, f64::max));
        match (network, self.hottest_rise_k) {
            (Some(a), Some(b)) => Some(a.max(b)),
            (a, b) => a.or(b),
        }
    }
}

/// Entries a [`StiffTerm`] may name among a component's own states.
pub const STIFF_TERM_ENTRIES: usize = 6;

/// One rank-one part of a component's stiff Jacobian: a scalar force F (a
/// contact's normal force, its friction force) that depends steeply on the
/// states, and what one newton of it does. The simulator maps it onto the
/// whole state; a linearly implicit integrator treats it implicitly. Entries of
/// the sparse lists that are not used stay `(0, 0.0)`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StiffTerm {
    /// ∂F/∂(node displacement), N/m.
    pub d_position: [f64; 2],
    /// ∂F/∂(node velocity), N·s/m.
    pub d_velocity: [f64; 2],
    /// ∂F/∂Ω, N·s.
    pub d_spin: f64,
    /// ∂F/∂x over the component's own states: (state index, value).
    pub d_states: [(usize, f64); STIFF_TERM_ENTRIES],
    /// Force on the rotor node per newton of F.
    pub port_force: [f64; 2],
    /// Torque on the rotor spin per newton of F, m.
    pub spin_torque: f64,
    /// Rates of the component's own states per newton of F: (state index, value).
    pub rates: [(usize, f64); STIFF_TERM_ENTRIES],
    /// More rates per newton of F, as multiples of the component's dense rate
    /// columns ([`Component::rate_columns`]): (column index, value). A force
    /// on one node of a wavy spring moves all of them through M⁻¹.
    pub rate_columns: [(usize, f64); 2],
    /// For a friction force `F = N μ(s)` (eq. 25) whose gradient above is
    /// `N μ'(s) ∇s`: the law itself, for an integrator that treats the
    /// saturation implicitly instead of its tangent.
    pub saturation: Option<SlipSaturation>,
}

/// |ε_f Δs| within which [`SlipSaturation::nearly_linear`] takes the law for its tangent.
const NEARLY_LINEAR: f64 = 0.03;

/// The regularised friction force `N μ(s)` of a stiff term at slip `s`, m/s,
/// with the normal force N frozen: what an IMEX stage solves for when the
/// arctan of eq. (25) bends within a step (at the text's ε_f = 1e4 its knee is
/// at 1e-4 m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlipSaturation {
    friction: crate::model::contact::StribeckFriction,
    normal_force: f64,
    slip: f64,
    /// σ = N μ'(s) and μ(s) at the slip the law is linearised at.
    sigma: f64,
    mu: f64,
}

impl SlipSaturation {
    pub fn new(friction: crate::model::contact::StribeckFriction, normal_force: f64, slip: f64) -> Self {
        let (mu, slope) = friction.coefficient_and_slope(slip);
        Self { friction, normal_force, slip, sigma: normal_force * slope, mu }
    }

    /// The term's slope σ = N μ'(s), N·s/m: its gradient is σ ∇s.
    pub fn slope(&self) -> f64 {
        self.sigma
    }

    /// μ(s) at the slip the law is linearised at.
    pub fn coefficient(&self) -> f64 {
        self.mu
    }

    /// The normal force N the law is frozen at, N.
    pub fn normal_force(&self) -> f64 {
        self.normal_force
    }

    /// Largest |μ| the law reaches: μ_s (the Stribeck peak).
    pub fn peak_coefficient(&self) -> f64 {
        self.friction.mu_static.abs().max(self.friction.mu_dynamic.abs())
    }

    /// Whether the law stays near its tangent between the linearisation point
    /// and coordinate `x = σ Δs`: |ε_f Δs| ≤ 0.03, where the arctan's curvature
    /// (scale 1/ε_f) bends the increment by at most ε_f|Δs|/2 = 1.5 %. Where
    /// σ ≤ 0 the term is linear.
    pub fn nearly_linear(&self, x: f64) -> bool {
        !(self.sigma > 0.0) || (self.friction.epsilon_f * x / self.sigma).abs() <= NEARLY_LINEAR
    }

    /// The slope N μ'(0) of the law's stick branch at zero slip, N·s/m: the
    /// steepest the law gets where μ_s ≥ μ_d.
    pub fn stick_slope(&self) -> f64 {
        self.normal_force * self.friction.slope(0.0)
    }

    /// The law linearised at coordinate `x = σ Δs` from here, N kept.
    pub fn relinearised(&self, x: f64) -> Self {
        Self::new(self.friction, self.normal_force, self.slip + x / self.sigma)
    }

    /// The coordinate `x = σ Δs` at which the law gives the friction force
    /// `force` (N) with N frozen, if that force lies on the law's stick branch:
    /// |force| ≤ `reach` × min(|μ_s|, |μ_d|) |N|, where μ(s) rises monotonically
    /// through zero. `None` where σ ≤ 0 or the force is beyond that reach.
    pub fn coordinate_for_force(&self, force: f64, reach: f64) -> Option<f64> {
        let sigma = self.sigma;
        let n = self.normal_force;
        let mu_low = self.friction.mu_static.abs().min(self.friction.mu_dynamic.abs());
        if !(sigma.is_finite() && sigma > 0.0 && n > 0.0) || force.abs() > reach * mu_low * n {
            return None;
        }
        let target = force / n;
        // Bracketed Newton on μ(s) = target over the rising branch |ε_f s| ≤ 1e3,
        // from the arctan's inverse (two passes on the Stribeck factor).
        let bound = 1e3 / self.friction.epsilon_f;
        let (mut lo, mut hi) = (-bound, bound);
        let mut s = self.friction.stick_slip_estimate(target, 2).clamp(lo, hi);
        for _ in 0..100 {
            let (mu, slope) = self.friction.coefficient_and_slope(s);
            let r = mu - target;
            if r.abs() <= 1e-15 * target.abs().max(mu_low) {
                return Some(sigma * (s - self.slip));
            }
            if r > 0.0 { hi = s } else { lo = s }
            let newton = s - r / slope;
            s = if slope > 0.0 && newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
        }
        None
    }

    /// The force increment and its derivative at coordinate `x = σ Δs` (the
    /// term's linear coordinate): `φ(x) = N [μ(s + x/σ) − μ(s)]`, `φ'(x) =
    /// N μ'(s + x/σ)/σ`; φ(0) = 0 and φ'(0) = 1, so the tangent is the linear term.
    /// Where σ ≤ 0 (the Stribeck curve's falling branch) the term stays linear.
    pub fn increment(&self, x: f64) -> (f64, f64) {
        let sigma = self.sigma;
        if !(sigma.is_finite() && sigma > 0.0) {
            return (x, 1.0);
        }
        let (mu, slope) = self.friction.coefficient_and_slope(self.slip + x / sigma);
        let n = self.normal_force;
        (n * (mu - self.mu), n * slope / sigma)
    }
}

impl StiffTerm {
    /// Whether the force acts on the rotor or depends on its motion (a shaft
    /// contact), as against one among the component's own states.
    pub fn reaches_rotor(&self) -> bool {
        self.port_force != [0.0; 2] || self.spin_torque != 0.0 || self.d_position != [0.0; 2] || self.d_velocity != [0.0; 2] || self.d_spin != 0.0
    }
}

/// The component contract.
pub trait Component {
    /// Name given in the case (e.g. `left`).
    fn name(&self) -> &str;
    /// Rotor node the component acts on.
    fn node(&self) -> usize;
    /// Radial clearance between shaft and race, m.
    fn clearance(&self) -> f64;
    /// Number of states the component owns.
    fn n_states(&self) -> usize;
    /// States at the instant of the drop (t = 0).
    fn initial_state(&self, x: &mut [f64]);
    /// Typical magnitude of each state, for error control.
    fn state_scales(&self, scale: &mut [f64]);
    /// Writes the state rates into `dx` and returns the load on the rotor.
    fn rhs(&self, port: &RotorPort, x: &[f64], dx: &mut [f64]) -> PortLoad;
    /// Signed contact gap, m: positive while apart. The integrator does not
    /// step through the instant it changes sign.
    fn gap(&self, port: &RotorPort, x: &[f64]) -> f64;
    /// The contact quantities results are made of.
    fn report(&self, port: &RotorPort, x: &[f64]) -> ContactReport;
    /// Mechanical energy stored in the component (kinetic and elastic), J.
    fn energy(&self, port: &RotorPort, x: &[f64]) -> f64;
    /// Dense columns of the component's state rates that its stiff terms
    /// combine ([`StiffTerm::rate_columns`]), each as (first state, values):
    /// registered once, so a term names two of them instead of carrying them.
    /// Default: none.
    fn rate_columns(&self) -> Vec<(usize, Vec<f64>)> {
        Vec::new()
    }
    /// Appends the stiff parts of the component's Jacobian at this instant
    /// (contacts in load). Default: none, the component is integrated explicitly.
    fn stiff_terms(&self, _port: &RotorPort, _x: &[f64], _out: &mut Vec<StiffTerm>) {}
    /// Appends only those stiff terms an IMEX method treats implicitly, in
    /// `stiff_terms`' order: those that reach the rotor, and friction terms
    /// of the component's own (a support's friction contacts). A component
    /// whose own terms are many may skip building the rest.
    fn coupling_stiff_terms(&self, port: &RotorPort, x: &[f64], out: &mut Vec<StiffTerm>) {
        let start = out.len();
        self.stiff_terms(port, x, out);
        keep_terms(out, start, |t| t.reaches_rotor() || t.saturation.is_some());
    }
    /// Appends only the coupling terms that carry a friction law, in
    /// `coupling_stiff_terms`' order: what an integrator holding stuck slips
    /// on their constraint asks at every stage.
    fn friction_stiff_terms(&self, port: &RotorPort, x: &[f64], out: &mut Vec<StiffTerm>) {
        let start = out.len();
        self.coupling_stiff_terms(port, x, out);
        keep_terms(out, start, |t| t.saturation.is_some());
    }
    /// [`Component::rhs`] and [`Component::friction_stiff_terms`] at one
    /// state, for a component whose contact both read to evaluate it once.
    fn rhs_with_friction_terms(&self, port: &RotorPort, x: &[f64], dx: &mut [f64], out: &mut Vec<StiffTerm>) -> PortLoad {
        let load = self.rhs(port, x, dx);
        self.friction_stiff_terms(port, x, out);
        load
    }
}

/// Keeps, of the terms from `start` on, those `keep` accepts, in their order.
fn keep_terms(out: &mut Vec<StiffTerm>, start: usize, keep: impl Fn(&StiffTerm) -> bool) {
    let mut k = start;
    for i in start..out.len() {
        if keep(&out[i]) {
            out.swap(k, i);
            k += 1;
        }
    }
    out.truncate(k);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::contact::StribeckFriction;

    /// The law's inverse on its stick branch: the coordinate it returns gives
    /// the force asked for, from either side of the knee and with μ_s ≠ μ_d;
    /// a force beyond the reach has none.
    #[test]
    fn coordinate_for_force_inverts_the_law_on_its_stick_branch() {
        let friction = StribeckFriction { mu_static: 0.45, mu_dynamic: 0.35, epsilon_f: 1e4, delta_f: 1.0 };
        let normal = 2e3;
        for slip in [-3e-3, -1e-4, 0.0, 2e-5, 5e-4] {
            let law = SlipSaturation::new(friction, normal, slip);
            let now = normal * law.coefficient();
            for share in [-0.89, -0.5, -1e-3, 0.0, 0.2, 0.89] {
                let force = share * 0.35 * normal;
                let x = law.coordinate_for_force(force, 0.9).unwrap_or_else(|| panic!("slip {slip}, force {force}: none"));
                let reached = now + law.increment(x).0;
                assert!((reached - force).abs() < 1e-9 * normal, "slip {slip}: {reached} N against {force} N");
            }
            assert!(law.coordinate_for_force(0.91 * 0.35 * normal, 0.9).is_none());
            assert!(law.coordinate_for_force(-0.91 * 0.35 * normal, 0.9).is_none());
        }
    }

    /// φ(0) = 0 and φ'(0) = 1 (the tangent is the linear term), φ' is φ's
    /// derivative, and φ saturates at the friction limit however far x goes.
    /// On the Stribeck curve's falling branch (slope ≤ 0) the term stays linear.
    #[test]
    fn a_slip_saturation_starts_on_its_tangent_and_saturates() {
        let falling = SlipSaturation::new(StribeckFriction { mu_static: 0.4, mu_dynamic: 0.3, epsilon_f: 1e4, delta_f: 1.0 }, 2e3, -0.2);
        assert!(falling.slope() < 0.0 && falling.increment(7.0) == (7.0, 1.0));
        for (eps, slip) in [(100.0, 0.0), (1e4, 3e-5), (1e4, -2e-4)] {
            let law = SlipSaturation::new(StribeckFriction { mu_static: 0.4, mu_dynamic: 0.3, epsilon_f: eps, delta_f: 1.0 }, 2e3, slip);
            let (phi0, d0) = law.increment(0.0);
            assert!(phi0 == 0.0 && (d0 - 1.0).abs() < 1e-12, "{phi0} {d0}");
            let sigma = law.slope();
            for x in [-3.0 * sigma * 1e-3, 0.5 * sigma * 1e-4, 2.0 * sigma * 1e-2] {
                let h = 1e-6 * x.abs();
                let fd = (law.increment(x + h).0 - law.increment(x - h).0) / (2.0 * h);
                assert!((law.increment(x).1 - fd).abs() < 1e-5 * fd.abs().max(1e-3), "ε {eps}, x {x}: {} vs {fd}", law.increment(x).1);
            }
            let limit = 2e3 * (0.4 + law.friction.coefficient(slip).abs());
            assert!(law.increment(1e12).0.abs() <= limit && law.increment(-1e12).0.abs() <= limit);
        }
    }
}
