//! `penumbra mesh`: build the discontinuity mesh and write its files, and
//! with `--area-tol` the drawings of its reduction (Figs. 13, 14).

use std::path::Path;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use glam::DVec2;
use penumbra::export::{self, drawing::Drawing, View};
use penumbra::mesh::{ReceiverMesh, SceneMesh};
use penumbra::scene::Scene;

use crate::args::MeshArgs;
use crate::{meshing, output, scene_arg};

/// Directories of receiver drawings: the exact mesh, its detail window, the
/// reduced mesh and its detail window; the overlays of several lights.
const DIRS: [&str; 5] = [
    "receivers",
    "detail",
    "reduced",
    "reduced-detail",
    "overlay",
];

/// Whether `rel` (relative to the output directory) is a file `mesh` writes.
fn owned(rel: &Path) -> bool {
    output::is_receivers_output(
        rel,
        &["mesh.glb", "mesh.json", "stats.json", "overlay.json"],
        &DIRS,
    )
}

/// Parse `--detail x0,y0,x1,y1` into the window's lower and upper corners.
fn parse_window(s: &str) -> Result<[DVec2; 2]> {
    let v: Vec<f64> = s
        .split(',')
        .map(|p| {
            p.trim()
                .parse::<f64>()
                .with_context(|| format!("--detail '{s}': '{}' is not a number", p.trim()))
        })
        .collect::<Result<_>>()?;
    if v.len() != 4 {
        bail!("--detail '{s}': expected four comma-separated numbers x0,y0,x1,y1 (receiver frame)");
    }
    if !(v.iter().all(|x| x.is_finite()) && v[0] < v[2] && v[1] < v[3]) {
        bail!("--detail '{s}': expected finite x0 < x1 and y0 < y1");
    }
    Ok([DVec2::new(v[0], v[1]), DVec2::new(v[2], v[3])])
}

/// The index (in `m.receivers`) of the detail receiver: `--detail-receiver`,
/// or the receiver with the most faces (the first of them).
fn detail_receiver(m: &SceneMesh, polygon: Option<u32>) -> Result<usize> {
    match polygon {
        Some(p) => m
            .receivers
            .iter()
            .position(|r| r.receiver.polygon == p)
            .with_context(|| {
                format!(
                    "--detail-receiver {p}: not a receiver of this scene (polygons 0 to {})",
                    m.receivers.len().saturating_sub(1)
                )
            }),
        None => Ok((0..m.receivers.len())
            .rev()
            .max_by_key(|&k| m.receivers[k].faces.len())
            .unwrap_or(0)),
    }
}

pub fn run(args: &MeshArgs) -> Result<()> {
    if let Some(t) = args.area_tol {
        if !(t > 0.0 && t < 1.0) {
            bail!("--area-tol must be in (0, 1) (a share of the largest penumbral face's area), got {t}");
        }
    }
    let window = args.detail.as_deref().map(parse_window).transpose()?;
    let scene = scene_arg::load(&args.scene)?;
    if scene.lights().len() > 1 {
        return run_lights(&scene, args);
    }
    // Everything is written into a temporary directory, moved into place at the end.
    let out = output::AtomicDir::create(&args.output, &owned)?;
    let dir = &args.output;
    let start = Instant::now();
    let m = meshing::build(&scene);
    let t_total = start.elapsed().as_secs_f64();
    let (drawings, stats_extra) = drawings(&scene, &m, args, window)?;
    output::write_drawings(&out, &drawings, args.png)?;
    out.write("mesh.glb", &export::scene_glb(&scene, &m))?;
    out.write_with("mesh.json", |w| {
        export::write_mesh_json(&scene, &m, w).map_err(std::io::Error::from)
    })?;
    let stats = export::mesh_stats(&scene, &m);
    let mut value = serde_json::to_value(&stats)?;
    value["t_total_s"] = serde_json::json!(t_total);
    for (k, v) in stats_extra {
        value[k] = v;
    }
    out.write(
        "stats.json",
        serde_json::to_string_pretty(&value)?.as_bytes(),
    )?;
    out.commit()?;
    let dirs = if args.area_tol.is_some() {
        &DIRS[..4]
    } else {
        &DIRS[..2]
    };
    eprintln!(
        "{}: {} faces, {} edges, {} vertices on {} receivers in {:.3} s; wrote {}/{{mesh.glb, mesh.json, stats.json}} and {} drawings in {}",
        scene.name(),
        stats.faces,
        stats.edges,
        stats.vertices,
        m.receivers.len(),
        t_total,
        dir.display(),
        if args.png { "SVG and PNG" } else { "SVG" },
        dirs.iter().map(|d| format!("{d}/")).collect::<Vec<_>>().join(", ")
    );
    meshing::check(&scene, &m)
}

