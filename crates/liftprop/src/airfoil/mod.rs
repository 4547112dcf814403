//! Airfoil aerodynamic coefficients c_l, c_d, c_m (quarter chord) against
//! angle of attack α, Reynolds number Re and Mach number M.
//!
//! - **Tables** (XFOIL polars, one per (Re, M)) are interpolated in α with
//!   Akima splines (C¹: the linearisation differentiates c_l), then linearly
//!   in log Re within each Mach number, then linearly in Mach. Outside the
//!   tabulated Re and M ranges the nearest table is used and the result says
//!   so (`clamped`), so that the caller can warn once.
//! - **Post stall**: beyond a table's α range, to ±180°, the Viterna–Corrigan
//!   model (Viterna & Corrigan 1982, NASA CP-2230) matched to the table's last
//!   point, with C_D,max = 1.11 + 0.018 AR at AR = 10. Between 90° and 180°
//!   the flow is reversed: c_l = −0.7 c_l(180° − α) (the AirfoilPrep
//!   convention), going linearly to zero at 180°; c_d never below the table's
//!   minimum. c_m continues from the table's edge value with the change of the
//!   flat-plate moment −¼ c_n (centre of pressure at mid-chord).
//! - **Thin airfoil**: c_l = c_lα (α − α_z), constant c_d and c_m.

pub mod builtin;
pub mod xfoil;

use crate::case::{AirfoilSource, Case};
use crate::interp::{Akima, brent};

use std::f64::consts::{FRAC_PI_2, PI};

/// One polar: coefficients at one (Re, M), α in rad, sorted.
#[derive(Debug, Clone, PartialEq)]
pub struct PolarTable {
    /// Reynolds number.
    pub reynolds: f64,
    /// Mach number.
    pub mach: f64,
    /// Angle of attack, rad, strictly increasing.
    pub alpha: Vec<f64>,
    /// Lift coefficient.
    pub cl: Vec<f64>,
    /// Drag coefficient.
    pub cd: Vec<f64>,
    /// Quarter-chord moment coefficient (nose up positive).
    pub cm: Vec<f64>,
}

/// Coefficients at one operating point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients {
    /// Lift coefficient.
    pub cl: f64,
    /// Drag coefficient.
    pub cd: f64,
    /// Quarter-chord moment coefficient.
    pub cm: f64,
    /// Lift-curve slope dc_l/dα, 1/rad.
    pub cl_alpha: f64,
    /// α lies outside the tabulated range (post-stall model used).
    pub post_stall: bool,
    /// Re or M lies outside the tables (nearest table used).
    pub clamped: bool,
}

/// Derivatives of (c_l, c_d, c_m) at one operating point: with respect to
/// α (1/rad), to the Reynolds number and to the Mach number, each in the
/// order (c_l, c_d, c_m). Between tables the coefficients are linear in
/// ln Re and in M, so the Re and M derivatives are those of the bracketing
/// pieces (zero where Re or M is clamped to the tables).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Slopes {
    /// ∂(c_l, c_d, c_m)/∂α, 1/rad.
    pub alpha: [f64; 3],
    /// ∂(c_l, c_d, c_m)/∂Re.
    pub reynolds: [f64; 3],
    /// ∂(c_l, c_d, c_m)/∂M.
    pub mach: [f64; 3],
}

impl Slopes {
    /// a + w (b − a) of values and slopes, with the weight's own derivative
    /// `dw` (per unit of the blended variable) added to the `Re` (`on_re`)
    /// or Mach slopes.
    fn blend(
        a: (Coefficients, Slopes),
        b: (Coefficients, Slopes),
        w: f64,
        dw: f64,
        on_re: bool,
    ) -> (Coefficients, Slopes) {
        let c = PolarSet::blend(a.0, b.0, w);
        let l = |x: [f64; 3], y: [f64; 3]| -> [f64; 3] {
            std::array::from_fn(|k| x[k] + w * (y[k] - x[k]))
        };
        let diff = [b.0.cl - a.0.cl, b.0.cd - a.0.cd, b.0.cm - a.0.cm];
        let mut s = Slopes {
            alpha: l(a.1.alpha, b.1.alpha),
            reynolds: l(a.1.reynolds, b.1.reynolds),
            mach: l(a.1.mach, b.1.mach),
        };
        let target = if on_re { &mut s.reynolds } else { &mut s.mach };
        for k in 0..3 {
            target[k] += dw * diff[k];
        }
        (c, s)
    }
}

/// Why an airfoil could not be set up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AirfoilError {
    /// A polar file that cannot be read.
    #[error(transparent)]
    File(#[from] xfoil::PolarFileError),
    /// A file could not be opened.
    #[error("cannot read polar file {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating-system error.
        message: String,
    },
    /// A table unusable for interpolation.
    #[error("{origin}: {message}")]
    Table {
        /// The file or set.
        origin: String,
        /// What is wrong.
        message: String,
    },
}

const CD_MAX: f64 = 1.11 + 0.018 * 10.0;

/// Viterna–Corrigan post-stall coefficients matched at (α_s, c_l,s, c_d,s), α_s > 0.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Viterna {
    alpha_s: f64,
    cl_s: f64,
    a2: f64,
    b2: f64,
    cd_floor: f64,
}

