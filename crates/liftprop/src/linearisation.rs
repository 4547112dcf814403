//! The exact linearisation of the quasi-steady section model (beyond the
//! paper's (13)–(42)): the section loads of the deformed blade held still
//! over one revolution, and the Jacobian of the full nonlinear model
//! ([`aero::quasi_steady`] without approximations) with respect to the
//! section's motion, both sampled over the azimuth.
//!
//! The Jacobian is carried through the section model by forward-mode
//! automatic differentiation ([`Dual`]: a value and its derivatives with
//! respect to the five motion variables u̇_y, u̇_z, θ_x, θ̇_x, β), with the
//! polar's own derivatives in α, Re and M ([`AirfoilModel::coefficients_and_slopes`]),
//! so it includes what the paper drops: the tilt of the lift with ΔΦ, the
//! drag and moment with ∂c_d/∂α and ∂c_m/∂α, the Re and Mach dependence,
//! the exact air speed w, and the dynamic flap slope β in U_P.

use std::f64::consts::PI;
use std::ops::{Add, Div, Mul, Neg, Sub};

use num_complex::Complex64;

use crate::aero::{Air, SectionMotion, SectionReference};
use crate::airfoil::AirfoilModel;
use crate::inflow::{HarmonicAnalysis, Harmonics, RotorInflow, SectionInflow};

/// Number of motion variables of a section: u̇_y, u̇_z, θ_x, θ̇_x, β.
pub const MOTION_VARIABLES: usize = 5;

/// A value with its derivatives with respect to the motion variables
/// (forward-mode automatic differentiation).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Dual {
    v: f64,
    d: [f64; MOTION_VARIABLES],
}

impl Dual {
    fn variable(v: f64, k: usize) -> Dual {
        let mut d = [0.0; MOTION_VARIABLES];
        d[k] = 1.0;
        Dual { v, d }
    }

    /// f(self) with f' = `slope` at self.v.
    fn chain(self, v: f64, slope: f64) -> Dual {
        Dual {
            v,
            d: self.d.map(|x| x * slope),
        }
    }

    /// (sin self, cos self) from one evaluation of both.
    fn sin_cos(self) -> (Dual, Dual) {
        let (s, c) = self.v.sin_cos();
        (self.chain(s, c), self.chain(c, -s))
    }

    /// atan2(self, x): ∂ = (x dy − y dx) / (x² + y²).
    fn atan2(self, x: Dual) -> Dual {
        let q = self.v * self.v + x.v * x.v;
        Dual {
            v: self.v.atan2(x.v),
            d: std::array::from_fn(|k| (x.v * self.d[k] - self.v * x.d[k]) / q),
        }
    }

    /// √(self² + y²).
    fn hypot(self, y: Dual) -> Dual {
        let w = self.v.hypot(y.v);
        Dual {
            v: w,
            d: std::array::from_fn(|k| (self.v * self.d[k] + y.v * y.d[k]) / w),
        }
    }
}

impl Add for Dual {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        Dual {
            v: self.v + o.v,
            d: std::array::from_fn(|k| self.d[k] + o.d[k]),
        }
    }
}

impl Sub for Dual {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        Dual {
            v: self.v - o.v,
            d: std::array::from_fn(|k| self.d[k] - o.d[k]),
        }
    }
}

impl Neg for Dual {
    type Output = Dual;
    fn neg(self) -> Dual {
        Dual {
            v: -self.v,
            d: self.d.map(|x| -x),
        }
    }
}

// The product and quotient rules are sums and differences by nature.
#[allow(clippy::suspicious_arithmetic_impl)]
impl Mul for Dual {
    type Output = Dual;
    fn mul(self, o: Dual) -> Dual {
        Dual {
            v: self.v * o.v,
            d: std::array::from_fn(|k| self.d[k] * o.v + self.v * o.d[k]),
        }
    }
}

#[allow(clippy::suspicious_arithmetic_impl)]
impl Div for Dual {
    type Output = Dual;
    fn div(self, o: Dual) -> Dual {
        let v = self.v / o.v;
        Dual {
            v,
            d: std::array::from_fn(|k| (self.d[k] - v * o.d[k]) / o.v),
        }
    }
}

impl Add<f64> for Dual {
    type Output = Dual;
    fn add(self, o: f64) -> Dual {
        Dual {
            v: self.v + o,
            d: self.d,
        }
    }
}

impl Mul<f64> for Dual {
    type Output = Dual;
    fn mul(self, o: f64) -> Dual {
        Dual {
            v: self.v * o,
            d: self.d.map(|x| x * o),
        }
    }
}

