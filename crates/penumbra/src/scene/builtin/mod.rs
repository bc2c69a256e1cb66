//! Built-in scenes (placeholder, being written).
use super::{Scene, SceneError};

/// Load a built-in scene with light position `light`.
pub fn load(name: &str, light: usize) -> Result<Scene, SceneError> {
    let _ = light;
    Err(SceneError::invalid(name, "unknown scene"))
}
