//! PNG copies of SVG plots, rasterised with resvg (text with the system's fonts).

use std::path::{Path, PathBuf};

/// What the plot writers return: the files written.
pub(super) type PlotResult = Result<Vec<PathBuf>, Box<dyn std::error::Error>>;

/// Writes the PNG beside an SVG plot (same name, 1.5× scale) and returns both paths.
pub(super) fn save_both(svg: &Path) -> PlotResult {
    let png = svg.with_extension("png");
    svg_to_png(svg, &png, 1.5)?;
    Ok(vec![svg.to_path_buf(), png])
}

/// Writes `png` from the SVG file `svg` at the given scale.
pub fn svg_to_png(svg: &Path, png: &Path, scale: f32) -> Result<(), Box<dyn std::error::Error>> {
    let data = std::fs::read(svg)?;
    let mut options = resvg::usvg::Options::default();
    let db = options.fontdb_mut();
    db.load_system_fonts();
    // Plotters writes `font-family="sans-serif"`: map it to a face this machine has.
    let families: Vec<String> = db.faces().flat_map(|f| f.families.iter().map(|(n, _)| n.clone())).collect();
    let preferred = ["DejaVu Sans", "Liberation Sans", "Noto Sans", "FreeSans", "Arial"];
    if let Some(family) = preferred.iter().find(|p| families.iter().any(|f| f == *p)).map(|s| s.to_string()).or_else(|| families.first().cloned()) {
        db.set_sans_serif_family(family);
    }
    let tree = resvg::usvg::Tree::from_data(&data, &options)?;
    let size = tree.size().to_int_size().scale_by(scale).ok_or("bad image size")?;
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height()).ok_or("cannot allocate the image")?;
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    resvg::render(&tree, resvg::tiny_skia::Transform::from_scale(scale, scale), &mut pixmap.as_mut());
    pixmap.save_png(png)?;
    Ok(())
}