/// The loads of the full section model and their Jacobian.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionJacobian {
    /// (p_x, p_y, p_z, m_x): N/m and N m/m.
    pub loads: [f64; 4],
    /// `d[k][c]` = ∂p_c/∂q_k for the motion variables q = (u̇_y, u̇_z (m/s),
    /// θ_x (rad), θ̇_x (rad/s), β (rad)).
    pub d: [[f64; 4]; MOTION_VARIABLES],
    /// The 3/4-chord angle of attack α (rad): the angle whose circulation
    /// the unsteady models lag.
    pub alpha: f64,
    /// ∂α/∂q_k (per unit of q_k).
    pub alpha_d: [f64; MOTION_VARIABLES],
    /// ∂p_c/∂α_eff: the change of the loads with the angle the polars are
    /// read at (the lagged angle of [`crate::aero::quasi_steady_lagged`]), at
    /// fixed air speed, inflow angle and flap slope; N/m and N m/m per rad.
    /// The part of the Jacobian through α is `alpha_d[k]` × this.
    pub load_alpha: [f64; 4],
}

/// The full quasi-steady section model ([`crate::aero::quasi_steady`] with
/// [`crate::aero::Approximations::NONE`]) and its exact Jacobian with
/// respect to the motion (u̇_y, u̇_z, θ_x, θ̇_x, β), at the inflow `inflow`
/// and the motion `motion`.
pub fn section_jacobian(
    airfoil: &AirfoilModel,
    air: &Air,
    x: &SectionReference,
    inflow: &SectionInflow,
    motion: &SectionMotion,
) -> SectionJacobian {
    let beta = Dual::variable(motion.flap_slope, 4);
    let u_t = Dual::variable(inflow.u_t + motion.u_y_dot, 0);
    let u_p = Dual::variable(inflow.u_p + motion.u_z_dot, 1) + beta * inflow.u_r;
    let phi = u_p.atan2(u_t);
    let w = u_t.hypot(u_p);
    let alpha_dot = Dual::variable(motion.twist_rate, 3) + (-inflow.phi_dot);
    let alpha =
        Dual::variable(motion.twist, 2) + x.pitch - phi + alpha_dot * x.pitch_rate_arm() / w;
    let reynolds = w * (x.chord / air.kinematic_viscosity);
    let mach = w * (1.0 / air.speed_of_sound);
    let (c, s) = airfoil.coefficients_and_slopes(alpha.v, reynolds.v, mach.v);
    let coefficient = |value: f64, k: usize| Dual {
        v: value,
        d: std::array::from_fn(|m| {
            s.alpha[k] * alpha.d[m] + s.reynolds[k] * reynolds.d[m] + s.mach[k] * mach.d[m]
        }),
    };
    let (cl, cd, cm) = (
        coefficient(c.cl, 0),
        coefficient(c.cd, 1),
        coefficient(c.cm, 2),
    );
    let q = w * w * (0.5 * air.rho * x.chord);
    let lift = q * cl * x.loss;
    let drag = q * cd;
    let m_ac = q * cm * x.chord - w * alpha_dot * (PI / 16.0 * air.rho * x.chord.powi(3));
    let (sa, ca) = alpha.sin_cos();
    let m_x = m_ac + (lift * ca + drag * sa) * x.lift_arm();
    let (sp, cp) = phi.sin_cos();
    let p_n = lift * cp - drag * sp;
    let (sb, cb) = beta.sin_cos();
    let loads = [-(p_n * sb), -(lift * sp) - drag * cp, p_n * cb, m_x];
    // The same model differentiated in the polars' angle alone.
    let lift_a = q.v * s.alpha[0] * x.loss;
    let drag_a = q.v * s.alpha[1];
    let m_x_a = q.v * s.alpha[2] * x.chord
        + (lift_a * ca.v - lift.v * sa.v + drag_a * sa.v + drag.v * ca.v) * x.lift_arm();
    let p_n_a = lift_a * cp.v - drag_a * sp.v;
    SectionJacobian {
        loads: loads.map(|l| l.v),
        d: std::array::from_fn(|k| std::array::from_fn(|c| loads[c].d[k])),
        alpha: alpha.v,
        alpha_d: alpha.d,
        load_alpha: [
            -p_n_a * sb.v,
            -lift_a * sp.v - drag_a * cp.v,
            p_n_a * cb.v,
            m_x_a,
        ],
    }
}

