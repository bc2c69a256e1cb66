//! Tessellated smooth objects (the `ball`, `torus`, `cylinder`, `vase` and
//! `figure` families, resting on a floor and floating over it, under small,
//! normal and large lights): every invariant of the mesh holds, irradiance
//! through the mesh is exact, and the exact irradiance agrees with an
//! independent Monte Carlo estimate where thousands of the object's edges
//! project onto the light.

mod common;

use penumbra::scene::builtin;
use penumbra::{irradiance, mesh, montecarlo};

/// Meshes `name` lit from `light` and checks every invariant
/// (`mesh::verify`: purity, no spurious edge, coverage 1 within 1e-9,
/// face evaluation equal to from-point irradiance), with no numerical
/// failure on any receiver.
fn verify(name: &str, light: usize, samples: usize) {
    let scene = builtin::load(name, light).unwrap();
    let m = mesh::mesh_scene(&scene);
    assert!(m.failures.is_empty(), "{name}/{light}: {:?}", m.failures);
    let v = mesh::verify(&scene, &m, samples, 7).unwrap();
    assert!(v.passed, "{name} light {light}: {v:?}");
    assert!(v.purity >= 0.999 && v.exactness_max_rel <= 1e-9, "{v:?}");
    assert!((v.coverage_min - 1.0).abs() <= 1e-9 && (v.coverage_max - 1.0).abs() <= 1e-9);
    // Every receiver facing the light has a mesh.
    assert_eq!(m.receivers.len(), scene.polygons().len());
}

#[test]
fn every_shape_resting_and_floating_meshes_with_every_invariant() {
    for shape in ["ball", "torus", "cylinder", "vase", "figure"] {
        for float in ["", "-float"] {
            verify(&format!("{shape}{float}-200"), 0, 4000);
        }
    }
}

#[test]
fn small_and_large_lights_mesh_with_every_invariant() {
    // (The figure under the large light is left out: it meshes and verifies,
    // but in 81 s; see the README's section on smooth objects.)
    for (name, lights) in [
        ("ball-300", &[1, 2][..]),
        ("vase-float-300", &[1, 2]),
        ("figure-300", &[1]),
    ] {
        for &light in lights {
            verify(name, light, 4000);
        }
    }
}

#[test]
fn finer_tessellations_mesh_with_every_invariant() {
    for name in ["ball-float-1200", "torus-1200", "figure-600"] {
        verify(name, 0, 6000);
    }
}

#[test]
fn exact_irradiance_agrees_with_monte_carlo_behind_smooth_objects() {
    // Penumbra points see many of the object's polygons in front of the
    // light, most of them edge to edge with a neighbour facing the same way
    // (not silhouettes): the boundary of the visible part is built from the
    // silhouettes alone. Monte Carlo casts rays against every polygon.
    let mut rng = common::rng(5);
    for name in ["ball-800", "figure-float-600", "vase-800"] {
        let scene = builtin::load(name, 0).unwrap();
        let points = common::penumbra_points(&scene, 60, 20_000, &mut rng);
        assert!(
            points.len() >= 30,
            "{name}: {} penumbra points",
            points.len()
        );
        for (k, q) in points.iter().enumerate() {
            let exact = irradiance::at_point(&scene, q).irradiance;
            let est = montecarlo::irradiance(&scene, q, 8192, 11 + k as u64);
            // A sliver of light hit by no ray has a standard error of 0: allow
            // the irradiance of a few rays' worth of the unoccluded light too.
            let resolution = 4.0 * irradiance::total_unoccluded(&scene, q) / est.samples as f64;
            let sigma = est.stderr;
            assert!(
                (exact - est.mean).abs() <= 4.0 * sigma + resolution,
                "{name} at {:?}: exact {exact}, Monte Carlo {} ± {sigma}",
                q.point,
                est.mean
            );
        }
    }
}

