//! The case file as written: serde structs with unit-suffixed fields and
//! documented defaults. Unknown keys are errors.

use serde::{Deserialize, Serialize};

/// A drop case (`studies/cases/*.toml`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSpec {
    #[serde(default)]
    pub case: CaseInfo,
    pub rotor: RotorSpec,
    /// Magnetic bearings (`[[amb]]`).
    #[serde(default)]
    pub amb: Vec<AmbSpec>,
    /// Auxiliary bearings (`[[bearing]]`).
    #[serde(default)]
    pub bearing: Vec<BearingSpec>,
    pub drop: DropSpec,
    #[serde(default)]
    pub solver: SolverSpec,
    #[serde(default)]
    pub output: OutputSpec,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseInfo {
    /// Case name; defaults to the file name.
    pub name: Option<String>,
    #[serde(default)]
    pub description: String,
}

/// Shaft material, elements, disks, supports for linear analysis, imbalance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorSpec {
    /// Young's modulus, Pa.
    pub e_pa: f64,
    /// Shear modulus, Pa (give this or `nu`).
    pub g_pa: Option<f64>,
    /// Poisson's ratio (give this or `g_pa`).
    pub nu: Option<f64>,
    pub density_kg_m3: f64,
    /// Timoshenko shear coefficient; default: Cowper's for a hollow circle.
    pub shear_coefficient: Option<f64>,
    /// Proportional damping, eqs. (86)–(87); default none.
    pub damping: Option<DampingSpec>,
    pub element: Vec<ElementSpec>,
    #[serde(default)]
    pub disk: Vec<DiskSpec>,
    /// Linear supports for `catcher modes`; in a drop only those with `in_drop = true`.
    #[serde(default)]
    pub support: Vec<LinearSupportSpec>,
    #[serde(default)]
    pub imbalance: Vec<ImbalanceSpec>,
}

/// Either damping ratios at two frequencies (eq. 87) or the coefficients.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DampingSpec {
    /// Damping ratio at both frequencies of `frequencies_hz`.
    pub zeta: Option<f64>,
    pub frequencies_hz: Option<[f64; 2]>,
    /// Mass-proportional coefficient α_M, 1/s.
    pub alpha_m_per_s: Option<f64>,
    /// Stiffness-proportional coefficient α_K, s.
    pub alpha_k_s: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElementSpec {
    pub length_mm: f64,
    pub od_mm: f64,
    #[serde(default)]
    pub id_mm: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DiskSpec {
    pub node: usize,
    pub mass_kg: f64,
    pub ip_kg_m2: f64,
    pub id_kg_m2: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearSupportSpec {
    pub node: usize,
    pub k_n_per_m: f64,
    #[serde(default)]
    pub c_ns_per_m: f64,
    /// Keep the support engaged through the drop (a bearing that does not
    /// let go, e.g. the test rig's self-aligning bearing); default false.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub in_drop: bool,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImbalanceSpec {
    pub node: usize,
    /// Imbalance U = m·e, kg·m.
    pub amount_kg_m: f64,
    #[serde(default)]
    pub phase_deg: f64,
}

/// A magnetic bearing: clearance for eq. (79), optional linear force (partial drop).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AmbSpec {
    pub node: usize,
    pub clearance_mm: f64,
    /// Stiffness still acting during the drop, N/m; default 0 (AMB failed).
    #[serde(default)]
    pub k_n_per_m: f64,
    #[serde(default)]
    pub c_ns_per_m: f64,
}

/// An auxiliary bearing; `type` selects the model.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum BearingSpec {
    Ring(RingSpec),
    Ball(BallSpec),
    Sleeve(SleeveSpec),
}

impl<'de> Deserialize<'de> for BearingSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let (name, body) = super::tagged::split(d, "type", &["ring", "ball", "sleeve"])?;
        Ok(match name.as_str() {
            "ring" => Self::Ring(super::tagged::body(body)?),
            "ball" => Self::Ball(super::tagged::body(body)?),
            _ => Self::Sleeve(super::tagged::body(body)?),
        })
    }
}

impl BearingSpec {
    pub fn name(&self) -> &str {
        match self {
            BearingSpec::Ring(r) => &r.name,
            BearingSpec::Ball(b) => &b.name,
            BearingSpec::Sleeve(s) => &s.name,
        }
    }
    /// The race's support (the sleeve has its own mount instead).
    pub fn support(&self) -> Option<&SupportSpec> {
        match self {
            BearingSpec::Ring(r) => Some(&r.support),
            BearingSpec::Ball(b) => Some(&b.support),
            BearingSpec::Sleeve(_) => None,
        }
    }
}

