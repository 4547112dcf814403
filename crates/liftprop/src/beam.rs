//! The blade as a rotating Timoshenko beam: elements, matrices, assembly, and
//! the static equilibrium under centrifugal load (the structural half of (3)).
//!
//! # Model
//!
//! - **Elements**: 12-DOF Timoshenko beam elements with the interdependent
//!   shape functions of the paper's appendix 7.1 (shear parameters ψ per
//!   bending plane; ψ = 1, the Euler–Bernoulli element, where no shear stiffness
//!   is given). Element matrices are integrated with 5-point Gauss quadrature
//!   on each piece of the element between the case's stations, of the station
//!   properties interpolated linearly: exact for the piecewise-linear station
//!   data, kinks included, so tapered blades need no special treatment.
//! - **Geometry**: piecewise straight elements between shear-centre nodes, so
//!   sweep, prebend and precone come out of node positions. Each element has a
//!   principal frame (e1 along the element, c along the chord towards the
//!   leading edge, n normal to the chord): the frame (e1, e2, e3) with e3 the
//!   rotor axis made orthogonal to e1, turned by the pitch (built-in twist plus
//!   collective) at the element's midpoint about e1. Within the element the
//!   section's principal axes follow the twist: at each Gauss point the
//!   bending, shear and rotary-inertia tensors and the c.g. offset are turned
//!   by the pretwist relative to the midpoint (the shear parameters ψ use the
//!   midpoint planes; the extension–torsion coupling of pretwist is neglected).
//! - **Clamped root** at the hub radius: node 0 carries no DOFs; the free DOFs
//!   are 6 per node 1..=E in the order u_x, u_y, u_z, θ_x, θ_y, θ_z (blade
//!   frame).
//! - **Matrices**: K_L (EA, GA in both principal directions, GJ, EI_flap about
//!   the chord, EI_edge about the chord normal, the extension–bending coupling
//!   of a tension centre off the shear centre), consistent M (translation,
//!   rotary inertia of both bending planes, polar inertia, coupling through the
//!   c.g. offset), the initial-stress (geometric) stiffness K_G of all six
//!   stress resultants of the static state ([`Stress`]: axial force, both
//!   shear forces, torque, both bending moments) from the second variation of
//!   the strains of a geometrically exact beam, −F·(ψ × u′) + ½F·(ψ × (ψ × e1))
//!   − ½M·(ψ × ψ′), plus the tension–torsion ("trapeze") term ½N k_A² θ_x'²
//!   (k_A: radius of gyration of the tension-carrying area about the shear
//!   centre, by default √(polar_inertia / mass)), K_SP spin softening of the
//!   c.g. in the plane of rotation (with the second-order motion
//!   ½ψ × (ψ × d) of an offset c.g.), and the centrifugal stiffness of the
//!   section's rotational inertia ("propeller moment", Ω²(I_edge − I_flap)
//!   cos 2θ about the blade axis for a section at pitch θ, with its small terms
//!   about the other axes). F_CF is the centrifugal load on the c.g. plus the
//!   propeller moment's torque −½Ω²(I_edge − I_flap) sin 2θ that turns the
//!   section towards flat pitch. Where neither rotary inertia is given, the
//!   propeller moment takes the section as thin (I_edge = polar_inertia,
//!   I_flap = 0). All rotations are rotation vectors ψ (R = exp ψ×), expanded
//!   to second order: docs/structure.md derives every term.
//! - Coriolis (gyroscopic) coupling is not included: the modes are those of the
//!   centrifugally stiffened blade, as in the paper and in Campbell diagrams.

use crate::banded::{BandLu, BandMatrix, SingularMatrix};
use crate::case::{Case, LineariseAbout};
use crate::interp::linear_clamped;

/// DOFs per node.
pub const NODE_DOFS: usize = 6;
/// Half-bandwidth of the assembled matrices: two nodes of six DOFs.
pub const HALF_BANDWIDTH: usize = 2 * NODE_DOFS - 1;

/// Gauss–Legendre points and weights on [−1, 1], 5 points: exact for
/// polynomials up to degree 9 (the element integrands are at most degree 7
/// for linearly varying properties).
pub(crate) const GAUSS: [(f64, f64); 5] = [
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.0, 0.568_888_888_888_888_9),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

type Vec3 = [f64; 3];
type Mat3 = [[f64; 3]; 3];
/// 12 × 12 element matrix, row-major.
pub type ElementMatrix = [[f64; 12]; 12];
/// 6 × 12 shape-function matrix: rows u1, u2, u3, θ1, θ2, θ3 (local).
type Shape = [[f64; 12]; 6];

/// Section properties at one point of an element, principal frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    /// Axial stiffness EA, N.
    pub ea: f64,
    /// Flap bending stiffness (about the chord), N m².
    pub ei_flap: f64,
    /// Edgewise bending stiffness (about the chord normal), N m².
    pub ei_edge: f64,
    /// Torsional stiffness GJ, N m².
    pub gj: f64,
    /// Flap shear stiffness, N (0: shear-rigid).
    pub ga_flap: f64,
    /// Edgewise shear stiffness, N (0: shear-rigid).
    pub ga_edge: f64,
    /// Mass per length, kg/m.
    pub mass: f64,
    /// Mass moment of inertia per length about the shear centre, kg m.
    pub polar_inertia: f64,
    /// Rotary inertia of flap bending (about the chord), kg m.
    pub rotary_flap: f64,
    /// Rotary inertia of edgewise bending (about the chord normal), kg m.
    pub rotary_edge: f64,
    /// C.g. ahead of the shear centre along the chord, m.
    pub cg_offset: f64,
    /// Tension centre (where the axial force acts, and the bending axes
    /// pass) ahead of the shear centre along the chord, m.
    pub tension_offset: f64,
    /// Squared polar radius of gyration k_A² of the tension-carrying area
    /// about the shear centre (the trapeze term), m².
    pub ka2: f64,
    /// Pitch of the section's principal axes relative to the element frame
    /// (the pretwist within the element), rad.
    pub dpitch: f64,
    /// Spanwise coordinate s of the point, m.
    pub s: f64,
}

impl Section {
    /// A symmetric 2 × 2 tensor in (c, n) components of the element frame
    /// with `along_c` along this section's chord and `along_n` along its normal.
    fn in_element_axes(&self, along_c: f64, along_n: f64) -> [[f64; 2]; 2] {
        let (sn, cs) = self.dpitch.sin_cos();
        [
            [
                along_c * cs * cs + along_n * sn * sn,
                (along_c - along_n) * sn * cs,
            ],
            [
                (along_c - along_n) * sn * cs,
                along_c * sn * sn + along_n * cs * cs,
            ],
        ]
    }

    /// The c.g. offset vector in element-frame components (e1, c, n).
    fn cg_vector(&self) -> Vec3 {
        let (sn, cs) = self.dpitch.sin_cos();
        [0.0, self.cg_offset * cs, self.cg_offset * sn]
    }

    /// Section stiffness D (6 × 6) relating the resultants (N, F_c, F_n, M_1,
    /// M_c, M_n) about the shear centre to the strains (ε, γ_c, γ_n, κ_1, κ_c,
    /// κ_n), element axes. A tension centre at t = (t_c, t_n) off the shear
    /// centre stretches its fibre by ε + κ_c t_n − κ_n t_c, which couples
    /// extension with bending (EI about the tension centre).
    fn stiffness(&self) -> [[f64; 6]; 6] {
        let mut d = [[0.0; 6]; 6];
        d[0][0] = self.ea;
        d[3][3] = self.gj;
        let shear = self.in_element_axes(self.ga_edge, self.ga_flap);
        let bend = self.in_element_axes(self.ei_flap, self.ei_edge);
        for a in 0..2 {
            for b in 0..2 {
                d[1 + a][1 + b] = shear[a][b];
                d[4 + a][4 + b] = bend[a][b];
            }
        }
        if self.tension_offset != 0.0 {
            let (sn, cs) = self.dpitch.sin_cos();
            // Fibre strain ε + g·(κ_c, κ_n) with g = (t_n, −t_c).
            let g = [self.tension_offset * sn, -self.tension_offset * cs];
            for a in 0..2 {
                d[0][4 + a] += self.ea * g[a];
                d[4 + a][0] += self.ea * g[a];
                for b in 0..2 {
                    d[4 + a][4 + b] += self.ea * g[a] * g[b];
                }
            }
        }
        d
    }
}

/// One beam element.
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    /// Node indices (node 0 is the clamped root).
    pub nodes: [usize; 2],
    /// Length, m.
    pub length: f64,
    /// Principal frame: `frame[0]` = e1 (axis), `frame[1]` = c (chord, towards
    /// the leading edge), `frame[2]` = n (chord normal), in blade-frame components.
    pub frame: Mat3,
    /// Pitch (twist + collective) used for the principal axes, rad.
    pub pitch: f64,
    /// Shear parameter ψ of the edgewise plane (u along c, rotation about n).
    pub psi_edge: f64,
    /// Shear parameter ψ of the flap plane (u along n, rotation about c).
    pub psi_flap: f64,
    /// Quadrature points along the element: 5-point Gauss rules on each
    /// piece between the case's stations, so that the piecewise-linear
    /// station data are integrated without error across their kinks.
    pub quadrature: Vec<QuadraturePoint>,
    /// Mass per length at the two ends, kg/m.
    pub end_mass: [f64; 2],
}

/// One quadrature point of an element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuadraturePoint {
    /// Position ξ ∈ [−1, 1] along the element.
    pub xi: f64,
    /// Weight in ξ (the weights of an element sum to 2).
    pub weight: f64,
    /// Section properties there.
    pub section: Section,
}

/// The blade's finite-element model.
#[derive(Debug, Clone, PartialEq)]
pub struct BeamModel {
    nodes: Vec<Vec3>,
    node_s: Vec<f64>,
    elements: Vec<Element>,
    /// Element matrices that do not depend on the state, blade frame,
    /// integrated once when the model is built.
    cache: Vec<ElementCache>,
    /// The state-independent matrices assembled once: K_L, K_SP and K_PM per
    /// unit Ω², M (every analysis starts from them).
    assembled: Assembled,
    /// The geometry tangent stiffnesses are taken about.
    linearise_about: LineariseAbout,
}

#[derive(Debug, Clone, PartialEq)]
struct Assembled {
    linear: BandMatrix<f64>,
    spin: BandMatrix<f64>,
    propeller: BandMatrix<f64>,
    mass: BandMatrix<f64>,
}

/// State-independent element matrices in the blade frame.
#[derive(Debug, Clone, PartialEq)]
struct ElementCache {
    k_linear: ElementMatrix,
    mass: ElementMatrix,
    /// Spin softening per unit Ω².
    k_spin: ElementMatrix,
    /// Section-rotation centrifugal stiffness per unit Ω².
    k_propeller: ElementMatrix,
    /// Centrifugal load per unit Ω².
    f_centrifugal: [f64; 12],
    /// Geometric stiffness of each unit stress field of
    /// [`ElementStress::coefficients`]: K_G of a state is their combination,
    /// so no integration is needed per state.
    k_geometric: [ElementMatrix; STRESS_BASIS],
    /// The same in the principal frame, as lists of the nonzero entries
    /// (row, column, value): there each unit field couples only a few DOFs,
    /// so K_G(σ) u is far cheaper there (see [`BeamModel::geometric_force`]).
    k_geometric_local: [Vec<(u8, u8, f64)>; STRESS_BASIS],
    /// The entries of `k_geometric_local` regrouped by row: row a's are
    /// `k_geometric_rows[row_ends[a - 1]..row_ends[a]]` as (unit field,
    /// column, value), in the order of the field-major lists (field by
    /// field, columns ascending), so that a row's sum is formed in a
    /// register with the same terms in the same order (bit for bit the
    /// field-major loop's, whose accumulations of different rows are
    /// independent).
    k_geometric_rows: Vec<(u8, u8, f64)>,
    k_geometric_row_ends: [u16; 12],
    /// The map from the element's DOFs (blade frame) to the resultants of
    /// the linear strains: mean axial force, torque, and the bending moments
    /// about c and n at both ends (rows of [`ElementStress`] in that order: N̄, M₁,
    /// M_c(0), M_c(L), M_n(0), M_n(L)).
    stress_map: [[f64; 12]; 6],
    /// Consistent nodal loads (43) of loads varying linearly between the
    /// element's nodes: columns (p_x, p_y, p_z, m_x) at the first node, then
    /// at the second; rows the 12 element DOFs (blade frame).
    load_matrix: LoadMatrix,
    /// The shape functions N (principal frame) at the points of [`GAUSS`],
    /// for the consistent loads of distributed loads (every aeroelastic
    /// iteration integrates them).
    gauss_shapes: [Shape; 5],
}

/// 12 × 8 map from the loads per length at an element's two nodes,
/// (p_x, p_y, p_z, m_x) each, to its consistent nodal loads (blade frame).
pub type LoadMatrix = [[f64; 8]; 12];

