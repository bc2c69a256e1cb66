//! Mutators: deterministic functions of a seed that turn a scene into a nearby,
//! usually nastier, one.
//!
//! *Text* mutators edit the JSON bytes (flips, deletions, insertions, numbers
//! replaced by extremes) and mostly produce files the reader must refuse
//! cleanly. *Structural* mutators edit the parsed polygon list (snapping,
//! perturbing, duplicating, making coplanar or touching, moving into the
//! light's plane, translating far away, scaling) and are serialised back with
//! [`to_json`], so every mutant is a file a user could hand in.

use glam::{DQuat, DVec3};
use rand::{Rng, RngExt};
use serde_json::{json, Value};

use crate::scene::SceneDescription;

/// The JSON text of a scene description, one polygon per line. Numbers are
/// written so that they read back bitwise (non-finite ones become `null`,
/// which the reader refuses).
pub fn to_json(desc: &SceneDescription) -> String {
    let pts = |vs: &[DVec3]| -> Value { vs.iter().map(|v| json!([v.x, v.y, v.z])).collect() };
    let polygons: Vec<String> = desc
        .polygons
        .iter()
        .map(|p| {
            let mut o = serde_json::Map::new();
            o.insert("vertices".into(), pts(&p.vertices));
            if let Some(n) = &p.name {
                o.insert("name".into(), json!(n));
            }
            let [r, g, b] = p.reflectance;
            if r != 0.7 || g != 0.7 || b != 0.7 {
                o.insert(
                    "reflectance".into(),
                    if r == g && g == b {
                        json!(r)
                    } else {
                        json!([r, g, b])
                    },
                );
            }
            if let Some(k) = p.object {
                o.insert("object".into(), json!(k));
            }
            Value::Object(o).to_string()
        })
        .collect();
    let lights: Vec<Value> = desc
        .lights
        .iter()
        .map(|l| json!({"vertices": pts(&l.vertices), "radiance": l.radiance}))
        .collect();
    let (key, light) = match lights.as_slice() {
        [one] => ("light", one.clone()),
        _ => ("lights", Value::Array(lights)),
    };
    let mut out = format!(
        "{{\"name\": {},\n \"polygons\": [\n  {}\n ],\n \"{key}\": {}",
        json!(desc.name),
        polygons.join(",\n  "),
        light
    );
    if !desc.views.is_empty() {
        out.push_str(&format!(
            ",\n \"views\": {}",
            serde_json::to_string(&desc.views).unwrap_or_else(|_| "[]".into())
        ));
    }
    out.push_str("}\n");
    out
}

/// The structural mutators, by name (see [`mutate_scene`]).
pub const STRUCTURAL: [&str; 14] = [
    "snap-vertex",
    "perturb-vertex",
    "perturb-polygon",
    "duplicate-polygon",
    "coplanar-polygon",
    "overlapping-polygon",
    "touching-polygon",
    "into-light-plane",
    "vertex-in-light-plane",
    "translate-far",
    "scale",
    "rotate",
    "delete-polygon",
    "delete-vertex",
];

/// The text mutators, by name (see [`mutate_text`]).
pub const TEXTUAL: [&str; 5] = [
    "flip-byte",
    "delete-bytes",
    "insert-bytes",
    "extreme-number",
    "duplicate-bytes",
];

/// Extreme number spellings a text mutator may substitute.
pub const EXTREMES: [&str; 14] = [
    "0",
    "-0",
    "-0.0",
    "1e308",
    "-1e308",
    "1e-308",
    "5e-324",
    "-5e-324",
    "1e155",
    "-1e155",
    "1e400",
    "123456789012345678901234567890",
    "-9223372036854775809",
    "18446744073709551616",
];

/// Diagonal of the bounding box of the scene's finite vertices (1 if none).
pub fn scene_size(desc: &SceneDescription) -> f64 {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for v in desc
        .polygons
        .iter()
        .flat_map(|p| &p.vertices)
        .chain(desc.lights.iter().flat_map(|l| &l.vertices))
        .filter(|v| v.is_finite())
    {
        lo = lo.min(*v);
        hi = hi.max(*v);
    }
    let d = (hi - lo).length();
    if d.is_finite() && d > 0.0 {
        d
    } else {
        1.0
    }
}

