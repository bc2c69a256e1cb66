//! The lights of an OBJ scene, made of its emissive faces.
//!
//! Emissive faces that share a vertex, have one radiance, face the same way
//! and lie in one plane form one emitter: the convex polygon they tile if
//! they tile one, otherwise the outline of their union (a non-convex emitter,
//! split into convex lights when the scene is built). Faces whose union is no
//! simple polygon (touching only at corners, with holes) stay emitters of
//! their own. Irradiance adds up over emitters, so any grouping gives the
//! same irradiance; grouping only spares the mesh edges of cuts between faces.

use std::cmp::Ordering;

use glam::{DVec2, DVec3};

use crate::geometry::tolerance::RELATIVE_EQUAL;
use crate::geometry::{newell_normal, polygon2d, vertex_centroid, Frame, Plane, Tolerance};
use crate::scene::{Light, SceneError};

/// One emissive face: its vertices, OBJ line and radiance (mean of `Ke`).
#[derive(Clone)]
pub(super) struct Emitter {
    /// Vertices in OBJ order.
    pub vertices: Vec<DVec3>,
    /// OBJ line of the face.
    pub line: usize,
    /// Mean of its material's `Ke`.
    pub radiance: f64,
}

/// The emitters of the emissive faces (module documentation); an error only
/// for emissive faces that overlap (the same face twice would light twice).
pub(super) fn emitters_of(
    faces: &[Emitter],
    diameter: f64,
    file: &str,
) -> Result<Vec<Light>, SceneError> {
    let tolerance = Tolerance::for_diameter(diameter)
        .map_err(|e| SceneError::light(file, "light", e.to_string()))?;
    let mut lights = Vec::new();
    for group in groups(faces, &tolerance) {
        let members: Vec<Emitter> = group.iter().map(|&k| faces[k].clone()).collect();
        if let Ok(light) = merge_light(&members, diameter, file) {
            lights.push(light);
            continue;
        }
        match outline(&with_t_junctions(&members, &tolerance), file)? {
            Some(vertices) => lights.push(Light::new(vertices, members[0].radiance)),
            None => lights.extend(
                members
                    .iter()
                    .map(|e| Light::new(e.vertices.clone(), e.radiance)),
            ),
        }
    }
    Ok(lights)
}

/// Groups of faces (indices, in file order) joined by shared vertices where
/// both have one radiance, one orientation and one plane.
fn groups(faces: &[Emitter], tolerance: &Tolerance) -> Vec<Vec<usize>> {
    let mut parent: Vec<usize> = (0..faces.len()).collect();
    fn root(parent: &mut [usize], mut k: usize) -> usize {
        while parent[k] != k {
            parent[k] = parent[parent[k]];
            k = parent[k];
        }
        k
    }
    let mut by_vertex: rustc_hash::FxHashMap<[u64; 3], usize> = Default::default();
    for (k, face) in faces.iter().enumerate() {
        for v in &face.vertices {
            let key = v.to_array().map(f64::to_bits);
            match by_vertex.get(&key) {
                Some(&other) if compatible(&faces[other], face, tolerance) => {
                    let (a, b) = (root(&mut parent, other), root(&mut parent, k));
                    parent[a.max(b)] = a.min(b);
                }
                Some(_) => {}
                None => {
                    by_vertex.insert(key, k);
                }
            }
        }
    }
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut index: rustc_hash::FxHashMap<usize, usize> = Default::default();
    for k in 0..faces.len() {
        let r = root(&mut parent, k);
        let g = *index.entry(r).or_insert_with(|| {
            groups.push(Vec::new());
            groups.len() - 1
        });
        groups[g].push(k);
    }
    groups
}

/// Whether two emissive faces may belong to one emitter.
fn compatible(a: &Emitter, b: &Emitter, tolerance: &Tolerance) -> bool {
    let (na, nb) = (newell_normal(&a.vertices), newell_normal(&b.vertices));
    let same_radiance =
        (a.radiance - b.radiance).abs() <= RELATIVE_EQUAL * a.radiance.abs().max(b.radiance.abs());
    let plane = Plane::from_point_normal(vertex_centroid(&a.vertices), na);
    same_radiance
        && na.dot(nb) > 0.0
        && b.vertices
            .iter()
            .all(|v| plane.signed_distance(*v).abs() <= tolerance.planarity)
}

