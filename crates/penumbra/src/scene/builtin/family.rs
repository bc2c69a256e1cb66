//! Families of generated scenes: a name prefix, a size, light positions and
//! a builder; members are named `PREFIX-SIZE` (`tables-8`, `ball-float-2000`).

use crate::scene::SceneDescription;

/// Largest size a generated family accepts (`tables-60` has 129,602 polygons).
pub const MAX_SIZE: usize = 60_000;

/// A generated family: its name prefix, what one unit is, and its builder.
#[derive(Debug)]
pub(super) struct Family {
    pub(super) prefix: &'static str,
    pub(super) description: &'static str,
    /// Light positions `0..light_positions` the family offers.
    pub(super) light_positions: usize,
    /// The member of a size, lit from a light position.
    pub(super) build: fn(usize, usize) -> SceneDescription,
}
