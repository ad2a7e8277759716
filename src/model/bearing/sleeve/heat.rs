//! The sleeve's transient heat conduction in a drop (eqs. 88–100, 112):
//! `C Ṫ + (K + H) ΔT = Q` for the temperature rises ΔT above ambient, with
//! convection H to ambient on the bore (eq. 99, Table 12's 20 W/(m²·K)), the
//! outer surface held at ambient (the housing as a heat sink, the boundary of
//! the text's thermal validation, Fig. 68), and the frictional heat of each
//! contact (eq. 112) entering its bore node. The expansion of ΔT loads the
//! structure (eqs. 101–105).

use nalgebra::{DMatrix, DVector};

use super::assembly::{SleeveMatrices, SleeveThermalMatrices};
use super::conduction::Conduction;
use super::mesh::RingMesh;
use super::plane_strain::PlaneStrain;
use super::structure::SleeveStructure;

/// Heat conduction of a sleeve, on the nodes not held at ambient.
#[derive(Debug, Clone)]
pub struct SleeveHeat {
    /// Mesh nodes whose rise is a state, in state order (all but the outer surface).
    pub nodes: Vec<usize>,
    /// `C⁻¹ (K + H)` over those nodes, 1/s.
    pub decay: DMatrix<f64>,
    /// Columns of `C⁻¹` at the bore nodes: rate of every rise per watt into bore node j, K/J.
    pub inflow: DMatrix<f64>,
    /// Nodal load of the thermal expansion per kelvin at each state node, 2N × n_T (eq. 105).
    pub expansion_load: DMatrix<f64>,
    /// Its modal load, m × n_T.
    pub modal_expansion: DMatrix<f64>,
    /// Its quasi-static displacement (the residual modes'), 2N × n_T, m/K.
    pub expansion_give: DMatrix<f64>,
    /// The same at the bore dofs, 2n_c × n_T.
    pub bore_expansion: DMatrix<f64>,
    /// Linear expansion, 1/K.
    pub expansion: f64,
}

impl SleeveHeat {
    pub fn new(structure: &SleeveStructure, conduction: &Conduction, bore_convection: f64, expansion: f64) -> Result<Self, String> {
        let mesh: &RingMesh = &structure.mesh;
        let outer = mesh.outer_nodes();
        let nodes: Vec<usize> = (0..mesh.n_nodes()).filter(|k| !outer.contains(k)).collect();
        let t = SleeveThermalMatrices::assemble(mesh, conduction, bore_convection, 0.0);
        let pick = |m: &DMatrix<f64>| DMatrix::from_fn(nodes.len(), nodes.len(), |i, j| m[(nodes[i], nodes[j])]);
        let capacity_inverse = pick(&t.capacity).cholesky().ok_or("the sleeve's heat capacity is not positive definite")?.inverse();
        let decay = &capacity_inverse * pick(&t.conductance);
        let bore = mesh.bore_nodes();
        let inflow = DMatrix::from_fn(nodes.len(), bore.len(), |i, j| {
            let col = nodes.iter().position(|&k| k == bore[j]).expect("bore nodes carry a temperature");
            capacity_inverse[(i, col)]
        });
        let expansion_load = Self::expansion_load(mesh, &structure.elastic, expansion, &nodes);
        let modal_expansion = structure.recovery.transpose() * &expansion_load;
        let expansion_give = &structure.residual * &expansion_load;
        let bore_expansion = DMatrix::from_fn(structure.bore_dofs.len(), nodes.len(), |i, j| expansion_give[(structure.bore_dofs[i], j)]);
        Ok(Self { nodes, decay, inflow, expansion_load, modal_expansion, expansion_give, bore_expansion, expansion })
    }

    /// The thermal load (eq. 105) is linear in ΔT: one column per kelvin at each state node.
    fn expansion_load(mesh: &RingMesh, elastic: &PlaneStrain, alpha: f64, nodes: &[usize]) -> DMatrix<f64> {
        let mut out = DMatrix::zeros(2 * mesh.n_nodes(), nodes.len());
        let mut unit = vec![0.0; mesh.n_nodes()];
        for (c, &k) in nodes.iter().enumerate() {
            unit[k] = 1.0;
            let f: DVector<f64> = SleeveMatrices::thermal_load(mesh, elastic, alpha, &unit);
            out.set_column(c, &f);
            unit[k] = 0.0;
        }
        out
    }

    pub fn n_states(&self) -> usize {
        self.nodes.len()
    }

    /// Rises at every mesh node (the outer surface at 0) from the states.
    pub fn nodal_rises(&self, n_nodes: usize, states: &[f64]) -> Vec<f64> {
        let mut rises = vec![0.0; n_nodes];
        for (i, &k) in self.nodes.iter().enumerate() {
            rises[k] = states[i];
        }
        rises
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::bearing::sleeve::{SleeveMount, SleeveReduction};
    use crate::model::rotor::RayleighDamping;

    /// Heat into one bore node, no convection: what goes in is stored
    /// (`Σ C ΔT` over the state nodes) or leaves through the held outer
    /// surface (`Σ (K ΔT)`, the conductance's rows summing to zero over all
    /// nodes), to round-off; and the rises decay once the heat stops. (The
    /// exchange with the held surface is slightly negative at first: the
    /// consistent capacity of eq. (98) lets the middle layer undershoot.)
    #[test]
    fn heat_put_into_the_bore_is_stored_or_conducted_away() {
        let mesh = RingMesh::new(0.04, 0.075, 2, 24).unwrap();
        let elastic = PlaneStrain { e: 110e9, nu: 0.33, density: 8300.0, width: 0.022 };
        let none = RayleighDamping { alpha_m: 0.0, alpha_k: 0.0 };
        let s = SleeveStructure::new(mesh.clone(), elastic, SleeveMount::Fixed, none, SleeveReduction::Guyan, None).unwrap();
        let cond = Conduction { conductivity: 47.0, density: 8300.0, specific_heat: 380.0, width: 0.022 };
        let heat = SleeveHeat::new(&s, &cond, 0.0, 1.8e-5).unwrap();
        let t = SleeveThermalMatrices::assemble(&mesh, &cond, 0.0, 0.0);
        let pick = |m: &DMatrix<f64>| DMatrix::from_fn(heat.n_states(), heat.n_states(), |i, j| m[(heat.nodes[i], heat.nodes[j])]);
        let (c_ff, k_ff) = (pick(&t.capacity), pick(&t.conductance));
        let n = heat.n_states();
        let (power, dt) = (1000.0, 1e-3);
        let mut x = DVector::<f64>::zeros(n);
        let mut out = 0.0;
        for step in 0..200 {
            let p = if step < 10 { power } else { 0.0 };
            out += (&k_ff * &x).sum() * dt;
            let rate = heat.inflow.column(3) * p - &heat.decay * &x;
            x += rate * dt;
        }
        let put_in = power * 10.0 * dt;
        let stored = (&c_ff * &x).sum();
        assert!(out.abs() > 1e-3 * put_in, "the held surface exchanges heat: {out} J");
        assert!(((stored + out) / put_in - 1.0).abs() < 1e-9, "in {put_in} J, stored {stored} J, out {out} J");
        let bore3 = heat.nodes.iter().position(|&k| k == mesh.bore_nodes()[3]).unwrap();
        let hottest = x[bore3];
        for _ in 0..5_000 {
            let rate = -(&heat.decay * &x);
            x += rate * dt;
        }
        assert!(x[bore3] < 0.5 * hottest, "{} K after 5 s, {hottest} K at 0.2 s", x[bore3]);
    }
}