/// `10^x` for `x` uniform in `[lo, hi]`: a scale spread evenly over decades.
fn log_uniform(r: &mut impl Rng, lo: f64, hi: f64) -> f64 {
    10f64.powf(r.random_range(lo..=hi))
}

fn random_unit(r: &mut impl Rng) -> DVec3 {
    super::seeds::random_unit(r)
}

fn newell(vs: &[DVec3]) -> DVec3 {
    crate::geometry::newell_normal(vs)
}

fn centroid(vs: &[DVec3]) -> DVec3 {
    vs.iter().copied().sum::<DVec3>() / vs.len().max(1) as f64
}

/// Every vertex of the scene (polygons then light) by mutable reference.
fn all_vertices(desc: &mut SceneDescription) -> impl Iterator<Item = &mut DVec3> {
    desc.polygons
        .iter_mut()
        .flat_map(|p| p.vertices.iter_mut())
        .chain(desc.lights.iter_mut().flat_map(|l| l.vertices.iter_mut()))
}

/// A random (polygon, vertex) pair, `None` without polygons or vertices.
fn pick_vertex(desc: &SceneDescription, r: &mut impl Rng) -> Option<(usize, usize)> {
    if desc.polygons.is_empty() {
        return None;
    }
    let p = r.random_range(0..desc.polygons.len());
    let n = desc.polygons[p].vertices.len();
    (n > 0).then(|| (p, r.random_range(0..n)))
}

/// Apply structural mutator `which` (an index into [`STRUCTURAL`], modulo its
/// length) to `desc`, drawing its parameters from `r`. Returns a short
/// description of what was done.
pub fn mutate_scene(desc: &mut SceneDescription, which: usize, r: &mut impl Rng) -> String {
    let name = STRUCTURAL[which % STRUCTURAL.len()];
    let size = scene_size(desc);
    let np = desc.polygons.len();
    let detail = match name {
        "snap-vertex" => snap_vertex(desc, r),
        "perturb-vertex" => perturb_vertex(desc, r, size),
        "perturb-polygon" => perturb_polygon(desc, r, size, np),
        "duplicate-polygon" if np > 0 => duplicate_polygon(desc, r, np),
        "coplanar-polygon" if np > 1 => coplanar_polygon(desc, r, np),
        "overlapping-polygon" if np > 0 => overlapping_polygon(desc, r, size, np),
        "touching-polygon" if np > 1 => touching_polygon(desc, r, np),
        "into-light-plane" if np > 0 => into_light_plane(desc, r, size, np),
        "vertex-in-light-plane" if np > 0 => vertex_in_light_plane(desc, r, size, np),
        "translate-far" => translate_far(desc, r, size),
        "scale" => scale(desc, r),
        "rotate" => rotate(desc, r),
        "delete-polygon" if np > 1 => delete_polygon(desc, r, np),
        "delete-vertex" => delete_vertex(desc, r),
        _ => return format!("{name} (not applicable)"),
    };
    match detail {
        Some(detail) => format!("{name}: {detail}"),
        None => name.into(),
    }
}

/// `snap-vertex`: A vertex moved onto a vertex of another polygon or of the light.
fn snap_vertex(desc: &mut SceneDescription, r: &mut impl Rng) -> Option<String> {
    let (p, v) = pick_vertex(desc, r)?;
    // Onto a vertex of another polygon or of the light.
    let others: Vec<DVec3> = desc
        .polygons
        .iter()
        .enumerate()
        .filter(|(k, _)| *k != p)
        .flat_map(|(_, q)| q.vertices.iter().copied())
        .chain(desc.lights.iter().flat_map(|l| l.vertices.iter().copied()))
        .collect();
    let target = others[r.random_range(0..others.len())];
    desc.polygons[p].vertices[v] = target;
    Some(format!("polygon {p} vertex {v} onto {target}"))
}