impl Viterna {
    fn new(alpha_s: f64, cl_s: f64, cd_s: f64, cd_floor: f64) -> Viterna {
        let (s, c) = alpha_s.sin_cos();
        Viterna {
            alpha_s,
            cl_s,
            a2: (cl_s - CD_MAX * s * c) * s / (c * c),
            b2: (cd_s - CD_MAX * s * s) / c,
            cd_floor,
        }
    }

    /// (c_l, c_d) for α ∈ (α_s, π].
    fn eval(&self, alpha: f64) -> (f64, f64) {
        let attached = |a: f64| {
            let (s, c) = a.sin_cos();
            let cl = 0.5 * CD_MAX * (2.0 * a).sin() + self.a2 * c * c / s;
            let cd = CD_MAX * s * s + self.b2 * c;
            (cl, cd.max(self.cd_floor))
        };
        if alpha <= FRAC_PI_2 {
            attached(alpha)
        } else {
            let beta = PI - alpha;
            if beta >= self.alpha_s {
                let (cl, cd) = attached(beta);
                (-0.7 * cl, cd)
            } else {
                // Reversed flow near 180°: lift back to zero linearly.
                let (_, cd) = attached(beta.max(1e-6));
                (-0.7 * self.cl_s * beta / self.alpha_s, cd)
            }
        }
    }

    /// (c_l, c_d) for α ∈ (α_s, π] and their α-derivatives (the derivative
    /// of [`Self::eval`] term by term; zero where c_d sits on its floor).
    fn eval_with_slopes(&self, alpha: f64) -> ([f64; 2], [f64; 2]) {
        let attached = |a: f64| {
            let (s, c) = a.sin_cos();
            let cl = 0.5 * CD_MAX * (2.0 * a).sin() + self.a2 * c * c / s;
            let dcl = CD_MAX * (2.0 * a).cos() - self.a2 * c * (2.0 * s * s + c * c) / (s * s);
            let cd = CD_MAX * s * s + self.b2 * c;
            let dcd = 2.0 * CD_MAX * s * c - self.b2 * s;
            if cd >= self.cd_floor {
                ([cl, cd], [dcl, dcd])
            } else {
                ([cl, self.cd_floor], [dcl, 0.0])
            }
        };
        if alpha <= FRAC_PI_2 {
            attached(alpha)
        } else {
            // β = π − α: dβ/dα = −1.
            let beta = PI - alpha;
            if beta >= self.alpha_s {
                let ([cl, cd], [dcl, dcd]) = attached(beta);
                ([-0.7 * cl, cd], [0.7 * dcl, -dcd])
            } else {
                let ([_, cd], [_, dcd]) = attached(beta.max(1e-6));
                let dcd = if beta > 1e-6 { -dcd } else { 0.0 };
                (
                    [-0.7 * self.cl_s * beta / self.alpha_s, cd],
                    [0.7 * self.cl_s / self.alpha_s, dcd],
                )
            }
        }
    }
}

/// One table made continuous in α over (−180°, 180°].
#[derive(Debug, Clone, PartialEq)]
pub struct Polar {
    /// The table.
    pub table: PolarTable,
    cl: Akima,
    cd: Akima,
    cm: Akima,
    /// Per knot (c_l, c_l', c_d, c_d', c_m, c_m') of the three splines side
    /// by side (they share their knots): one search and one cubic Hermite
    /// basis for all three, the same arithmetic as [`Akima::eval_in`].
    packed: Vec<[f64; 6]>,
    /// (n − 1)/(α_max − α_min), 1/rad: the knot index per radian of a
    /// uniform table, the first guess of the knot search.
    knots_per_rad: f64,
    upper: Viterna,
    lower: Viterna,
}

fn wrap(alpha: f64) -> f64 {
    let a = (alpha + PI).rem_euclid(2.0 * PI) - PI;
    if a == -PI { PI } else { a }
}

impl Polar {
    /// Interpolants for a table; its α range must lie within (−90°, 90°).
    pub fn new(table: PolarTable, origin: &str) -> Result<Polar, AirfoilError> {
        let bad = |m: String| AirfoilError::Table {
            origin: origin.to_string(),
            message: m,
        };
        let mk = |y: &[f64], name: &str| {
            Akima::new(&table.alpha, y).ok_or_else(|| {
                bad(format!(
                    "{name} cannot be interpolated (α must increase, values finite)"
                ))
            })
        };
        let (lo, hi) = (table.alpha[0], *table.alpha.last().unwrap_or(&0.0));
        if lo <= -FRAC_PI_2 || hi >= FRAC_PI_2 || table.alpha.len() < 2 {
            return Err(bad(
                "the α range must lie within (−90°, 90°) with at least 2 angles".into(),
            ));
        }
        if lo >= 0.0 || hi <= 0.0 {
            return Err(bad(format!(
                "the table's angles of attack run from {:.1}° to {:.1}°; expected angles on \
                 both sides of 0° (XFOIL sweeps up from 0°, then down: is the file truncated?)",
                lo.to_degrees(),
                hi.to_degrees()
            )));
        }
        let n = table.alpha.len();
        let cd_floor = table.cd.iter().copied().fold(f64::INFINITY, f64::min);
        let upper = Viterna::new(hi, table.cl[n - 1], table.cd[n - 1], cd_floor);
        let lower = Viterna::new(-lo, -table.cl[0], table.cd[0], cd_floor);
        let (cl, cd, cm) = (
            mk(&table.cl, "CL")?,
            mk(&table.cd, "CD")?,
            mk(&table.cm, "CM")?,
        );
        let (tl, td, tm) = (cl.knot_slopes(), cd.knot_slopes(), cm.knot_slopes());
        let packed = (0..n)
            .map(|k| [table.cl[k], tl[k], table.cd[k], td[k], table.cm[k], tm[k]])
            .collect();
        Ok(Polar {
            cl,
            cd,
            cm,
            packed,
            knots_per_rad: (n - 1) as f64 / (hi - lo),
            upper,
            lower,
            table,
        })
    }