impl CaseSpec {
    /// Files the case reads besides itself (O-ring data sets and fitted
    /// models), as written: relative to the case file.
    pub fn input_files(&self) -> Vec<String> {
        let mut files = Vec::new();
        for b in &self.bearing {
            if let Some(SupportSpec::Oring(OringSpec { data, model, .. })) = b.support() {
                files.extend(data.iter().cloned());
                files.extend(model.iter().cloned());
            }
        }
        files
    }
}

/// Ball-by-ball bearing (section 2.1). Masses, inertia and Hertz constants are
/// computed from the geometry and material, not typed in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BallSpec {
    pub name: String,
    pub node: usize,
    /// Radial clearance between shaft and inner-race bore, mm.
    pub clearance_mm: f64,
    /// A named bearing whose geometry fills the fields below that the case
    /// leaves out: `"table2"` (Table 2), `"6016"` (Tables 7, 9) or `"7009"`
    /// (the chapter VII rig; a bare
    /// `--set bearing.preset=6016` is read as the name too).
    #[serde(default, deserialize_with = "name_or_number")]
    pub preset: Option<String>,
    /// Inner-race bore, mm (must equal the shaft diameter plus twice the clearance).
    pub bore_mm: Option<f64>,
    pub outer_diameter_mm: Option<f64>,
    pub width_mm: Option<f64>,
    pub pitch_diameter_mm: Option<f64>,
    pub ball_diameter_mm: Option<f64>,
    pub n_balls: Option<usize>,
    /// Groove curvature factors f = r_groove/D; defaults 0.52 (inner), 0.53 (outer).
    #[serde(default = "default_f_inner")]
    pub f_inner: f64,
    #[serde(default = "default_f_outer")]
    pub f_outer: f64,
    /// Diametral internal clearance, µm; default 0.
    #[serde(default)]
    pub diametral_clearance_um: f64,
    /// Outer-ring wall thickness, mm, when the outer diameter cannot be used
    /// (Table 2's outer diameter is smaller than its outer raceway).
    pub outer_ring_thickness_mm: Option<f64>,
    #[serde(default = "steel_e")]
    pub e_pa: f64,
    #[serde(default = "steel_nu")]
    pub nu: f64,
    #[serde(default = "steel_density")]
    pub density_kg_m3: f64,
    /// Shaft–inner race contact damping β, s/m.
    #[serde(default = "default_contact_damping")]
    pub contact_damping_s_per_m: f64,
    /// Ball–race contact damping β of eqs. (13)–(14), s/m.
    #[serde(default = "default_contact_damping")]
    pub ball_contact_damping_s_per_m: f64,
    /// Cage mass, kg; default 10 % of the ball set's mass (docs/assumptions.md).
    pub cage_mass_kg: Option<f64>,
    pub friction: FrictionSpec,
    pub drag: Option<DragSpec>,
    pub support: SupportSpec,
    #[serde(default)]
    pub fatigue: FatigueSpec,
    #[serde(default)]
    pub thermal: ThermalSpec,
}

/// Lumped thermal network (section 2.3, Table 1). Thermal masses come from the geometry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThermalSpec {
    /// Model heat and thermal growth; default true.
    #[serde(default = "yes")]
    pub enabled: bool,
    /// Housing outer diameter, mm; default: bearing outer diameter + 40 mm.
    pub housing_diameter_mm: Option<f64>,
    /// Housing length, mm; default: twice the bearing width.
    pub housing_length_mm: Option<f64>,
    /// Shaft length conducting to the ambient, mm; default 100.
    #[serde(default = "default_shaft_length")]
    pub shaft_length_mm: f64,
    /// Conductivity of steel, W/(m·K); default 45.
    #[serde(default = "default_k_steel")]
    pub k_steel_w_per_m_k: f64,
    /// Conductivity of the lubricant, W/(m·K); default 0.13 (mineral oil/grease).
    #[serde(default = "default_k_lubricant")]
    pub k_lubricant_w_per_m_k: f64,
    /// Convection at the housing and the shaft end, W/(m²·K); defaults 20 and 50.
    #[serde(default = "default_h_housing")]
    pub h_housing_w_per_m2_k: f64,
    #[serde(default = "default_h_shaft")]
    pub h_shaft_w_per_m2_k: f64,
    /// Specific heat of steel, J/(kg·K); default 460.
    #[serde(default = "default_cp")]
    pub specific_heat_j_per_kg_k: f64,
    /// Thermal expansion coefficient, 1/K; default 11.7e-6.
    #[serde(default = "default_expansion")]
    pub expansion_per_k: f64,
}

