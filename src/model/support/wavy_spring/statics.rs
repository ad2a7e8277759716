//! The spring alone under a static load on the race, friction-free
//! (`catcher wfs-static`; the check of Figs. 46–47).
//!
//! Unknowns: every node's (y, z, θ) of the full beam model and the race's
//! (y, z). Contacts are the drop's penalty springs, compression only, found
//! by an active-set iteration. Loaded at one of its own nodes (the text's
//! check) the spring is held by bilateral radial springs at its crests, as
//! Fig. 46 constrains it. Without friction the open ring could turn
//! freely round the race, so the crest nearest the load is held
//! tangentially (as static friction holds it on a real housing).

use nalgebra::{DMatrix, DVector};

use super::spring_support::WavySpring;
use super::structure::{NODE_DOFS, SpringStructure};

#[derive(Debug, Clone, PartialEq)]
pub struct StaticSolution {
    /// Race displacement (y, z), m.
    pub race_displacement: [f64; 2],
    /// Every node's (y, z, θ), m and rad.
    pub node_displacements: Vec<[f64; 3]>,
    /// Normal force of each race contact and housing contact, N.
    pub race_contact_forces: Vec<f64>,
    pub housing_contact_forces: Vec<f64>,
    /// The crest held tangentially.
    pub held_node: usize,
    pub iterations: usize,
}

/// Static equilibrium of the race under `force` (N, on the race) in `spring`.
pub fn race_load(spring: &WavySpring, force: [f64; 2]) -> Result<StaticSolution, String> {
    solve(spring, force, None)
}

/// The spring alone (no race) under `force` at its node `node` (0-based):
/// the text's check of Figs. 46–47 loads node 42.
pub fn node_load(spring: &WavySpring, node: usize, force: [f64; 2]) -> Result<StaticSolution, String> {
    if node >= spring.geometry.nodes().len() {
        return Err(format!("node {} is not on the spring (1..={})", node + 1, spring.geometry.nodes().len()));
    }
    solve(spring, force, Some(node))
}

