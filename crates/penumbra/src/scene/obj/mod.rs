//! Wavefront OBJ input (with MTL material libraries).
//!
//! Every face becomes one [`Polygon`] (faces are kept as they are, not
//! triangulated). The supported subset:
//!
//! * `v x y z [w]` (`w` ignored; further numbers, such as vertex colours, are
//!   checked and ignored);
//! * `f` with `v`, `v/vt`, `v//vn` and `v/vt/vn` references, positive or negative
//!   (relative) indices; positive indices may refer to vertices defined later in
//!   the file;
//! * `o NAME` starts a new object (ids 0, 1, ... in file order; faces before any
//!   `o` get no id, i.e. their connected component); `g NAME` names a group;
//!   faces are named `"<group or object name> face <k>"` (`k` counting from 0
//!   within that name) when such a name is active;
//! * `mtllib FILE...` (relative to the OBJ's directory) and `usemtl NAME`: a
//!   face's reflectance is its material's `Kd` (0.7 grey without a material or
//!   without `Kd`);
//! * `#` comments, blank lines, and lines continued with a trailing backslash;
//! * `s`, `vt`, `vn`, `l`, `p` and every unknown statement are ignored.
//!
//! In MTL files `newmtl`, `Kd r [g b]` and `Ke r [g b]` are read, everything else
//! is ignored.
//!
//! **The lights.** If [`ObjOptions::lights`] is not empty, those are the lights
//! and every face is an ordinary polygon. Otherwise the lights are made of the
//! faces whose material has a non-zero `Ke`; they are removed from the
//! polygons. A face's radiance is the mean of its `Ke` components. Emissive
//! faces that share a vertex, have the same radiance, face the same way and
//! are coplanar (within `1e-6` of the scene diameter) form one emitter: the
//! convex hull of their vertices if they tile it, otherwise the outline of
//! their union (a non-convex emitter, split into convex lights by
//! [`crate::scene::Scene::build`]), counter-clockwise seen from the side their
//! normals point to. Every other emissive face is an emitter of its own.
//!
//! We parse OBJ ourselves rather than with `tobj` because `tobj` reports no line
//! numbers, and every error here names the file and the line
//! (`scene.obj: line 12: face refers to vertex 9 but only 8 are defined`).

mod lex;
mod light;
mod mtl;
mod reader;

use std::path::Path;

use glam::DVec3;

use super::{Light, Polygon, Rgb, SceneDescription, SceneError};
use light::{emitters_of, Emitter};
use reader::Reader;

/// Options of the OBJ reader.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ObjOptions {
    /// The lights, if given explicitly (e.g. with `--light`): then faces with
    /// an emissive material are ordinary polygons.
    pub lights: Vec<Light>,
}

/// Reflectance of faces without a material or whose material has no `Kd`.
const DEFAULT_REFLECTANCE: Rgb = [0.7; 3];

