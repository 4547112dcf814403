//! The stress and fatigue document (`stress` of `summary.json`): the
//! recovered section stresses ([`crate::stress`]) and the Goodman check
//! ([`crate::fatigue`]).

use serde::Serialize;

use crate::fatigue::Goodman;
use crate::inflow::Harmonics;
use crate::stress::NodeStress;

/// `stress` of summary.json.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StressDoc {
    /// Stress point names, in the order of the arrays below.
    pub points: Vec<String>,
    /// Per node, root to tip, from the harmonic result.
    pub nodes: Vec<StressNode>,
    /// At the root from the transient.
    pub transient_root: StressNode,
    /// The Goodman check, with `[fatigue]`.
    pub fatigue: Option<FatigueDoc>,
}

/// Stresses at one node, one entry per point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StressNode {
    /// Spanwise coordinate, m.
    pub s: f64,
    /// Mean stress, Pa.
    pub sigma_mean_pa: Vec<f64>,
    /// Alternating stress (half the peak-to-peak), Pa.
    pub sigma_alternating_pa: Vec<f64>,
}

/// The Goodman check in summary.json.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FatigueDoc {
    /// S_u, Pa.
    pub ultimate_strength_pa: f64,
    /// S_e, Pa.
    pub endurance_limit_pa: f64,
    /// k.
    pub knock_down: f64,
    /// The cycle count of S_e.
    pub design_cycles: Option<f64>,
    /// The smallest safety factor and where.
    pub critical: Option<Critical>,
    /// Per node (tip left out) and point.
    pub safety_factor: Vec<Vec<f64>>,
    /// How many stations and points have SF < 1.
    pub failing: usize,
}

/// The critical location.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Critical {
    /// Stress point name.
    pub point: String,
    /// Spanwise coordinate, m.
    pub s: f64,
    /// σ_m, Pa.
    pub sigma_mean_pa: f64,
    /// σ_a, Pa.
    pub sigma_alternating_pa: f64,
    /// SF.
    pub safety_factor: f64,
}

impl StressDoc {
    /// The document of the stresses of the points `names`: per node from
    /// the harmonic result, at the root from the transient, and the Goodman
    /// check if there is one.
    pub fn new(
        names: &[String],
        harmonic: &[NodeStress],
        transient_root: &[Harmonics],
        goodman: Option<&Goodman>,
    ) -> StressDoc {
        let node = |s: f64, sig: &[Harmonics]| StressNode {
            s,
            sigma_mean_pa: sig.iter().map(|h| h.mean).collect(),
            sigma_alternating_pa: sig.iter().map(|h| h.alternating()).collect(),
        };
        let last = harmonic.len().saturating_sub(1);
        StressDoc {
            points: names.to_vec(),
            nodes: harmonic.iter().map(|n| node(n.s, &n.sigma)).collect(),
            transient_root: node(harmonic.first().map_or(0.0, |n| n.s), transient_root),
            fatigue: goodman.map(|g| FatigueDoc {
                ultimate_strength_pa: g.material.ultimate_strength,
                endurance_limit_pa: g.material.endurance_limit,
                knock_down: g.material.knock_down,
                design_cycles: g.material.design_cycles,
                critical: g.critical_point().map(|c| Critical {
                    point: names[c.point].clone(),
                    s: c.s,
                    sigma_mean_pa: c.sigma_mean,
                    sigma_alternating_pa: c.sigma_alternating,
                    safety_factor: c.safety_factor,
                }),
                safety_factor: (0..last)
                    .map(|j| {
                        (0..names.len())
                            .map(|k| {
                                g.points
                                    .iter()
                                    .find(|p| p.node == j && p.point == k)
                                    .map_or(f64::NAN, |p| p.safety_factor)
                            })
                            .collect()
                    })
                    .collect(),
                failing: g.failing().count(),
            }),
        }
    }
}
