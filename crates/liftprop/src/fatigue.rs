//! The Goodman fatigue check of the recovered section stresses.
//!
//! For a mean stress σ_m and an alternating stress σ_a (half the peak-to-peak
//! over a revolution) the modified Goodman line through the knocked-down
//! endurance limit k S_e (at σ_m = 0) and the ultimate strength S_u (at
//! σ_a = 0) gives the safety factor by which both stresses may grow
//! proportionally before the point reaches the line:
//!
//! ```text
//! SF = 1 / (σ_a / (k S_e) + σ_m / S_u)
//! ```
//!
//! A compressive mean stress (σ_m < 0) is given no credit: the line is then
//! horizontal at k S_e (SF = k S_e / σ_a), the usual conservative practice
//! (composite laminates are often weaker in compression than in tension, so
//! the Goodman line's benefit of compression does not hold for them).
//! 14 CFR 35.37 asks for fatigue limits covering all foreseeable vibration
//! and cyclic load patterns; FAA AC 20-66 uses this diagram.

use serde::Serialize;

use crate::case::Fatigue;
use crate::stress::NodeStress;

/// The Goodman safety factor of (σ_m, σ_a) in Pa for the material `f`
/// (infinite for a point without stress or with only compressive mean stress
/// and no alternating part).
pub fn safety_factor(sigma_mean: f64, sigma_alternating: f64, f: &Fatigue) -> f64 {
    let usage = sigma_alternating.abs() / (f.knock_down * f.endurance_limit)
        + sigma_mean.max(0.0) / f.ultimate_strength;
    if usage > 0.0 {
        1.0 / usage
    } else {
        f64::INFINITY
    }
}

/// The check at one station and stress point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GoodmanPoint {
    /// Node index, root = 0.
    pub node: usize,
    /// Spanwise coordinate s, m.
    pub s: f64,
    /// Index of the stress point in the case's order.
    pub point: usize,
    /// Mean stress σ_m, Pa.
    pub sigma_mean: f64,
    /// Alternating stress σ_a (half the peak-to-peak over a revolution), Pa.
    pub sigma_alternating: f64,
    /// Goodman safety factor SF.
    pub safety_factor: f64,
}

/// The Goodman check of a stress field: every station and stress point, and
/// the critical one (the smallest safety factor).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Goodman {
    /// The material data used.
    #[serde(skip)]
    pub material: Fatigue,
    /// Every station (node) and point, root to tip, points in the case's order.
    pub points: Vec<GoodmanPoint>,
    /// Index into `points` of the smallest safety factor, if any is finite.
    pub critical: Option<usize>,
}

impl Goodman {
    /// The critical location.
    pub fn critical_point(&self) -> Option<&GoodmanPoint> {
        self.critical.map(|i| &self.points[i])
    }

    /// Points with SF < 1 (the allowable exceeded).
    pub fn failing(&self) -> impl Iterator<Item = &GoodmanPoint> {
        self.points.iter().filter(|p| p.safety_factor < 1.0)
    }
}

/// The Goodman check of every station and stress point of `field`. The tip
/// node carries no load and is left out.
pub fn check(field: &[NodeStress], material: &Fatigue) -> Goodman {
    let last = field.len().saturating_sub(1);
    let points: Vec<GoodmanPoint> = field
        .iter()
        .enumerate()
        .take(last)
        .flat_map(|(j, n)| {
            n.sigma.iter().enumerate().map(move |(k, h)| {
                let (m, a) = (h.mean, h.alternating());
                GoodmanPoint {
                    node: j,
                    s: n.s,
                    point: k,
                    sigma_mean: m,
                    sigma_alternating: a,
                    safety_factor: safety_factor(m, a, material),
                }
            })
        })
        .collect();
    let critical = points
        .iter()
        .enumerate()
        .filter(|(_, p)| p.safety_factor.is_finite())
        .min_by(|a, b| a.1.safety_factor.total_cmp(&b.1.safety_factor))
        .map(|(i, _)| i);
    Goodman {
        material: *material,
        points,
        critical,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CFRP: Fatigue = Fatigue {
        ultimate_strength: 1000e6,
        endurance_limit: 300e6,
        knock_down: 0.5,
        design_cycles: None,
    };

    /// By hand: σ_m = 200 MPa, σ_a = 60 MPa, k S_e = 150 MPa, S_u = 1000 MPa:
    /// usage = 60/150 + 200/1000 = 0.4 + 0.2 = 0.6, SF = 1/0.6 = 1.6667.
    #[test]
    fn goodman_factor_by_hand() {
        let sf = safety_factor(200e6, 60e6, &CFRP);
        assert!((sf - 1.0 / 0.6).abs() < 1e-12, "{sf}");
        // On the line: σ_a = k S_e (1 − σ_m/S_u) = 150 (1 − 0.5) = 75 MPa at σ_m = 500.
        assert!((safety_factor(500e6, 75e6, &CFRP) - 1.0).abs() < 1e-12);
        // Pure alternating: SF = k S_e / σ_a = 150/100.
        assert!((safety_factor(0.0, 100e6, &CFRP) - 1.5).abs() < 1e-12);
        // Compressive mean: no credit, the same as σ_m = 0.
        assert_eq!(
            safety_factor(-400e6, 100e6, &CFRP),
            safety_factor(0.0, 100e6, &CFRP)
        );
        // Over the line: σ_m = 600, σ_a = 120: usage 0.8 + 0.6 = 1.4, SF = 0.714.
        assert!((safety_factor(600e6, 120e6, &CFRP) - 1.0 / 1.4).abs() < 1e-12);
        assert_eq!(safety_factor(0.0, 0.0, &CFRP), f64::INFINITY);
    }

    /// The critical location is the smallest factor; the tip node is skipped.
    #[test]
    fn critical_location_is_the_smallest_factor() {
        use crate::inflow::Harmonics;
        use num_complex::Complex64;
        let node = |s: f64, m: f64, a: f64| NodeStress {
            s,
            sigma: vec![
                Harmonics {
                    mean: m,
                    amplitudes: vec![Complex64::new(a, 0.0)],
                },
                Harmonics {
                    mean: -m,
                    amplitudes: vec![Complex64::new(0.5 * a, 0.0)],
                },
            ],
        };
        let field = vec![
            node(0.1, 200e6, 60e6),
            node(0.5, 600e6, 120e6),
            node(1.0, 0.0, 0.0),
        ];
        let g = check(&field, &CFRP);
        assert_eq!(g.points.len(), 4);
        let c = g.critical_point().unwrap();
        assert_eq!((c.node, c.point), (1, 0));
        assert!((c.safety_factor - 1.0 / 1.4).abs() < 1e-9);
        assert_eq!(g.failing().count(), 1);
    }
}
