//! Structured sampling of unoccluded irradiance (paper Sec. IV after [11],
//! Sec. II-A, Fig. 10(a)): the maximum, the inflection points along the
//! frame's axes through it, and the subdivision lines, checked against
//! oracles that share nothing with `interpolation::structured` but the
//! irradiance value (`irradiance::unoccluded`):
//!
//! * the maximum against a brute-force search of the closed polygon (a grid,
//!   boundary samples and zooming grids), refined locally by Newton's method
//!   on finite differences of the value to 1e-6 of the receiver size; the
//!   gradient (forward-mode `Dual3`) vanishes at an interior maximum;
//! * every inflection point has finite-difference second derivatives of
//!   opposite signs at +-1e-4 receiver sizes, and a dense scan of the axis
//!   finds no other sign change;
//! * the lines are sorted and inside the receiver's bounding box.
//!
//! Receiver size: the larger side of the receiver's bounding box in its frame.

mod common;

use common::{scene_of, square_light};
use glam::{DMat2, DVec2, DVec3};
use penumbra::events::Receiver;
use penumbra::geometry::polygon2d::{distance_to_boundary, project_on_segment, winding_number};
use penumbra::interpolation::structured::{
    refined_structured_sampling, structured_sampling, StructuredSampling, UnoccludedField,
};
use penumbra::irradiance::{self, lambert, real::point_variable, real::V3};
use penumbra::scene::{builtin, Light, Polygon, Scene};
use rayon::prelude::*;

/// Precision asked of the maximum, in receiver sizes.
const MAX_PRECISION: f64 = 1e-6;
/// Offset of the sign checks on either side of an inflection point.
const SIDE: f64 = 1e-4;
/// Samples per receiver size of the dense scan of an axis.
const SCAN_PER_SIZE: usize = 4000;
/// Spacing, in receiver sizes, of the values whose second differences
/// measure their rounding (the function is linear at that scale).
const ROUNDING_PROBE: f64 = 1e-7;

/// The independent view of one receiver: values only, through the library's
/// from-point `irradiance::unoccluded`.
struct Oracle<'a> {
    scene: &'a Scene,
    r: &'a Receiver,
    size: f64,
    /// Step of the finite-difference second derivatives (`fd_step`).
    fd: f64,
    name: String,
}

impl<'a> Oracle<'a> {
    fn new(scene: &'a Scene, r: &'a Receiver, name: String) -> Self {
        let (lo, hi) = bbox(&r.local);
        let size = (hi - lo).max_element();
        Oracle {
            scene,
            r,
            size,
            fd: fd_step(scene, r, size),
            name,
        }
    }

    fn value(&self, p: DVec2) -> f64 {
        irradiance::unoccluded(self.scene, &self.r.query(p))
    }

    /// The rounding of the values near `p`: the largest second difference
    /// of values `ROUNDING_PROBE` sizes apart (where the function itself
    /// is linear to far below rounding), over a few directions and points.
    fn rounding(&self, p: DVec2) -> f64 {
        let h = ROUNDING_PROBE * self.size;
        (0..16)
            .map(|k| {
                let a = k as f64 * 0.4;
                let (e, q) = (
                    DVec2::from_angle(a),
                    p + DVec2::from_angle(2.0 * a) * (3.0 * h),
                );
                (self.value(q + e * h) - 2.0 * self.value(q) + self.value(q - e * h)).abs()
            })
            .fold(f64::MIN_POSITIVE, f64::max)
    }

    fn lit(&self, p: DVec2) -> bool {
        self.scene
            .light()
            .plane
            .signed_distance(self.r.frame.to_world(p))
            > 0.0
    }

    /// Inside the closed polygon (its boundary within 1e-9 sizes).
    fn inside(&self, p: DVec2) -> bool {
        winding_number(&self.r.local, p) != 0
            || distance_to_boundary(&self.r.local, p) <= 1e-9 * self.size
    }

    /// `p` if inside the closed polygon, else its nearest boundary point.
    fn project(&self, p: DVec2) -> DVec2 {
        if winding_number(&self.r.local, p) != 0 {
            return p;
        }
        let poly = &self.r.local;
        (0..poly.len())
            .map(|i| {
                let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
                let (t, d) = project_on_segment(p, a, b);
                (a.lerp(b, t), d)
            })
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap()
            .0
    }

