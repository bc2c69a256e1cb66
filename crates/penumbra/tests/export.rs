//! Mesh files: the glTF binary reads back with an independent reader and
//! covers every receiver; SVG, JSON and statistics agree with the mesh.

use penumbra::{export, mesh, scene::builtin};

#[test]
fn glb_reads_back_and_covers_every_receiver() {
    let scene = builtin::load("desk-drawers", 2).unwrap();
    let m = mesh::mesh_scene(&scene);
    let glb = export::scene_glb(&scene, &m);
    let gltf = gltf::Gltf::from_slice(&glb).expect("a valid GLB");
    let blob = gltf.blob.as_deref().expect("binary chunk");
    let prim = gltf.meshes().next().unwrap().primitives().next().unwrap();
    let reader = prim.reader(|_| Some(blob));
    let positions: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
    let colours: Vec<[f32; 3]> = reader.read_colors(0).unwrap().into_rgb_f32().collect();
    assert_eq!(positions.len(), colours.len());
    assert_eq!(positions.len() % 3, 0);
    assert!(colours.iter().flatten().all(|c| (0.0..=1.0).contains(c)));
    // The triangles cover every receiver exactly once: their areas add up.
    let area: f64 = positions
        .chunks_exact(3)
        .map(|t| {
            let p = t
                .iter()
                .map(|v| glam::DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64))
                .collect::<Vec<_>>();
            0.5 * (p[1] - p[0]).cross(p[2] - p[0]).length()
        })
        .sum();
    let total: f64 = scene.geometries().iter().map(|g| g.area).sum();
    assert!(
        (area - total).abs() < 1e-4 * total,
        "triangles {area} vs polygons {total}"
    );
    // Umbra is black, lit faces are not.
    assert!(colours.iter().any(|c| c.iter().all(|&x| x == 0.0)));
    assert!(colours.iter().any(|c| c.iter().any(|&x| x > 0.5)));
}

#[test]
fn svg_json_and_stats_agree_with_the_mesh() {
    let scene = builtin::load("simple-desk", 1).unwrap();
    let m = mesh::mesh_scene(&scene);
    let floor = &m.receivers[0];
    let svg = export::receiver_svg(&scene, floor);
    assert_eq!(svg.matches("<path").count(), floor.faces.len());
    assert_eq!(svg.matches("<line").count(), floor.edges.len());
    let json = export::mesh_json(&scene, &m);
    let receivers = json["receivers"].as_array().unwrap();
    assert_eq!(receivers.len(), scene.polygons().len());
    let faces: usize = receivers
        .iter()
        .map(|r| r["faces"].as_array().unwrap().len())
        .sum();
    let stats = export::mesh_stats(&scene, &m);
    assert_eq!(faces, stats.faces);
    assert_eq!(stats.faces_by_class.values().sum::<usize>(), stats.faces);
    assert_eq!(stats.edges_by_order.values().sum::<usize>(), stats.edges);
    let penumbra = stats.faces_by_class.get("penumbra").copied().unwrap_or(0);
    assert_eq!(
        stats.faces_by_backprojection_type.values().sum::<usize>(),
        penumbra
    );
    // Every penumbral face lists its backprojection's labels.
    for r in receivers {
        for f in r["faces"].as_array().unwrap() {
            if f["class"] == "penumbra" {
                assert!(!f["backprojection"].as_array().unwrap().is_empty());
            }
        }
    }
    let kept: usize = stats.events.0.values().map(|c| c.kept).sum();
    assert!(kept > 0);
    for (family, c) in stats.events.0.iter().filter(|(_, c)| c.enumerated > 0) {
        assert_eq!(c.enumerated, c.culled + c.traced, "{family}");
        assert!(c.kept <= c.traced, "{family}: kept events were traced");
    }
}
