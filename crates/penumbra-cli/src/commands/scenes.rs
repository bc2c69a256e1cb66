//! `penumbra scenes`: the built-in scenes and their sizes.

use crate::output;
use anyhow::Result;
use penumbra::scene::builtin;
use serde::Serialize;

#[derive(Serialize)]
struct Row {
    name: &'static str,
    polygons: usize,
    vertices: usize,
    edges: usize,
    light_positions: usize,
    views: Vec<String>,
    description: &'static str,
}

pub fn run(json: bool) -> Result<()> {
    let mut rows = Vec::new();
    for info in builtin::list() {
        let scene = builtin::load(info.name, 0)?;
        rows.push(Row {
            name: info.name,
            polygons: scene.polygons().len(),
            vertices: scene.topology().vertex_count(),
            edges: scene.topology().edge_count(),
            light_positions: info.light_positions,
            views: scene.views().iter().map(|v| v.name.clone()).collect(),
            description: info.description,
        });
    }
    let families: Vec<serde_json::Value> = builtin::families()
        .into_iter()
        .map(|(prefix, description)| serde_json::json!({ "prefix": prefix, "description": description }))
        .collect();
    if json {
        output::print(&serde_json::to_string_pretty(
            &serde_json::json!({ "scenes": rows, "families": families }),
        )?)?;
        return Ok(());
    }
    output::print(&format!(
        "{:<20} {:>8} {:>8} {:>6} {:>7}  {:<24} description",
        "scene", "polygons", "vertices", "edges", "lights", "views"
    ))?;
    for r in rows {
        output::print(&format!(
            "{:<20} {:>8} {:>8} {:>6} {:>7}  {:<24} {}",
            r.name,
            r.polygons,
            r.vertices,
            r.edges,
            format!("0..{}", r.light_positions - 1),
            r.views.join(","),
            r.description
        ))?;
    }
    output::print("\ngenerated families (any size; light position 0 unless listed):")?;
    for f in &families {
        output::print(&format!(
            "  {}",
            f["description"].as_str().unwrap_or_default()
        ))?;
    }
    Ok(())
}
