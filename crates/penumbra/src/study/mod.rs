//! The empirical study of penumbral irradiance (paper Sec. III-B, Tables I
//! and II): how often irradiance is monotonic along mesh edges and along
//! diagonals of penumbral faces.
//!
//! The monotonicity test of a segment compares the signs of the directional
//! derivative of irradiance at its two endpoints, evaluated analytically from
//! the backprojection of the face the segment lies in (one-sided at the
//! endpoints, which lie on the face's boundary). It is monotonic iff the two
//! have the same sign; a zero derivative at an endpoint (below `ZERO` times
//! the gradient scale of the segment) is counted on its own and taken as
//! monotonic. The exhaustive variant samples the derivative at
//! [`EXHAUSTIVE_SAMPLES`] evenly spaced points and calls the segment
//! non-monotonic iff the sign changes anywhere.

pub mod paper;

use glam::{DVec2, DVec3};
use serde::Serialize;

use crate::backprojection::{BackprojectionType, FaceClass};
use crate::geometry::real::Dual3;
use crate::mesh::{ReceiverMesh, SceneMesh};
use crate::scene::Scene;

/// Derivative samples of the exhaustive test (the paper's 20).
pub const EXHAUSTIVE_SAMPLES: usize = 20;
/// Relative size below which a directional derivative counts as zero.
const ZERO: f64 = crate::geometry::tolerance::ZERO_DERIVATIVE;

/// Irradiance and its derivative along the unit direction of `a -> b`
/// (receiver frame) at `a + t (b - a)`, from face `f`'s backprojection.
pub fn along(scene: &Scene, m: &ReceiverMesh, f: usize, a: DVec2, b: DVec2, t: f64) -> (f64, f64) {
    let e: Dual3 = m.face_irradiance(scene, f, a + (b - a) * t);
    (e.v, derivative_along(m, e, b - a))
}

/// The derivative of irradiance `e` (value and gradient in the world frame)
/// along the unit direction of `d` (receiver frame): the gradient, once per
/// point, serves every segment through it.
pub fn derivative_along(m: &ReceiverMesh, e: Dual3, d: DVec2) -> f64 {
    let dir: DVec3 = (m.receiver.frame.u * d.x + m.receiver.frame.v * d.y).normalize_or_zero();
    e.d.dot(dir)
}

/// The endpoint test of Sec. III-B on the derivatives `da`, `db` along a
/// segment at its two ends: monotonic unless they have opposite signs. A
/// derivative within `ZERO_DERIVATIVE` of the larger one has no sign (it is
/// zero to rounding), so the segment then counts as monotonic.
///
/// ```
/// use penumbra::study::endpoints_monotonic;
/// assert!(endpoints_monotonic(1.0, 2.0));
/// assert!(!endpoints_monotonic(1.0, -2.0));
/// assert!(endpoints_monotonic(1e-15, -2.0));
/// ```
pub fn endpoints_monotonic(da: f64, db: f64) -> bool {
    let zero = ZERO * da.abs().max(db.abs());
    !(da.abs() > zero && db.abs() > zero && da * db < 0.0)
}

/// The verdicts on one segment.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct SegmentTest {
    /// Endpoint test: the derivatives at both ends have the same sign.
    pub monotonic: bool,
    /// A derivative at an endpoint is zero.
    pub zero: bool,
    /// Exhaustive test: no sign change among the samples.
    pub exhaustive_monotonic: bool,
}

