//! Results of one drop: the numbers every study stores.

use serde::{Deserialize, Serialize};

/// How a drop simulation ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DropStatus {
    /// The whole requested span was simulated.
    Completed,
    /// The state blew up or the step size collapsed; metrics cover the span reached.
    Diverged,
}

/// Per auxiliary bearing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BearingSummary {
    pub name: String,
    pub node: usize,
    pub clearance_m: f64,
    /// Largest normal contact force between shaft and race, N.
    pub peak_contact_force_n: f64,
    /// Largest radial penetration beyond the clearance, m.
    pub max_penetration_m: f64,
    /// First shaft–race contact, s (none if the shaft never touched).
    pub first_contact_time_s: Option<f64>,
    /// Whether backward whirl occurred (criterion: `sim::BackwardWhirlDetector`).
    pub backward_whirl: bool,
    /// Total duration of backward whirl, s.
    pub backward_whirl_duration_s: f64,
    /// Mean normal contact force during backward whirl, N (0 without it).
    pub whirl_mean_contact_force_n: f64,
    /// Most negative whirl frequency while in contact, Hz (eq. 113 averaged over
    /// `sim::WHIRL_WINDOW`, counted only when the shaft touched throughout it; negative = backward).
    pub min_whirl_frequency_hz: f64,
    /// Largest forward whirl frequency while in contact, Hz.
    pub max_whirl_frequency_hz: f64,
    /// Time from first contact until the race surface reaches 95 % of the
    /// shaft surface speed, s (none if it never does).
    pub race_spin_up_time_s: Option<f64>,
    pub final_race_speed_rpm: f64,
    /// Friction energy dissipated at the shaft–race contact, J (eq. 32, H_s).
    pub friction_energy_j: f64,
    /// Heat of the race's load and viscous drag torques, J (eqs. 29–31, H_p and H_v).
    pub load_drag_energy_j: f64,
    pub viscous_drag_energy_j: f64,
    /// Inner-race fatigue life, drops to failure (bearing types with a fatigue
    /// model), with the uncalibrated S–N curve; one drop = `drop_duration_s`.
    pub fatigue_life_drops: Option<f64>,
    /// The same with the case's calibrated S–N coefficient, when it sets one.
    pub fatigue_life_drops_calibrated: Option<f64>,
    /// Inner-race segment with the lowest life.
    pub worst_segment: Option<usize>,
    /// Largest orthogonal sub-surface shear stress τ0, Pa (eq. 37).
    pub max_subsurface_shear_pa: Option<f64>,
    /// Largest temperature rise of any thermal node, K (bearings that model heat).
    pub max_temperature_rise_k: Option<f64>,
    /// Temperature rises at the end of the drop, K: shaft, inner race, balls,
    /// outer race, housing.
    pub final_temperature_rises_k: Option<[f64; 5]>,
    /// The shaft's largest excursion beyond the clearance relative to the
    /// housing, m: the give of the race or sleeve and its mount included (the
    /// text's "penetration" of a sleeve, Fig. 84).
    #[serde(default)]
    pub max_excursion_m: f64,
    /// Largest von Mises stress in the bearing's body, Pa (the sleeve).
    #[serde(default)]
    pub max_von_mises_pa: Option<f64>,
    /// Yield strength of that body, Pa.
    #[serde(default)]
    pub yield_strength_pa: Option<f64>,
    /// Whether the stress passed the yield strength: the body yields there
    /// and its elastic model no longer holds.
    #[serde(default)]
    pub above_yield: Option<bool>,
}

/// Per magnetic bearing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AmbSummary {
    pub node: usize,
    pub clearance_m: f64,
    /// Largest radial rotor displacement at the AMB, m.
    pub max_displacement_m: f64,
    /// Largest deflection ratio, eq. (79); above 1 the rotor hits the AMB stator.
    pub max_deflection_ratio: f64,
}

/// Summary of a drop (`summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DropSummary {
    pub case: String,
    pub status: DropStatus,
    pub error: Option<String>,
    pub drop_speed_rpm: f64,
    pub final_rotor_speed_rpm: f64,
    pub peak_contact_force_n: f64,
    pub max_penetration_m: f64,
    pub max_deflection_ratio: f64,
    pub backward_whirl: bool,
    pub backward_whirl_duration_s: f64,
    /// Largest whirl-phase mean contact force over the bearings, N.
    pub whirl_mean_contact_force_n: f64,
    pub min_whirl_frequency_hz: f64,
    pub race_spin_up_time_s: Option<f64>,
    /// The span that makes one drop, s: the fall and the coast on the AB
    /// (`drop.duration_s`); fatigue lives count drops of this length.
    pub drop_duration_s: f64,
    /// Lowest fatigue life over the bearings, drops to failure (uncalibrated S–N curve).
    pub fatigue_life_drops: Option<f64>,
    /// Lowest calibrated fatigue life over the bearings, when a calibration is set.
    pub fatigue_life_drops_calibrated: Option<f64>,
    pub max_subsurface_shear_pa: Option<f64>,
    /// Largest temperature rise over the bearings, K.
    pub max_temperature_rise_k: Option<f64>,
    /// The shaft's largest excursion beyond the clearance over the bearings, m.
    #[serde(default)]
    pub max_excursion_m: f64,
    /// Largest von Mises stress over the bearings' bodies, Pa.
    #[serde(default)]
    pub max_von_mises_pa: Option<f64>,
    /// Whether any bearing body passed its yield strength.
    #[serde(default)]
    pub above_yield: Option<bool>,
    pub simulated_time_s: f64,
    pub integrator: String,
    pub steps: u64,
    pub rejected_steps: u64,
    pub onset_retries: u64,
    pub rhs_evaluations: u64,
    pub wall_time_s: f64,
    pub modes_kept: usize,
    pub highest_mode_hz: f64,
    pub bearings: Vec<BearingSummary>,
    pub ambs: Vec<AmbSummary>,
}
