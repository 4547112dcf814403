//! Interpolation and quadrature over blade stations.

/// Piecewise-linear interpolation of `ys` over strictly increasing `xs`, held
/// constant beyond the first and last point.
///
/// ```
/// let y = liftprop::interp::linear_clamped(&[0.0, 1.0], &[2.0, 4.0], 0.25);
/// assert_eq!(y, 2.5);
/// ```
pub fn linear_clamped(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    debug_assert_eq!(xs.len(), ys.len());
    let n = xs.len();
    if n == 0 {
        return f64::NAN;
    }
    if x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let k = xs.partition_point(|&xi| xi <= x).clamp(1, n - 1);
    let t = (x - xs[k - 1]) / (xs[k] - xs[k - 1]);
    ys[k - 1] + t * (ys[k] - ys[k - 1])
}

/// ∫_a^b f(x) g(x) dx where f is the clamped piecewise-linear interpolant of
/// (`xs`, `fs`) and g is affine (`g(x) = g0 + g1 x`). Exact: on each piece the
/// integrand is quadratic and Simpson's rule integrates it without error.
pub fn integrate_linear_times_affine(
    xs: &[f64],
    fs: &[f64],
    a: f64,
    b: f64,
    g0: f64,
    g1: f64,
) -> f64 {
    if b <= a || xs.is_empty() {
        return 0.0;
    }
    // Breakpoints: a, the stations inside (a, b), b.
    let mut pts = Vec::with_capacity(xs.len() + 2);
    pts.push(a);
    pts.extend(xs.iter().copied().filter(|&x| x > a && x < b));
    pts.push(b);
    let f = |x: f64| linear_clamped(xs, fs, x) * (g0 + g1 * x);
    pts.windows(2)
        .map(|w| {
            let (l, r) = (w[0], w[1]);
            (r - l) / 6.0 * (f(l) + 4.0 * f(0.5 * (l + r)) + f(r))
        })
        .sum()
}

/// Where a point lies relative to an interpolant's knots.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Piece {
    /// At or before the first knot.
    Below,
    /// Between knots k and k + 1.
    Inside(usize),
    /// At or after the last knot.
    Above,
}

/// Akima's piecewise cubic interpolation (Akima 1970, J. ACM 17(4)): C¹,
/// local, and free of the overshoot of a global cubic spline near the kinks of
/// a polar (stall). The slope at a knot is the weighted mean of the two
/// neighbouring secant slopes, weighted by the differences of the secants on
/// the far sides; the ends use Akima's extrapolated secants.
///
/// ```
/// use liftprop::interp::Akima;
/// let a = Akima::new(&[0.0, 1.0, 2.0, 3.0], &[0.0, 2.0, 4.0, 6.0]).unwrap();
/// assert!((a.eval(1.5) - 3.0).abs() < 1e-14); // linear data are reproduced
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Akima {
    x: Vec<f64>,
    y: Vec<f64>,
    /// Slope at each knot.
    t: Vec<f64>,
}