/// Parse an OBJ scene from text.
///
/// `file` names the source in error messages and gives the scene its name (the
/// file stem); `mtl` loads a material library by the name given in `mtllib`
/// (`Err(message)` if it cannot be read). See the [module documentation](self)
/// for the supported statements and how the light is found.
///
/// ```
/// use penumbra::scene::obj::{parse, ObjOptions};
/// let obj = "mtllib room.mtl
/// v 0 0 0
/// v 1 0 0
/// v 1 1 0
/// v 0 1 0
/// f 1 2 3 4          # the floor, facing +z
/// v 0 0 1
/// v 0 1 1
/// v 1 1 1
/// v 1 0 1
/// usemtl lamp
/// f 5 6 7 8          # the lamp, facing -z
/// ";
/// let mtl = |name: &str| match name {
///     "room.mtl" => Ok("newmtl lamp\nKe 2 2 2\n".to_string()),
///     _ => Err("no such file".to_string()),
/// };
/// let desc = parse(obj, "room.obj", &mtl, &ObjOptions::default()).unwrap();
/// assert_eq!(desc.name, "room");
/// assert_eq!(desc.polygons.len(), 1);
/// assert_eq!(desc.lights.len(), 1);
/// assert_eq!(desc.lights[0].vertices.len(), 4);
/// assert_eq!(desc.lights[0].radiance, 2.0);
///
/// // Errors name the file and the line.
/// let err = parse("v 0 0 0\nf 1 2 3\n", "bad.obj", &mtl, &ObjOptions::default()).unwrap_err();
/// assert_eq!(err.to_string(), "bad.obj: line 2: face refers to vertex 2 but only 1 are defined");
/// ```
pub fn parse(
    text: &str,
    file: &str,
    mtl: &dyn Fn(&str) -> Result<String, String>,
    options: &ObjOptions,
) -> Result<SceneDescription, SceneError> {
    let read_error = |line: usize, message: String| SceneError::Read {
        file: file.to_string(),
        message: format!("line {line}: {message}"),
    };
    let mut reader = Reader::default();
    for (line, content) in lex::logical_lines(text) {
        let mut tokens = content.split_whitespace();
        let Some(keyword) = tokens.next() else {
            continue;
        };
        let args: Vec<&str> = tokens.collect();
        reader
            .statement(line, keyword, &args, mtl)
            .map_err(|m| read_error(line, m))?;
    }
    if let Some((line, message)) = reader.late_error() {
        return Err(read_error(line, message));
    }
    let (polygons, emitters, diameter) = split_emitters(&reader, options);
    let lights = if !options.lights.is_empty() {
        options.lights.clone()
    } else if emitters.is_empty() {
        return Err(SceneError::light(
            file,
            "light",
            "no light: the OBJ has no material with a non-zero Ke; give one with \
             --light \"x,y,z;x,y,z;...\" --radiance L",
        ));
    } else {
        emitters_of(&emitters, diameter, file)?
    };
    let name = Path::new(file)
        .file_stem()
        .map_or(file.to_string(), |s| s.to_string_lossy().into_owned());
    Ok(SceneDescription {
        name,
        polygons,
        lights,
        views: Vec::new(),
    })
}

/// The faces as polygons and emitters (faces with a non-zero `Ke`, unless the
/// light is given), and the diameter of all their vertices.
fn split_emitters(reader: &Reader, options: &ObjOptions) -> (Vec<Polygon>, Vec<Emitter>, f64) {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    let mut polygons = Vec::new();
    let mut emitters = Vec::new();
    for face in &reader.faces {
        let vertices: Vec<DVec3> = face.vertices.iter().map(|&i| reader.positions[i]).collect();
        for v in &vertices {
            lo = lo.min(*v);
            hi = hi.max(*v);
        }
        let material = reader.material_of(face);
        match material.filter(|m| m.ke.iter().any(|&c| c != 0.0)) {
            Some(m) if options.lights.is_empty() => emitters.push(Emitter {
                vertices,
                line: face.line,
                radiance: m.ke.iter().sum::<f64>() / 3.0,
            }),
            _ => polygons.push(Polygon {
                vertices,
                name: face.name.clone(),
                reflectance: material.and_then(|m| m.kd).unwrap_or(DEFAULT_REFLECTANCE),
                object: face.object,
                line: Some(face.line),
            }),
        }
    }
    (polygons, emitters, (hi - lo).length())
}