impl Default for ThermalSpec {
    fn default() -> Self {
        toml::from_str("").expect("all thermal fields have defaults")
    }
}

fn yes() -> bool {
    true
}
fn default_shaft_length() -> f64 {
    100.0
}
fn default_k_steel() -> f64 {
    45.0
}
fn default_k_lubricant() -> f64 {
    0.13
}
fn default_h_housing() -> f64 {
    20.0
}
fn default_h_shaft() -> f64 {
    50.0
}
fn default_cp() -> f64 {
    460.0
}
fn default_expansion() -> f64 {
    11.7e-6
}

/// Inner-race fatigue life inputs (section 2.4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FatigueSpec {
    /// Circumferential segments of the inner race (eq. 41); default 100 (Table 2).
    #[serde(default = "default_segments")]
    pub n_segments: usize,
    /// Shear S–N curve τ_a = τ_f' (2N)^b: τ_f', Pa; default 2.58e9, the
    /// published AISI 52100 torsion curve (`ShearSnCurve::bearing_steel`, docs/assumptions.md).
    #[serde(default = "default_sn_coefficient")]
    pub sn_coefficient_pa: f64,
    /// Basquin exponent b; default −1/10.1.
    #[serde(default = "default_sn_exponent")]
    pub sn_exponent: f64,
    /// A calibrated τ_f', Pa (same exponent), from `catcher calibrate-life`;
    /// its life is reported as `fatigue_life_drops_calibrated` beside the uncalibrated one.
    pub calibrated_sn_coefficient_pa: Option<f64>,
    /// Shear endurance limit, Pa; default 0 (none).
    #[serde(default)]
    pub sn_endurance_limit_pa: f64,
    /// Ball–race friction coefficient for the surface shear (eq. 40); default 0.2.
    #[serde(default = "default_surface_friction")]
    pub surface_friction: f64,
}

impl Default for FatigueSpec {
    fn default() -> Self {
        Self {
            n_segments: default_segments(),
            sn_coefficient_pa: default_sn_coefficient(),
            sn_exponent: default_sn_exponent(),
            sn_endurance_limit_pa: 0.0,
            calibrated_sn_coefficient_pa: None,
            surface_friction: default_surface_friction(),
        }
    }
}

fn default_segments() -> usize {
    100
}
fn default_sn_coefficient() -> f64 {
    crate::life::ShearSnCurve::bearing_steel().coefficient_pa
}
fn default_sn_exponent() -> f64 {
    crate::life::ShearSnCurve::bearing_steel().exponent
}
fn default_surface_friction() -> f64 {
    0.2
}

/// A name that may be written as a bare number (bearing designations).
fn name_or_number<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<String>, D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Name {
        Text(String),
        Number(u64),
    }
    Ok(Option::<Name>::deserialize(d)?.map(|n| match n {
        Name::Text(s) => s,
        Name::Number(n) => n.to_string(),
    }))
}

fn default_f_inner() -> f64 {
    0.52
}
fn default_f_outer() -> f64 {
    0.53
}
fn steel_density() -> f64 {
    7850.0
}

