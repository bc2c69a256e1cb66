//! `penumbra verify`: the invariants of the discontinuity mesh.

use std::time::Instant;

use anyhow::{bail, Result};
use penumbra::mesh;
use penumbra::scene::builtin;

use crate::args::VerifyArgs;
use crate::{meshing, output, scene_arg};

/// `--scene all`: every built-in scene at every light position, one line each.
fn run_all(args: &VerifyArgs) -> Result<()> {
    let mut rows = Vec::new();
    let mut failed = Vec::new();
    for info in builtin::list() {
        for k in 0..info.light_positions {
            let scene = builtin::load(info.name, k)?;
            let start = Instant::now();
            let m = meshing::build(&scene);
            let t = start.elapsed().as_secs_f64();
            let v = mesh::verify(&scene, &m, args.samples, args.seed)?;
            if !v.passed {
                failed.push(format!("{} light {k}", info.name));
            }
            if !args.json {
                output::print(&format!(
                    "{:<20} light {k}: {:>5} faces in {t:.3} s, purity {:.6} ({} points, {} near edges), spurious {}, coverage {:.15}..{:.15}, exactness {:.1e}: {}",
                    info.name, v.faces, v.purity, v.samples - v.excluded_near_edges, v.excluded_near_edges, v.spurious_edges,
                    v.coverage_min, v.coverage_max, v.exactness_max_rel, if v.passed { "passed" } else { "FAILED" }
                ))?;
            }
            let mut row = serde_json::to_value(&v)?;
            row["scene"] = serde_json::json!(info.name);
            row["light"] = serde_json::json!(k);
            rows.push(row);
        }
    }
    if args.json {
        output::print(&serde_json::to_string_pretty(
            &serde_json::json!({ "results": rows }),
        )?)?;
    }
    if !failed.is_empty() {
        bail!("the mesh fails its invariants on: {}", failed.join(", "));
    }
    Ok(())
}

pub fn run(args: &VerifyArgs) -> Result<()> {
    if args.samples == 0 {
        bail!("--samples must be positive");
    }
    if args.scene.scene == "all" {
        return run_all(args);
    }
    let scene = scene_arg::load(&args.scene)?;
    if scene.lights().len() > 1 {
        return run_lights(&scene, args);
    }
    let start = Instant::now();
    let m = meshing::build(&scene);
    let t_build = start.elapsed().as_secs_f64();
    let v = mesh::verify(&scene, &m, args.samples, args.seed)?;
    if args.json {
        output::print(&serde_json::to_string_pretty(&v)?)?;
    } else {
        let arrangement: usize = m.receivers.iter().map(|r| r.arrangement_faces).sum();
        output::print(&format!(
            "{}: {} faces ({} before merging) in {:.3} s\n  purity      {:.5} of {} points ({} excluded near edges)\n  spurious    {} edges\n  coverage    {:.12} .. {:.12}\n  exactness   {:.3e} (largest relative difference)\n  {}",
            scene.name(),
            v.faces,
            arrangement,
            t_build,
            v.purity,
            v.samples - v.excluded_near_edges,
            v.excluded_near_edges,
            v.spurious_edges,
            v.coverage_min,
            v.coverage_max,
            v.exactness_max_rel,
            if v.passed { "passed" } else { "FAILED" }
        ))?;
    }
    meshing::check(&scene, &m)?;
    if !v.passed {
        bail!(
            "{}: the mesh fails its invariants (see above)",
            scene.name()
        );
    }
    Ok(())
}

/// A scene with several lights: every light's mesh and the overlays.
fn run_lights(scene: &penumbra::scene::Scene, args: &VerifyArgs) -> Result<()> {
    let start = Instant::now();
    let m = meshing::build_lights(scene);
    let t_build = start.elapsed().as_secs_f64();
    let v = mesh::verify_lights(scene, &m, args.samples, args.seed)?;
    if args.json {
        output::print(&serde_json::to_string_pretty(&v)?)?;
    } else {
        let mut lines = vec![format!(
            "{}: {} lights meshed in {t_build:.3} s",
            scene.name(),
            v.lights.len()
        )];
        for (k, l) in v.lights.iter().enumerate() {
            lines.push(format!(
                "  light {k:<3} {:>6} faces, purity {:.5} of {} points, spurious {}, coverage {:.12} .. {:.12}, exactness {:.3e}: {}",
                l.faces,
                l.purity,
                l.samples - l.excluded_near_edges,
                l.spurious_edges,
                l.coverage_min,
                l.coverage_max,
                l.exactness_max_rel,
                if l.passed { "passed" } else { "FAILED" }
            ));
        }
        lines.push(format!(
            "  overlay   {} faces on {} lit receiver sides ({} edges only from cuts of non-convex emitters), coverage {:.12} .. {:.12}, exactness {:.3e}",
            v.overlay_faces, v.overlays, v.artefact_edges, v.overlay_coverage_min, v.overlay_coverage_max, v.overlay_exactness_max_rel
        ));
        lines.push(format!("  {}", if v.passed { "passed" } else { "FAILED" }));
        output::print(&lines.join("\n"))?;
    }
    meshing::check_lights(scene, &m)?;
    if !v.passed {
        bail!(
            "{}: the meshes fail their invariants (see above)",
            scene.name()
        );
    }
    Ok(())
}
