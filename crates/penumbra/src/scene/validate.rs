//! Checks that turn a [`SceneDescription`] into data every later stage may trust.

use glam::{DVec2, DVec3};

use super::{LightGeometry, Polygon, SceneDescription, SceneError};
use crate::geometry::{
    newell_normal, polygon2d, vertex_centroid, Frame, Plane, Tolerance, MAX_COORDINATE,
};

/// Every coordinate of the light and the polygons finite and within
/// [`MAX_COORDINATE`]; the first offending vertex is named (light first).
pub(super) fn coordinates(desc: &SceneDescription, origin: &str) -> Result<(), SceneError> {
    let check = |vertices: &[DVec3]| -> Result<(), String> {
        for (k, v) in vertices.iter().enumerate() {
            if !v.is_finite() {
                return Err(format!("vertex {k} has a NaN or infinite coordinate"));
            }
            if let Some(axis) = (0..3).find(|&a| v[a].abs() > MAX_COORDINATE) {
                return Err(format!(
                    "vertex {k} has {} = {:e}, beyond the limit |coordinate| <= {MAX_COORDINATE:e}",
                    ["x", "y", "z"][axis],
                    v[axis]
                ));
            }
        }
        Ok(())
    };
    for (k, light) in desc.lights.iter().enumerate() {
        check(&light.vertices)
            .map_err(|p| SceneError::light(origin, &light_label(k, desc.lights.len()), p))?;
    }
    for (index, polygon) in desc.polygons.iter().enumerate() {
        check(&polygon.vertices).map_err(|problem| SceneError::Polygon {
            origin: origin.to_string(),
            polygon: describe(index, polygon),
            problem,
        })?;
    }
    Ok(())
}

/// Bounding box `(lo, hi)` of every vertex of the scene, `None` if it has none.
pub(super) fn bounds(desc: &SceneDescription) -> Option<(DVec3, DVec3)> {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    let all = desc
        .polygons
        .iter()
        .flat_map(|p| p.vertices.iter())
        .chain(desc.lights.iter().flat_map(|l| l.vertices.iter()));
    for v in all {
        lo = lo.min(*v);
        hi = hi.max(*v);
    }
    (lo.x <= hi.x).then_some((lo, hi))
}

/// The error of a scene without a light.
pub(super) fn no_light(origin: &str) -> SceneError {
    SceneError::light(
        origin,
        "light",
        "the scene has no light; give one (JSON \"light\" or \"lights\", an OBJ material with Ke, or --light)",
    )
}

/// How messages name emitter `k` of `count`: "light" alone, "light 2" among several.
pub(super) fn light_label(k: usize, count: usize) -> String {
    if count == 1 {
        "light".into()
    } else {
        format!("light {k}")
    }
}

/// `polygon 3`, with its name and its line in the file where known:
/// `polygon 3 ("lamp", line 17)`.
pub(super) fn describe(index: usize, polygon: &Polygon) -> String {
    match (&polygon.name, polygon.line) {
        (Some(n), Some(l)) => format!("polygon {index} (\"{n}\", line {l})"),
        (Some(n), None) => format!("polygon {index} (\"{n}\")"),
        (None, Some(l)) => format!("polygon {index} (line {l})"),
        (None, None) => format!("polygon {index}"),
    }
}

/// Remove consecutive duplicate vertices (within the weld tolerance), cyclically.
fn dedup_cyclic(vertices: &mut Vec<DVec3>, weld: f64) {
    vertices.dedup_by(|a, b| a.distance(*b) <= weld);
    while vertices.len() > 1 && vertices[0].distance(*vertices.last().unwrap()) <= weld {
        vertices.pop();
    }
}

/// What is wrong with a polygon, by what could be done about it
/// ([`super::repair`]).
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Problem {
    /// Fewer than three distinct vertices, or zero area: it can only be dropped.
    Degenerate(String),
    /// Farther from planar than the tolerance: it can be split into triangles.
    NonPlanar(String),
    /// A reflectance channel outside `[0, 1]`: it can be clamped.
    Reflectance(String),
    /// Anything else (self-intersecting): no repair.
    Other(String),
}

impl Problem {
    /// The message.
    pub(super) fn message(&self) -> &str {
        match self {
            Problem::Degenerate(m)
            | Problem::NonPlanar(m)
            | Problem::Reflectance(m)
            | Problem::Other(m) => m,
        }
    }
}