    /// Brute force: the best of a 64 x 64 grid and 256 samples per edge,
    /// then grids of 9 x 9 points (projected into the polygon) zooming in by
    /// 3 to 1e-10 sizes.
    fn brute_max(&self) -> (DVec2, f64) {
        let (lo, hi) = bbox(&self.r.local);
        let n = 64;
        let mut cands: Vec<DVec2> = (0..n * n)
            .map(|k| {
                lo + (hi - lo) * DVec2::new((k % n) as f64 + 0.5, (k / n) as f64 + 0.5) / n as f64
            })
            .filter(|&p| winding_number(&self.r.local, p) != 0)
            .collect();
        let poly = &self.r.local;
        for i in 0..poly.len() {
            let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
            cands.extend((0..=256).map(|k| a.lerp(b, k as f64 / 256.0)));
        }
        let mut best = self.best_of(cands);
        let mut h = self.size / n as f64;
        while h > 1e-10 * self.size {
            let c = best.0;
            let local = (0..81).map(|k| {
                self.project(c + DVec2::new((k % 9) as f64 - 4.0, (k / 9) as f64 - 4.0) * h)
            });
            let b = self.best_of(local.chain([c]).collect());
            if b.1 >= best.1 {
                best = b;
            }
            h /= 3.0;
        }
        best
    }

    fn best_of(&self, points: Vec<DVec2>) -> (DVec2, f64) {
        points
            .into_iter()
            .map(|p| (p, self.value(p)))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap()
    }

    /// Central difference of the value along `e` with step `h`, extrapolated
    /// (Richardson) to fourth order.
    fn slope(&self, p: DVec2, e: DVec2, h: f64) -> f64 {
        let d = |h: f64| (self.value(p + e * h) - self.value(p - e * h)) / (2.0 * h);
        (4.0 * d(0.5 * h) - d(h)) / 3.0
    }

    /// Finite-difference second derivative of the value along unit `e`
    /// (central, step `h`).
    fn second(&self, p: DVec2, e: DVec2, h: f64) -> f64 {
        (self.value(p + e * h) - 2.0 * self.value(p) + self.value(p - e * h)) / (h * h)
    }

    /// The second derivative along unit `e` extrapolated (Richardson) from
    /// central differences of steps `h` and `h / 2`: fourth order.
    fn second_fine(&self, p: DVec2, e: DVec2, h: f64) -> f64 {
        (4.0 * self.second(p, e, 0.5 * h) - self.second(p, e, h)) / 3.0
    }

    /// Refine an interior brute-force maximum: Newton's method on the
    /// finite-difference gradient of the value (exact to rounding over
    /// `1e-3` sizes), where values alone cannot resolve a flat top.
    fn refine_interior(&self, mut p: DVec2) -> DVec2 {
        let h = 1e-3 * self.size;
        for _ in 0..8 {
            let g = DVec2::new(self.slope(p, DVec2::X, h), self.slope(p, DVec2::Y, h));
            let d = 0.5f64.sqrt();
            let (xx, yy) = (self.second(p, DVec2::X, h), self.second(p, DVec2::Y, h));
            let diag = self.second(p, DVec2::new(d, d), h);
            let xy = diag - 0.5 * (xx + yy);
            let hess = DMat2::from_cols(DVec2::new(xx, xy), DVec2::new(xy, yy));
            p -= hess.inverse() * g;
        }
        p
    }

    /// Refine a brute-force maximum on the boundary: on its edge, the zero
    /// of the finite-difference derivative along the edge (or the edge's end).
    fn refine_boundary(&self, p: DVec2) -> DVec2 {
        let poly = &self.r.local;
        let i = (0..poly.len())
            .min_by(|&i, &j| {
                let d = |k: usize| project_on_segment(p, poly[k], poly[(k + 1) % poly.len()]).1;
                d(i).total_cmp(&d(j))
            })
            .unwrap();
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        let (len, e) = ((b - a).length(), (b - a).normalize());
        let h = 1e-3 * self.size;
        let mut t = project_on_segment(p, a, b).0 * len;
        for _ in 0..8 {
            let x = a + e * t;
            let s = self.slope(x, e, h);
            let c = self.second(x, e, h);
            if c.is_nan() || c >= 0.0 {
                break;
            }
            t = (t - s / c).clamp(0.0, len);
        }
        a + e * t
    }
}