/// Both monotonicity tests of the segment `a -> b` inside (or on) face `f`.
pub fn test_segment(scene: &Scene, m: &ReceiverMesh, f: usize, a: DVec2, b: DVec2) -> SegmentTest {
    let d: Vec<f64> = (0..EXHAUSTIVE_SAMPLES)
        .map(|k| {
            along(
                scene,
                m,
                f,
                a,
                b,
                k as f64 / (EXHAUSTIVE_SAMPLES - 1) as f64,
            )
            .1
        })
        .collect();
    let scale = d
        .iter()
        .fold(0.0f64, |s, x| s.max(x.abs()))
        .max(f64::MIN_POSITIVE);
    let sign = |x: f64| {
        if x.abs() <= ZERO * scale {
            0
        } else if x > 0.0 {
            1
        } else {
            -1
        }
    };
    let (s0, s1) = (sign(d[0]), sign(d[EXHAUSTIVE_SAMPLES - 1]));
    let signs: Vec<i32> = d.iter().map(|&x| sign(x)).filter(|&s| s != 0).collect();
    SegmentTest {
        monotonic: s0 * s1 >= 0,
        zero: s0 == 0 || s1 == 0,
        exhaustive_monotonic: signs.windows(2).all(|w| w[0] == w[1]),
    }
}

/// One row of Table I (edges) or Table II (diagonals).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Row {
    /// Segments tested (`e_p` or `d_p`).
    pub tested: f64,
    /// Non-monotonic by the endpoint test (`e_nm` or `d_nm`).
    pub non_monotonic: f64,
    /// Of those, next to (edges) a light face (`f_l`).
    pub light: f64,
    /// Of those, next to or inside a face with a disconnected backprojection (`f_d`).
    pub disconnected: f64,
    /// Of those, next to or inside a face with a concave backprojection (`f_conc`).
    pub concave: f64,
    /// Segments with a zero derivative at an endpoint.
    pub zero: f64,
    /// Segments where the endpoint and the exhaustive tests agree.
    pub agree: f64,
}

impl Row {
    /// `%NM`.
    pub fn percent_non_monotonic(&self) -> f64 {
        if self.tested > 0.0 {
            100.0 * self.non_monotonic / self.tested
        } else {
            0.0
        }
    }
    /// Share of segments where the endpoint test agrees with the exhaustive one.
    pub fn agreement(&self) -> f64 {
        if self.tested > 0.0 {
            self.agree / self.tested
        } else {
            1.0
        }
    }
    fn add(&mut self, o: &Row) {
        self.tested += o.tested;
        self.non_monotonic += o.non_monotonic;
        self.light += o.light;
        self.disconnected += o.disconnected;
        self.concave += o.concave;
        self.zero += o.zero;
        self.agree += o.agree;
    }
    /// The average of several rows.
    pub fn mean(rows: &[Row]) -> Row {
        let mut total = Row::default();
        for r in rows {
            total.add(r);
        }
        let n = rows.len().max(1) as f64;
        Row {
            tested: total.tested / n,
            non_monotonic: total.non_monotonic / n,
            light: total.light / n,
            disconnected: total.disconnected / n,
            concave: total.concave / n,
            zero: total.zero / n,
            agree: total.agree / n,
        }
    }
}

/// The study of one scene's mesh: Table I and Table II rows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Study {
    /// Mesh edges next to at least one penumbral face.
    pub edges: Row,
    /// Diagonals of penumbral faces.
    pub diagonals: Row,
}

impl Study {
    /// The average of several studies (the rows of the paper's tables average
    /// light positions).
    pub fn mean(studies: &[Study]) -> Study {
        let rows = |f: fn(&Study) -> Row| studies.iter().map(f).collect::<Vec<_>>();
        Study {
            edges: Row::mean(&rows(|s| s.edges)),
            diagonals: Row::mean(&rows(|s| s.diagonals)),
        }
    }
}

fn record(row: &mut Row, t: SegmentTest, category: Option<u8>) {
    row.tested += 1.0;
    row.zero += t.zero as u8 as f64;
    row.agree += (t.monotonic == t.exhaustive_monotonic) as u8 as f64;
    if !t.monotonic {
        row.non_monotonic += 1.0;
        match category {
            Some(0) => row.light += 1.0,
            Some(1) => row.disconnected += 1.0,
            Some(2) => row.concave += 1.0,
            _ => {}
        }
    }
}

