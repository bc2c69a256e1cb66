//! The scene: planar simple polygons (occluders and receivers alike) lit by
//! one or more planar polygonal lights (`docs/ARCHITECTURE.md`, *Scene and
//! topology*, *Several lights*).
//!
//! A [`SceneDescription`] is what a file or a built-in generator produces: plain
//! data, not yet checked. [`Scene::build`] validates it (every problem is a
//! [`SceneError`] naming the polygon and what is wrong), welds its topology and
//! builds the acceleration structure used by visibility queries.
//!
//! **Lights.** The paper's method needs one convex source. A scene's emitters
//! may be several and need not be convex: each is split into convex pieces
//! ([`crate::geometry::convex_split`]), and every piece is one *light*
//! ([`Scene::lights`]). Irradiance adds up over lights, so every single-light
//! stage (events, backprojection, mesh) works on the scene *as lit by* one of
//! them ([`Scene::lit_by`], a cheap view sharing the geometry), and the
//! totals sum over [`Scene::lights`]. Lights do not occlude one another.
//!
//! ```
//! use penumbra::scene::{Scene, SceneDescription, Polygon, Light};
//! use glam::DVec3;
//! let desc = SceneDescription {
//!     name: "one quad".into(),
//!     polygons: vec![Polygon::new(vec![
//!         DVec3::new(-1.0, -1.0, 0.0), DVec3::new(1.0, -1.0, 0.0),
//!         DVec3::new(1.0, 1.0, 0.0), DVec3::new(-1.0, 1.0, 0.0),
//!     ])],
//!     lights: vec![Light::new(vec![
//!         DVec3::new(-0.5, -0.5, 1.0), DVec3::new(-0.5, 0.5, 1.0),
//!         DVec3::new(0.5, 0.5, 1.0), DVec3::new(0.5, -0.5, 1.0),
//!     ], 1.0)],
//!     views: vec![],
//! };
//! let scene = Scene::build(desc, "example").unwrap();
//! assert_eq!(scene.polygons().len(), 1);
//! assert_eq!(scene.lights().len(), 1);
//! assert_eq!(scene.topology().edge_count(), 4);
//! ```
//!
//! # World and local coordinates
//!
//! Results must not depend on where a scene sits, but a 6 m scene a million
//! metres from the origin leaves only about 10 significant bits of each
//! coordinate for the geometry. So [`Scene::build`] moves every scene into a
//! *local frame*: it chooses an [`origin`](Scene::origin) (below) and stores
//! every polygon vertex, light vertex and view (eye, target) as `world - origin`.
//!
//! * **Input is world.** A [`SceneDescription`] (what the JSON, OBJ and built-in
//!   loaders and the `--light` override produce) is in world coordinates.
//! * **Everything in the library is local.** Every [`Scene`] accessor
//!   ([`polygons`](Scene::polygons), [`geometry`](Scene::geometry),
//!   [`light`](Scene::light), [`views`](Scene::views), [`topology`](Scene::topology),
//!   [`bvh`](Scene::bvh)) and every point taken or returned by the rest of the
//!   library (`backprojection::Query::on_scene`, `Query::new`,
//!   `containing_polygon`, `irradiance`, `montecarlo`, `render::Camera`, `plot`,
//!   the mesh, [`SurfaceSampler`]) is local. Directions and normals are the same
//!   in both frames.
//! * **The boundary converts.** Whoever takes a point from a user converts it
//!   with [`Scene::to_local`] (the CLI does so for `irradiance --at` and
//!   `--points`, `plot-line --from/--to` and `render --camera`), and whoever
//!   writes a position out converts it with [`Scene::to_world`] (the glTF file
//!   carries the origin as its node's translation; `mesh.json` and printed
//!   points are world). Error messages that print a point print it in world
//!   coordinates.
//!
//! **The origin.** With `D` the diameter (bounding-box diagonal) and `g` the
//! smallest power of two at or above `2 D`, each coordinate of the origin is `0`
//! if the bounding box's centre `c` has `|c| <= g` on that axis, and otherwise
//! `c` rounded to the nearest multiple of `g`. A scene near the world origin
//! (every built-in scene) therefore gets origin exactly 0 and is stored
//! bitwise as given. For a scene far away, every vertex `v` then lies within a
//! factor 2 of the origin `o` on each axis, so `v - o` is exact (Sterbenz's lemma):
//! the local scene is exactly the world scene translated, and local
//! coordinates are at most about `1.25 g < 5 D` in size.
//!
//! ```
//! use penumbra::scene::{Scene, SceneDescription, Polygon, Light};
//! use glam::DVec3;
//! let far = DVec3::new(1e8, 0.0, -3e7);
//! let desc = SceneDescription {
//!     name: "far quad".into(),
//!     polygons: vec![Polygon::new(vec![
//!         far + DVec3::new(-1.0, -1.0, 0.0), far + DVec3::new(1.0, -1.0, 0.0),
//!         far + DVec3::new(1.0, 1.0, 0.0), far + DVec3::new(-1.0, 1.0, 0.0),
//!     ])],
//!     lights: vec![Light::new(vec![
//!         far + DVec3::new(-0.5, -0.5, 1.0), far + DVec3::new(-0.5, 0.5, 1.0),
//!         far + DVec3::new(0.5, 0.5, 1.0), far + DVec3::new(0.5, -0.5, 1.0),
//!     ], 1.0)],
//!     views: vec![],
//! };
//! let scene = Scene::build(desc, "example").unwrap();
//! assert_eq!(scene.origin(), DVec3::new(1e8, 0.0, -3e7));
//! assert_eq!(scene.polygons()[0].vertices[0], DVec3::new(-1.0, -1.0, 0.0));
//! assert_eq!(scene.to_world(DVec3::new(-1.0, -1.0, 0.0)), far + DVec3::new(-1.0, -1.0, 0.0));
//! ```

