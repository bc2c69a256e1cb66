//! Built-in scenes: the test scenes of Drettakis & Fiume (1996), Sec. III-B
//! (Figs. 6-9), rebuilt from their description, and the Cornell box.
//!
//! | name | polygons | light | positions |
//! |---|---|---|---|
//! | `simple-desk` | 73 | 0.4 x 0.3 m | 9 |
//! | `desk-drawers` | 145 | 0.4 x 0.3 m | 9 |
//! | `big-scene` | 373 | 0.4 x 0.3 m | 9 |
//! | `simple-desk-small`, `desk-drawers-small` | 73, 145 | 0.15 x 0.15 m | 9 |
//! | `simple-desk-long`, `desk-drawers-long` | 73, 145 | 1.2 x 0.05 m | 9 |
//! | `cornell-box` | 16 | 130 x 105 mm | 1 |
//!
//! The desk scenes are in metres with y up and the floor at y = 0; each is a
//! closed room (floor, ceiling and four walls, single quads facing into the
//! room). Their light hangs 3 cm below the 2.8 m ceiling, facing down, at one of
//! nine positions of a 3 x 3 grid over the desk area: position `i` is column
//! `i % 3` along x (left to right) and row `i / 3` along z (back to front), so
//! 4 is the centre. Every scene has three named views; for the desk scenes
//! `overview` (the whole desk from the front side, as in the paper's Fig. 9),
//! `detail` (low and close, at the shadows under the desk and its drawers, as in
//! Fig. 13) and `back` (from behind the desk); for the Cornell box `front` (the
//! published camera, outside the box's open side), `top` and `corner`.
//!
//! ```
//! use penumbra::scene::builtin;
//! let scene = builtin::load("desk-drawers", 4).unwrap();
//! assert_eq!(scene.polygons().len(), 145);
//! assert!(scene.view("detail").is_ok());
//! ```

mod chair;
mod cornell;
mod desk;
mod family;
mod generated;
mod room;
mod shapes;
mod smooth;

use glam::DVec3;

use self::desk::{Desk, Items, Pedestal};
use self::room::{grid_light, Source, GRID_POSITIONS};
use self::shapes::Parts;
use super::{Scene, SceneDescription, SceneError, View};

/// What `penumbra scenes` lists about one built-in scene.
///
/// ```
/// let info = &penumbra::scene::builtin::list()[0];
/// assert_eq!(info.name, "simple-desk");
/// assert_eq!(info.light_positions, 9);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BuiltinInfo {
    /// Name to pass to [`load`] (and to `penumbra --scene`).
    pub name: &'static str,
    /// One-line description: contents, size, light.
    pub description: &'static str,
    /// Number of light positions: valid `light` arguments are `0..light_positions`.
    pub light_positions: usize,
}

/// One entry of the catalogue: what is listed and how to build it.
struct Entry {
    info: BuiltinInfo,
    build: fn(usize) -> SceneDescription,
}

const fn entry(
    name: &'static str,
    description: &'static str,
    light_positions: usize,
    build: fn(usize) -> SceneDescription,
) -> Entry {
    Entry {
        info: BuiltinInfo {
            name,
            description,
            light_positions,
        },
        build,
    }
}

const SCENES: [Entry; 8] = [
    entry(
        "simple-desk",
        "desk with a monitor, keyboard, books and small things in a 5 x 4.5 x 2.8 m room (73 polygons); 0.4 x 0.3 m light",
        GRID_POSITIONS,
        |light| single_desk("simple-desk", false, Source::Normal, light),
    ),
    entry(
        "desk-drawers",
        "the simple desk with a pedestal of four drawers pulled out by different amounts (145 polygons); 0.4 x 0.3 m light",
        GRID_POSITIONS,
        |light| single_desk("desk-drawers", true, Source::Normal, light),
    ),
    entry(
        "big-scene",
        "two desks with drawers and two chairs in a 7 x 6 x 2.8 m room (373 polygons); 0.4 x 0.3 m light",
        GRID_POSITIONS,
        big_scene,
    ),
    entry(
        "simple-desk-small",
        "simple-desk lit by a small 0.15 x 0.15 m source (73 polygons)",
        GRID_POSITIONS,
        |light| single_desk("simple-desk-small", false, Source::Small, light),
    ),
    entry(
        "desk-drawers-small",
        "desk-drawers lit by a small 0.15 x 0.15 m source (145 polygons)",
        GRID_POSITIONS,
        |light| single_desk("desk-drawers-small", true, Source::Small, light),
    ),
    entry(
        "simple-desk-long",
        "simple-desk lit by an elongated, almost linear 1.2 x 0.05 m source (73 polygons)",
        GRID_POSITIONS,
        |light| single_desk("simple-desk-long", false, Source::Long, light),
    ),
    entry(
        "desk-drawers-long",
        "desk-drawers lit by an elongated, almost linear 1.2 x 0.05 m source (145 polygons)",
        GRID_POSITIONS,
        |light| single_desk("desk-drawers-long", true, Source::Long, light),
    ),
    entry(
        "cornell-box",
        "the published Cornell box (mm): red and green walls, two white blocks (16 polygons); 130 x 105 mm light",
        1,
        |_| cornell::cornell_box(),
    ),
];