/// Shape checks common to polygons and the light (coordinates already checked
/// by [`coordinates`]): >= 3 distinct
/// vertices, non-zero area, planar, simple. Returns the unit normal.
fn check_shape(vertices: &mut Vec<DVec3>, tol: &Tolerance) -> Result<DVec3, String> {
    check_shape_typed(vertices, tol).map_err(|p| p.message().to_string())
}

fn check_shape_typed(vertices: &mut Vec<DVec3>, tol: &Tolerance) -> Result<DVec3, Problem> {
    dedup_cyclic(vertices, tol.weld);
    if vertices.len() < 3 {
        return Err(Problem::Degenerate(format!(
            "has {} distinct vertices; at least 3 are needed",
            vertices.len()
        )));
    }
    let newell = newell_normal(vertices);
    let extent = vertices
        .iter()
        .map(|v| v.distance(vertices[0]))
        .fold(0.0, f64::max);
    let area = 0.5 * newell.length();
    let zero_area = !(area > tol.weld * extent);
    // A zero net area is either collinear vertices or a figure-eight whose lobes
    // cancel: tell them apart with the widest triangle of the vertices.
    let normal = if zero_area {
        widest_triangle_normal(vertices, tol.weld)
    } else {
        Some(newell)
    };
    let Some(normal) = normal else {
        return Err(Problem::Degenerate(
            "has zero area (its vertices are collinear)".into(),
        ));
    };
    let plane = Plane::from_point_normal(vertex_centroid(vertices), normal);
    let (worst, dist) = vertices
        .iter()
        .enumerate()
        .map(|(k, v)| (k, plane.signed_distance(*v).abs()))
        .fold((0, 0.0), |acc, x| if x.1 > acc.1 { x } else { acc });
    if dist > tol.planarity {
        return Err(Problem::NonPlanar(format!(
            "is not planar: vertex {worst} is {dist:.3e} from the polygon's plane (tolerance {:.1e}); split it into planar pieces",
            tol.planarity
        )));
    }
    let frame = Frame::new(vertices[0], plane.normal, vertices[1] - vertices[0]);
    let local: Vec<DVec2> = vertices.iter().map(|&p| frame.to_local(p)).collect();
    if let Some((i, j)) = polygon2d::first_self_intersection(&local) {
        return Err(Problem::Other(format!(
            "is self-intersecting: edges {i} and {j} cross or overlap"
        )));
    }
    if let Some((k, j)) = vertex_on_other_edge(&local, tol.weld) {
        return Err(Problem::Other(format!(
            "touches itself: vertex {k} lies on edge {j} (within {:.1e})",
            tol.weld
        )));
    }
    Ok(plane.normal)
}

/// The first vertex lying within `weld` of an edge it does not end, and that
/// edge (in the polygon's frame). The exact test of
/// [`polygon2d::first_self_intersection`] sees coordinates rotated into that
/// frame, where a vertex snapped onto another edge lands a rounding error
/// off it; such a polygon is no simple polygon, and its triangulation covers
/// more than its area.
fn vertex_on_other_edge(local: &[DVec2], weld: f64) -> Option<(usize, usize)> {
    let n = local.len();
    (0..n).find_map(|k| {
        (0..n)
            .filter(|&j| j != k && (j + 1) % n != k)
            .find(|&j| {
                polygon2d::project_on_segment(local[k], local[j], local[(j + 1) % n]).1 <= weld
            })
            .map(|j| (k, j))
    })
}

/// Normal of the triangle of vertex 0, the vertex farthest from it, and the
/// vertex farthest from their line; `None` if all lie within `tol` of a line.
fn widest_triangle_normal(vertices: &[DVec3], tol: f64) -> Option<DVec3> {
    let a = vertices[0];
    let b = *vertices
        .iter()
        .max_by(|p, q| p.distance(a).total_cmp(&q.distance(a)))?;
    let axis = (b - a).normalize_or_zero();
    let off_line = |p: &DVec3| (*p - a).reject_from_normalized(axis).length();
    let c = *vertices
        .iter()
        .max_by(|p, q| off_line(p).total_cmp(&off_line(q)))?;
    (off_line(&c) > tol).then(|| (b - a).cross(c - a))
}

/// Validate a polygon in place (duplicate consecutive vertices are removed).
pub(super) fn polygon(polygon: &mut Polygon, tol: &Tolerance) -> Result<(), Problem> {
    let mut vertices = polygon.vertices.clone();
    check_shape_typed(&mut vertices, tol)?;
    if let Some(c) = polygon
        .reflectance
        .iter()
        .find(|c| !(0.0..=1.0).contains(*c))
    {
        let problem = format!("reflectance {c} is outside [0, 1]");
        return Err(if c.is_nan() {
            Problem::Other(problem)
        } else {
            Problem::Reflectance(problem)
        });
    }
    polygon.vertices = vertices;
    Ok(())
}

