//! `penumbra view`'s JSON API over real HTTP on a loopback port: every
//! answer checked against the library (or the `irradiance` command) at the
//! same input, every bad request refused with a 4xx and a message, and the
//! server serving on afterwards.

mod common;
mod viewer;

use std::time::{Duration, Instant};

use glam::{DVec2, DVec3};
use penumbra::backprojection::FaceClass;
use penumbra::interpolation::triangulation::ear_clipping;
use penumbra::mesh::{mesh_receiver, mesh_scene, ReceiverMesh};
use penumbra::scene::builtin;
use serde_json::{json, Value};
use viewer::{numbers, ViewServer};

const START: Duration = Duration::from_secs(300);

fn vec3(v: &Value) -> DVec3 {
    let a: Vec<f64> = v
        .as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect();
    DVec3::new(a[0], a[1], a[2])
}

/// A point inside a penumbra face of `m` (a triangle's centroid), in world
/// coordinates (the built-in scenes' local frame is the world's).
fn penumbra_point(m: &ReceiverMesh) -> (DVec3, usize) {
    let f = m
        .faces
        .iter()
        .enumerate()
        .filter(|(_, f)| f.class == FaceClass::Penumbra)
        .max_by(|a, b| a.1.area.total_cmp(&b.1.area))
        .map(|(k, _)| k)
        .expect("a penumbra face");
    let t = ear_clipping(m, f)[0];
    let c: DVec2 = t.nodes.iter().map(|&n| m.nodes[n as usize]).sum::<DVec2>() / 3.0;
    (m.receiver.frame.to_world(c), f)
}

/// `penumbra irradiance --json` at a world point.
fn cli_irradiance(scene: &str, light: &str, p: DVec3) -> Value {
    let at = format!("{},{},{}", p.x, p.y, p.z);
    let (code, out, err) = common::penumbra(&[
        "irradiance",
        "--scene",
        scene,
        "--light",
        light,
        &format!("--at={at}"),
        "--json",
    ]);
    assert_eq!(code, 0, "irradiance at {at}: {err}");
    serde_json::from_str(&out).expect("irradiance JSON")
}

fn assert_close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-300),
        "{what}: {a} vs {b}"
    );
}