/// Read and parse an OBJ scene file; `mtllib` files are looked up relative to
/// the OBJ file's directory.
pub fn read(path: &Path, options: &ObjOptions) -> Result<SceneDescription, SceneError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| SceneError::Read {
        file: file.clone(),
        message: format!("cannot read: {e}"),
    })?;
    let directory = path.parent().unwrap_or(Path::new(""));
    let mtl = |name: &str| {
        let mtl_path = directory.join(name);
        std::fs::read_to_string(&mtl_path).map_err(|e| format!("{}: {e}", mtl_path.display()))
    };
    parse(&text, &file, &mtl, options)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{newell_normal, vertex_centroid};
    use crate::scene::parse_light_arg;

    /// An MTL loader serving the given (name, text) pairs.
    fn loader(
        files: &'static [(&'static str, &'static str)],
    ) -> impl Fn(&str) -> Result<String, String> {
        move |name: &str| {
            files
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, t)| t.to_string())
                .ok_or_else(|| format!("{name}: no such file"))
        }
    }

    fn no_mtl(name: &str) -> Result<String, String> {
        Err(format!("{name}: no such file"))
    }

    fn parse_default(
        text: &str,
        files: &'static [(&'static str, &'static str)],
    ) -> Result<SceneDescription, SceneError> {
        parse(text, "dir/test.obj", &loader(files), &ObjOptions::default())
    }

    fn read_message(err: SceneError) -> String {
        match err {
            SceneError::Read { file, message } => {
                assert_eq!(file, "dir/test.obj");
                message
            }
            other => panic!("expected a read error, got {other:?}"),
        }
    }

    fn light_message(err: SceneError) -> String {
        match err {
            SceneError::Light {
                origin, problem, ..
            } => {
                assert_eq!(origin, "dir/test.obj");
                problem
            }
            other => panic!("expected a light error, got {other:?}"),
        }
    }

    const MTL: &[(&str, &str)] = &[(
        "cube.mtl",
        "# materials\nnewmtl red\nKd 0.8 0.1 0.1\nNs 10\nnewmtl lamp\nKd 0.5 0.5 0.5\nKe 3 6 9\nnewmtl dim\nKe 1\n",
    )];

    /// A unit cube (outward faces) and, above it, a quad facing down (-y).
    const CUBE: &str = "\
# a cube with a lamp
mtllib cube.mtl
o cube
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
usemtl red
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 4 8 7 3
f 1 5 8 4
f 2 3 7 6
o lamp
v 0.25 2 0.25
v 0.75 2 0.25
v 0.75 2 0.75
v 0.25 2 0.75
usemtl lamp
f 9 10 11 12
";

    fn unit(v: DVec3) -> DVec3 {
        v.normalize()
    }

    #[test]
    fn cube_with_emissive_quad() {
        let desc = parse_default(CUBE, MTL).unwrap();
        assert_eq!(desc.name, "test");
        assert_eq!(desc.polygons.len(), 6);
        assert!(desc.views.is_empty());
        for (k, p) in desc.polygons.iter().enumerate() {
            assert_eq!(p.vertices.len(), 4);
            assert_eq!(p.reflectance, [0.8, 0.1, 0.1]);
            assert_eq!(p.object, Some(0));
            assert_eq!(p.name.as_deref(), Some(format!("cube face {k}").as_str()));
            // No cube face lies at y = 2: the lamp was removed from the polygons.
            assert!(p.vertices.iter().all(|v| v.y <= 1.0));
            // Outward faces: the normal points away from the cube's centre.
            let n = newell_normal(&p.vertices);
            assert!(n.dot(vertex_centroid(&p.vertices) - DVec3::splat(0.5)) > 0.0);
        }
        assert_eq!(desc.lights[0].radiance, 6.0);
        assert_eq!(
            desc.lights[0].vertices,
            vec![
                DVec3::new(0.25, 2.0, 0.25),
                DVec3::new(0.75, 2.0, 0.25),
                DVec3::new(0.75, 2.0, 0.75),
                DVec3::new(0.25, 2.0, 0.75)
            ]
        );
        // The light emits where the face's normal points: down, towards the cube.
        let n = unit(newell_normal(&desc.lights[0].vertices));
        assert!(n.distance(DVec3::NEG_Y) < 1e-12, "{n}");
    }

    #[test]
    fn explicit_light_keeps_emissive_faces_as_polygons() {
        let light = parse_light_arg("0,5,0;0,5,1;1,5,1", 2.5).unwrap();
        let options = ObjOptions {
            lights: vec![light.clone()],
        };
        let desc = parse(CUBE, "dir/test.obj", &loader(MTL), &options).unwrap();
        assert_eq!(desc.polygons.len(), 7);
        assert_eq!(desc.lights, vec![light]);
        let lamp = &desc.polygons[6];
        assert_eq!(lamp.reflectance, [0.5; 3]);
        assert_eq!(lamp.object, Some(1));
        assert_eq!(lamp.name.as_deref(), Some("lamp face 0"));
    }

    const FLOOR: &str = "\
v -5 0 -5
v 5 0 -5
v 5 0 5
v -5 0 5
f 1 4 3 2
";

    fn with_floor(light_part: &str) -> String {
        format!("mtllib cube.mtl\n{FLOOR}{light_part}")
    }

    #[test]
    fn two_triangles_merge_into_a_square_light() {
        // Square at y = 3 facing down (same orientation as the cube's lamp).
        let text = with_floor("v 0 3 0\nv 1 3 0\nv 1 3 1\nv 0 3 1\nusemtl dim\nf 5 6 7\nf 5 7 8\n");
        let desc = parse_default(&text, MTL).unwrap();
        assert_eq!(desc.polygons.len(), 1);
        assert_eq!(desc.polygons[0].reflectance, DEFAULT_REFLECTANCE);
        assert_eq!(desc.polygons[0].name, None);
        assert_eq!(desc.polygons[0].object, None);
        assert_eq!(desc.lights[0].radiance, 1.0);
        let light = &desc.lights[0].vertices;
        assert_eq!(light.len(), 4);
        for corner in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            assert!(
                light.contains(&DVec3::new(corner.0, 3.0, corner.1)),
                "{light:?}"
            );
        }
        let n = newell_normal(light);
        assert!(
            (n.length() - 2.0).abs() < 1e-12,
            "area 1 expected, normal {n}"
        );
        assert!(unit(n).distance(DVec3::NEG_Y) < 1e-12, "{n}");
    }

    #[test]
    fn merged_light_passes_scene_validation() {
        let text = with_floor("v 0 3 0\nv 1 3 0\nv 1 3 1\nv 0 3 1\nusemtl dim\nf 5 6 7\nf 5 7 8\n");
        let desc = parse_default(&text, MTL).unwrap();
        let scene = crate::scene::Scene::build(desc, "dir/test.obj").unwrap();
        assert!(scene.light().plane.normal.distance(DVec3::NEG_Y) < 1e-12);
        assert!((scene.light().area - 1.0).abs() < 1e-12);
        assert_eq!(scene.light().radiance, 1.0);
    }

    #[test]
    fn three_faces_with_a_vertex_on_an_edge_merge_without_it() {
        // Square at y = 3 facing up, split at the midpoint (0.5, 3, 0) of an edge.
        let text = with_floor(
            "v 0 3 0\nv 0.5 3 0\nv 1 3 0\nv 1 3 1\nv 0 3 1\nusemtl dim\nf 5 9 6\nf 6 9 8\nf 6 8 7\n",
        );
        let desc = parse_default(&text, MTL).unwrap();
        let light = &desc.lights[0].vertices;
        assert_eq!(light.len(), 4, "{light:?}");
        assert!(!light.contains(&DVec3::new(0.5, 3.0, 0.0)));
        let n = newell_normal(light);
        assert!(unit(n).distance(DVec3::Y) < 1e-12, "{n}");
        assert!((n.length() - 2.0).abs() < 1e-12);
    }

    #[test]
    fn l_shaped_emissive_faces_make_one_non_convex_emitter() {
        // A 2x1 rectangle and a 1x1 square on top of its left half, at y = 3.
        let text = with_floor(
            "v 0 3 0\nv 2 3 0\nv 2 3 1\nv 0 3 1\nv 1 3 1\nv 1 3 2\nv 0 3 2\n\
             usemtl dim\nf 5 6 7 8\nf 8 9 10 11\n",
        );
        let desc = parse_default(&text, MTL).unwrap();
        assert_eq!(desc.lights.len(), 1);
        let outline = &desc.lights[0].vertices;
        // The outline of the union: six corners, and the corner (0, 3, 1)
        // the two faces share, in the middle of the outline's straight edge
        // from (0, 3, 0) to (0, 3, 2).
        assert_eq!(outline.len(), 7, "{outline:?}");
        let n = newell_normal(outline);
        assert!((n.length() - 2.0 * 3.0).abs() < 1e-12, "area 3: {n}");
        let scene = crate::scene::Scene::build(desc, "dir/test.obj").unwrap();
        assert_eq!(scene.emitter_count(), 1);
        assert_eq!(scene.lights().len(), 2);
        let area: f64 = scene.lights().iter().map(|l| l.area).sum();
        assert!((area - 3.0).abs() < 1e-12);
        assert_eq!(
            scene
                .lights()
                .iter()
                .flat_map(|l| &l.split_edges)
                .filter(|s| **s)
                .count(),
            2,
            "one cut, seen from both pieces"
        );
    }

    #[test]
    fn separated_emissive_faces_are_two_emitters() {
        let text = with_floor(
            "v 0 3 0\nv 1 3 0\nv 1 3 1\nv 0 3 1\nv 2 3 0\nv 3 3 0\nv 3 3 1\nv 2 3 1\n\
             usemtl dim\nf 5 6 7 8\nf 9 10 11 12\n",
        );
        let desc = parse_default(&text, MTL).unwrap();
        assert_eq!(desc.lights.len(), 2);
        assert_eq!(desc.lights[1].vertices[0], DVec3::new(2.0, 3.0, 0.0));
    }

    #[test]
    fn overlapping_emissive_faces_are_rejected() {
        let text = with_floor("v 0 3 0\nv 1 3 0\nv 1 3 1\nusemtl dim\nf 5 6 7\nf 5 6 7\n");
        let problem = light_message(parse_default(&text, MTL).unwrap_err());
        assert!(
            problem.contains("the emissive faces at lines 11 and 12 overlap"),
            "{problem}"
        );
    }

    #[test]
    fn non_coplanar_opposite_or_differently_bright_faces_are_separate_emitters() {
        // A square folded along its diagonal.
        let folded =
            with_floor("v 0 3 0\nv 1 3 0\nv 1 3 1\nv 0 3.5 1\nusemtl dim\nf 5 6 7\nf 5 7 8\n");
        let opposite =
            with_floor("v 0 3 0\nv 1 3 0\nv 1 3 1\nv 0 3 1\nusemtl dim\nf 5 6 7\nf 5 8 7\n");
        let two_radiances = with_floor(
            "v 0 3 0\nv 1 3 0\nv 1 3 1\nv 0 3 1\nusemtl dim\nf 5 6 7\nusemtl lamp\nf 5 7 8\n",
        );
        for text in [folded, opposite] {
            let desc = parse_default(&text, MTL).unwrap();
            assert_eq!(desc.lights.len(), 2);
            assert!(desc
                .lights
                .iter()
                .all(|l| l.vertices.len() == 3 && l.radiance == 1.0));
        }
        let desc = parse_default(&two_radiances, MTL).unwrap();
        let radiances: Vec<f64> = desc.lights.iter().map(|l| l.radiance).collect();
        assert_eq!(radiances, vec![1.0, 6.0]);
    }

    #[test]
    fn negative_indices_are_relative() {
        let text = "v 9 9 9\nv 0 0 0\nv 1 0 0\nv 1 1 0\nf -3 -2 -1\nv 0 1 0\nf -4 -2 -1\n";
        let options = ObjOptions {
            lights: vec![parse_light_arg("0,0,1;0,1,1;1,0,1", 1.0).unwrap()],
        };
        let desc = parse(text, "dir/test.obj", &no_mtl, &options).unwrap();
        assert_eq!(desc.polygons.len(), 2);
        assert_eq!(
            desc.polygons[0].vertices,
            vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0)]
        );
        // In the second face -1 is the newly defined fifth vertex.
        assert_eq!(
            desc.polygons[1].vertices,
            vec![DVec3::ZERO, DVec3::new(1.0, 1.0, 0.0), DVec3::Y]
        );
    }

    #[test]
    fn texture_and_normal_references_are_accepted() {
        let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n\
                    f 1//1 2//1 3//1\nf 1/1 3/3 4/2\nf 1/1/1 2/2/-1 3/-1/1 4/1/1\n";
        let options = ObjOptions {
            lights: vec![parse_light_arg("0,0,1;0,1,1;1,0,1", 1.0).unwrap()],
        };
        let desc = parse(text, "dir/test.obj", &no_mtl, &options).unwrap();
        assert_eq!(desc.polygons.len(), 3);
        assert_eq!(
            desc.polygons[0].vertices,
            vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0)]
        );
        assert_eq!(
            desc.polygons[1].vertices,
            vec![DVec3::ZERO, DVec3::new(1.0, 1.0, 0.0), DVec3::Y]
        );
        assert_eq!(desc.polygons[2].vertices.len(), 4);
    }

    #[test]
    fn comments_continuations_and_unknown_statements() {
        let text = "# header\n\nv 0 0 0 1.0\nv 1 \\\n  0 0 # continued\nv 1 1 0\n\
                    vp 0.5\ns off\ncstype bezier\nl 1 2\np 1\nf 1 2 \\\n 3\n";
        let options = ObjOptions {
            lights: vec![parse_light_arg("0,0,1;0,1,1;1,0,1", 1.0).unwrap()],
        };
        let desc = parse(text, "dir/test.obj", &no_mtl, &options).unwrap();
        assert_eq!(desc.polygons.len(), 1);
        assert_eq!(
            desc.polygons[0].vertices,
            vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0)]
        );
        // A continued line reports its first line: the face at line 12 refers to vertex 7.
        let bad = text.replace("f 1 2 \\\n 3", "f 1 7 \\\n 3");
        let message = read_message(parse(&bad, "dir/test.obj", &no_mtl, &options).unwrap_err());
        assert_eq!(
            message,
            "line 12: face refers to vertex 7 but only 3 are defined"
        );
    }

    #[test]
    fn objects_and_groups_name_faces() {
        let text =
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\no table\nf 1 2 3\ng top\nf 1 2 3\nf 1 2 3\n\
                    g legs\nf 1 2 3\ng top\nf 1 2 3\no chair\nf 1 2 3\n";
        let options = ObjOptions {
            lights: vec![parse_light_arg("0,0,1;0,1,1;1,0,1", 1.0).unwrap()],
        };
        let desc = parse(text, "dir/test.obj", &no_mtl, &options).unwrap();
        let names: Vec<Option<&str>> = desc.polygons.iter().map(|p| p.name.as_deref()).collect();
        assert_eq!(
            names,
            vec![
                None,
                Some("table face 0"),
                Some("top face 0"),
                Some("top face 1"),
                Some("legs face 0"),
                Some("top face 2"),
                Some("chair face 0"),
            ]
        );
        let objects: Vec<Option<u32>> = desc.polygons.iter().map(|p| p.object).collect();
        assert_eq!(
            objects,
            vec![None, Some(0), Some(0), Some(0), Some(0), Some(0), Some(1)]
        );
    }

    #[test]
    fn malformed_numbers_name_the_line() {
        let message =
            read_message(parse_default("v 0 0 0\nv 1 0 0\nv 1 abc 0\n", MTL).unwrap_err());
        assert_eq!(message, "line 3: vertex coordinate 'abc' is not a number");
        let message = read_message(parse_default("v 0 0 0\n\nv 1 0\n", MTL).unwrap_err());
        assert_eq!(message, "line 3: vertex needs 3 coordinates (x y z), got 2");
        let message = read_message(parse_default("v 0 0 0\nv 1 0 nan\n", MTL).unwrap_err());
        assert_eq!(
            message,
            "line 2: vertex coordinate 'nan' is not a finite number"
        );
        let message = read_message(
            parse_default("v 0 0 0\nv 1 0 0\nv 1 1 0\n# c\nf 1 2 x\n", MTL).unwrap_err(),
        );
        assert_eq!(
            message,
            "line 5: face vertex 'x': vertex index 'x' is not an integer"
        );
        let message =
            read_message(parse_default("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2/z 3\n", MTL).unwrap_err());
        assert!(
            message.starts_with("line 4: face vertex '2/z'"),
            "{message}"
        );
        let message =
            read_message(parse_default("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 0 3\n", MTL).unwrap_err());
        assert!(
            message.starts_with("line 4: ") && message.contains("index 0 is invalid"),
            "{message}"
        );
        let message = read_message(parse_default("v 0 0 0\nv 1 0 0\nf 1 2\n", MTL).unwrap_err());
        assert_eq!(
            message,
            "line 3: face has 2 vertices; at least 3 are needed"
        );
    }

    #[test]
    fn out_of_range_indices_name_the_line() {
        let mut text = String::from("mtllib cube.mtl\n");
        for k in 0..8 {
            text.push_str(&format!("v {k} 0 0\n"));
        }
        text.push_str("f 1 2 3\nf 1 2 9\n");
        let message = read_message(parse_default(&text, MTL).unwrap_err());
        assert_eq!(
            message,
            "line 11: face refers to vertex 9 but only 8 are defined"
        );
        let text = "v 0 0 0\nv 1 0 0\nf -1 -2 -3\n";
        let message = read_message(parse_default(text, MTL).unwrap_err());
        assert_eq!(
            message,
            "line 3: face refers to vertex -3 (relative) but only 2 are defined before this line"
        );
    }

    #[test]
    fn forward_positive_references_are_allowed() {
        let text = "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 1 1 0\n";
        let options = ObjOptions {
            lights: vec![parse_light_arg("0,0,1;0,1,1;1,0,1", 1.0).unwrap()],
        };
        let desc = parse(text, "dir/test.obj", &no_mtl, &options).unwrap();
        assert_eq!(
            desc.polygons[0].vertices,
            vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0)]
        );
    }

    #[test]
    fn unknown_material_names_the_line() {
        let text = CUBE.replace("usemtl red", "usemtl blue");
        let message = read_message(parse_default(&text, MTL).unwrap_err());
        assert_eq!(
            message,
            "line 12: unknown material 'blue'; the material libraries define: dim, lamp, red"
        );
        let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nusemtl red\nf 1 2 3\n";
        let message = read_message(parse_default(text, MTL).unwrap_err());
        assert_eq!(
            message,
            "line 4: unknown material 'red': the OBJ loads no material library (mtllib)"
        );
    }

    #[test]
    fn missing_mtl_names_the_library_and_the_line() {
        let text = format!(
            "# x\n{}",
            CUBE.replace("mtllib cube.mtl", "mtllib other.mtl")
        );
        let message = read_message(parse_default(&text, MTL).unwrap_err());
        assert_eq!(
            message,
            "line 3: cannot read material library 'other.mtl': other.mtl: no such file"
        );
    }

    #[test]
    fn malformed_mtl_names_both_lines() {
        const BAD: &[(&str, &str)] = &[("cube.mtl", "newmtl red\n\nKd 0.5 oops 0.5\n")];
        let message = read_message(parse_default(CUBE, BAD).unwrap_err());
        assert_eq!(
            message,
            "line 2: in material library 'cube.mtl': line 3: Kd component 'oops' is not a number"
        );
    }

    #[test]
    fn no_light_is_an_error() {
        let text = CUBE.replace("usemtl lamp", "usemtl red");
        let problem = light_message(parse_default(&text, MTL).unwrap_err());
        assert_eq!(
            problem,
            "no light: the OBJ has no material with a non-zero Ke; give one with \
             --light \"x,y,z;x,y,z;...\" --radiance L"
        );
    }

    #[test]
    fn read_resolves_mtl_relative_to_the_obj() {
        let dir = std::env::temp_dir().join(format!("penumbra-obj-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("cube.mtl"), MTL[0].1).unwrap();
        let path = dir.join("room.obj");
        std::fs::write(&path, CUBE).unwrap();
        let desc = read(&path, &ObjOptions::default());
        let missing = read(&dir.join("absent.obj"), &ObjOptions::default());
        std::fs::remove_dir_all(&dir).unwrap();
        let desc = desc.unwrap();
        assert_eq!(desc.name, "room");
        assert_eq!(desc.polygons.len(), 6);
        assert_eq!(desc.lights[0].radiance, 6.0);
        assert!(
            matches!(missing, Err(SceneError::Read { file, .. }) if file.ends_with("absent.obj"))
        );
    }

    #[test]
    fn light_argument_good() {
        let light = parse_light_arg(" 0, 2 ,0 ;1,2,0;\t1,2,1e0 ; ", 3.5).unwrap();
        assert_eq!(
            light.vertices,
            vec![
                DVec3::new(0.0, 2.0, 0.0),
                DVec3::new(1.0, 2.0, 0.0),
                DVec3::new(1.0, 2.0, 1.0)
            ]
        );
        assert_eq!(light.radiance, 3.5);
        assert_eq!(
            parse_light_arg("0,0,0;1,0,0;1,1,0;0,1,0", 1.0)
                .unwrap()
                .vertices
                .len(),
            4
        );
    }

    #[test]
    fn light_argument_bad() {
        assert_eq!(
            parse_light_arg("0,0,0;1,0;1,1,0", 1.0).unwrap_err(),
            "light vertex 2 of 3 (\"1,0\") has 2 coordinates; expected 3 as x,y,z"
        );
        assert_eq!(
            parse_light_arg("0,0,0;1,0,0;1,y,0", 1.0).unwrap_err(),
            "light vertex 3 of 3 (\"1,y,0\"): y coordinate 'y' is not a finite number"
        );
        assert_eq!(
            parse_light_arg("0,0,0;;1,1,0", 1.0).unwrap_err(),
            "light vertex 2 of 3 (\"\") has 0 coordinates; expected 3 as x,y,z"
        );
        let err = parse_light_arg("0,0,0;1,0,0", 1.0).unwrap_err();
        assert!(err.contains("has 2 vertices; at least 3"), "{err}");
        let err = parse_light_arg("  ", 1.0).unwrap_err();
        assert!(err.contains("empty"), "{err}");
        let err = parse_light_arg("0,0,0;1,0,0;1,1,inf", 1.0).unwrap_err();
        assert!(
            err.contains("vertex 3 of 3") && err.contains("z coordinate 'inf'"),
            "{err}"
        );
    }
}