/// Why a structural solve failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BeamError {
    /// The stiffness matrix is singular (e.g. a divergent, buckled state).
    #[error("structural stiffness matrix is singular ({0})")]
    Singular(#[from] SingularMatrix),
    /// The nonlinear static iteration did not converge.
    #[error(
        "static equilibrium did not converge: relative displacement change {residual:.3e} after \
         {iterations} iterations (tolerance {tolerance:.1e})"
    )]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// Last relative displacement change.
        residual: f64,
        /// The tolerance asked for.
        tolerance: f64,
    },
}

/// Settings of the nonlinear static iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticOptions {
    /// Converged when ‖Δu‖ ≤ tolerance ‖u‖.
    pub tolerance: f64,
    /// Give up after this many iterations.
    pub max_iterations: usize,
}

impl Default for StaticOptions {
    fn default() -> Self {
        StaticOptions {
            tolerance: 1e-10,
            max_iterations: 50,
        }
    }
}

/// Number of unit stress fields per element (see [`ElementStress::coefficients`]).
const STRESS_BASIS: usize = 10;

/// The stress resultants of one element in a static state: the force F and
/// the moment M that the outboard part of the blade exerts on the inboard
/// part across a section (tension positive), about the shear centre, in the
/// element's principal frame (e1, c, n) — the material frame of the section,
/// which is what the initial-stress stiffness needs.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ElementStress {
    /// Axial force N(s) = a0 + a1 s + a2 s² with s ∈ [0, L_e] from the
    /// element's first node, N.
    pub axial: [f64; 3],
    /// Shear forces along c and along n (constant along the element), N.
    pub shear: [f64; 2],
    /// Torque about e1 (constant along the element), N m.
    pub torque: f64,
    /// Bending moments about c (flap) and about n (edgewise) at the first and
    /// at the second node, `bending[node][axis]`, linear between, N m.
    pub bending: [[f64; 2]; 2],
}

impl ElementStress {
    /// The coefficients of the unit stress fields, in the order of the cached
    /// geometric stiffness matrices: N = 1, s, s²; F_c; F_n; M_1; M_c at the
    /// first and the second node (linear hat functions); M_n likewise.
    fn coefficients(&self) -> [f64; STRESS_BASIS] {
        let [a0, a1, a2] = self.axial;
        let b = &self.bending;
        [
            a0,
            a1,
            a2,
            self.shear[0],
            self.shear[1],
            self.torque,
            b[0][0],
            b[1][0],
            b[0][1],
            b[1][1],
        ]
    }

    /// The unit stress field `k` of [`Self::coefficients`] at s ∈ [0, L]:
    /// (F, M) in the principal frame.
    fn unit_field(k: usize, s: f64, length: f64) -> (Vec3, Vec3) {
        let t = s / length;
        match k {
            0 => ([1.0, 0.0, 0.0], [0.0; 3]),
            1 => ([s, 0.0, 0.0], [0.0; 3]),
            2 => ([s * s, 0.0, 0.0], [0.0; 3]),
            3 => ([0.0, 1.0, 0.0], [0.0; 3]),
            4 => ([0.0, 0.0, 1.0], [0.0; 3]),
            5 => ([0.0; 3], [1.0, 0.0, 0.0]),
            6 => ([0.0; 3], [0.0, 1.0 - t, 0.0]),
            7 => ([0.0; 3], [0.0, t, 0.0]),
            8 => ([0.0; 3], [0.0, 0.0, 1.0 - t]),
            _ => ([0.0; 3], [0.0, 0.0, t]),
        }
    }

    /// The axial force at distance s from the first node, N.
    pub fn axial_at(&self, s: f64) -> f64 {
        let [a, b, c] = self.axial;
        a + s * (b + s * c)
    }

    /// Force and moment (principal frame) at distance s ∈ [0, L] from the
    /// first node of an element of length L.
    pub fn at(&self, s: f64, length: f64) -> (Vec3, Vec3) {
        let t = s / length;
        let m = |k: usize| (1.0 - t) * self.bending[0][k] + t * self.bending[1][k];
        (
            [self.axial_at(s), self.shear[0], self.shear[1]],
            [self.torque, m(0), m(1)],
        )
    }
}

/// The stress resultants of a static state, element by element (see
/// [`ElementStress`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Stress {
    /// One entry per element, root to tip.
    pub elements: Vec<ElementStress>,
}

impl Stress {
    /// An unstressed blade.
    pub fn zero(elements: usize) -> Stress {
        Stress {
            elements: vec![ElementStress::default(); elements],
        }
    }

    /// The axial force at distance s from the first node of element e, N.
    pub fn axial_at(&self, e: usize, s: f64) -> f64 {
        self.elements[e].axial_at(s)
    }

    /// This state's axial force with the shear forces, torques and bending
    /// moments of `other`.
    pub fn with_bending_of(mut self, other: &Stress) -> Stress {
        for (mine, theirs) in self.elements.iter_mut().zip(&other.elements) {
            *mine = ElementStress {
                axial: mine.axial,
                ..*theirs
            };
        }
        self
    }
}

/// A static solution.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticSolution {
    /// Rotor speed, rad/s.
    pub omega: f64,
    /// Displacements of the free DOFs (6 per node 1..=E), m and rad.
    pub u: Vec<f64>,
    /// Stress resultants of the state.
    pub stress: Stress,
    /// Iterations of the geometric-stiffness update.
    pub iterations: usize,
    /// Last relative displacement change.
    pub residual: f64,
}

fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn normalize(a: Vec3) -> Vec3 {
    let l = dot(a, a).sqrt();
    [a[0] / l, a[1] / l, a[2] / l]
}

/// exp(ψ×): the rotation matrix of a rotation vector (Rodrigues).
fn rotation_matrix(psi: Vec3) -> Mat3 {
    let phi = dot(psi, psi).sqrt();
    let w = skew(psi);
    let w2 = mat3_mul(&w, &w);
    let (a, b) = if phi < 1e-6 {
        (1.0 - phi * phi / 6.0, 0.5 - phi * phi / 24.0)
    } else {
        (phi.sin() / phi, (1.0 - phi.cos()) / (phi * phi))
    };
    std::array::from_fn(|i| {
        std::array::from_fn(|j| f64::from(u8::from(i == j)) + a * w[i][j] + b * w2[i][j])
    })
}

/// Skew matrix [a]× with [a]× b = a × b.
fn skew(a: Vec3) -> Mat3 {
    [[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]]
}

fn mat3_mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

fn trace_of_product(a: &Mat3, b: &Mat3) -> f64 {
    (0..3)
        .map(|i| (0..3).map(|k| a[i][k] * b[k][i]).sum::<f64>())
        .sum()
}

/// The shape functions of appendix 7.1 and their x-derivatives at ξ.
///
/// Rows: u1, u2 (ψ_edge), u3 (ψ_flap), θ1, θ2 (ψ_flap), θ3 (ψ_edge); columns
/// the element DOFs u1..θ3 of node 1, then of node 2.
fn shape(xi: f64, le: f64, psi_edge: f64, psi_flap: f64) -> (Shape, Shape) {
    let mut n = [[0.0; 12]; 6];
    let mut d = [[0.0; 12]; 6];
    let dxi = 2.0 / le; // dξ/dx
    // Axial and torsion: linear.
    for (row, col) in [(0, 0), (3, 3)] {
        n[row][col] = 0.5 * (1.0 - xi);
        n[row][col + 6] = 0.5 * (1.0 + xi);
        d[row][col] = -0.5 * dxi;
        d[row][col + 6] = 0.5 * dxi;
    }
    // Bending in one plane: (displacement row, rotation row, displacement col,
    // rotation col, ψ, sign s) with s = +1 for the edgewise plane (θ3 = du2/dx)
    // and s = −1 for the flap plane (θ2 = −du3/dx): N8 = −N4, N13 = −N17, ...
    for (ur, tr, uc, tc, psi, s) in [(1, 5, 1, 5, psi_edge, 1.0), (2, 4, 2, 4, psi_flap, -1.0)] {
        let c = xi - xi * xi * xi; // ξ − ξ³
        let dc = 1.0 - 3.0 * xi * xi;
        let q = 1.0 - xi * xi;
        let dq = -2.0 * xi;
        // Displacement: N3, N4, N5, N6 (edge) / N7, −N4, N9, −N6 (flap).
        let n3 = 0.5 * (1.0 - xi) - 0.25 * psi * c;
        let n4 = le / 8.0 * (q - psi * c);
        let n5 = 0.5 * (1.0 + xi) + 0.25 * psi * c;
        let n6 = -le / 8.0 * (q + psi * c);
        let dn3 = -0.5 - 0.25 * psi * dc;
        let dn4 = le / 8.0 * (dq - psi * dc);
        let dn5 = 0.5 + 0.25 * psi * dc;
        let dn6 = -le / 8.0 * (dq + psi * dc);
        n[ur][uc] = n3;
        n[ur][tc] = s * n4;
        n[ur][uc + 6] = n5;
        n[ur][tc + 6] = s * n6;
        d[ur][uc] = dn3 * dxi;
        d[ur][tc] = s * dn4 * dxi;
        d[ur][uc + 6] = dn5 * dxi;
        d[ur][tc + 6] = s * dn6 * dxi;
        // Rotation: N17, N18, N19, N20 (edge) / N13 = −N17, N14, N15 = −N19, N16 (flap).
        let n17 = -1.5 / le * psi * q;
        let n18 = 0.5 * (1.0 - xi) - 0.75 * psi * q;
        let n19 = 1.5 / le * psi * q;
        let n20 = 0.5 * (1.0 + xi) - 0.75 * psi * q;
        let dn17 = -1.5 / le * psi * dq;
        let dn18 = -0.5 - 0.75 * psi * dq;
        let dn19 = 1.5 / le * psi * dq;
        let dn20 = 0.5 - 0.75 * psi * dq;
        n[tr][uc] = s * n17;
        n[tr][tc] = n18;
        n[tr][uc + 6] = s * n19;
        n[tr][tc + 6] = n20;
        d[tr][uc] = s * dn17 * dxi;
        d[tr][tc] = dn18 * dxi;
        d[tr][uc + 6] = s * dn19 * dxi;
        d[tr][tc + 6] = dn20 * dxi;
    }
    (n, d)
}

/// k += w Aᵀ S B for 12-column row blocks A, B and a small matrix S.
fn add_triple<const R: usize>(
    k: &mut ElementMatrix,
    a: &[[f64; 12]; R],
    s: &[[f64; R]; R],
    b: &[[f64; 12]; R],
    w: f64,
) {
    let mut sb = [[0.0; 12]; R];
    for i in 0..R {
        for j in 0..12 {
            sb[i][j] = (0..R).map(|l| s[i][l] * b[l][j]).sum();
        }
    }
    for p in 0..12 {
        for i in 0..R {
            let api = a[i][p] * w;
            if api != 0.0 {
                for q in 0..12 {
                    k[p][q] += api * sb[i][q];
                }
            }
        }
    }
}

/// The field-major entry lists of the unit fields regrouped by row (see
/// `ElementCache::k_geometric_rows`): the entries and each row's end.
fn rows_of(fields: &[Vec<(u8, u8, f64)>; STRESS_BASIS]) -> (Vec<(u8, u8, f64)>, [u16; 12]) {
    let mut rows = Vec::with_capacity(fields.iter().map(Vec::len).sum());
    let mut ends = [0u16; 12];
    for (a, end) in ends.iter_mut().enumerate() {
        for (k, entries) in fields.iter().enumerate() {
            rows.extend(
                entries
                    .iter()
                    .filter(|&&(row, _, _)| row as usize == a)
                    .map(|&(_, b, v)| (k as u8, b, v)),
            );
        }
        *end = rows.len() as u16;
    }
    (rows, ends)
}

impl Element {
    /// The element's rotation matrix R with columns e1, c, n: global = R · local.
    fn rot(&self) -> Mat3 {
        let f = &self.frame;
        [
            [f[0][0], f[1][0], f[2][0]],
            [f[0][1], f[1][1], f[2][1]],
            [f[0][2], f[1][2], f[2][2]],
        ]
    }

