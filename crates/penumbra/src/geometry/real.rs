//! Scalars that carry their own gradient: forward-mode automatic differentiation.
//!
//! Irradiance and its gradient come from one evaluation (`docs/ARCHITECTURE.md`,
//! *Irradiance and gradient*):
//! the kernels of [`crate::irradiance`] are generic over [`Real`], evaluated with
//! `f64` for the value alone and with [`Dual3`] (value plus the three partial
//! derivatives with respect to the receiver point) for the gradient. This is
//! exact differentiation of the same formula, not a finite difference. We write
//! this small type ourselves rather than take `num-dual` so that it stays a
//! plain `Copy` struct over glam's `DVec3`, fully inlined on the hot path.

use std::ops::{Add, Div, Mul, Neg, Sub};

use glam::{DMat3, DVec3};

/// A real number type the irradiance kernels can be evaluated with.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Mul<f64, Output = Self>
{
    /// A constant (zero derivative).
    fn constant(x: f64) -> Self;
    /// The value, derivatives dropped.
    fn value(self) -> f64;
    /// Square root.
    fn sqrt(self) -> Self;
    /// `atan2(self, x)`.
    fn atan2(self, x: Self) -> Self;
    /// The receiver point in this number type: a constant for the value
    /// alone, the differentiation variable for [`Dual3`].
    fn point(p: DVec3) -> V3<Self>;
}

impl Real for f64 {
    #[inline]
    fn constant(x: f64) -> Self {
        x
    }
    #[inline]
    fn value(self) -> f64 {
        self
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline]
    fn atan2(self, x: Self) -> Self {
        f64::atan2(self, x)
    }
    #[inline]
    fn point(p: DVec3) -> V3<Self> {
        V3::constant(p)
    }
}

/// The vector-space operations of a jet (a value with its derivatives):
/// `+`, `-`, negation and scaling by an `f64` act on the value and on every
/// derivative alike; adding an `f64` moves the value only.
macro_rules! jet_linear_ops {
    ($jet:ident { $($part:ident),+ }) => {
        impl Add for $jet {
            type Output = Self;
            #[inline]
            fn add(self, o: Self) -> Self {
                $jet { $($part: self.$part + o.$part),+ }
            }
        }
        impl Sub for $jet {
            type Output = Self;
            #[inline]
            fn sub(self, o: Self) -> Self {
                $jet { $($part: self.$part - o.$part),+ }
            }
        }
        impl Neg for $jet {
            type Output = Self;
            #[inline]
            fn neg(self) -> Self {
                $jet { $($part: -self.$part),+ }
            }
        }
        impl Mul<f64> for $jet {
            type Output = Self;
            #[inline]
            fn mul(self, o: f64) -> Self {
                $jet { $($part: self.$part * o),+ }
            }
        }
        impl Add<f64> for $jet {
            type Output = Self;
            #[inline]
            fn add(self, o: f64) -> Self {
                $jet { v: self.v + o, ..self }
            }
        }
    };
}

/// A value with its gradient with respect to a 3D point: `(v, dv/dx, dv/dy, dv/dz)`.
///
/// ```
/// use penumbra::irradiance::real::{Dual3, Real};
/// use glam::DVec3;
/// let x = Dual3::variable(3.0, 0); // d/dx of x is (1, 0, 0)
/// let y = x * x + 1.0;              // y = x^2 + 1
/// assert_eq!(y.v, 10.0);
/// assert_eq!(y.d, DVec3::new(6.0, 0.0, 0.0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual3 {
    /// Value.
    pub v: f64,
    /// Gradient.
    pub d: DVec3,
}

impl Dual3 {
    /// Coordinate `axis` of the differentiation point, with value `v`.
    pub fn variable(v: f64, axis: usize) -> Self {
        let mut d = DVec3::ZERO;
        d[axis] = 1.0;
        Dual3 { v, d }
    }
}

jet_linear_ops!(Dual3 { v, d });

impl Mul for Dual3 {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Dual3 {
            v: self.v * o.v,
            d: self.d * o.v + o.d * self.v,
        }
    }
}
impl Div for Dual3 {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.v;
        Dual3 {
            v: self.v * inv,
            d: (self.d - o.d * (self.v * inv)) * inv,
        }
    }
}