/// Named drawings, as `output::write_drawings` writes them.
type Drawings = Vec<(String, Drawing)>;
/// Entries added to `stats.json`.
type StatsExtra = serde_json::Map<String, serde_json::Value>;

/// The drawings of a single light's mesh: every receiver (the detail window
/// marked on the detail receiver), the detail window, and with `--area-tol`
/// the same of the reduced mesh; with what goes into `stats.json` about them.
fn drawings(
    scene: &Scene,
    m: &SceneMesh,
    args: &MeshArgs,
    window: Option<[DVec2; 2]>,
) -> Result<(Drawings, StatsExtra)> {
    let mut stats_extra = serde_json::Map::new();
    let mut drawings: Drawings = Vec::new();
    if m.receivers.is_empty() {
        return Ok((drawings, stats_extra));
    }
    let d = detail_receiver(m, args.detail_receiver)?;
    let rm = &m.receivers[d];
    let window = window.unwrap_or_else(|| export::detail_window(rm));
    stats_extra.insert("detail".into(), detail_note(scene, rm, window));
    for (k, r) in m.receivers.iter().enumerate() {
        let mark = (k == d).then_some(window);
        drawings.push((
            drawing_name("receivers", r),
            export::mesh_drawing(scene, r, View::Whole, mark),
        ));
    }
    drawings.push((
        drawing_name("detail", rm),
        export::mesh_drawing(scene, rm, View::Detail(window), None),
    ));
    if let Some(t) = args.area_tol {
        let note = reduced_drawings(scene, m, d, window, t, &mut drawings);
        stats_extra.insert("reduction".into(), note);
    }
    Ok((drawings, stats_extra))
}

/// Where a receiver's drawing goes in directory `dir`.
fn drawing_name(dir: &str, r: &ReceiverMesh) -> String {
    format!("{dir}/receiver-{:04}", r.receiver.polygon)
}

/// Say which detail window is drawn (and how the receiver's frame spans,
/// to help choose another); its `stats.json` entry.
fn detail_note(scene: &Scene, rm: &ReceiverMesh, window: [DVec2; 2]) -> serde_json::Value {
    let (lo, hi) = rm
        .receiver
        .local
        .iter()
        .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(a, b), &p| {
            (a.min(p), b.max(p))
        });
    let [a, b] = window;
    eprintln!(
        "detail: {}, window --detail {:.4},{:.4},{:.4},{:.4} (its frame spans [{:.4}, {:.4}] x [{:.4}, {:.4}])",
        scene.polygon_label(rm.receiver.polygon as usize),
        a.x,
        a.y,
        b.x,
        b.y,
        lo.x,
        hi.x,
        lo.y,
        hi.y
    );
    serde_json::json!({"receiver": rm.receiver.polygon, "window": [a.x, a.y, b.x, b.y],
                       "frame_bounds": [lo.x, lo.y, hi.x, hi.y]})
}