pub mod builtin;
mod error;
pub mod json;
mod light_arg;
pub mod obj;
mod ray;
mod repair;
mod sample;
mod validate;

pub use error::SceneError;
pub use light_arg::parse_light_arg;
pub use repair::Repair;
pub use sample::SurfaceSampler;

use std::sync::Arc;

use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

use crate::accel::{Aabb, Bvh};
use crate::geometry::{Frame, Plane, Tolerance};
use crate::topology::Topology;

/// Linear RGB reflectance (or colour), each channel in `[0, 1]`.
pub type Rgb = [f64; 3];

/// One input polygon: planar, simple (convex or not), at least three vertices.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Polygon {
    /// Vertices in order; the normal follows the right-hand rule (receivers are two-sided).
    pub vertices: Vec<DVec3>,
    /// Optional name, used in messages and outputs.
    pub name: Option<String>,
    /// Diffuse reflectance (linear RGB).
    pub reflectance: Rgb,
    /// Object id; `None` means "the connected component of welded polygons".
    pub object: Option<u32>,
    /// The line of the file it was read from, if known (OBJ faces), for messages.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub line: Option<usize>,
}

impl Polygon {
    /// A grey (reflectance 0.7) polygon with no name and an automatic object id.
    pub fn new(vertices: Vec<DVec3>) -> Self {
        Polygon {
            vertices,
            name: None,
            reflectance: [0.7; 3],
            object: None,
            line: None,
        }
    }

    /// The same polygon with a name.
    pub fn named(mut self, name: impl Into<String>) -> Self {
        self.name = Some(name.into());
        self
    }

    /// The same polygon with a reflectance.
    pub fn with_reflectance(mut self, reflectance: Rgb) -> Self {
        self.reflectance = reflectance;
        self
    }
}

/// An emitter: one planar simple polygon (convex or not), one-sided Lambertian
/// with constant radiance, emitting on the side from which its vertices are
/// counter-clockwise. A non-convex emitter is lit as its convex pieces.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Light {
    /// Vertices, counter-clockwise seen from the lit side.
    pub vertices: Vec<DVec3>,
    /// Radiance `L` (W m^-2 sr^-1, or any consistent unit).
    pub radiance: f64,
}

impl Light {
    /// A light from its vertices and radiance.
    pub fn new(vertices: Vec<DVec3>, radiance: f64) -> Self {
        Light { vertices, radiance }
    }
}

/// A named pinhole camera for images of a scene (world coordinates in a
/// [`SceneDescription`], local in a built [`Scene`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct View {
    /// Name used on the command line (`--view NAME`).
    pub name: String,
    /// Eye position.
    pub eye: DVec3,
    /// Point looked at.
    pub target: DVec3,
    /// Up direction.
    #[serde(default = "default_up")]
    pub up: DVec3,
    /// Vertical field of view in degrees.
    #[serde(default = "default_fov")]
    pub fov_y_deg: f64,
}