/// The error of polygon `index`'s problem.
pub(super) fn polygon_error(
    origin: &str,
    index: usize,
    polygon: &Polygon,
    problem: &Problem,
) -> SceneError {
    SceneError::Polygon {
        origin: origin.to_string(),
        polygon: describe(index, polygon),
        problem: problem.message().to_string(),
    }
}

/// Validate emitter `index` of `count`: a shape as above with positive
/// finite radiance; a convex emitter is one light, any other is split into
/// convex lights ([`crate::geometry::convex_split`]).
pub(super) fn emitter(
    light: &super::Light,
    index: usize,
    count: usize,
    tol: &Tolerance,
    origin: &str,
) -> Result<Vec<LightGeometry>, SceneError> {
    let label = light_label(index, count);
    let err = |problem: String| SceneError::light(origin, &label, problem);
    if light.vertices.is_empty() {
        return Err(no_light(origin));
    }
    if !(light.radiance.is_finite() && light.radiance > 0.0) {
        return Err(err(format!(
            "radiance must be positive and finite, got {}",
            light.radiance
        )));
    }
    let mut vertices = light.vertices.clone();
    let normal = check_shape(&mut vertices, tol).map_err(err)?;
    let frame = Frame::new(
        vertex_centroid(&vertices),
        normal,
        vertices[1] - vertices[0],
    );
    let mut local: Vec<DVec2> = vertices.iter().map(|&p| frame.to_local(p)).collect();
    // Collinear vertices add nothing but zero-angle labels: drop them.
    let mut outline = vec![false; vertices.len()];
    drop_collinear(&mut vertices, &mut local, &mut outline);
    let pieces = crate::geometry::convex_split::convex_pieces(&local);
    let n = vertices.len();
    Ok(pieces
        .into_iter()
        .map(|piece| {
            let m = piece.len();
            let mut split: Vec<bool> = (0..m)
                .map(|i| (piece[i] + 1) % n != piece[(i + 1) % m])
                .collect();
            let mut pv: Vec<DVec3> = piece.iter().map(|&i| vertices[i]).collect();
            let mut pl: Vec<DVec2> = piece.iter().map(|&i| local[i]).collect();
            drop_collinear(&mut pv, &mut pl, &mut split);
            convex_light(pv, &pl, split, &frame, normal, light.radiance, index)
        })
        .collect())
}

/// Remove vertices where the polygon goes straight on, if the two edges
/// they join agree in `flag` (the merged edge keeps it).
fn drop_collinear(vertices: &mut Vec<DVec3>, local: &mut Vec<DVec2>, flag: &mut Vec<bool>) {
    let mut k = 0;
    while k < vertices.len() && vertices.len() > 3 {
        let n = vertices.len();
        let before = (k + n - 1) % n;
        if flag[before] == flag[k]
            && polygon2d::orient(local[before], local[k], local[(k + 1) % n]) == 0.0
        {
            vertices.remove(k);
            local.remove(k);
            flag.remove(k);
            k = 0;
        } else {
            k += 1;
        }
    }
}

/// The light of one convex piece (`local`: its vertices in the emitter's frame).
fn convex_light(
    vertices: Vec<DVec3>,
    local: &[DVec2],
    split_edges: Vec<bool>,
    frame: &Frame,
    normal: DVec3,
    radiance: f64,
    emitter: usize,
) -> LightGeometry {
    let area = polygon2d::signed_area(local);
    let centroid = frame.to_world(area_centroid(local));
    let frame = Frame::new(
        vertex_centroid(&vertices),
        normal,
        vertices[1] - vertices[0],
    );
    LightGeometry {
        plane: Plane::from_point_normal(frame.origin, normal),
        centroid,
        frame,
        area,
        radiance,
        vertices,
        emitter,
        split_edges,
    }
}

fn area_centroid(points: &[DVec2]) -> DVec2 {
    let n = points.len();
    let (mut c, mut a) = (DVec2::ZERO, 0.0);
    for i in 0..n {
        let (p, q) = (points[i], points[(i + 1) % n]);
        let w = p.perp_dot(q);
        a += w;
        c += (p + q) * w;
    }
    c / (3.0 * a)
}