impl Real for Dual3 {
    #[inline]
    fn constant(x: f64) -> Self {
        Dual3 {
            v: x,
            d: DVec3::ZERO,
        }
    }
    #[inline]
    fn value(self) -> f64 {
        self.v
    }
    #[inline]
    fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        let k = if s > 0.0 { 0.5 / s } else { 0.0 };
        Dual3 {
            v: s,
            d: self.d * k,
        }
    }
    #[inline]
    fn atan2(self, x: Self) -> Self {
        // d atan2(y, x) = (x dy - y dx) / (x^2 + y^2)
        let r2 = self.v * self.v + x.v * x.v;
        let k = if r2 > 0.0 { 1.0 / r2 } else { 0.0 };
        Dual3 {
            v: self.v.atan2(x.v),
            d: (self.d * x.v - x.d * self.v) * k,
        }
    }
    #[inline]
    fn point(p: DVec3) -> V3<Self> {
        point_variable(p)
    }
}

/// A 3-vector over any [`Real`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct V3<T> {
    /// x
    pub x: T,
    /// y
    pub y: T,
    /// z
    pub z: T,
}

impl<T: Real> V3<T> {
    /// A constant vector.
    #[inline]
    pub fn constant(v: DVec3) -> Self {
        V3 {
            x: T::constant(v.x),
            y: T::constant(v.y),
            z: T::constant(v.z),
        }
    }
    /// Values, derivatives dropped.
    #[inline]
    pub fn value(&self) -> DVec3 {
        DVec3::new(self.x.value(), self.y.value(), self.z.value())
    }
    /// Dot product.
    #[inline]
    pub fn dot(&self, o: &Self) -> T {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// Dot product with a constant vector.
    #[inline]
    pub fn dot_c(&self, o: DVec3) -> T {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// Cross product.
    #[inline]
    pub fn cross(&self, o: &Self) -> Self {
        V3 {
            x: self.y * o.z - self.z * o.y,
            y: self.z * o.x - self.x * o.z,
            z: self.x * o.y - self.y * o.x,
        }
    }
    /// Euclidean length.
    #[inline]
    pub fn length(&self) -> T {
        self.dot(self).sqrt()
    }
    /// `self * s`.
    #[inline]
    pub fn scale(&self, s: T) -> Self {
        V3 {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }
    /// Unit vector (the zero vector stays zero).
    #[inline]
    pub fn normalize(&self) -> Self {
        let l = self.length();
        if l.value() > 0.0 {
            let inv = T::constant(1.0) / l;
            self.scale(inv)
        } else {
            *self
        }
    }
}

impl<T: Real> Add for V3<T> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        V3 {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }
}
impl<T: Real> Sub for V3<T> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        V3 {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }
}

/// The receiver point as the differentiation variable.
pub fn point_variable(p: DVec3) -> V3<Dual3> {
    V3 {
        x: Dual3::variable(p.x, 0),
        y: Dual3::variable(p.y, 1),
        z: Dual3::variable(p.z, 2),
    }
}

/// A value with its gradient and Hessian with respect to a 3D point:
/// second-order forward-mode differentiation, for the curvature of
/// irradiance (the inflection points of paper Sec. IV's structured sampling)
/// and Newton steps on its gradient.
///
/// Every operation applies the second-order chain rule, so the Hessian is
/// the exact one of the evaluated formula, not a finite difference.
///
/// ```
/// use penumbra::irradiance::real::{Hyper3, Real};
/// use glam::{DMat3, DVec3};
/// let x = Hyper3::variable(3.0, 0);
/// let y = Hyper3::variable(2.0, 1);
/// let f = x * x * y; // f = x^2 y
/// assert_eq!(f.v, 18.0);
/// assert_eq!(f.d, DVec3::new(12.0, 9.0, 0.0));
/// // d2f/dx2 = 2y, d2f/dxdy = 2x.
/// assert_eq!(f.h, DMat3::from_cols(
///     DVec3::new(4.0, 6.0, 0.0), DVec3::new(6.0, 0.0, 0.0), DVec3::ZERO));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hyper3 {
    /// Value.
    pub v: f64,
    /// Gradient.
    pub d: DVec3,
    /// Hessian (symmetric).
    pub h: DMat3,
}