/// `perturb-vertex`: A vertex moved by `1e-15..1e-3` of the scene's size, in the polygon's plane half of the time.
fn perturb_vertex(desc: &mut SceneDescription, r: &mut impl Rng, size: f64) -> Option<String> {
    let (p, v) = pick_vertex(desc, r)?;
    let eps = log_uniform(r, -15.0, -3.0) * size;
    // In the polygon's plane half of the time (the polygon stays planar).
    let n = newell(&desc.polygons[p].vertices).normalize_or_zero();
    let mut d = random_unit(r);
    if r.random_bool(0.5) {
        d = d.reject_from(n).normalize_or(d);
    }
    desc.polygons[p].vertices[v] += d * eps;
    Some(format!("polygon {p} vertex {v} by {eps:.1e}"))
}

/// `perturb-polygon`: A polygon moved by `1e-15..1e-3` of the scene's size.
fn perturb_polygon(
    desc: &mut SceneDescription,
    r: &mut impl Rng,
    size: f64,
    np: usize,
) -> Option<String> {
    let p = r.random_range(0..np.max(1)).min(np.saturating_sub(1));
    let eps = log_uniform(r, -15.0, -3.0) * size;
    let d = random_unit(r) * eps;
    if let Some(poly) = desc.polygons.get_mut(p) {
        for v in &mut poly.vertices {
            *v += d;
        }
    }
    Some(format!("polygon {p} moved by {eps:.1e}"))
}

/// `duplicate-polygon`: A polygon present twice: exactly, with its vertices rotated, or reversed.
fn duplicate_polygon(desc: &mut SceneDescription, r: &mut impl Rng, np: usize) -> Option<String> {
    let p = r.random_range(0..np);
    let mut copy = desc.polygons[p].clone();
    let how = r.random_range(0..3);
    match how {
        1 => {
            let n = copy.vertices.len().max(1);
            let k = r.random_range(1..n.max(2));
            copy.vertices.rotate_left(k % n);
        }
        2 => copy.vertices.reverse(),
        _ => {}
    }
    desc.polygons.push(copy);
    Some(format!(
        "polygon {p} {}",
        ["exactly", "rotated", "reversed"][how as usize]
    ))
}

/// Project `vertices` along the unit normal `n` onto the plane through `c`
/// moved by `offset` along `n`.
fn flatten(vertices: &mut [DVec3], c: DVec3, n: DVec3, offset: f64) {
    for v in vertices {
        *v -= n * ((*v - c).dot(n) - offset);
    }
}

/// `coplanar-polygon`: One polygon projected into the plane of another.
fn coplanar_polygon(desc: &mut SceneDescription, r: &mut impl Rng, np: usize) -> Option<String> {
    // Polygon b projected onto polygon a's plane.
    let (a, b) = (r.random_range(0..np), r.random_range(0..np));
    let va = desc.polygons[a].vertices.clone();
    let n = newell(&va).normalize_or_zero();
    let c = centroid(&va);
    flatten(&mut desc.polygons[b].vertices, c, n, 0.0);
    Some(format!("polygon {b} into the plane of {a}"))
}

/// `overlapping-polygon`: A copy of a polygon shrunk and shifted within its own plane.
fn overlapping_polygon(
    desc: &mut SceneDescription,
    r: &mut impl Rng,
    size: f64,
    np: usize,
) -> Option<String> {
    let p = r.random_range(0..np);
    let mut copy = desc.polygons[p].clone();
    let c = centroid(&copy.vertices);
    let n = newell(&copy.vertices).normalize_or_zero();
    let s = r.random_range(0.2..1.2);
    let shift = random_unit(r).reject_from(n) * r.random_range(0.0..0.3) * size;
    for v in &mut copy.vertices {
        *v = c + (*v - c) * s + shift;
    }
    desc.polygons.push(copy);
    Some(format!("scaled {s:.2} copy of polygon {p} in its plane"))
}