    fn post_stall(&self, a: f64) -> (f64, f64) {
        if a > 0.0 {
            self.upper.eval(a)
        } else {
            let (cl, cd) = self.lower.eval(-a);
            (-cl, cd)
        }
    }

    fn flat_plate_cm(a: f64, cl: f64, cd: f64) -> f64 {
        -0.25 * (cl * a.cos() + cd * a.sin())
    }

    /// The last knot k ≤ n − 2 with α_k ≤ `a`, for α_0 < `a` < α_{n−1}:
    /// what `partition_point` gives, found from the knot a uniform table
    /// would have there. XFOIL sweeps α in even steps (a few unconverged
    /// angles missing), so the guess is the knot or next to it, where the
    /// bisection of a 100-angle table takes seven steps of unpredictable
    /// branches; an uneven table falls back to the bisection.
    fn knot_below(&self, a: f64) -> usize {
        let x = &self.table.alpha;
        let n = x.len();
        // `as` saturates: a NaN or negative product gives 0.
        let mut k = (((a - x[0]) * self.knots_per_rad) as usize).min(n - 2);
        for _ in 0..4 {
            if x[k] > a {
                k -= 1;
            } else if x[k + 1] <= a {
                k += 1;
            } else {
                return k;
            }
        }
        x.partition_point(|&xi| xi <= a).clamp(1, n - 1) - 1
    }

    /// (c_l, c_d, c_m) and their α-derivatives at `a` within the table's
    /// range: the three Akima splines evaluated as [`Akima::eval_in`] does
    /// (bit for bit), with one search and one Hermite basis.
    fn tabulated(&self, a: f64) -> ([f64; 3], [f64; 3]) {
        let x = &self.table.alpha;
        let n = x.len();
        let at_knot = |k: usize, on: bool| {
            let p = &self.packed[k];
            let d = if on { [p[1], p[3], p[5]] } else { [0.0; 3] };
            ([p[0], p[2], p[4]], d)
        };
        if a <= x[0] {
            return at_knot(0, a == x[0]);
        }
        if a >= x[n - 1] {
            return at_knot(n - 1, a == x[n - 1]);
        }
        let k = self.knot_below(a);
        let h = x[k + 1] - x[k];
        let s = (a - x[k]) / h;
        let s2 = s * s;
        let s3 = s2 * s;
        let b = [
            2.0 * s3 - 3.0 * s2 + 1.0,
            s3 - 2.0 * s2 + s,
            -2.0 * s3 + 3.0 * s2,
            s3 - s2,
        ];
        let db = [
            6.0 * s2 - 6.0 * s,
            3.0 * s2 - 4.0 * s + 1.0,
            -6.0 * s2 + 6.0 * s,
            3.0 * s2 - 2.0 * s,
        ];
        let (p, q) = (&self.packed[k], &self.packed[k + 1]);
        let mut v = [0.0; 3];
        let mut d = [0.0; 3];
        for i in 0..3 {
            let (y0, t0, y1, t1) = (p[2 * i], p[2 * i + 1] * h, q[2 * i], q[2 * i + 1] * h);
            v[i] = b[0] * y0 + b[1] * t0 + b[2] * y1 + b[3] * t1;
            d[i] = (db[0] * y0 + db[1] * t0 + db[2] * y1 + db[3] * t1) / h;
        }
        (v, d)
    }

    /// The post-stall model at `a` outside the table with its α-derivatives
    /// (analytic: the derivative of [`Self::eval`]'s post-stall branch).
    fn post_stall_with_slopes(&self, a: f64) -> ([f64; 3], [f64; 3]) {
        let t = &self.table;
        let hi = t.alpha[t.alpha.len() - 1];
        let ([cl, cd], [dcl, dcd]) = if a > 0.0 {
            self.upper.eval_with_slopes(a)
        } else {
            let ([cl, cd], [dcl, dcd]) = self.lower.eval_with_slopes(-a);
            ([-cl, cd], [dcl, -dcd])
        };
        let (edge, cm_edge) = if a > hi {
            (hi, t.cm[t.cm.len() - 1])
        } else {
            (t.alpha[0], t.cm[0])
        };
        let (cle, cde) = self.post_stall(edge + 1e-12 * edge.signum());
        let cm = cm_edge + Self::flat_plate_cm(a, cl, cd) - Self::flat_plate_cm(edge, cle, cde);
        let (sa, ca) = a.sin_cos();
        let dcm = -0.25 * (dcl * ca - cl * sa + dcd * sa + cd * ca);
        ([cl, cd, cm], [dcl, dcd, dcm])
    }

