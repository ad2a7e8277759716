//! Active magnetic bearing at a rotor node: its clearance (for the deflection
//! ratio, eq. 79) and, for a partial drop, the linear force it still exerts.

/// A magnetic bearing location.
#[derive(Debug, Clone, PartialEq)]
pub struct MagneticBearing {
    /// Rotor node at the AMB.
    pub node: usize,
    /// Radial air gap between rotor and stator, m.
    pub clearance: f64,
    /// Linearised stiffness still acting during the drop, N/m (0: failed AMB).
    pub stiffness: f64,
    /// Linearised damping still acting during the drop, N·s/m.
    pub damping: f64,
}

impl MagneticBearing {
    /// Whether the AMB still exerts force during the drop (a partial drop).
    pub fn is_active(&self) -> bool {
        self.stiffness != 0.0 || self.damping != 0.0
    }

    /// Rotor deflection ratio, eq. (79): `(d_r − C_CB) / (C_AMB − C_CB)`,
    /// where `d_r` is the rotor's radial displacement at the AMB and `C_CB` the
    /// auxiliary-bearing clearance; above 1 the rotor strikes the AMB stator.
    pub fn deflection_ratio(&self, radial_displacement: f64, catcher_clearance: f64) -> f64 {
        (radial_displacement - catcher_clearance) / (self.clearance - catcher_clearance)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deflection_ratio_is_zero_at_catcher_clearance_and_one_at_stator() {
        let amb = MagneticBearing { node: 1, clearance: 0.6e-3, stiffness: 0.0, damping: 0.0 };
        assert!(amb.deflection_ratio(0.3e-3, 0.3e-3).abs() < 1e-12);
        assert!((amb.deflection_ratio(0.6e-3, 0.3e-3) - 1.0).abs() < 1e-12);
        assert!(!amb.is_active());
    }
}