/// Origin of the errors about the catalogue itself (unknown name, light index).
const ORIGIN: &str = "built-in scenes";

/// Every built-in scene, in the order `penumbra scenes` lists them.
///
/// ```
/// let names: Vec<&str> = penumbra::scene::builtin::list().iter().map(|s| s.name).collect();
/// assert!(names.contains(&"big-scene"));
/// assert!(names.contains(&"cornell-box"));
/// ```
pub fn list() -> Vec<BuiltinInfo> {
    SCENES.iter().map(|e| e.info).collect()
}

/// The generated families of scenes of any size (`tables-K`, `clutter-N`,
/// `sphere-N`, and the smooth objects `ball-N`, `torus-float-N`, ...): each as
/// its name prefix and a description. Their members are loaded by name like
/// any built-in scene (`load("tables-8", 0)`); the smooth families have four
/// light positions, the others one.
///
/// ```
/// let families = penumbra::scene::builtin::families();
/// assert!(families.iter().any(|(prefix, _)| *prefix == "tables"));
/// ```
pub fn families() -> Vec<(&'static str, &'static str)> {
    generated_families()
        .map(|f| (f.prefix, f.description))
        .collect()
}

/// Whether `name` is a built-in scene or a member of a generated family.
///
/// ```
/// use penumbra::scene::builtin::is_builtin;
/// assert!(is_builtin("big-scene") && is_builtin("tables-3") && !is_builtin("room.obj"));
/// ```
pub fn is_builtin(name: &str) -> bool {
    SCENES.iter().any(|e| e.info.name == name) || parse_generated(name).is_some()
}

/// How many light positions built-in scene `name` offers (`None` if it is
/// not built in): valid `light` arguments are `0..light_positions`.
///
/// ```
/// use penumbra::scene::builtin::light_positions;
/// assert_eq!(light_positions("simple-desk"), Some(9));
/// assert_eq!(light_positions("ball-200"), Some(4));
/// assert_eq!(light_positions("room.obj"), None);
/// ```
pub fn light_positions(name: &str) -> Option<usize> {
    if let Some(generated) = parse_generated(name) {
        return generated.ok().map(|(family, _)| family.light_positions);
    }
    SCENES
        .iter()
        .find(|e| e.info.name == name)
        .map(|e| e.info.light_positions)
}

/// The unvalidated description of built-in scene `name` with its light at
/// position `light` (`0..light_positions`, see [`list`]).
///
/// Fails (without panicking) on an unknown name or light position, with a
/// message saying what exists.
///
/// ```
/// use penumbra::scene::builtin;
/// let desc = builtin::description("simple-desk", 8).unwrap();
/// assert_eq!(desc.polygons.len(), 73);
/// assert_eq!(desc.views.len(), 3);
/// let err = builtin::description("simple-desk", 12).unwrap_err();
/// assert!(err.to_string().contains("position 12 does not exist"));
/// ```
pub fn description(name: &str, light: usize) -> Result<SceneDescription, SceneError> {
    let (positions, build): (usize, Box<dyn Fn(usize) -> SceneDescription>) =
        if let Some(generated) = parse_generated(name) {
            let (family, size) = generated.map_err(|m| SceneError::invalid(ORIGIN, m))?;
            let build = move |light| {
                let mut d = (family.build)(size, light);
                d.name = name.into();
                d
            };
            (family.light_positions, Box::new(build))
        } else if let Some(entry) = SCENES.iter().find(|e| e.info.name == name) {
            (entry.info.light_positions, Box::new(entry.build))
        } else {
            let names: Vec<&str> = SCENES.iter().map(|e| e.info.name).collect();
            return Err(SceneError::invalid(
                ORIGIN,
                format!(
                    "unknown built-in scene '{name}'; run `penumbra scenes` to list them ({})",
                    names.join(", ")
                ),
            ));
        };
    if light >= positions {
        let valid = if positions == 1 {
            "one light position (0)".to_string()
        } else {
            format!("light positions 0..{}", positions - 1)
        };
        return Err(SceneError::invalid(
            ORIGIN,
            format!("{name} has {valid}; position {light} does not exist"),
        ));
    }
    Ok(build(light))
}