    /// P (projection on the plane of rotation) in the principal frame: Rᵀ P R.
    fn plane_projection(&self) -> Mat3 {
        let f = &self.frame;
        let mut p = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                p[i][j] = f[i][0] * f[j][0] + f[i][1] * f[j][1];
            }
        }
        p
    }

    fn shape_at(&self, xi: f64) -> (Shape, Shape) {
        shape(xi, self.length, self.psi_edge, self.psi_flap)
    }

    /// The shape functions in the blade frame at ξ ∈ [−1, 1]: row r gives
    /// the field value r (u_x, u_y, u_z, θ_x, θ_y, θ_z, blade frame) at ξ from
    /// the element's 12 DOFs in the blade frame, Fᵀ N(ξ) T (appendix 7.1).
    /// Its transpose carries a distributed load (p_x, p_y, p_z, m_x, 0, 0)
    /// per length to consistent nodal loads (43).
    pub fn shape_in_blade_frame(&self, xi: f64) -> [[f64; 12]; 6] {
        let (n, _) = self.shape_at(xi);
        let f = &self.frame;
        // N T: the columns of block b rotated by F.
        let mut nt = [[0.0; 12]; 6];
        for (row, out) in nt.iter_mut().enumerate() {
            for b in 0..4 {
                for jj in 0..3 {
                    out[3 * b + jj] = (0..3).map(|l| n[row][3 * b + l] * f[l][jj]).sum();
                }
            }
        }
        std::array::from_fn(|r| {
            let (blk, i) = (r / 3, r % 3);
            std::array::from_fn(|j| (0..3).map(|k| f[k][i] * nt[3 * blk + k][j]).sum())
        })
    }

    /// Linear stiffness K_L in the principal frame.
    pub fn linear_stiffness_local(&self) -> ElementMatrix {
        let mut k = [[0.0; 12]; 12];
        for q in &self.quadrature {
            let (xi, w, sec) = (q.xi, q.weight, &q.section);
            let (n, d) = self.shape_at(xi);
            let b = Self::strain_rows(&n, &d);
            // The section's principal axes are turned by its pretwist within
            // the element: shear (γ2 along c, γ3 along n) and bending (κ2
            // about c, κ3 about n) stiffness in element axes.
            add_triple(&mut k, &b, &sec.stiffness(), &b, w * 0.5 * self.length);
        }
        k
    }

    /// Strain rows B (6 × 12): ε, γ_c, γ_n, κ_1, κ_c, κ_n of the element DOFs
    /// (principal frame) at a point with shape functions (n, d).
    fn strain_rows(n: &Shape, d: &Shape) -> Shape {
        let mut b = [[0.0; 12]; 6];
        for j in 0..12 {
            b[0][j] = d[0][j];
            b[1][j] = d[1][j] - n[5][j];
            b[2][j] = d[2][j] + n[4][j];
            b[3][j] = d[3][j];
            b[4][j] = d[4][j];
            b[5][j] = d[5][j];
        }
        b
    }

    /// The linear map (principal frame) from the element DOFs to its
    /// resultants from the linear element end forces K_L q (the material-
    /// frame forces of the linear strains; consistent nodal forces are far
    /// more accurate than pointwise D·ε inside a pretwisted element, whose
    /// section axes turn along it): the mean axial force and torque of the
    /// two ends and the bending moments about c and n at each end, rows as
    /// `ElementCache::stress_map`. At the inner end the resultant is minus
    /// the force on the element, at the outer end the force itself.
    fn stress_map_local(&self) -> [[f64; 12]; 6] {
        let k = self.linear_stiffness_local();
        std::array::from_fn(|row| {
            std::array::from_fn(|j| match row {
                0 => 0.5 * (k[6][j] - k[0][j]),
                1 => 0.5 * (k[9][j] - k[3][j]),
                2 => -k[4][j],
                3 => k[10][j],
                4 => -k[5][j],
                _ => k[11][j],
            })
        })
    }

    /// C.g. translation operator N_cg = N_u − [d]× N_θ (3 × 12).
    fn cg_shape(n: &Shape, d: Vec3) -> [[f64; 12]; 3] {
        let dx = skew(d);
        let mut out = [[0.0; 12]; 3];
        for i in 0..3 {
            for j in 0..12 {
                out[i][j] = n[i][j] - (0..3).map(|k| dx[i][k] * n[3 + k][j]).sum::<f64>();
            }
        }
        out
    }

    /// Consistent mass matrix M in the principal frame.
    pub fn mass_local(&self) -> ElementMatrix {
        let mut m = [[0.0; 12]; 12];
        for q in &self.quadrature {
            let (xi, w, sec) = (q.xi, q.weight, &q.section);
            let (n, _) = self.shape_at(xi);
            let dx = skew(sec.cg_vector());
            let mut s = [[0.0; 6]; 6];
            for i in 0..3 {
                s[i][i] = sec.mass;
                for j in 0..3 {
                    s[i][3 + j] = -sec.mass * dx[i][j];
                    s[3 + i][j] = sec.mass * dx[i][j];
                }
            }
            s[3][3] += sec.polar_inertia;
            let rot = sec.in_element_axes(sec.rotary_flap, sec.rotary_edge);
            for a in 0..2 {
                for b in 0..2 {
                    s[4 + a][4 + b] += rot[a][b];
                }
            }
            add_triple(&mut m, &n, &s, &n, w * 0.5 * self.length);
        }
        m
    }

    /// Initial-stress (geometric) stiffness K_G of the stress field
    /// `field(s) = (F, M)` (principal frame, s from the first node), from the
    /// second variation of the geometrically exact strains about the
    /// prestressed state with rotation vectors ψ:
    ///
    ///   ½ δ²W = −F·(ψ × u′) + ½ F·(ψ × (ψ × e1)) − ½ M·(ψ × ψ′) + ½ N k_A² θ1′²,
    ///
    /// i.e. the force strain Γ = Rᵀ(e1 + u′) − e1 and the curvature
    /// K = ψ′ − ½ ψ × ψ′ to second order, plus the tension–torsion
    /// ("trapeze") stretching of the off-axis fibres. For F = N e1 this is
    /// ½N(u′² − γ²); the axial part is taken as ½N(u2′² + u3′²) (see below),
    /// the same for shear-rigid bending.
    fn geometric_stiffness_local(&self, field: impl Fn(f64) -> (Vec3, Vec3)) -> ElementMatrix {
        let mut k = [[0.0; 12]; 12];
        for q in &self.quadrature {
            let (xi, w, sec) = (q.xi, q.weight, &q.section);
            let (n, d) = self.shape_at(xi);
            let (f, m) = field(0.5 * (1.0 + xi) * self.length);
            // z = (ψ, u′, ψ′); ½ zᵀ S z is the integrand above. The axial
            // force takes the form ½N(u2′² + u3′²) (it acts along the
            // deflected axis, Engesser), which equals the exact
            // N(ψ3 u2′ − ψ2 u3′) − ½N(ψ2² + ψ3²) up to ½Nγ² of the shear
            // strains: so that the static state keeps its equilibrium with
            // the loads on the deflected centreline when the blade deforms
            // in shear under a large centrifugal force.
            let rows = [n[3], n[4], n[5], d[0], d[1], d[2], d[3], d[4], d[5]];
            let mut st = [[0.0; 9]; 9];
            let shear = [0.0, f[1], f[2]];
            let fx = skew(shear);
            let mx = skew(m);
            for i in 0..3 {
                for j in 0..3 {
                    // ψᵀ [F⊥]× u′ and ½ ψᵀ [M]× ψ′, symmetrised.
                    st[i][3 + j] = fx[i][j];
                    st[3 + j][i] = fx[i][j];
                    st[i][6 + j] = 0.5 * mx[i][j];
                    st[6 + j][i] = 0.5 * mx[i][j];
                }
                // ½ ψᵀ ½(F⊥ e1ᵀ + e1 F⊥ᵀ) ψ = ½ ψ1 (F⊥·ψ).
                st[0][i] += 0.5 * shear[i];
                st[i][0] += 0.5 * shear[i];
            }
            st[4][4] += f[0];
            st[5][5] += f[0];
            st[6][6] += f[0] * sec.ka2;
            add_triple(&mut k, &rows, &st, &rows, w * 0.5 * self.length);
        }
        k
    }

    /// Inertia tensor of the section's mass distribution about its c.g.,
    /// principal frame, for the centrifugal terms of the section rotation.
    fn section_spread(sec: &Section) -> Mat3 {
        let (ie, ifl) = if sec.rotary_edge == 0.0 && sec.rotary_flap == 0.0 {
            (sec.polar_inertia, 0.0)
        } else {
            (sec.rotary_edge, sec.rotary_flap)
        };
        // Second moments ∫ρ c², ∫ρ n² about the c.g. (the c.g. offset is along
        // the chord), in element axes.
        let ie = (ie - sec.mass * sec.cg_offset * sec.cg_offset).max(0.0);
        let q = sec.in_element_axes(ie, ifl);
        [
            [0.0, 0.0, 0.0],
            [0.0, q[0][0], q[0][1]],
            [0.0, q[1][0], q[1][1]],
        ]
    }

    /// Centrifugal stiffness of the section's rotational inertia, H (3 × 3), per
    /// unit Ω², and the torque g per unit Ω², from the centrifugal potential
    /// V = −½Ω² tr(P R Q Rᵀ) of a section with spread Q turned by a small rotation.
    fn rotation_terms(p: &Mat3, q: &Mat3) -> (Mat3, Vec3) {
        let basis = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let th: Vec<Mat3> = basis.iter().map(|&e| skew(e)).collect();
        let mut h = [[0.0; 3]; 3];
        let mut g = [0.0; 3];
        for a in 0..3 {
            let aq = mat3_mul(&th[a], q);
            let qa = mat3_mul(q, &th[a]);
            g[a] = 0.5 * (trace_of_product(p, &aq) - trace_of_product(p, &qa));
            for b in 0..3 {
                let ab = mat3_mul(&th[a], &th[b]);
                let ba = mat3_mul(&th[b], &th[a]);
                let abq = mat3_mul(&ab, q);
                let baq = mat3_mul(&ba, q);
                let qab = mat3_mul(q, &ab);
                let qba = mat3_mul(q, &ba);
                let aqb = mat3_mul(&mat3_mul(&th[a], q), &th[b]);
                let bqa = mat3_mul(&mat3_mul(&th[b], q), &th[a]);
                let e = 0.25 * (trace_of_product(p, &abq) + trace_of_product(p, &baq))
                    + 0.25 * (trace_of_product(p, &qab) + trace_of_product(p, &qba))
                    - 0.5 * (trace_of_product(p, &aqb) + trace_of_product(p, &bqa));
                h[a][b] = -e;
            }
        }
        (h, g)
    }

    /// Spin softening K_SP and the section-rotation centrifugal stiffness
    /// K_PM, both per unit Ω², principal frame.
    fn centrifugal_stiffness_local(&self, x1: Vec3, x2: Vec3) -> (ElementMatrix, ElementMatrix) {
        let p = self.plane_projection();
        let mut ksp = [[0.0; 12]; 12];
        let mut kpm = [[0.0; 12]; 12];
        for q in &self.quadrature {
            let (xi, w, sec) = (q.xi, q.weight, &q.section);
            let (n, _) = self.shape_at(xi);
            let d = sec.cg_vector();
            let ncg = Self::cg_shape(&n, d);
            let mp = p.map(|row| row.map(|v| -sec.mass * v));
            add_triple(&mut ksp, &ncg, &mp, &ncg, w * 0.5 * self.length);
            let nt = [n[3], n[4], n[5]];
            // The offset c.g. moves by R d − d = ψ × d + ½ ψ × (ψ × d): its
            // second-order part in the centrifugal potential
            // −½Ω² m |P x_cg|² is −½Ω² m (P x_cg)·(ψ × (ψ × d)), so the
            // stiffness per Ω² is −m (½(a dᵀ + d aᵀ) − (a·d) I), a = P x_cg.
            // It restores what N_cg (first order only) leaves out: the
            // torsional Ω² m |Pd|² and the bending–torsion coupling
            // m Ω² x e ψ_x (ψ·d̂) of the centrifugal force on the offset c.g.
            if sec.cg_offset != 0.0 {
                let a = self.cg_in_plane(xi, sec, x1, x2);
                let ad = dot(a, d);
                let kc: Mat3 = std::array::from_fn(|i| {
                    std::array::from_fn(|j| {
                        let diag = if i == j { ad } else { 0.0 };
                        -sec.mass * (0.5 * (a[i] * d[j] + d[i] * a[j]) - diag)
                    })
                });
                add_triple(&mut ksp, &nt, &kc, &nt, w * 0.5 * self.length);
            }
            let (h, _) = Self::rotation_terms(&p, &Self::section_spread(sec));
            add_triple(&mut kpm, &nt, &h, &nt, w * 0.5 * self.length);
        }
        (ksp, kpm)
    }

    /// P x_cg, the c.g.'s position projected on the plane of rotation, in
    /// principal-frame components, at ξ for node positions `x1`, `x2`.
    fn cg_in_plane(&self, xi: f64, sec: &Section, x1: Vec3, x2: Vec3) -> Vec3 {
        let p = self.plane_projection();
        let r = self.rot();
        let (a, b) = (0.5 * (1.0 - xi), 0.5 * (1.0 + xi));
        let d = sec.cg_vector();
        let xg: Vec3 = std::array::from_fn(|i| {
            a * x1[i] + b * x2[i] + d[1] * self.frame[1][i] + d[2] * self.frame[2][i]
        });
        // Position in principal-frame components: Rᵀ x.
        let xl: Vec3 = std::array::from_fn(|i| (0..3).map(|k| r[k][i] * xg[k]).sum());
        std::array::from_fn(|i| dot(p[i], xl))
    }

    /// Centrifugal load per unit Ω², principal frame, for node positions
    /// `x1`, `x2` (blade frame).
    fn centrifugal_load_local(&self, x1: Vec3, x2: Vec3) -> [f64; 12] {
        let p = self.plane_projection();
        let mut f = [0.0; 12];
        for q in &self.quadrature {
            let (xi, w, sec) = (q.xi, q.weight, &q.section);
            let (n, _) = self.shape_at(xi);
            let d = sec.cg_vector();
            let ncg = Self::cg_shape(&n, d);
            let a = self.cg_in_plane(xi, sec, x1, x2);
            let pf: Vec3 = a.map(|v| sec.mass * v);
            let (_, torque) = Self::rotation_terms(&p, &Self::section_spread(sec));
            let jw = w * 0.5 * self.length;
            for j in 0..12 {
                f[j] += jw
                    * ((0..3).map(|i| ncg[i][j] * pf[i]).sum::<f64>()
                        + (0..3).map(|i| n[3 + i][j] * torque[i]).sum::<f64>());
            }
        }
        f
    }

    /// T (12 × 12) maps blade-frame element DOFs to principal-frame ones.
    fn to_local(&self, global: &[f64; 12]) -> [f64; 12] {
        self.rotate_blocks(global, false)
    }

    /// The block rotation T = blockdiag(F, F, F, F), F the rows e1, c, n
    /// (`transpose`: Tᵀ, principal frame → blade frame).
    fn rotate_blocks(&self, v: &[f64; 12], transpose: bool) -> [f64; 12] {
        let f = &self.frame;
        std::array::from_fn(|row| {
            let (blk, i) = (row / 3, row % 3);
            (0..3)
                .map(|k| if transpose { f[k][i] } else { f[i][k] } * v[3 * blk + k])
                .sum()
        })
    }

    /// Tᵀ K T: a principal-frame element matrix in the blade frame.
    pub fn to_global_matrix(&self, k: &ElementMatrix) -> ElementMatrix {
        let f = &self.frame;
        // T = blockdiag(F) where F rows are e1, c, n.
        let mut kt = [[0.0; 12]; 12]; // K T
        for i in 0..12 {
            for blk in 0..4 {
                for jj in 0..3 {
                    kt[i][3 * blk + jj] = (0..3).map(|l| k[i][3 * blk + l] * f[l][jj]).sum();
                }
            }
        }
        let mut out = [[0.0; 12]; 12];
        for blk in 0..4 {
            for ii in 0..3 {
                for j in 0..12 {
                    out[3 * blk + ii][j] = (0..3).map(|l| f[l][ii] * kt[3 * blk + l][j]).sum();
                }
            }
        }
        out
    }

    fn to_global_vector(&self, v: &[f64; 12]) -> [f64; 12] {
        self.rotate_blocks(v, true)
    }
}