fn wait_for_generation(server: &ViewServer, generation: u64) {
    let start = Instant::now();
    loop {
        let (status, s) = server.get_json("/api/status");
        assert_eq!(status, 200);
        if s["generation"] == generation && s["meshing"] == false {
            return;
        }
        assert!(
            start.elapsed() < START,
            "mesh generation {generation} not ready: {s}"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn scene_and_mesh_match_the_library() {
    let server = ViewServer::start(&["--scene", "simple-desk"], START);
    let scene = builtin::load("simple-desk", 0).unwrap();
    let (status, s) = server.get_json("/api/scene");
    assert_eq!(status, 200);
    assert_eq!(s["name"], "simple-desk");
    let polygons = s["polygons"].as_array().unwrap();
    assert_eq!(polygons.len(), scene.polygons().len());
    for (p, q) in polygons.iter().zip(scene.polygons()) {
        let vs: Vec<DVec3> = p["vertices"].as_array().unwrap().iter().map(vec3).collect();
        assert_eq!(vs, q.vertices);
    }
    let light: Vec<DVec3> = s["light"]["vertices"]
        .as_array()
        .unwrap()
        .iter()
        .map(vec3)
        .collect();
    assert_eq!(light, scene.light().vertices);
    assert_eq!(s["light_positions"], 9);

    let (status, m) = server.get_json("/api/mesh");
    assert_eq!(status, 200);
    let library = mesh_scene(&scene);
    let meshed: Vec<&ReceiverMesh> = library
        .receivers
        .iter()
        .filter(|r| !r.faces.is_empty())
        .collect();
    let receivers = m["receivers"].as_array().unwrap();
    assert_eq!(receivers.len(), meshed.len());
    let mut peak: f64 = 0.0;
    for (r, lib) in receivers.iter().zip(meshed) {
        assert_eq!(r["polygon"], lib.receiver.polygon);
        assert_eq!(r["faces"].as_array().unwrap().len(), lib.faces.len());
        // The drawn triangles cover the receiver exactly once, wound
        // counter-clockwise seen from the light's side.
        let pos = numbers(&r["vertices"]);
        let tri = numbers(&r["triangles"]);
        let vertex = |k: f64| DVec3::from_slice(&pos[3 * k as usize..3 * k as usize + 3]);
        let n = lib.receiver.plane.normal;
        let mut area = 0.0;
        for t in tri.chunks(3) {
            let [a, b, c] = [0, 1, 2].map(|k| vertex(t[k]));
            let twice = (b - a).cross(c - a).dot(n);
            assert!(
                twice >= -1e-9,
                "a triangle wound clockwise on {}",
                r["name"]
            );
            area += 0.5 * twice;
        }
        let polygon_area: f64 = lib.faces.iter().map(|f| f.area).sum();
        assert!(
            (area - polygon_area).abs() <= 1e-5 * polygon_area,
            "{}: triangles cover {area}, faces {polygon_area}",
            r["name"]
        );
        let faces = numbers(&r["triangle_face"]);
        assert_eq!(faces.len() * 3, tri.len(), "one face per triangle");
        for e in numbers(&r["irradiance"]) {
            assert!(e >= 0.0);
            peak = peak.max(e);
        }
    }
    assert!((m["irradiance_max"].as_f64().unwrap() - peak).abs() <= 1e-6 * peak);

    // At the vertices inside their face: the exact irradiance is the
    // from-point oracle's, the interpolant's value the library's.
    let floor = &receivers[0];
    let lib = &library.receivers[0];
    assert_eq!(floor["polygon"], 0);
    let interpolant = penumbra::interpolation::build(
        &scene,
        &library,
        &penumbra::interpolation::Options::default(),
    )
    .0;
    let (pos, tri, faces) = (
        numbers(&floor["vertices"]),
        numbers(&floor["triangles"]),
        numbers(&floor["triangle_face"]),
    );
    let (exact, interpolated) = (
        numbers(&floor["irradiance"]),
        numbers(&floor["interpolant"]),
    );
    // Every drawn triangle's centroid lies in the face it is listed under.
    let mut located = 0;
    for (t, &f) in tri.chunks(3).zip(&faces) {
        let c = t
            .iter()
            .map(|&k| DVec3::from_slice(&pos[3 * k as usize..3 * k as usize + 3]))
            .sum::<DVec3>()
            / 3.0;
        let plane = lib.receiver.plane;
        let local = lib
            .receiver
            .frame
            .to_local(c - plane.normal * plane.signed_distance(c));
        let [a, b, d] =
            [0, 1, 2].map(|k| DVec3::from_slice(&pos[3 * t[k] as usize..3 * t[k] as usize + 3]));
        // A sliver's centroid may be within the vertices' single-precision
        // rounding of its sides: only triangles at least 10 um thick count.
        let longest = (b - a).length().max((d - b).length()).max((a - d).length());
        if (b - a).cross(d - a).length() / longest < 1e-5 {
            continue;
        }
        assert_eq!(
            lib.locate(local),
            Some(f as usize),
            "triangle at {c} listed under face {f}"
        );
        located += 1;
    }
    assert!(
        located * 2 > faces.len(),
        "only {located} of {} triangles located",
        faces.len()
    );
    let mut checked = 0;
    for (t, corner) in tri.chunks(3).zip(&faces).step_by(7) {
        let k = t[0] as usize;
        let lifted = DVec3::from_slice(&pos[3 * k..3 * k + 3]);
        let plane = lib.receiver.plane;
        let p = lifted - plane.normal * plane.signed_distance(lifted);
        let local = lib.receiver.frame.to_local(p);
        if lib.locate(local) != Some(*corner as usize) {
            continue; // on a face boundary: its value is its own face's limit
        }
        let q = penumbra::backprojection::Query::on_polygon(&scene, 0, p);
        let oracle = penumbra::irradiance::value_at_point(&scene, &q);
        let tol = 1e-5 * oracle.abs() + 1e-9;
        assert!(
            (exact[k] - oracle).abs() <= tol,
            "exact {} vs from-point {oracle} at {p}",
            exact[k]
        );
        let i = interpolant.irradiance_value(&scene, &library, &q);
        assert!(
            (interpolated[k] - i).abs() <= 1e-5 * i.abs() + 1e-9,
            "interpolant {} vs library {i} at {p}",
            interpolated[k]
        );
        checked += 1;
    }
    assert!(checked > 50, "only {checked} vertices checked");
}

#[test]
fn point_and_line_answers_equal_the_command_and_the_library() {
    let server = ViewServer::start(&["--scene", "simple-desk"], START);
    let scene = builtin::load("simple-desk", 0).unwrap();
    let floor = mesh_receiver(&scene, 0);
    let (p, face) = penumbra_point(&floor);

    let (status, a) = server.post_json("/api/point", &json!({"point": p.to_array()}));
    assert_eq!(status, 200, "{a}");
    let cli = cli_irradiance("simple-desk", "0", p);
    assert_close(
        a["irradiance"].as_f64().unwrap(),
        cli["irradiance"].as_f64().unwrap(),
        "irradiance",
    );
    assert_close(
        a["form_factor"].as_f64().unwrap(),
        cli["form_factor"].as_f64().unwrap(),
        "form factor",
    );
    let (g, h) = (vec3(&a["gradient"]), vec3(&cli["gradient"]));
    assert!(
        (g - h).length() <= 1e-12 * h.length().max(1e-300),
        "gradient {g} vs {h}"
    );
    assert_eq!(a["class"], "penumbra");
    assert_eq!(a["backprojection_type"], cli["backprojection_type"]);
    assert_eq!(a["backprojection"], cli["backprojection"]);
    assert_eq!(a["face"], face, "the mesh face holding the point");
    assert_eq!(a["receiver"], 0);
    // Every generator is named by a label of the backprojection.
    let labels: Vec<&Value> = a["backprojection"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|l| l["labels"].as_array().unwrap())
        .collect();
    let generators = a["generators"].as_array().unwrap();
    assert!(!generators.is_empty(), "a penumbra point has generators");
    for g in generators {
        for l in g["labels"].as_array().unwrap() {
            assert!(
                labels.contains(&l),
                "{l} is not a label of the backprojection"
            );
        }
    }

    // A pick a hair above the drawn mesh, with its receiver, is projected
    // onto the polygon and answered there.
    let lifted = p + floor.receiver.plane.normal * 3e-4;
    let (status, b) = server.post_json(
        "/api/point",
        &json!({"point": lifted.to_array(), "receiver": 0}),
    );
    assert_eq!(status, 200, "{b}");
    let at = vec3(&b["point"]);
    assert!((at - p).length() <= 1e-12, "projected to {at}, not {p}");
    let cli = cli_irradiance("simple-desk", "0", at);
    assert_close(
        b["irradiance"].as_f64().unwrap(),
        cli["irradiance"].as_f64().unwrap(),
        "irradiance of a projected pick",
    );

    // The line profile is the library's.
    let (from, to) = (DVec3::new(-1.2, 0.0, 0.1), DVec3::new(0.8, 0.0, 0.3));
    let (status, line) = server.post_json(
        "/api/line",
        &json!({"from": from.to_array(), "to": to.to_array(), "samples": 60}),
    );
    assert_eq!(status, 200, "{line}");
    let profile = penumbra::plot::line_profile(&scene, &floor, from, to, 60);
    let values = line["irradiance"].as_array().unwrap();
    assert_eq!(values.len(), 60);
    for (v, s) in values.iter().zip(&profile.samples) {
        assert_close(v.as_f64().unwrap(), s.irradiance, "line sample");
    }
    let crossings: Vec<f64> = line["crossings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(crossings, profile.crossings);
    assert!(!crossings.is_empty(), "the line crosses the desk's shadow");
}

#[test]
fn moving_the_light_remeshes_and_answers_for_the_new_light() {
    let server = ViewServer::start(&["--scene", "simple-desk"], START);
    let (status, a) = server.post_json("/api/light", &json!({"position": 3}));
    assert_eq!(status, 202, "{a}");
    assert_eq!(a["generation"], 1);
    // A second re-mesh while one runs is refused, not queued.
    let (status, busy) = server.post_json("/api/light", &json!({"position": 4}));
    assert_eq!(status, 409, "{busy}");
    wait_for_generation(&server, 1);

    let scene = builtin::load("simple-desk", 3).unwrap();
    let (_, s) = server.get_json("/api/scene");
    let light: Vec<DVec3> = s["light"]["vertices"]
        .as_array()
        .unwrap()
        .iter()
        .map(vec3)
        .collect();
    assert_eq!(light, scene.light().vertices);
    assert_eq!(s["light_position"], 3);
    let (_, m) = server.get_json("/api/mesh");
    assert_eq!(m["generation"], 1);
    let library = mesh_scene(&scene);
    let faces: usize = m["receivers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["faces"].as_array().unwrap().len())
        .sum();
    assert_eq!(
        faces,
        library
            .receivers
            .iter()
            .map(|r| r.faces.len())
            .sum::<usize>()
    );
    let (p, _) = penumbra_point(&library.receivers[0]);
    let (_, a) = server.post_json("/api/point", &json!({"point": p.to_array()}));
    let cli = cli_irradiance("simple-desk", "3", p);
    assert_close(
        a["irradiance"].as_f64().unwrap(),
        cli["irradiance"].as_f64().unwrap(),
        "irradiance under the moved light",
    );

    // A light dragged in its plane: given by its vertices.
    let moved: Vec<[f64; 3]> = scene
        .light()
        .vertices
        .iter()
        .map(|v| (*v + DVec3::new(0.25, 0.0, -0.1)).to_array())
        .collect();
    let (status, a) = server.post_json("/api/light", &json!({"vertices": moved}));
    assert_eq!(status, 202, "{a}");
    wait_for_generation(&server, 2);
    let (_, s) = server.get_json("/api/scene");
    assert_eq!(s["light"]["vertices"], json!(moved));
    assert_eq!(s["light_position"], Value::Null);
}

/// The centroid of a polygon of Simple Desk (world coordinates).
fn centroid(id: usize) -> [f64; 3] {
    let scene = builtin::load("simple-desk", 0).unwrap();
    let v = &scene.polygons()[id].vertices;
    (v.iter().sum::<DVec3>() / v.len() as f64).to_array()
}

#[test]
fn bad_requests_get_a_4xx_with_a_message_and_the_server_goes_on() {
    let server = ViewServer::start(&["--scene", "simple-desk"], START);
    let l_shape = json!({"vertices": [
        [-0.8, 2.77, -0.5], [-0.8, 2.77, -0.1], [-0.6, 2.77, -0.1],
        [-0.6, 2.77, -0.3], [-0.3, 2.77, -0.3], [-0.3, 2.77, -0.5]]});
    let cases: Vec<(&str, &str, String, u16, &str)> = vec![
        ("POST", "/api/point", "{bad".into(), 400, "malformed"),
        (
            "POST",
            "/api/point",
            r#"{"point": [0, 0]}"#.into(),
            400,
            "malformed",
        ),
        (
            "POST",
            "/api/point",
            r#"{"point": [0, 0, 0], "x": 1}"#.into(),
            400,
            "unknown field",
        ),
        (
            "POST",
            "/api/point",
            r#"{"point": [0, 1e400, 0]}"#.into(),
            400,
            "malformed",
        ),
        (
            "POST",
            "/api/point",
            r#"{"point": [50, 0.5, 0]}"#.into(),
            400,
            "lies on no polygon",
        ),
        (
            "POST",
            "/api/point",
            r#"{"point": [0, 0, 0], "receiver": 9999}"#.into(),
            400,
            "does not exist",
        ),
        (
            "POST",
            "/api/line",
            r#"{"from": [0,0,0], "to": [0,0,0]}"#.into(),
            400,
            "same point",
        ),
        (
            "POST",
            "/api/line",
            r#"{"from": [0,0,0.2], "to": [0.3,0,0.2], "samples": 1}"#.into(),
            400,
            "samples",
        ),
        (
            "POST",
            "/api/line",
            r#"{"from": [0,0,0.2], "to": [0,2,-1.4]}"#.into(),
            400,
            "the end [0, 2, -1.4] lies on no polygon",
        ),
        (
            "POST",
            "/api/line",
            format!(r#"{{"from": [0,0,0.2], "to": {}}}"#, json!(centroid(1))),
            400,
            "give both ends on one receiver",
        ),
        (
            "POST",
            "/api/light",
            r#"{"position": 99}"#.into(),
            400,
            "does not exist",
        ),
        ("POST", "/api/light", r#"{}"#.into(), 400, "either"),
        (
            "POST",
            "/api/light",
            r#"{"vertices": [[0,2,0],[1,2,0]]}"#.into(),
            400,
            "at least 3",
        ),
        (
            "POST",
            "/api/line",
            r#"{"from": [0,0,0.2], "to": [1e-12,0,0.2]}"#.into(),
            400,
            "same point",
        ),
        (
            "POST",
            "/api/point",
            r#"{"point": [0.5, -5, 0.5], "receiver": 0}"#.into(),
            400,
            "from the plane of receiver 0",
        ),
        ("POST", "/api/light", l_shape.to_string(), 400, "not convex"),
        ("GET", "/api/nothing", String::new(), 404, "no such"),
        ("GET", "/api/point", String::new(), 405, "use POST"),
        ("POST", "/api/scene", "{}".into(), 405, "use GET"),
        ("POST", "/api/point", "x".repeat(1_100_000), 413, "over"),
    ];
    for (method, path, body, status, says) in &cases {
        let (got, bytes) = viewer::request(
            server.port,
            method,
            path,
            (*method == "POST").then_some(body.as_bytes()),
        );
        let v: Value = serde_json::from_slice(&bytes)
            .unwrap_or_else(|e| panic!("{method} {path}: error body not JSON: {e}"));
        let message = v["error"].as_str().unwrap_or_default();
        assert_eq!(got, *status, "{method} {path} {body:.60}: {message}");
        assert!(
            message.contains(says),
            "{method} {path}: message {message:?} does not say {says:?}"
        );
    }
    // Requests another site could make: refused before they are read.
    let light = r#"{"position": 2}"#.as_bytes();
    type Headers<'a> = &'a [(&'a str, &'a str)];
    let foreign: [(Headers, u16, &str); 4] = [
        (&[("Host", "evil.example:80")], 403, "is not this viewer"),
        (&[("Origin", "http://evil.example")], 403, "are refused"),
        (&[("Content-Type", "text/plain")], 415, "application/json"),
        (&[("Content-Type", "")], 415, "application/json"),
    ];
    for (headers, status, says) in foreign {
        let (got, bytes) =
            viewer::request_with(server.port, "POST", "/api/light", Some(light), headers);
        let v: Value = serde_json::from_slice(&bytes).expect("JSON error");
        assert_eq!(got, status, "{headers:?}: {v}");
        assert!(
            v["error"].as_str().unwrap().contains(says),
            "{headers:?}: {v}"
        );
    }
    let origin = format!("http://localhost:{}", server.port);
    let (got, _) = viewer::request_with(
        server.port,
        "GET",
        "/api/status",
        None,
        &[("Origin", &origin)],
    );
    assert_eq!(got, 200, "the viewer's own origin is served");

    let (status, s) = server.get_json("/api/status");
    assert_eq!(status, 200);
    assert_eq!(s["generation"], 0, "no bad request re-meshed");
    assert_eq!(s["meshing"], false);
    let (status, page) = server.get("/");
    assert_eq!(status, 200);
    assert!(String::from_utf8_lossy(&page).contains("/viewer.js"));
}

#[test]
fn a_port_in_use_is_a_clear_error() {
    let taken = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = taken.local_addr().unwrap().port().to_string();
    let (code, _, err) = common::penumbra(&["view", "--scene", "cornell-box", "--port", &port]);
    assert_eq!(code, 1);
    assert!(err.contains("is in use") && err.contains("--port"), "{err}");
}

#[cfg(unix)]
#[test]
fn ctrl_c_stops_the_server_cleanly() {
    let mut server = ViewServer::start(&["--scene", "cornell-box"], START);
    let (status, _) = server.get("/api/status");
    assert_eq!(status, 200);
    let status = server.interrupt(Duration::from_secs(20));
    assert!(status.success(), "exit after Ctrl-C: {status}");
    assert!(
        std::net::TcpStream::connect(("127.0.0.1", server.port)).is_err(),
        "the port is closed"
    );
}

#[cfg(unix)]
#[test]
fn a_stalled_client_holds_up_no_other_request_nor_ctrl_c() {
    use std::io::Write;
    let mut server = ViewServer::start(&["--scene", "cornell-box"], START);
    // Clients that announce a large body and stop sending it.
    let stalled: Vec<std::net::TcpStream> = (0..8)
        .map(|_| {
            let mut s = std::net::TcpStream::connect(("127.0.0.1", server.port)).unwrap();
            let head = format!(
                "POST /api/point HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nContent-Type: application/json\r\n\
                 Content-Length: 100000\r\n\r\n{{",
                server.port
            );
            s.write_all(head.as_bytes()).unwrap();
            s
        })
        .collect();
    std::thread::sleep(Duration::from_millis(300));
    let start = Instant::now();
    let (status, _) = server.get("/api/status");
    assert_eq!(status, 200);
    assert!(
        start.elapsed() < Duration::from_secs(10),
        "a status request waited {:?} behind stalled clients",
        start.elapsed()
    );
    let status = server.interrupt(Duration::from_secs(20));
    assert!(
        status.success(),
        "exit after Ctrl-C with stalled clients: {status}"
    );
    drop(stalled);
}
