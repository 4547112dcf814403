//! Inflow through the rotor disk: advance ratios, the uniform inflow (28), the
//! linear (first-harmonic) induced inflow of the paper's section 4.3 (25)–(27)
//! with Drees' gradients or one of the classical alternatives, the wind angle
//! Φ(r, Ψ) (29), and its Fourier harmonics (30).

use std::sync::Arc;

use num_complex::Complex64;
use realfft::{RealFftPlanner, RealToComplex};

/// Helicopter advance ratio μ = v∞ cos α_H / (Ω R), eq. (14).
///
/// `v_inf` in m/s, `alpha_h` (rotor disk angle) in rad, `omega` in rad/s,
/// `radius` in m. Returns `None` for a non-rotating rotor (Ω R = 0).
///
/// ```
/// // Paper, figure 9 operating point: 22 m/s, α_H = 10°, Ω = 209 rad/s, R ≈ 0.987 m.
/// let mu = liftprop::inflow::advance_ratio(22.0, 10f64.to_radians(), 209.0, 0.987).unwrap();
/// assert!((mu - 0.105).abs() < 1e-3);
/// ```
pub fn advance_ratio(v_inf: f64, alpha_h: f64, omega: f64, radius: f64) -> Option<f64> {
    let tip_speed = omega * radius;
    (tip_speed > 0.0).then(|| v_inf * alpha_h.cos() / tip_speed)
}

/// Advance ratio perpendicular to the disk μ_z = v∞ sin α_H / (Ω R), eq. (24).
///
/// Units as [`advance_ratio`]; `None` for Ω R = 0.
pub fn axial_advance_ratio(v_inf: f64, alpha_h: f64, omega: f64, radius: f64) -> Option<f64> {
    let tip_speed = omega * radius;
    (tip_speed > 0.0).then(|| v_inf * alpha_h.sin() / tip_speed)
}

/// The mean induced inflow ratio λ₀ of (28) for a thrust coefficient c_T:
/// λ₀ = c_T / (2 √(μ² + (μ_z + λ₀)²)), solved by Brent's method on the
/// branch with the sign of c_T. `None` when no root is bracketed (the vortex
/// ring state, where μ = 0 and μ_z + λ₀ changes sign, has none).
///
/// ```
/// // Hover: λ₀ = √(c_T / 2).
/// let l = liftprop::inflow::uniform_inflow(0.008, 0.0, 0.0).unwrap();
/// assert!((l - (0.004f64).sqrt()).abs() < 1e-12);
/// ```
pub fn uniform_inflow(ct: f64, mu: f64, mu_z: f64) -> Option<f64> {
    if ct == 0.0 {
        return Some(0.0);
    }
    let g = |l: f64| l - ct / (2.0 * (mu * mu + (mu_z + l) * (mu_z + l)).sqrt());
    // g is monotonic on the branch where μ_z + λ has the sign of c_T.
    let (mut a, mut b) = if ct > 0.0 {
        ((-mu_z).max(0.0) + 1e-12, 0.1)
    } else {
        (-0.1, (-mu_z).min(0.0) - 1e-12)
    };
    for _ in 0..60 {
        if g(a) * g(b) <= 0.0 {
            break;
        }
        if ct > 0.0 {
            b *= 2.0;
        } else {
            a *= 2.0;
        }
    }
    crate::interp::brent(g, a, b, 1e-15, 200).map(|r| r.0)
}

/// Longitudinal and lateral gradients of a linear inflow model
/// λ_i = λ₀ (1 + k_x r cos Ψ + k_y r sin Ψ) (25), as functions of the wake skew
/// angle X (27) and μ. References: Drees 1949 (the paper's (26)); Coleman,
/// Feingold & Stempin 1945; White & Blake 1979; Pitt & Peters 1981 — as
/// tabulated by Chen 1990 (NASA TM-102615) and Leishman, *Principles of
/// Helicopter Aerodynamics*, table 3.1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InflowModel {
    /// k_x = (4/3)(1 − cos X − 1.8 μ²)/sin X, k_y = −2μ (26), the default.
    Drees,
    /// k_x = tan(X/2), k_y = 0.
    Coleman,
    /// k_x = √2 sin X, k_y = 0.
    WhiteBlake,
    /// k_x = (15π/23) tan(X/2), k_y = 0.
    PittPeters,
}