/// `a b^T + b a^T`: the symmetric outer product of the second-order
/// product and chain rules.
#[inline]
fn sym_outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x + b * a.x, a * b.y + b * a.y, a * b.z + b * a.z)
}

/// `a a^T`.
#[inline]
fn outer(a: DVec3) -> DMat3 {
    DMat3::from_cols(a * a.x, a * a.y, a * a.z)
}

impl Hyper3 {
    /// Coordinate `axis` of the differentiation point, with value `v`.
    ///
    /// ```
    /// use penumbra::irradiance::real::Hyper3;
    /// let z = Hyper3::variable(5.0, 2);
    /// assert_eq!((z.v, z.d.z, z.h.z_axis.z), (5.0, 1.0, 0.0));
    /// ```
    pub fn variable(v: f64, axis: usize) -> Self {
        let mut d = DVec3::ZERO;
        d[axis] = 1.0;
        Hyper3 {
            v,
            d,
            h: DMat3::ZERO,
        }
    }

    /// `f(self)` for a scalar function with value `f0`, first derivative
    /// `f1` and second derivative `f2` at `self.v`.
    #[inline]
    fn chain(self, f0: f64, f1: f64, f2: f64) -> Self {
        Hyper3 {
            v: f0,
            d: self.d * f1,
            h: self.h * f1 + outer(self.d) * f2,
        }
    }
}

jet_linear_ops!(Hyper3 { v, d, h });

impl Mul for Hyper3 {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Hyper3 {
            v: self.v * o.v,
            d: self.d * o.v + o.d * self.v,
            h: self.h * o.v + o.h * self.v + sym_outer(self.d, o.d),
        }
    }
}
impl Div for Hyper3 {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        // a / b = a * (1 / b), with (1/x)' = -1/x^2 and (1/x)'' = 2/x^3.
        let inv = 1.0 / o.v;
        self * o.chain(inv, -inv * inv, 2.0 * inv * inv * inv)
    }
}

impl Real for Hyper3 {
    #[inline]
    fn constant(x: f64) -> Self {
        Hyper3 {
            v: x,
            d: DVec3::ZERO,
            h: DMat3::ZERO,
        }
    }
    #[inline]
    fn value(self) -> f64 {
        self.v
    }
    #[inline]
    fn sqrt(self) -> Self {
        // As for Dual3, the derivatives of sqrt at 0 are taken as 0.
        let s = self.v.sqrt();
        if s > 0.0 {
            self.chain(s, 0.5 / s, -0.25 / (s * s * s))
        } else {
            Hyper3::constant(s)
        }
    }
    #[inline]
    fn atan2(self, x: Self) -> Self {
        // With r2 = x^2 + y^2: d/dy = x / r2, d/dx = -y / r2,
        // d2/dy2 = -2xy / r2^2 = -d2/dx2, d2/dxdy = (y^2 - x^2) / r2^2.
        let (yv, xv) = (self.v, x.v);
        let r2 = yv * yv + xv * xv;
        if !(r2 > 0.0) {
            return Hyper3::constant(yv.atan2(xv));
        }
        let (k, k2) = (1.0 / r2, 1.0 / (r2 * r2));
        let (fy, fx) = (xv * k, -yv * k);
        let (fyy, fxy) = (-2.0 * xv * yv * k2, (yv * yv - xv * xv) * k2);
        Hyper3 {
            v: yv.atan2(xv),
            d: self.d * fy + x.d * fx,
            h: self.h * fy
                + x.h * fx
                + (outer(self.d) - outer(x.d)) * fyy
                + sym_outer(self.d, x.d) * fxy,
        }
    }
    #[inline]
    fn point(p: DVec3) -> V3<Self> {
        V3 {
            x: Hyper3::variable(p.x, 0),
            y: Hyper3::variable(p.y, 1),
            z: Hyper3::variable(p.z, 2),
        }
    }
}