fn default_up() -> DVec3 {
    DVec3::Y
}

fn default_fov() -> f64 {
    45.0
}

/// Unvalidated scene data, as read from a file or generated.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneDescription {
    /// Scene name.
    pub name: String,
    /// All polygons; each is an occluder and a receiver.
    pub polygons: Vec<Polygon>,
    /// The emitters (at least one).
    pub lights: Vec<Light>,
    /// Named camera views (may be empty: a default view is derived).
    pub views: Vec<View>,
}

/// Geometry derived once per polygon: its plane, a 2D frame and the vertices in it.
#[derive(Clone, Debug)]
pub struct PolygonGeometry {
    /// Plane with the polygon's right-hand-rule normal.
    pub plane: Plane,
    /// Frame on the plane (counter-clockwise in it = the vertex order's orientation).
    pub frame: Frame,
    /// Vertices in frame coordinates.
    pub local: Vec<DVec2>,
    /// Area.
    pub area: f64,
    /// Bounding box.
    pub bounds: Aabb,
}

/// One light of a built scene: a validated convex emitter, or one convex
/// piece of a non-convex one, with its plane and frame.
#[derive(Clone, Debug)]
pub struct LightGeometry {
    /// Vertices (collinear vertices removed), counter-clockwise seen from the lit side.
    pub vertices: Vec<DVec3>,
    /// Radiance.
    pub radiance: f64,
    /// Plane whose normal points to the lit side.
    pub plane: Plane,
    /// Frame with `normal` = the emission direction: vertices are counter-clockwise in it.
    pub frame: Frame,
    /// Area.
    pub area: f64,
    /// Centroid (of the area).
    pub centroid: DVec3,
    /// Index of the emitter ([`SceneDescription::lights`]) this light is (a piece of).
    pub emitter: usize,
    /// Per edge (edge `i` joins vertex `i` to `i + 1`): whether it lies inside
    /// its emitter, a cut of the convex split rather than part of the
    /// emitter's outline. Discontinuities caused by such an edge cancel
    /// between the two pieces it separates.
    pub split_edges: Vec<bool>,
}

impl LightGeometry {
    /// Signed height of scene point `x` in front of the light's plane, zero
    /// within `tol.weld` (the light-plane rule of [`Tolerance`]).
    pub fn height(&self, x: DVec3, tol: &Tolerance) -> f64 {
        crate::geometry::predicates::snap_to_plane(self.plane.signed_distance(x), tol.weld)
    }
}

/// A validated scene, ready for visibility and irradiance queries, as lit by
/// one of its lights ([`Scene::light`]; module documentation, *Lights*).
/// Cloning is cheap: the geometry is shared.
#[derive(Clone, Debug)]
pub struct Scene {
    shared: Arc<Shared>,
    lights: Arc<[LightGeometry]>,
    active: usize,
}

/// What every view [`Scene::lit_by`] shares.
#[derive(Debug)]
struct Shared {
    name: String,
    polygons: Vec<Polygon>,
    geometry: Vec<PolygonGeometry>,
    topology: Topology,
    bvh: Bvh,
    tolerance: Tolerance,
    views: Vec<View>,
    origin: DVec3,
    emitters: usize,
}

impl Scene {
    /// Validate a description (world coordinates) and build the scene in its
    /// local frame (module documentation). `origin` (a file name or a built-in
    /// scene name) prefixes every error message. Every invalid polygon is an
    /// error ([`Repair::Strict`]).
    pub fn build(desc: SceneDescription, origin: &str) -> Result<Scene, SceneError> {
        Scene::build_with(desc, origin, Repair::Strict).map(|(scene, _)| scene)
    }

