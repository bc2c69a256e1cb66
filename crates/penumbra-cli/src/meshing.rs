//! Building the discontinuity mesh for a command, with failures reported.

use anyhow::{bail, Result};
use penumbra::mesh::{self, LightsMesh, SceneMesh};
use penumbra::scene::Scene;

/// Mesh the scene, with a progress bar over its receivers; a receiver whose
/// meshing fails numerically is reported on standard error (receiver and event).
pub fn build(scene: &Scene) -> SceneMesh {
    let bar = crate::progress::bar(scene.polygons().len() as u64, "mesh");
    let m = mesh::mesh_scene_with_progress(scene, &|| bar.inc(1));
    bar.finish_and_clear();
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
    let (m, failures) = mesh::mesh_receiver_reporting(scene, id);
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

/// Mesh the scene once per light, with one progress bar over every light's
/// receivers; failures are reported as [`build`] does, naming the light.
pub fn build_lights(scene: &Scene) -> LightsMesh {
    let count = scene.lights().len();
    let bar = crate::progress::bar((scene.polygons().len() * count) as u64, "mesh");
    let m = mesh::mesh_lights(scene, &|| bar.inc(1));
    bar.finish_and_clear();
    for (k, f) in m.failures() {
        eprintln!("error: {}: light {k}: {f}", scene.name());
    }
    m
}

/// Fail (after the command's output is written) if some receiver failed for some light.
pub fn check_lights(scene: &Scene, m: &LightsMesh) -> Result<()> {
    let failed = m.failures().count();
    if failed > 0 {
        bail!(
            "{}: meshing failed on {failed} receiver(s) (listed above); every other receiver was meshed",
            scene.name()
        );
    }
    Ok(())
}

/// Refuse a scene with several lights for work that handles one light:
/// `what` names that work.
pub fn single_light(scene: &Scene, what: &str) -> Result<()> {
    let n = scene.lights().len();
    if n > 1 {
        bail!(
            "{}: {what} works with one light, and this scene has {n} (counting the convex pieces of \
             non-convex emitters); choose one with --light",
            scene.name()
        );
    }
    Ok(())
}
