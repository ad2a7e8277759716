//! Lumped thermal network of an auxiliary bearing (section 2.3, eq. 33).

mod bearing_network;

pub use bearing_network::{BearingThermal, NODE_NAMES, Node, Resistance, SupportResistance, ThermalGeometry};
