//! A backprojection instance as the commands report it: its class, type and
//! loops, in world coordinates (`irradiance --json` and the viewer's
//! `/api/point` share it).

use penumbra::backprojection::{Instance, Loop};
use penumbra::scene::Scene;

/// The class, backprojection type and loops of one light's instance, into `v`.
pub fn describe_instance(scene: &Scene, inst: &Instance, v: &mut serde_json::Value) {
    v["class"] = serde_json::to_value(inst.class).unwrap_or_default();
    v["backprojection_type"] =
        serde_json::to_value(inst.backprojection_type(scene)).unwrap_or_default();
    v["backprojection"] = serde_json::to_value(world_loops(scene, &inst.loops)).unwrap_or_default();
}

/// The loops of an instance with their positions in world coordinates.
pub fn world_loops(scene: &Scene, loops: &[Loop]) -> Vec<Loop> {
    loops
        .iter()
        .map(|l| Loop {
            labels: l.labels.clone(),
            positions: l.positions.iter().map(|&p| scene.to_world(p)).collect(),
        })
        .collect()
}
