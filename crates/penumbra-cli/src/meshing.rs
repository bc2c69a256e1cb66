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

/// Mesh one receiver, with failures reported as for a whole scene; fails if any.
pub fn receiver(scene: &Scene, id: u32) -> Result<mesh::ReceiverMesh> {
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let result = std::panic::catch_unwind(|| mesh::mesh_receiver_reporting(scene, id));
    std::panic::set_hook(hook);
    let (m, failures) = result
        .map_err(|_| anyhow::anyhow!("{}: meshing receiver polygon {id} failed", scene.name()))?;
    for f in &failures {
        eprintln!("error: {}: {f}", scene.name());
    }
    if !failures.is_empty() {
        bail!(
            "{}: meshing failed on receiver polygon {id} (listed above)",
            scene.name()
        );
    }
    Ok(m)
}