fn solve(spring: &WavySpring, force: [f64; 2], at_node: Option<usize>) -> Result<StaticSolution, String> {
    let full = SpringStructure::assemble(&spring.geometry);
    let n = full.n_dof();
    let race = [n, n + 1];
    let dir = {
        let f = force[0].hypot(force[1]).max(f64::MIN_POSITIVE);
        [force[0] / f, force[1] / f]
    };
    let held = *spring
        .housing_contacts
        .iter()
        .max_by(|a, b| (a.normal[0] * dir[0] + a.normal[1] * dir[1]).total_cmp(&(b.normal[0] * dir[0] + b.normal[1] * dir[1])))
        .ok_or("the spring has no crests")?;
    let node_dofs = |node: usize| [NODE_DOFS * node, NODE_DOFS * node + 1];
    let mut race_active = vec![at_node.is_none(); spring.race_contacts.len()];
    let mut housing_active = vec![true; spring.housing_contacts.len()];
    for iteration in 1..=100 {
        let mut a = DMatrix::zeros(n + 2, n + 2);
        a.view_mut((0, 0), (n, n)).copy_from(&full.stiffness);
        // A penalty spring k along unit vector e between dof pairs (p, r): energy ½ k ((u_r − u_p)·e)².
        let mut spring_between = |p: Option<[usize; 2]>, r: Option<[usize; 2]>, e: [f64; 2], k: f64| {
            for i in 0..2 {
                for j in 0..2 {
                    let kij = k * e[i] * e[j];
                    if let Some(p) = p {
                        a[(p[i], p[j])] += kij;
                    }
                    if let Some(r) = r {
                        a[(r[i], r[j])] += kij;
                    }
                    if let (Some(p), Some(r)) = (p, r) {
                        a[(p[i], r[j])] -= kij;
                        a[(r[i], p[j])] -= kij;
                    }
                }
            }
        };
        for (c, on) in spring.race_contacts.iter().zip(&race_active) {
            if *on {
                spring_between(Some(node_dofs(c.node)), Some(race), c.normal, spring.race_contact_stiffness);
            }
        }
        for (c, on) in spring.housing_contacts.iter().zip(&housing_active) {
            if *on {
                spring_between(Some(node_dofs(c.node)), None, c.normal, spring.housing_stiffness);
            }
        }
        spring_between(Some(node_dofs(held.node)), None, held.tangent, spring.housing_stiffness);
        let mut b = DVector::zeros(n + 2);
        let loaded = match at_node {
            None => race,
            Some(node) => {
                // No race: its two equations only hold it at zero.
                a[(race[0], race[0])] += 1.0;
                a[(race[1], race[1])] += 1.0;
                node_dofs(node)
            }
        };
        b[loaded[0]] = force[0];
        b[loaded[1]] = force[1];
        let x = a.lu().solve(&b).ok_or("the loaded spring is not held: its stiffness is singular")?;
        let u = [x[race[0]], x[race[1]]];
        let dot = |p: [f64; 2], e: [f64; 2]| p[0] * e[0] + p[1] * e[1];
        let race_compression: Vec<f64> =
            spring.race_contacts.iter().map(|c| dot([u[0] - x[NODE_DOFS * c.node], u[1] - x[NODE_DOFS * c.node + 1]], c.normal)).collect();
        let housing_compression: Vec<f64> =
            spring.housing_contacts.iter().map(|c| dot([x[NODE_DOFS * c.node], x[NODE_DOFS * c.node + 1]], c.normal)).collect();
        let new_race: Vec<bool> = race_compression.iter().map(|d| at_node.is_none() && *d > 0.0).collect();
        // Loaded at a node, the spring is constrained radially at its crests by
        // springs that pull as well as push (Fig. 46); through the race, they only push.
        let new_housing: Vec<bool> = housing_compression.iter().map(|d| at_node.is_some() || *d > 0.0).collect();
        if new_race == race_active && new_housing == housing_active {
            return Ok(StaticSolution {
                race_displacement: u,
                node_displacements: (0..full.nodes.len()).map(|i| [x[NODE_DOFS * i], x[NODE_DOFS * i + 1], x[NODE_DOFS * i + 2]]).collect(),
                race_contact_forces: race_compression.iter().zip(&race_active).map(|(d, on)| if *on { spring.race_contact_stiffness * d.max(0.0) } else { 0.0 }).collect(),
                housing_contact_forces: housing_compression
                    .iter()
                    .map(|d| spring.housing_stiffness * if at_node.is_some() { *d } else { d.max(0.0) })
                    .collect(),
                held_node: held.node,
                iterations: iteration,
            });
        }
        race_active = new_race;
        housing_active = new_housing;
    }
    Err("the contact set did not settle in 100 iterations".into())
}