/// Sleeve (bushing) bearing, chapter VI: an elastic, heat-conducting ring of
/// 4-node quadrilaterals in plane strain against the rigid rotor surface.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SleeveSpec {
    pub name: String,
    pub node: usize,
    /// Radial clearance between the shaft and the bore, mm.
    pub clearance_mm: f64,
    /// Bore diameter, mm; default the shaft's diameter plus twice the clearance (it must equal that).
    pub bore_mm: Option<f64>,
    pub outer_diameter_mm: f64,
    /// Axial width, mm.
    pub width_mm: f64,
    /// `bronze`, `steel` or `aluminium` (Table 14); the fields below override it one by one.
    #[serde(default = "default_sleeve_material")]
    pub material: String,
    pub e_pa: Option<f64>,
    pub nu: Option<f64>,
    pub density_kg_m3: Option<f64>,
    pub specific_heat_j_per_kg_k: Option<f64>,
    pub conductivity_w_per_m_k: Option<f64>,
    pub expansion_per_k: Option<f64>,
    pub yield_strength_pa: Option<f64>,
    /// Elements through the wall and round the ring; default 2 × 24 (section 6.4).
    #[serde(default)]
    pub mesh: SleeveMeshSpec,
    /// Friction at the bore (eq. 109); μ_d defaults to the material's unlubricated one (Table 14).
    #[serde(default)]
    pub friction: SleeveFrictionSpec,
    /// The sleeve's outer surface: on springs (Table 14) or fixed.
    pub support: SleeveSupportSpec,
    /// Proportional damping, eqs. (86)–(87); default ζ 0.01 (Table 13) at 1 and 20 kHz.
    #[serde(default = "default_sleeve_damping")]
    pub damping: DampingSpec,
    /// Penalty stiffness of a bore node as a multiple of the sleeve's largest
    /// stiffness entry; the text's 1e4 is the default.
    #[serde(default = "default_penalty_factor")]
    pub penalty_factor: f64,
    /// `guyan` (the surface nodes, eqs. 65–70) or `full` (the reference).
    #[serde(default)]
    pub reduction: ReductionSpec,
    /// The sleeve's modes up to this frequency are dynamic, the rest
    /// quasi-static (modal acceleration), Hz; default 20 kHz.
    #[serde(default = "default_sleeve_cutoff")]
    pub modal_cutoff_hz: f64,
    #[serde(default)]
    pub thermal: SleeveThermalSpec,
}

fn default_sleeve_material() -> String {
    "bronze".into()
}
fn default_sleeve_cutoff() -> f64 {
    20_000.0
}
fn default_penalty_factor() -> f64 {
    1e4
}
fn default_sleeve_damping() -> DampingSpec {
    DampingSpec { zeta: Some(0.01), frequencies_hz: Some([1000.0, 20000.0]), alpha_m_per_s: None, alpha_k_s: None }
}

/// Stribeck friction at the bore, eq. (109): as [`FrictionSpec`], with μ_d
/// taken from the material unless given, so `--set bearing.material=steel`
/// changes the friction with the material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct SleeveFrictionSpec {
    pub mu_static: Option<f64>,
    pub mu_dynamic: Option<f64>,
    /// ε_f, s/m; default 1e4 (Fig. 8).
    pub epsilon_f_s_per_m: Option<f64>,
    /// δ_f, s/m; default 1.
    pub delta_f_s_per_m: Option<f64>,
}

/// The sleeve's mesh, Tables 11 and 13.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SleeveMeshSpec {
    pub radial: usize,
    pub circumferential: usize,
}

impl Default for SleeveMeshSpec {
    fn default() -> Self {
        Self { radial: 2, circumferential: 24 }
    }
}

/// How the sleeve is held: a spring and damper per outer node in y and z (Table 14), or fixed.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum SleeveSupportSpec {
    Springs(SleeveSpringsSpec),
    Fixed(SleeveFixedSpec),
}

impl<'de> Deserialize<'de> for SleeveSupportSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let (name, body) = super::tagged::split(d, "type", &["springs", "fixed"])?;
        Ok(match name.as_str() {
            "springs" => Self::Springs(super::tagged::body(body)?),
            _ => Self::Fixed(super::tagged::body(body)?),
        })
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SleeveSpringsSpec {
    /// Stiffness of each spring, N/m (Table 14: 4.6e7).
    pub stiffness_n_per_m: f64,
    /// Damping of each spring, N·s/m (Table 14: 278).
    #[serde(default)]
    pub damping_ns_per_m: f64,
    /// How many such springs hold the sleeve, in y and in z each; default 24,
    /// one per outer node of the text's 24-element mesh (section 6.4). Their
    /// total is spread evenly over the outer nodes of whatever mesh the case
    /// uses, so the mount does not stiffen as the mesh is refined.
    #[serde(default = "default_sleeve_springs")]
    pub springs: usize,
}

fn default_sleeve_springs() -> usize {
    24
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SleeveFixedSpec {}

/// The sleeve's temperature field (section 6.1.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SleeveThermalSpec {
    /// Model heat and thermal expansion; default true.
    #[serde(default = "yes")]
    pub enabled: bool,
    /// Convection on the bore, W/(m²·K); default 20 (Table 12).
    #[serde(default = "default_bore_convection")]
    pub bore_convection_w_per_m2_k: f64,
}

impl Default for SleeveThermalSpec {
    fn default() -> Self {
        Self { enabled: true, bore_convection_w_per_m2_k: default_bore_convection() }
    }
}

