//! The per-run metrics a study stores and optimises, by name. Names are the
//! store's column names; short aliases (`life`, `deflection_ratio`) are accepted.

use serde::{Deserialize, Serialize};

use crate::sim::DropSummary;

/// A stored metric.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Metric {
    /// Auxiliary-bearing fatigue life, drops to failure (bearing types with a
    /// fatigue model), with the uncalibrated (published) S–N curve.
    LifeDrops,
    /// The same with the case's calibrated S–N coefficient (NULL without one).
    LifeDropsCalibrated,
    /// Mean normal contact force during backward whirl, N (0 without whirl).
    WhirlMeanContactForceN,
    PeakContactForceN,
    MaxDeflectionRatio,
    MaxPenetrationM,
    BackwardWhirlDurationS,
    MinWhirlFrequencyHz,
    MaxTemperatureRiseK,
    /// The shaft's largest excursion beyond the clearance, m (the text's sleeve "penetration").
    MaxExcursionM,
    /// Largest von Mises stress in a bearing's body, Pa (sleeve ABs).
    MaxVonMisesPa,
}

impl Metric {
    pub const ALL: [Metric; 11] = [
        Metric::LifeDrops,
        Metric::LifeDropsCalibrated,
        Metric::WhirlMeanContactForceN,
        Metric::PeakContactForceN,
        Metric::MaxDeflectionRatio,
        Metric::MaxPenetrationM,
        Metric::BackwardWhirlDurationS,
        Metric::MinWhirlFrequencyHz,
        Metric::MaxTemperatureRiseK,
        Metric::MaxExcursionM,
        Metric::MaxVonMisesPa,
    ];

    /// Column name in the `runs` table.
    pub fn column(self) -> &'static str {
        match self {
            Metric::LifeDrops => "life_drops",
            Metric::LifeDropsCalibrated => "life_drops_calibrated",
            Metric::WhirlMeanContactForceN => "whirl_mean_contact_force_n",
            Metric::PeakContactForceN => "peak_contact_force_n",
            Metric::MaxDeflectionRatio => "max_deflection_ratio",
            Metric::MaxPenetrationM => "max_penetration_m",
            Metric::BackwardWhirlDurationS => "backward_whirl_duration_s",
            Metric::MinWhirlFrequencyHz => "min_whirl_frequency_hz",
            Metric::MaxTemperatureRiseK => "max_temperature_rise_k",
            Metric::MaxExcursionM => "max_excursion_m",
            Metric::MaxVonMisesPa => "max_von_mises_pa",
        }
    }

    /// Parses a column name or alias.
    pub fn parse(name: &str) -> Option<Metric> {
        let alias = match name {
            "life" => "life_drops",
            "deflection_ratio" => "max_deflection_ratio",
            "peak_force" | "contact_force" => "peak_contact_force_n",
            "penetration" => "max_penetration_m",
            "backward_whirl_duration" => "backward_whirl_duration_s",
            "temperature_rise" => "max_temperature_rise_k",
            "excursion" => "max_excursion_m",
            "von_mises" | "stress" => "max_von_mises_pa",
            other => other,
        };
        Metric::ALL.into_iter().find(|m| m.column() == alias)
    }

    /// The metric's value in a drop summary (`None` where the model does not compute it).
    pub fn of(self, s: &DropSummary) -> Option<f64> {
        match self {
            Metric::LifeDrops => s.fatigue_life_drops,
            Metric::LifeDropsCalibrated => s.fatigue_life_drops_calibrated,
            Metric::WhirlMeanContactForceN => Some(s.whirl_mean_contact_force_n),
            Metric::MaxTemperatureRiseK => s.max_temperature_rise_k,
            Metric::PeakContactForceN => Some(s.peak_contact_force_n),
            Metric::MaxDeflectionRatio => Some(s.max_deflection_ratio),
            Metric::MaxPenetrationM => Some(s.max_penetration_m),
            Metric::BackwardWhirlDurationS => Some(s.backward_whirl_duration_s),
            Metric::MinWhirlFrequencyHz => Some(s.min_whirl_frequency_hz),
            Metric::MaxExcursionM => Some(s.max_excursion_m),
            Metric::MaxVonMisesPa => s.max_von_mises_pa,
        }
    }

    /// Whether the metric is a fatigue life (log-scaled in plots and the optimiser).
    pub fn is_life(self) -> bool {
        matches!(self, Metric::LifeDrops | Metric::LifeDropsCalibrated)
    }

    /// Whether every drop gives a positive value (so a log scale is defined):
    /// a drop always loads its bearing and the rotor always moves off centre.
    pub fn is_positive(self) -> bool {
        matches!(self, Metric::LifeDrops | Metric::LifeDropsCalibrated | Metric::PeakContactForceN | Metric::MaxDeflectionRatio | Metric::MaxVonMisesPa)
    }

    /// Whether larger is better when nothing else is said.
    pub fn larger_is_better(self) -> bool {
        matches!(self, Metric::LifeDrops | Metric::LifeDropsCalibrated | Metric::MinWhirlFrequencyHz)
    }
}

/// All metrics of one run (or one aggregated design), `None` = not available.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MetricValues(pub Vec<(Metric, Option<f64>)>);

impl MetricValues {
    pub fn get(&self, m: Metric) -> Option<f64> {
        self.0.iter().find(|(k, _)| *k == m).and_then(|(_, v)| *v)
    }
    pub fn from_summary(s: &DropSummary) -> Self {
        Self(Metric::ALL.iter().map(|&m| (m, m.of(s))).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_aliases_round_trip() {
        for m in Metric::ALL {
            assert_eq!(Metric::parse(m.column()), Some(m));
        }
        assert_eq!(Metric::parse("life"), Some(Metric::LifeDrops));
        assert_eq!(Metric::parse("deflection_ratio"), Some(Metric::MaxDeflectionRatio));
        assert_eq!(Metric::parse("lifetime"), None);
    }
}
