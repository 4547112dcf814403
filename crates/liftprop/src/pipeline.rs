//! The analysis of one design point, in one place: steady aeroelastic state
//! (3) → natural modes about it → harmonic response (4.2–4.4) with its
//! damped aeroelastic modes → (for a comparison) the transient reference.
//!
//! This is the library's one definition of "analysing a design point". Its
//! inputs are prepared once and reused (polars, beam model); a finished
//! point hands a [`WarmStart`] to a nearby one, which then converges in
//! fewer iterations to the same solution (within the solvers' tolerances).

use serde::Serialize;

use crate::airfoil::AirfoilModel;
use crate::beam::BeamModel;
use crate::case::Case;
use crate::harmonic::{self, DampedMode, HarmonicError, HarmonicOptions, HarmonicResponse};
use crate::modal::{self, ModalError, Mode};
use crate::stability::Stability;
use crate::steady::{self, ElasticError, ElasticOptions, ElasticStart, Secant, SteadyElastic};
use crate::transient::{self, TransientError, TransientOptions, TransientResponse};

/// Natural modes computed about the steady state: the Rayleigh damping takes
/// the first two, the resonance warnings and the damped aeroelastic modes
/// all of them (the same number `liftprop harmonic` uses).
pub const MODE_COUNT: usize = 10;

/// How far the analysis of a point goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Analysis {
    /// The steady aeroelastic equilibrium only.
    Steady,
    /// The steady state and the natural modes about it.
    Modes,
    /// Steady state, modes, the harmonic response and the damped
    /// aeroelastic modes (the paper's method; the default of a sweep).
    Harmonic,
    /// All of `Harmonic` and the transient reference with the full polars
    /// (about 500 times slower than `Harmonic`).
    Compare,
}

impl Analysis {
    /// Every analysis, in increasing depth.
    pub const ALL: [Analysis; 4] = [
        Analysis::Steady,
        Analysis::Modes,
        Analysis::Harmonic,
        Analysis::Compare,
    ];

    /// The name used on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            Analysis::Steady => "steady",
            Analysis::Modes => "modes",
            Analysis::Harmonic => "harmonic",
            Analysis::Compare => "compare",
        }
    }

    /// The analysis of a name (see [`Analysis::name`]).
    pub fn from_name(name: &str) -> Option<Analysis> {
        Analysis::ALL.into_iter().find(|a| a.name() == name)
    }

    fn has_modes(self) -> bool {
        self != Analysis::Steady
    }

    fn has_harmonic(self) -> bool {
        matches!(self, Analysis::Harmonic | Analysis::Compare)
    }
}

/// What a finished design point hands to a nearby one to start from.
#[derive(Debug, Clone, PartialEq)]
pub struct WarmStart {
    /// Steady displacements (free DOFs), m and rad.
    pub u: Vec<f64>,
    /// Uniform inflow ratio λ₀ (28) of the steady state.
    pub lambda0: f64,
    /// The last secant pairs of its aeroelastic iteration (the first step
    /// of the next is then a quasi-Newton one).
    pub secant: Secant,
}

/// Everything computed for one design point.
#[derive(Debug, Clone)]
pub struct DesignPoint {
    /// How far the analysis went.
    pub analysis: Analysis,
    /// The harmonic settings of the case (used when a harmonic response
    /// was computed).
    pub options: HarmonicOptions,
    /// The steady aeroelastic equilibrium.
    pub steady: SteadyElastic,
    /// The lowest [`MODE_COUNT`] natural modes about it (empty for
    /// [`Analysis::Steady`]).
    pub modes: Vec<Mode>,
    /// The harmonic response ([`Analysis::Harmonic`] and deeper).
    pub harmonic: Option<HarmonicResponse>,
    /// The damped aeroelastic modes of the harmonic system (empty without a
    /// harmonic response); a negative damping ratio is an instability.
    pub damped: Vec<DampedMode>,
    /// The transient reference ([`Analysis::Compare`]).
    pub transient: Option<TransientResponse>,
    /// Everything the user should know, as `liftprop harmonic` prints it:
    /// the steady state's warnings, the harmonic response's, and those of
    /// its stability ([`Stability::warnings`]).
    pub warnings: Vec<String>,
}