/// The step of the finite-difference second derivatives on a receiver:
/// 1/100 of the distance `d` from the light's centroid to the nearest
/// point of a grid over the receiver (the scale irradiance varies on), at
/// most 1/5 of the receiver. Their Richardson extrapolation from steps `h`
/// and `h / 2` is then exact to far below the second derivative at the
/// `SIDE` offsets, and the step long enough for the rounding of the values
/// not to drown it (a small receiver far from the light varies little over
/// 1e-4 of its size).
fn fd_step(scene: &Scene, r: &Receiver, size: f64) -> f64 {
    let (lo, hi) = bbox(&r.local);
    let c = scene.light().centroid;
    let d = (0..81)
        .map(|k| lo + (hi - lo) * DVec2::new((k % 9) as f64, (k / 9) as f64) / 8.0)
        .chain(r.local.iter().copied())
        .map(|p| r.frame.to_world(p).distance(c))
        .fold(f64::INFINITY, f64::min);
    (0.01 * d).min(0.2 * size)
}

fn bbox(poly: &[DVec2]) -> (DVec2, DVec2) {
    poly.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    )
}

/// The gradient of the unoccluded irradiance in the frame by forward-mode
/// `Dual3` through `irradiance::lambert` (not the second-order duals of the
/// code under test).
fn dual_gradient(o: &Oracle, p: DVec2) -> DVec2 {
    let src = o.r.source.as_ref().unwrap();
    let x = point_variable(o.r.frame.to_world(p));
    let dirs: Vec<V3<_>> = src.vertices.iter().map(|&w| V3::constant(w) - x).collect();
    let e = lambert(&[dirs], o.r.plane.normal, o.scene.light().radiance);
    DVec2::new(e.d.dot(o.r.frame.u), e.d.dot(o.r.frame.v))
}

/// The maximum against the refined brute force; returns whether the brute
/// force has it on the boundary.
fn check_maximum(o: &Oracle, s: &StructuredSampling) -> bool {
    let what = &o.name;
    let (bp, bv) = o.brute_max();
    assert!(
        s.max_value >= bv - 1e-12 * bv,
        "{what}: brute force finds {bv} at {bp}, above the maximum {} at {}",
        s.max_value,
        s.maximum
    );
    assert!(
        o.inside(s.maximum),
        "{what}: maximum {} off the receiver",
        s.maximum
    );
    let on_boundary = distance_to_boundary(&o.r.local, bp) <= 1e-9 * o.size;
    let refined = if on_boundary {
        o.refine_boundary(bp)
    } else {
        o.refine_interior(bp)
    };
    assert!(
        refined.distance(bp) <= 1e-3 * o.size,
        "{what}: refinement of the brute force ran from {bp} to {refined}"
    );
    assert_eq!(
        s.interior_maximum, !on_boundary,
        "{what}: maximum {} (interior {}), brute force {bp} (on the boundary {on_boundary})",
        s.maximum, s.interior_maximum
    );
    let err = s.maximum.distance(refined) / o.size;
    assert!(
        err <= MAX_PRECISION,
        "{what}: maximum {} vs refined brute force {refined}: {err:e} sizes",
        s.maximum
    );
    if s.interior_maximum {
        let g = dual_gradient(o, s.maximum).length() * o.size / s.max_value;
        assert!(g <= 1e-8, "{what}: relative gradient {g:e} at the maximum");
        assert!(
            distance_to_boundary(&o.r.local, s.maximum) > 0.0
                && winding_number(&o.r.local, s.maximum) != 0,
            "{what}: interior maximum {} not inside",
            s.maximum
        );
    } else {
        assert!(
            distance_to_boundary(&o.r.local, s.maximum) <= 1e-9 * o.size,
            "{what}: boundary maximum {} is off the boundary",
            s.maximum
        );
    }
    on_boundary
}

/// The smallest extrapolated second derivative (`Oracle::second_fine`, step
/// `h`) that has a sign near `p`: four times what the rounding of the
/// values, measured there, can make of it (the weights of the
/// extrapolation's values sum to 68/3 over `h^2`).
fn noise(o: &Oracle, p: DVec2, h: f64) -> f64 {
    4.0 * o.rounding(p) * (68.0 / 3.0) / (h * h)
}

