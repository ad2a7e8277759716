//! Drag torque of a rolling bearing on its rotating ring (Palmgren), the
//! torques behind the heat sources of eqs. (29)–(31).

/// `T = T_v + T_l`: viscous torque `T_v = 10⁻⁷ f0 (ν n)^(2/3) d_m³` (N·mm, n in rpm,
/// ν in cSt, d_m in mm; `160·10⁻⁷ f0 d_m³` for ν n < 2000) and load torque
/// `T_l = f1 F d_m`, eq. (29). The torque opposes the ring's rotation; its sign is
/// smoothed over `SIGN_SPEED` so the race can start from rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DragTorque {
    /// Lubricant factor f0 (bearing type and lubrication), –.
    pub f0: f64,
    /// Load factor f1, –.
    pub f1: f64,
    /// Lubricant kinematic viscosity ν, cSt (mm²/s).
    pub viscosity_cst: f64,
    /// Pitch diameter d_m, m.
    pub pitch_diameter: f64,
}

/// Ring speed (rad/s) over which the drag torque's sign is smoothed.
const SIGN_SPEED: f64 = 1.0;

impl DragTorque {
    /// No drag at all.
    pub fn none() -> Self {
        Self { f0: 0.0, f1: 0.0, viscosity_cst: 0.0, pitch_diameter: 0.0 }
    }

    /// Viscous drag torque magnitude at ring speed ω (rad/s), N·m, eq. (31)'s T_dv.
    pub fn viscous(&self, omega: f64) -> f64 {
        let n_rpm = omega.abs() * 60.0 / (2.0 * std::f64::consts::PI);
        let vn = self.viscosity_cst * n_rpm;
        let dm_mm = self.pitch_diameter * 1e3;
        let t_nmm = if vn >= 2000.0 {
            1e-7 * self.f0 * vn.cbrt().powi(2) * dm_mm.powi(3)
        } else {
            160e-7 * self.f0 * dm_mm.powi(3)
        };
        t_nmm * 1e-3
    }

    /// Load drag torque magnitude under radial load F (N), N·m, eq. (29).
    pub fn load(&self, radial_load: f64) -> f64 {
        self.f1 * radial_load.abs() * self.pitch_diameter
    }

    /// Signed torque on the ring (opposing ω), N·m.
    pub fn torque(&self, omega: f64, radial_load: f64) -> f64 {
        let (load, viscous) = self.torques(omega, radial_load);
        load + viscous
    }

    /// Signed load and viscous torques on the ring (opposing ω), N·m.
    #[inline]
    pub fn torques(&self, omega: f64, radial_load: f64) -> (f64, f64) {
        let sign = -(omega / SIGN_SPEED).tanh();
        (sign * self.load(radial_load), sign * self.viscous(omega))
    }

    /// Heat the drag dissipates, W: load loss H_p = |T_dl ω| (eq. 30) and
    /// viscous loss H_v = |T_dv ω| (eq. 31).
    #[inline]
    pub fn losses(&self, omega: f64, radial_load: f64) -> (f64, f64) {
        let (load, viscous) = self.torques(omega, radial_load);
        ((load * omega).abs(), (viscous * omega).abs())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palmgren_viscous_torque_hand_value() {
        // f0 = 2, ν = 20 cSt, n = 20 000 rpm, d_m = 110 mm: 1e-7·2·(4e5)^(2/3)·110³ N·mm.
        let d = DragTorque { f0: 2.0, f1: 0.0, viscosity_cst: 20.0, pitch_diameter: 0.110 };
        let omega = 20_000.0 * 2.0 * std::f64::consts::PI / 60.0;
        let expected = 1e-7 * 2.0 * 4.0e5_f64.powf(2.0 / 3.0) * 110.0_f64.powi(3) * 1e-3;
        assert!((d.viscous(omega) - expected).abs() < 1e-12);
        assert!(d.torque(omega, 0.0) < 0.0 && d.torque(-omega, 0.0) > 0.0);
        assert_eq!(d.torque(0.0, 100.0), 0.0);
    }
}
