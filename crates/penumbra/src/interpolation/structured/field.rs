//! The unoccluded irradiance of a receiver over its frame's 2D coordinates,
//! with its exact gradient and Hessian (paper Sec. IV; the analytic
//! derivatives of Sec. II-C in second-order dual numbers).

use glam::{DMat2, DVec2};

use crate::backprojection::EffectiveSource;
use crate::events::Receiver;
use crate::geometry::real::{Hyper3, Real, V3};
use crate::irradiance::lambert;
use crate::scene::Scene;

/// The unoccluded irradiance of a receiver as a function of its frame's 2D
/// coordinates: Lambert's formula over the effective source, no occluders
/// (zero behind the light's plane, as [`crate::irradiance::unoccluded`]).
///
/// ```
/// use glam::DVec2;
/// use penumbra::events::Receiver;
/// use penumbra::interpolation::structured::UnoccludedField;
/// use penumbra::{irradiance, scene::builtin};
/// let scene = builtin::load("simple-desk", 0).unwrap();
/// let r = Receiver::new(&scene, 0);
/// let f = UnoccludedField::new(&scene, &r).unwrap();
/// let p = r.local[0].lerp(r.local[2], 0.5);
/// let e = irradiance::unoccluded(&scene, &r.query(p));
/// assert!((f.value(p) - e).abs() <= 1e-12 * e);
/// ```
#[derive(Clone, Copy, Debug)]
pub struct UnoccludedField<'a> {
    receiver: &'a Receiver,
    source: &'a EffectiveSource,
    radiance: f64,
    light_plane: crate::geometry::Plane,
}

/// Value, gradient and Hessian of a function of the receiver's 2D frame.
///
/// ```
/// use glam::{DMat2, DVec2};
/// use penumbra::interpolation::structured::Local2;
/// // f(u, v) = u^2 + u v at (1, 2).
/// let j = Local2 {
///     value: 3.0,
///     gradient: DVec2::new(4.0, 1.0),
///     hessian: DMat2::from_cols(DVec2::new(2.0, 1.0), DVec2::new(1.0, 0.0)),
/// };
/// assert_eq!(j.hessian * DVec2::X, DVec2::new(2.0, 1.0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Local2 {
    /// Value.
    pub value: f64,
    /// Gradient (`d/du`, `d/dv`).
    pub gradient: DVec2,
    /// Hessian (symmetric).
    pub hessian: DMat2,
}

impl<'a> UnoccludedField<'a> {
    /// The field of `receiver`, `None` when no light reaches its plane.
    ///
    /// ```
    /// use penumbra::events::Receiver;
    /// use penumbra::interpolation::structured::UnoccludedField;
    /// let scene = penumbra::scene::builtin::load("cornell-box", 0).unwrap();
    /// assert!(UnoccludedField::new(&scene, &Receiver::new(&scene, 0)).is_some());
    /// ```
    pub fn new(scene: &Scene, receiver: &'a Receiver) -> Option<Self> {
        let source = receiver.source.as_ref()?;
        Some(UnoccludedField {
            receiver,
            source,
            radiance: scene.light().radiance,
            light_plane: scene.light().plane,
        })
    }

    /// Whether local point `p` is strictly in front of the light's plane
    /// (elsewhere no light reaches it).
    ///
    /// ```
    /// use penumbra::events::Receiver;
    /// use penumbra::interpolation::structured::UnoccludedField;
    /// let scene = penumbra::scene::builtin::load("cornell-box", 0).unwrap();
    /// let r = Receiver::new(&scene, 0);
    /// assert!(UnoccludedField::new(&scene, &r).unwrap().lit(r.local[0]));
    /// ```
    pub fn lit(&self, p: DVec2) -> bool {
        self.height(p) > 0.0
    }

    /// The signed distance of local point `p` from the light's plane,
    /// positive in front of it.
    pub(super) fn height(&self, p: DVec2) -> f64 {
        self.light_plane
            .signed_distance(self.receiver.frame.to_world(p))
    }

    /// Lambert's formula at `p` in number type `T`, with the point as `T`'s
    /// differentiation variable.
    fn lambert_at<T: Real>(&self, p: DVec2) -> T {
        let x = T::point(self.receiver.frame.to_world(p));
        let dirs: Vec<V3<T>> = self
            .source
            .vertices
            .iter()
            .map(|&w| V3::constant(w) - x)
            .collect();
        lambert(&[dirs], self.receiver.plane.normal, self.radiance)
    }

    /// The unoccluded irradiance at local point `p`.
    ///
    /// ```
    /// use penumbra::events::Receiver;
    /// use penumbra::interpolation::structured::UnoccludedField;
    /// let scene = penumbra::scene::builtin::load("cornell-box", 0).unwrap();
    /// let r = Receiver::new(&scene, 0);
    /// assert!(UnoccludedField::new(&scene, &r).unwrap().value(r.local[0]) > 0.0);
    /// ```
    pub fn value(&self, p: DVec2) -> f64 {
        if self.lit(p) {
            self.lambert_at::<f64>(p)
        } else {
            0.0
        }
    }

    /// Value, exact gradient and exact Hessian at local point `p`, with
    /// respect to the frame's coordinates (all zero where unlit).
    ///
    /// ```
    /// use penumbra::events::Receiver;
    /// use penumbra::interpolation::structured::UnoccludedField;
    /// let scene = penumbra::scene::builtin::load("cornell-box", 0).unwrap();
    /// let r = Receiver::new(&scene, 0);
    /// let f = UnoccludedField::new(&scene, &r).unwrap();
    /// let j = f.derivatives(r.local[0]);
    /// assert_eq!(j.value, f.value(r.local[0]));
    /// assert_eq!(j.hessian.x_axis.y, j.hessian.y_axis.x);
    /// ```
    pub fn derivatives(&self, p: DVec2) -> Local2 {
        if !self.lit(p) {
            return Local2 {
                value: 0.0,
                gradient: DVec2::ZERO,
                hessian: DMat2::ZERO,
            };
        }
        let e: Hyper3 = self.lambert_at(p);
        let (u, v) = (self.receiver.frame.u, self.receiver.frame.v);
        let (hu, hv) = (e.h * u, e.h * v);
        // The Hessian is symmetric up to rounding; its two mixed entries are
        // averaged so that the 2D one is exactly symmetric.
        let uv = 0.5 * (u.dot(hv) + v.dot(hu));
        Local2 {
            value: e.v,
            gradient: DVec2::new(e.d.dot(u), e.d.dot(v)),
            hessian: DMat2::from_cols(DVec2::new(u.dot(hu), uv), DVec2::new(uv, v.dot(hv))),
        }
    }

    /// The second derivative at `p` along the unit direction `dir`.
    pub(super) fn curvature(&self, p: DVec2, dir: DVec2) -> f64 {
        dir.dot(self.derivatives(p).hessian * dir)
    }
}