/// Check the inflection points of one axis (`dir` = X or Y): each has
/// finite-difference second derivatives of opposite signs at +-`SIDE` sizes,
/// and a dense scan of the axis inside the receiver (lit stencils only)
/// finds exactly these sign changes.
fn check_axis(o: &Oracle, s: &StructuredSampling, dir: DVec2, inflections: &[f64]) {
    let what = format!("{} along {dir}", o.name);
    let m = s.maximum;
    let at = |c: f64| m + dir * (c - m.dot(dir));
    for &c in inflections {
        let p = at(c);
        assert!(o.inside(p), "{what}: inflection {c} off the receiver");
        let (pa, pb) = (p - dir * (SIDE * o.size), p + dir * (SIDE * o.size));
        let (sa, sb) = (o.second_fine(pa, dir, o.fd), o.second_fine(pb, dir, o.fd));
        let tiny = noise(o, p, o.fd);
        assert!(
            sa.abs() > tiny && sb.abs() > tiny && (sa > 0.0) != (sb > 0.0),
            "{what}: at inflection {c}, second derivatives {sa:e} and {sb:e} (noise {tiny:e})"
        );
    }
    let changes = scan_sign_changes(o, m, dir);
    let slack = 1e-5 * o.size;
    assert_eq!(
        changes.len(),
        inflections.len(),
        "{what}: the dense scan finds sign changes in {changes:?}, the code {inflections:?}"
    );
    for (&(a, b), &c) in changes.iter().zip(inflections) {
        assert!(
            c >= a - slack && c <= b + slack,
            "{what}: inflection {c} is not in the scan's bracket [{a}, {b}]"
        );
    }
}

/// The dense scan of the line through `m` along `dir`: samples every
/// 1/`SCAN_PER_SIZE` sizes, the extrapolated second derivative at each
/// inside one from values `w` and `2 w` samples away (`2 w` samples about
/// the oracle's step), and the brackets (as that coordinate) between
/// consecutive inside samples where its sign changes.
fn scan_sign_changes(o: &Oracle, m: DVec2, dir: DVec2) -> Vec<(f64, f64)> {
    let step = o.size / SCAN_PER_SIZE as f64;
    let w = ((0.5 * o.fd / step).round() as usize).max(1);
    let h = 2.0 * w as f64 * step;
    let (lo, hi) = bbox(&o.r.local);
    let reach = (hi - lo).length() + h;
    let n = (2.0 * reach / step).ceil() as usize;
    let offset = |k: usize| m.dot(dir) - reach + k as f64 * step;
    let at = |c: f64| m + dir * (c - m.dot(dir));
    let inside: Vec<bool> = (0..=n).map(|k| o.inside(at(offset(k)))).collect();
    // Values only where a stencil of an inside sample needs them.
    let needed = |k: usize| (k.saturating_sub(2 * w)..=(k + 2 * w).min(n)).any(|j| inside[j]);
    let values: Vec<Option<f64>> = (0..=n)
        .map(|k| {
            let p = at(offset(k));
            (needed(k) && o.lit(p)).then(|| o.value(p))
        })
        .collect();
    let scan_noise = noise(o, m, h);
    let mut changes = Vec::new();
    let mut last: Option<(usize, f64)> = None;
    for (i, &is_inside) in inside.iter().enumerate().take(n - 2 * w + 1).skip(2 * w) {
        let stencil = [i - 2 * w, i - w, i, i + w, i + 2 * w].map(|k| values[k]);
        let (true, [Some(a2), Some(a1), Some(c), Some(b1), Some(b2)]) = (is_inside, stencil) else {
            last = None;
            continue;
        };
        let d2 = |a: f64, b: f64, d: f64| (a - 2.0 * c + b) / (d * d);
        let second = (4.0 * d2(a1, b1, 0.5 * h) - d2(a2, b2, h)) / 3.0;
        if second.abs() <= scan_noise {
            continue;
        }
        if let Some((kp, sp)) = last {
            if (sp > 0.0) != (second > 0.0) {
                changes.push((offset(kp), offset(i)));
            }
        }
        last = Some((i, second));
    }
    changes
}