    /// Coefficients at α (rad, any value: wrapped to (−π, π]).
    pub fn eval(&self, alpha: f64) -> Coefficients {
        let a = wrap(alpha);
        let t = &self.table;
        let (lo, hi) = (t.alpha[0], t.alpha[t.alpha.len() - 1]);
        if (lo..=hi).contains(&a) {
            let ([cl, cd, cm], [dcl, ..]) = self.tabulated(a);
            return Coefficients {
                cl,
                cd,
                cm,
                cl_alpha: dcl,
                post_stall: false,
                clamped: false,
            };
        }
        let (cl, cd) = self.post_stall(a);
        let (edge, cm_edge) = if a > hi {
            (hi, t.cm[t.cm.len() - 1])
        } else {
            (lo, t.cm[0])
        };
        let (cle, cde) = self.post_stall(edge + 1e-12 * edge.signum());
        let cm = cm_edge + Self::flat_plate_cm(a, cl, cd) - Self::flat_plate_cm(edge, cle, cde);
        let h = 1e-6;
        let cl_alpha = (self.post_stall(a + h).0 - self.post_stall(a - h).0) / (2.0 * h);
        Coefficients {
            cl,
            cd,
            cm,
            cl_alpha,
            post_stall: true,
            clamped: false,
        }
    }
}

impl Polar {
    /// Coefficients at α (rad) and their α-derivatives (c_l, c_d, c_m), 1/rad:
    /// those of the splines in the tabulated range, of the post-stall model
    /// outside it (there `cl_alpha` is the model's derivative too, where
    /// [`Self::eval`] gives a central difference).
    pub fn eval_with_slopes(&self, alpha: f64) -> (Coefficients, [f64; 3]) {
        self.eval_with_slopes_wrapped(wrap(alpha))
    }

    /// [`Self::eval_with_slopes`] at `a` already wrapped to (−π, π] (a set
    /// of polars wraps once for all its tables).
    fn eval_with_slopes_wrapped(&self, a: f64) -> (Coefficients, [f64; 3]) {
        let t = &self.table;
        let (lo, hi) = (t.alpha[0], t.alpha[t.alpha.len() - 1]);
        let inside = (lo..=hi).contains(&a);
        let ([cl, cd, cm], d) = if inside {
            self.tabulated(a)
        } else {
            self.post_stall_with_slopes(a)
        };
        let c = Coefficients {
            cl,
            cd,
            cm,
            cl_alpha: d[0],
            post_stall: !inside,
            clamped: false,
        };
        (c, d)
    }
}

/// Polars over (Re, M): tables grouped by Mach number, each group sorted by Re.
#[derive(Debug, Clone, PartialEq)]
pub struct PolarSet {
    /// (Mach, polars sorted by Re), sorted by Mach.
    groups: Vec<(f64, Vec<Polar>)>,
    /// The groups' Mach numbers (for bracketing without allocation).
    machs: Vec<f64>,
    /// ln Re of each group's polars.
    log_re: Vec<Vec<f64>>,
}

impl PolarSet {
    /// Groups polars by Mach number (equal to 1e-6) and sorts them.
    pub fn new(polars: Vec<Polar>) -> Result<PolarSet, AirfoilError> {
        if polars.is_empty() {
            return Err(AirfoilError::Table {
                origin: "polar set".into(),
                message: "no polars".into(),
            });
        }
        let mut groups: Vec<(f64, Vec<Polar>)> = Vec::new();
        for p in polars {
            match groups
                .iter_mut()
                .find(|(m, _)| (m - p.table.mach).abs() < 1e-6)
            {
                Some((_, g)) => g.push(p),
                None => groups.push((p.table.mach, vec![p])),
            }
        }
        groups.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (m, g) in &mut groups {
            g.sort_by(|a, b| a.table.reynolds.total_cmp(&b.table.reynolds));
            if g.windows(2)
                .any(|w| w[1].table.reynolds <= w[0].table.reynolds)
            {
                return Err(AirfoilError::Table {
                    origin: "polar set".into(),
                    message: format!("two polars with the same Re at Mach {m}"),
                });
            }
        }
        let machs = groups.iter().map(|(m, _)| *m).collect();
        let log_re = groups
            .iter()
            .map(|(_, g)| g.iter().map(|p| p.table.reynolds.ln()).collect())
            .collect();
        Ok(PolarSet {
            groups,
            machs,
            log_re,
        })
    }

    /// Every polar of the set.
    pub fn polars(&self) -> impl Iterator<Item = &Polar> {
        self.groups.iter().flat_map(|(_, g)| g.iter())
    }

