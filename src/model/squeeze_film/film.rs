//! What a squeeze film is made of (SI throughout).

use std::f64::consts::PI;

/// How the film treats sub-ambient pressure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cavitation {
    /// Full film: the pressure may fall below ambient (the "2π film").
    None,
    /// Gümbel (π-film) condition: negative pressures are set to ambient
    /// when the force is integrated. The cavitated region is decided by the
    /// squeeze (velocity) pressure, so the inertia force stays linear in the
    /// acceleration as eq. (53) needs (docs/assumptions.md, "Squeeze film").
    Gumbel,
}

/// How the temporal fluid inertia of eq. (44) enters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FluidInertia {
    /// No fluid inertia: the plain Reynolds equation.
    None,
    /// As eq. (44) prints it, a volume source ρh²/(12μ) ∂²h/∂t². Exact to
    /// first order in the squeeze Reynolds number where the thickness is
    /// uniform; across a land–groove step it drops the term ∇(ρh²/12μ)·∂q/∂t.
    /// The dissertation's model and catcher's default.
    Source,
    /// On the flow, `q = −h³/(12μ) ∇p − ρh²/(12μ) ∂q/∂t`, to first order:
    /// `∇·(h³/(12μ) ∇p) = ∂h/∂t − ∇·(ρh²/(12μ) ∂q₀/∂t)` with q₀ the squeeze
    /// flow. Equal to `Source` in a uniform film, and to the linear bulk-flow
    /// model of Delgado [7] at first order in a grooved one.
    Flux,
}

/// One axial zone of the film: a land or a groove.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilmZone {
    /// Axial length, m.
    pub length: f64,
    /// Radial clearance of the zone at the centred position, m. A groove
    /// carries its effective clearance (Delgado [7]), not its machined depth.
    pub clearance: f64,
    /// Axial elements across the zone.
    pub elements: usize,
}

/// A squeeze film between the damper journal (the race's outer surface) and
/// the damper bore, open (ambient pressure) at both axial ends.
#[derive(Debug, Clone, PartialEq)]
pub struct SqueezeFilm {
    /// Journal radius R, m.
    pub radius: f64,
    /// Land clearance c, m: the eccentricity ratio is ε = |e|/c.
    pub clearance: f64,
    /// Axial zones from one end to the other.
    pub zones: Vec<FilmZone>,
    /// Dynamic viscosity μ, Pa·s.
    pub viscosity: f64,
    /// Density ρ, kg/m³.
    pub density: f64,
    /// The temporal inertia term of eq. (44).
    pub inertia: FluidInertia,
    pub cavitation: Cavitation,
    /// Nodes around the circumference.
    pub n_theta: usize,
}

impl SqueezeFilm {
    /// A centre-grooved damper (Fig. 24): two equal lands of clearance c on
    /// either side of a central groove of effective clearance `ratio · c`.
    #[allow(clippy::too_many_arguments)]
    pub fn centre_grooved(
        radius: f64,
        clearance: f64,
        length: f64,
        groove_length: f64,
        groove_clearance_ratio: f64,
        viscosity: f64,
        density: f64,
        mesh: (usize, usize, usize),
    ) -> Self {
        let (n_theta, land_elements, groove_elements) = mesh;
        let land = 0.5 * (length - groove_length);
        let mut zones = vec![FilmZone { length: land, clearance, elements: land_elements }];
        if groove_length > 0.0 {
            zones.push(FilmZone { length: groove_length, clearance: groove_clearance_ratio * clearance, elements: groove_elements });
        }
        zones.push(FilmZone { length: land, clearance, elements: land_elements });
        Self { radius, clearance, zones, viscosity, density, inertia: FluidInertia::Source, cavitation: Cavitation::Gumbel, n_theta }
    }

    /// Total axial length, m.
    pub fn length(&self) -> f64 {
        self.zones.iter().map(|z| z.length).sum()
    }

    /// Film conductance h³/(12μ), m³/(Pa·s): the left side of eq. (44).
    #[inline]
    pub fn flow_coefficient(&self, h: f64) -> f64 {
        h * h * h / (12.0 * self.viscosity)
    }

    /// Temporal inertia coefficient ρh²/(12μ), s, of eq. (44) (0 without fluid inertia).
    #[inline]
    pub fn inertia_coefficient(&self, h: f64) -> f64 {
        if self.inertia == FluidInertia::None { 0.0 } else { self.density * h * h / (12.0 * self.viscosity) }
    }

    /// Squeeze-film Reynolds number ρωc²/μ of the lands at frequency ω (rad/s).
    pub fn squeeze_reynolds(&self, omega: f64) -> f64 {
        self.density * omega * self.clearance * self.clearance / self.viscosity
    }

    /// Radial thermal resistance of the film between the race and the
    /// housing, K/W, eq. (56) for thermal conductivity `k` of the oil.
    ///
    /// Eq. (56) prints the land and groove terms added (in series). Heat
    /// crosses the film radially through the lands *or* through the groove,
    /// side by side, so the two conduct in parallel; catcher uses the
    /// parallel sum (docs/assumptions.md, "Squeeze film").
    pub fn thermal_resistance(&self, k: f64) -> f64 {
        let r = self.radius;
        let conductance: f64 = self
            .zones
            .iter()
            .map(|z| 2.0 * PI * k * z.length / ((r + z.clearance) / r).ln())
            .sum();
        1.0 / conductance
    }
}
