//! [`Scene::build`]: a description validated, moved into its local frame,
//! its emitters split into convex lights, its polygons repaired or refused,
//! then welded into a topology and put in a BVH (module documentation of
//! `scene`).

use std::sync::Arc;

use glam::DVec3;

use super::local_frame::{local_origin, move_to_local};
use super::{
    repair, validate, LightGeometry, Polygon, PolygonGeometry, Repair, Scene, SceneDescription,
    SceneError, Shared, View,
};
use crate::accel::{Aabb, Bvh};
use crate::geometry::{Frame, Plane, Tolerance};
use crate::topology::Topology;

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
        move_to_local(&mut desc, frame_origin);
        let lights = convex_lights(&desc, &tolerance, origin)?;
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
}

/// The lights of every emitter of `desc`, validated and split into convex
/// pieces, in emitter order.
fn convex_lights(
    desc: &SceneDescription,
    tolerance: &Tolerance,
    origin: &str,
) -> Result<Vec<LightGeometry>, SceneError> {
    let mut lights = Vec::new();
    for (index, light) in desc.lights.iter().enumerate() {
        lights.extend(validate::emitter(
            light,
            index,
            desc.lights.len(),
            tolerance,
            origin,
        )?);
    }
    Ok(lights)
}

/// The plane, frame, local vertices, area and bounds of a polygon.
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
