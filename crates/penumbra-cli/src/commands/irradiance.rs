//! `penumbra irradiance`: irradiance, gradient and backprojection at points.

use crate::output;
use anyhow::{bail, Context, Result};
use glam::DVec3;
use penumbra::backprojection::{Instance, Loop, Query};
use penumbra::interpolation::Interpolant;
use penumbra::mesh::SceneMesh;
use penumbra::scene::Scene;
use penumbra::{irradiance, montecarlo};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::args::{IrradianceArgs, PointMethod};
use crate::scene_arg::{self, parse_vec3};
use crate::{interpolating, meshing};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Batch {
    queries: Vec<BatchQuery>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BatchQuery {
    point: [f64; 3],
    normal: Option<[f64; 3]>,
}

/// One evaluated point.
#[derive(Serialize)]
struct Evaluation {
    irradiance: f64,
    /// Exact gradient; `null` for Monte Carlo (which estimates no gradient).
    gradient: Option<[f64; 3]>,
    /// Standard error (Monte Carlo only).
    stderr: Option<f64>,
    #[serde(skip)]
    instance: Option<Instance>,
    #[serde(skip)]
    query: Option<Query>,
}

/// The query at a user's point (world coordinates) in the scene's local frame.
fn query_for(scene: &Scene, point: DVec3, normal: Option<DVec3>) -> Result<Query> {
    let point = scene.to_local(point);
    Ok(match normal {
        Some(n) => {
            let receiver = penumbra::backprojection::containing_polygon(scene, point);
            Query::new(point, n, receiver)?
        }
        None => Query::on_scene(scene, point)?,
    })
}

/// What the method evaluates through: the mesh (`--method mesh`), the mesh
/// and its interpolant (`--method interpolant`), or nothing.
#[derive(Default)]
struct Through {
    mesh: Option<SceneMesh>,
    interpolant: Option<Interpolant>,
}

impl Through {
    fn build(scene: &Scene, args: &IrradianceArgs) -> Result<Through> {
        let options = interpolating::options(&args.interpolant)?;
        Ok(match args.method {
            PointMethod::Exact | PointMethod::Montecarlo => Through::default(),
            PointMethod::Mesh => Through {
                mesh: Some(interpolating::mesh_for(scene, &args.interpolant).0),
                interpolant: None,
            },
            PointMethod::Interpolant => {
                let mesh = interpolating::mesh_for(scene, &args.interpolant).0;
                let options = interpolating::for_scene(&options, &args.interpolant, scene);
                let interpolant = Some(interpolating::build(scene, &mesh, &options).0);
                Through {
                    mesh: Some(mesh),
                    interpolant,
                }
            }
        })
    }

    /// Fail (after the output is written) if the mesh failed somewhere.
    fn check(&self, scene: &Scene) -> Result<()> {
        match &self.mesh {
            Some(m) => meshing::check(scene, m),
            None => Ok(()),
        }
    }
}

fn evaluate(scene: &Scene, q: &Query, args: &IrradianceArgs, through: &Through) -> Evaluation {
    if let (Some(m), Some(i)) = (&through.mesh, &through.interpolant) {
        // The interpolant's value: no gradient or backprojection of its own.
        return Evaluation {
            irradiance: i.irradiance_value(scene, m, q),
            gradient: None,
            stderr: None,
            instance: None,
            query: Some(*q),
        };
    }
    match args.method {
        PointMethod::Exact | PointMethod::Mesh | PointMethod::Interpolant => {
            let e = match &through.mesh {
                Some(m) => m.at_point(scene, q),
                None => irradiance::at_point(scene, q),
            };
            Evaluation {
                irradiance: e.irradiance,
                gradient: Some(e.gradient.to_array()),
                stderr: None,
                instance: Some(e.instance),
                query: Some(*q),
            }
        }
        PointMethod::Montecarlo => {
            let est = montecarlo::irradiance(scene, q, args.spp, args.seed);
            Evaluation {
                irradiance: est.mean,
                gradient: None,
                stderr: Some(est.stderr),
                instance: None,
                query: Some(*q),
            }
        }
    }
}

pub fn run(args: &IrradianceArgs) -> Result<()> {
    if args.method == PointMethod::Montecarlo && args.spp < 2 {
        bail!("--spp must be at least 2");
    }
    let scene = scene_arg::load(&args.scene)?;
    if let Some(path) = &args.points {
        return run_batch(&scene, path, args);
    }
    let at = args
        .at
        .as_deref()
        .context("give --at x,y,z or --points FILE")?;
    let point = parse_vec3("--at", at)?;
    let normal = args
        .normal
        .as_deref()
        .map(|n| parse_vec3("--normal", n))
        .transpose()?;
    let q = query_for(&scene, point, normal)?;
    let through = Through::build(&scene, args)?;
    let eval = evaluate(&scene, &q, args, &through);
    if args.json {
        output::print(&serde_json::to_string_pretty(&single_json(&scene, &eval))?)?;
    } else {
        output::print(&text_report(&scene, &eval))?;
    }
    through.check(&scene)
}

fn run_batch(scene: &Scene, path: &std::path::Path, args: &IrradianceArgs) -> Result<()> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).with_context(|| format!("{file}: cannot read"))?;
    let batch: Batch =
        serde_json::from_str(&text).with_context(|| format!("{file}: invalid query JSON"))?;
    let queries = batch
        .queries
        .iter()
        .enumerate()
        .map(|(k, bq)| {
            query_for(scene, DVec3::from(bq.point), bq.normal.map(DVec3::from))
                .with_context(|| format!("{file}: query {k}"))
        })
        .collect::<Result<Vec<_>>>()?;
    let through = Through::build(scene, args)?;
    let results: Vec<Evaluation> = queries
        .par_iter()
        .map(|q| evaluate(scene, q, args, &through))
        .collect();
    output::print(&serde_json::to_string_pretty(
        &serde_json::json!({ "results": results }),
    )?)?;
    through.check(scene)
}

