//! The light of an OBJ scene, merged from its emissive faces.

use std::cmp::Ordering;

use glam::{DVec2, DVec3};

use crate::geometry::tolerance::RELATIVE_EQUAL;
use crate::geometry::{newell_normal, polygon2d, vertex_centroid, Frame, Plane, Tolerance};
use crate::scene::{Light, SceneError};

/// One emissive face: its vertices, OBJ line and radiance (mean of `Ke`).
pub(super) struct Emitter {
    /// Vertices in OBJ order.
    pub vertices: Vec<DVec3>,
    /// OBJ line of the face.
    pub line: usize,
    /// Mean of its material's `Ke`.
    pub radiance: f64,
}

/// Merge the emissive faces into one convex light: one radiance, one
/// orientation, one plane, and faces that tile their convex hull.
pub(super) fn merge_light(
    emitters: &[Emitter],
    diameter: f64,
    file: &str,
) -> Result<Light, SceneError> {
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
    let tolerance =
        Tolerance::for_diameter(diameter).map_err(|e| SceneError::light(file, e.to_string()))?;
    check_coplanar(emitters, &plane, &tolerance, &lines, file)?;
    let frame = Frame::new(vertex_centroid(&all), plane.normal, all[1] - all[0]);
    let faces_area = faces_area(emitters, &frame, &lines, file)?;
    let vertices = convex_union(&all, &frame, faces_area, &tolerance).ok_or_else(|| {
        SceneError::light(
            file,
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