/// Free-DOF index of (node, dof); `None` for the clamped root.
pub fn dof_index(node: usize, dof: usize) -> Option<usize> {
    (node > 0).then(|| NODE_DOFS * (node - 1) + dof)
}

impl BeamModel {
    /// Builds the beam of a case: `structure.elements` equal elements from the
    /// hub radius to the tip along the (preconed) blade axis.
    pub fn from_case(case: &Case) -> BeamModel {
        let b = &case.blade;
        let rot = &case.rotor;
        let e_count = case.structure.elements;
        let (s0, s1) = (rot.hub_radius, rot.radius);
        let (cb, sb) = (rot.precone.cos(), rot.precone.sin());
        let at = |col: &[f64], s: f64| linear_clamped(&b.r, col, s);
        let node_s: Vec<f64> = (0..=e_count)
            .map(|i| s0 + (s1 - s0) * i as f64 / e_count as f64)
            .collect();
        let nodes: Vec<Vec3> = node_s
            .iter()
            .map(|&s| {
                let y = at(&b.sweep, s);
                let z = at(&b.prebend, s);
                [s * cb - z * sb, y, s * sb + z * cb]
            })
            .collect();
        let ga = |col: &Option<Vec<f64>>, s: f64| col.as_ref().map_or(0.0, |c| at(c, s));
        let elements = (0..e_count)
            .map(|e| {
                let (p1, p2) = (nodes[e], nodes[e + 1]);
                let axis = [p2[0] - p1[0], p2[1] - p1[1], p2[2] - p1[2]];
                let length = dot(axis, axis).sqrt();
                let e1 = normalize(axis);
                // e3: the rotor axis made orthogonal to the element; for an
                // element along the rotor axis (a degenerate blade shape) the
                // in-plane direction y takes its role.
                let z = [0.0, 0.0, 1.0];
                let zp = [
                    z[0] - e1[2] * e1[0],
                    z[1] - e1[2] * e1[1],
                    z[2] - e1[2] * e1[2],
                ];
                let e3 = if dot(zp, zp) > 1e-12 {
                    normalize(zp)
                } else {
                    normalize(cross(e1, [0.0, 1.0, 0.0]))
                };
                let e2 = cross(e3, e1);
                let sm = 0.5 * (node_s[e] + node_s[e + 1]);
                let pitch = at(&b.twist, sm) + rot.collective;
                let (cp, sp) = (pitch.cos(), pitch.sin());
                let c: Vec3 = std::array::from_fn(|i| cp * e2[i] + sp * e3[i]);
                let n: Vec3 = std::array::from_fn(|i| -sp * e2[i] + cp * e3[i]);
                let (sa, sb) = (node_s[e], node_s[e + 1]);
                let section = |s: f64| Section {
                    ea: at(&b.ea, s),
                    ei_flap: at(&b.ei_flap, s),
                    ei_edge: at(&b.ei_edge, s),
                    gj: at(&b.gj, s),
                    ga_flap: ga(&b.ga_flap, s),
                    ga_edge: ga(&b.ga_edge, s),
                    mass: at(&b.mass, s),
                    polar_inertia: at(&b.polar_inertia, s),
                    rotary_flap: at(&b.rotary_inertia_flap, s),
                    rotary_edge: at(&b.rotary_inertia_edge, s),
                    cg_offset: at(&b.cg_offset, s),
                    tension_offset: at(&b.tension_center_offset, s),
                    ka2: match &b.tension_radius_of_gyration {
                        Some(k) => at(k, s).powi(2),
                        None => at(&b.polar_inertia, s) / at(&b.mass, s),
                    },
                    dpitch: at(&b.twist, s) + rot.collective - pitch,
                    s,
                };
                // Pieces between the stations inside the element.
                let mut cuts = vec![sa];
                cuts.extend(b.r.iter().copied().filter(|&r| r > sa && r < sb));
                cuts.push(sb);
                let quadrature: Vec<QuadraturePoint> = cuts
                    .windows(2)
                    .flat_map(|piece| {
                        let (pa, pb) = (piece[0], piece[1]);
                        GAUSS.iter().map(move |&(g, w)| {
                            let s = 0.5 * (pa + pb) + 0.5 * g * (pb - pa);
                            (
                                2.0 * (s - sa) / (sb - sa) - 1.0,
                                w * (pb - pa) / (sb - sa),
                                s,
                            )
                        })
                    })
                    .map(|(xi, weight, s)| QuadraturePoint {
                        xi,
                        weight,
                        section: section(s),
                    })
                    .collect();
                let mean = |f: fn(&Section) -> f64| {
                    quadrature
                        .iter()
                        .map(|q| 0.5 * q.weight * f(&q.section))
                        .sum::<f64>()
                };
                let psi = |ei: f64, ga: f64| {
                    if ga > 0.0 {
                        1.0 / (1.0 + 12.0 * ei / (ga * length * length))
                    } else {
                        1.0
                    }
                };
                Element {
                    nodes: [e, e + 1],
                    length,
                    frame: [e1, c, n],
                    pitch,
                    psi_edge: psi(mean(|s| s.ei_edge), mean(|s| s.ga_edge)),
                    psi_flap: psi(mean(|s| s.ei_flap), mean(|s| s.ga_flap)),
                    end_mass: [at(&b.mass, sa), at(&b.mass, sb)],
                    quadrature,
                }
            })
            .collect::<Vec<Element>>();
        Self::build(
            nodes,
            node_s,
            elements,
            case.structure.linearise_about,
            true,
        )
    }

    /// The model of the given geometry: element caches and the assembled
    /// state-independent matrices (and the consistent-load maps, if asked).
    fn build(
        nodes: Vec<Vec3>,
        node_s: Vec<f64>,
        elements: Vec<Element>,
        linearise_about: LineariseAbout,
        with_load_maps: bool,
    ) -> BeamModel {
        let cache = elements
            .iter()
            .map(|el| {
                let (x1, x2) = (nodes[el.nodes[0]], nodes[el.nodes[1]]);
                let (ksp, kpm) = el.centrifugal_stiffness_local(x1, x2);
                let f = el.centrifugal_load_local(x1, x2);
                let local_map = el.stress_map_local();
                let local_kg: [ElementMatrix; STRESS_BASIS] = std::array::from_fn(|k| {
                    el.geometric_stiffness_local(|s| ElementStress::unit_field(k, s, el.length))
                });
                ElementCache {
                    k_geometric: std::array::from_fn(|k| el.to_global_matrix(&local_kg[k])),
                    k_geometric_local: local_kg.map(|g| {
                        let mut entries = Vec::new();
                        for (a, row) in g.iter().enumerate() {
                            for (b, &v) in row.iter().enumerate() {
                                if v != 0.0 {
                                    entries.push((a as u8, b as u8, v));
                                }
                            }
                        }
                        entries
                    }),
                    k_geometric_rows: Vec::new(),
                    k_geometric_row_ends: [0; 12],
                    // Columns in the blade frame: B_local T.
                    stress_map: local_map.map(|row| {
                        let mut g = [0.0; 12];
                        for blk in 0..4 {
                            for jj in 0..3 {
                                g[3 * blk + jj] =
                                    (0..3).map(|l| row[3 * blk + l] * el.frame[l][jj]).sum();
                            }
                        }
                        g
                    }),
                    k_linear: el.to_global_matrix(&el.linear_stiffness_local()),
                    mass: el.to_global_matrix(&el.mass_local()),
                    k_spin: el.to_global_matrix(&ksp),
                    k_propeller: el.to_global_matrix(&kpm),
                    f_centrifugal: el.to_global_vector(&f),
                    load_matrix: [[0.0; 8]; 12],
                    gauss_shapes: GAUSS.map(|(xi, _)| el.shape_at(xi).0),
                }
            })
            .map(|mut c: ElementCache| {
                let (rows, ends) = rows_of(&c.k_geometric_local);
                c.k_geometric_rows = rows;
                c.k_geometric_row_ends = ends;
                c
            })
            .collect();
        let empty = BandMatrix::zeros(0, 0, 0);
        let mut model = BeamModel {
            nodes,
            node_s,
            elements,
            cache,
            linearise_about,
            assembled: Assembled {
                linear: empty.clone(),
                spin: empty.clone(),
                propeller: empty.clone(),
                mass: empty,
            },
        };
        model.assembled = Assembled {
            linear: model.assemble(|e, _| model.cache[e].k_linear),
            spin: model.assemble(|e, _| model.cache[e].k_spin),
            propeller: model.assemble(|e, _| model.cache[e].k_propeller),
            mass: model.assemble(|e, _| model.cache[e].mass),
        };
        if !with_load_maps {
            return model;
        }
        for e in 0..model.elements.len() {
            let (sa, sb) = (model.node_s[e], model.node_s[e + 1]);
            let mut w = [[0.0; 8]; 12];
            for col in 0..8 {
                let (end, k) = (col / 4, col % 4);
                // A unit load at one node falling linearly to zero at the other.
                let f = model.element_distributed_load(e, &|_, s| {
                    let t = ((s - sa) / (sb - sa)).clamp(0.0, 1.0);
                    let shape = if end == 0 { 1.0 - t } else { t };
                    std::array::from_fn(|c| if c == k { shape } else { 0.0 })
                });
                for (row, wr) in w.iter_mut().enumerate() {
                    wr[col] = f[row];
                }
            }
            model.cache[e].load_matrix = w;
        }
        model
    }

    /// Shear-centre node positions in the blade frame, m; node 0 is the clamped root.
    pub fn nodes(&self) -> &[[f64; 3]] {
        &self.nodes
    }

    /// Spanwise coordinate s of each node (the station radius r of the case), m.
    pub fn node_s(&self) -> &[f64] {
        &self.node_s
    }

    /// Elements, root to tip.
    pub fn elements(&self) -> &[Element] {
        &self.elements
    }

    /// Number of free DOFs (6 per non-root node).
    pub fn dofs(&self) -> usize {
        NODE_DOFS * self.elements.len()
    }

    fn empty(&self) -> BandMatrix<f64> {
        BandMatrix::zeros(self.dofs(), HALF_BANDWIDTH, HALF_BANDWIDTH)
    }

    fn element_dofs(el: &Element) -> [Option<usize>; 12] {
        std::array::from_fn(|j| dof_index(el.nodes[j / 6], j % 6))
    }

    /// Assembles blade-frame element matrices into the free-DOF band matrix.
    fn assemble(&self, global: impl Fn(usize, &Element) -> ElementMatrix) -> BandMatrix<f64> {
        let mut k = self.empty();
        for (e, el) in self.elements.iter().enumerate() {
            Self::add_element(&mut k, el, &global(e, el));
        }
        k
    }

    /// Adds a blade-frame element matrix into a free-DOF band matrix. An
    /// element joins consecutive nodes, so its free DOFs are consecutive
    /// (the clamped root's six left out): one dense block.
    fn add_element(k: &mut BandMatrix<f64>, el: &Element, ke: &ElementMatrix) {
        let [a, b] = el.nodes;
        if b == a + 1 {
            match dof_index(a, 0) {
                Some(first) => k.add_block(first, ke, 0),
                None => k.add_block(0, ke, NODE_DOFS),
            }
            return;
        }
        let map = Self::element_dofs(el);
        for (r, ir) in map.iter().enumerate() {
            let Some(i) = *ir else { continue };
            for (c, ic) in map.iter().enumerate() {
                if let Some(j) = *ic {
                    k.add(i, j, ke[r][c]);
                }
            }
        }
    }