/// The lines: sorted, through the maximum and the inflection points, inside
/// the bounding box; their clipped segments inside the closed polygon.
fn check_lines(o: &Oracle, s: &StructuredSampling) {
    let what = &o.name;
    let (lo, hi) = bbox(&o.r.local);
    let pad = 1e-9 * o.size;
    for (lines, through, inflections, lo, hi) in [
        (&s.u_lines, s.maximum.x, &s.u_inflections, lo.x, hi.x),
        (&s.v_lines, s.maximum.y, &s.v_inflections, lo.y, hi.y),
    ] {
        assert!(
            lines.windows(2).all(|w| w[0] < w[1]),
            "{what}: unsorted {lines:?}"
        );
        assert!(
            inflections.windows(2).all(|w| w[0] < w[1]),
            "{what}: unsorted {inflections:?}"
        );
        assert!(
            lines.contains(&through),
            "{what}: {lines:?} misses the maximum"
        );
        assert_eq!(lines.len(), inflections.len() + 1, "{what}: {lines:?}");
        assert!(
            inflections.iter().all(|c| lines.contains(c)),
            "{what}: {lines:?}"
        );
        assert!(
            lines.iter().all(|&c| c >= lo - pad && c <= hi + pad),
            "{what}: {lines:?} leave [{lo}, {hi}]"
        );
    }
    let segments = s.segments(o.r);
    for &(a, b) in &segments {
        for t in [0.0, 0.25, 0.5, 0.75, 1.0] {
            assert!(
                o.inside(a.lerp(b, t)),
                "{what}: segment {a}-{b} leaves the receiver"
            );
        }
        let vertical = a.x == b.x && s.u_lines.contains(&a.x);
        let horizontal = a.y == b.y && s.v_lines.contains(&a.y);
        assert!(
            vertical || horizontal,
            "{what}: segment {a}-{b} is on no line"
        );
    }
    // Each line's segments cover what of it is inside, measured by sampling.
    let lines = s.u_lines.iter().map(|&u| (DVec2::new(u, 0.0), DVec2::Y));
    let lines = lines.chain(s.v_lines.iter().map(|&v| (DVec2::new(0.0, v), DVec2::X)));
    for (origin, dir) in lines {
        let (covered, error) = inside_length(o, origin, dir);
        let on_line = |p: DVec2| (p - origin).perp_dot(dir) == 0.0;
        let clipped: f64 = segments
            .iter()
            .filter(|&&(a, b)| on_line(a) && on_line(b))
            .map(|&(a, b)| a.distance(b))
            .sum();
        assert!(
            (clipped - covered).abs() <= error,
            "{what}: the segments of line {origin} + t {dir} cover {clipped}, the receiver {covered}"
        );
    }
}

/// The length of the line `origin + t dir` inside the closed polygon, by
/// sampling, with its error bound (a step per crossing of the boundary).
fn inside_length(o: &Oracle, origin: DVec2, dir: DVec2) -> (f64, f64) {
    let (lo, hi) = bbox(&o.r.local);
    let reach = (hi - lo).length() + (origin - 0.5 * (lo + hi)).length();
    let step = o.size / SCAN_PER_SIZE as f64;
    let n = (2.0 * reach / step).ceil() as usize;
    let centre = origin + dir * dir.dot(0.5 * (lo + hi) - origin);
    let inside: Vec<bool> = (0..=n)
        .map(|k| o.inside(centre + dir * (k as f64 * step - reach)))
        .collect();
    let count = inside.iter().filter(|&&b| b).count();
    let crossings = inside.windows(2).filter(|w| w[0] != w[1]).count();
    (count as f64 * step, (crossings as f64 + 1.0) * step)
}

/// Every check on one receiver; returns (maximum on the boundary, number of
/// inflection points).
fn check_receiver(scene: &Scene, id: u32, name: &str) -> Option<(bool, usize)> {
    let r = Receiver::new(scene, id);
    let s = structured_sampling(scene, &r);
    let Some(s) = s else {
        assert!(
            r.source.is_none()
                || r.local
                    .iter()
                    .all(|&p| irradiance::unoccluded(scene, &r.query(p)) <= 0.0),
            "{name}: no structured sampling of a lit receiver"
        );
        return None;
    };
    let o = Oracle::new(scene, &r, format!("{name} receiver {id}"));
    let boundary = check_maximum(&o, &s);
    check_axis(&o, &s, DVec2::X, &s.u_inflections);
    check_axis(&o, &s, DVec2::Y, &s.v_inflections);
    check_lines(&o, &s);
    Some((boundary, s.u_inflections.len() + s.v_inflections.len()))
}

