//! Building the interpolant of a mesh for a command.

use anyhow::{bail, Result};
use penumbra::interpolation::{self, Degree, Interpolant, Options, Subdivision, Timings};
use penumbra::mesh::SceneMesh;
use penumbra::scene::Scene;

use crate::args::{DegreeArg, InterpolantArgs};

/// Most passes of adaptive subdivision: each may double the elements along
/// a ridge of irradiance, so more than this only spends memory.
const MAX_PASSES: u32 = 16;

/// The interpolation options the arguments ask for, checked.
pub fn options(args: &InterpolantArgs) -> Result<Options> {
    let subdivision = match args.eps {
        None => None,
        Some(eps) if eps > 0.0 && eps.is_finite() => Some(Subdivision {
            eps,
            max_passes: args.max_passes,
        }),
        Some(eps) => bail!("--eps must be positive and finite, got {eps}"),
    };
    if args.max_passes > MAX_PASSES {
        bail!(
            "--max-passes must be at most {MAX_PASSES}, got {}",
            args.max_passes
        );
    }
    let structured_tol = match args.ss_tol {
        0.0 => None,
        t if t > 0.0 && t < 1.0 => Some(t),
        t => bail!("--ss-tol must be in [0, 1) (a share of the unoccluded maximum), got {t}"),
    };
    Ok(Options {
        degree: match args.degree {
            DegreeArg::Linear => Degree::Linear,
            DegreeArg::Quadratic => Degree::Quadratic,
        },
        subdivision,
        structured: !args.no_structured,
        structured_tol,
        singular: !args.no_singular,
        degree_selection: None,
    })
}

/// The interpolant of `mesh` and its stage timings, with a note on standard error.
pub fn build(scene: &Scene, mesh: &SceneMesh, options: &Options) -> (Interpolant, Timings) {
    let (i, t) = interpolation::build(scene, mesh, options);
    let elements: usize = i.receivers.iter().map(|r| r.elements.len()).sum();
    eprintln!(
        "interpolated {}: {elements} elements in {:.3} s",
        scene.name(),
        t.structured_sampling + t.triangulation + t.interpolants
    );
    (i, t)
}
