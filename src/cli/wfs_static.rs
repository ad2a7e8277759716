//! `catcher wfs-static CASE --load-n F [--direction-deg A] [--at-node N] [--json]`: each
//! wavy friction spring of the case alone under a static load on its race,
//! friction-free (chapter IV, Figs. 46–47).

use catcher::model::component::Component;
use catcher::model::support::Support;
use catcher::model::support::wavy_spring::{Reduction, WavySpring, bump_foil_stiffness, node_load, race_load};

use super::{CaseArgs, UsageError};

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub case: CaseArgs,
    /// Static load on the race, N.
    #[arg(long)]
    pub load_n: f64,
    /// Direction of the load, degrees from +y towards +z; default 270 (down)
    /// on the race, radially outward at a node given by --at-node.
    #[arg(long)]
    pub direction_deg: Option<f64>,
    /// Load the spring itself at this node (1-based, as the text numbers
    /// them: 42 is its check of Figs. 46–47) instead of through the race.
    #[arg(long)]
    pub at_node: Option<usize>,
    #[arg(long)]
    pub json: bool,
}

fn springs(case: &catcher::case::BuiltCase) -> Vec<(&str, &WavySpring)> {
    case.model
        .bearings
        .iter()
        .filter_map(|b| {
            if let Some(Support::WavySpring(w)) = b.support() { Some((b.name(), w)) } else { None }
        })
        .collect()
}

pub fn run(a: Args) -> anyhow::Result<()> {
    if !(a.load_n.is_finite() && a.load_n > 0.0) {
        return Err(UsageError(format!("--load-n must be > 0, got {}", a.load_n)).into());
    }
    if let Some(d) = a.direction_deg.filter(|d| !d.is_finite()) {
        return Err(UsageError(format!("--direction-deg must be finite, got {d}")).into());
    }
    if a.at_node == Some(0) {
        return Err(UsageError("--at-node counts from 1 (the text's numbering), got 0".into()).into());
    }
    let case = a.case.load()?;
    let found = springs(&case);
    if found.is_empty() {
        return Err(UsageError(format!("{}: no bearing has a `wavy_spring` support", a.case.case.display())).into());
    }
    let mut out = Vec::new();
    for (name, spring) in found {
        let direction_deg = match (a.direction_deg, a.at_node) {
            (Some(d), _) => d,
            (None, None) => 270.0,
            (None, Some(n)) => {
                let p = spring.geometry.nodes().get(n - 1).copied().unwrap_or([0.0, -1.0]);
                p[1].atan2(p[0]).to_degrees()
            }
        };
        let dir = direction_deg.to_radians();
        let force = [a.load_n * dir.cos(), a.load_n * dir.sin()];
        let sol = match a.at_node {
            None => race_load(spring, force),
            Some(n) => node_load(spring, n - 1, force).map_err(|e| format!("--at-node: {e}")),
        };
        let sol = sol.map_err(|e| UsageError(format!("bearing '{name}': {e}")))?;
        let g = &spring.geometry;
        let s = &g.section;
        let moved = match a.at_node {
            None => sol.race_displacement,
            Some(n) => [sol.node_displacements[n - 1][0], sol.node_displacements[n - 1][1]],
        };
        let along = moved[0] * dir.cos() + moved[1] * dir.sin();
        let nodes = g.nodes();
        let carrying = spring.race_contacts.iter().zip(&sol.race_contact_forces).filter(|(_, f)| **f > 0.0).count();
        out.push(serde_json::json!({
            "bearing": name,
            "load_n": a.load_n,
            "direction_deg": direction_deg,
            "at_node": a.at_node,
            "race_displacement_m": sol.race_displacement,
            "radial_stiffness_n_per_m": a.load_n / along,
            "bump_foil_stiffness_per_bump_n_per_m": bump_foil_stiffness(spring),
            "bumps_carrying": carrying,
            "geometry": {
                "n_bumps": g.n_bumps,
                "arc_deg": g.arc.to_degrees(),
                "race_radius_m": g.race_radius,
                "housing_bore_radius_m": g.housing_radius(),
                "crest_height_m": g.crest_height(),
                "pitch_m": g.pitch(),
                "pitch_radius_m": g.pitch_radius(),
                "nodes": nodes,
                "elements": g.elements().iter().map(|(a, b)| [a, b]).collect::<Vec<_>>(),
                "race_nodes": g.race_nodes(),
                "housing_nodes": g.housing_nodes(),
            },
            "section": {
                "e_pa": s.youngs_modulus, "nu": s.poisson_ratio, "density_kg_m3": s.density,
                "thickness_m": s.thickness, "width_m": s.width, "area_m2": s.area(), "inertia_m4": s.inertia(),
                "bending_rigidity_n_m2": s.bending_rigidity(),
            },
            "supports": {
                "housing_stiffness_n_per_m": spring.housing_stiffness,
                "race_contact_stiffness_n_per_m": spring.race_contact_stiffness,
                "held_tangentially_node": sol.held_node,
                "dynamic_model": match spring.reduction { Reduction::Guyan => "guyan", Reduction::Full => "full" },
                "dynamic_dofs": spring.n_dof(),
            },
            "node_displacements_m": sol.node_displacements,
            "race_contact_forces_n": sol.race_contact_forces,
            "housing_contact_forces_n": sol.housing_contact_forces,
            "active_set_iterations": sol.iterations,
        }));
        if !a.json {
            println!(
                "bearing '{name}': {} bumps over {:.0}°, race radius {:.2} mm, housing bore radius {:.3} mm (crest height {:.3} mm)",
                g.n_bumps,
                g.arc.to_degrees(),
                g.race_radius * 1e3,
                g.housing_radius() * 1e3,
                g.crest_height() * 1e3
            );
            let what = a.at_node.map_or("race".to_string(), |n| format!("node {n}"));
            println!(
                "  load {:.1} N at {:.1}° on the {what}: it moves ({:.3}, {:.3}) µm; stiffness {:.3e} N/m; {carrying} race contacts carry it",
                a.load_n,
                direction_deg,
                moved[0] * 1e6,
                moved[1] * 1e6,
                a.load_n / along
            );
            for n in [42usize, 72] {
                if let Some(d) = sol.node_displacements.get(n - 1) {
                    println!("  node {n} (the text's check, Figs. 46–47): |d| = {:.4} µm", d[0].hypot(d[1]) * 1e6);
                }
            }
            println!(
                "  classical bump-foil stiffness (Walowit & Anno) {:.3e} N/m per bump; housing springs {:.2e} N/m, race contacts {:.2e} N/m",
                bump_foil_stiffness(spring),
                spring.housing_stiffness,
                spring.race_contact_stiffness
            );
            println!("  {:>5} {:>12} {:>12} {:>13} {:>13}", "node", "y_m", "z_m", "dy_um", "dz_um");
            for (i, (p, d)) in nodes.iter().zip(&sol.node_displacements).enumerate() {
                println!("  {:>5} {:>12.6} {:>12.6} {:>13.4} {:>13.4}", i + 1, p[0], p[1], d[0] * 1e6, d[1] * 1e6);
            }
        }
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    }
    Ok(())
}