/// Walowit & Anno's stiffness of one bump of a foil bearing, per bump,
/// `E t³ b / (2 (1 − ν²) l₀³)` with l₀ the half bump length: the classical
/// order-of-magnitude check (their bump is a circular arc, this one is not).
pub fn bump_foil_stiffness(spring: &WavySpring) -> f64 {
    let g = &spring.geometry;
    let s = &g.section;
    let p = g.bump_profile();
    let half = p[super::geometry::HOUSING_NODE][0];
    s.youngs_modulus * s.thickness.powi(3) * s.width / (2.0 * (1.0 - s.poisson_ratio.powi(2)) * half.powi(3))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::contact::StribeckFriction;
    use crate::model::support::wavy_spring::{Reduction, WavySpringGeometry};

    fn table6(reduction: Reduction) -> WavySpring {
        let friction = StribeckFriction { mu_static: 0.0, mu_dynamic: 0.0, epsilon_f: 100.0, delta_f: 1.0 };
        WavySpring::new(WavySpringGeometry::table6(), reduction, 2e7, 5e8, 0.0, 0.0, friction).unwrap()
    }

    /// Downward load: the bottom bumps carry it (the open ends curl in and
    /// touch the race with under 1 % of it), every contact pushes, the
    /// contact forces balance the load, and the radial stiffness is of the
    /// order of the classical bump-foil formula times the bumps carrying.
    #[test]
    fn a_downward_load_is_carried_by_the_bottom_bumps() {
        let s = table6(Reduction::Full);
        let sol = race_load(&s, [0.0, -400.0]).unwrap();
        assert!(sol.race_displacement[1] < 0.0 && sol.race_displacement[0].abs() < 0.05 * sol.race_displacement[1].abs());
        let mut net = [0.0, -400.0];
        for (c, f) in s.race_contacts.iter().zip(&sol.race_contact_forces) {
            assert!(*f >= 0.0);
            if c.normal[1] > 0.3 {
                assert!(*f < 4.0, "an upper contact carries {f} N: {c:?}");
            }
            net[0] -= f * c.normal[0];
            net[1] -= f * c.normal[1];
        }
        assert!(net[0].hypot(net[1]) < 1e-6 * 400.0, "{net:?}");
        let k = 400.0 / -sol.race_displacement[1];
        let carrying: f64 = s.race_contacts.iter().map(|c| c.normal[1].min(0.0).powi(2)).sum();
        let classical = bump_foil_stiffness(&s) * carrying;
        assert!(k > 0.5 * classical && k < 4.0 * classical, "{k:.3e} N/m vs {classical:.3e}");
    }

    /// The Guyan model gives the same static race displacement as the full
    /// one: the loads act at retained nodes (the contacts).
    #[test]
    fn guyan_and_full_springs_hold_the_race_alike() {
        let (full, reduced) = (table6(Reduction::Full), table6(Reduction::Guyan));
        let sol = race_load(&full, [120.0, -300.0]).unwrap();
        // The reduced model's static response through its own stiffness: same contacts, same forces.
        let k_red = &reduced.stiffness;
        assert_eq!(k_red.nrows(), 48);
        // Energy check: the full model's strain energy equals the reduced one at the retained displacements.
        let q_r = nalgebra::DVector::from_fn(48, |i, _| {
            let node = reduced.race_contacts.iter().chain(&reduced.housing_contacts).find(|c| c.dofs[0] == i - i % 2).unwrap().node;
            sol.node_displacements[node][i % 2]
        });
        let q_full = nalgebra::DVector::from_fn(full.n_dof(), |i, _| sol.node_displacements[i / 3][i % 3]);
        let e_full = 0.5 * (q_full.transpose() * &full.stiffness * &q_full)[(0, 0)];
        let e_red = 0.5 * (q_r.transpose() * k_red * &q_r)[(0, 0)];
        assert!((e_red / e_full - 1.0).abs() < 1e-6, "{e_red} vs {e_full}");
    }

    /// The text's check (Figs. 46–47): a radial load at node 42, the crests on
    /// bilateral radial springs; the loaded node moves most, node 72 near the
    /// far end far less, and the crest forces balance the load.
    #[test]
    fn a_load_at_node_42_is_carried_by_the_housing_springs() {
        let s = table6(Reduction::Guyan);
        let node = 41;
        let p = s.geometry.nodes()[node];
        let r = p[0].hypot(p[1]);
        let f = [50.0 * p[0] / r, 50.0 * p[1] / r];
        let sol = node_load(&s, node, f).unwrap();
        assert!(sol.race_contact_forces.iter().all(|f| *f == 0.0));
        let mut net = f;
        for (c, h) in s.housing_contacts.iter().zip(&sol.housing_contact_forces) {
            net[0] -= h * c.normal[0];
            net[1] -= h * c.normal[1];
        }
        // The held crest takes the tangential remainder only.
        let held = s.housing_contacts.iter().find(|c| c.node == sol.held_node).unwrap();
        let radial_left = net[0] * held.normal[0] + net[1] * held.normal[1];
        assert!(radial_left.abs() < 1e-6 * 50.0, "{net:?}");
        let d = |i: usize| sol.node_displacements[i][0].hypot(sol.node_displacements[i][1]);
        assert!(d(41) > 3.0 * d(71), "node 42 {:.3e} m, node 72 {:.3e} m", d(41), d(71));
        assert!(node_load(&s, 73, f).unwrap_err().contains("not on the spring"));
    }
}