    /// The tabulated Reynolds-number and Mach ranges.
    pub fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let re = self
            .groups
            .iter()
            .flat_map(|(_, g)| g.iter().map(|p| p.table.reynolds));
        let (rmin, rmax) = re.fold((f64::INFINITY, 0.0f64), |(a, b), r| (a.min(r), b.max(r)));
        let m0 = self.groups[0].0;
        let m1 = self.groups[self.groups.len() - 1].0;
        ((rmin, rmax), (m0, m1))
    }

    fn blend(a: Coefficients, b: Coefficients, w: f64) -> Coefficients {
        let l = |x: f64, y: f64| x + w * (y - x);
        Coefficients {
            cl: l(a.cl, b.cl),
            cd: l(a.cd, b.cd),
            cm: l(a.cm, b.cm),
            cl_alpha: l(a.cl_alpha, b.cl_alpha),
            // A neighbour with zero weight does not count.
            post_stall: (w < 1.0 && a.post_stall) || (w > 0.0 && b.post_stall),
            clamped: (w < 1.0 && a.clamped) || (w > 0.0 && b.clamped),
        }
    }

    /// Brackets `x` in increasing `xs`: (lower index, weight of the upper, clamped).
    fn bracket(xs: &[f64], x: f64) -> (usize, f64, bool) {
        let n = xs.len();
        if n == 1 {
            return (0, 0.0, x != xs[0]);
        }
        if x <= xs[0] {
            return (0, 0.0, x < xs[0]);
        }
        if x >= xs[n - 1] {
            return (n - 2, 1.0, x > xs[n - 1]);
        }
        let k = xs.partition_point(|&v| v <= x).clamp(1, n - 1) - 1;
        (k, (x - xs[k]) / (xs[k + 1] - xs[k]), false)
    }

    fn eval_group(g: &[Polar], logs: &[f64], alpha: f64, re: f64) -> Coefficients {
        let (k, w, clamped) = Self::bracket(logs, re.max(1.0).ln());
        let a = g[k].eval(alpha);
        let mut c = if g.len() == 1 {
            a
        } else {
            Self::blend(a, g[k + 1].eval(alpha), w)
        };
        c.clamped |= clamped;
        c
    }

    /// Coefficients at α (rad), Re, M.
    pub fn eval(&self, alpha: f64, re: f64, mach: f64) -> Coefficients {
        let (k, w, clamped) = Self::bracket(&self.machs, mach);
        let a = Self::eval_group(&self.groups[k].1, &self.log_re[k], alpha, re);
        let mut c = if self.groups.len() == 1 {
            a
        } else {
            let b = Self::eval_group(&self.groups[k + 1].1, &self.log_re[k + 1], alpha, re);
            Self::blend(a, b, w)
        };
        c.clamped |= clamped;
        c
    }
}

impl PolarSet {
    /// `alpha` wrapped to (−π, π], `log_re` = ln max(Re, 1).
    fn group_with_slopes(
        g: &[Polar],
        logs: &[f64],
        alpha: f64,
        re: f64,
        log_re: f64,
    ) -> (Coefficients, Slopes) {
        let (k, w, clamped) = Self::bracket(logs, log_re);
        let one = |p: &Polar| {
            let (c, a) = p.eval_with_slopes_wrapped(alpha);
            (
                c,
                Slopes {
                    alpha: a,
                    ..Slopes::default()
                },
            )
        };
        let mut out = if g.len() == 1 {
            one(&g[k])
        } else {
            // c = c_k + w (c_k+1 − c_k), w linear in ln Re: dw/dRe = 1/(Re Δln Re).
            let dw = if clamped || re <= 1.0 {
                0.0
            } else {
                1.0 / (re * (logs[k + 1] - logs[k]))
            };
            Slopes::blend(one(&g[k]), one(&g[k + 1]), w, dw, true)
        };
        out.0.clamped |= clamped;
        out
    }

    /// Coefficients at α (rad), Re, M and their derivatives with respect to
    /// α, Re and M (see [`Slopes`]).
    pub fn eval_with_slopes(&self, alpha: f64, re: f64, mach: f64) -> (Coefficients, Slopes) {
        let (k, w, clamped) = Self::bracket(&self.machs, mach);
        let (alpha, log_re) = (wrap(alpha), re.max(1.0).ln());
        let a = Self::group_with_slopes(&self.groups[k].1, &self.log_re[k], alpha, re, log_re);
        let mut out = if self.groups.len() == 1 {
            a
        } else {
            let b = Self::group_with_slopes(
                &self.groups[k + 1].1,
                &self.log_re[k + 1],
                alpha,
                re,
                log_re,
            );
            let dw = if clamped {
                0.0
            } else {
                1.0 / (self.machs[k + 1] - self.machs[k])
            };
            Slopes::blend(a, b, w, dw, false)
        };
        out.0.clamped |= clamped;
        out
    }
}

/// An airfoil's aerodynamic model.
#[derive(Debug, Clone, PartialEq)]
pub enum AirfoilModel {
    /// Interpolated polar tables.
    Tables(PolarSet),
    /// c_l = c_lα (α − α_z), constant c_d, c_m.
    Thin {
        /// Zero-lift angle α_z, rad.
        alpha_zero: f64,
        /// Lift-curve slope, 1/rad.
        cl_alpha: f64,
        /// Drag coefficient.
        cd0: f64,
        /// Moment coefficient.
        cm0: f64,
    },
}

impl AirfoilModel {
    /// Coefficients at α (rad), Re, M.
    pub fn coefficients(&self, alpha: f64, re: f64, mach: f64) -> Coefficients {
        match self {
            AirfoilModel::Tables(set) => set.eval(alpha, re, mach),
            &AirfoilModel::Thin {
                alpha_zero,
                cl_alpha,
                cd0,
                cm0,
            } => Coefficients {
                cl: cl_alpha * (alpha - alpha_zero),
                cd: cd0,
                cm: cm0,
                cl_alpha,
                post_stall: false,
                clamped: false,
            },
        }
    }