fn default_bore_convection() -> f64 {
    20.0
}

/// Lumped rigid-race bearing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RingSpec {
    pub name: String,
    pub node: usize,
    /// Radial clearance between shaft and race bore, mm.
    pub clearance_mm: f64,
    /// Contact (race) width, mm.
    pub width_mm: f64,
    /// Race radial mass, kg.
    pub mass_kg: f64,
    /// Race spin inertia, kg·m².
    pub spin_inertia_kg_m2: f64,
    /// Race material; default steel (2.08e11 Pa, ν 0.3).
    #[serde(default = "steel_e")]
    pub e_pa: f64,
    #[serde(default = "steel_nu")]
    pub nu: f64,
    /// Hunt–Crossley contact damping β of eq. (22), s/m.
    #[serde(default = "default_contact_damping")]
    pub contact_damping_s_per_m: f64,
    pub friction: FrictionSpec,
    /// Race drag torque; default none.
    pub drag: Option<DragSpec>,
    pub support: SupportSpec,
}

/// Stribeck friction, eq. (25).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionSpec {
    /// Static coefficient μ_s; default μ_d (no Stribeck peak, as section 4.5 takes it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu_static: Option<f64>,
    pub mu_dynamic: f64,
    /// ε_f, s/m; default 1e4 (Fig. 8).
    #[serde(default = "default_epsilon_f")]
    pub epsilon_f_s_per_m: f64,
    /// δ_f, s/m; default 1 (Fig. 8).
    #[serde(default = "default_delta_f")]
    pub delta_f_s_per_m: f64,
}

/// Palmgren drag torque of the rotating ring.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DragSpec {
    /// Pitch diameter d_m of eq. (29), mm; a ball bearing's own by default.
    pub pitch_diameter_mm: Option<f64>,
    /// Lubrication factor f0; default 2 (grease-lubricated deep-groove ball bearing).
    #[serde(default = "default_f0")]
    pub f0: f64,
    /// Load factor f1; default 5e-4.
    #[serde(default = "default_f1")]
    pub f1: f64,
    /// Lubricant viscosity, cSt; default 20.
    #[serde(default = "default_viscosity")]
    pub viscosity_cst: f64,
}

/// Support of the race; `type` selects it.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum SupportSpec {
    Fixed(FixedSpec),
    Spring(SpringSpec),
    Oring(OringSpec),
    /// Race in a centre-grooved squeeze-film damper on a squirrel cage
    /// (chapter III, Table 5).
    Sfd(SfdSpec),
    /// Race in a wavy friction spring (chapter IV, Table 6).
    WavySpring(WavySpringSpec),
}

impl<'de> Deserialize<'de> for SupportSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let (name, body) = super::tagged::split(d, "type", &["fixed", "spring", "oring", "sfd", "wavy_spring"])?;
        Ok(match name.as_str() {
            "fixed" => Self::Fixed(super::tagged::body(body)?),
            "spring" => Self::Spring(super::tagged::body(body)?),
            "oring" => Self::Oring(super::tagged::body(body)?),
            "sfd" => Self::Sfd(super::tagged::body(body)?),
            _ => Self::WavySpring(super::tagged::body(body)?),
        })
    }
}

/// Race in the housing: housing stiffness, default 1e9 N/m, damping default 1e3 N·s/m.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FixedSpec {
    #[serde(default = "default_housing_k")]
    pub stiffness_n_per_m: f64,
    #[serde(default = "default_housing_c")]
    pub damping_ns_per_m: f64,
    /// Horizontal (y) stiffness where it differs, N/m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub horizontal_stiffness_n_per_m: Option<f64>,
    /// Vertical (z, along gravity) stiffness where it differs, N/m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertical_stiffness_n_per_m: Option<f64>,
}

/// Race on a spring–damper (e.g. a squirrel cage, 5e8 N/m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringSpec {
    pub stiffness_n_per_m: f64,
    #[serde(default)]
    pub damping_ns_per_m: f64,
    /// Horizontal (y) stiffness where it differs, N/m (e.g. the rig's load cells, Table 17).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub horizontal_stiffness_n_per_m: Option<f64>,
    /// Vertical (z, along gravity) stiffness where it differs, N/m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertical_stiffness_n_per_m: Option<f64>,
}