    /// Linear stiffness K_L (blade frame, free DOFs).
    pub fn linear_stiffness(&self) -> BandMatrix<f64> {
        self.assembled.linear.clone()
    }

    /// Consistent mass matrix M.
    pub fn mass(&self) -> BandMatrix<f64> {
        self.assembled.mass.clone()
    }

    /// The consistent mass matrix M without a copy (for products and
    /// factorisations that only read it).
    pub fn mass_matrix(&self) -> &BandMatrix<f64> {
        &self.assembled.mass
    }

    /// Initial-stress (geometric) stiffness K_G of a stress state.
    pub fn geometric_stiffness(&self, stress: &Stress) -> BandMatrix<f64> {
        // The cached unit-field matrices combined straight into the band
        // (this runs in every structural iteration).
        let mut k = self.empty();
        for (e, el) in self.elements.iter().enumerate() {
            Self::add_element(&mut k, el, &self.element_geometric_stiffness(e, stress));
        }
        k
    }

    /// K_G(σ) u for a stress state, element by element without assembling
    /// K_G (for repeated internal-force evaluations).
    pub fn geometric_force(&self, stress: &Stress, u: &[f64]) -> Vec<f64> {
        let mut f = vec![0.0; self.dofs()];
        self.geometric_force_into(stress, u, &mut f);
        f
    }

    /// [`Self::geometric_force`] written into `f` (overwritten), so that
    /// repeated evaluations reuse one buffer.
    pub fn geometric_force_into(&self, stress: &Stress, u: &[f64], f: &mut [f64]) {
        assert_eq!(f.len(), self.dofs(), "one force per free DOF");
        f.fill(0.0);
        for (e, el) in self.elements.iter().enumerate() {
            // In the principal frame, T K_G Tᵀ being sparse there: the
            // element's DOFs turned in, the force turned back out.
            let c = stress.elements[e].coefficients();
            let ql = el.to_local(&self.element_vector(e, u));
            // Padded to 16 and indexed `& 15`: provably in bounds, so the
            // inner loops have no bounds checks (the entries are < 12).
            let mut q16 = [0.0; 16];
            q16[..12].copy_from_slice(&ql);
            let cache = &self.cache[e];
            let fl: [f64; 12] = if c.iter().all(|&ck| ck != 0.0) {
                // Row by row, each sum in a register: the terms and their
                // order per row are those of the field-major loop below
                // (bit-identical), without a store and reload per term.
                let mut c16 = [0.0; 16];
                c16[..STRESS_BASIS].copy_from_slice(&c);
                let rows = &cache.k_geometric_rows;
                let mut begin = 0;
                std::array::from_fn(|a| {
                    let end = cache.k_geometric_row_ends[a] as usize;
                    let mut acc = 0.0;
                    for &(k, b, v) in &rows[begin..end] {
                        acc += c16[(k & 15) as usize] * v * q16[(b & 15) as usize];
                    }
                    begin = end;
                    acc
                })
            } else {
                let mut f16 = [0.0; 16];
                for (ck, entries) in c.iter().zip(&cache.k_geometric_local) {
                    // Unit fields without stress cost nothing (the transient
                    // passes the change of the axial force only).
                    if *ck == 0.0 {
                        continue;
                    }
                    for &(a, b, v) in entries {
                        f16[(a & 15) as usize] += ck * v * q16[(b & 15) as usize];
                    }
                }
                std::array::from_fn(|k| f16[k])
            };
            let fe = el.to_global_vector(&fl);
            self.scatter_add(el, &fe, f);
        }
    }

    /// f += the element vector `fe` (blade frame) on the element's free DOFs.
    fn scatter_add(&self, el: &Element, fe: &[f64; 12], f: &mut [f64]) {
        let [a, b] = el.nodes;
        if b == a + 1 {
            // Consecutive free DOFs (the clamped root's six left out).
            let (first, skip) = match dof_index(a, 0) {
                Some(first) => (first, 0),
                None => (0, NODE_DOFS),
            };
            for (fi, v) in f[first..first + 12 - skip].iter_mut().zip(&fe[skip..]) {
                *fi += v;
            }
            return;
        }
        for (a, ia) in Self::element_dofs(el).iter().enumerate() {
            if let Some(i) = *ia {
                f[i] += fe[a];
            }
        }
    }

    /// Element geometric stiffness (blade frame) from the cached unit fields.
    fn element_geometric_stiffness(&self, e: usize, stress: &Stress) -> ElementMatrix {
        let c = stress.elements[e].coefficients();
        let g = &self.cache[e].k_geometric;
        let mut out = [[0.0; 12]; 12];
        for (ck, gk) in c.iter().zip(g) {
            if *ck == 0.0 {
                continue;
            }
            // As one run of 144 (vectorises).
            for (o, v) in out.as_flattened_mut().iter_mut().zip(gk.as_flattened()) {
                *o += ck * v;
            }
        }
        out
    }

    /// Spin softening K_SP at rotor speed `omega` (rad/s).
    pub fn spin_softening(&self, omega: f64) -> BandMatrix<f64> {
        let mut k = self.empty();
        k.add_scaled(&self.assembled.spin, omega * omega);
        k
    }

    /// Centrifugal stiffness of the section rotations (propeller moment) at `omega`.
    pub fn propeller_moment_stiffness(&self, omega: f64) -> BandMatrix<f64> {
        let mut k = self.empty();
        k.add_scaled(&self.assembled.propeller, omega * omega);
        k
    }

    /// K_L + K_SP(Ω) + K_PM(Ω): the stiffness before the axial-force term.
    pub fn rotating_stiffness(&self, omega: f64) -> BandMatrix<f64> {
        let w2 = omega * omega;
        let mut k = self.assembled.linear.clone();
        k.add_scaled(&self.assembled.spin, w2);
        k.add_scaled(&self.assembled.propeller, w2);
        k
    }

    /// Centrifugal load vector F_CF at `omega` (free DOFs, blade frame), N and N m.
    pub fn centrifugal_load(&self, omega: f64) -> Vec<f64> {
        let w2 = omega * omega;
        let mut f = vec![0.0; self.dofs()];
        for (e, el) in self.elements.iter().enumerate() {
            let fg = &self.cache[e].f_centrifugal;
            for (a, ia) in Self::element_dofs(el).iter().enumerate() {
                if let Some(i) = *ia {
                    f[i] += w2 * fg[a];
                }
            }
        }
        f
    }

    /// Consistent nodal loads (43) of distributed loads that vary linearly
    /// between the nodes: `p[node]` = (p_x, p_y, p_z, m_x) at each node 0..=E,
    /// forces per length (N/m) and the moment per length about the blade's x
    /// axis (N m/m), blade frame. F = ∫ Nᵀ p dx over each element, in its
    /// principal frame, on the free DOFs.
    pub fn distributed_load_vector(&self, p: &[[f64; 4]]) -> Vec<f64> {
        assert_eq!(p.len(), self.nodes.len(), "one load per node, root to tip");
        let mut f = vec![0.0; self.dofs()];
        for (e, el) in self.elements.iter().enumerate() {
            let fe = self.element_nodal_loads(e, [p[e], p[e + 1]]);
            for (a, ia) in Self::element_dofs(el).iter().enumerate() {
                if let Some(i) = *ia {
                    f[i] += fe[a];
                }
            }
        }
        f
    }

    /// The consistent-load map (43) of element `e` (see [`LoadMatrix`]).
    pub fn load_matrix(&self, e: usize) -> &LoadMatrix {
        &self.cache[e].load_matrix
    }

    /// Element `e`'s consistent nodal loads (blade frame) of loads per length
    /// varying linearly between its nodes, `p` = (p_x, p_y, p_z, m_x) at the
    /// first and the second node. Generic over the scalar, so complex
    /// amplitudes pass through unchanged.
    pub fn element_nodal_loads<T>(&self, e: usize, p: [[T; 4]; 2]) -> [T; 12]
    where
        T: Copy + std::ops::Mul<f64, Output = T> + std::iter::Sum<T>,
    {
        let w = &self.cache[e].load_matrix;
        std::array::from_fn(|row| (0..8).map(|c| p[c / 4][c % 4] * w[row][c]).sum())
    }

    /// Free-DOF indices of element `e`'s 12 DOFs (`None` at the clamped root).
    pub fn element_dof_indices(&self, e: usize) -> [Option<usize>; 12] {
        Self::element_dofs(&self.elements[e])
    }

    /// Element `e`'s tangent stiffness about the state (`omega`, `stress`),
    /// K_L + K_SP + K_PM + K_G(σ), blade frame.
    pub fn element_stiffness_about(&self, e: usize, omega: f64, stress: &Stress) -> ElementMatrix {
        let c = &self.cache[e];
        let w2 = omega * omega;
        let kg = self.element_geometric_stiffness(e, stress);
        std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                c.k_linear[i][j] + w2 * (c.k_spin[i][j] + c.k_propeller[i][j]) + kg[i][j]
            })
        })
    }

    /// Element `e`'s consistent mass matrix, blade frame.
    pub fn element_mass(&self, e: usize) -> &ElementMatrix {
        &self.cache[e].mass
    }

    /// The finite-element displacement field at spanwise coordinate `s` (m):
    /// (u_x, u_y, u_z, θ_x, θ_y, θ_z) in the blade frame, interpolated with
    /// the element's own shape functions (appendix 7.1) from the free-DOF
    /// vector `u`; clamped to the blade's ends.
    pub fn displacement_at(&self, u: &[f64], s: f64) -> [f64; 6] {
        let (e, xi) = self.element_at(s);
        let el = &self.elements[e];
        let ql = el.to_local(&self.element_vector(e, u));
        let (n, _) = el.shape_at(xi);
        let local: [f64; 6] = std::array::from_fn(|r| (0..12).map(|j| n[r][j] * ql[j]).sum());
        // Back to the blade frame: both the translation and the rotation triad.
        let f = &el.frame;
        std::array::from_fn(|r| {
            let (blk, i) = (r / 3, r % 3);
            (0..3).map(|k| f[k][i] * local[3 * blk + k]).sum()
        })
    }

    /// The element holding spanwise coordinate s and the element coordinate
    /// ξ ∈ [−1, 1] of s in it (clamped to the blade).
    fn element_at(&self, s: f64) -> (usize, f64) {
        let ns = &self.node_s;
        let last = self.elements.len().saturating_sub(1);
        let e = ns
            .windows(2)
            .position(|w| s <= w[1])
            .unwrap_or(last)
            .min(last);
        let (sa, sb) = (ns[e], ns[e + 1]);
        (e, (2.0 * (s - sa) / (sb - sa) - 1.0).clamp(-1.0, 1.0))
    }

    /// [`Self::displacement_at`] prepared for a fixed s, to evaluate many
    /// displacement states there (the sections of the transient's loads).
    pub fn probe(&self, s: f64) -> FieldProbe {
        let (e, xi) = self.element_at(s);
        FieldProbe {
            element: e,
            shape: self.elements[e].shape_in_blade_frame(xi),
        }
    }
}

/// The displacement field at a fixed spanwise coordinate
/// ([`BeamModel::probe`]): the element and its shape functions in the blade
/// frame there, Fᵀ N(ξ) T.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldProbe {
    element: usize,
    shape: [[f64; 12]; 6],
}

impl FieldProbe {
    /// The displacement (u_x, u_y, u_z, m; θ_x, θ_y, θ_z, rad; blade frame)
    /// of the free-DOF vector `u` of `model` ([`BeamModel::displacement_at`]
    /// to round-off: the same product with the element's rotations folded
    /// into the shape functions).
    pub fn displacement(&self, model: &BeamModel, u: &[f64]) -> [f64; 6] {
        let ue = model.element_vector(self.element, u);
        self.shape
            .map(|row| row.iter().zip(&ue).map(|(a, b)| a * b).sum())
    }
}

impl BeamModel {
    /// Consistent nodal loads F = ∫ Nᵀ p(s) dx of a distributed load given as
    /// a function of the spanwise coordinate s: (p_x, p_y, p_z, m_x), blade
    /// frame, as [`Self::distributed_load_vector`]; integrated with 5-point
    /// Gauss quadrature per element.
    pub fn distributed_load_vector_fn(&self, p: &dyn Fn(f64) -> [f64; 4]) -> Vec<f64> {
        self.distributed_load_vector_by(&|_, s| p(s))
    }

    /// The spanwise coordinates s (m) of the quadrature points of
    /// [`Self::distributed_load_vector_fn`], element by element.
    pub fn load_points(&self) -> Vec<f64> {
        (0..self.elements.len())
            .flat_map(|e| {
                let (sa, sb) = (self.node_s[e], self.node_s[e + 1]);
                GAUSS.map(|(xi, _)| sa + 0.5 * (1.0 + xi) * (sb - sa))
            })
            .collect()
    }

    /// [`Self::distributed_load_vector_fn`] of the loads given at the points
    /// of [`Self::load_points`] (the same arithmetic).
    pub fn distributed_load_vector_at(&self, loads: &[[f64; 4]]) -> Vec<f64> {
        self.distributed_load_vector_by(&|g, _| loads[g])
    }