impl Akima {
    /// Builds the interpolant; `None` unless `x` is strictly increasing with
    /// at least two points and all values are finite.
    pub fn new(x: &[f64], y: &[f64]) -> Option<Akima> {
        let n = x.len();
        if n < 2 || y.len() != n || x.iter().chain(y).any(|v| !v.is_finite()) {
            return None;
        }
        if x.windows(2).any(|w| w[1] <= w[0]) {
            return None;
        }
        // Secant slopes m[2..n+1], with two extrapolated ones at each end.
        let mut m = vec![0.0; n + 3];
        for i in 0..n - 1 {
            m[i + 2] = (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
        }
        if n == 2 {
            let s = m[2];
            return Some(Akima {
                x: x.to_vec(),
                y: y.to_vec(),
                t: vec![s, s],
            });
        }
        m[1] = 2.0 * m[2] - m[3];
        m[0] = 2.0 * m[1] - m[2];
        m[n + 1] = 2.0 * m[n] - m[n - 1];
        m[n + 2] = 2.0 * m[n + 1] - m[n];
        let t = (0..n)
            .map(|i| {
                // Knot i sits between secants m[i+1] (left) and m[i+2] (right).
                let w1 = (m[i + 3] - m[i + 2]).abs();
                let w2 = (m[i + 1] - m[i]).abs();
                if w1 + w2 > 1e-12 * (m[i + 1].abs() + m[i + 2].abs()).max(f64::MIN_POSITIVE) {
                    (w1 * m[i + 1] + w2 * m[i + 2]) / (w1 + w2)
                } else {
                    0.5 * (m[i + 1] + m[i + 2])
                }
            })
            .collect();
        Some(Akima {
            x: x.to_vec(),
            y: y.to_vec(),
            t,
        })
    }

    /// The knots.
    pub fn knots(&self) -> &[f64] {
        &self.x
    }

    /// The slope at each knot (Akima's weighted secants).
    pub fn knot_slopes(&self) -> &[f64] {
        &self.t
    }

    /// Value and first derivative at `x`, clamped to the knot range (constant
    /// value, zero slope outside).
    pub fn eval_with_slope(&self, x: f64) -> (f64, f64) {
        self.eval_in(self.locate(x), x)
    }

    /// Where `x` lies: the piece index for [`Self::eval_in`]. Interpolants on
    /// the same knots (c_l, c_d, c_m of one polar) can share one search.
    pub fn locate(&self, x: f64) -> Piece {
        let n = self.x.len();
        if x <= self.x[0] {
            Piece::Below
        } else if x >= self.x[n - 1] {
            Piece::Above
        } else {
            Piece::Inside(self.x.partition_point(|&xi| xi <= x).clamp(1, n - 1) - 1)
        }
    }

    /// Value and slope at `x` in the piece found by [`Self::locate`] (on an
    /// interpolant with the same knots).
    pub fn eval_in(&self, piece: Piece, x: f64) -> (f64, f64) {
        let n = self.x.len();
        let k = match piece {
            Piece::Below => {
                return (self.y[0], if x == self.x[0] { self.t[0] } else { 0.0 });
            }
            Piece::Above => {
                return (
                    self.y[n - 1],
                    if x == self.x[n - 1] {
                        self.t[n - 1]
                    } else {
                        0.0
                    },
                );
            }
            Piece::Inside(k) => k,
        };
        let h = self.x[k + 1] - self.x[k];
        let s = (x - self.x[k]) / h;
        let (y0, y1) = (self.y[k], self.y[k + 1]);
        let (t0, t1) = (self.t[k] * h, self.t[k + 1] * h);
        // Cubic Hermite basis.
        let s2 = s * s;
        let s3 = s2 * s;
        let v = (2.0 * s3 - 3.0 * s2 + 1.0) * y0
            + (s3 - 2.0 * s2 + s) * t0
            + (-2.0 * s3 + 3.0 * s2) * y1
            + (s3 - s2) * t1;
        let d = ((6.0 * s2 - 6.0 * s) * y0
            + (3.0 * s2 - 4.0 * s + 1.0) * t0
            + (-6.0 * s2 + 6.0 * s) * y1
            + (3.0 * s2 - 2.0 * s) * t1)
            / h;
        (v, d)
    }

    /// The knot slopes (the Hermite data with the knots and values), for
    /// evaluating several interpolants on the same knots with one basis.
    pub fn slopes(&self) -> &[f64] {
        &self.t
    }

    /// Value at `x` (see [`Self::eval_with_slope`]).
    pub fn eval(&self, x: f64) -> f64 {
        self.eval_with_slope(x).0
    }

    /// The value at a point located once for all interpolants on these
    /// knots ([`HermitePoint::at`]): [`Self::eval`]'s value, the same
    /// arithmetic, without the search and the slope.
    pub fn value_at(&self, p: &HermitePoint) -> f64 {
        let y = &self.y;
        match *p {
            HermitePoint::Below => y[0],
            HermitePoint::Above => y[y.len() - 1],
            HermitePoint::Inside { k, h, basis: b } => {
                let t = &self.t;
                b[0] * y[k] + b[1] * (t[k] * h) + b[2] * y[k + 1] + b[3] * (t[k + 1] * h)
            }
        }
    }
}

/// Where a point lies among a set of knots, with the cubic Hermite basis of
/// its piece: one search and one basis for every interpolant on those knots
/// evaluated there ([`Akima::value_at`]; the loads of several components,
/// the profiles of many quantities over the radius).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HermitePoint {
    /// At or below the first knot (the first value).
    Below,
    /// At or above the last knot (the last value).
    Above,
    /// In piece k (between knots k and k + 1, of length h) with the basis
    /// (h₀₀, h₁₀, h₀₁, h₁₁) at its local coordinate.
    Inside { k: usize, h: f64, basis: [f64; 4] },
}