impl InflowModel {
    /// The model's name as the case file writes it (`analysis.inflow_model`).
    pub fn name(&self) -> &'static str {
        match self {
            InflowModel::Drees => "drees",
            InflowModel::Coleman => "coleman",
            InflowModel::WhiteBlake => "white-blake",
            InflowModel::PittPeters => "pitt-peters",
        }
    }
}

/// A linear induced inflow (25).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearInflow {
    /// Mean induced inflow ratio λ₀ (28).
    pub lambda0: f64,
    /// Longitudinal gradient k_x.
    pub kx: f64,
    /// Lateral gradient k_y.
    pub ky: f64,
    /// Wake skew angle X (27), rad.
    pub wake_skew: f64,
}

impl LinearInflow {
    /// The gradients of `model` for λ₀, μ (14), μ_z (24): X = atan(μ/(μ_z + λ₀)) (27).
    ///
    /// The skew angle is taken from the wake axis whichever way the wake
    /// leaves the disk, X = atan(μ / |μ_z + λ₀|) in [−90°, 90°]: in descent
    /// (μ_z + λ₀ < 0) the wake goes up, and (27) as printed would give
    /// X > 90°, outside the range of every model (Coleman's tan(X/2) grows
    /// without bound as X → 180°, i.e. in axial descent). The models are
    /// not meant for descent through the vortex-ring state anyway; the
    /// steady state warns about it.
    pub fn new(model: InflowModel, lambda0: f64, mu: f64, mu_z: f64) -> LinearInflow {
        let x = mu.atan2((mu_z + lambda0).abs());
        let (kx, ky) = match model {
            InflowModel::Drees => {
                let s = x.sin();
                let kx = if s.abs() < 1e-12 {
                    0.0
                } else {
                    4.0 / 3.0 * (1.0 - x.cos() - 1.8 * mu * mu) / s
                };
                (kx, -2.0 * mu)
            }
            InflowModel::Coleman => ((0.5 * x).tan(), 0.0),
            InflowModel::WhiteBlake => (std::f64::consts::SQRT_2 * x.sin(), 0.0),
            InflowModel::PittPeters => (15.0 * std::f64::consts::PI / 23.0 * (0.5 * x).tan(), 0.0),
        };
        LinearInflow {
            lambda0,
            kx,
            ky,
            wake_skew: x,
        }
    }

    /// λ_i,P at dimensionless radius r = r/R and azimuth Ψ (rad) (25).
    pub fn lambda_at(&self, r: f64, psi: f64) -> f64 {
        self.lambda0 * (1.0 + self.kx * r * psi.cos() + self.ky * r * psi.sin())
    }

    /// The wind angle Φ(r, Ψ) (29) of a rigid blade, rad:
    /// atan((μ_z + λ_i,P(r, Ψ)) / (r + μ sin Ψ)), r = r/R.
    pub fn wind_angle(&self, r: f64, psi: f64, mu: f64, mu_z: f64) -> f64 {
        (mu_z + self.lambda_at(r, psi)).atan2(r + mu * psi.sin())
    }
}