/// The faces with every vertex of another face that lies inside one of their
/// edges (within the weld distance) inserted there, so that edges shared in
/// part match exactly.
fn with_t_junctions(faces: &[Emitter], tolerance: &Tolerance) -> Vec<Emitter> {
    let all: Vec<DVec3> = faces
        .iter()
        .flat_map(|f| f.vertices.iter().copied())
        .collect();
    faces
        .iter()
        .map(|face| {
            let n = face.vertices.len();
            let mut vertices = Vec::with_capacity(n);
            for i in 0..n {
                let (a, b) = (face.vertices[i], face.vertices[(i + 1) % n]);
                vertices.push(a);
                let ab = b - a;
                let mut inside: Vec<(f64, DVec3)> = all
                    .iter()
                    .filter(|&&p| p != a && p != b)
                    .filter_map(|&p| {
                        let t = (p - a).dot(ab) / ab.length_squared();
                        let off = (a + ab * t).distance(p);
                        (t > 0.0 && t < 1.0 && off <= tolerance.weld).then_some((t, p))
                    })
                    .collect();
                inside.sort_by(|x, y| x.0.total_cmp(&y.0));
                inside.dedup_by(|x, y| x.1 == y.1);
                vertices.extend(inside.into_iter().map(|(_, p)| p));
            }
            Emitter {
                vertices,
                ..face.clone()
            }
        })
        .collect()
}

/// The outline of a group's union, if it is one simple cycle: the directed
/// edges whose reverse no other face has, chained. An error if two faces
/// share an edge in the same direction (they overlap).
fn outline(faces: &[Emitter], file: &str) -> Result<Option<Vec<DVec3>>, SceneError> {
    let key = |v: DVec3| v.to_array().map(f64::to_bits);
    let mut directed: rustc_hash::FxHashMap<([u64; 3], [u64; 3]), usize> = Default::default();
    for face in faces {
        let n = face.vertices.len();
        for i in 0..n {
            let edge = (key(face.vertices[i]), key(face.vertices[(i + 1) % n]));
            if let Some(&line) = directed.get(&edge) {
                return Err(SceneError::light(
                    file,
                    "light",
                    format!(
                        "the emissive faces at lines {line} and {} overlap (they share an edge                          in the same direction); remove one",
                        face.line
                    ),
                ));
            }
            directed.insert(edge, face.line);
        }
    }
    let mut next: rustc_hash::FxHashMap<[u64; 3], DVec3> = Default::default();
    let mut start = None;
    for face in faces {
        let n = face.vertices.len();
        for i in 0..n {
            let (a, b) = (face.vertices[i], face.vertices[(i + 1) % n]);
            if directed.contains_key(&(key(b), key(a))) {
                continue;
            }
            if next.insert(key(a), b).is_some() {
                return Ok(None);
            }
            start.get_or_insert(a);
        }
    }
    let Some(start) = start else {
        return Ok(None);
    };
    let mut cycle = vec![start];
    let mut at = start;
    while let Some(&b) = next.get(&key(at)) {
        if b == start {
            break;
        }
        if cycle.len() > next.len() {
            return Ok(None);
        }
        cycle.push(b);
        at = b;
    }
    let closed = next.get(&key(at)) == Some(&start) && cycle.len() == next.len();
    Ok(closed.then_some(cycle))
}

/// Merge the emissive faces into one convex light: one radiance, one
/// orientation, one plane, and faces that tile their convex hull.
fn merge_light(emitters: &[Emitter], diameter: f64, file: &str) -> Result<Light, SceneError> {
    let radiance = common_radiance(emitters, file)?;
    if emitters.len() == 1 {
        return Ok(Light::new(emitters[0].vertices.clone(), radiance));
    }
    let lines: Vec<usize> = emitters.iter().map(|e| e.line).collect();
    let normal = common_orientation(emitters, file)?;
    let all: Vec<DVec3> = emitters
        .iter()
        .flat_map(|e| e.vertices.iter().copied())
        .collect();
    let plane = Plane::from_point_normal(vertex_centroid(&all), normal);
    let tolerance = Tolerance::for_diameter(diameter)
        .map_err(|e| SceneError::light(file, "light", e.to_string()))?;
    check_coplanar(emitters, &plane, &tolerance, &lines, file)?;
    let frame = Frame::new(vertex_centroid(&all), plane.normal, all[1] - all[0]);
    let faces_area = faces_area(emitters, &frame, &lines, file)?;
    let vertices = convex_union(&all, &frame, faces_area, &tolerance).ok_or_else(|| {
        SceneError::light(
            file,
            "light",
            format!(
                "the emissive faces ({}) do not form one convex polygon; give the light with --light",
                lines_list(&lines)
            ),
        )
    })?;
    Ok(Light::new(vertices, radiance))
}

/// The radiance every emissive face shares.
fn common_radiance(emitters: &[Emitter], file: &str) -> Result<f64, SceneError> {
    let radiance = emitters[0].radiance;
    match emitters.iter().find(|e| {
        (e.radiance - radiance).abs() > RELATIVE_EQUAL * radiance.abs().max(e.radiance.abs())
    }) {
        Some(other) => Err(SceneError::light(
            file,
            "light",
            format!(
                "the emissive faces have different radiances (mean Ke {radiance} at line {}, {} at line {}); \
                 one light has one radiance; give the light with --light",
                emitters[0].line, other.radiance, other.line
            ),
        )),
        None => Ok(radiance),
    }
}

