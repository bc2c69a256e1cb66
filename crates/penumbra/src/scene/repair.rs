//! What [`super::Scene::build_with`] does with polygons it could repair.
//!
//! Real models carry faces that renderers and modelling tools pass over: a
//! face with two distinct vertices, a sliver of zero area, a quad bent out
//! of its plane, a reflectance above one. [`Repair::Forgive`] drops,
//! splits or clamps them and says so in one warning line per kind, naming
//! the file's lines (or the polygons) of the first few; [`Repair::Strict`]
//! refuses them as errors.

use glam::{DVec2, DVec3};

use super::validate::{self, Problem};
use super::{Polygon, SceneError};
use crate::geometry::{newell_normal, vertex_centroid, Frame, Tolerance};

/// How [`super::Scene::build_with`] treats polygons it could repair.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Repair {
    /// Every invalid polygon is an error.
    Strict,
    /// Drop degenerate polygons (fewer than three distinct vertices, zero
    /// area), split non-planar ones into triangles, clamp reflectance into
    /// `[0, 1]`; every other problem is still an error.
    Forgive,
}

/// Which input polygons each repair touched (their descriptions).
#[derive(Default)]
struct Log {
    dropped: Vec<String>,
    split: Vec<String>,
    clamped: Vec<String>,
}

/// Validate every polygon, repairing what `repair` allows: the polygons
/// kept (in input order, a split polygon's triangles in its place) and the
/// warnings.
pub(super) fn polygons(
    polygons: Vec<Polygon>,
    tol: &Tolerance,
    origin: &str,
    repair: Repair,
) -> Result<(Vec<Polygon>, Vec<String>), SceneError> {
    let mut kept = Vec::with_capacity(polygons.len());
    let mut log = Log::default();
    for (index, polygon) in polygons.into_iter().enumerate() {
        let mut checked = polygon.clone();
        match validate::polygon(&mut checked, tol) {
            Ok(()) => kept.push(checked),
            Err(problem) if repair == Repair::Strict => {
                return Err(validate::polygon_error(origin, index, &polygon, &problem));
            }
            Err(_) => {
                let mut touched = Log::default();
                let fixed = fix(polygon.clone(), tol, &mut touched).map_err(|problem| {
                    validate::polygon_error(origin, index, &polygon, &problem)
                })?;
                let label = || where_(index, &polygon);
                for (flag, list) in [
                    (
                        !touched.dropped.is_empty() && fixed.is_empty(),
                        &mut log.dropped,
                    ),
                    (!touched.split.is_empty(), &mut log.split),
                    (!touched.clamped.is_empty(), &mut log.clamped),
                ] {
                    if flag {
                        list.push(label());
                    }
                }
                kept.extend(fixed);
            }
        }
    }
    Ok((kept, warnings(origin, &log)))
}

/// The polygon repaired as far as it can be: its valid pieces (none if it
/// is degenerate), or the problem no repair fixes.
fn fix(mut polygon: Polygon, tol: &Tolerance, log: &mut Log) -> Result<Vec<Polygon>, Problem> {
    match validate::polygon(&mut polygon, tol) {
        Ok(()) => Ok(vec![polygon]),
        Err(Problem::Degenerate(m)) => {
            log.dropped.push(m);
            Ok(Vec::new())
        }
        Err(Problem::Reflectance(m)) => {
            log.clamped.push(m);
            polygon.reflectance = polygon.reflectance.map(|c| c.clamp(0.0, 1.0));
            fix(polygon, tol, log)
        }
        Err(Problem::NonPlanar(m)) => {
            log.split.push(m);
            let mut pieces = Vec::new();
            for t in triangles(&polygon.vertices) {
                pieces.extend(fix(
                    Polygon {
                        vertices: t.to_vec(),
                        ..polygon.clone()
                    },
                    tol,
                    log,
                )?);
            }
            Ok(pieces)
        }
        Err(other) => Err(other),
    }
}

/// Triangles of a (non-planar) polygon: ear clipping of its vertices seen
/// along its Newell normal. Triangles are planar whatever the polygon.
fn triangles(vertices: &[DVec3]) -> Vec<[DVec3; 3]> {
    let normal = newell_normal(vertices);
    let frame = Frame::new(vertex_centroid(vertices), normal, vertices[1] - vertices[0]);
    let local: Vec<DVec2> = vertices.iter().map(|&v| frame.to_local(v)).collect();
    let mut indices: Vec<usize> = Vec::new();
    earcut::Earcut::new().earcut(local.iter().map(|p| [p.x, p.y]), &[], &mut indices);
    indices
        .chunks_exact(3)
        .map(|t| {
            // Keep the polygon's orientation (earcut may reverse it).
            let tri = [vertices[t[0]], vertices[t[1]], vertices[t[2]]];
            if newell_normal(&tri).dot(normal) < 0.0 {
                [tri[0], tri[2], tri[1]]
            } else {
                tri
            }
        })
        .collect()
}

/// `line 12` for a polygon from a file with lines, else `polygon 3`.
fn where_(index: usize, polygon: &Polygon) -> String {
    match polygon.line {
        Some(l) => format!("line {l}"),
        None => format!("polygon {index}"),
    }
}

/// Most polygons a warning names before it counts the rest.
const NAMED: usize = 5;

/// One warning line per kind of repair made.
fn warnings(origin: &str, log: &Log) -> Vec<String> {
    let list = |items: &[String]| {
        let mut text = items[..items.len().min(NAMED)].join(", ");
        if items.len() > NAMED {
            text.push_str(&format!(" and {} more", items.len() - NAMED));
        }
        text
    };
    // (polygons, what was done, to what, how).
    let kinds: [(&[String], &str, &str, &str); 3] = [
        (
            &log.dropped,
            "dropped",
            "degenerate polygon",
            " (fewer than three distinct vertices, or zero area)",
        ),
        (&log.split, "split", "non-planar polygon", " into triangles"),
        (
            &log.clamped,
            "clamped the reflectance of",
            "polygon",
            " into [0, 1]",
        ),
    ];
    kinds
        .iter()
        .filter(|(items, ..)| !items.is_empty())
        .map(|(items, verb, what, how)| {
            let n = items.len();
            let s = if n == 1 { "" } else { "s" };
            format!("{origin}: {verb} {n} {what}{s}{how}: {}", list(items))
        })
        .collect()
}
