//! Section stress recovery: the axial (normal) stress at user-given points
//! of the blade sections from the internal loads of the beam.
//!
//! At a node with internal force F and moment M (blade frame, what the
//! inboard part exerts on the outboard part, [`crate::steady::NodeResult`])
//! the section's principal frame (e1 along the element, c along the chord
//! towards the leading edge, n normal to the chord towards the thrust side;
//! the element's frame turned by the pretwist from its midpoint to the node)
//! gives the axial force N = −F·e1 (tension positive: the inboard part pulls
//! the outboard part inwards), the flap moment M_c = M·c (about the chord)
//! and the lag moment M_n = M·n. Engineering beam theory with the bending
//! axes through the tension centre (offset e_t ahead of the shear centre,
//! `blade.tension_center_offset`) gives at a point (y along c, z along n,
//! from the shear centre) with modulus E
//!
//! ```text
//! σ = E (ε + κ_c z − κ_n (y − e_t))
//! ε = N / EA,   κ_c = −M_c / EI_flap,   κ_n = −(M_n + e_t N) / EI_edge
//! ```
//!
//! The signs: a positive flap moment M_c is the one a thrust load needs at
//! the root; it bends the blade towards +n, compressing the fibres on the
//! thrust side (z > 0), so κ_c = −M_c/EI_flap with σ = E κ_c z. Likewise a
//! load towards +c (the leading edge) makes M_n < 0 and compresses the
//! leading edge (y > 0). The moment about the shear centre's n axis of the
//! axial force acting at the tension centre is −e_t N; the bending moment
//! about the tension centre is M_n + e_t N. Shear and torsional stresses are
//! not recovered (a propeller's fatigue check is governed by the axial
//! stress of flap and lag bending and the centrifugal force).
//!
//! The map from the six internal loads to σ is linear, so the mean and the
//! complex harmonics of the stress follow from those of the loads.

use num_complex::Complex64;

use crate::beam::BeamModel;
use crate::case::Case;
use crate::inflow::Harmonics;
use crate::interp::linear_clamped;

/// The linear map from the internal loads [F_x, F_y, F_z, M_x, M_y, M_z]
/// (N, N m, blade frame) at node `node` to the axial stress (Pa) at each of
/// the case's stress points: σ_p = Σ_k w_p[k] load[k].
pub fn stress_weights(case: &Case, model: &BeamModel, node: usize) -> Vec<[f64; 6]> {
    let elements = model.elements();
    let Some(el) = elements.get(node.min(elements.len().saturating_sub(1))) else {
        return vec![[0.0; 6]; case.stress_points.len()];
    };
    let s = model.node_s()[node];
    let b = &case.blade;
    let at = |col: &[f64]| linear_clamped(&b.r, col, s);
    // The principal axes at the node: the element's, turned by the pretwist
    // between the element's midpoint and the node.
    let pitch = at(&b.twist) + case.rotor.collective;
    let (sd, cd) = (pitch - el.pitch).sin_cos();
    let [e1, c0, n0] = el.frame;
    let c: [f64; 3] = std::array::from_fn(|k| c0[k] * cd + n0[k] * sd);
    let n: [f64; 3] = std::array::from_fn(|k| n0[k] * cd - c0[k] * sd);
    let (ea, ei_flap, ei_edge) = (at(&b.ea), at(&b.ei_flap), at(&b.ei_edge));
    let e_t = at(&b.tension_center_offset);
    case.stress_points
        .iter()
        .map(|p| {
            let (y, z, e) = (
                linear_clamped(&b.r, &p.y, s),
                linear_clamped(&b.r, &p.z, s),
                linear_clamped(&b.r, &p.modulus, s),
            );
            // σ = E (N/EA − z M_c/EI_flap + (y − e_t)(M_n + e_t N)/EI_edge),
            // N = −F·e1, M_c = M·c, M_n = M·n.
            let per_n = e * (1.0 / ea + (y - e_t) * e_t / ei_edge);
            let mut w = [0.0; 6];
            for k in 0..3 {
                w[k] = -per_n * e1[k];
                w[3 + k] = e * (-z * c[k] / ei_flap + (y - e_t) * n[k] / ei_edge);
            }
            w
        })
        .collect()
}

/// The stress at every stress point of one node: mean and harmonics, Pa.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeStress {
    /// Spanwise coordinate s, m.
    pub s: f64,
    /// One signal per stress point of the case, in its order.
    pub sigma: Vec<Harmonics>,
}

/// The stress signal of loads given as harmonics: σ = Σ_k w[k] load[k].
fn combine(w: &[f64; 6], loads: &[Harmonics; 6]) -> Harmonics {
    let n = loads.iter().map(|h| h.amplitudes.len()).max().unwrap_or(0);
    Harmonics {
        mean: (0..6).map(|k| w[k] * loads[k].mean).sum(),
        amplitudes: (0..n)
            .map(|i| {
                (0..6)
                    .map(|k| w[k] * loads[k].amplitudes.get(i).copied().unwrap_or_default())
                    .sum::<Complex64>()
            })
            .collect(),
    }
}

/// The stresses of a periodic response given per node as the harmonics of
/// its internal loads (the harmonic method's [`crate::harmonic::NodeResponse`],
/// the legacy estimate's nodes, or a steady state with no harmonics), root
/// to tip. Empty when the case has no stress points.
pub fn recover<'a>(
    case: &Case,
    model: &BeamModel,
    internal: impl IntoIterator<Item = &'a [Harmonics; 6]>,
) -> Vec<NodeStress> {
    if case.stress_points.is_empty() {
        return Vec::new();
    }
    internal
        .into_iter()
        .enumerate()
        .map(|(j, loads)| NodeStress {
            s: model.node_s()[j],
            sigma: stress_weights(case, model, j)
                .iter()
                .map(|w| combine(w, loads))
                .collect(),
        })
        .collect()
}

/// The stresses of the root loads alone (e.g. the transient reference,
/// which reports only those), one signal per stress point.
pub fn at_root(case: &Case, model: &BeamModel, root: &[Harmonics; 6]) -> Vec<Harmonics> {
    stress_weights(case, model, 0)
        .iter()
        .map(|w| combine(w, root))
        .collect()
}