/// The air speeds a rigid blade section meets at radius r and azimuth Ψ
/// (docs/harmonic.md, the section model without the structural motion), m/s, and the rate of its
/// wind angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionInflow {
    /// Tangential speed U_T = Ωr + v∞ cos α_H sin Ψ (23), m/s.
    pub u_t: f64,
    /// Perpendicular speed U_P = v∞ sin α_H + λ_i(r, Ψ) Ω R (23), (25), m/s.
    pub u_p: f64,
    /// Radial (outward) speed of the free stream in the disk plane,
    /// v∞ cos α_H cos Ψ, m/s: with a flap slope β it adds β u_r to U_P.
    pub u_r: f64,
    /// Rate of the wind angle Φ = atan2(U_P, U_T) of the rigid blade, Φ̇ = Ω ∂Φ/∂Ψ, rad/s.
    pub phi_dot: f64,
}

/// The inflow of a rotor in forward flight: the free stream and a linear
/// induced inflow (25), seen by the rotating blade.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorInflow {
    /// The induced inflow λ_i(r, Ψ).
    pub induced: LinearInflow,
    /// Rotor speed Ω, rad/s.
    pub omega: f64,
    /// Tip radius R, m.
    pub radius: f64,
    /// In-plane free-stream speed v∞ cos α_H, m/s.
    pub v_plane: f64,
    /// Axial free-stream speed v∞ sin α_H, m/s (down through the disk).
    pub v_axial: f64,
}

impl RotorInflow {
    /// The inflow of `model` for λ₀ (28) at rotor speed Ω (rad/s), radius R (m),
    /// flight speed v∞ (m/s) and disk angle α_H (rad).
    pub fn new(
        model: InflowModel,
        lambda0: f64,
        omega: f64,
        radius: f64,
        v_inf: f64,
        alpha_h: f64,
    ) -> RotorInflow {
        let tip = omega * radius;
        let (v_plane, v_axial) = (v_inf * alpha_h.cos(), v_inf * alpha_h.sin());
        let (mu, mu_z) = if tip > 0.0 {
            (v_plane / tip, v_axial / tip)
        } else {
            (0.0, 0.0)
        };
        RotorInflow {
            induced: LinearInflow::new(model, lambda0, mu, mu_z),
            omega,
            radius,
            v_plane,
            v_axial,
        }
    }

    /// The inflow at radius `r` (m) and azimuth `psi` (rad).
    pub fn at(&self, r: f64, psi: f64) -> SectionInflow {
        let (sp, cp) = psi.sin_cos();
        self.at_trig(r, sp, cp)
    }

    /// As [`Self::at`] with sin Ψ and cos Ψ given (for azimuth grids).
    pub fn at_trig(&self, r: f64, sp: f64, cp: f64) -> SectionInflow {
        let tip = self.omega * self.radius;
        let x = r / self.radius;
        let u_t = self.omega * r + self.v_plane * sp;
        let l = &self.induced;
        let u_p = self.v_axial + l.lambda0 * (1.0 + l.kx * x * cp + l.ky * x * sp) * tip;
        let du_t = self.omega * self.v_plane * cp;
        let du_p = self.omega * tip * l.lambda0 * x * (-l.kx * sp + l.ky * cp);
        let q = u_t * u_t + u_p * u_p;
        SectionInflow {
            u_t,
            u_p,
            u_r: self.v_plane * cp,
            phi_dot: if q > 0.0 {
                (u_t * du_p - u_p * du_t) / q
            } else {
                0.0
            },
        }
    }

    /// The wind angle Φ(r, Ψ) (29) at radius `r` (m), rad.
    pub fn wind_angle(&self, r: f64, psi: f64) -> f64 {
        let f = self.at(r, psi);
        f.u_p.atan2(f.u_t)
    }

    /// Whether the inflow is the same at every azimuth: no in-plane free
    /// stream (hover, axial climb or descent), to [`AXISYMMETRIC_MU`] of the
    /// tip speed (α_H = 90° leaves v∞ cos α_H ≈ 1e-15 v∞ in floating point).
    /// The gradients k_x, k_y of every linear model vanish with μ.
    pub fn is_axisymmetric(&self) -> bool {
        let tip = self.omega * self.radius;
        self.v_plane.abs() <= AXISYMMETRIC_MU * tip
            && (self.induced.lambda0 * self.induced.kx).abs() <= AXISYMMETRIC_MU
            && (self.induced.lambda0 * self.induced.ky).abs() <= AXISYMMETRIC_MU
    }
}

