//! `penumbra verify`: the invariants of the discontinuity mesh.

use std::time::Instant;

use anyhow::{bail, Result};
use penumbra::mesh;

use crate::args::VerifyArgs;
use crate::{meshing, output, scene_arg};

pub fn run(args: &VerifyArgs) -> Result<()> {
    if args.samples == 0 {
        bail!("--samples must be positive");
    }
    let scene = scene_arg::load(&args.scene)?;
    let start = Instant::now();
    let m = meshing::build(&scene);
    let t_build = start.elapsed().as_secs_f64();
    let v = mesh::verify(&scene, &m, args.samples, args.seed);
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