fn single_json(scene: &Scene, eval: &Evaluation) -> serde_json::Value {
    let q = eval.query.expect("evaluated at a query");
    let mut v = serde_json::json!({
        "scene": scene.name(),
        "point": scene.to_world(q.point).to_array(),
        "normal": q.normal.to_array(),
        "receiver": q.receiver,
        "irradiance": eval.irradiance,
        "form_factor": irradiance::form_factor(eval.irradiance, scene.light().radiance),
        "gradient": eval.gradient,
        "stderr": eval.stderr,
    });
    if let Some(inst) = &eval.instance {
        v["class"] = serde_json::to_value(inst.class).unwrap_or_default();
        v["backprojection_type"] =
            serde_json::to_value(inst.backprojection_type(scene)).unwrap_or_default();
        v["backprojection"] =
            serde_json::to_value(world_loops(scene, &inst.loops)).unwrap_or_default();
    }
    v
}

/// The loops of an instance with their positions in world coordinates.
fn world_loops(scene: &Scene, loops: &[Loop]) -> Vec<Loop> {
    loops
        .iter()
        .map(|l| Loop {
            labels: l.labels.clone(),
            positions: l.positions.iter().map(|&p| scene.to_world(p)).collect(),
        })
        .collect()
}

fn fmt3(v: DVec3) -> String {
    format!("({:.6}, {:.6}, {:.6})", v.x, v.y, v.z)
}

fn text_report(scene: &Scene, eval: &Evaluation) -> String {
    let mut lines = Vec::new();
    let q = eval.query.expect("evaluated at a query");
    lines.push(format!("scene       {}", scene.name()));
    lines.push(format!("point       {}", fmt3(scene.to_world(q.point))));
    lines.push(format!("normal      {}", fmt3(q.normal)));
    if let Some(r) = q.receiver {
        lines.push(format!("receiver    {}", scene.polygon_label(r as usize)));
    }
    let ff = irradiance::form_factor(eval.irradiance, scene.light().radiance);
    match eval.stderr {
        Some(se) => lines.push(format!(
            "irradiance  {:.9} +- {:.3e} (Monte Carlo; form factor {ff:.7})",
            eval.irradiance, se
        )),
        None => lines.push(format!(
            "irradiance  {:.9} (form factor {ff:.7})",
            eval.irradiance
        )),
    }
    if let Some(g) = eval.gradient {
        lines.push(format!("gradient    {}", fmt3(DVec3::from(g))));
    }
    if let Some(inst) = &eval.instance {
        let kind = inst.backprojection_type(scene).map(|t| {
            format!(
                " ({})",
                serde_json::to_value(t)
                    .unwrap_or_default()
                    .as_str()
                    .unwrap_or("")
            )
        });
        lines.push(format!(
            "class       {}{}",
            serde_json::to_value(inst.class)
                .unwrap_or_default()
                .as_str()
                .unwrap_or(""),
            kind.unwrap_or_default()
        ));
        lines.push(format!("backprojection: {} loop(s)", inst.loops.len()));
        for (k, l) in world_loops(scene, &inst.loops).iter().enumerate() {
            lines.push(format!("  loop {k}:"));
            for (label, p) in l.labels.iter().zip(&l.positions) {
                lines.push(format!("    {:<16} {}", label.to_string(), fmt3(*p)));
            }
        }
    }
    lines.join("\n")
}