/// The advance ratio μ below which the inflow counts as axisymmetric: the
/// 1P excitation is then below 1e-9 of the steady loads, far below anything
/// the models resolve.
pub const AXISYMMETRIC_MU: f64 = 1e-9;

/// What drives the periodic response of the blade.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Excitation {
    /// Oblique inflow (forward flight): a periodic excitation at 1P..nP.
    Periodic,
    /// Axisymmetric inflow (hover, axial climb or descent): no periodic
    /// excitation; the steady state is the whole response.
    Axisymmetric,
    /// In vacuo (ρ = 0): no aerodynamic loads at all; the steady
    /// (centrifugal) state is the whole response.
    InVacuo,
}

impl Excitation {
    /// The excitation of `inflow` in air of density `rho` (kg/m³).
    pub fn of(inflow: &RotorInflow, rho: f64) -> Excitation {
        if rho == 0.0 {
            Excitation::InVacuo
        } else if inflow.is_axisymmetric() {
            Excitation::Axisymmetric
        } else {
            Excitation::Periodic
        }
    }

    /// The name the JSON documents use.
    pub fn name(&self) -> &'static str {
        match self {
            Excitation::Periodic => "periodic",
            Excitation::Axisymmetric => "axisymmetric",
            Excitation::InVacuo => "in_vacuo",
        }
    }

    /// Why there is no periodic response, for users; `None` in forward flight.
    pub fn note(&self) -> Option<&'static str> {
        match self {
            Excitation::Periodic => None,
            Excitation::Axisymmetric => Some(
                "no 1P excitation: axisymmetric inflow (no in-plane free stream, as in hover or \
                 axial flight), so the steady state is the whole response",
            ),
            Excitation::InVacuo => Some(
                "no aerodynamic excitation: in vacuo (rho = 0), so the steady centrifugal state \
                 is the whole response",
            ),
        }
    }
}

/// The harmonics of a periodic signal sampled at N equally spaced azimuths
/// Ψ_n = 2πn/N: x(Ψ) = mean + Σ_i Re(x̂_i e^{j i Ψ}), i = 1..n (the complex-
/// amplitude convention of docs/conventions.md), by a real FFT (realfft).
#[derive(Debug, Clone, PartialEq)]
pub struct Harmonics {
    /// Mean value x̄.
    pub mean: f64,
    /// Complex amplitudes x̂_1..x̂_n.
    pub amplitudes: Vec<Complex64>,
}

impl Harmonics {
    /// The signal at azimuth `psi` (rad): x̄ + Σ Re(x̂_i e^{j i Ψ}).
    pub fn at(&self, psi: f64) -> f64 {
        self.mean
            + self
                .amplitudes
                .iter()
                .enumerate()
                .map(|(k, a)| (a * Complex64::from_polar(1.0, (k + 1) as f64 * psi)).re)
                .sum::<f64>()
    }

    /// The signal at `points` equally spaced azimuths 2πn/points. One table
    /// of e^{j2πk/points} serves every harmonic (e^{j i Ψ_n} is entry i·n mod
    /// points), so no trigonometric function runs per sample.
    pub fn samples(&self, points: usize) -> Vec<f64> {
        let table: Vec<Complex64> = (0..points)
            .map(|k| Complex64::from_polar(1.0, std::f64::consts::TAU * k as f64 / points as f64))
            .collect();
        self.samples_with(&table)
    }