/// Race in elastomer O-rings (chapter V): one ring's frequency-dependent
/// stiffness from data files (relative to the case file), fitted and
/// interpolated to the squeeze ratio.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OringSpec {
    /// O-ring data files (CSV), fitted on one pole grid and interpolated at `squeeze_ratio_percent`…
    #[serde(default)]
    pub data: Vec<String>,
    /// …or one fitted model (`model.json` of `catcher fit-oring`) used as it is.
    pub model: Option<String>,
    /// Required with `data`; with `model`, checked against the model's metadata.
    pub squeeze_ratio_percent: Option<f64>,
    #[serde(default = "default_rings")]
    pub n_rings: f64,
    pub terms: Option<usize>,
    #[serde(default = "default_fit_error")]
    pub target_error: f64,
}

/// A wavy friction spring (Table 6 names and defaults; docs/assumptions.md, "Wavy friction spring").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WavySpringSpec {
    #[serde(default = "wfs::n_bumps")]
    pub n_bumps: usize,
    #[serde(default = "wfs::thickness_mm")]
    pub thickness_mm: f64,
    #[serde(default = "wfs::width_mm")]
    pub width_mm: f64,
    #[serde(default = "wfs::e_pa")]
    pub e_pa: f64,
    #[serde(default = "wfs::nu")]
    pub nu: f64,
    #[serde(default = "wfs::density_kg_m3")]
    pub density_kg_m3: f64,
    /// Lengths of a bump's six elements (Fig. 42), mm.
    #[serde(default = "wfs::element_lengths_mm")]
    pub element_lengths_mm: Vec<f64>,
    /// Their angles against the strip's base line, degrees (rising positive).
    #[serde(default = "wfs::element_angles_deg")]
    pub element_angles_deg: Vec<f64>,
    /// Arc the spring covers, degrees.
    #[serde(default = "wfs::arc_deg")]
    pub arc_deg: f64,
    /// Direction of the middle of the gap between the ends, degrees from +y towards +z (90: top).
    #[serde(default = "wfs::gap_direction_deg")]
    pub gap_direction_deg: f64,
    /// Outer-race diameter the spring wraps, mm; default: the ball bearing's outer diameter.
    pub race_diameter_mm: Option<f64>,
    /// Housing springs at the crests (Fig. 46), N/m.
    #[serde(default = "wfs::housing_k_n_per_m")]
    pub housing_k_n_per_m: f64,
    /// A rigid housing: its contacts get the race contacts' penalty stiffness.
    #[serde(default)]
    pub housing_rigid: bool,
    /// Penalty stiffness of a race contact, N/m; default 2e7 (Table 6).
    #[serde(default = "wfs::contact_k_n_per_m")]
    pub contact_k_n_per_m: f64,
    /// Damping of a closed contact, N·s/m.
    #[serde(default)]
    pub contact_damping_ns_per_m: f64,
    /// Stiffness-proportional damping of the strip α_K, s.
    #[serde(default)]
    pub alpha_k_s: f64,
    /// μ_w, the spring's friction at the race and the housing (dynamic).
    #[serde(default)]
    pub mu_dynamic: f64,
    /// Static coefficient; default equal to `mu_dynamic` (section 4.5).
    pub mu_static: Option<f64>,
    #[serde(default = "default_epsilon_f")]
    pub epsilon_f_s_per_m: f64,
    #[serde(default = "wfs::delta_f_s_per_m")]
    pub delta_f_s_per_m: f64,
    /// `guyan` (contact nodes only, eqs. 65–70) or `full` (the reference).
    #[serde(default)]
    pub reduction: ReductionSpec,
    /// Whether the integrator holds the contacts' friction implicitly (the
    /// default: at eq. 63's ε_f = 1e4 a contact node's slip relaxes at
    /// ~1e8 1/s); `false` leaves it to the explicit part, the reference.
    #[serde(default = "yes")]
    pub implicit_friction: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ReductionSpec {
    #[default]
    Guyan,
    Full,
}

/// Table 6's values, the defaults of a wavy spring.
mod wfs {
    pub fn n_bumps() -> usize {
        12
    }
    pub fn thickness_mm() -> f64 {
        0.5
    }
    pub fn width_mm() -> f64 {
        16.0
    }
    pub fn e_pa() -> f64 {
        2e11
    }
    pub fn nu() -> f64 {
        0.3
    }
    pub fn density_kg_m3() -> f64 {
        7800.0
    }
    pub fn element_lengths_mm() -> Vec<f64> {
        vec![9.87, 3.25, 3.25, 9.87, 3.25, 3.25]
    }
    pub fn element_angles_deg() -> Vec<f64> {
        vec![25.0, 14.0, -14.0, -25.0, 0.0, 0.0]
    }
    pub fn arc_deg() -> f64 {
        310.0
    }
    pub fn gap_direction_deg() -> f64 {
        90.0
    }
    pub fn housing_k_n_per_m() -> f64 {
        5e8
    }
    pub fn contact_k_n_per_m() -> f64 {
        2e7
    }
    pub fn delta_f_s_per_m() -> f64 {
        1.0
    }
}