/// `square_light(side, 0)` rotated by `tilt` radians about the x axis and
/// moved to `centre`.
fn light_at(side: f64, centre: DVec3, tilt: f64) -> Light {
    let rot = glam::DQuat::from_rotation_x(tilt);
    let base = square_light(side, 0.0);
    Light::new(
        base.vertices.iter().map(|&v| rot * v + centre).collect(),
        1.0,
    )
}

fn square_receiver() -> Polygon {
    Polygon::new(vec![
        DVec3::new(-1.0, -1.0, 0.0),
        DVec3::new(1.0, -1.0, 0.0),
        DVec3::new(1.0, 1.0, 0.0),
        DVec3::new(-1.0, 1.0, 0.0),
    ])
}

/// The small scenes: (name, scene, expected maximum on the boundary).
fn small_scenes() -> Vec<(&'static str, Scene, bool)> {
    let l_shape = Polygon::new(
        [
            (-1.0, -1.0),
            (1.0, -1.0),
            (1.0, 0.0),
            (0.0, 0.0),
            (0.0, 1.0),
            (-1.0, 1.0),
        ]
        .iter()
        .map(|&(x, y)| DVec3::new(x, y, 0.0))
        .collect(),
    );
    // A wall in the plane x = `x`, from z = 0 to `top`.
    let wall = |x: f64, top: f64| {
        Polygon::new(vec![
            DVec3::new(x, -1.0, 0.0),
            DVec3::new(x, 1.0, 0.0),
            DVec3::new(x, 1.0, top),
            DVec3::new(x, -1.0, top),
        ])
    };
    let tilted_receiver = Polygon::new(
        [
            (-1.0, -0.8),
            (0.9, -1.0),
            (1.2, 0.3),
            (0.2, 1.1),
            (-0.9, 0.6),
        ]
        .iter()
        .map(|&(x, y)| DVec3::new(x * 0.866, y, x * 0.5))
        .collect(),
    );
    vec![
        (
            "above",
            scene_of(vec![square_receiver()], square_light(0.5, 1.0)),
            false,
        ),
        (
            "off to the side",
            scene_of(
                vec![square_receiver()],
                light_at(0.5, DVec3::new(2.5, 0.3, 1.0), 0.0),
            ),
            true,
        ),
        (
            "tilted light",
            scene_of(
                vec![square_receiver()],
                light_at(0.6, DVec3::new(0.2, -0.1, 0.8), 0.7),
            ),
            false,
        ),
        (
            "tilted light off to the side",
            scene_of(
                vec![square_receiver()],
                light_at(0.6, DVec3::new(-1.6, 0.4, 0.5), -1.0),
            ),
            true,
        ),
        (
            "light over the notch of an L",
            scene_of(
                vec![l_shape],
                light_at(0.3, DVec3::new(0.6, 0.45, 0.6), 0.0),
            ),
            true,
        ),
        // The wall rises above the light's plane (z = 1): dark at the top.
        (
            "wall through the light's plane",
            scene_of(vec![wall(0.5, 1.5)], square_light(0.5, 1.0)),
            false,
        ),
        // The wall's plane cuts the light: the effective source is part of it.
        // Its top, nearest the light, is brightest.
        (
            "wall cutting the light",
            scene_of(vec![wall(0.1, 0.8)], square_light(0.5, 1.0)),
            true,
        ),
        (
            "tilted receiver",
            scene_of(
                vec![tilted_receiver],
                light_at(0.5, DVec3::new(0.3, 0.2, 1.2), 0.3),
            ),
            false,
        ),
    ]
}

#[test]
fn small_scenes_maximum_inflections_and_lines() {
    for (name, scene, boundary) in small_scenes() {
        let (on_boundary, inflections) = check_receiver(&scene, 0, name).expect("a lit receiver");
        assert_eq!(on_boundary, boundary, "{name}: maximum on the boundary");
        println!("{name}: maximum on the boundary {on_boundary}, {inflections} inflection points");
    }
}

