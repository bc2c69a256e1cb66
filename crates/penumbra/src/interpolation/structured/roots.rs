//! Zeros of a function of one variable: sign changes bracketed on equal
//! samples and refined by bisection (the boundary maximum and the
//! inflection points of Sec. IV).

/// Bisection steps on a bracket: enough to reach rounding from any bracket.
const BISECTIONS: usize = 80;

/// The zeros where `f` changes sign on `[t0, t1]`, bracketed on `samples`
/// equal steps and refined by bisection, each with whether `f` falls through
/// it. A sample where `f` is exactly zero has no sign: the bracket runs
/// between the nonzero samples around it (a symmetric receiver can put the
/// zero exactly on a sample).
pub(super) fn sign_changes(
    f: &impl Fn(f64) -> f64,
    t0: f64,
    t1: f64,
    samples: usize,
) -> Vec<(f64, bool)> {
    let mut out = Vec::new();
    let mut last: Option<(f64, f64)> = None;
    for k in 0..=samples {
        let t = t0 + (t1 - t0) * (k as f64 / samples as f64);
        let y = f(t);
        if y == 0.0 || y.is_nan() {
            continue;
        }
        if let Some((tp, yp)) = last {
            if (yp > 0.0) != (y > 0.0) {
                out.push((bisect(f, tp, t), yp > 0.0));
            }
        }
        last = Some((t, y));
    }
    out
}

/// A zero of `f` in `[a, b]` where `f(a)` and `f(b)` have opposite signs, by
/// bisection to rounding.
fn bisect(f: &impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let fa_positive = f(a) > 0.0;
    for _ in 0..BISECTIONS {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        if (f(m) > 0.0) == fa_positive {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}