/// One section of the steady, deformed blade held still over a revolution:
/// its loads and their Jacobian, Fourier-analysed over the azimuth.
#[derive(Debug, Clone, PartialEq)]
pub struct RevolutionSample {
    /// The excitation of (p_x, p_y, p_z, m_x): the mean shift over the
    /// revolution from the steady loads (0P) and the harmonics 1..n, N/m and
    /// N m/m.
    pub loads: [Harmonics; 4],
    /// `jacobian[k][c]`: ∂p_c/∂q_k (see [`SectionJacobian`]) over the
    /// revolution: its mean and harmonics 1..m.
    pub jacobian: [[Harmonics; 4]; MOTION_VARIABLES],
    /// The factors of the Jacobian's part through the 3/4-chord angle over
    /// the revolution, for the circulation lag of the periodic coupling
    /// (`None` unless asked for).
    pub lag: Option<LagSample>,
}

/// The angle path of a section's model over the revolution (see
/// [`SectionJacobian`]): its mean and harmonics 1..m.
#[derive(Debug, Clone, PartialEq)]
pub struct LagSample {
    /// The 3/4-chord angle α, rad.
    pub alpha: Harmonics,
    /// ∂α/∂q_k.
    pub alpha_d: [Harmonics; MOTION_VARIABLES],
    /// ∂p_c/∂α_eff, N/m and N m/m per rad.
    pub load_alpha: [Harmonics; 4],
}

impl RevolutionSample {
    /// No loads, no derivatives (a section without air speed, or in vacuo).
    pub fn zero(harmonics: usize, jacobian_harmonics: usize) -> RevolutionSample {
        let h = |n: usize| Harmonics {
            mean: 0.0,
            amplitudes: vec![Complex64::new(0.0, 0.0); n],
        };
        RevolutionSample {
            loads: std::array::from_fn(|_| h(harmonics)),
            jacobian: std::array::from_fn(|_| std::array::from_fn(|_| h(jacobian_harmonics))),
            lag: None,
        }
    }
}

/// The section `x` (its airfoil, the air) over one revolution in the rotor
/// inflow, the blade held still in its steady deformed state: the full
/// section model at the azimuths of `fft` (Ψ_k = 2πk/N; `grid` = e^{jΨ_k}),
/// one FFT per load component for the excitation (harmonics 1..`harmonics`
/// and the mean shift from the steady loads), and the Jacobian's mean and
/// harmonics 1..`jacobian_harmonics` (0: the mean alone, no FFT); with
/// `lag`, also the angle path's factors ([`LagSample`], as many harmonics).
#[allow(clippy::too_many_arguments)]
pub fn sample_revolution(
    airfoil: &AirfoilModel,
    air: &Air,
    x: &SectionReference,
    inflow: &RotorInflow,
    fft: &HarmonicAnalysis,
    grid: &[Complex64],
    harmonics: usize,
    jacobian_harmonics: usize,
    lag: bool,
) -> RevolutionSample {
    let motion = SectionMotion::steady(x);
    let rest = SectionInflow {
        u_t: x.u_t,
        u_p: x.u_p,
        u_r: 0.0,
        phi_dot: 0.0,
    };
    let steady = section_jacobian(airfoil, air, x, &rest, &motion).loads;
    let n = grid.len();
    let mut loads = vec![[0.0; 4]; n];
    let mut jac = vec![[[0.0; 4]; MOTION_VARIABLES]; n];
    // (α, ∂α/∂q, ∂p/∂α) per azimuth when asked for.
    let mut path = Vec::with_capacity(if lag { n } else { 0 });
    for (k, e) in grid.iter().enumerate() {
        let f = inflow.at_trig(x.r, e.im, e.re);
        let j = section_jacobian(airfoil, air, x, &f, &motion);
        loads[k] = std::array::from_fn(|c| j.loads[c] - steady[c]);
        jac[k] = j.d;
        if lag {
            path.push((j.alpha, j.alpha_d, j.load_alpha));
        }
    }
    let mut column = vec![0.0; n];
    let mut analyse = |f: &dyn Fn(usize) -> f64, count: usize| {
        for (k, v) in column.iter_mut().enumerate() {
            *v = f(k);
        }
        if count == 0 {
            Harmonics {
                mean: column.iter().sum::<f64>() / n as f64,
                amplitudes: Vec::new(),
            }
        } else {
            fft.harmonics(&column, count)
        }
    };
    let loads = std::array::from_fn(|c| analyse(&|k| loads[k][c], harmonics));
    let jacobian = std::array::from_fn(|q| {
        std::array::from_fn(|c| analyse(&|k| jac[k][q][c], jacobian_harmonics))
    });
    let lag = lag.then(|| LagSample {
        alpha: analyse(&|k| path[k].0, jacobian_harmonics),
        alpha_d: std::array::from_fn(|q| analyse(&|k| path[k].1[q], jacobian_harmonics)),
        load_alpha: std::array::from_fn(|c| analyse(&|k| path[k].2[c], jacobian_harmonics)),
    });
    RevolutionSample {
        loads,
        jacobian,
        lag,
    }
}