fn default_rings() -> f64 {
    2.0
}

/// A centre-grooved squeeze-film damper (Table 5 names).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SfdSpec {
    /// Squirrel-cage (centring spring) stiffness, N/m; default 5e8.
    #[serde(default = "default_cage_k")]
    pub k_n_per_m: f64,
    /// Squirrel-cage structural damping, N·s/m; default 0.
    #[serde(default)]
    pub damping_ns_per_m: f64,
    /// Radial clearance of the film lands, mm.
    pub film_clearance_mm: f64,
    /// Damper (journal) diameter, mm.
    pub diameter_mm: f64,
    /// Total damper length, groove included, mm.
    pub length_mm: f64,
    /// Central groove length, mm; 0 for a plain damper.
    #[serde(default)]
    pub groove_length_mm: f64,
    /// Effective groove clearance / film clearance; default 20 (Table 5).
    #[serde(default = "default_groove_ratio")]
    pub groove_clearance_ratio: f64,
    pub viscosity_pa_s: f64,
    pub density_kg_m3: f64,
    /// Temporal fluid inertia of eq. (44); default on.
    #[serde(default = "yes")]
    pub fluid_inertia: bool,
    #[serde(default)]
    pub fluid_inertia_form: FluidInertiaFormSpec,
    #[serde(default)]
    pub cavitation: CavitationSpec,
    /// Film nodes around the circumference; default 48.
    #[serde(default = "default_mesh_circumferential")]
    pub mesh_circumferential: usize,
    /// Axial elements per land; default 12 (docs/validation.md, "Squeeze film").
    #[serde(default = "default_mesh_land")]
    pub mesh_axial_land: usize,
    /// Axial elements across the groove; default 4.
    #[serde(default = "default_mesh_groove")]
    pub mesh_axial_groove: usize,
    #[serde(default)]
    pub film_solver: FilmSolverSpec,
    /// Oil thermal conductivity for the film's resistance, eq. (56), W/(m·K); default 0.13.
    #[serde(default = "default_oil_conductivity")]
    pub oil_conductivity_w_per_m_k: f64,
    /// Stiffness of the race against the damper bore once the film closes, N/m; default 1e10.
    #[serde(default = "default_bore_contact")]
    pub bore_contact_n_per_m: f64,
}

/// Cavitation model of a squeeze film.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CavitationSpec {
    /// Gümbel's π-film (negative pressures set to ambient).
    #[default]
    Gumbel,
    /// Full film.
    None,
}

/// Where the temporal fluid inertia of eq. (44) acts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FluidInertiaFormSpec {
    /// As eq. (44) prints it, a volume source (the dissertation's model).
    #[default]
    Eq44,
    /// On the flow (equals eq. 44 in a uniform film, bulk flow at first order in a grooved one).
    Flux,
}

/// How a squeeze film is evaluated in a drop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FilmSolverSpec {
    /// The finite-element solve tabulated over the eccentricity (fast).
    #[default]
    Table,
    /// The finite-element solve at every evaluation.
    Reference,
}

fn default_cage_k() -> f64 {
    5e8
}
fn default_groove_ratio() -> f64 {
    20.0
}
fn default_mesh_circumferential() -> usize {
    48
}
fn default_mesh_land() -> usize {
    12
}
fn default_mesh_groove() -> usize {
    4
}
fn default_oil_conductivity() -> f64 {
    0.13
}
fn default_bore_contact() -> f64 {
    1e10
}
fn default_fit_error() -> f64 {
    0.05
}

