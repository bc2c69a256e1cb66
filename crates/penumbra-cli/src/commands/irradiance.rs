//! `penumbra irradiance`: irradiance, gradient and backprojection at points.

use crate::output;
use anyhow::{bail, Context, Result};
use glam::DVec3;
use penumbra::backprojection::{Instance, Query};
use penumbra::interpolation::Interpolant;
use penumbra::mesh::{LightsMesh, SceneMesh};
use penumbra::scene::Scene;
use penumbra::{irradiance, montecarlo};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::args::{IrradianceArgs, PointMethod};
use crate::describe::{describe_instance, world_loops};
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
    /// Each light's irradiance, in a scene with several lights.
    #[serde(skip_serializing_if = "Option::is_none")]
    per_light: Option<Vec<f64>>,
    /// Each light's backprojection (exact and mesh methods).
    #[serde(skip)]
    instances: Vec<Instance>,
    #[serde(skip)]
    query: Option<Query>,
}

impl Evaluation {
    /// An exact evaluation from its total.
    fn exact(scene: &Scene, q: &Query, e: irradiance::TotalIrradiance) -> Evaluation {
        Evaluation {
            irradiance: e.irradiance,
            gradient: Some(e.gradient.to_array()),
            stderr: None,
            per_light: (scene.lights().len() > 1)
                .then(|| e.per_light.iter().map(|p| p.irradiance).collect()),
            instances: e.per_light.into_iter().map(|p| p.instance).collect(),
            query: Some(*q),
        }
    }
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
    /// The meshes of every light, in a scene with several.
    lights_mesh: Option<LightsMesh>,
}

impl Through {
    fn build(scene: &Scene, args: &IrradianceArgs) -> Result<Through> {
        let options = interpolating::options(&args.interpolant)?;
        if scene.lights().len() > 1 {
            if args.method == PointMethod::Interpolant || args.interpolant.area_tol.is_some() {
                meshing::single_light(scene, "the interpolant (and --area-tol)")?;
            }
            return Ok(Through {
                lights_mesh: (args.method == PointMethod::Mesh)
                    .then(|| meshing::build_lights(scene)),
                ..Through::default()
            });
        }
        Ok(match args.method {
            PointMethod::Exact | PointMethod::Montecarlo => Through::default(),
            PointMethod::Mesh => Through {
                mesh: Some(interpolating::mesh_for(scene, &args.interpolant).0),
                ..Through::default()
            },
            PointMethod::Interpolant => {
                let mesh = interpolating::mesh_for(scene, &args.interpolant).0;
                let options = interpolating::for_scene(&options, &args.interpolant, scene);
                let interpolant = Some(interpolating::build(scene, &mesh, &options).0);
                Through {
                    mesh: Some(mesh),
                    interpolant,
                    lights_mesh: None,
                }
            }
        })
    }

    /// Fail (after the output is written) if the mesh failed somewhere.
    fn check(&self, scene: &Scene) -> Result<()> {
        if let Some(m) = &self.lights_mesh {
            meshing::check_lights(scene, m)?;
        }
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
            per_light: None,
            instances: Vec::new(),
            query: Some(*q),
        };
    }
    match args.method {
        PointMethod::Exact | PointMethod::Mesh | PointMethod::Interpolant => {
            let e = match (&through.mesh, &through.lights_mesh) {
                (Some(m), _) => irradiance::TotalIrradiance::of(vec![m.at_point(scene, q)]),
                (None, Some(m)) => m.at_point(scene, q),
                (None, None) => irradiance::total_at_point(scene, q),
            };
            Evaluation::exact(scene, q, e)
        }
        PointMethod::Montecarlo => {
            let per_light = montecarlo::per_light(scene, q, args.spp, args.seed);
            let est = montecarlo::Estimate::sum(&per_light);
            Evaluation {
                irradiance: est.mean,
                gradient: None,
                stderr: Some(est.stderr),
                per_light: (per_light.len() > 1)
                    .then(|| per_light.iter().map(|e| e.mean).collect()),
                instances: Vec::new(),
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
        "gradient": eval.gradient,
        "stderr": eval.stderr,
    });
    match &eval.per_light {
        None => {
            v["form_factor"] =
                irradiance::form_factor(eval.irradiance, scene.light().radiance).into();
            if let Some(inst) = eval.instances.first() {
                describe_instance(scene, inst, &mut v);
            }
        }
        Some(values) => {
            let lights: Vec<serde_json::Value> = values
                .iter()
                .enumerate()
                .map(|(k, &e)| {
                    let light = &scene.lights()[k];
                    let mut l = serde_json::json!({
                        "light": k,
                        "emitter": light.emitter,
                        "irradiance": e,
                        "form_factor": irradiance::form_factor(e, light.radiance),
                    });
                    if let Some(inst) = eval.instances.get(k) {
                        describe_instance(&scene.lit_by(k), inst, &mut l);
                    }
                    l
                })
                .collect();
            v["lights"] = lights.into();
        }
    }
    v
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
    let ff = match &eval.per_light {
        None => format!(
            "form factor {:.7}",
            irradiance::form_factor(eval.irradiance, scene.light().radiance)
        ),
        Some(values) => format!("{} lights", values.len()),
    };
    match eval.stderr {
        Some(se) => lines.push(format!(
            "irradiance  {:.9} +- {:.3e} (Monte Carlo; {ff})",
            eval.irradiance, se
        )),
        None => lines.push(format!("irradiance  {:.9} ({ff})", eval.irradiance)),
    }
    if let Some(g) = eval.gradient {
        lines.push(format!("gradient    {}", fmt3(DVec3::from(g))));
    }
    match &eval.per_light {
        None => {
            if let Some(inst) = eval.instances.first() {
                instance_lines(scene, inst, &mut lines);
            }
        }
        Some(values) => {
            for (k, e) in values.iter().enumerate() {
                let light = &scene.lights()[k];
                lines.push(format!(
                    "light {k}     {e:.9} (emitter {}, form factor {:.7})",
                    light.emitter,
                    irradiance::form_factor(*e, light.radiance)
                ));
                if let Some(inst) = eval.instances.get(k) {
                    instance_lines(&scene.lit_by(k), inst, &mut lines);
                }
            }
        }
    }
    lines.join("\n")
}

/// The class and backprojection of one light's instance, as report lines.
fn instance_lines(scene: &Scene, inst: &Instance, lines: &mut Vec<String>) {
    {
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
}
