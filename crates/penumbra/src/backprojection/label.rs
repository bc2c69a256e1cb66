use std::fmt;

use serde::{Serialize, Serializer};

use crate::topology::{EdgeId, PolygonId, VertexId};

/// Generator of a vertex of a backprojection instance (`docs/ARCHITECTURE.md`,
/// *Backprojections and labels*).
///
/// Ids are scene ids ([`crate::topology`]); source indices refer to the
/// [`EffectiveSource`](super::EffectiveSource) of the receiver. The last three
/// kinds only occur where a scene polygon cuts the light's plane inside the
/// light (the light touching or piercing an object): the *trace* of polygon `f`
/// is the segment where it crosses the source plane.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Label {
    /// Vertex `i` of the effective source (fixed).
    S(u32),
    /// Source edge `j` crossed by the projection of scene edge `e`.
    SE(u32, EdgeId),
    /// Projection of scene vertex `v`.
    V(VertexId),
    /// Crossing of the projections of scene edges `e1 < e2`.
    EE(EdgeId, EdgeId),
    /// Scene edge `e` piercing the source plane inside the source (fixed).
    X(EdgeId),
    /// Source edge `j` crossed by the trace of polygon `f` (fixed).
    ST(u32, PolygonId),
    /// The trace of polygon `f` crossed by the projection of edge `e`.
    FE(PolygonId, EdgeId),
    /// Crossing of the traces of polygons `f < g` (fixed).
    FF(PolygonId, PolygonId),
}

impl fmt::Display for Label {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Label::S(i) => write!(f, "S({i})"),
            Label::SE(j, e) => write!(f, "SE({j},e{e})"),
            Label::V(v) => write!(f, "V(v{v})"),
            Label::EE(a, b) => write!(f, "EE(e{a},e{b})"),
            Label::X(e) => write!(f, "X(e{e})"),
            Label::ST(j, p) => write!(f, "ST({j},p{p})"),
            Label::FE(p, e) => write!(f, "FE(p{p},e{e})"),
            Label::FF(p, q) => write!(f, "FF(p{p},p{q})"),
        }
    }
}

impl Serialize for Label {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}