    /// As [`Self::samples`] with a given table of e^{j2πk/points}.
    pub fn samples_with(&self, table: &[Complex64]) -> Vec<f64> {
        let points = table.len();
        let mut out = vec![self.mean; points];
        for (k, a) in self.amplitudes.iter().enumerate() {
            let step = (k + 1) % points.max(1);
            let mut at = 0;
            for x in out.iter_mut() {
                let e = table[at];
                *x += a.re * e.re - a.im * e.im;
                at += step;
                if at >= points {
                    at -= points;
                }
            }
        }
        out
    }

    /// The time derivative of the signal at rotor speed Ω (rad/s): harmonics
    /// j i Ω x̂_i, zero mean.
    pub fn derivative(&self, omega: f64) -> Harmonics {
        Harmonics {
            mean: 0.0,
            amplitudes: self
                .amplitudes
                .iter()
                .enumerate()
                .map(|(k, a)| a * Complex64::new(0.0, (k + 1) as f64 * omega))
                .collect(),
        }
    }

    /// Half the peak-to-peak range over a revolution (sampled at 8 points
    /// per period of the highest harmonic, at least 72): the alternating
    /// value of a fatigue load.
    pub fn alternating(&self) -> f64 {
        let points = (16 * self.amplitudes.len()).max(72);
        let s = self.samples(points);
        let (lo, hi) = s
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        if s.is_empty() { 0.0 } else { 0.5 * (hi - lo) }
    }
}

/// A reusable real FFT plan for one number of azimuth points.
pub struct HarmonicAnalysis {
    fft: Arc<dyn RealToComplex<f64>>,
    n: usize,
}

impl HarmonicAnalysis {
    /// A plan for `points` samples per revolution (≥ 2).
    pub fn new(points: usize) -> HarmonicAnalysis {
        let mut planner = RealFftPlanner::<f64>::new();
        HarmonicAnalysis {
            fft: planner.plan_fft_forward(points.max(2)),
            n: points.max(2),
        }
    }

