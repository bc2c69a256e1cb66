//! Building the interpolant of a mesh for a command.

use anyhow::{bail, Result};
use penumbra::interpolation::{
    self, structured, BoundReport, Degree, DegreeSelection, Interpolant, Options, Subdivision,
    Timings,
};
use penumbra::mesh::SceneMesh;
use penumbra::reduction::{self, Reduction};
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
    if let Some(t) = args.area_tol {
        if !(t > 0.0 && t < 1.0) {
            bail!("--area-tol must be in (0, 1) (a share of the largest penumbral face's area), got {t}");
        }
    }
    if let Some(t) = args.linear_tol {
        if !(t > 0.0 && t.is_finite()) {
            bail!("--linear-tol must be positive and finite (a share of the scene's largest unoccluded irradiance), got {t}");
        }
        if args.degree == DegreeArg::Linear {
            bail!("--linear-tol selects linear sides among quadratic elements: it needs --degree quadratic");
        }
    }
    if let Some(e) = args.max_error {
        if !(e > 0.0 && e.is_finite()) {
            bail!("--max-error must be positive and finite (W/m^2, absolute irradiance), got {e}");
        }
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
        max_error: args.max_error,
    })
}

/// The scene's mesh (with a progress bar, failures reported), reduced as
/// `--area-tol` asks.
pub fn mesh_for(scene: &Scene, args: &InterpolantArgs) -> (SceneMesh, Option<Reduction>) {
    reduce(crate::meshing::build(scene), args)
}

/// `mesh` reduced as `--area-tol` asks (Sec. V-B.1), with what was done.
pub fn reduce(mesh: SceneMesh, args: &InterpolantArgs) -> (SceneMesh, Option<Reduction>) {
    match args.area_tol {
        Some(t) => {
            let (m, r) = reduce_reporting(&mesh, t);
            (m, Some(r))
        }
        None => (mesh, None),
    }
}

/// `mesh` reduced at area tolerance `t` (Sec. V-B.1), with a line on
/// standard error saying what was done.
pub fn reduce_reporting(mesh: &SceneMesh, t: f64) -> (SceneMesh, Reduction) {
    let (m, r) = reduction::reduce_scene(mesh, t);
    eprintln!(
        "reduced: {} faces to {} ({:.1}%) in {:.3} s",
        r.n_f,
        r.n_f_reduced,
        r.percent(),
        r.t_r
    );
    (m, r)
}

/// `options` with the degree selection `--linear-tol` asks for `scene`: the
/// share times the scene's irradiance scale (Sec. VI-A).
pub fn for_scene(options: &Options, args: &InterpolantArgs, scene: &Scene) -> Options {
    Options {
        degree_selection: args.linear_tol.map(|t| DegreeSelection {
            linear_tol: t * structured::irradiance_scale(scene),
        }),
        ..*options
    }
}

/// The interpolant of `mesh` and its stage timings, with a note on standard error.
pub fn build(scene: &Scene, mesh: &SceneMesh, options: &Options) -> (Interpolant, Timings) {
    let (i, t, _) = build_reporting(scene, mesh, options);
    (i, t)
}

/// [`build`], with the report of a bounded build (`--max-error`, Secs.
/// IV-A, VI-C), which is also summarised on standard error.
pub fn build_reporting(
    scene: &Scene,
    mesh: &SceneMesh,
    options: &Options,
) -> (Interpolant, Timings, Option<BoundReport>) {
    let (i, t, report) = match options.max_error {
        Some(e) => {
            let (i, t, r) = interpolation::build_bounded(scene, mesh, options, e);
            eprintln!("bounded {}: {}", scene.name(), r.summary());
            (i, t, Some(r))
        }
        None => {
            let (i, t) = interpolation::build(scene, mesh, options);
            (i, t, None)
        }
    };
    let elements: usize = i.receivers.iter().map(|r| r.elements.len()).sum();
    eprintln!(
        "interpolated {}: {elements} elements in {:.3} s",
        scene.name(),
        t.structured_sampling + t.triangulation + t.interpolants
    );
    (i, t, report)
}
