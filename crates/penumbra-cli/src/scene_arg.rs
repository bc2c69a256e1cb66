//! Resolving `--scene` / `--light` / `--radiance` into a scene.

use std::path::Path;

use anyhow::{bail, Context, Result};
use penumbra::scene::{builtin, json, obj, Light, Repair, Scene, SceneDescription};

use crate::args::SceneArgs;

/// Load the scene the arguments name.
pub fn load(args: &SceneArgs) -> Result<Scene> {
    let source = describe(args)?;
    source.build(source.description.clone())
}

/// A scene's description as the arguments name it, before it is built: what
/// `penumbra view` keeps so that it can light the same geometry anew.
pub struct SceneSource {
    /// The description (world coordinates).
    pub description: SceneDescription,
    /// The file or built-in name, for messages.
    pub origin: String,
    /// How invalid polygons are treated.
    pub repair: Repair,
    /// The number of built-in light positions (`None` for a scene file).
    pub light_positions: Option<usize>,
    /// The built-in light position it is lit from first (`None` for a scene file).
    pub light_position: Option<usize>,
}

impl SceneSource {
    /// Build `desc` (this source's description, possibly relit) as
    /// [`load`] does, printing the loader's warnings.
    pub fn build(&self, desc: SceneDescription) -> Result<Scene> {
        let (scene, warnings) = Scene::build_with(desc, &self.origin, self.repair)?;
        for w in warnings {
            eprintln!("warning: {w} (--strict refuses this)");
        }
        Ok(scene)
    }
}

/// The description the arguments name, unbuilt.
pub fn describe(args: &SceneArgs) -> Result<SceneSource> {
    if builtin::is_builtin(&args.scene) {
        return describe_builtin(args);
    }
    let path = Path::new(&args.scene);
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    if !path.exists() && ext.is_none() {
        // Let the built-in module word the "unknown scene" error.
        builtin::description(&args.scene, 0)?;
    }
    let lights = light_overrides(args)?;
    let origin = path.display().to_string();
    let description = match ext.as_deref() {
        Some("json") => {
            let mut desc = json::read(path)?;
            if !lights.is_empty() {
                desc.lights = lights;
            }
            desc
        }
        Some("obj") => obj::read(path, &obj::ObjOptions { lights })?,
        _ => bail!(
            "{origin}: unknown scene file type; use a .json or .obj file, or a built-in scene name"
        ),
    };
    let repair = if args.strict {
        Repair::Strict
    } else {
        Repair::Forgive
    };
    Ok(SceneSource {
        description,
        origin,
        repair,
        light_positions: None,
        light_position: None,
    })
}

/// A built-in scene lit from every light position `--light` names (0 if none).
fn describe_builtin(args: &SceneArgs) -> Result<SceneSource> {
    if !args.radiance.is_empty() {
        bail!("--radiance only applies with --light vertices on a scene file; built-in scenes have their own light");
    }
    let mut indices = Vec::new();
    for s in &args.light {
        indices.push(s.trim().parse::<usize>().with_context(|| {
            format!(
                "--light '{s}': for the built-in scene '{}' give a light position index (0, 1, ...)",
                args.scene
            )
        })?);
    }
    let first = indices.first().copied().unwrap_or(0);
    let mut description = builtin::description(&args.scene, first)?;
    for &k in indices.iter().skip(1) {
        description
            .lights
            .extend(builtin::description(&args.scene, k)?.lights);
    }
    let light_positions = builtin::light_positions(&args.scene);
    Ok(SceneSource {
        description,
        origin: args.scene.clone(),
        repair: Repair::Strict,
        light_positions,
        light_position: Some(first),
    })
}

/// The lights given with `--light` (vertices) and `--radiance` on a file scene.
fn light_overrides(args: &SceneArgs) -> Result<Vec<Light>> {
    let radiance = |k: usize| {
        match args.radiance.as_slice() {
        [] => Ok(1.0),
        [one] => Ok(*one),
        many if many.len() == args.light.len() => Ok(many[k]),
        many => bail!(
            "--radiance is given {} times for {} --light; give it once for all lights or once per light",
            many.len(),
            args.light.len()
        ),
    }
    };
    if args.light.is_empty() && !args.radiance.is_empty() {
        bail!("--radiance needs --light with the light's vertices");
    }
    args.light
        .iter()
        .enumerate()
        .map(|(k, spec)| {
            penumbra::scene::parse_light_arg(spec, radiance(k)?).map_err(|e| {
                if args.light.len() == 1 {
                    anyhow::anyhow!("--light: {e}")
                } else {
                    anyhow::anyhow!("--light {} ('{spec}'): {e}", k + 1)
                }
            })
        })
        .collect()
}

/// Parse "x,y,z" into a vector, naming the argument on error.
pub fn parse_vec3(what: &str, s: &str) -> Result<glam::DVec3> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        bail!("{what} '{s}': expected three comma-separated numbers x,y,z");
    }
    let mut v = [0.0; 3];
    for (k, p) in parts.iter().enumerate() {
        v[k] = p
            .parse::<f64>()
            .with_context(|| format!("{what} '{s}': '{p}' is not a number"))?;
        if !v[k].is_finite() {
            bail!("{what} '{s}': coordinates must be finite");
        }
    }
    Ok(glam::DVec3::from(v))
}