/// Built-in scene `name` with its light at position `light`, validated and
/// ready for queries: `Scene::build(description(name, light)?, name)`.
///
/// ```
/// use penumbra::scene::builtin;
/// let scene = builtin::load("cornell-box", 0).unwrap();
/// assert_eq!(scene.views().len(), 3);
/// let err = builtin::load("foo", 0).unwrap_err();
/// assert!(err.to_string().contains("run `penumbra scenes`"));
/// ```
pub fn load(name: &str, light: usize) -> Result<Scene, SceneError> {
    Scene::build(description(name, light)?, name)
}

/// Every generated family: the boxy ones and the smooth ones.
fn generated_families() -> impl Iterator<Item = &'static family::Family> {
    generated::FAMILIES.iter().chain(smooth::FAMILIES.iter())
}

/// The family and size a name like `tables-8` asks for: `None` if it names
/// no family, `Some(Err)` with a message if the size is not a number in
/// `1..=MAX_SIZE`.
fn parse_generated(name: &str) -> Option<Result<(&'static family::Family, usize), String>> {
    let (prefix, size) = name.rsplit_once('-')?;
    let family = generated_families().find(|f| f.prefix == prefix)?;
    Some(match size.parse::<usize>() {
        Ok(k) if (1..=family::MAX_SIZE).contains(&k) => Ok((family, k)),
        _ => Err(format!(
            "'{name}': the size after '{prefix}-' must be a whole number from 1 to {}",
            family::MAX_SIZE
        )),
    })
}

/// A view looking at `target` with the y axis up.
pub(super) fn view(name: &str, eye: [f64; 3], target: [f64; 3], fov_y_deg: f64) -> View {
    View {
        name: name.into(),
        eye: DVec3::from_array(eye),
        target: DVec3::from_array(target),
        up: DVec3::Y,
        fov_y_deg,
    }
}

/// The single-desk room: 5 m (x) by 4.5 m (z), the desk in its middle.
const DESK_ROOM: [[f64; 3]; 2] = [[-2.5, 0.0, -2.0], [2.5, room::CEILING_Y, 2.5]];
/// Light grid of the single-desk scenes, over the 1.6 x 0.8 m desk top.
const DESK_GRID: ([f64; 3], [f64; 3]) = ([-0.55, 0.0, 0.55], [-0.3, 0.0, 0.3]);

/// The drawer pedestal of the single desk (and of desk A of `big-scene`):
/// under the right side of the top, drawers (bottom to top) pulled out by 30,
/// 0, 42 and 18 cm.
const RIGHT_PEDESTAL: Pedestal = Pedestal {
    x: [0.25, 0.68],
    extensions: [0.30, 0.0, 0.42, 0.18],
};

/// `simple-desk` (73 polygons) or, with `drawers`, `desk-drawers` (145).
fn single_desk(name: &str, drawers: bool, source: Source, light: usize) -> SceneDescription {
    let mut parts = Parts::new();
    room::room(
        &mut parts,
        DVec3::from_array(DESK_ROOM[0]),
        DVec3::from_array(DESK_ROOM[1]),
    );
    let pedestal = drawers.then_some(RIGHT_PEDESTAL);
    Desk {
        name: "desk",
        items: Items::Office,
        pedestal,
    }
    .build(&mut parts, DVec3::ZERO);
    SceneDescription {
        name: name.into(),
        polygons: parts.polygons,
        lights: vec![grid_light(source, light, DESK_GRID.0, DESK_GRID.1)],
        views: vec![
            view("overview", [1.7, 1.9, 2.2], [0.0, 0.45, 0.1], 55.0),
            view("detail", [1.5, 0.8, 1.9], [0.4, 0.15, 0.5], 55.0),
            view("back", [-1.3, 1.6, -1.8], [0.0, 0.5, 0.0], 55.0),
        ],
    }
}