    /// [`Scene::build`], repairing what `repair` allows instead of refusing
    /// it, with one warning line per kind of repair made ([`Repair`]).
    ///
    /// ```
    /// use penumbra::scene::{Scene, SceneDescription, Polygon, Light, Repair};
    /// use glam::DVec3;
    /// let quad = |z: f64| Polygon::new(vec![
    ///     DVec3::new(-1.0, -1.0, z), DVec3::new(1.0, -1.0, z),
    ///     DVec3::new(1.0, 1.0, z), DVec3::new(-1.0, 1.0, z),
    /// ]);
    /// let sliver = Polygon::new(vec![DVec3::ZERO, DVec3::X, DVec3::ZERO]);
    /// let desc = SceneDescription {
    ///     name: "with a sliver".into(),
    ///     polygons: vec![quad(0.0), sliver, quad(0.5).with_reflectance([1.5, 0.5, 0.5])],
    ///     lights: vec![Light::new(vec![
    ///         DVec3::new(-0.5, -0.5, 1.0), DVec3::new(-0.5, 0.5, 1.0),
    ///         DVec3::new(0.5, 0.5, 1.0), DVec3::new(0.5, -0.5, 1.0),
    ///     ], 1.0)],
    ///     views: vec![],
    /// };
    /// assert!(Scene::build(desc.clone(), "example").is_err());
    /// let (scene, warnings) = Scene::build_with(desc, "example", Repair::Forgive).unwrap();
    /// assert_eq!(scene.polygons().len(), 2);
    /// assert_eq!(scene.polygons()[1].reflectance, [1.0, 0.5, 0.5]);
    /// assert_eq!(warnings.len(), 2);
    /// ```
    pub fn build_with(
        desc: SceneDescription,
        origin: &str,
        repair: Repair,
    ) -> Result<(Scene, Vec<String>), SceneError> {
        validate::coordinates(&desc, origin)?;
        let Some((lo, hi)) = validate::bounds(&desc) else {
            return Err(validate::no_light(origin));
        };
        let diameter = (hi - lo).length();
        let tolerance = Tolerance::for_diameter(diameter)
            .map_err(|e| SceneError::invalid(origin, e.to_string()))?;
        let frame_origin = local_origin(lo, hi, diameter);
        let mut desc = desc;
        if frame_origin != DVec3::ZERO {
            let vertices = desc
                .polygons
                .iter_mut()
                .flat_map(|p| p.vertices.iter_mut())
                .chain(desc.lights.iter_mut().flat_map(|l| l.vertices.iter_mut()));
            for v in vertices {
                *v -= frame_origin;
            }
            for view in &mut desc.views {
                view.eye -= frame_origin;
                view.target -= frame_origin;
            }
        }
        let mut lights = Vec::new();
        for (index, light) in desc.lights.iter().enumerate() {
            lights.extend(validate::emitter(
                light,
                index,
                desc.lights.len(),
                &tolerance,
                origin,
            )?);
        }
        let (mut polygons, warnings) = repair::polygons(desc.polygons, &tolerance, origin, repair)?;
        if polygons.is_empty() {
            return Err(SceneError::invalid(origin, "the scene has no polygons"));
        }
        let topology = Topology::weld(
            polygons
                .iter_mut()
                .map(|p| (p.vertices.as_mut_slice(), p.object)),
            &tolerance,
        );
        let geometry: Vec<PolygonGeometry> = polygons.iter().map(polygon_geometry).collect();
        let bvh = Bvh::build(&geometry.iter().map(|g| g.bounds).collect::<Vec<_>>());
        let mut views = desc.views;
        if views.is_empty() {
            views.push(default_view(&geometry, &lights[0]));
        }
        let scene = Scene {
            shared: Arc::new(Shared {
                name: desc.name,
                polygons,
                geometry,
                topology,
                bvh,
                tolerance,
                views,
                origin: frame_origin,
                emitters: desc.lights.len(),
            }),
            lights: lights.into(),
            active: 0,
        };
        Ok((scene, warnings))
    }

    /// The same scene as lit by light `k` of [`Scene::lights`] alone: what
    /// every single-light stage (events, backprojection, mesh, irradiance at
    /// a point) then sees as [`Scene::light`]. Shares the geometry.
    ///
    /// # Panics
    /// If `k` is not below `lights().len()`.
    pub fn lit_by(&self, k: usize) -> Scene {
        assert!(k < self.lights.len(), "light {k} of {}", self.lights.len());
        Scene {
            shared: Arc::clone(&self.shared),
            lights: Arc::clone(&self.lights),
            active: k,
        }
    }

