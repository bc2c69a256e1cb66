//! Resolving `--scene` / `--light` / `--radiance` into a scene.

use std::path::Path;

use anyhow::{bail, Context, Result};
use penumbra::scene::{builtin, json, obj, Scene};

use crate::args::SceneArgs;

/// Load the scene the arguments name.
pub fn load(args: &SceneArgs) -> Result<Scene> {
    let is_builtin = builtin::is_builtin(&args.scene);
    if is_builtin {
        if args.radiance.is_some() {
            bail!("--radiance only applies with --light vertices on a scene file; built-in scenes have their own light");
        }
        let index = match &args.light {
            None => 0,
            Some(s) => s.trim().parse::<usize>().with_context(|| {
                format!("--light '{s}': for the built-in scene '{}' give a light position index (0, 1, ...)", args.scene)
            })?,
        };
        return Ok(builtin::load(&args.scene, index)?);
    }
    let path = Path::new(&args.scene);
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    if !path.exists() && ext.is_none() {
        // Let the built-in module word the "unknown scene" error.
        return Ok(builtin::load(&args.scene, 0)?);
    }
    let light_override = match &args.light {
        Some(spec) => Some(
            penumbra::scene::parse_light_arg(spec, args.radiance.unwrap_or(1.0))
                .map_err(|e| anyhow::anyhow!("--light: {e}"))?,
        ),
        None if args.radiance.is_some() => {
            bail!("--radiance needs --light with the light's vertices")
        }
        None => None,
    };
    let origin = path.display().to_string();
    let desc = match ext.as_deref() {
        Some("json") => {
            let mut desc = json::read(path)?;
            if let Some(light) = light_override {
                desc.light = light;
            }
            desc
        }
        Some("obj") => obj::read(
            path,
            &obj::ObjOptions {
                light: light_override,
            },
        )?,
        _ => bail!(
            "{origin}: unknown scene file type; use a .json or .obj file, or a built-in scene name"
        ),
    };
    Ok(Scene::build(desc, &origin)?)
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