/// The drop event.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DropSpec {
    /// Spin speed when the AMB lets go, rpm.
    pub speed_rpm: f64,
    /// Simulated span, s.
    pub duration_s: f64,
    #[serde(default = "default_gravity")]
    pub gravity_m_s2: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Explicit Dormand–Prince 5(4), accurate to 1 % at its default tolerance
    /// on every shipped case; held by the friction slope's stability limit
    /// while a shaft rolls on its race (README, "Measured performance").
    Dopri5,
    /// Fixed-step classical RK4 (reference runs).
    Rk4,
    /// Linearly implicit Rosenbrock-W 3(2): contact stiffness, the friction
    /// slope and the housing implicit. 2.6–4.9× faster on ring-AB whirl drops,
    /// >100× with the text's ε_f = 1e4; slower on bouncing drops and ball ABs (README).
    Ros34pw2,
    /// Linearly implicit Rosenbrock-W 2(1), the same stiff terms implicit.
    Ros2,
    /// Additive Runge–Kutta 4(3) (IMEX), the default: the rotor–bearing
    /// contacts' normal force and friction slope implicit, everything else
    /// explicit; 1.3–2.3× faster than dopri5 at equal accuracy on the shipped cases.
    #[default]
    Ark436,
    /// Additive Runge–Kutta 3(2) (IMEX), ARS(4,4,3): the same terms implicit,
    /// globally stiffly accurate (the step ends on its last stage, so the
    /// friction law holds there); third order, four right-hand sides a step.
    Ars443,
}

/// Integrator settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    #[serde(default)]
    pub method: Method,
    /// Relative error tolerance of the adaptive methods (absolute: tolerance ×
    /// state scale). Default per method: ark436 and ars443 3e-6, dopri5 1e-7, ros34pw2 3e-6, ros2 1e-4
    /// (their accuracy: `case::build::DOPRI5_TOLERANCE` and docs/validation.md).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
    /// Largest step of the adaptive methods, s.
    #[serde(default = "default_max_step")]
    pub max_step_s: f64,
    /// RK4 step, s.
    #[serde(default = "default_rk4_step")]
    pub rk4_step_s: f64,
    /// Keep free–free rotor modes up to this frequency, Hz.
    #[serde(default = "default_cutoff")]
    pub modal_cutoff_hz: f64,
    /// Integrate every rotor mode (no reduction).
    #[serde(default)]
    pub full_model: bool,
    /// Rosenbrock-W methods: accepted steps one stiff Jacobian T serves
    /// (1: fresh every step); refreshed at once when a contact opens or closes.
    #[serde(default = "default_jacobian_reuse")]
    pub jacobian_reuse_steps: u32,
    /// IMEX methods: settle stuck friction slips onto their quasi-steady value
    /// at each step's end (`sim::slip_settle`; default true). Off reproduces
    /// the plain additive step.
    #[serde(default = "default_settle")]
    pub settle_stuck_slips: bool,
    /// IMEX methods: a step that starts with every friction term settled
    /// holds the stuck slips by their constraint, with each stage's own
    /// contact geometry (`sim::stick_projection`; default true). Off keeps
    /// the law's slope in the stages.
    #[serde(default = "default_settle")]
    pub stick_manifold: bool,
}

impl Default for SolverSpec {
    fn default() -> Self {
        Self {
            method: Method::Ark436,
            tolerance: None,
            max_step_s: default_max_step(),
            rk4_step_s: default_rk4_step(),
            modal_cutoff_hz: default_cutoff(),
            full_model: false,
            jacobian_reuse_steps: default_jacobian_reuse(),
            settle_stuck_slips: default_settle(),
            stick_manifold: default_settle(),
        }
    }
}

/// What is recorded.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// History rate, Hz; default 10 kHz.
    #[serde(default = "default_sample_rate")]
    pub sample_rate_hz: f64,
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self { sample_rate_hz: default_sample_rate() }
    }
}

fn steel_e() -> f64 {
    2.08e11
}
fn steel_nu() -> f64 {
    0.3
}
fn default_contact_damping() -> f64 {
    0.2
}
fn default_epsilon_f() -> f64 {
    1e4
}
fn default_delta_f() -> f64 {
    1.0
}
fn default_f0() -> f64 {
    2.0
}
fn default_f1() -> f64 {
    5e-4
}
fn default_viscosity() -> f64 {
    20.0
}
fn default_housing_k() -> f64 {
    1e9
}
fn default_housing_c() -> f64 {
    1e3
}
fn default_gravity() -> f64 {
    crate::model::STANDARD_GRAVITY
}
fn default_max_step() -> f64 {
    5e-5
}
fn default_rk4_step() -> f64 {
    2e-6
}
fn default_jacobian_reuse() -> u32 {
    3
}
fn default_settle() -> bool {
    true
}
fn default_cutoff() -> f64 {
    5000.0
}
fn default_sample_rate() -> f64 {
    1e4
}