    /// The scene lit by each of its lights in turn ([`Scene::lit_by`]).
    pub fn each_light(&self) -> impl Iterator<Item = Scene> + '_ {
        (0..self.lights.len()).map(|k| self.lit_by(k))
    }

    /// The world position of the local frame's origin (module documentation,
    /// "World and local coordinates"): exactly 0 for a scene near the world origin.
    pub fn origin(&self) -> DVec3 {
        self.shared.origin
    }
    /// A world point in this scene's local frame (`world - origin`).
    pub fn to_local(&self, world: DVec3) -> DVec3 {
        world - self.shared.origin
    }
    /// A local point in world coordinates (`local + origin`; bitwise the point
    /// itself, signed zeros included, when the origin is 0).
    pub fn to_world(&self, local: DVec3) -> DVec3 {
        if self.shared.origin == DVec3::ZERO {
            local
        } else {
            local + self.shared.origin
        }
    }

    /// Scene name.
    pub fn name(&self) -> &str {
        &self.shared.name
    }
    /// The polygons, in local coordinates (vertices welded: shared vertices are bitwise equal).
    pub fn polygons(&self) -> &[Polygon] {
        &self.shared.polygons
    }
    /// Derived geometry of polygon `i`.
    pub fn geometry(&self, i: usize) -> &PolygonGeometry {
        &self.shared.geometry[i]
    }
    /// Derived geometry of every polygon, in polygon order.
    pub fn geometries(&self) -> &[PolygonGeometry] {
        &self.shared.geometry
    }
    /// The light this view of the scene is lit by ([`Scene::lit_by`]; light
    /// 0 for a scene as built), in local coordinates.
    pub fn light(&self) -> &LightGeometry {
        &self.lights[self.active]
    }
    /// Which of [`Scene::lights`] [`Scene::light`] is.
    pub fn light_index(&self) -> usize {
        self.active
    }
    /// Every light: the convex emitters and the convex pieces of the others,
    /// in emitter order.
    pub fn lights(&self) -> &[LightGeometry] {
        &self.lights
    }
    /// The number of emitters the scene was built from (at most the number
    /// of lights).
    pub fn emitter_count(&self) -> usize {
        self.shared.emitters
    }
    /// Signed height of scene point `x` in front of the light's plane, zero
    /// within the weld distance: such a point lies *in* the light's plane
    /// (the light-plane rule of [`Tolerance`]). Event tracing and the
    /// from-point backprojection both decide with it.
    pub fn light_height(&self, x: DVec3) -> f64 {
        self.light().height(x, &self.shared.tolerance)
    }
    /// Whether polygon `id` lies in the light's plane: every vertex within
    /// the weld distance of it ([`Self::light_height`]). Such a polygon
    /// touches the light from the side: it hides nothing, and as a receiver
    /// it sees the light edge-on and gets none.
    pub fn lies_in_light_plane(&self, id: u32) -> bool {
        self.shared.polygons[id as usize]
            .vertices
            .iter()
            .all(|&v| self.light_height(v) == 0.0)
    }
    /// Whether closed solid `s` ([`Topology::solid`]) lies wholly on the
    /// lit side of the light's plane, beyond the weld distance: then the
    /// light is outside it, and every segment from a point inside it to the
    /// light leaves it through one of its polygons.
    pub fn solid_before_light(&self, s: u32) -> bool {
        let [lo, hi] = self.topology().solid_bounds(s);
        let weld = self.shared.tolerance.weld;
        (0..8).all(|k| {
            let corner = DVec3::new(
                if k & 1 == 0 { lo.x } else { hi.x },
                if k & 2 == 0 { lo.y } else { hi.y },
                if k & 4 == 0 { lo.z } else { hi.z },
            );
            self.light().plane.signed_distance(corner) > weld
        })
    }
    /// Whether polygon `id` lies strictly inside a convex closed solid in
    /// front of the light ([`Topology::buried_in`],
    /// [`Self::solid_before_light`]): it receives no light on either side,
    /// hides nothing that solid does not, and every event of its edges and
    /// vertices is hidden by that solid.
    pub fn buried(&self, id: u32) -> bool {
        self.topology()
            .buried_in(id)
            .is_some_and(|s| self.solid_before_light(s))
    }
    /// Whether the side of polygon `id` whose normal is `normal` lies inside
    /// a closed solid in front of the light ([`Self::solid_before_light`]):
    /// the side faces into its own solid, or the polygon is
    /// [buried](Self::buried) in another; no light reaches it.
    pub fn sealed_side(&self, id: u32, normal: DVec3) -> bool {
        if self.buried(id) {
            return true;
        }
        let Some((s, sign)) = self.solid_side(id) else {
            return false;
        };
        let outward = self.geometry(id as usize).plane.normal * sign;
        normal.dot(outward) < 0.0 && self.solid_before_light(s)
    }
    /// The closed solid of polygon `id` and the sign that turns the
    /// polygon's right-hand normal outward ([`Topology::solid_faces_out`]).
    pub fn solid_side(&self, id: u32) -> Option<(u32, f64)> {
        let topo = self.topology();
        let s = topo.solid(id)?;
        Some((s, if topo.solid_faces_out(s) { 1.0 } else { -1.0 }))
    }
    /// Welded vertices, edges and adjacency.
    pub fn topology(&self) -> &Topology {
        &self.shared.topology
    }
    /// Bounding volume hierarchy over the polygons.
    pub fn bvh(&self) -> &Bvh {
        &self.shared.bvh
    }
    /// The tolerance policy of this scene.
    pub fn tolerance(&self) -> &Tolerance {
        &self.shared.tolerance
    }
    /// Camera views (at least one), eye and target in local coordinates.
    pub fn views(&self) -> &[View] {
        &self.shared.views
    }

    /// A view by name, or an error listing the available ones.
    pub fn view(&self, name: &str) -> Result<&View, SceneError> {
        let views = self.views();
        views.iter().find(|v| v.name == name).ok_or_else(|| {
            let names: Vec<&str> = views.iter().map(|v| v.name.as_str()).collect();
            SceneError::invalid(
                self.name(),
                format!(
                    "no view named '{name}'; this scene has: {}",
                    names.join(", ")
                ),
            )
        })
    }

    /// A readable name of polygon `i` for messages: `polygon 12 ("desk top")`.
    pub fn polygon_label(&self, i: usize) -> String {
        match &self.shared.polygons[i].name {
            Some(n) => format!("polygon {i} (\"{n}\")"),
            None => format!("polygon {i}"),
        }
    }
}