#[test]
fn hidden_traces_of_a_smooth_object_are_cut_before_arranging() {
    // Under a tessellated ball most events between two of its own features
    // run through it (a chord), and their traces on the floor lie in its
    // umbra. Cut where a generator is no silhouette seen from the trace
    // point, they never reach the arrangement: before the cut, the floor of
    // ball-2000 had 71,080 arrangement faces for 1,586 merged ones (now
    // about 5,100: what remains are the real events' crossings).
    let scene = builtin::load("ball-2000", 0).unwrap();
    let floor = mesh::mesh_receiver(&scene, 0);
    assert!(floor.faces.len() > 1000);
    assert!(
        floor.arrangement_faces < 4 * floor.faces.len(),
        "{} arrangement faces for {} faces",
        floor.arrangement_faces,
        floor.faces.len()
    );
}

#[test]
fn sides_facing_into_a_closed_solid_or_buried_in_one_are_sealed_and_see_no_light() {
    // `Scene::sealed_side` leaves the inner side of every polygon of a closed
    // solid in front of the light unlit without computing its
    // backprojection, and both sides of a polygon buried in another convex
    // closed part (`Scene::buried`). The oracle is that computation: from a point just
    // inside the solid, with no receiver named (so that nothing is skipped),
    // all of the light is hidden. The solids' own orientation is taken from
    // their volume: the ball is checked as built (normals out) and with every
    // polygon reversed (normals in).
    use penumbra::backprojection::{from_point, FaceClass, Query};
    use penumbra::scene::Scene;
    for (name, reverse) in [
        ("ball-200", false),
        ("ball-200", true),
        ("figure-200", false),
    ] {
        let mut desc = builtin::description(name, 0).unwrap();
        if reverse {
            for p in &mut desc.polygons {
                p.vertices.reverse();
            }
        }
        let scene = Scene::build(desc, name).unwrap();
        let size = scene.tolerance().point_on_polygon * 1e3;
        let (mut sealed, mut buried) = (0, 0);
        for id in 0..scene.polygons().len() as u32 {
            let g = scene.geometry(id as usize);
            let Some(solid) = scene.topology().solid(id) else {
                continue;
            };
            let vertices = &scene.polygons()[id as usize].vertices;
            let c = vertices.iter().sum::<glam::DVec3>() / vertices.len() as f64;
            if scene.buried(id) {
                // Inside another closed part: dark on both sides.
                for n in [g.plane.normal, -g.plane.normal] {
                    assert!(scene.sealed_side(id, n), "{name} polygon {id}");
                    let off = Query {
                        point: c + n * size,
                        normal: n,
                        receiver: None,
                    };
                    let class = from_point(&scene, &off).class;
                    assert_eq!(class, FaceClass::Umbra, "{name} polygon {id}");
                }
                buried += 1;
                continue;
            }
            let outward = if reverse {
                -g.plane.normal
            } else {
                g.plane.normal
            };
            assert_eq!(scene.topology().solid_faces_out(solid), !reverse);
            assert!(!scene.sealed_side(id, outward), "{name} polygon {id}");
            assert!(scene.sealed_side(id, -outward), "{name} polygon {id}");
            let inside = Query {
                point: c - outward * size,
                normal: -outward,
                receiver: None,
            };
            let class = from_point(&scene, &inside).class;
            assert_eq!(class, FaceClass::Umbra, "{name} polygon {id}");
            let named = Query::on_polygon(&scene, id, c);
            if named.normal.dot(outward) < 0.0 {
                assert_eq!(from_point(&scene, &named).class, FaceClass::Umbra);
                sealed += 1;
            }
        }
        // The figure's limbs reach into its body: their polygons there are
        // buried in another closed part.
        assert_eq!(
            buried > 0,
            name.starts_with("figure"),
            "{name}: {buried} buried"
        );
        assert!(sealed > 50, "{name}: only {sealed} sealed receivers");
        // Meshed, turned inside out or not, with every invariant.
        let m = mesh::mesh_scene(&scene);
        assert!(m.failures.is_empty(), "{name}: {:?}", m.failures);
        let v = mesh::verify(&scene, &m, 4000, 3).unwrap();
        assert!(
            v.passed && v.purity >= 0.999,
            "{name} reversed {reverse}: {v:?}"
        );
    }
}
