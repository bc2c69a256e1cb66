//! The JSON scene format.
//!
//! The minimal schema is
//! `{"polygons": [{"vertices": [[x,y,z], ...], "name": "optional", "reflectance": 0.7}],
//!   "light": {"vertices": [[x,y,z], ...], "radiance": 1.0}}`.
//! Optional fields beyond it:
//!
//! * `"lights": [{"vertices": ..., "radiance": ...}, ...]` instead of `"light"`:
//!   several emitters (each a planar simple polygon, convex or not);
//! * polygon `"reflectance"` may also be `[r, g, b]` (default 0.7);
//! * polygon `"object"`: an integer object id (default: connected component);
//! * top-level `"name"`: the scene's name (default: the file name);
//! * top-level `"views"`: `[{"name": "front", "eye": [..], "target": [..], "up": [..], "fov_y_deg": 45}]`.
//!
//! Unknown fields are errors, so a misspelt key is reported rather than ignored.

use serde::Deserialize;

use super::{Light, Polygon, SceneDescription, SceneError, View};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileScene {
    name: Option<String>,
    polygons: Vec<FilePolygon>,
    light: Option<FileLight>,
    lights: Option<Vec<FileLight>>,
    #[serde(default)]
    views: Vec<View>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FilePolygon {
    vertices: Vec<[f64; 3]>,
    name: Option<String>,
    reflectance: Option<Reflectance>,
    object: Option<u32>,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum Reflectance {
    Grey(f64),
    Rgb([f64; 3]),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileLight {
    vertices: Vec<[f64; 3]>,
    radiance: f64,
}

/// Parse a JSON scene from text; `file` names the source in error messages.
///
/// ```
/// let text = r#"{"polygons": [{"vertices": [[0,0,0],[1,0,0],[0,1,0]]}],
///               "light": {"vertices": [[0,0,1],[0,1,1],[1,0,1]], "radiance": 2.0}}"#;
/// let desc = penumbra::scene::json::parse(text, "tri.json").unwrap();
/// assert_eq!(desc.polygons.len(), 1);
/// assert_eq!(desc.lights[0].radiance, 2.0);
///
/// let two = r#"{"polygons": [{"vertices": [[0,0,0],[1,0,0],[0,1,0]]}],
///              "lights": [{"vertices": [[0,0,1],[0,1,1],[1,0,1]], "radiance": 2.0},
///                         {"vertices": [[0,0,2],[0,1,2],[1,0,2]], "radiance": 1.0}]}"#;
/// assert_eq!(penumbra::scene::json::parse(two, "two.json").unwrap().lights.len(), 2);
/// ```
pub fn parse(text: &str, file: &str) -> Result<SceneDescription, SceneError> {
    let scene: FileScene = serde_json::from_str(text).map_err(|e| SceneError::Read {
        file: file.to_string(),
        message: format!("invalid scene JSON: {e}"),
    })?;
    let lights = match (scene.light, scene.lights) {
        (Some(_), Some(_)) => {
            return Err(SceneError::light(
                file,
                "light",
                "the scene has both \"light\" and \"lights\"; give one of them",
            ))
        }
        (Some(light), None) => vec![light],
        (None, Some(lights)) if !lights.is_empty() => lights,
        _ => {
            return Err(SceneError::light(
                file,
                "light",
                "the scene has no \"light\" object (or \"lights\" list)",
            ))
        }
    };
    let polygons = scene
        .polygons
        .into_iter()
        .map(|p| Polygon {
            vertices: p.vertices.into_iter().map(glam::DVec3::from).collect(),
            name: p.name,
            reflectance: match p.reflectance {
                None => [0.7; 3],
                Some(Reflectance::Grey(g)) => [g; 3],
                Some(Reflectance::Rgb(c)) => c,
            },
            object: p.object,
            line: None,
        })
        .collect();
    let name = scene.name.unwrap_or_else(|| {
        std::path::Path::new(file)
            .file_stem()
            .map_or(file.to_string(), |s| s.to_string_lossy().into_owned())
    });
    Ok(SceneDescription {
        name,
        polygons,
        lights: lights
            .into_iter()
            .map(|l| {
                Light::new(
                    l.vertices.into_iter().map(glam::DVec3::from).collect(),
                    l.radiance,
                )
            })
            .collect(),
        views: scene.views,
    })
}

/// Read and parse a JSON scene file.
pub fn read(path: &std::path::Path) -> Result<SceneDescription, SceneError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| SceneError::Read {
        file: file.clone(),
        message: format!("cannot read: {e}"),
    })?;
    parse(&text, &file)
}