/// The paper's priority for a non-monotonic segment: light, then
/// disconnected, then concave (0, 1, 2), over the faces it borders.
fn category(m: &ReceiverMesh, faces: &[usize]) -> Option<u8> {
    let has = |pred: &dyn Fn(usize) -> bool| faces.iter().any(|&f| pred(f));
    if has(&|f| m.faces[f].class == FaceClass::Light) {
        Some(0)
    } else if has(&|f| m.faces[f].backprojection_type == Some(BackprojectionType::Disconnected)) {
        Some(1)
    } else if has(&|f| m.faces[f].backprojection_type == Some(BackprojectionType::SimpleConcave)) {
        Some(2)
    } else {
        None
    }
}

/// Whether the open segment `a b` lies inside face `f` (crosses none of its
/// rings and its middle is inside).
fn inside_face(m: &ReceiverMesh, f: usize, a: DVec2, b: DVec2) -> bool {
    use crate::geometry::polygon2d::orient;
    for ring in &m.face_rings(f) {
        let n = ring.len();
        for i in 0..n {
            let (p, q) = (ring[i], ring[(i + 1) % n]);
            if p == a || p == b || q == a || q == b {
                continue;
            }
            let (o1, o2) = (orient(a, b, p), orient(a, b, q));
            let (o3, o4) = (orient(p, q, a), orient(p, q, b));
            if o1 * o2 <= 0.0 && o3 * o4 <= 0.0 {
                return false;
            }
        }
    }
    m.locate(0.5 * (a + b)) == Some(f)
}

/// Study one receiver's mesh.
pub fn study_receiver(scene: &Scene, m: &ReceiverMesh) -> Study {
    let mut s = Study::default();
    for e in &m.edges {
        let faces: Vec<usize> = e.faces.iter().flatten().map(|&f| f as usize).collect();
        let Some(&pen) = faces
            .iter()
            .find(|&&f| m.faces[f].class == FaceClass::Penumbra)
        else {
            continue;
        };
        let (a, b) = (m.nodes[e.nodes[0] as usize], m.nodes[e.nodes[1] as usize]);
        record(
            &mut s.edges,
            test_segment(scene, m, pen, a, b),
            category(m, &faces),
        );
    }
    // Mesh vertices are the nodes where edges of different traces meet; the
    // other ring points subdivide one curved (EEE) trace.
    let mut incident: Vec<Vec<usize>> = vec![Vec::new(); m.nodes.len()];
    for (k, e) in m.edges.iter().enumerate() {
        incident[e.nodes[0] as usize].push(k);
        incident[e.nodes[1] as usize].push(k);
    }
    let corner: std::collections::HashSet<(u64, u64)> = m
        .nodes
        .iter()
        .zip(&incident)
        .filter(|(_, inc)| match inc[..] {
            [a, b] => !m.edges[a]
                .events
                .iter()
                .any(|ev| m.edges[b].events.contains(ev)),
            _ => true,
        })
        .map(|(p, _)| (p.x.to_bits(), p.y.to_bits()))
        .collect();
    for (f, face) in m.faces.iter().enumerate() {
        if face.class != FaceClass::Penumbra {
            continue;
        }
        let ring: Vec<DVec2> = m
            .ring(&face.outer)
            .into_iter()
            .filter(|p| corner.contains(&(p.x.to_bits(), p.y.to_bits())))
            .collect();
        let ring = &ring;
        let n = ring.len();
        for i in 0..n {
            for j in (i + 2)..n {
                if i == 0 && j == n - 1 {
                    continue; // adjacent around the ring: the same mesh edge
                }
                let (a, b) = (ring[i], ring[j]);
                if inside_face(m, f, a, b) {
                    record(
                        &mut s.diagonals,
                        test_segment(scene, m, f, a, b),
                        category(m, &[f]),
                    );
                }
            }
        }
    }
    s
}

/// Study a whole scene's mesh (sums over receivers).
pub fn study_scene(scene: &Scene, mesh: &SceneMesh) -> Study {
    let mut total = Study::default();
    for m in &mesh.receivers {
        let s = study_receiver(scene, m);
        total.edges.add(&s.edges);
        total.diagonals.add(&s.diagonals);
    }
    total
}
