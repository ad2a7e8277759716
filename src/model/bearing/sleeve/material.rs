//! Sleeve materials of Table 14 (section 6.5), by name: the case says
//! `material = "bronze" | "steel" | "aluminium"` and may override any field.
//!
//! **Two thermal expansions of Table 14 are misprinted.** Its stainless steel
//! (E 189.6 GPa, c 477 J/(kg·K), k 14.9 W/(m·K): AISI 304, Incropera's Table
//! A.1) is printed with α = 3.91e-5 1/K and its aluminium (c 875, k 177: the
//! 2024-T6 alloy of the same table) with 7.30e-4 1/K, 30× any aluminium's.
//! catcher uses the handbook values of those alloys, 17.3e-6 and 23.2e-6 1/K
//! (docs/assumptions.md). Bronze's 1.8e-5 is a bronze's.

use super::conduction::Conduction;
use super::plane_strain::PlaneStrain;

/// Mechanical, thermal and friction properties of a sleeve material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SleeveMaterial {
    /// Young's modulus, Pa.
    pub e: f64,
    pub nu: f64,
    /// kg/m³.
    pub density: f64,
    /// J/(kg·K).
    pub specific_heat: f64,
    /// W/(m·K).
    pub conductivity: f64,
    /// Linear thermal expansion, 1/K.
    pub expansion: f64,
    /// Unlubricated dynamic friction against the steel shaft.
    pub mu_dynamic: f64,
    /// Yield strength, Pa: the values section 6.4–6.5 compares its stresses
    /// with (bronze 144 MPa, aluminium 137 MPa, stainless steel 206 MPa, its ref. [23]).
    pub yield_strength: f64,
}

/// The names a case may give.
pub const MATERIALS: [&str; 3] = ["bronze", "steel", "aluminium"];

impl SleeveMaterial {
    /// Table 14's material `name` (expansions corrected, see the module note).
    pub fn named(name: &str) -> Option<Self> {
        match name {
            "bronze" => Some(Self {
                e: 110e9,
                nu: 0.33,
                density: 8300.0,
                specific_heat: 380.0,
                conductivity: 47.0,
                expansion: 1.8e-5,
                mu_dynamic: 0.3,
                yield_strength: 144e6,
            }),
            "steel" => Some(Self {
                e: 189.6e9,
                nu: 0.28,
                density: 7800.0,
                specific_heat: 477.0,
                conductivity: 14.9,
                expansion: 17.3e-6,
                mu_dynamic: 0.5,
                yield_strength: 206e6,
            }),
            "aluminium" | "aluminum" => Some(Self {
                e: 71.7e9,
                nu: 0.34,
                density: 2800.0,
                specific_heat: 875.0,
                conductivity: 177.0,
                expansion: 23.2e-6,
                mu_dynamic: 0.61,
                yield_strength: 137e6,
            }),
            _ => None,
        }
    }

    /// Its plane-strain elasticity over an axial width (m).
    pub fn plane_strain(&self, width: f64) -> PlaneStrain {
        PlaneStrain { e: self.e, nu: self.nu, density: self.density, width }
    }

    /// Its conduction over an axial width (m).
    pub fn conduction(&self, width: f64) -> Conduction {
        Conduction { conductivity: self.conductivity, density: self.density, specific_heat: self.specific_heat, width }
    }

    /// Thermal diffusivity k/(ρ c), m²/s.
    pub fn diffusivity(&self) -> f64 {
        self.conductivity / (self.density * self.specific_heat)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every named material exists, is physical, and its expansion is a
    /// metal's (1e-5 to 3e-5 1/K: the printed 7.30e-4 would not pass).
    #[test]
    fn the_catalogue_has_table_14s_materials_with_physical_expansions() {
        for name in MATERIALS {
            let m = SleeveMaterial::named(name).unwrap();
            assert!(m.e > 1e10 && (0.0..0.5).contains(&m.nu) && m.density > 1000.0, "{name}");
            assert!((1e-5..3e-5).contains(&m.expansion), "{name}: α = {}", m.expansion);
            assert!(m.diffusivity() > 1e-6 && m.diffusivity() < 1e-4, "{name}");
        }
        // The ordering the text's results rest on: aluminium conducts best,
        // steel least; aluminium is the softest.
        let [b, s, a] = MATERIALS.map(|n| SleeveMaterial::named(n).unwrap());
        assert!(a.conductivity > b.conductivity && b.conductivity > s.conductivity);
        assert!(a.e < b.e && b.e < s.e);
        assert_eq!(SleeveMaterial::named("aluminum"), Some(a));
        assert!(SleeveMaterial::named("brass").is_none());
    }
}