    /// Consistent nodal loads of the loads `p(g, s)` at quadrature point g
    /// (of [`Self::load_points`]), coordinate s.
    fn distributed_load_vector_by(&self, p: &dyn Fn(usize, f64) -> [f64; 4]) -> Vec<f64> {
        let mut f = vec![0.0; self.dofs()];
        for (e, el) in self.elements.iter().enumerate() {
            let fg = self.element_distributed_load(e, &|g, s| p(GAUSS.len() * e + g, s));
            for (a, ia) in Self::element_dofs(el).iter().enumerate() {
                if let Some(i) = *ia {
                    f[i] += fg[a];
                }
            }
        }
        f
    }

    /// One element's consistent nodal loads (blade frame) of the loads
    /// `p(g, s)` at its quadrature point g, coordinate s.
    fn element_distributed_load(&self, e: usize, p: &dyn Fn(usize, f64) -> [f64; 4]) -> [f64; 12] {
        let el = &self.elements[e];
        let fr = &el.frame;
        let (sa, sb) = (self.node_s[e], self.node_s[e + 1]);
        let mut fe = [0.0; 12];
        for (g, (&(xi, w), n)) in GAUSS.iter().zip(&self.cache[e].gauss_shapes).enumerate() {
            let q = p(g, sa + 0.5 * (1.0 + xi) * (sb - sa));
            let force = [q[0], q[1], q[2]];
            // In the principal frame: forces and the moment vector (m_x, 0, 0).
            let pl = [
                dot(fr[0], force),
                dot(fr[1], force),
                dot(fr[2], force),
                fr[0][0] * q[3],
                fr[1][0] * q[3],
                fr[2][0] * q[3],
            ];
            let jw = w * 0.5 * el.length;
            for (j, fj) in fe.iter_mut().enumerate() {
                *fj += jw * (0..6).map(|r| n[r][j] * pl[r]).sum::<f64>();
            }
        }
        el.to_global_vector(&fe)
    }

    /// The forces and moments (blade frame) that the nodes exert on element
    /// `e` in the state (`u`, `stress`) at `omega` under the distributed loads
    /// `p(s)` (as [`Self::distributed_load_vector_fn`]): K_e u_e − F_e with
    /// the element's tangent stiffness and its centrifugal and distributed
    /// loads. The first six entries are the internal force and moment that the
    /// inboard part of the blade exerts at the element's inner end; for the
    /// first element, the clamp's reaction on the blade.
    pub fn element_end_forces(
        &self,
        e: usize,
        u: &[f64],
        omega: f64,
        stress: &Stress,
        p: &dyn Fn(f64) -> [f64; 4],
    ) -> [f64; 12] {
        let c = &self.cache[e];
        let w2 = omega * omega;
        let kg = self.element_geometric_stiffness(e, stress);
        let ue = self.element_vector(e, u);
        let fd = self.element_distributed_load(e, &|_, s| p(s));
        std::array::from_fn(|i| {
            let ku: f64 = (0..12)
                .map(|j| {
                    (c.k_linear[i][j] + w2 * (c.k_spin[i][j] + c.k_propeller[i][j]) + kg[i][j])
                        * ue[j]
                })
                .sum();
            ku - w2 * c.f_centrifugal[i] - fd[i]
        })
    }

    /// Element DOFs (blade frame) of a free-DOF vector; the root's are zero.
    pub fn element_vector(&self, e: usize, u: &[f64]) -> [f64; 12] {
        let el = &self.elements[e];
        let [a, b] = el.nodes;
        if b == a + 1 {
            // Consecutive free DOFs: one slice (the clamped root's zero).
            let mut out = [0.0; 12];
            match dof_index(a, 0) {
                Some(first) => out.copy_from_slice(&u[first..first + 12]),
                None => out[NODE_DOFS..].copy_from_slice(&u[..NODE_DOFS]),
            }
            return out;
        }
        let map = Self::element_dofs(el);
        std::array::from_fn(|j| map[j].map_or(0.0, |i| u[i]))
    }

    /// The stress resultants of a displacement state at `omega`, from its
    /// linear strains (the material-frame resultants, which the second
    /// variation of the strain energy needs), through each element's linear
    /// end forces K_L q:
    /// - the axial force: per element the mean force of the axial strain
    ///   (exact at the nodes for linear axial elements), distributed along
    ///   the element by equilibrium with the centrifugal axial load per
    ///   length, which varies linearly between the element's ends;
    /// - the torque: the mean of the two end torques;
    /// - the bending moments: the end moments, linear between;
    /// - the shear forces from the moment slope, F⊥ = e1 × M′ (shear-rigid
    ///   elements have no shear strain to take them from). The distributed
    ///   moment of the centrifugal force about the shear centre, which acts
    ///   at an offset c.g., is left out of this balance on purpose: its
    ///   geometric effect is the second-order motion of its point of
    ///   application, ½ψ × (ψ × d), in K_SP, and counting it in the shear as
    ///   well would count it twice. (Verified against the geometrically
    ///   exact beam of tests/data/ge_beam_oracle.py: with it in the shear the
    ///   second mode of a blade with a 0.03 m c.g. offset came out 9 % low,
    ///   without it within 0.1 %.)
    pub fn stress(&self, u: &[f64], omega: f64) -> Stress {
        let w2 = omega * omega;
        let elements = self
            .elements
            .iter()
            .enumerate()
            .map(|(e, el)| {
                let c = &self.cache[e];
                let ue = self.element_vector(e, u);
                let r: [f64; 6] =
                    std::array::from_fn(|k| (0..12).map(|j| c.stress_map[k][j] * ue[j]).sum());
                let ql = el.to_local(&ue);
                let l = el.length;
                // Axial centrifugal load per length at the two ends.
                let q_end = |node: usize, local_u: Vec3, m: f64| {
                    let x = self.nodes[node];
                    let f = el.frame;
                    let ug: Vec3 =
                        std::array::from_fn(|k| (0..3).map(|i| f[i][k] * local_u[i]).sum());
                    let xp = [x[0] + ug[0], x[1] + ug[1], 0.0];
                    m * w2 * dot(el.frame[0], xp)
                };
                let qa = q_end(el.nodes[0], [ql[0], ql[1], ql[2]], el.end_mass[0]);
                let qb = q_end(el.nodes[1], [ql[6], ql[7], ql[8]], el.end_mass[1]);
                // G(s) = ∫_s^L q, q(s) = qa + (qb − qa) s / L; N = n_mean + G − mean(G).
                let k = (qb - qa) / l;
                let g0 = qa * l + 0.5 * k * l * l;
                let g_mean = qa * l / 2.0 + k * l * l / 3.0;
                let bending = [[r[2], r[4]], [r[3], r[5]]];
                // F⊥ = e1 × M′: F_c = −M_n′, F_n = M_c′ (see above).
                let slope = |a: usize| (bending[1][a] - bending[0][a]) / l;
                ElementStress {
                    axial: [r[0] + g0 - g_mean, -qa, -0.5 * k],
                    shear: [-slope(1), slope(0)],
                    torque: r[1],
                    bending,
                }
            })
            .collect();
        Stress { elements }
    }

    /// Static equilibrium (3) under centrifugal load (plus `external` loads on
    /// the free DOFs, if given): (K_L + K_SP + K_PM + K_G(σ(u))) u = F_CF + F,
    /// iterated on the stress resultants of the current state (second-order
    /// theory: equilibrium of the deflected blade under the stresses of its
    /// strains).
    pub fn static_equilibrium(
        &self,
        omega: f64,
        external: Option<&[f64]>,
        options: StaticOptions,
    ) -> Result<StaticSolution, BeamError> {
        self.static_equilibrium_from(omega, external, options, None)
    }

    /// As [`Self::static_equilibrium`], starting from the stresses of a
    /// nearby state (the previous aeroelastic iterate) instead of none, which
    /// saves iterations.
    pub fn static_equilibrium_from(
        &self,
        omega: f64,
        external: Option<&[f64]>,
        options: StaticOptions,
        start: Option<&Stress>,
    ) -> Result<StaticSolution, BeamError> {
        let mut prepared = self.prepare_static(omega);
        if let Some(stress) = start {
            prepared.factor = Some(self.tangent_factor(&prepared, stress)?);
        }
        self.static_equilibrium_prepared(&mut prepared, external, options, None)
    }

    /// The state-independent parts of a static solve at `omega`, for repeated
    /// solves (the aeroelastic iteration): K_L + K_SP + K_PM and F_CF.
    pub fn prepare_static(&self, omega: f64) -> PreparedStatic {
        PreparedStatic {
            omega,
            k0: self.rotating_stiffness(omega),
            f_cf: self.centrifugal_load(omega),
            factor: None,
        }
    }

    /// The LU factors of the tangent K_L + K_SP + K_PM + K_G(σ) at the
    /// prepared speed.
    fn tangent_factor(
        &self,
        prepared: &PreparedStatic,
        stress: &Stress,
    ) -> Result<BandLu<f64>, BeamError> {
        // K_G + k0 in K_G's own storage (no copy of k0): the same sums as
        // k0 + K_G, addition being commutative.
        let mut k = self.geometric_stiffness(stress);
        add_into(&mut k, &prepared.k0);
        Ok(k.lu()?)
    }

    /// The static equilibrium (K_L + K_SP + K_PM + K_G(σ(u))) u = F_CF + F
    /// (see [`Self::static_equilibrium`]) with the prepared parts, from the
    /// state `start` = (u, σ(u)) if given (the previous aeroelastic iterate),
    /// else from the solution without initial stresses.
    ///
    /// Solved by chord iterations u ← u + K_T⁻¹ (F − K(σ(u)) u) with a frozen
    /// tangent K_T = K_L + K_SP + K_PM + K_G(σ_T): the factorisation is kept in
    /// `prepared` and reused by the next solve, and renewed (at the current
    /// stresses) only when the iteration stalls: two steps in a row that
    /// shrink by less than a factor 2, or a step that grows. A step right after a renewal is exactly the classical
    /// iteration on the stresses, K(σ(u_k)) u_{k+1} = F, so the chord
    /// iteration converges wherever that one does, to the same solution; a
    /// fresh tangent each step would reproduce it. Most aeroelastic
    /// iterations then need no factorisation at all (the stresses of
    /// neighbouring iterates differ little), where the classical iteration
    /// needed three to four. Converged when ‖Δu‖ ≤ tolerance ‖u‖.
    pub fn static_equilibrium_prepared(
        &self,
        prepared: &mut PreparedStatic,
        external: Option<&[f64]>,
        options: StaticOptions,
        start: Option<(&[f64], &Stress)>,
    ) -> Result<StaticSolution, BeamError> {
        /// A step that shrinks by less than this factor is slow.
        const SLOW: f64 = 0.5;
        /// A step larger than the last by this factor renews the tangent.
        const GROWING: f64 = 2.0;
        let omega = prepared.omega;
        let mut f = prepared.f_cf.clone();
        if let Some(ext) = external {
            for (fi, ei) in f.iter_mut().zip(ext) {
                *fi += ei;
            }
        }
        let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let (mut u, mut stress) = match start {
            Some((u, stress)) if u.len() == self.dofs() => (u.to_vec(), stress.clone()),
            _ => {
                // The first solve from no initial stress (with a kept
                // tangent, a chord step from u = 0), then the tangent of
                // its stresses.
                let u = match &prepared.factor {
                    Some(factor) => factor.solve(&f),
                    None => prepared.k0.clone().lu()?.solve(&f),
                };
                let stress = self.stress(&u, omega);
                if prepared.factor.is_none() {
                    prepared.factor = Some(self.tangent_factor(prepared, &stress)?);
                }
                (u, stress)
            }
        };
        let mut residual = f64::INFINITY;
        let mut last_step = f64::INFINITY;
        let mut kgu = vec![0.0; self.dofs()];
        let mut du = vec![0.0; self.dofs()];
        let mut renew = false;
        let mut slow = false;
        for it in 1..=options.max_iterations {
            if renew || prepared.factor.is_none() {
                prepared.factor = Some(self.tangent_factor(prepared, &stress)?);
            }
            // The unbalanced force F − K(σ(u)) u, solved with the tangent.
            let k0u = prepared.k0.mul_vec(&u);
            self.geometric_force_into(&stress, &u, &mut kgu);
            for (((d, fi), a), b) in du.iter_mut().zip(&f).zip(&k0u).zip(&kgu) {
                *d = fi - a - b;
            }
            if let Some(factor) = &prepared.factor {
                factor.solve_in_place(&mut du);
            }
            u.iter_mut().zip(&du).for_each(|(ui, di)| *ui += di);
            let step = norm(&du);
            residual = step / norm(&u).max(f64::MIN_POSITIVE);
            stress = self.stress(&u, omega);
            if residual <= options.tolerance || norm(&u) == 0.0 {
                return Ok(StaticSolution {
                    omega,
                    u,
                    stress,
                    iterations: it,
                    residual,
                });
            }
            // (Not finite either: a fresh tangent, i.e. the classical step.)
            // A fresh tangent after two slow steps in a row, or at once when
            // the steps grow (or are not finite): the step right after an
            // aeroelastic load change is often as large as the first one
            // (the stresses of the new deflection, e.g. a bending moment
            // twisting the blade), and the next one small again, so one
            // slow step alone does not show a stale tangent.
            let ratio = step / last_step;
            let slow_now = ratio.is_nan() || ratio > SLOW;
            renew = (slow_now && slow) || ratio.is_nan() || ratio > GROWING;
            slow = slow_now && !renew;
            last_step = step;
        }
        Err(BeamError::NotConverged {
            iterations: options.max_iterations,
            residual,
            tolerance: options.tolerance,
        })
    }