/// The origin of the local frame of a scene with bounding box `lo..hi` and
/// diameter `d` (module documentation, "World and local coordinates").
fn local_origin(lo: DVec3, hi: DVec3, d: f64) -> DVec3 {
    // The smallest power of two at or above 2 d (d is a normal number).
    let mut g = (2.0 * d).log2().ceil().exp2();
    while g < 2.0 * d {
        g *= 2.0;
    }
    while g * 0.5 >= 2.0 * d {
        g *= 0.5;
    }
    let centre = lo * 0.5 + hi * 0.5;
    DVec3::from_array(centre.to_array().map(|c| {
        if c.abs() <= g {
            0.0
        } else {
            (c / g).round_ties_even() * g
        }
    }))
}

fn polygon_geometry(polygon: &Polygon) -> PolygonGeometry {
    let vs = &polygon.vertices;
    let newell = crate::geometry::newell_normal(vs);
    let centroid = crate::geometry::vertex_centroid(vs);
    let plane = Plane::from_point_normal(centroid, newell);
    let frame = Frame::new(centroid, plane.normal, vs[1] - vs[0]);
    let local = vs.iter().map(|&p| frame.to_local(p)).collect();
    PolygonGeometry {
        plane,
        frame,
        local,
        area: 0.5 * newell.length(),
        bounds: Aabb::from_points(vs),
    }
}

/// A view from the light's side of the scene looking at the scene's centre.
fn default_view(geometry: &[PolygonGeometry], light: &LightGeometry) -> View {
    let mut bounds = Aabb::EMPTY;
    for g in geometry {
        bounds = bounds.union(&g.bounds);
    }
    let centre = bounds.centre();
    let radius = 0.5 * bounds.diagonal().length();
    let mut dir = (light.centroid - centre).normalize_or(DVec3::Y);
    dir = (dir + DVec3::new(0.3, 0.0, 0.4)).normalize();
    View {
        name: "default".into(),
        eye: centre + dir * radius * 2.2,
        target: centre,
        up: if dir.y.abs() > 0.95 {
            DVec3::Z
        } else {
            DVec3::Y
        },
        fov_y_deg: 45.0,
    }
}
