//! Stability of the linearised aeroelastic system about the steady state:
//! the verdict of its damped aeroelastic modes (the eigenvalues of
//! (M, C_R + C_AE, K_std + K_AE), [`crate::harmonic::aeroelastic_modes`]).
//!
//! A harmonic (forced periodic) response is only the response the blade
//! settles into when every free oscillation decays: with a negative damping
//! ratio the free motion grows and the harmonic result is meaningless (4,
//! "Applicability and Constraints"). Near neutral the sign of the least
//! damping ratio is not a robust result: the example's quasi-steady torsion
//! mode has ζ = +0.00008 at 20 beam elements and ζ = −0.0043 at 200, while
//! the forced response hardly changes. So the verdict has three values:
//!
//! - **stable**: every mode has ζ ≥ [`MARGINAL_DAMPING_RATIO`];
//! - **marginal**: the least-damped mode has |ζ| < [`MARGINAL_DAMPING_RATIO`]
//!   (within 0.5 % of neutral): it decays or grows by less than
//!   e^{2π·0.005·f/Ω} per revolution, its sign may change with the mesh or
//!   the aerodynamic model, and a time-marching run may need many
//!   revolutions to settle, or not settle;
//! - **unstable**: some mode has ζ ≤ −[`MARGINAL_DAMPING_RATIO`] (or
//!   diverges statically, reported with ζ = −1).
//!
//! `stable` (the flag of the JSON documents) is true only for the verdict
//! *stable*: a design point an optimiser may take without a second look.

use serde::Serialize;

use crate::harmonic::DampedMode;

/// Damping ratio within which the least-damped mode counts as marginal,
/// |ζ| < 0.005 ("within 0.5 % of neutral"). The example's quasi-steady
/// torsion mode (236 Hz, 7.1 per rev) has ζ = +0.00008 at 20 beam
/// elements, −0.0028 at 40, −0.0038 at 80 and −0.0043 at 200 (measured
/// with `liftprop harmonic --set structure.elements=N`): its sign changes
/// with the mesh while its size stays below 0.005, so this margin gives the
/// same verdict at every mesh.
pub const MARGINAL_DAMPING_RATIO: f64 = 0.005;

/// The stability verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    /// Every damped mode has ζ ≥ [`MARGINAL_DAMPING_RATIO`].
    Stable,
    /// The least-damped mode has |ζ| < [`MARGINAL_DAMPING_RATIO`].
    Marginal,
    /// Some mode has ζ ≤ −[`MARGINAL_DAMPING_RATIO`].
    Unstable,
}

impl Verdict {
    /// The verdict of one damping ratio ζ.
    pub fn of_damping_ratio(zeta: f64) -> Verdict {
        if zeta.is_nan() || zeta <= -MARGINAL_DAMPING_RATIO {
            Verdict::Unstable
        } else if zeta < MARGINAL_DAMPING_RATIO {
            Verdict::Marginal
        } else {
            Verdict::Stable
        }
    }

    /// The name used in files: `stable`, `marginal`, `unstable`.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Stable => "stable",
            Verdict::Marginal => "marginal",
            Verdict::Unstable => "unstable",
        }
    }
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The stability of a linearised aeroelastic system, as the JSON documents
/// of `harmonic`, `compare` and `run` carry it at their top level.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stability {
    /// True only for [`Verdict::Stable`].
    pub stable: bool,
    /// The verdict.
    #[serde(rename = "stability")]
    pub verdict: Verdict,
    /// The damped mode with the smallest damping ratio (`None` without
    /// modes).
    pub least_damped_mode: Option<DampedMode>,
    /// The margin of the verdict, [`MARGINAL_DAMPING_RATIO`].
    pub marginal_damping_ratio: f64,
}

impl Stability {
    /// The verdict of the damped aeroelastic modes `damped`. Without modes
    /// there is nothing that could grow: stable.
    pub fn of(damped: &[DampedMode]) -> Stability {
        let least = damped
            .iter()
            .min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio))
            .cloned();
        let verdict = least.as_ref().map_or(Verdict::Stable, |m| {
            Verdict::of_damping_ratio(m.damping_ratio)
        });
        Stability {
            stable: verdict == Verdict::Stable,
            verdict,
            least_damped_mode: least,
            marginal_damping_ratio: MARGINAL_DAMPING_RATIO,
        }
    }

    /// What the user must be told: one warning per unstable mode, or one
    /// for a marginal least-damped mode; empty when stable.
    pub fn warnings(&self, damped: &[DampedMode]) -> Vec<String> {
        match self.verdict {
            Verdict::Stable => Vec::new(),
            Verdict::Unstable => damped
                .iter()
                .filter(|m| Verdict::of_damping_ratio(m.damping_ratio) == Verdict::Unstable)
                .map(unstable_warning)
                .collect(),
            Verdict::Marginal => self
                .least_damped_mode
                .iter()
                .map(|m| {
                    format!(
                        "marginal stability: the least-damped aeroelastic mode {} is within \
                         0.5 % of neutral (|ζ| < {MARGINAL_DAMPING_RATIO}); its sign may change \
                         with the mesh or the aerodynamic model; the harmonic result holds only \
                         while it is damped, and a time-marching run may not settle",
                        describe(m)
                    )
                })
                .collect(),
        }
    }

    /// Why a time-marching run may not become periodic, from the damped
    /// modes: the marginal or unstable least-damped mode, or, when every
    /// mode is clearly damped, that the cause is not a linear instability.
    /// `revolutions` is the number the run took.
    pub fn not_periodic_reason(&self, revolutions: usize) -> String {
        match (&self.least_damped_mode, self.verdict) {
            (Some(m), Verdict::Marginal | Verdict::Unstable) => {
                let growth = per_revolution_factor(m);
                let word = if growth > 1.0 { "grows" } else { "decays" };
                let verdict = match self.verdict {
                    Verdict::Marginal => "marginal (within 0.5 % of neutral)",
                    _ => "unstable",
                };
                format!(
                    "the damped-mode analysis finds the least-damped aeroelastic mode {} \
                     {verdict}: a free oscillation in it {word} by a factor {growth:.3} per \
                     revolution, so the time marching does not settle into a periodic response \
                     within {revolutions} revolutions",
                    describe(m),
                )
            }
            (Some(m), Verdict::Stable) => format!(
                "every damped aeroelastic mode is damped (the least, {}), so the cause is not a \
                 linear instability: look for a nonlinear one (stall in the full polars, large \
                 deflections) with `--aero linear` or more revolutions",
                describe(m)
            ),
            (None, _) => "no damped aeroelastic modes were computed".to_string(),
        }
    }
}