    /// Coefficients at α (rad), Re, M with their derivatives with respect to
    /// α, Re and M (the exact linearisation differentiates the polar).
    pub fn coefficients_and_slopes(
        &self,
        alpha: f64,
        re: f64,
        mach: f64,
    ) -> (Coefficients, Slopes) {
        match self {
            AirfoilModel::Tables(set) => set.eval_with_slopes(alpha, re, mach),
            AirfoilModel::Thin { cl_alpha, .. } => (
                self.coefficients(alpha, re, mach),
                Slopes {
                    alpha: [*cl_alpha, 0.0, 0.0],
                    ..Slopes::default()
                },
            ),
        }
    }

    /// The zero-lift angle α_z at (Re, M), rad: the root of c_l(α) nearest to
    /// α = 0 between −20° and 20° (Brent's method on the interpolated polar).
    /// `None` when c_l does not change sign there.
    pub fn zero_lift_angle(&self, re: f64, mach: f64) -> Option<f64> {
        self.zero_lift_angle_from(re, mach, 0.0)
    }

    /// As [`Self::zero_lift_angle`], with Newton's method started at `start`
    /// (rad), e.g. the linear extrapolation α − c_l/c_lα from an operating
    /// point, which saves evaluations.
    pub fn zero_lift_angle_from(&self, re: f64, mach: f64, start: f64) -> Option<f64> {
        if let AirfoilModel::Thin { alpha_zero, .. } = self {
            return Some(*alpha_zero);
        }
        let f = |a: f64| self.coefficients(a, re, mach).cl;
        let step = 1f64.to_radians();
        // Newton's method with the polar's own slope: a few evaluations in
        // the linear range, accepted when it lands on a sign change within
        // ±20°.
        let mut a = if start.is_finite() && start.abs() <= 20.0 * step {
            start
        } else {
            0.0
        };
        for _ in 0..8 {
            let c = self.coefficients(a, re, mach);
            if c.cl_alpha.is_nan() || c.cl_alpha <= 0.0 {
                break;
            }
            let next = a - c.cl / c.cl_alpha;
            if (next - a).abs() < 1e-12 {
                let h = 1e-4;
                if next.abs() <= 20.0 * step && f(next - h) * f(next + h) <= 0.0 {
                    return Some(next);
                }
                break;
            }
            a = next;
            if a.abs() > 20.0 * step {
                break;
            }
        }
        // Walk outward from 0 on both sides; take the nearest sign change.
        for k in 0..20 {
            for dir in [-1.0, 1.0] {
                let a0 = dir * k as f64 * step;
                let a1 = dir * (k + 1) as f64 * step;
                if f(a0) * f(a1) <= 0.0 {
                    return brent(f, a0.min(a1), a0.max(a1), 1e-12, 100).map(|r| r.0);
                }
            }
        }
        None
    }
}

/// Largest |c_l| a polar may show without a warning. Single-element
/// airfoils reach c_l,max ≈ 1.2–2.2 (Abbott & von Doenhoff, *Theory of Wing
/// Sections*, 1959, appendix IV); multi-element high-lift sections about 3
/// (Smith, "High-lift aerodynamics", J. Aircraft 12(6), 1975). Beyond that a
/// table is not physical (a wrong column, a unit error).
pub const CL_PLAUSIBLE: f64 = 3.0;

/// Largest lift-curve slope a polar may show without a warning, as a
/// multiple of the thin-airfoil slope 2π/√(1 − M²) (thick sections reach
/// about 1.1 times it; 1.5 leaves room for the noise of XFOIL tables).
pub const CL_ALPHA_PLAUSIBLE: f64 = 1.5;

