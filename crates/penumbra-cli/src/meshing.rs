//! Building the discontinuity mesh for a command, with failures reported.

use anyhow::{bail, Result};
use penumbra::mesh::{self, SceneMesh};
use penumbra::scene::Scene;

/// Mesh the scene; a receiver whose meshing fails numerically is reported on
/// standard error (receiver and event) instead of a panic message.
pub fn build(scene: &Scene) -> SceneMesh {
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let m = mesh::mesh_scene(scene);
    std::panic::set_hook(hook);
    for f in &m.failures {
        eprintln!("error: {}: {f}", scene.name());
    }
    m
}

/// Fail (after the command's output is written) if some receiver failed.
pub fn check(scene: &Scene, m: &SceneMesh) -> Result<()> {
    if !m.failures.is_empty() {
        bail!(
            "{}: meshing failed on {} receiver(s) (listed above); every other receiver was meshed",
            scene.name(),
            m.failures.len()
        );
    }
    Ok(())
}