/// The amplitude factor of a free oscillation over one revolution,
/// e^{−ζ |λ| T} = e^{−2π ζ f/(Ω/2π)} (= e^{−2π ζ per_rev}); for a static
/// divergence (frequency 0) infinity.
pub fn per_revolution_factor(m: &DampedMode) -> f64 {
    if m.per_rev > 0.0 {
        (-std::f64::consts::TAU * m.damping_ratio * m.per_rev).exp()
    } else if m.damping_ratio < 0.0 {
        f64::INFINITY
    } else {
        0.0
    }
}

/// "4 (torsion, 235.17 Hz, 7.070 per rev, damping ratio -0.0043)".
fn describe(m: &DampedMode) -> String {
    format!(
        "{} ({}, {:.2} Hz, {:.3} per rev, damping ratio {:+.4})",
        m.index, m.kind, m.frequency_hz, m.per_rev, m.damping_ratio
    )
}

/// The warning for an unstable damped mode.
pub fn unstable_warning(m: &DampedMode) -> String {
    format!(
        "UNSTABLE aeroelastic mode {}: the free motion grows by a factor {:.3} per revolution, \
         so the harmonic result is meaningless",
        describe(m),
        per_revolution_factor(m)
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modal::ModeKind;

    fn mode(index: usize, zeta: f64) -> DampedMode {
        DampedMode {
            index,
            frequency_hz: 100.0,
            damped_frequency_hz: 100.0,
            per_rev: 3.0,
            damping_ratio: zeta,
            kind: ModeKind::Torsion,
        }
    }

    #[test]
    fn verdict_has_a_margin_about_neutral() {
        // The example's torsion mode: +0.00008 at 20 elements, -0.0028 at
        // 40, -0.0043 at 200 (see MARGINAL_DAMPING_RATIO): all marginal,
        // not stable/UNSTABLE.
        for z in [0.00008, -0.0028, -0.0043, 0.0, 0.00499, -0.00499] {
            assert_eq!(Verdict::of_damping_ratio(z), Verdict::Marginal, "{z}");
        }
        assert_eq!(Verdict::of_damping_ratio(0.005), Verdict::Stable);
        assert_eq!(Verdict::of_damping_ratio(0.01), Verdict::Stable);
        assert_eq!(Verdict::of_damping_ratio(-0.005), Verdict::Unstable);
        assert_eq!(Verdict::of_damping_ratio(-1.0), Verdict::Unstable);
        assert_eq!(Verdict::of_damping_ratio(f64::NAN), Verdict::Unstable);
    }

    #[test]
    fn stability_of_modes() {
        let s = Stability::of(&[mode(1, 0.02), mode(2, 0.001), mode(3, 0.3)]);
        assert_eq!(s.verdict, Verdict::Marginal);
        assert!(!s.stable);
        assert_eq!(s.least_damped_mode.as_ref().unwrap().index, 2);
        let w = s.warnings(&[]);
        assert_eq!(w.len(), 1);
        assert!(
            w[0].contains("marginal") && w[0].contains("mode 2"),
            "{w:?}"
        );

        let damped = [mode(1, -0.02), mode(2, 0.001), mode(3, -0.3)];
        let s = Stability::of(&damped);
        assert_eq!(s.verdict, Verdict::Unstable);
        assert_eq!(s.least_damped_mode.as_ref().unwrap().index, 3);
        assert_eq!(s.warnings(&damped).len(), 2);

        let s = Stability::of(&[mode(1, 0.01)]);
        assert!(s.stable && s.warnings(&[]).is_empty());
        assert!(Stability::of(&[]).stable);
    }

    #[test]
    fn growth_per_revolution() {
        // ζ = -0.0042 at 8.25 per rev: e^{2π · 0.0042 · 8.25} = 1.24322.
        let mut m = mode(5, -0.0042);
        m.per_rev = 8.25;
        assert!((per_revolution_factor(&m) - 1.24322).abs() < 1e-5);
        let s = Stability::of(&[m]);
        let why = s.not_periodic_reason(30);
        assert!(why.contains("mode 5") && why.contains("grows"), "{why}");
        let s = Stability::of(&[mode(1, 0.05)]);
        assert!(
            s.not_periodic_reason(30)
                .contains("not a linear instability")
        );
    }

    #[test]
    fn json_fields() {
        let v = serde_json::to_value(Stability::of(&[mode(1, 0.001)])).unwrap();
        assert_eq!(v["stable"], false);
        assert_eq!(v["stability"], "marginal");
        assert_eq!(v["least_damped_mode"]["index"], 1);
        assert_eq!(v["marginal_damping_ratio"], 0.005);
    }
}