    /// The mean and the first `count` harmonics of `samples` (length = points).
    /// Harmonics at or above the Nyquist order N/2 are not resolved and come
    /// back as zero.
    pub fn harmonics(&self, samples: &[f64], count: usize) -> Harmonics {
        assert_eq!(samples.len(), self.n, "one sample per azimuth point");
        let mut input = samples.to_vec();
        let mut spectrum = self.fft.make_output_vec();
        // The lengths match the plan, so the transform cannot fail.
        if self.fft.process(&mut input, &mut spectrum).is_err() {
            return Harmonics {
                mean: f64::NAN,
                amplitudes: vec![Complex64::new(f64::NAN, f64::NAN); count],
            };
        }
        let n = self.n as f64;
        let amplitudes = (1..=count)
            .map(|i| {
                if 2 * i < self.n {
                    spectrum[i] * (2.0 / n)
                } else {
                    Complex64::new(0.0, 0.0)
                }
            })
            .collect();
        Harmonics {
            mean: spectrum[0].re / n,
            amplitudes,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn advance_ratios_of_the_paper_figure_9() {
        // Paper fig. 9: μ = 0.105, μ_z = 0.018 at α_H = 10°. With v∞ = 22 m/s and
        // Ω = 209 rad/s the tip speed that gives μ = 0.105 is 22 cos10°/0.105 = 206.3 m/s;
        // then μ_z = 22 sin10°/206.3 = 0.01852, printed as 0.018.
        let a = 10f64.to_radians();
        let r = 22.0 * a.cos() / 0.105 / 209.0;
        assert_relative_eq!(
            advance_ratio(22.0, a, 209.0, r).unwrap(),
            0.105,
            max_relative = 1e-12
        );
        let mu_z = axial_advance_ratio(22.0, a, 209.0, r).unwrap();
        assert_relative_eq!(mu_z, 0.105 * a.tan(), max_relative = 1e-12);
        assert!((mu_z - 0.018).abs() < 1e-3);
    }

    /// At zero disk angle (μ_z = 0), (28) has Glauert's closed form:
    /// λ⁴ + μ²λ² − c_T²/4 = 0, λ² = (√(μ⁴ + c_T²) − μ²)/2.
    #[test]
    fn uniform_inflow_matches_glauert_closed_form() {
        for (ct, mu) in [(0.005f64, 0.1f64), (0.003, 0.3), (0.01, 0.0), (0.002, 0.05)] {
            let want: f64 = ((mu * mu * mu * mu + ct * ct).sqrt() - mu * mu) / 2.0;
            let got = uniform_inflow(ct, mu, 0.0).unwrap();
            assert_relative_eq!(got, want.sqrt(), max_relative = 1e-12);
        }
        // With an axial component the root satisfies (28) itself.
        let (ct, mu, mz) = (0.004, 0.104, 0.0183);
        let l = uniform_inflow(ct, mu, mz).unwrap();
        assert_relative_eq!(
            l,
            ct / (2.0 * (mu * mu + (mz + l) * (mz + l)).sqrt()),
            max_relative = 1e-12
        );
        // The paper's figure 9: μ = 0.105, μ_z = 0.018, λ₀ = 0.0135, so
        // c_T = 2 λ₀ √(μ² + (μ_z + λ₀)²) = 0.002871.
        let ct9 = 2.0 * 0.0135 * (0.105f64.powi(2) + (0.018f64 + 0.0135).powi(2)).sqrt();
        assert_relative_eq!(
            uniform_inflow(ct9, 0.105, 0.018).unwrap(),
            0.0135,
            max_relative = 1e-10
        );
        assert_eq!(uniform_inflow(0.0, 0.1, 0.0), Some(0.0));
        // Negative thrust: upward inflow.
        assert!(uniform_inflow(-0.002, 0.1, 0.0).unwrap() < 0.0);
    }

    /// Drees' gradients (26) and the skew angle (27) at the paper's figure-9
    /// point, μ = 0.105, μ_z = 0.018, λ₀ = 0.0135, by hand:
    /// X = atan(0.105/0.0315) = 73.301°, cos X = 0.287348, sin X = 0.957826,
    /// k_x = (4/3)(1 − 0.287348 − 1.8 · 0.011025)/0.957826 = (4/3) 0.723311 = 0.964415,
    /// k_y = −2μ = −0.21.
    #[test]
    fn drees_gradients_by_hand() {
        let l = LinearInflow::new(InflowModel::Drees, 0.0135, 0.105, 0.018);
        assert_relative_eq!(l.wake_skew.to_degrees(), 73.3008, max_relative = 1e-5);
        assert_relative_eq!(l.kx, 0.964415, max_relative = 1e-5);
        assert_eq!(l.ky, -0.21);
        // (25) at r = 0.75, Ψ = 0: λ₀ (1 + k_x · 0.75).
        assert_relative_eq!(
            l.lambda_at(0.75, 0.0),
            0.0135 * (1.0 + 0.964415 * 0.75),
            max_relative = 1e-5
        );
        // (29) at r = 0.75, Ψ = 90°: atan((μ_z + λ₀(1 + k_y 0.75)) / (0.75 + μ)).
        let phi = l.wind_angle(0.75, std::f64::consts::FRAC_PI_2, 0.105, 0.018);
        let want = ((0.018f64 + 0.0135 * (1.0 - 0.21 * 0.75)) / (0.75 + 0.105)).atan();
        assert_relative_eq!(phi, want, max_relative = 1e-12);
        // The alternatives at X = 90° (edgewise, no inflow through the disk):
        // Coleman tan 45° = 1, White–Blake √2, Pitt–Peters 15π/23.
        let c = LinearInflow::new(InflowModel::Coleman, 0.0, 0.2, 0.0);
        assert_relative_eq!(c.kx, 1.0, max_relative = 1e-12);
        let w = LinearInflow::new(InflowModel::WhiteBlake, 0.0, 0.2, 0.0);
        assert_relative_eq!(w.kx, std::f64::consts::SQRT_2, max_relative = 1e-12);
        let p = LinearInflow::new(InflowModel::PittPeters, 0.0, 0.2, 0.0);
        assert_relative_eq!(
            p.kx,
            15.0 * std::f64::consts::PI / 23.0,
            max_relative = 1e-12
        );
        // Hover (X = 0): no gradient.
        assert_eq!(
            LinearInflow::new(InflowModel::Drees, 0.05, 0.0, 0.0).kx,
            0.0
        );
    }

    /// The FFT harmonics against the analytic ones of
    /// x = 1 + 2 cos Ψ + 0.5 sin 2Ψ − 0.3 cos 3Ψ: mean 1, x̂₁ = 2, x̂₂ = −0.5j
    /// (Re(−0.5j e^{j2Ψ}) = 0.5 sin 2Ψ), x̂₃ = −0.3.
    #[test]
    fn fft_harmonics_of_a_known_signal() {
        let n = 72;
        let a = HarmonicAnalysis::new(n);
        let x: Vec<f64> = (0..n)
            .map(|k| {
                let p = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
                1.0 + 2.0 * p.cos() + 0.5 * (2.0 * p).sin() - 0.3 * (3.0 * p).cos()
            })
            .collect();
        let h = a.harmonics(&x, 5);
        assert_relative_eq!(h.mean, 1.0, epsilon = 1e-14);
        let want = [
            Complex64::new(2.0, 0.0),
            Complex64::new(0.0, -0.5),
            Complex64::new(-0.3, 0.0),
            Complex64::new(0.0, 0.0),
            Complex64::new(0.0, 0.0),
        ];
        for (g, w) in h.amplitudes.iter().zip(&want) {
            assert!((g - w).norm() < 1e-13, "{g} vs {w}");
        }
    }

    /// The wind angle's harmonics (30) from 72 azimuth points against a direct
    /// Fourier integral (1/π)∫Φ(Ψ) e^{−jiΨ} dΨ with 20 000 points, at the
    /// paper's figure-8 condition (μ = 0.105 about, α_H = 10°) at 0.35 R and 0.75 R.
    #[test]
    fn wind_angle_harmonics_match_a_direct_fourier_integral() {
        let (mu, mu_z, l0) = (0.105, 0.018, 0.0135);
        let inflow = LinearInflow::new(InflowModel::Drees, l0, mu, mu_z);
        for r in [0.35, 0.75] {
            let n = 72;
            let samples: Vec<f64> = (0..n)
                .map(|k| {
                    inflow.wind_angle(
                        r,
                        2.0 * std::f64::consts::PI * k as f64 / n as f64,
                        mu,
                        mu_z,
                    )
                })
                .collect();
            let h = HarmonicAnalysis::new(n).harmonics(&samples, 5);
            let m = 20_000;
            for i in 1..=5 {
                let mut acc = Complex64::new(0.0, 0.0);
                for k in 0..m {
                    let p = 2.0 * std::f64::consts::PI * k as f64 / m as f64;
                    acc += inflow.wind_angle(r, p, mu, mu_z)
                        * Complex64::from_polar(1.0, -(i as f64) * p);
                }
                let direct = acc * (2.0 / m as f64);
                assert!((h.amplitudes[i - 1] - direct).norm() < 1e-9, "r {r} i {i}");
            }
            // The 1P amplitude dominates (the paper's figure 8).
            let a1 = h.amplitudes[0].norm();
            assert!(h.amplitudes[1..].iter().all(|a| a.norm() < a1));
        }
    }

    #[test]
    fn no_advance_ratio_without_rotation() {
        assert_eq!(advance_ratio(10.0, 0.1, 0.0, 1.0), None);
        assert_eq!(axial_advance_ratio(10.0, 0.1, 0.0, 1.0), None);
    }
}