    /// The tangent stiffness about a static state, K_L + K_SP + K_PM + K_G(σ),
    /// on the geometry of `structure.linearise_about`: the undeformed one, or
    /// the deformed node positions and section frames of the state.
    pub fn stiffness_about(&self, state: &StaticSolution) -> BandMatrix<f64> {
        match self.linearise_about {
            LineariseAbout::Undeformed => self.stiffness_on_this_geometry(state),
            LineariseAbout::Deformed => self.deformed(&state.u).stiffness_on_this_geometry(state),
        }
    }

    /// Tangent stiffness and mass about a static state on the geometry of
    /// `structure.linearise_about` (for the natural modes).
    pub fn matrices_about(&self, state: &StaticSolution) -> (BandMatrix<f64>, BandMatrix<f64>) {
        match self.linearise_about {
            LineariseAbout::Undeformed => (self.stiffness_on_this_geometry(state), self.mass()),
            LineariseAbout::Deformed => {
                let d = self.deformed(&state.u);
                (d.stiffness_on_this_geometry(state), d.mass())
            }
        }
    }

    /// The geometry tangent stiffnesses are taken about.
    pub fn linearise_about(&self) -> LineariseAbout {
        self.linearise_about
    }

    fn stiffness_on_this_geometry(&self, state: &StaticSolution) -> BandMatrix<f64> {
        let mut k = self.rotating_stiffness(state.omega);
        add_into(&mut k, &self.geometric_stiffness(&state.stress));
        k
    }

    /// The model on the deformed geometry of a state `u`: nodes moved by
    /// their displacements, each element co-rotated — its axis along the
    /// deformed chord, its section axes turned by the mean rotation of its
    /// nodes (rotation vector, exp map) and made orthogonal to the new axis.
    /// Lengths, sections and shear parameters stay (the strains are in the
    /// stresses); the stresses, being material-frame resultants, carry over.
    pub fn deformed(&self, u: &[f64]) -> BeamModel {
        let at = |node: usize, k: usize| dof_index(node, k).map_or(0.0, |i| u[i]);
        let nodes: Vec<Vec3> = (0..self.nodes.len())
            .map(|j| std::array::from_fn(|k| self.nodes[j][k] + at(j, k)))
            .collect();
        let elements = self
            .elements
            .iter()
            .map(|el| {
                let [a, b] = el.nodes;
                let psi: Vec3 = std::array::from_fn(|k| 0.5 * (at(a, 3 + k) + at(b, 3 + k)));
                let r = rotation_matrix(psi);
                let turn = |v: Vec3| -> Vec3 { std::array::from_fn(|i| dot(r[i], v)) };
                let chord: Vec3 = std::array::from_fn(|k| nodes[b][k] - nodes[a][k]);
                let e1 = normalize(chord);
                let c0 = turn(el.frame[1]);
                let c = normalize(std::array::from_fn(|k| c0[k] - dot(c0, e1) * e1[k]));
                let n = cross(e1, c);
                Element {
                    frame: [e1, c, n],
                    ..el.clone()
                }
            })
            .collect();
        Self::build(
            nodes,
            self.node_s.clone(),
            elements,
            self.linearise_about,
            false,
        )
    }
}

/// The state-independent parts of static solves at one rotor speed.
#[derive(Debug, Clone, PartialEq)]
pub struct PreparedStatic {
    omega: f64,
    k0: BandMatrix<f64>,
    f_cf: Vec<f64>,
    /// The LU factors of the tangent the last solve used (kept for the next).
    factor: Option<BandLu<f64>>,
}