#[test]
fn light_above_a_square_is_symmetric() {
    // Light centred above the centre: the maximum is the centre, and the
    // inflection points are two per axis, symmetric about it.
    let scene = scene_of(vec![square_receiver()], square_light(0.5, 1.0));
    let r = Receiver::new(&scene, 0);
    let s = structured_sampling(&scene, &r).unwrap();
    let centre = r.frame.to_local(scene.to_local(DVec3::ZERO));
    assert!(s.interior_maximum);
    assert!(
        s.maximum.distance(centre) <= 1e-9,
        "{} vs {centre}",
        s.maximum
    );
    for (infl, c) in [(&s.u_inflections, centre.x), (&s.v_inflections, centre.y)] {
        assert_eq!(infl.len(), 2, "{infl:?}");
        assert!(
            ((infl[0] - c) + (infl[1] - c)).abs() <= 1e-9,
            "{infl:?} about {c}"
        );
        // For a point light the inflection of h^2 / (h^2 + r^2)^2 is at
        // r = h / sqrt(5); the 0.5 x 0.5 light at h = 1 spreads it a little
        // further out.
        let r = infl[1] - c;
        assert!(r > 0.2f64.sqrt() && r < 0.55, "inflection at {r}");
    }
}

#[test]
fn hessian_matches_differences_of_the_gradient() {
    // The second-order duals against central differences of the first-order
    // gradient (Dual3), at a few points of the tilted scene.
    let (_, scene, _) = small_scenes().swap_remove(2);
    let r = Receiver::new(&scene, 0);
    let f = UnoccludedField::new(&scene, &r).unwrap();
    let o = Oracle::new(&scene, &r, "tilted light".into());
    let h = 1e-5;
    for p in [
        DVec2::new(0.1, -0.2),
        DVec2::new(-0.7, 0.5),
        DVec2::new(0.8, 0.9),
    ] {
        let j = f.derivatives(p);
        assert!((j.value - o.value(p)).abs() <= 1e-14 * j.value);
        assert!((j.gradient - dual_gradient(&o, p)).length() <= 1e-12 * j.gradient.length());
        for (col, e) in [(j.hessian.x_axis, DVec2::X), (j.hessian.y_axis, DVec2::Y)] {
            let fd = (dual_gradient(&o, p + e * h) - dual_gradient(&o, p - e * h)) / (2.0 * h);
            assert!(
                (col - fd).length() <= 1e-7 * fd.length().max(1e-3),
                "{col} vs {fd}"
            );
        }
    }
}

#[test]
fn receiver_behind_the_light_has_none() {
    // The light at z = 1 emits downwards; the receiver at z = 2 is behind it.
    let mut above = square_receiver();
    above.vertices.iter_mut().for_each(|v| v.z = 2.0);
    let scene = scene_of(vec![above], square_light(0.5, 1.0));
    let r = Receiver::new(&scene, 0);
    assert!(r.source.is_none());
    assert!(structured_sampling(&scene, &r).is_none());
}

#[test]
fn builtin_scene_receivers() {
    // Every receiver of every built-in scene, with the light at its first
    // and its last position.
    let mut report = Vec::new();
    for info in builtin::list() {
        for light in [0, info.light_positions - 1] {
            let scene = builtin::load(info.name, light).unwrap();
            let name = format!("{} light {light}", info.name);
            let lit: Vec<(bool, usize)> = (0..scene.polygons().len() as u32)
                .into_par_iter()
                .filter_map(|id| check_receiver(&scene, id, &name))
                .collect();
            let boundary = lit.iter().filter(|r| r.0).count();
            let none = lit.iter().filter(|r| r.1 == 0).count();
            report.push(format!(
                "{name}: {} lit receivers, {boundary} with the maximum on the boundary, {none} without inflection points",
                lit.len()
            ));
            assert!(
                lit.iter().any(|r| !r.0),
                "{name}: no interior maximum at all"
            );
            assert!(
                lit.iter().any(|r| r.1 > 0),
                "{name}: no inflection point at all"
            );
            if info.light_positions == 1 {
                break;
            }
        }
    }
    println!("{}", report.join("\n"));
}

/// 1D quadratic Lagrange weights on the nodes 0, 1/2, 1 (written here, not
/// taken from the library's basis).
fn lagrange3(t: f64) -> [f64; 3] {
    [
        2.0 * (t - 0.5) * (t - 1.0),
        -4.0 * t * (t - 1.0),
        2.0 * t * (t - 0.5),
    ]
}