/// The drawings of the mesh reduced at area tolerance `t` (Sec. V-B.1,
/// Fig. 14), appended to `drawings`; the reduction's `stats.json` entry.
fn reduced_drawings(
    scene: &Scene,
    m: &SceneMesh,
    d: usize,
    window: [DVec2; 2],
    t: f64,
    drawings: &mut Drawings,
) -> serde_json::Value {
    let (reduced, r) = crate::interpolating::reduce_reporting(m, t);
    for (k, (e, rr)) in m.receivers.iter().zip(&reduced.receivers).enumerate() {
        let mark = (k == d).then_some(window);
        let n = e.faces.len();
        drawings.push((
            drawing_name("reduced", rr),
            export::reduced_drawing(scene, rr, n, t, View::Whole, mark),
        ));
    }
    let n = m.receivers[d].faces.len();
    drawings.push((
        drawing_name("reduced-detail", &m.receivers[d]),
        export::reduced_drawing(
            scene,
            &reduced.receivers[d],
            n,
            t,
            View::Detail(window),
            None,
        ),
    ));
    serde_json::json!({"area_tol": t, "faces_before": r.n_f, "faces_after": r.n_f_reduced,
                       "percent": r.percent(), "edges_removed": r.edges_removed, "t_r_s": r.t_r})
}

/// A scene with several lights: one mesh per light, and the overlays of
/// every lit receiver side drawn (`overlay/`) and written (`overlay.json`),
/// with each light's statistics in `stats.json`.
fn run_lights(scene: &Scene, args: &MeshArgs) -> Result<()> {
    if args.area_tol.is_some() || args.detail.is_some() || args.detail_receiver.is_some() {
        meshing::single_light(
            scene,
            "mesh reduction and detail views (--area-tol, --detail)",
        )?;
    }
    let out = output::AtomicDir::create(&args.output, &owned)?;
    let start = Instant::now();
    let m = meshing::build_lights(scene);
    let overlays = m.overlays(scene);
    let t_total = start.elapsed().as_secs_f64();
    let drawings: Vec<(String, Drawing)> = overlays
        .iter()
        .map(|o| {
            (
                format!("overlay/{}", export::overlay::overlay_name(&m, o)),
                export::overlay::overlay_drawing(scene, &m, o),
            )
        })
        .collect();
    output::write_drawings(&out, &drawings, args.png)?;
    out.write(
        "overlay.json",
        serde_json::to_string(&export::overlay::overlays_json(scene, &m, &overlays))?.as_bytes(),
    )?;
    out.write(
        "mesh.glb",
        &export::overlay::overlays_glb(scene, &m, &overlays),
    )?;
    let faces: usize = overlays.iter().map(|o| o.faces.len()).sum();
    let artefacts: usize = overlays
        .iter()
        .map(|o| o.edges.iter().filter(|e| e.artefact).count())
        .sum();
    let per_light: Vec<serde_json::Value> = scene
        .each_light()
        .zip(&m.lights)
        .map(|(lit, lm)| serde_json::to_value(export::mesh_stats(&lit, lm)))
        .collect::<Result<_, _>>()?;
    let stats = serde_json::json!({
        "scene": scene.name(),
        "lights": per_light,
        "overlays": overlays.len(),
        "overlay_faces": faces,
        "overlay_edges": overlays.iter().map(|o| o.edges.len()).sum::<usize>(),
        "artefact_edges": artefacts,
        "t_total_s": t_total,
    });
    out.write(
        "stats.json",
        serde_json::to_string_pretty(&stats)?.as_bytes(),
    )?;
    out.commit()?;
    eprintln!(
        "{}: {} lights, overlays of {} lit receiver sides with {faces} faces ({artefacts} edges only from cuts of non-convex emitters) in {t_total:.3} s; wrote {}/{{mesh.glb, overlay.json, stats.json}} and {} drawings in overlay/",
        scene.name(),
        scene.lights().len(),
        overlays.len(),
        args.output.display(),
        if args.png { "SVG and PNG" } else { "SVG" },
    );
    meshing::check_lights(scene, &m)
}