/// `touching-polygon`: One polygon moved so that a vertex lands on a vertex, or an edge's midpoint, of another.
fn touching_polygon(desc: &mut SceneDescription, r: &mut impl Rng, np: usize) -> Option<String> {
    // Move polygon b so one of its vertices lands on a vertex, or on
    // an edge's midpoint, of polygon a.
    let (a, b) = (r.random_range(0..np), r.random_range(0..np));
    let va = &desc.polygons[a].vertices;
    let vb = &desc.polygons[b].vertices;
    if va.is_empty() || vb.is_empty() {
        return None;
    }
    let i = r.random_range(0..va.len());
    let target = if r.random_bool(0.5) {
        va[i]
    } else {
        0.5 * (va[i] + va[(i + 1) % va.len()])
    };
    let d = target - vb[r.random_range(0..vb.len())];
    for v in &mut desc.polygons[b].vertices {
        *v += d;
    }
    Some(format!("polygon {b} moved to touch {a}"))
}

/// `into-light-plane`: A polygon flattened into the light's plane, exactly or within rounding.
fn into_light_plane(
    desc: &mut SceneDescription,
    r: &mut impl Rng,
    size: f64,
    np: usize,
) -> Option<String> {
    let p = r.random_range(0..np);
    let (c, n) = random_light_plane(desc, r)?;
    let off = [0.0, 1e-16, 1e-13, 1e-10][r.random_range(0..4)] * size;
    flatten(&mut desc.polygons[p].vertices, c, n, off);
    Some(format!(
        "polygon {p} into the light's plane (offset {off:.0e})"
    ))
}

/// `vertex-in-light-plane`: A polygon translated so that one vertex lies in the light's plane.
fn vertex_in_light_plane(
    desc: &mut SceneDescription,
    r: &mut impl Rng,
    size: f64,
    np: usize,
) -> Option<String> {
    let p = r.random_range(0..np);
    let (c, n) = random_light_plane(desc, r)?;
    let vs = &desc.polygons[p].vertices;
    if vs.is_empty() {
        return None;
    }
    let k = r.random_range(0..vs.len());
    let off = [0.0, 1e-15, -1e-15, 1e-12][r.random_range(0..4)] * size;
    let d = n * (off - (vs[k] - c).dot(n));
    for v in &mut desc.polygons[p].vertices {
        *v += d;
    }
    Some(format!("polygon {p} vertex {k} in the light's plane"))
}

/// `translate-far`: The scene translated by `1e3..1e8` times its size.
fn translate_far(desc: &mut SceneDescription, r: &mut impl Rng, size: f64) -> Option<String> {
    let d = random_unit(r) * log_uniform(r, 3.0, 8.0) * size;
    for v in all_vertices(desc) {
        *v += d;
    }
    for view in &mut desc.views {
        view.eye += d;
        view.target += d;
    }
    Some(format!("scene translated by {:.1e}", d.length()))
}

/// `scale`: The scene scaled by `1e-6..1e6`.
fn scale(desc: &mut SceneDescription, r: &mut impl Rng) -> Option<String> {
    let s = log_uniform(r, -6.0, 6.0);
    for v in all_vertices(desc) {
        *v *= s;
    }
    Some(format!("scene scaled by {s:.1e}"))
}

/// `rotate`: The scene rotated about a random axis.
fn rotate(desc: &mut SceneDescription, r: &mut impl Rng) -> Option<String> {
    let q = DQuat::from_axis_angle(random_unit(r), r.random_range(0.0..6.3));
    for v in all_vertices(desc) {
        *v = q * *v;
    }
    Some("scene rotated".into())
}

/// `delete-polygon`: A polygon deleted.
fn delete_polygon(desc: &mut SceneDescription, r: &mut impl Rng, np: usize) -> Option<String> {
    let p = r.random_range(0..np);
    desc.polygons.remove(p);
    Some(format!("polygon {p} deleted"))
}