impl HermitePoint {
    /// [`Akima::locate`] of `x` on `knots` (strictly increasing) and the
    /// basis of [`Akima::eval_in`] there.
    pub fn at(knots: &[f64], x: f64) -> HermitePoint {
        let n = knots.len();
        if n < 2 || x <= knots[0] {
            return HermitePoint::Below;
        }
        if x >= knots[n - 1] {
            return HermitePoint::Above;
        }
        let k = knots.partition_point(|&xi| xi <= x).clamp(1, n - 1) - 1;
        let h = knots[k + 1] - knots[k];
        let s = (x - knots[k]) / h;
        let s2 = s * s;
        let s3 = s2 * s;
        HermitePoint::Inside {
            k,
            h,
            basis: [
                2.0 * s3 - 3.0 * s2 + 1.0,
                s3 - 2.0 * s2 + s,
                -2.0 * s3 + 3.0 * s2,
                s3 - s2,
            ],
        }
    }
}

/// A root of `f` in [a, b] by Brent's method (Brent 1973, *Algorithms for
/// Minimization without Derivatives*, ch. 4): bisection safety with inverse
/// quadratic / secant steps. `f(a)` and `f(b)` must differ in sign (or one be
/// zero); otherwise `None`. Stops when the bracket is below `tol` (absolute)
/// or after `max_iter` steps, returning the best point and its iteration count.
pub fn brent(
    mut f: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    tol: f64,
    max_iter: usize,
) -> Option<(f64, usize)> {
    let (mut a, mut b) = (a, b);
    let (mut fa, mut fb) = (f(a), f(b));
    if !(fa.is_finite() && fb.is_finite()) || fa * fb > 0.0 {
        return None;
    }
    if fa == 0.0 {
        return Some((a, 0));
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for it in 1..=max_iter {
        if fb * fc > 0.0 {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            return Some((b, it));
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = f(b);
        if !fb.is_finite() {
            return None;
        }
    }
    Some((b, max_iter))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The value at a located point equals `eval` bit for bit, inside,
    /// on the knots and outside.
    #[test]
    fn located_values_are_evals() {
        let x = [0.0, 0.4, 1.1, 1.5, 2.7];
        let a = Akima::new(&x, &[1.0, -0.3, 2.2, 2.0, 5.0]).unwrap();
        let b = Akima::new(&x, &[0.0, 1.0, 0.5, -1.0, 0.25]).unwrap();
        for k in -3..=30 {
            let s = 0.1 * k as f64;
            let p = HermitePoint::at(&x, s);
            assert_eq!(a.value_at(&p), a.eval(s), "{s}");
            assert_eq!(b.value_at(&p), b.eval(s), "{s}");
        }
    }

    #[test]
    fn linear_interpolation_and_clamping() {
        let xs = [0.0, 1.0, 3.0];
        let ys = [1.0, 3.0, -1.0];
        assert_eq!(linear_clamped(&xs, &ys, -5.0), 1.0);
        assert_eq!(linear_clamped(&xs, &ys, 0.5), 2.0);
        assert_eq!(linear_clamped(&xs, &ys, 1.0), 3.0);
        assert_eq!(linear_clamped(&xs, &ys, 2.0), 1.0);
        assert_eq!(linear_clamped(&xs, &ys, 9.0), -1.0);
    }

    const SCIPY_AKIMA: [(f64, f64); 11] = [
        (0.0, 0.0),
        (0.3, 0.24839999999999998),
        (1.0, 0.8),
        (1.7, 1.306855263157895),
        (2.5, 1.700250626566416),
        (3.2, 1.6587745301952197),
        (4.0, 1.4081189563948184),
        (4.5, 1.2),
        (5.1, 0.8796602540834848),
        (6.6, 0.28033684210526316),
        (7.0, 0.3),
    ];

    /// Values from an independent implementation: scipy 1.17
    /// `Akima1DInterpolator(x, y)` (the original Akima method, `method="akima"`)
    /// on the same data, evaluated at the same points.
    #[test]
    fn akima_matches_scipy() {
        let x = [0.0, 1.0, 2.0, 3.0, 4.5, 6.0, 7.0];
        let y = [0.0, 0.8, 1.5, 1.7, 1.2, 0.4, 0.3];
        let a = Akima::new(&x, &y).unwrap();
        for (xi, want) in SCIPY_AKIMA {
            assert!(
                (a.eval(xi) - want).abs() < 1e-12,
                "at {xi}: {} vs {want}",
                a.eval(xi)
            );
        }
    }

    #[test]
    fn akima_is_c1_and_interpolates() {
        let x = [-0.2, -0.1, 0.0, 0.05, 0.2, 0.25, 0.3];
        let y = [-0.9, -0.3, 0.4, 0.7, 1.4, 1.3, 1.0];
        let a = Akima::new(&x, &y).unwrap();
        for (i, &xi) in x.iter().enumerate() {
            assert!((a.eval(xi) - y[i]).abs() < 1e-14);
            if i > 0 && i + 1 < x.len() {
                let h = 1e-7;
                let (vl, dl) = a.eval_with_slope(xi - h);
                let (vr, dr) = a.eval_with_slope(xi + h);
                assert!((vl - vr).abs() < 1e-5, "value jump at {xi}");
                assert!((dl - dr).abs() < 1e-4, "slope jump at {xi}: {dl} vs {dr}");
            }
        }
        // The derivative is the derivative: central difference inside a piece.
        let (x0, h) = (0.12, 1e-6);
        let fd = (a.eval(x0 + h) - a.eval(x0 - h)) / (2.0 * h);
        assert!((a.eval_with_slope(x0).1 - fd).abs() < 1e-6);
        assert!(Akima::new(&[0.0, 0.0], &[1.0, 2.0]).is_none());
        assert!(Akima::new(&[0.0], &[1.0]).is_none());
    }

    #[test]
    fn brent_finds_roots() {
        // cos x = x at 0.7390851332151607 (the Dottie number).
        let (r, _) = brent(|x| x.cos() - x, 0.0, 1.0, 1e-14, 100).unwrap();
        assert!((r - 0.739_085_133_215_160_7).abs() < 1e-13);
        // x³ − 2x − 5 = 0 at 2.0945514815423265 (Wallis's example).
        let (r, it) = brent(|x| x * x * x - 2.0 * x - 5.0, 2.0, 3.0, 1e-14, 100).unwrap();
        assert!((r - 2.094_551_481_542_326_5).abs() < 1e-12 && it < 20);
        assert!(brent(|x| x * x + 1.0, -1.0, 1.0, 1e-12, 50).is_none());
    }

    #[test]
    fn integral_of_linear_times_affine_is_exact() {
        // f(x) = 1 + x on [0, 2], held at 3 up to 3; g(x) = x.
        // ∫_0^2 (1 + x) x dx = 2 + 8/3 = 14/3; ∫_2^3 3x dx = 3 (9 - 4)/2 = 7.5.
        let v = integrate_linear_times_affine(&[0.0, 2.0], &[1.0, 3.0], 0.0, 3.0, 0.0, 1.0);
        assert_relative_eq!(v, 14.0 / 3.0 + 7.5, max_relative = 1e-14);
        // Below the first station the value is held too: ∫_{-1}^0 1 dx = 1.
        let w = integrate_linear_times_affine(&[0.0, 2.0], &[1.0, 3.0], -1.0, 0.0, 1.0, 0.0);
        assert_relative_eq!(w, 1.0, max_relative = 1e-14);
    }
}