/// The largest error of the bi-quadratic through the cell's nine values of
/// the unoccluded irradiance, over a 7 x 7 probe grid of the cell; `None`
/// if a node or probe is outside the receiver or unlit.
fn cell_error(o: &Oracle, [u0, u1, v0, v1]: [f64; 4]) -> Option<f64> {
    let at = |s: f64, t: f64| {
        let p = DVec2::new(u0 + (u1 - u0) * s, v0 + (v1 - v0) * t);
        (o.inside(p) && o.lit(p)).then(|| o.value(p))
    };
    let mut nodes = [[0.0; 3]; 3];
    for (i, row) in nodes.iter_mut().enumerate() {
        for (j, n) in row.iter_mut().enumerate() {
            *n = at(i as f64 * 0.5, j as f64 * 0.5)?;
        }
    }
    let mut worst = 0.0f64;
    for a in 0..7 {
        for b in 0..7 {
            let (s, t) = (a as f64 / 6.0, b as f64 / 6.0);
            let (ws, wt) = (lagrange3(s), lagrange3(t));
            let mut q = 0.0;
            for i in 0..3 {
                for j in 0..3 {
                    q += ws[i] * wt[j] * nodes[i][j];
                }
            }
            worst = worst.max((at(s, t)? - q).abs());
        }
    }
    Some(worst)
}

/// The cells of a sampling's grid: between consecutive lines or
/// receiver-vertex coordinates, as the interpolant's cells are.
fn grid_cells(r: &Receiver, s: &StructuredSampling) -> Vec<[f64; 4]> {
    let coordinates = |lines: &[f64], of: fn(DVec2) -> f64| {
        let mut c: Vec<f64> = lines.to_vec();
        c.extend(r.local.iter().map(|&p| of(p)));
        c.sort_by(f64::total_cmp);
        c.dedup();
        c
    };
    let (us, vs) = (
        coordinates(&s.u_lines, |p| p.x),
        coordinates(&s.v_lines, |p| p.y),
    );
    let mut out = Vec::new();
    for u in us.windows(2) {
        for v in vs.windows(2) {
            out.push([u[0], u[1], v[0], v[1]]);
        }
    }
    out
}

#[test]
fn refined_lines_bound_the_cells_error() {
    // Refinement (after [11]): on every cell of the refined grid the
    // bi-quadratic of the unoccluded irradiance is within the tolerance
    // (share of the maximum) at a 7 x 7 probe grid, unless the cell is at
    // the finest spacing refinement allows; and the unrefined grid fails
    // somewhere, so the test can tell the two apart.
    const TOL: f64 = 2e-3;
    let mut checked = 0;
    let mut unrefined_fails = 0;
    for (name, light) in [("simple-desk", 0), ("simple-desk", 8), ("big-scene", 0)] {
        let scene = builtin::load(name, light).unwrap();
        for id in 0..scene.polygons().len() as u32 {
            let r = Receiver::new(&scene, id);
            let Some(fine) = refined_structured_sampling(&scene, &r, Some(TOL)) else {
                continue;
            };
            let coarse = refined_structured_sampling(&scene, &r, None).unwrap();
            assert!(coarse.u_lines.iter().all(|u| fine.u_lines.contains(u)));
            assert!(coarse.v_lines.iter().all(|v| fine.v_lines.contains(v)));
            let o = Oracle::new(&scene, &r, format!("{name} light {light} receiver {id}"));
            let bound = TOL * fine.max_value;
            let finest = o.size / 256.0;
            for c in grid_cells(&r, &fine) {
                let Some(e) = cell_error(&o, c) else { continue };
                checked += 1;
                let at_limit = c[1] - c[0] <= finest || c[3] - c[2] <= finest;
                assert!(
                    e <= bound || at_limit,
                    "{}: cell {c:?} off by {e:e} > {bound:e}",
                    o.name
                );
            }
            unrefined_fails += grid_cells(&r, &coarse)
                .into_iter()
                .filter(|&c| cell_error(&o, c).is_some_and(|e| e > bound))
                .count();
        }
    }
    assert!(checked > 100, "only {checked} cells checked");
    assert!(
        unrefined_fails > 0,
        "the unrefined grids already meet the bound"
    );
}