/// Warnings for airfoil models whose lift is not physical: |c_l| beyond
/// [`CL_PLAUSIBLE`], or a lift-curve slope (secant from −2° to +4°) beyond
/// [`CL_ALPHA_PLAUSIBLE`] × 2π/√(1 − M²) or not positive. `names` are the
/// airfoils' names, in the same order as `airfoils`.
pub fn plausibility(airfoils: &[AirfoilModel], names: &[&str]) -> Vec<String> {
    let mut out = Vec::new();
    let thin = |m: f64| 2.0 * PI / (1.0 - (m * m).min(0.99)).sqrt();
    for (a, name) in airfoils.iter().zip(names) {
        match a {
            AirfoilModel::Thin { cl_alpha, .. } => {
                if *cl_alpha > CL_ALPHA_PLAUSIBLE * thin(0.0) {
                    out.push(format!(
                        "airfoil {name}: cl_alpha = {cl_alpha} 1/rad is more than \
                         {CL_ALPHA_PLAUSIBLE} × 2π: not the lift of an airfoil"
                    ));
                }
            }
            AirfoilModel::Tables(set) => {
                for p in set.polars() {
                    let t = &p.table;
                    // Formatted only for a warning.
                    let at = || {
                        format!(
                            "airfoil {name}, polar at Re = {:.3e}, M = {}",
                            t.reynolds, t.mach
                        )
                    };
                    if let Some((k, cl)) =
                        t.cl.iter()
                            .enumerate()
                            .max_by(|x, y| x.1.abs().total_cmp(&y.1.abs()))
                            .filter(|(_, cl)| cl.abs() > CL_PLAUSIBLE)
                    {
                        out.push(format!(
                            "{}: c_l = {cl} at α = {:.2}° is beyond what an airfoil reaches \
                             (|c_l| <= {CL_PLAUSIBLE} even with high-lift devices); check the \
                             file's columns (alpha CL CD CDp CM)",
                            at(),
                            t.alpha[k].to_degrees()
                        ));
                    }
                    let (a0, a1) = ((-2.0f64).to_radians(), 4.0f64.to_radians());
                    if t.alpha.first().is_some_and(|&x| x <= a0)
                        && t.alpha.last().is_some_and(|&x| x >= a1)
                    {
                        let slope = (p.eval(a1).cl - p.eval(a0).cl) / (a1 - a0);
                        let limit = CL_ALPHA_PLAUSIBLE * thin(t.mach);
                        if !(slope > 0.0 && slope <= limit) {
                            out.push(format!(
                                "{}: lift-curve slope {slope:.2} 1/rad between α = −2° and +4° \
                                 is not that of an airfoil (expected 0 to {limit:.2} 1/rad, \
                                 {CL_ALPHA_PLAUSIBLE} × 2π/√(1 − M²))",
                                at()
                            ));
                        }
                    }
                }
            }
        }
    }
    out
}

/// The text of a polar file; a file that is not UTF-8 text (a binary file,
/// a file in another encoding) is an error at the line of its first bad byte.
fn text_of(bytes: Vec<u8>, origin: &str) -> Result<String, AirfoilError> {
    String::from_utf8(bytes).map_err(|e| {
        let good = e.utf8_error().valid_up_to();
        let line = 1 + e.as_bytes()[..good].iter().filter(|&&b| b == b'\n').count();
        AirfoilError::File(xfoil::PolarFileError {
            origin: origin.to_string(),
            line: Some(line),
            message: format!(
                "not a text file (byte {good} is not UTF-8 text): expected an XFOIL polar save \
                 file (the text XFOIL writes with PACC)"
            ),
        })
    })
}