/// a += b for matrices of the same band structure.
pub fn add_into(a: &mut BandMatrix<f64>, b: &BandMatrix<f64>) {
    a.add_scaled(b, 1.0);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::Override;
    use approx::assert_relative_eq;

    fn uniform_element(ga: f64, le: f64) -> Element {
        let sec = Section {
            ea: 3.0e7,
            ei_flap: 2.0e3,
            ei_edge: 5.0e4,
            gj: 800.0,
            ga_flap: ga,
            ga_edge: ga,
            mass: 1.5,
            polar_inertia: 2e-3,
            rotary_flap: 1e-5,
            rotary_edge: 1e-3,
            cg_offset: 0.0,
            tension_offset: 0.0,
            ka2: 2e-3 / 1.5,
            dpitch: 0.0,
            s: 0.0,
        };
        let psi = |ei: f64| {
            if ga > 0.0 {
                1.0 / (1.0 + 12.0 * ei / (ga * le * le))
            } else {
                1.0
            }
        };
        Element {
            nodes: [0, 1],
            length: le,
            frame: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            pitch: 0.0,
            psi_edge: psi(sec.ei_edge),
            psi_flap: psi(sec.ei_flap),
            end_mass: [sec.mass; 2],
            quadrature: GAUSS
                .iter()
                .map(|&(xi, weight)| QuadraturePoint {
                    xi,
                    weight,
                    section: sec,
                })
                .collect(),
        }
    }

    /// The integrated Timoshenko stiffness equals the closed-form element of
    /// Przemieniecki, *Theory of Matrix Structural Analysis* (1968), eq. 5.116:
    /// EI/((1+φ)L³) [12, 6L, −12, 6L; 6L, (4+φ)L², −6L, (2−φ)L²; ...], φ = 12EI/(GA L²),
    /// here for the edgewise plane (u2, θ3) with EI_edge.
    #[test]
    fn timoshenko_stiffness_matches_closed_form() {
        let (ga, l) = (4.0e5, 0.3);
        let el = uniform_element(ga, l);
        let k = el.linear_stiffness_local();
        let ei = 5.0e4;
        let phi = 12.0 * ei / (ga * l * l);
        let c = ei / ((1.0 + phi) * l.powi(3));
        let idx = [1, 5, 7, 11];
        let closed_form = |phi: f64| {
            [
                [12.0, 6.0 * l, -12.0, 6.0 * l],
                [6.0 * l, (4.0 + phi) * l * l, -6.0 * l, (2.0 - phi) * l * l],
                [-12.0, -6.0 * l, 12.0, -6.0 * l],
                [6.0 * l, (2.0 - phi) * l * l, -6.0 * l, (4.0 + phi) * l * l],
            ]
        };
        let want = closed_form(phi);
        for a in 0..4 {
            for b in 0..4 {
                assert_relative_eq!(
                    k[idx[a]][idx[b]],
                    c * want[a][b],
                    max_relative = 1e-10,
                    epsilon = 1e-6
                );
            }
        }
        // Flap plane: same with θ2 = −du3/dx, so the rotation entries change sign.
        let ei = 2.0e3;
        let phi = 12.0 * ei / (ga * l * l);
        let c = ei / ((1.0 + phi) * l.powi(3));
        let want = closed_form(phi);
        let sgn = [1.0, -1.0, 1.0, -1.0];
        let idx = [2, 4, 8, 10];
        for a in 0..4 {
            for b in 0..4 {
                assert_relative_eq!(
                    k[idx[a]][idx[b]],
                    c * want[a][b] * sgn[a] * sgn[b],
                    max_relative = 1e-10,
                    epsilon = 1e-6
                );
            }
        }
        // Axial EA/L and torsion GJ/L.
        assert_relative_eq!(k[0][0], 3.0e7 / l, max_relative = 1e-12);
        assert_relative_eq!(k[3][9], -800.0 / l, max_relative = 1e-12);
    }

    /// With no shear stiffness the element is the Euler–Bernoulli element, whose
    /// consistent mass for bending is (mL/420)[156, 22L, 54, −13L; ...] (Przemieniecki eq. 11.48)
    /// when rotary inertia is zero.
    #[test]
    fn euler_bernoulli_consistent_mass() {
        let l = 0.25;
        let mut el = uniform_element(0.0, l);
        for q in el.quadrature.iter_mut() {
            q.section.rotary_edge = 0.0;
            q.section.rotary_flap = 0.0;
        }
        let m = el.mass_local();
        let c = 1.5 * l / 420.0;
        let want = [
            [156.0, 22.0 * l, 54.0, -13.0 * l],
            [22.0 * l, 4.0 * l * l, 13.0 * l, -3.0 * l * l],
            [54.0, 13.0 * l, 156.0, -22.0 * l],
            [-13.0 * l, -3.0 * l * l, -22.0 * l, 4.0 * l * l],
        ];
        let idx = [1, 5, 7, 11];
        for a in 0..4 {
            for b in 0..4 {
                assert_relative_eq!(m[idx[a]][idx[b]], c * want[a][b], max_relative = 1e-12);
            }
        }
        // Axial: (mL/6)[2, 1; 1, 2]; torsion (I_p L/6)[2, 1; 1, 2].
        assert_relative_eq!(m[0][0], 1.5 * l / 3.0, max_relative = 1e-12);
        assert_relative_eq!(m[3][9], 2e-3 * l / 6.0, max_relative = 1e-12);
    }

    /// Geometric stiffness of a uniform tension N with the Euler–Bernoulli
    /// element: (N/30L)[36, 3L, −36, 3L; 3L, 4L², −3L, −L²; ...] (Przemieniecki eq. 15.12).
    #[test]
    fn geometric_stiffness_of_uniform_tension() {
        let l = 0.4;
        let el = uniform_element(0.0, l);
        let n = 1234.0;
        let k = el.geometric_stiffness_local(|_| ([n, 0.0, 0.0], [0.0; 3]));
        let c = n / (30.0 * l);
        let want = [
            [36.0, 3.0 * l, -36.0, 3.0 * l],
            [3.0 * l, 4.0 * l * l, -3.0 * l, -l * l],
            [-36.0, -3.0 * l, 36.0, -3.0 * l],
            [3.0 * l, -l * l, -3.0 * l, 4.0 * l * l],
        ];
        let idx = [1, 5, 7, 11];
        for a in 0..4 {
            for b in 0..4 {
                assert_relative_eq!(k[idx[a]][idx[b]], c * want[a][b], max_relative = 1e-12);
            }
        }
        // Tension-torsion term N k²/L with k² = I_p/m.
        assert_relative_eq!(k[3][3], n * (2e-3 / 1.5) / l, max_relative = 1e-12);
    }

    /// The propeller moment of a flat section at pitch θ: stiffness
    /// Ω²(I_e − I_f) cos 2θ and torque −½Ω²(I_e − I_f) sin 2θ about the blade axis
    /// (centrifugal potential of the section, derived in the module docs).
    #[test]
    fn propeller_moment_of_a_pitched_section() {
        let (ie, ifl) = (3e-3, 1e-4);
        for pitch in [0.0f64, 0.2, -0.4, 0.7] {
            let (c, s) = (pitch.cos(), pitch.sin());
            // Principal frame e1 = x, c = (0, cos, sin), n = (0, −sin, cos).
            let frame = [[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]];
            let mut p = [[0.0; 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    p[i][j] = frame[i][0] * frame[j][0] + frame[i][1] * frame[j][1];
                }
            }
            let q = [[0.0, 0.0, 0.0], [0.0, ie, 0.0], [0.0, 0.0, ifl]];
            let (h, g) = Element::rotation_terms(&p, &q);
            assert_relative_eq!(
                h[0][0],
                (ie - ifl) * (2.0 * pitch).cos(),
                max_relative = 1e-12
            );
            assert_relative_eq!(
                g[0],
                -0.5 * (ie - ifl) * (2.0 * pitch).sin(),
                epsilon = 1e-15
            );
            // H is symmetric.
            for (a, row) in h.iter().enumerate() {
                for (b, &v) in row.iter().enumerate() {
                    assert_relative_eq!(v, h[b][a], epsilon = 1e-15);
                }
            }
        }
    }

    /// The rotation matrix exp(ψ×) (Rodrigues) and the tangent operator
    /// T(ψ) = I + (1 − cos φ)/φ² Ψ + (φ − sin φ)/φ³ Ψ², with which the
    /// material curvature of R(s) = exp(ψ(s)×) is RᵀR′ = [T(ψ)ᵀ ψ′]×
    /// (Simo & Vu-Quoc 1986; Ibrahimbegović, Frey & Kožar 1995).
    fn exp_and_tangent(psi: Vec3) -> (Mat3, Mat3) {
        let phi = dot(psi, psi).sqrt();
        let w = skew(psi);
        let w2 = mat3_mul(&w, &w);
        let (a, b, c) = if phi < 1e-4 {
            (
                1.0 - phi * phi / 6.0,
                0.5 - phi * phi / 24.0,
                1.0 / 6.0 - phi * phi / 120.0,
            )
        } else {
            (
                phi.sin() / phi,
                (1.0 - phi.cos()) / (phi * phi),
                (phi - phi.sin()) / phi.powi(3),
            )
        };
        let r = std::array::from_fn(|i| {
            std::array::from_fn(|j| if i == j { 1.0 } else { 0.0 } + a * w[i][j] + b * w2[i][j])
        });
        let t = std::array::from_fn(|i| {
            std::array::from_fn(|j| if i == j { 1.0 } else { 0.0 } + b * w[i][j] + c * w2[i][j])
        });
        (r, t)
    }

    /// The element's geometric stiffness of every unit stress field (each
    /// resultant alone, the moments as hat functions along the element)
    /// equals the finite-difference Hessian at q = 0 of the element's
    /// initial-stress energy ∫ F·Γ(q) + M·K(q) with the geometrically exact
    /// strains of the interpolated fields, Γ = Rᵀ(e1 + u′) − e1 and
    /// K = T(ψ)ᵀψ′, R = exp(ψ×) — for a shear-flexible (Timoshenko) and a
    /// shear-rigid element. (The trapeze term lies outside the beam
    /// kinematics; it is switched off here and tested on its own.)
    #[test]
    fn geometric_stiffness_is_the_hessian_of_the_exact_strain_energy() {
        for ga in [0.0, 2.0e5] {
            let l = 0.3;
            let mut el = uniform_element(ga, l);
            for q in el.quadrature.iter_mut() {
                q.section.ka2 = 0.0;
            }
            for k in 0..STRESS_BASIS {
                // The axial force's term is Engesser's ½N(u2′² + u3′²),
                // exact only without shear strain.
                if ga > 0.0 && k < 3 {
                    continue;
                }
                let field = |s: f64| ElementStress::unit_field(k, s, l);
                let kg = el.geometric_stiffness_local(field);
                let energy = |q: &[f64; 12]| -> f64 {
                    let mut e = 0.0;
                    for gp in &el.quadrature {
                        let (n, d) = el.shape_at(gp.xi);
                        let row =
                            |r: usize, m: &Shape| -> f64 { (0..12).map(|j| m[r][j] * q[j]).sum() };
                        let du = [row(0, &d), row(1, &d), row(2, &d)];
                        let psi = [row(3, &n), row(4, &n), row(5, &n)];
                        let dpsi = [row(3, &d), row(4, &d), row(5, &d)];
                        let (r, t) = exp_and_tangent(psi);
                        let x = [1.0 + du[0], du[1], du[2]];
                        let gamma: Vec3 = std::array::from_fn(|i| {
                            (0..3).map(|m| r[m][i] * x[m]).sum::<f64>()
                                - if i == 0 { 1.0 } else { 0.0 }
                        });
                        let kappa: Vec3 =
                            std::array::from_fn(|i| (0..3).map(|m| t[m][i] * dpsi[m]).sum());
                        let (f, mm) = field(0.5 * (1.0 + gp.xi) * l);
                        e += gp.weight * 0.5 * l * (dot(f, gamma) + dot(mm, kappa));
                    }
                    e
                };
                let h = 1e-4;
                let scale = kg.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
                assert!(scale > 0.0, "field {k} gives no stiffness");
                for i in 0..12 {
                    for j in 0..12 {
                        let at = |si: f64, sj: f64| {
                            let mut q = [0.0; 12];
                            q[i] += si * h;
                            q[j] += sj * h;
                            energy(&q)
                        };
                        let fd = (at(1.0, 1.0) - at(1.0, -1.0) - at(-1.0, 1.0) + at(-1.0, -1.0))
                            / (4.0 * h * h);
                        assert!(
                            (kg[i][j] - fd).abs() <= 1e-6 * scale,
                            "GA {ga}, field {k}, ({i},{j}): K_G {} vs Hessian {fd}",
                            kg[i][j]
                        );
                    }
                }
            }
        }
    }

    /// The resultants of the element's linear end forces equal the pointwise
    /// D κ of its strains at the ends for a uniform element (no distributed
    /// load: the element's fields are then exact), shear-rigid and
    /// shear-flexible: the end forces are the strain resultants.
    #[test]
    fn end_force_moments_are_the_strain_resultants() {
        for ga in [0.0, 2.0e5, 4.0e7] {
            let el = uniform_element(ga, 0.3);
            let map = el.stress_map_local();
            let q: [f64; 12] = std::array::from_fn(|j| ((j * 7 + 3) % 11) as f64 * 1e-3 - 5e-3);
            let r: [f64; 6] = std::array::from_fn(|i| (0..12).map(|j| map[i][j] * q[j]).sum());
            let sec = el.quadrature[0].section;
            for (xi, row) in [(-1.0, 2), (1.0, 3)] {
                let (n, d) = el.shape_at(xi);
                let b = Element::strain_rows(&n, &d);
                let k: [f64; 2] =
                    std::array::from_fn(|a| (0..12).map(|j| b[4 + a][j] * q[j]).sum());
                assert_relative_eq!(
                    r[row],
                    sec.ei_flap * k[0],
                    max_relative = 1e-9,
                    epsilon = 1e-9
                );
                assert_relative_eq!(
                    r[row + 2],
                    sec.ei_edge * k[1],
                    max_relative = 1e-9,
                    epsilon = 1e-9
                );
            }
        }
    }

    #[test]
    fn shape_functions_interpolate_nodal_values() {
        // At ξ = −1 every row reproduces its own node-1 DOF, at ξ = +1 node 2's.
        for (psi_e, psi_f) in [(1.0, 1.0), (0.7, 0.4)] {
            let (n1, _) = shape(-1.0, 0.3, psi_e, psi_f);
            let (n2, _) = shape(1.0, 0.3, psi_e, psi_f);
            for r in 0..6 {
                for c in 0..12 {
                    let want1 = if c == r { 1.0 } else { 0.0 };
                    let want2 = if c == r + 6 { 1.0 } else { 0.0 };
                    assert_relative_eq!(n1[r][c], want1, epsilon = 1e-14);
                    assert_relative_eq!(n2[r][c], want2, epsilon = 1e-14);
                }
            }
        }
    }

    /// The example blade under its centrifugal load and a distributed load
    /// of the size of its thrust, flap and lag bending and torque.
    fn loaded_example() -> (BeamModel, f64, Vec<f64>) {
        let case = Case::example(&[]).unwrap();
        let model = BeamModel::from_case(&case);
        let load = model.distributed_load_vector_fn(&|s| [0.0, -40.0 * s, 900.0 * s, 2.0]);
        (model, case.operating.omega, load)
    }

    /// The prepared field probe against `displacement_at` (the element's
    /// rotations applied one after the other) on a swept, preconed blade
    /// (element frames not the blade's), and the loads given at the
    /// quadrature points against the same loads as a function of s.
    #[test]
    fn probes_and_point_loads_match_their_unprepared_forms() {
        let o: Vec<Override> = [
            "blade.sweep=[0,0,0,0,0,0,0,0.01,0.03,0.06]",
            "rotor.precone_deg=3",
        ]
        .iter()
        .map(|x| Override::parse(x).unwrap())
        .collect();
        let case = Case::example(&o).unwrap();
        let model = BeamModel::from_case(&case);
        let u: Vec<f64> = (0..model.dofs())
            .map(|i| (0.37 * i as f64).sin() * 1e-2)
            .collect();
        let (r0, r1) = (model.node_s()[0], *model.node_s().last().unwrap());
        for k in 0..=40 {
            let s = r0 + (r1 - r0) * k as f64 / 40.0;
            let a = model.displacement_at(&u, s);
            let b = model.probe(s).displacement(&model, &u);
            for c in 0..6 {
                assert_relative_eq!(a[c], b[c], epsilon = 1e-15, max_relative = 1e-12);
            }
        }
        let p = |s: f64| [0.1 * s, -40.0 * s, 900.0 * s * s, 2.0 - s];
        let at: Vec<[f64; 4]> = model.load_points().iter().map(|&s| p(s)).collect();
        assert_eq!(at.len(), 5 * model.elements().len());
        assert_eq!(
            model.distributed_load_vector_at(&at),
            model.distributed_load_vector_fn(&p)
        );
    }

    /// K_G(σ) u element by element in the principal frame (the sparse
    /// path) equals the assembled blade-frame K_G(σ) times u.
    #[test]
    fn geometric_force_is_the_assembled_geometric_stiffness_times_u() {
        let (model, omega, load) = loaded_example();
        let state = model
            .static_equilibrium(omega, Some(&load), StaticOptions::default())
            .unwrap();
        let f = model.geometric_force(&state.stress, &state.u);
        let reference = model.geometric_stiffness(&state.stress).mul_vec(&state.u);
        let scale = reference.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (a, b) in f.iter().zip(&reference) {
            assert!((a - b).abs() <= 1e-12 * scale, "{a} vs {b}");
        }
    }

    /// K_G(σ) u by rows (the path taken when every unit field is stressed)
    /// against the field-major loop over the cached entry lists written out
    /// here (the form before the rows): bit-identical, on the loaded
    /// example's state and on the same state with some fields unstressed
    /// (the field-major path of `geometric_force`), and the element vectors
    /// by slices against the DOF map.
    #[test]
    fn geometric_force_by_rows_is_the_field_major_sum_bit_for_bit() {
        let (model, omega, load) = loaded_example();
        let state = model
            .static_equilibrium(omega, Some(&load), StaticOptions::default())
            .unwrap();
        let field_major = |stress: &Stress, u: &[f64]| {
            let mut f = vec![0.0; model.dofs()];
            for (e, el) in model.elements.iter().enumerate() {
                let c = stress.elements[e].coefficients();
                let ql = el.to_local(&model.element_vector(e, u));
                let mut fl = [0.0; 12];
                for (ck, entries) in c.iter().zip(&model.cache[e].k_geometric_local) {
                    if *ck == 0.0 {
                        continue;
                    }
                    for &(a, b, v) in entries {
                        fl[a as usize] += ck * v * ql[b as usize];
                    }
                }
                let fe = el.to_global_vector(&fl);
                for (a, ia) in BeamModel::element_dofs(el).iter().enumerate() {
                    if let Some(i) = *ia {
                        f[i] += fe[a];
                    }
                }
            }
            f
        };
        let all = &state.stress;
        assert!(
            all.elements
                .iter()
                .all(|s| s.coefficients().iter().all(|&c| c != 0.0)),
            "the example's state stresses every unit field (the row path)"
        );
        assert_eq!(
            model.geometric_force(all, &state.u),
            field_major(all, &state.u)
        );
        let mut some = all.clone();
        for s in some.elements.iter_mut().step_by(2) {
            s.torque = 0.0;
            s.shear = [0.0; 2];
        }
        assert_eq!(
            model.geometric_force(&some, &state.u),
            field_major(&some, &state.u)
        );
        for e in 0..model.elements.len() {
            let map = BeamModel::element_dofs(&model.elements[e]);
            let by_map: [f64; 12] = std::array::from_fn(|j| map[j].map_or(0.0, |i| state.u[i]));
            assert_eq!(model.element_vector(e, &state.u), by_map);
        }
    }

    /// The chord iteration with a kept (stale) tangent converges to the
    /// solution of the classical iteration on the stresses,
    /// K(σ(u_k)) u_{k+1} = F, written out here with a fresh factorisation
    /// per step (the iteration liftprop used before): to 1e-9 of ‖u‖.
    #[test]
    fn chord_iteration_reaches_the_classical_solution() {
        let (model, omega, load) = loaded_example();
        let prepared = model.prepare_static(omega);
        let mut f = prepared.f_cf.clone();
        f.iter_mut().zip(&load).for_each(|(a, b)| *a += b);
        let mut u = prepared.k0.clone().lu().unwrap().solve(&f);
        for _ in 0..100 {
            let mut k = prepared.k0.clone();
            add_into(&mut k, &model.geometric_stiffness(&model.stress(&u, omega)));
            let next = k.lu().unwrap().solve(&f);
            let change = next
                .iter()
                .zip(&u)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>();
            u = next;
            if change.sqrt() <= 1e-13 * u.iter().map(|x| x * x).sum::<f64>().sqrt() {
                break;
            }
        }
        let norm = u.iter().map(|x| x * x).sum::<f64>().sqrt();
        let close = |v: &[f64]| {
            let d = v.iter().zip(&u).map(|(a, b)| (a - b).powi(2)).sum::<f64>();
            d.sqrt() <= 1e-9 * norm
        };
        // Cold, then warm from the centrifugal state with its tangent kept,
        // then once more with the tangent of that solve kept.
        let cold = model
            .static_equilibrium(omega, Some(&load), StaticOptions::default())
            .unwrap();
        assert!(close(&cold.u));
        let mut kept = model.prepare_static(omega);
        let centrifugal = model
            .static_equilibrium_prepared(&mut kept, None, StaticOptions::default(), None)
            .unwrap();
        assert!(kept.factor.is_some());
        let warm = model
            .static_equilibrium_prepared(
                &mut kept,
                Some(&load),
                StaticOptions::default(),
                Some((&centrifugal.u, &centrifugal.stress)),
            )
            .unwrap();
        assert!(close(&warm.u));
        let again = model
            .static_equilibrium_prepared(&mut kept, Some(&load), StaticOptions::default(), None)
            .unwrap();
        assert!(close(&again.u));
    }
}