impl DesignPoint {
    /// The start for a neighbouring point.
    pub fn warm_start(&self) -> WarmStart {
        WarmStart {
            u: self.steady.structure.u.clone(),
            lambda0: self.steady.aero.lambda0,
            secant: self.steady.secant.clone(),
        }
    }

    /// Whether the damped aeroelastic modes are stable with a margin
    /// ([`Stability::stable`]: every damping ratio at least
    /// [`crate::stability::MARGINAL_DAMPING_RATIO`]); `None` without a
    /// harmonic response.
    pub fn stable(&self) -> Option<bool> {
        self.stability().map(|s| s.stable)
    }

    /// The stability verdict of the damped aeroelastic modes; `None`
    /// without a harmonic response.
    pub fn stability(&self) -> Option<Stability> {
        self.harmonic.as_ref().map(|_| Stability::of(&self.damped))
    }

    /// The damped aeroelastic mode with the smallest damping ratio.
    pub fn least_damped(&self) -> Option<&DampedMode> {
        self.damped
            .iter()
            .min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio))
    }
}

/// Why the analysis of a design point failed: the stage and its error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PipelineError {
    /// The steady aeroelastic equilibrium.
    #[error(transparent)]
    Steady(#[from] ElasticError),
    /// The natural modes about it.
    #[error("natural modes about the steady state: {0}")]
    Modes(#[from] ModalError),
    /// The harmonic response or its damped modes.
    #[error(transparent)]
    Harmonic(#[from] HarmonicError),
    /// The transient reference.
    #[error(transparent)]
    Transient(#[from] TransientError),
}

/// Analyses one design point: the case with its polars (`airfoils`, as
/// [`crate::airfoil::load`] gives them) and its beam model
/// ([`BeamModel::from_case`] of a case with the same structure), as deep as
/// `analysis` asks, started from `warm` when given.
pub fn run(
    case: &Case,
    airfoils: &[AirfoilModel],
    model: &BeamModel,
    analysis: Analysis,
    warm: Option<&WarmStart>,
) -> Result<DesignPoint, PipelineError> {
    let start = warm.map(|w| ElasticStart {
        u: &w.u,
        lambda0: w.lambda0,
    });
    let state = steady::elastic_with(
        case,
        airfoils,
        model,
        ElasticOptions::default(),
        start,
        warm.map(|w| &w.secant),
    )?;
    let mut warnings: Vec<String> = state
        .aero
        .warnings
        .iter()
        .map(|w| format!("steady state: {w}"))
        .collect();
    // The tangent stiffness of the modes serves the harmonic response too.
    let (modes, k_std) = if analysis.has_modes() {
        let (m, k) = modal::natural_modes_and_stiffness_about(
            model,
            state.structure.clone(),
            MODE_COUNT.min(model.dofs()),
        )?;
        (m.modes, Some(k))
    } else {
        (Vec::new(), None)
    };
    let options = HarmonicOptions::from_case(case);
    let (harmonic, damped) = if analysis.has_harmonic() {
        let r = match k_std {
            Some(k) => {
                harmonic::solve_with_stiffness(case, airfoils, model, &state, &modes, options, k)?
            }
            None => harmonic::solve(case, airfoils, model, &state, &modes, options)?,
        };
        let damped = crate::unsteady::damped_modes(
            &r,
            model,
            &modes,
            case.operating.rho,
            case.analysis.unsteady,
        )?;
        warnings.extend(r.warnings.iter().cloned());
        warnings.extend(Stability::of(&damped).warnings(&damped));
        (Some(r), damped)
    } else {
        (None, Vec::new())
    };
    let transient = if analysis == Analysis::Compare {
        Some(transient::solve(
            case,
            airfoils,
            model,
            &state,
            &modes,
            TransientOptions {
                projection: crate::analyses::projection_of(case),
                ..TransientOptions::from_case(case)
            },
        )?)
    } else {
        None
    };
    Ok(DesignPoint {
        analysis,
        options,
        steady: state,
        modes,
        harmonic,
        damped,
        transient,
        warnings,
    })
}