/// `big-scene`: a 7 m (x) by 6 m (z) room with two desks side by side (centres
/// 2.2 m apart, pedestals towards the middle), a chair pushed in at desk A and
/// a chair pulled out and turned by 35 degrees at desk B: 373 polygons.
fn big_scene(light: usize) -> SceneDescription {
    let mut parts = Parts::new();
    room::room(
        &mut parts,
        DVec3::new(-3.5, 0.0, -2.5),
        DVec3::new(3.5, room::CEILING_Y, 3.5),
    );
    let desk_a = Desk {
        name: "desk A",
        items: Items::Office,
        pedestal: Some(RIGHT_PEDESTAL),
    };
    desk_a.build(&mut parts, DVec3::new(-1.1, 0.0, 0.0));
    let left_pedestal = Pedestal {
        x: [-0.68, -0.25],
        extensions: [0.0, 0.36, 0.12, 0.26],
    };
    let desk_b = Desk {
        name: "desk B",
        items: Items::Lamp,
        pedestal: Some(left_pedestal),
    };
    desk_b.build(&mut parts, DVec3::new(1.1, 0.0, 0.0));
    chair::chair(&mut parts, "chair 1", 0.0, DVec3::new(-1.35, 0.0, 0.45));
    chair::chair(&mut parts, "chair 2", 35.0, DVec3::new(1.3, 0.0, 1.25));
    SceneDescription {
        name: "big-scene".into(),
        polygons: parts.polygons,
        lights: vec![grid_light(
            Source::Normal,
            light,
            [-1.1, 0.0, 1.1],
            [-0.25, 0.15, 0.55],
        )],
        views: vec![
            view("overview", [2.4, 2.0, 2.9], [0.0, 0.4, 0.3], 60.0),
            view("detail", [-0.1, 0.8, 2.1], [-0.9, 0.15, 0.6], 55.0),
            view("back", [0.0, 2.0, -2.3], [0.0, 0.5, 0.3], 60.0),
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::newell_normal;
    use crate::scene::Polygon;

    fn desc(name: &str, light: usize) -> SceneDescription {
        description(name, light).unwrap_or_else(|e| panic!("{e}"))
    }

    fn is_room(p: &Polygon) -> bool {
        let name = p.name.as_deref().unwrap_or("");
        name == "floor" || name == "ceiling" || name.contains("wall")
    }

    fn room_bounds(d: &SceneDescription) -> (DVec3, DVec3) {
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for v in d
            .polygons
            .iter()
            .filter(|p| is_room(p))
            .flat_map(|p| &p.vertices)
        {
            lo = lo.min(*v);
            hi = hi.max(*v);
        }
        (lo, hi)
    }

    fn diameter(d: &SceneDescription) -> f64 {
        let (lo, hi) = room_bounds(d);
        (hi - lo).length()
    }

    fn desk_scenes() -> impl Iterator<Item = BuiltinInfo> {
        list().into_iter().filter(|s| s.name != "cornell-box")
    }

    #[test]
    fn polygon_counts() {
        let expected = [
            ("simple-desk", 73),
            ("desk-drawers", 145),
            ("big-scene", 373),
            ("simple-desk-small", 73),
            ("desk-drawers-small", 145),
            ("simple-desk-long", 73),
            ("desk-drawers-long", 145),
            ("cornell-box", 16),
        ];
        assert_eq!(list().len(), expected.len());
        for (name, count) in expected {
            for light in 0..list()
                .iter()
                .find(|s| s.name == name)
                .unwrap()
                .light_positions
            {
                assert_eq!(
                    desc(name, light).polygons.len(),
                    count,
                    "{name} light {light}"
                );
            }
        }
    }

    #[test]
    fn catalogue_is_consistent() {
        let scenes = list();
        for (i, s) in scenes.iter().enumerate() {
            assert!(
                scenes[..i].iter().all(|t| t.name != s.name),
                "duplicate {}",
                s.name
            );
            assert!(!s.description.is_empty());
            let expected = if s.name == "cornell-box" { 1 } else { 9 };
            assert_eq!(s.light_positions, expected, "{}", s.name);
            assert_eq!(desc(s.name, 0).name, s.name);
        }
    }

    #[test]
    fn every_scene_and_light_position_builds() {
        for s in list() {
            for light in 0..s.light_positions {
                let scene = load(s.name, light).unwrap_or_else(|e| panic!("{e}"));
                assert_eq!(scene.name(), s.name);
                assert_eq!(scene.views().len(), 3);
            }
        }
    }

    #[test]
    fn lights_face_down_counter_clockwise() {
        for s in list() {
            for light in 0..s.light_positions {
                let d = desc(s.name, light);
                let n = newell_normal(&d.lights[0].vertices).normalize();
                assert!(
                    (n - DVec3::NEG_Y).length() < 1e-12,
                    "{} light {light}: normal {n}",
                    s.name
                );
                assert_eq!(d.lights[0].radiance, 1.0);
                let scene = load(s.name, light).unwrap();
                assert!((scene.light().plane.normal - DVec3::NEG_Y).length() < 1e-12);
            }
        }
    }

    #[test]
    fn light_sizes() {
        let size = |name: &str| {
            let d = desc(name, 0);
            let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
            for v in &d.lights[0].vertices {
                lo = lo.min(*v);
                hi = hi.max(*v);
            }
            hi - lo
        };
        let close = |a: DVec3, x: f64, z: f64| (a - DVec3::new(x, 0.0, z)).length() < 1e-9;
        assert!(close(size("simple-desk"), 0.4, 0.3));
        assert!(close(size("desk-drawers"), 0.4, 0.3));
        assert!(close(size("big-scene"), 0.4, 0.3));
        assert!(close(size("simple-desk-small"), 0.15, 0.15));
        assert!(close(size("desk-drawers-small"), 0.15, 0.15));
        assert!(close(size("simple-desk-long"), 1.2, 0.05));
        assert!(close(size("desk-drawers-long"), 1.2, 0.05));
        assert!(close(size("cornell-box"), 130.0, 105.0));
    }

    #[test]
    fn light_hangs_below_the_ceiling_above_everything_else() {
        for s in list() {
            let mut centres = Vec::new();
            for light in 0..s.light_positions {
                let d = desc(s.name, light);
                let ceiling = d
                    .polygons
                    .iter()
                    .find(|p| p.name.as_deref() == Some("ceiling"))
                    .unwrap();
                let ceiling_y = ceiling.vertices[0].y;
                let light_y = d.lights[0].vertices[0].y;
                assert!(
                    d.lights[0].vertices.iter().all(|v| v.y == light_y),
                    "{}: light not horizontal",
                    s.name
                );
                // The Cornell light is in the ceiling's plane, as published.
                assert!(light_y <= ceiling_y, "{} light {light}", s.name);
                if s.name != "cornell-box" {
                    let drop = ceiling_y - light_y;
                    assert!(
                        (0.02..=0.05).contains(&drop),
                        "{} light {light}: {drop} m below the ceiling",
                        s.name
                    );
                }
                let top = d
                    .polygons
                    .iter()
                    .filter(|p| !is_room(p))
                    .flat_map(|p| &p.vertices)
                    .map(|v| v.y);
                let top = top.fold(f64::NEG_INFINITY, f64::max);
                assert!(
                    light_y > top,
                    "{} light {light}: {light_y} not above the furniture ({top})",
                    s.name
                );
                assert!(light_y > desk::TOP_Y || s.name == "cornell-box");
                // The whole light is inside the room.
                let (lo, hi) = room_bounds(&d);
                assert!(d.lights[0]
                    .vertices
                    .iter()
                    .all(|v| v.cmpgt(lo).all() && v.cmple(hi).all()));
                let c =
                    d.lights[0].vertices.iter().sum::<DVec3>() / d.lights[0].vertices.len() as f64;
                centres.push(c);
            }
            // Distinct positions.
            for (i, a) in centres.iter().enumerate() {
                assert!(
                    centres[..i].iter().all(|b| a.distance(*b) > 0.1),
                    "{}",
                    s.name
                );
            }
        }
    }

    #[test]
    fn desk_lights_are_over_the_desk_area() {
        for s in desk_scenes() {
            // The desks (and the chairs of big-scene) span at most this footprint.
            let (x, z) = if s.name == "big-scene" {
                (1.9, [-0.4, 0.9])
            } else {
                (0.8, [-0.4, 0.4])
            };
            for light in 0..s.light_positions {
                let d = desc(s.name, light);
                let c = d.lights[0].vertices.iter().sum::<DVec3>() / 4.0;
                assert!(
                    c.x.abs() <= x && (z[0]..=z[1]).contains(&c.z),
                    "{} light {light} at {c}",
                    s.name
                );
            }
        }
        // Position 4 is the centre of the grid, 0 back-left, 8 front-right.
        let centre = |light| {
            desc("simple-desk", light).lights[0]
                .vertices
                .iter()
                .sum::<DVec3>()
                / 4.0
        };
        assert!(centre(4).x.abs() < 1e-12 && centre(4).z.abs() < 1e-12);
        assert!(centre(0).x < 0.0 && centre(0).z < 0.0 && centre(8).x > 0.0 && centre(8).z > 0.0);
    }

    #[test]
    fn three_distinct_views_inside_the_room() {
        for s in list() {
            let d = desc(s.name, 0);
            let (lo, hi) = room_bounds(&d);
            assert_eq!(d.views.len(), 3, "{}", s.name);
            for (i, v) in d.views.iter().enumerate() {
                assert!(
                    d.views[..i]
                        .iter()
                        .all(|w| w.name != v.name && w.eye != v.eye),
                    "{}",
                    s.name
                );
                assert!(
                    v.target.cmpge(lo).all() && v.target.cmple(hi).all(),
                    "{} {}",
                    s.name,
                    v.name
                );
                assert!(v.eye.distance(v.target) > 1e-3 * diameter(&d));
                assert!(v.fov_y_deg > 10.0 && v.fov_y_deg < 90.0);
                assert_eq!(v.up, DVec3::Y);
                if s.name == "cornell-box" && v.name == "front" {
                    // The published camera, in front of the box's open side.
                    assert_eq!(v.eye, DVec3::new(278.0, 273.0, -800.0));
                    assert_eq!(v.target, DVec3::new(278.0, 273.0, 0.0));
                    assert_eq!(v.fov_y_deg, 39.3);
                    continue;
                }
                assert!(
                    v.eye.cmpgt(lo).all() && v.eye.cmplt(hi).all(),
                    "{} {}: eye {} outside",
                    s.name,
                    v.name,
                    v.eye
                );
                if s.name != "cornell-box" {
                    assert!((50.0..=60.0).contains(&v.fov_y_deg));
                }
            }
            let names: Vec<&str> = d.views.iter().map(|v| v.name.as_str()).collect();
            if s.name == "cornell-box" {
                assert!(names.contains(&"front"));
            } else {
                assert_eq!(names, ["overview", "detail", "back"]);
            }
        }
    }

    #[test]
    fn unknown_name_is_an_error() {
        let err = load("foo", 0).unwrap_err().to_string();
        assert!(
            err.contains(
                "unknown built-in scene 'foo'; run `penumbra scenes` to list them (simple-desk, "
            ),
            "{err}"
        );
        assert!(err.contains("cornell-box)"), "{err}");
        assert!(!err.contains('\n'));
        assert!(description("", 0).is_err());
    }

    #[test]
    fn bad_light_index_is_an_error() {
        let err = load("simple-desk", 12).unwrap_err().to_string();
        assert!(
            err.contains("simple-desk has light positions 0..8; position 12 does not exist"),
            "{err}"
        );
        let err = description("desk-drawers", 9).unwrap_err().to_string();
        assert!(
            err.contains("desk-drawers has light positions 0..8; position 9 does not exist"),
            "{err}"
        );
        let err = description("cornell-box", 1).unwrap_err().to_string();
        assert!(
            err.contains("cornell-box has one light position (0); position 1 does not exist"),
            "{err}"
        );
        assert!(description("big-scene", usize::MAX).is_err());
    }

    #[test]
    fn room_surfaces_face_into_the_room() {
        for s in list() {
            let d = desc(s.name, 0);
            let (lo, hi) = room_bounds(&d);
            let centre = 0.5 * (lo + hi);
            let room: Vec<&Polygon> = d.polygons.iter().filter(|p| is_room(p)).collect();
            assert_eq!(room.len(), 6, "{}", s.name);
            for p in room {
                let n = newell_normal(&p.vertices);
                assert!(
                    n.dot(centre - p.vertices[0]) > 0.0,
                    "{}: {:?} faces out",
                    s.name,
                    p.name
                );
            }
            if s.name != "cornell-box" {
                assert_eq!(lo.y, 0.0);
                assert_eq!(hi.y, room::CEILING_Y);
            }
        }
    }

    #[test]
    fn boxes_face_outward() {
        let d = desc("desk-drawers", 0);
        let normal = |name: &str| {
            let p = d.polygons.iter().find(|p| p.name.as_deref() == Some(name));
            newell_normal(&p.unwrap_or_else(|| panic!("no polygon {name}")).vertices).normalize()
        };
        let expected = [
            ("desk top", DVec3::Y),
            ("desk bottom", DVec3::NEG_Y),
            ("desk leg 2 front", DVec3::Z),
            ("desk leg 3 left", DVec3::NEG_X),
            ("desk drawer 1 handle front", DVec3::Z),
            ("desk drawer 3 box back", DVec3::NEG_Z),
            ("desk pedestal right side right", DVec3::X),
            ("desk monitor screen back", DVec3::NEG_Z),
        ];
        for (name, n) in expected {
            assert!(normal(name).distance(n) < 1e-12, "{name}: {}", normal(name));
        }
        assert!(normal("desk name card front").z > 0.0 && normal("desk name card back").z < 0.0);
        let d = desc("big-scene", 0);
        let calendar = d
            .polygons
            .iter()
            .find(|p| p.name.as_deref() == Some("desk B calendar left"))
            .unwrap();
        assert!(newell_normal(&calendar.vertices).x < 0.0);
    }

    #[test]
    fn furniture_stands_on_the_floor() {
        for s in desk_scenes() {
            let d = desc(s.name, 0);
            let furniture: Vec<&Polygon> = d.polygons.iter().filter(|p| !is_room(p)).collect();
            assert!(furniture
                .iter()
                .flat_map(|p| &p.vertices)
                .all(|v| v.y >= 0.0));
            // Legs reach the floor exactly, and no face lies on it.
            let legs = furniture
                .iter()
                .filter(|p| p.name.as_deref().unwrap().contains(" leg "));
            for leg in legs {
                let min = leg
                    .vertices
                    .iter()
                    .map(|v| v.y)
                    .fold(f64::INFINITY, f64::min);
                assert_eq!(min, 0.0, "{:?}", leg.name);
            }
            assert!(furniture
                .iter()
                .all(|p| p.vertices.iter().any(|v| v.y > 0.0)));
            // Everything but the room is inside the room.
            let (lo, hi) = room_bounds(&d);
            assert!(furniture
                .iter()
                .flat_map(|p| &p.vertices)
                .all(|v| v.cmpge(lo).all() && v.cmplt(hi).all()));
        }
    }

    #[test]
    fn every_polygon_is_named_with_a_valid_reflectance() {
        for s in list() {
            let d = desc(s.name, 0);
            for (i, p) in d.polygons.iter().enumerate() {
                let name = p
                    .name
                    .as_deref()
                    .unwrap_or_else(|| panic!("{}: polygon {i} has no name", s.name));
                assert!(
                    d.polygons[..i]
                        .iter()
                        .all(|q| q.name.as_deref() != Some(name)),
                    "{}: two '{name}'",
                    s.name
                );
                assert!(p.reflectance.iter().all(|c| (0.0..=1.0).contains(c)));
                assert!(p.object.is_none());
            }
        }
    }

    /// Polygon `p` as (unit normal, offset, vertices), all built-in polygons being convex.
    fn plane(p: &Polygon) -> (DVec3, f64) {
        let n = newell_normal(&p.vertices).normalize();
        (n, n.dot(p.vertices[0]))
    }

    fn bounds(p: &Polygon) -> (DVec3, DVec3) {
        let lo = p
            .vertices
            .iter()
            .fold(DVec3::splat(f64::INFINITY), |a, v| a.min(*v));
        let hi = p
            .vertices
            .iter()
            .fold(DVec3::splat(f64::NEG_INFINITY), |a, v| a.max(*v));
        (lo, hi)
    }

    /// Whether two coplanar convex polygons overlap with positive area (a shared
    /// edge or corner is not an overlap): no separating axis in their plane.
    fn coplanar_overlap(a: &Polygon, b: &Polygon, n: DVec3, eps: f64) -> bool {
        let drop = n.abs().max_position();
        let flat = |p: &Polygon| -> Vec<[f64; 2]> {
            p.vertices
                .iter()
                .map(|v| [v[(drop + 1) % 3], v[(drop + 2) % 3]])
                .collect()
        };
        let (pa, pb) = (flat(a), flat(b));
        for poly in [&pa, &pb] {
            for k in 0..poly.len() {
                let (p, q) = (poly[k], poly[(k + 1) % poly.len()]);
                let axis = [q[1] - p[1], p[0] - q[0]];
                let len = (axis[0] * axis[0] + axis[1] * axis[1]).sqrt();
                let project = |pts: &[[f64; 2]]| {
                    pts.iter()
                        .map(|v| (v[0] * axis[0] + v[1] * axis[1]) / len)
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                            (lo.min(x), hi.max(x))
                        })
                };
                let ((a_lo, a_hi), (b_lo, b_hi)) = (project(&pa), project(&pb));
                if a_hi <= b_lo + eps || b_hi <= a_lo + eps {
                    return false;
                }
            }
        }
        true
    }

    /// Whether an edge of `a` passes through the interior of convex `b`.
    fn pierces(a: &Polygon, b: &Polygon, eps: f64) -> bool {
        let (n, d) = plane(b);
        let m = b.vertices.len();
        for k in 0..a.vertices.len() {
            let (p, q) = (a.vertices[k], a.vertices[(k + 1) % a.vertices.len()]);
            let (sp, sq) = (n.dot(p) - d, n.dot(q) - d);
            if !((sp > eps && sq < -eps) || (sp < -eps && sq > eps)) {
                continue;
            }
            let x = p + (q - p) * (sp / (sp - sq));
            let inside = (0..m).all(|j| {
                let (u, w) = (b.vertices[j], b.vertices[(j + 1) % m]);
                (w - u).cross(x - u).dot(n) > eps * (w - u).length()
            });
            if inside {
                return true;
            }
        }
        false
    }

    #[test]
    fn overlap_and_piercing_checks_work() {
        let square = |x: f64, y: f64, z: f64, size: f64| {
            let vs = shapes::box_face(
                DVec3::new(x, y, z),
                DVec3::new(x + size, y, z + size),
                shapes::Face::Top,
            );
            Polygon::new(vs)
        };
        let eps = 1e-9;
        let a = square(0.0, 0.0, 0.0, 1.0);
        assert!(coplanar_overlap(
            &a,
            &square(0.5, 0.0, 0.5, 1.0),
            DVec3::Y,
            eps
        ));
        assert!(coplanar_overlap(
            &a,
            &square(0.2, 0.0, 0.2, 0.1),
            DVec3::Y,
            eps
        ));
        assert!(!coplanar_overlap(
            &a,
            &square(1.0, 0.0, 0.0, 1.0),
            DVec3::Y,
            eps
        ));
        assert!(!coplanar_overlap(
            &a,
            &square(1.0, 0.0, 1.0, 1.0),
            DVec3::Y,
            eps
        ));
        let wall = |y0: f64| {
            let lo = DVec3::new(0.5, y0, -1.0);
            Polygon::new(shapes::box_face(
                lo,
                lo + DVec3::new(0.0, 1.0, 3.0),
                shapes::Face::Right,
            ))
        };
        let crossing = |b: &Polygon| pierces(&a, b, eps) || pierces(b, &a, eps);
        assert!(crossing(&wall(-0.5)));
        assert!(
            !pierces(&wall(-0.5), &a, eps),
            "the square's edges pierce the wall, not conversely"
        );
        assert!(!crossing(&wall(0.0)), "touching is not piercing");
        assert!(!crossing(&wall(0.5)));
    }

    #[test]
    fn no_coplanar_overlaps_and_no_interpenetration() {
        for s in list()
            .into_iter()
            .filter(|s| !s.name.ends_with("-small") && !s.name.ends_with("-long"))
        {
            let d = desc(s.name, 0);
            let eps = 1e-9 * diameter(&d);
            let planes: Vec<(DVec3, f64)> = d.polygons.iter().map(plane).collect();
            let boxes: Vec<(DVec3, DVec3)> = d.polygons.iter().map(bounds).collect();
            for i in 0..d.polygons.len() {
                for j in 0..d.polygons.len() {
                    let touching = boxes[i].0.cmple(boxes[j].1 + eps).all()
                        && boxes[j].0.cmple(boxes[i].1 + eps).all();
                    if i == j || !touching {
                        continue;
                    }
                    let (a, b) = (&d.polygons[i], &d.polygons[j]);
                    let label = |p: &Polygon| p.name.clone().unwrap_or_default();
                    let ((ni, di), (nj, dj)) = (planes[i], planes[j]);
                    let coplanar =
                        ni.cross(nj).length() < 1e-9 && (ni.dot(nj) * dj - di).abs() < eps;
                    if coplanar && i < j {
                        assert!(
                            !coplanar_overlap(a, b, ni, eps),
                            "{}: '{}' and '{}' overlap",
                            s.name,
                            label(a),
                            label(b)
                        );
                    }
                    if !coplanar {
                        assert!(
                            !pierces(a, b, eps),
                            "{}: '{}' passes through '{}'",
                            s.name,
                            label(a),
                            label(b)
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn cornell_box_is_the_published_one() {
        let d = desc("cornell-box", 0);
        let names: Vec<&str> = d
            .polygons
            .iter()
            .map(|p| p.name.as_deref().unwrap())
            .collect();
        assert_eq!(
            names
                .iter()
                .filter(|n| n.starts_with("short block"))
                .count(),
            5
        );
        assert_eq!(
            names.iter().filter(|n| n.starts_with("tall block")).count(),
            5
        );
        assert_eq!(
            names.iter().filter(|n| n.starts_with("left wall")).count(),
            2
        );
        let red = d
            .polygons
            .iter()
            .filter(|p| p.reflectance == [0.63, 0.065, 0.05])
            .count();
        let green = d
            .polygons
            .iter()
            .filter(|p| p.reflectance == [0.14, 0.45, 0.091])
            .count();
        assert_eq!((red, green), (2, 1));
        // The light: the published rectangle, in the ceiling's plane.
        let xs: Vec<f64> = d.lights[0].vertices.iter().map(|v| v.x).collect();
        let zs: Vec<f64> = d.lights[0].vertices.iter().map(|v| v.z).collect();
        assert_eq!(xs, [343.0, 343.0, 213.0, 213.0]);
        assert_eq!(zs, [227.0, 332.0, 332.0, 227.0]);
        assert_eq!(d.lights[0].vertices[0].y, 548.8);
        // The block tops are where they were published.
        let top = |name: &str| {
            d.polygons
                .iter()
                .find(|p| p.name.as_deref() == Some(name))
                .unwrap()
                .vertices[0]
                .y
        };
        assert_eq!(top("short block top"), 165.0);
        assert_eq!(top("tall block top"), 330.0);
    }
}
