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

//!
//! The input data are in `description`; [`Scene::build`] is in `build`,
//! the local frame's origin in `local_frame`, and the closed solids as the
//! light sees them in `solids`.

mod build;
pub mod builtin;
mod description;
mod error;
pub mod json;
mod light_arg;
mod local_frame;
pub mod obj;
mod ray;
mod repair;
mod sample;
mod solids;
mod validate;

pub use description::{Light, Polygon, Rgb, SceneDescription, View};
pub use error::SceneError;
pub use light_arg::parse_light_arg;
pub use repair::Repair;
pub use sample::SurfaceSampler;

use std::sync::Arc;

use glam::{DVec2, DVec3};

use crate::accel::{Aabb, Bvh};
use crate::geometry::{Frame, Plane, Tolerance};
use crate::topology::Topology;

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
