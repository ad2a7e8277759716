//! Supports of the bearing's outer ring (race) to the housing.
//!
//! A support is a component of its own: it turns the race's displacement and
//! velocity into a force on the race, and may carry internal states (an
//! O-ring's relaxation states, a squeeze film) that the simulator integrates
//! with the rest. A new damper is a new file here plus one arm of [`Support`].

mod linear_mount;
mod oring;
mod sfd;
pub mod wavy_spring;

pub use linear_mount::LinearMount;
pub use oring::OringMount;
pub use sfd::{FilmSolver, SqueezeFilmDamper};

use crate::model::component::StiffTerm;

/// What the housing does to the race at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SupportReaction {
    /// Force of the housing on the race, N.
    pub force: [f64; 2],
    /// Mass the support adds to the race's own, kg (a squeeze film's
    /// −Λ of eq. 55; zero for springs and O-rings).
    pub added_mass: [[f64; 2]; 2],
}

impl SupportReaction {
    pub fn force(force: [f64; 2]) -> Self {
        Self { force, added_mass: [[0.0; 2]; 2] }
    }

    /// Acceleration of a race of mass `mass` under the net force `net` (housing
    /// included), `(m I + M_a) a = net` (eq. 55), m/s².
    #[inline]
    pub fn acceleration(&self, mass: f64, net: [f64; 2]) -> [f64; 2] {
        let m = &self.added_mass;
        let (a, b, c, d) = (mass + m[0][0], m[0][1], m[1][0], mass + m[1][1]);
        let det = a * d - b * c;
        [(d * net[0] - b * net[1]) / det, (a * net[1] - c * net[0]) / det]
    }
}

/// The contract every support meets.
pub trait SupportLaw {
    /// Number of internal states.
    fn n_states(&self) -> usize {
        0
    }
    /// Internal states at the start of a drop (race centred, at rest).
    fn initial_state(&self, _x: &mut [f64]) {}
    /// Typical magnitude of each internal state, for error control.
    fn state_scales(&self, _scale: &mut [f64]) {}
    /// Reaction of the housing on the race for race displacement `u` (m) and
    /// velocity `v` (m/s); writes the internal state rates into `dx`.
    fn evaluate(&self, u: [f64; 2], v: [f64; 2], x: &[f64], dx: &mut [f64]) -> SupportReaction;
    /// Energy stored in the support, J (for conservation checks).
    fn potential_energy(&self, u: [f64; 2], x: &[f64]) -> f64;
    /// `∂F/∂v` of the housing's force on the race, N·s/m, for supports whose
    /// damping can be stiff on the race's small mass (a squeeze film: 5e6
    /// N·s/m on a 0.6 kg race without fluid inertia); `None` where it is not
    /// (a housing or cage dashpot of 1e3–1e5 N·s/m limits no step).
    fn damping_jacobian(&self, _u: [f64; 2], _v: [f64; 2], _x: &[f64]) -> Option<[[f64; 2]; 2]> {
        None
    }
    /// `∂F/∂u` of the housing's force on the race, N/m, for supports stiff on
    /// the race's small mass (a housing fit of 1e9 N/m on a 0.8 kg race rings
    /// at ~6 kHz, which an explicit step would have to follow); `None` where
    /// it is not.
    fn stiffness_jacobian(&self, _u: [f64; 2], _v: [f64; 2], _x: &[f64]) -> Option<[[f64; 2]; 2]> {
        None
    }
    /// Dense columns of the internal states' rates that the support's
    /// friction terms combine, as (first internal state, values); see
    /// [`crate::model::component::Component::rate_columns`]. Default: none.
    fn rate_columns(&self) -> Vec<(usize, Vec<f64>)> {
        Vec::new()
    }
    /// Appends the friction forces of the support's own contacts as stiff
    /// terms with their law, in the bearing's numbering `race`, for an
    /// integrator that holds their stuck slips (a wavy spring at eq. 63's
    /// ε_f = 1e4: a 1 g contact node's slip relaxes at ~1e8 1/s). Default: none.
    fn friction_stiff_terms(&self, _u: [f64; 2], _v: [f64; 2], _x: &[f64], _race: &RaceStates, _out: &mut Vec<StiffTerm>) {}
}

/// Where a support's race and internal states sit among its bearing's states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RaceStates {
    /// Mass of the race the support carries, kg: a term's rate on the race
    /// is 1/mass per newton, so a support that adds mass to the race (eq. 55)
    /// would have to fold its `(m I + M_a)⁻¹` in.
    pub mass: f64,
    /// Indices of the race's displacement [y, z] and velocity [ẏ, ż].
    pub position: [usize; 2],
    pub velocity: [usize; 2],
    /// Index of the support's first internal state.
    pub internal: usize,
}