/// `delete-vertex`: A vertex deleted.
fn delete_vertex(desc: &mut SceneDescription, r: &mut impl Rng) -> Option<String> {
    let (p, v) = pick_vertex(desc, r)?;
    desc.polygons[p].vertices.remove(v);
    Some(format!("polygon {p} vertex {v} deleted"))
}

/// A point of the plane of a light picked at random, and the plane's unit
/// normal (`y` for a degenerate light), if the scene has a light.
fn random_light_plane(desc: &SceneDescription, r: &mut impl Rng) -> Option<(DVec3, DVec3)> {
    let light = desc
        .lights
        .get(r.random_range(0..desc.lights.len().max(1)))?;
    Some((
        centroid(&light.vertices),
        newell(&light.vertices).normalize_or(DVec3::Y),
    ))
}

/// Byte ranges of the number tokens in JSON text.
fn number_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let c = text[i];
        let starts = c == b'-' || c.is_ascii_digit();
        let after_word = i > 0 && (text[i - 1].is_ascii_alphanumeric() || text[i - 1] == b'.');
        if starts && !after_word {
            let j = i
                + 1
                + text[i + 1..]
                    .iter()
                    .take_while(|b| b.is_ascii_digit() || b"+-.eE".contains(b))
                    .count();
            out.push((i, j));
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

/// Apply text mutator `which` (an index into [`TEXTUAL`], modulo its length).
/// The result is valid UTF-8 (bytes outside ASCII are replaced).
pub fn mutate_text(text: &str, which: usize, r: &mut impl Rng) -> (String, String) {
    let name = TEXTUAL[which % TEXTUAL.len()];
    let mut b = text.as_bytes().to_vec();
    if b.is_empty() {
        return (String::new(), name.into());
    }
    let at = r.random_range(0..b.len());
    let detail = match name {
        "flip-byte" => {
            let bit = r.random_range(0..7);
            b[at] ^= 1 << bit;
            format!("bit {bit} of byte {at}")
        }
        "delete-bytes" => {
            let n = r.random_range(1..=8).min(b.len() - at);
            b.drain(at..at + n);
            format!("{n} bytes at {at}")
        }
        "insert-bytes" => {
            const ALPHABET: &[u8] = b"[]{},:-+.0123456789eE\" nul";
            let n = r.random_range(1..=4);
            for k in 0..n {
                b.insert(at + k, ALPHABET[r.random_range(0..ALPHABET.len())]);
            }
            format!("{n} bytes at {at}")
        }
        "extreme-number" => {
            let spans = number_spans(&b);
            if spans.is_empty() {
                return (text.into(), name.into());
            }
            let (i, j) = spans[r.random_range(0..spans.len())];
            let x = EXTREMES[r.random_range(0..EXTREMES.len())];
            b.splice(i..j, x.bytes());
            format!("number at {i} -> {x}")
        }
        _ => {
            let n = r.random_range(1..=16).min(b.len() - at);
            let span: Vec<u8> = b[at..at + n].to_vec();
            let to = r.random_range(0..=b.len());
            b.splice(to..to, span);
            format!("{n} bytes from {at} to {to}")
        }
    };
    (
        String::from_utf8_lossy(&b).into_owned(),
        format!("{name}: {detail}"),
    )
}

/// Replace every number of the scene by an extreme value with probability
/// `p` each (structural: the result is re-serialised). Extremes are chosen
/// from 0, -0, ±1e308, ±1e-308, 5e-324, ±1e155.
pub fn extreme_coordinates(desc: &mut SceneDescription, p: f64, r: &mut impl Rng) -> usize {
    const X: [f64; 9] = [
        0.0, -0.0, 1e308, -1e308, 1e-308, 5e-324, 1e155, -1e155, 1e-155,
    ];
    let mut n = 0;
    for v in all_vertices(desc) {
        for k in 0..3 {
            if r.random_bool(p) {
                v[k] = X[r.random_range(0..X.len())];
                n += 1;
            }
        }
    }
    n
}
