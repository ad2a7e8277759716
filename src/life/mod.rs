//! Fatigue life of auxiliary-bearing races (section 2.4): Hertz contact
//! stresses, rainflow cycle counting, and Miner's rule with a shear S–N curve.

mod hertz_point;
mod miner;
mod rainflow;
mod sn_curve;

pub use hertz_point::{HertzPoint, PointContact, elliptic_integrals, orthogonal_shear_ratio};
pub use miner::{Damage, miner_damage};
pub use rainflow::{Cycle, RainflowCounter, rainflow, turning_points};
pub use sn_curve::ShearSnCurve;