/// The support's stiff damping as rank-one terms on the race's velocity
/// states `velocity = [v_y, v_z]` (one term per force component), for a race
/// of mass `race_mass` carrying the support's added mass: the rates per
/// newton are the columns of `(m I + M_a)⁻¹` (eq. 55).
pub fn damping_stiff_terms(
    support: &Support,
    u: [f64; 2],
    v: [f64; 2],
    x: &[f64],
    race_mass: f64,
    position: [usize; 2],
    velocity: [usize; 2],
    out: &mut Vec<StiffTerm>,
) {
    let d = support.damping_jacobian(u, v, x);
    let k = support.stiffness_jacobian(u, v, x);
    if d.is_none() && k.is_none() {
        return;
    }
    let d = d.unwrap_or([[0.0; 2]; 2]);
    let kk = k.unwrap_or([[0.0; 2]; 2]);
    let mut scratch = vec![0.0; support.n_states()];
    let reaction = support.evaluate(u, v, x, &mut scratch);
    for k in 0..2 {
        let mut unit = [0.0; 2];
        unit[k] = 1.0;
        let per_newton = reaction.acceleration(race_mass, unit);
        out.push(StiffTerm {
            d_states: [(velocity[0], d[k][0]), (velocity[1], d[k][1]), (position[0], kk[k][0]), (position[1], kk[k][1]), (0, 0.0), (0, 0.0)],
            rates: [(velocity[0], per_newton[0]), (velocity[1], per_newton[1]), (0, 0.0), (0, 0.0), (0, 0.0), (0, 0.0)],
            ..Default::default()
        });
    }
}

/// The supports catcher knows, dispatched statically.
#[derive(Debug, Clone, PartialEq)]
pub enum Support {
    /// Race fitted in the housing: the housing's own stiffness and damping.
    Fixed(LinearMount),
    /// Race on a spring–damper, e.g. a squirrel cage.
    Spring(LinearMount),
    /// Race in elastomer O-rings (chapter V).
    Oring(OringMount),
    /// Race in a centre-grooved squeeze-film damper on a squirrel cage (chapter III).
    Sfd(SqueezeFilmDamper),
    /// Race in a wavy friction spring (chapter IV).
    WavySpring(wavy_spring::WavySpring),
}

impl Support {
    fn law(&self) -> &dyn SupportLaw {
        match self {
            Support::Fixed(m) | Support::Spring(m) => m,
            Support::Oring(m) => m,
            Support::Sfd(m) => m,
            Support::WavySpring(m) => m,
        }
    }
    pub fn kind(&self) -> &'static str {
        match self {
            Support::Fixed(_) => "fixed",
            Support::Spring(_) => "spring",
            Support::Oring(_) => "oring",
            Support::Sfd(_) => "sfd",
            Support::WavySpring(_) => "wavy_spring",
        }
    }
}

impl SupportLaw for Support {
    fn n_states(&self) -> usize {
        self.law().n_states()
    }
    fn initial_state(&self, x: &mut [f64]) {
        self.law().initial_state(x)
    }
    fn state_scales(&self, scale: &mut [f64]) {
        self.law().state_scales(scale)
    }
    fn evaluate(&self, u: [f64; 2], v: [f64; 2], x: &[f64], dx: &mut [f64]) -> SupportReaction {
        match self {
            Support::Fixed(m) | Support::Spring(m) => m.evaluate(u, v, x, dx),
            Support::Oring(m) => m.evaluate(u, v, x, dx),
            Support::Sfd(m) => m.evaluate(u, v, x, dx),
            Support::WavySpring(m) => m.evaluate(u, v, x, dx),
        }
    }
    fn potential_energy(&self, u: [f64; 2], x: &[f64]) -> f64 {
        self.law().potential_energy(u, x)
    }
    fn damping_jacobian(&self, u: [f64; 2], v: [f64; 2], x: &[f64]) -> Option<[[f64; 2]; 2]> {
        self.law().damping_jacobian(u, v, x)
    }
    fn stiffness_jacobian(&self, u: [f64; 2], v: [f64; 2], x: &[f64]) -> Option<[[f64; 2]; 2]> {
        self.law().stiffness_jacobian(u, v, x)
    }
    fn rate_columns(&self) -> Vec<(usize, Vec<f64>)> {
        self.law().rate_columns()
    }
    fn friction_stiff_terms(&self, u: [f64; 2], v: [f64; 2], x: &[f64], race: &RaceStates, out: &mut Vec<StiffTerm>) {
        self.law().friction_stiff_terms(u, v, x, race, out)
    }
}