/// Loads the airfoils of a case (reading polar files from disk or the shipped
/// sets), in the order of [`Case::airfoils`].
pub fn load(case: &Case) -> Result<Vec<AirfoilModel>, AirfoilError> {
    case.airfoils
        .iter()
        .map(|a| match &a.source {
            AirfoilSource::ThinAirfoil {
                alpha_zero,
                cl_alpha,
                cd0,
                cm0,
            } => Ok(AirfoilModel::Thin {
                alpha_zero: *alpha_zero,
                cl_alpha: *cl_alpha,
                cd0: *cd0,
                cm0: *cm0,
            }),
            AirfoilSource::Builtin(name) => {
                let files = builtin::polar_files(name).ok_or_else(|| AirfoilError::Table {
                    origin: name.clone(),
                    message: "no such built-in polar set".into(),
                })?;
                let polars = files
                    .iter()
                    .map(|f| Polar::new(xfoil::parse(f.text, f.name)?, f.name))
                    .collect::<Result<Vec<_>, _>>()?;
                Ok(AirfoilModel::Tables(PolarSet::new(polars)?))
            }
            AirfoilSource::Polars(paths) => {
                let polars = paths
                    .iter()
                    .map(|p| {
                        let origin = p.display().to_string();
                        let bytes = std::fs::read(p).map_err(|e| AirfoilError::Io {
                            path: origin.clone(),
                            message: e.to_string(),
                        })?;
                        let text = text_of(bytes, &origin)?;
                        Polar::new(xfoil::parse(&text, &origin)?, &origin)
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                Ok(AirfoilModel::Tables(PolarSet::new(polars)?))
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn naca4412() -> AirfoilModel {
        let polars = builtin::polar_files("naca4412")
            .unwrap()
            .iter()
            .map(|f| Polar::new(xfoil::parse(f.text, f.name).unwrap(), f.name).unwrap())
            .collect();
        AirfoilModel::Tables(PolarSet::new(polars).unwrap())
    }

    /// At a tabulated (Re, M) and α the interpolated set returns the table's
    /// numbers: NACA 4412, Re 4e5, M 0.25, α = 4° (XFOIL file row).
    #[test]
    fn tables_reproduce_their_rows() {
        let m = naca4412();
        let f = builtin::polar_files("naca4412")
            .unwrap()
            .iter()
            .find(|f| f.name == "naca4412_re4.0e5_m0.25.pol")
            .unwrap();
        let t = xfoil::parse(f.text, f.name).unwrap();
        for (i, &a) in t.alpha.iter().enumerate() {
            let c = m.coefficients(a, 4.0e5, 0.25);
            assert!((c.cl - t.cl[i]).abs() < 1e-12, "α {}", a.to_degrees());
            assert!((c.cd - t.cd[i]).abs() < 1e-12);
            assert!((c.cm - t.cm[i]).abs() < 1e-12);
            assert!(!c.clamped && !c.post_stall);
        }
    }

    /// Continuity of value and slope in α across the table and at its edges
    /// into the post-stall model; continuity in Re and M.
    #[test]
    fn coefficients_are_continuous() {
        let m = naca4412();
        let (re, mach) = (3.0e5, 0.3);
        let mut prev = m.coefficients(-PI + 1e-3, re, mach);
        let n = 20000;
        for k in 1..n {
            let a = -PI + 1e-3 + (2.0 * PI - 2e-3) * k as f64 / n as f64;
            let c = m.coefficients(a, re, mach);
            assert!(
                (c.cl - prev.cl).abs() < 0.02,
                "c_l jump at {:.2}°",
                a.to_degrees()
            );
            assert!(
                (c.cd - prev.cd).abs() < 0.02,
                "c_d jump at {:.2}°",
                a.to_degrees()
            );
            assert!(
                (c.cm - prev.cm).abs() < 0.02,
                "c_m jump at {:.2}°",
                a.to_degrees()
            );
            assert!(c.cd > 0.0);
            prev = c;
        }
        for a in [0.0f64, 0.05, 0.1] {
            let c0 = m.coefficients(a, 3.0e5, 0.3);
            let c1 = m.coefficients(a, 3.0e5 * (1.0 + 1e-6), 0.3 + 1e-6);
            assert!((c0.cl - c1.cl).abs() < 1e-5);
        }
        let c = m.coefficients(0.05, 1e4, 0.9);
        assert!(c.clamped);
    }

    /// The zero-lift angle of the NACA 4412 from XFOIL: about −4° (thin-airfoil
    /// theory for 4 % camber at 40 %: α_z = −4.15°; Abbott & von Doenhoff
    /// measured −3.8° to −4.2°). Mean slope over −2°…6° near 2π (thin-airfoil
    /// theory; XFOIL's viscous slope is typically 6.0–6.9/rad); the local slope
    /// wiggles with the laminar separation bubble at low Re.
    #[test]
    fn naca4412_zero_lift_angle_and_slope() {
        let m = naca4412();
        let az = m.zero_lift_angle(4.0e5, 0.0).unwrap();
        assert!(
            (az.to_degrees() + 4.1).abs() < 0.5,
            "α_z = {}°",
            az.to_degrees()
        );
        assert!(m.coefficients(az, 4.0e5, 0.0).cl.abs() < 1e-9);
        let (a0, a1) = ((-2.0f64).to_radians(), 6.0f64.to_radians());
        let s = (m.coefficients(a1, 4.0e5, 0.0).cl - m.coefficients(a0, 4.0e5, 0.0).cl) / (a1 - a0);
        assert!((5.9..7.0).contains(&s), "mean c_lα = {s}");
    }

    /// The guessed knot search finds the knot of the bisection
    /// (`partition_point`, the oracle) at every knot, just beside it and
    /// between knots, on every built-in table and on an uneven one (where
    /// the guess is far off and the bisection takes over).
    #[test]
    fn knot_search_agrees_with_bisection() {
        let bisection =
            |x: &[f64], a: f64| x.partition_point(|&xi| xi <= a).clamp(1, x.len() - 1) - 1;
        let mut polars: Vec<Polar> = builtin::NAMES
            .iter()
            .flat_map(|name| builtin::polar_files(name).unwrap().iter())
            .map(|f| Polar::new(xfoil::parse(f.text, f.name).unwrap(), f.name).unwrap())
            .collect();
        // Uneven: 1° steps with a cluster of 0.01° steps near stall.
        let mut alpha: Vec<f64> = (-10..=8).map(|d| f64::from(d).to_radians()).collect();
        alpha.extend((1..=50).map(|i| (8.0 + 0.01 * f64::from(i)).to_radians()));
        alpha.extend((9..=15).map(|d| f64::from(d).to_radians()));
        let m = alpha.len();
        let table = PolarTable {
            alpha: alpha.clone(),
            cl: alpha.iter().map(|a| 6.0 * a).collect(),
            cd: vec![0.01; m],
            cm: vec![-0.05; m],
            reynolds: 1e5,
            mach: 0.0,
        };
        polars.push(Polar::new(table, "uneven").unwrap());
        let mut checked = 0;
        for p in &polars {
            let x = &p.table.alpha;
            let n = x.len();
            for k in 0..n - 1 {
                let mid = 0.5 * (x[k] + x[k + 1]);
                for a in [x[k], x[k].next_up(), mid, x[k + 1].next_down()] {
                    if a > x[0] && a < x[n - 1] {
                        assert_eq!(p.knot_below(a), bisection(x, a), "α = {a}");
                        checked += 1;
                    }
                }
            }
            assert_eq!(p.knot_below(f64::NAN), bisection(x, f64::NAN));
        }
        assert!(checked > 1000, "{checked}");
    }

    #[test]
    fn viterna_is_continuous_at_its_match_point_and_symmetric_at_90() {
        let v = Viterna::new(0.3, 1.2, 0.05, 0.01);
        let (cl, cd) = v.eval(0.3 + 1e-9);
        assert!((cl - 1.2).abs() < 1e-6 && (cd - 0.05).abs() < 1e-6);
        let (cl90, cd90) = v.eval(FRAC_PI_2);
        assert!(cl90.abs() < 1e-12 && (cd90 - CD_MAX).abs() < 1e-12);
        assert_eq!(v.eval(PI).0, 0.0);
    }
}
