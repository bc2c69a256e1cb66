//! The input of a scene (module documentation of `scene`): plain data, in
//! world coordinates, not yet checked: polygons, emitters and named views.

use glam::DVec3;
use serde::{Deserialize, Serialize};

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
/// [`SceneDescription`], local in a built [`Scene`](super::Scene)).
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