/// The summed normal of faces that all face the way of the largest one.
fn common_orientation(emitters: &[Emitter], file: &str) -> Result<DVec3, SceneError> {
    let normals: Vec<DVec3> = emitters
        .iter()
        .map(|e| newell_normal(&e.vertices))
        .collect();
    let mut reference = 0;
    for (k, n) in normals.iter().enumerate() {
        if n.length() > normals[reference].length() {
            reference = k;
        }
    }
    for (e, n) in emitters.iter().zip(&normals) {
        if n.dot(normals[reference]).partial_cmp(&0.0) != Some(Ordering::Greater) {
            return Err(SceneError::light(
                file,
                "light",
                format!(
                    "the emissive face at line {} faces the other way from the emissive face at line {} \
                     (or has zero area); give the light with --light",
                    e.line, emitters[reference].line
                ),
            ));
        }
    }
    Ok(normals.iter().copied().sum())
}

/// Every vertex of every face within the planarity tolerance of `plane`.
fn check_coplanar(
    emitters: &[Emitter],
    plane: &Plane,
    tolerance: &Tolerance,
    lines: &[usize],
    file: &str,
) -> Result<(), SceneError> {
    for e in emitters {
        for v in &e.vertices {
            let d = plane.signed_distance(*v).abs();
            if d > tolerance.planarity {
                return Err(SceneError::light(
                    file,
                    "light",
                    format!(
                        "the emissive faces ({}) are not coplanar: a vertex of the face at line {} is {d:.3e} \
                         from their common plane (tolerance {:.1e}); give the light with --light",
                        lines_list(lines),
                        e.line,
                        tolerance.planarity
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// The summed area of the faces in `frame`, each of which must be positive.
fn faces_area(
    emitters: &[Emitter],
    frame: &Frame,
    lines: &[usize],
    file: &str,
) -> Result<f64, SceneError> {
    let mut sum = 0.0;
    for e in emitters {
        let local: Vec<DVec2> = e.vertices.iter().map(|&v| frame.to_local(v)).collect();
        let area = polygon2d::signed_area(&local);
        if area.partial_cmp(&0.0) != Some(Ordering::Greater) {
            return Err(SceneError::light(
                file,
                "light",
                format!(
                    "the emissive face at line {} has zero area in the plane of the emissive faces ({}); \
                     give the light with --light",
                    e.line,
                    lines_list(lines)
                ),
            ));
        }
        sum += area;
    }
    Ok(sum)
}

/// The convex hull of all the faces' vertices (welded duplicates dropped) if
/// the faces tile it: its area equals theirs.
fn convex_union(
    all: &[DVec3],
    frame: &Frame,
    faces_area: f64,
    tolerance: &Tolerance,
) -> Option<Vec<DVec3>> {
    let local: Vec<DVec2> = all.iter().map(|&v| frame.to_local(v)).collect();
    let hull = convex_hull(&local);
    if hull.len() < 3 {
        return None;
    }
    let hull_local: Vec<DVec2> = hull.iter().map(|&i| local[i]).collect();
    let hull_area = polygon2d::signed_area(&hull_local);
    let mismatch = (hull_area - faces_area).abs();
    if mismatch.is_nan() || mismatch > RELATIVE_EQUAL * hull_area {
        return None;
    }
    let mut vertices: Vec<DVec3> = hull.iter().map(|&i| all[i]).collect();
    vertices.dedup_by(|a, b| a.distance(*b) <= tolerance.weld);
    while vertices.len() > 3 && vertices[0].distance(vertices[vertices.len() - 1]) <= tolerance.weld
    {
        vertices.pop();
    }
    Some(vertices)
}

/// Lines of faces as `"lines 10, 14"` (at most ten listed).
fn lines_list(lines: &[usize]) -> String {
    let shown: Vec<String> = lines.iter().take(10).map(|l| l.to_string()).collect();
    let more = if lines.len() > 10 {
        format!(", ... ({} faces)", lines.len())
    } else {
        String::new()
    };
    let word = if lines.len() == 1 { "line" } else { "lines" };
    format!("{word} {}{more}", shown.join(", "))
}

/// Convex hull (counter-clockwise, collinear points dropped) as indices into `points`.
fn convex_hull(points: &[DVec2]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| {
        points[a]
            .x
            .total_cmp(&points[b].x)
            .then(points[a].y.total_cmp(&points[b].y))
    });
    order.dedup_by(|a, b| points[*a] == points[*b]);
    if order.len() < 3 {
        return order;
    }
    let chain = |sequence: &mut dyn Iterator<Item = usize>| {
        let mut hull: Vec<usize> = Vec::new();
        for i in sequence {
            while hull.len() >= 2
                && polygon2d::orient(
                    points[hull[hull.len() - 2]],
                    points[hull[hull.len() - 1]],
                    points[i],
                ) <= 0.0
            {
                hull.pop();
            }
            hull.push(i);
        }
        hull.pop();
        hull
    };
    let mut hull = chain(&mut order.iter().copied());
    hull.extend(chain(&mut order.iter().rev().copied()));
    hull
}
