//! Fatigue life of auxiliary-bearing races (section 2.4): rainflow cycle
//! counting and Miner's rule with a shear S–N curve, on the Hertz contact
//! stresses of `model::contact::point_contact`.

mod miner;
mod rainflow;
mod segment_damage;
mod sn_curve;
mod stress_series;

pub use crate::model::contact::{HertzPoint, PointContact, orthogonal_shear_ratio};
pub use miner::{Damage, miner_damage};
pub use rainflow::{Cycle, RainflowCounter, rainflow, turning_points};
pub use segment_damage::{DamageReport, DamageTracker, InnerRaceDamage, damage_tracker};
pub use sn_curve::ShearSnCurve;
pub use stress_series::parse_series;
