//! Natural modes of the blade about a static state, and the Campbell diagram.
//!
//! The generalized symmetric eigenproblem K φ = ω² M φ is reduced with the
//! Cholesky factor of M (M = L Lᵀ, C = L⁻¹ K L⁻ᵀ) and solved with faer's
//! self-adjoint eigendecomposition; shapes φ = L⁻ᵀ v are then mass normalised
//! (φᵀ M φ = 1). Each mode is classified by where its kinetic energy sits:
//! axial (u_x), lag (u_y, θ_z), flap (u_z, θ_y) or torsion (θ_x), blade frame.

use faer::{Mat, Side};
use rayon::prelude::*;
use serde::Serialize;

use crate::banded::{BandMatrix, dot};
use crate::beam::{BeamError, BeamModel, NODE_DOFS, StaticOptions, StaticSolution};
use crate::case::LineariseAbout;

/// What kind of motion dominates a mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ModeKind {
    /// Out of the plane of rotation (u_z, θ_y).
    Flap,
    /// In the plane of rotation (u_y, θ_z).
    Lag,
    /// About the blade axis (θ_x).
    Torsion,
    /// Along the blade axis (u_x).
    Axial,
}

impl std::fmt::Display for ModeKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ModeKind::Flap => "flap",
            ModeKind::Lag => "lag",
            ModeKind::Torsion => "torsion",
            ModeKind::Axial => "axial",
        })
    }
}

/// Shares of a mode's kinetic energy, summing to 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnergyShares {
    /// u_x.
    pub axial: f64,
    /// u_y and θ_z.
    pub lag: f64,
    /// u_z and θ_y.
    pub flap: f64,
    /// θ_x.
    pub torsion: f64,
}

impl EnergyShares {
    /// The dominant kind.
    pub fn kind(&self) -> ModeKind {
        let all = [
            (self.flap, ModeKind::Flap),
            (self.lag, ModeKind::Lag),
            (self.torsion, ModeKind::Torsion),
            (self.axial, ModeKind::Axial),
        ];
        all.iter()
            .copied()
            .fold(all[0], |best, x| if x.0 > best.0 { x } else { best })
            .1
    }
}

/// One natural mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// 1-based, in ascending frequency.
    pub index: usize,
    /// Eigenvalue ω², rad²/s²; negative for a statically unstable (divergent) state.
    pub omega_squared: f64,
    /// Natural frequency, Hz (0 when ω² < 0).
    pub frequency_hz: f64,
    /// Frequency per revolution ω/Ω; `None` when not rotating.
    pub per_rev: Option<f64>,
    /// Dominant kind of motion.
    pub kind: ModeKind,
    /// Kinetic energy shares.
    pub energy: EnergyShares,
    /// Mass-normalised shape on the free DOFs (6 per node 1..=E).
    pub shape: Vec<f64>,
}

/// Why a modal analysis failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModalError {
    /// The static state could not be found.
    #[error(transparent)]
    Static(#[from] BeamError),
    /// The mass matrix is not positive definite (e.g. zero inertia somewhere).
    #[error("the mass matrix is not positive definite: check the mass and inertia columns")]
    MassNotPositiveDefinite,
    /// The eigensolver failed to converge.
    #[error("the eigenvalue solver did not converge")]
    Eigen,
    /// The steady state to take the modes about could not be found.
    #[error("steady state for the modes: {0}")]
    State(String),
    /// The fast eigensolver failed and the problem is too large for the
    /// dense one.
    #[error(
        "the modal analysis of {dofs} DOFs failed: the Krylov eigensolver could not certify \
         its result ({why}), and the dense fallback is refused beyond {limit} DOFs (it would \
         take minutes and gigabytes); use fewer structure.elements"
    )]
    TooLarge {
        /// Free DOFs.
        dofs: usize,
        /// [`DENSE_LIMIT`].
        limit: usize,
        /// Why the Krylov method failed.
        why: KrylovFailure,
    },
}

/// The result of a modal analysis at one rotor speed.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalAnalysis {
    /// Rotor speed, rad/s.
    pub omega: f64,
    /// The static state the modes are taken about.
    pub state: StaticSolution,
    /// Modes, ascending.
    pub modes: Vec<Mode>,
    /// How the eigenpairs were found (a dense fallback is worth a message).
    pub method: EigenMethod,
}

/// Largest problem (free DOFs) the dense eigensolver takes on: it needs
/// about 5 n² doubles (0.1 GB at the limit) and O(n³) time (seconds at the
/// limit); beyond it a problem the Krylov method cannot certify is an
/// error, not a run of minutes and gigabytes.
pub const DENSE_LIMIT: usize = 1500;

/// Why the Krylov method did not deliver a certified result.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KrylovFailure {
    /// Too few DOFs for the method to pay off (the dense method is used).
    #[error("the problem is small ({n} DOFs for {count} modes)")]
    Small {
        /// Free DOFs.
        n: usize,
        /// Modes asked for.
        count: usize,
    },
    /// No shift made K + sM positive definite.
    #[error("no shift makes the stiffness positive definite")]
    Indefinite,
    /// The wanted Ritz pairs did not converge within the largest basis.
    #[error(
        "the Ritz pairs did not converge within a basis of {basis} vectors (largest residual \
         {residual:.2e}, tolerance {tolerance:.0e})"
    )]
    NotConverged {
        /// Basis dimension reached.
        basis: usize,
        /// Largest relative residual of a wanted pair.
        residual: f64,
        /// The tolerance.
        tolerance: f64,
    },
    /// The Sturm-sequence check found eigenvalues the basis missed, even
    /// after restarts with fresh start vectors.
    #[error(
        "the Sturm-sequence check counts {found} eigenvalues below the shift, the basis has \
         {expected}"
    )]
    Sturm {
        /// Ritz values below the shift.
        expected: usize,
        /// Eigenvalues below the shift (inertia of K − σM).
        found: usize,
    },
    /// A factorisation or the Rayleigh–Ritz eigensolution broke down.
    #[error("a factorisation broke down ({0})")]
    Breakdown(String),
}

/// How the eigenpairs were found.
#[derive(Debug, Clone, PartialEq)]
pub enum EigenMethod {
    /// Shift-invert block Krylov, certified by the Sturm check.
    Krylov {
        /// Basis vectors used.
        basis: usize,
        /// Shift s of K + sM (0 for a positive definite K).
        shift: f64,
    },
    /// Dense, because the problem is small.
    Dense,
    /// Dense, because the Krylov method failed (a slow path: say so).
    DenseFallback(KrylovFailure),
}

/// The lowest eigenpairs and how they were found.
#[derive(Debug, Clone, PartialEq)]
pub struct Eigenpairs {
    /// (ω², mass-normalised φ), ascending.
    pub pairs: Vec<(f64, Vec<f64>)>,
    /// The method used.
    pub method: EigenMethod,
}

/// The lowest `count` eigenpairs (ω², mass-normalised φ) of K φ = ω² M φ,
/// ascending, and how they were found.
///
/// The shift-invert block Krylov method with a Sturm-sequence check
/// ([`eigenpairs_krylov`]); for a small problem, or when that method cannot
/// certify its result, the dense method ([`eigenpairs_dense`]) — the latter
/// reported as [`EigenMethod::DenseFallback`] and refused with
/// [`ModalError::TooLarge`] beyond [`DENSE_LIMIT`] DOFs.
pub fn eigenpairs(
    k: &BandMatrix<f64>,
    m: &BandMatrix<f64>,
    count: usize,
) -> Result<Eigenpairs, ModalError> {
    match eigenpairs_krylov(k, m, count) {
        Ok(e) => Ok(e),
        Err(KrylovFailure::Small { .. }) => Ok(Eigenpairs {
            pairs: eigenpairs_dense(k, m, count)?,
            method: EigenMethod::Dense,
        }),
        Err(why) if k.n() > DENSE_LIMIT => Err(ModalError::TooLarge {
            dofs: k.n(),
            limit: DENSE_LIMIT,
            why,
        }),
        Err(why) => Ok(Eigenpairs {
            pairs: eigenpairs_dense(k, m, count)?,
            method: EigenMethod::DenseFallback(why),
        }),
    }
}

/// The sign that makes a shape's largest component positive (a deterministic
/// choice among ±φ).
fn sign_of_largest(v: &[f64]) -> f64 {
    let big = v
        .iter()
        .copied()
        .fold(0.0f64, |a, b| if b.abs() > a.abs() { b } else { a });
    if big < 0.0 { -1.0 } else { 1.0 }
}

/// A small deterministic generator (xorshift64*) for start vectors, so that
/// results are reproducible run to run.
struct StartVectors(u64);

impl StartVectors {
    fn next_vec(&mut self, n: usize) -> Vec<f64> {
        (0..n)
            .map(|_| {
                self.0 ^= self.0 >> 12;
                self.0 ^= self.0 << 25;
                self.0 ^= self.0 >> 27;
                let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
                (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            })
            .collect()
    }
}

/// The lowest `count` eigenpairs by shift-invert block Krylov iteration:
/// an M-orthonormal basis V of span{A X, A² X, ...}, A = (K + sM)⁻¹ M, X a
/// block of 3 start vectors (so that eigenvalues of multiplicity up to 3, e.g.
/// flap and lag of a section with EI_flap = EI_edge, are all found), by
/// block Lanczos with full reorthogonalisation (classical Gram–Schmidt in
/// the M inner product, twice), then Rayleigh–Ritz of A itself: A being
/// M-self-adjoint, its projection H = Vᵀ M A V is the symmetric (block
/// tridiagonal) matrix of the Gram–Schmidt coefficients, so neither K V nor
/// Vᵀ K V is formed, and the residual of a Ritz pair is the combination of
/// the last block that the Lanczos relation A V = V H + (last block) gives
/// (shift-invert Lanczos: Ericsson & Ruhe, Math. Comp. 35, 1980; Grimes,
/// Lewis & Simon, SIAM J. Matrix Anal. Appl. 15, 1994). Each basis vector
/// costs one banded LDLᵀ solve and one product with M. The shift s is 0 for a positive definite K and
/// otherwise the smallest power-of-ten multiple of 1e-9 tr K / tr M that
/// makes K + sM positive definite (an unstable, divergent state).
///
/// The basis grows until every wanted Ritz pair (θ, φ) has a relative
/// residual of the shift-invert operator ‖θ A φ − φ‖ / ‖φ‖ ≤ 1e-8 — the
/// quantity the Krylov iteration converges in; the residual of K φ − θ M φ
/// itself has a round-off floor that grows as the mesh is refined (the
/// stiff axial and shear DOFs amplify round-off in φ by ‖K‖/θ, so at 2000
/// elements it cannot fall below ≈1e-7) — and eigenvalues then agree with
/// the dense solution to about 1e-12. A Sturm-sequence check (the inertia of
/// K − σM with σ between the last wanted Ritz value and the next) proves that
/// no eigenvalue was missed; if one was, the basis is extended with fresh
/// start vectors and the check repeated (up to three times).
///
/// Returns the pairs with the basis dimension and the shift; the reason
/// when the result cannot be delivered.
pub fn eigenpairs_krylov(
    k: &BandMatrix<f64>,
    m: &BandMatrix<f64>,
    count: usize,
) -> Result<Eigenpairs, KrylovFailure> {
    const BLOCK: usize = 3;
    const TOL: f64 = 1e-8;
    const RESTARTS: usize = 3;
    let n = k.n();
    if count == 0 || n < 4 * count + 12 {
        return Err(KrylovFailure::Small { n, count });
    }
    // The shift: K + sM positive definite.
    let (shift, ks, kf) = {
        let trace = |a: &BandMatrix<f64>| (0..n).map(|i| a.get(i, i)).sum::<f64>();
        let unit = (trace(k) / trace(m)).abs();
        let mut s = 0.0;
        let mut found = None;
        for _ in 0..40 {
            let mut ks = k.clone();
            if s > 0.0 {
                ks.add_scaled(m, s);
            }
            if let Ok(f) = ks.ldlt()
                && f.negative_pivots() == 0
            {
                found = Some((s, ks, f));
                break;
            }
            s = if s == 0.0 { 1e-9 * unit } else { 10.0 * s };
            if !s.is_finite() {
                break;
            }
        }
        found.ok_or(KrylovFailure::Indefinite)?
    };
    let mut rng = StartVectors(0x9E37_79B9_7F4A_7C15);
    let mut krylov = Krylov {
        n,
        basis: Vec::new(),
        mbasis: Vec::new(),
        h: Vec::new(),
    };
    // The start block: A X for random X (the space span{A X, A² X, ...}).
    for _ in 0..BLOCK {
        let x = rng.next_vec(n);
        let mut y = m.mul_vec(&x);
        kf.solve_in_place(&mut y);
        krylov.append(y, m, &mut rng);
    }
    // Measured on beams: 10 modes need a basis of 36 to 48 vectors; the
    // example converges with 39 (fewest instructions: each larger first
    // basis costs more solves and Gram–Schmidt, each smaller one a further
    // Rayleigh–Ritz round).
    let mut target = (4 * count - 1).div_ceil(BLOCK) * BLOCK;
    let max_dim = (10 * count + 40).min(n);
    let mut restarts = 0;
    loop {
        // Expand the basis vectors in order (each expansion adds one new
        // vector: with a start block of three, the block Krylov sequence).
        while krylov.basis.len() < target.min(max_dim) {
            let j = krylov.h.len();
            if j >= krylov.basis.len() {
                return Err(KrylovFailure::Breakdown(
                    "the Krylov space is exhausted".into(),
                ));
            }
            let mut y = krylov.mbasis[j].clone();
            kf.solve_in_place(&mut y);
            let column = krylov.expand(y, m, &mut rng);
            krylov.h.push(column);
        }
        // Rayleigh–Ritz on H = Vᵀ M A V over the expanded vectors V_p:
        // A V_p = V H (the Gram–Schmidt coefficients), so H's eigenpairs
        // (μ, s) give Ritz pairs of A, θ = 1/μ of K + sM, φ = V_p s, and
        // the residual A φ − μ φ is the combination of the unexpanded
        // vectors V_rest H_rest,p s (no further solve or product).
        let dim = krylov.basis.len();
        let p = krylov.h.len();
        // Lower triangle only (the Lanczos coefficients; the upper one
        // holds the same values up to the reorthogonalisation round-off).
        let t = Mat::from_fn(p, p, |i, j| {
            if i >= j {
                krylov.h[j].get(i).copied().unwrap_or(0.0)
            } else {
                0.0
            }
        });
        let eig = t
            .self_adjoint_eigen(Side::Lower)
            .map_err(|e| KrylovFailure::Breakdown(format!("Rayleigh–Ritz: {e:?}")))?;
        let mu = eig.S();
        let s_vec = eig.U();
        // Ascending θ = 1/μ: the largest μ first; μ ≤ 0 is round-off of
        // the tiniest μ (K + sM is positive definite), an unconverged θ = ∞.
        let theta: Vec<f64> = (0..p)
            .rev()
            .map(|c| {
                if mu[c] > 0.0 {
                    1.0 / mu[c]
                } else {
                    f64::INFINITY
                }
            })
            .collect();
        let column_of = |i: usize| p - 1 - i;
        // The cut: the wanted modes plus any that share the last one's
        // eigenvalue, so that the Sturm shift falls into a real gap.
        let gap = |c: usize| theta[c] - theta[c - 1] > 1e-6 * theta[c].abs();
        let cut = (count..p).find(|&c| gap(c));
        let mut pairs = Vec::with_capacity(count);
        let mut converged = cut.is_some();
        let mut worst = 0.0f64;
        for (i, &theta_i) in theta.iter().enumerate().take(cut.unwrap_or(0)) {
            let c = column_of(i);
            let mut phi = vec![0.0; n];
            for (jj, v) in krylov.basis[..p].iter().enumerate() {
                let cj = s_vec[(jj, c)];
                phi.iter_mut().zip(v).for_each(|(o, vi)| *o += cj * vi);
            }
            // θ (A φ − μ φ) = θ A φ − φ, the shift-invert residual.
            let mut r = vec![0.0; n];
            for (row, v) in krylov.basis.iter().enumerate().take(dim).skip(p) {
                let ci: f64 = (0..p)
                    .map(|jj| krylov.h[jj].get(row).copied().unwrap_or(0.0) * s_vec[(jj, c)])
                    .sum();
                r.iter_mut().zip(v).for_each(|(o, vi)| *o += ci * vi);
            }
            let res = theta_i * dot(&r, &r).sqrt() / dot(&phi, &phi).sqrt();
            // A NaN residual fails too.
            if res.is_nan() || res > TOL {
                worst = if res.is_nan() { f64::INFINITY } else { res };
                converged = false;
                break;
            }
            worst = worst.max(res);
            if i < count {
                pairs.push((theta_i - shift, phi));
            }
        }
        if let (true, Some(cut)) = (converged, cut) {
            // Sturm check: exactly `cut` eigenvalues below σ. The LDLᵀ of
            // the indefinite K − σM has no pivoting: should a pivot vanish,
            // another σ in the same gap serves as well.
            let (lo, hi) = (theta[cut - 1], theta[cut]);
            let mut found = None;
            for frac in [0.25, 0.5, 0.1] {
                let sigma = lo + frac * (hi - lo);
                let mut shifted = ks.clone();
                shifted.add_scaled(m, -sigma);
                if let Ok(f) = shifted.ldlt() {
                    found = Some(f.negative_pivots());
                    break;
                }
            }
            let found = found.ok_or_else(|| {
                KrylovFailure::Breakdown("the Sturm-sequence factorisation".into())
            })?;
            if found == cut {
                for (_, phi) in pairs.iter_mut() {
                    let sign = sign_of_largest(phi);
                    phi.iter_mut().for_each(|x| *x *= sign);
                }
                return Ok(Eigenpairs {
                    pairs,
                    method: EigenMethod::Krylov { basis: dim, shift },
                });
            }
            // Eigenvalues were missed (the start block lacked them): extend
            // the basis with fresh start vectors.
            if found < cut || restarts == RESTARTS || dim >= max_dim {
                return Err(KrylovFailure::Sturm {
                    expected: cut,
                    found,
                });
            }
            restarts += 1;
            for _ in 0..BLOCK {
                let x = rng.next_vec(n);
                let mut y = m.mul_vec(&x);
                kf.solve_in_place(&mut y);
                krylov.append(y, m, &mut rng);
            }
            target = krylov.basis.len() + 4 * BLOCK;
            continue;
        }
        if dim >= max_dim {
            return Err(KrylovFailure::NotConverged {
                basis: dim,
                residual: worst,
                tolerance: TOL,
            });
        }
        target = dim + 2 * BLOCK;
    }
}

/// An M-orthonormal Krylov basis V of A = (K + sM)⁻¹ M with the
/// coefficients of A V in it.
struct Krylov {
    n: usize,
    /// V, M-orthonormal.
    basis: Vec<Vec<f64>>,
    /// M V.
    mbasis: Vec<Vec<f64>>,
    /// Column j: A v_j in the basis (entries 0..=the vector it created),
    /// for the expanded vectors v_0, v_1, ...
    h: Vec<Vec<f64>>,
}

impl Krylov {
    /// Classical Gram–Schmidt of `y` against the basis in the M inner
    /// product, twice (CGS2: Giraud, Langou, Rozložník & van den Eshof,
    /// Numer. Math. 101, 2005 — as orthogonal as modified Gram–Schmidt
    /// twice); returns the coefficients (summed over both passes). In each
    /// pass all coefficients are taken against the same y, then y is
    /// updated by four basis vectors per sweep (one load and store of y per
    /// four instead of per vector).
    fn orthogonalise(&self, y: &mut [f64]) -> Vec<f64> {
        let mut coefficients = vec![0.0; self.basis.len()];
        let mut c = vec![0.0; self.basis.len()];
        // Twice always: a selective second pass (Daniel, Gragg, Kaufman &
        // Stewart's test, ‖y₁‖ < ‖y₀‖/√2) saves nothing here, the image of a
        // shift-invert step lying mostly in the basis already.
        for _ in 0..2 {
            for (ci, mb) in c.iter_mut().zip(&self.mbasis) {
                *ci = dot(mb, y);
            }
            let (quads, rest) = self.basis.split_at(self.basis.len() / 4 * 4);
            for (b, cq) in quads.chunks_exact(4).zip(c.chunks_exact(4)) {
                let (c0, c1, c2, c3) = (cq[0], cq[1], cq[2], cq[3]);
                for ((((yi, b0), b1), b2), b3) in
                    y.iter_mut().zip(&b[0]).zip(&b[1]).zip(&b[2]).zip(&b[3])
                {
                    *yi -= (c0 * b0 + c1 * b1) + (c2 * b2 + c3 * b3);
                }
            }
            for (b, &ci) in rest.iter().zip(&c[quads.len()..]) {
                y.iter_mut().zip(b).for_each(|(yi, bi)| *yi -= ci * bi);
            }
            for (total, ci) in coefficients.iter_mut().zip(&c) {
                *total += ci;
            }
        }
        coefficients
    }

    /// Orthogonalises `y` and appends it normalised; `Some(norm)` when it
    /// was independent of the basis (to 1e-10 of its length), `None` when
    /// it was not (nothing appended).
    fn try_append(&mut self, y: &mut Vec<f64>, m: &BandMatrix<f64>) -> (Vec<f64>, Option<f64>) {
        let norm0 = dot(y, y).sqrt();
        let coefficients = self.orthogonalise(y);
        if dot(y, y).sqrt() <= 1e-10 * norm0 {
            return (coefficients, None);
        }
        let my = m.mul_vec(y);
        let norm = dot(y, &my).sqrt();
        if !(norm > 0.0 && norm.is_finite()) {
            return (coefficients, None);
        }
        y.iter_mut().for_each(|v| *v /= norm);
        self.basis.push(std::mem::take(y));
        self.mbasis.push(my.iter().map(|v| v / norm).collect());
        (coefficients, Some(norm))
    }

    /// Appends `y` (a start vector's image), or a random vector when it
    /// lies in the basis already.
    fn append(&mut self, mut y: Vec<f64>, m: &BandMatrix<f64>, rng: &mut StartVectors) {
        if self.try_append(&mut y, m).1.is_none() {
            let mut fresh = rng.next_vec(self.n);
            self.try_append(&mut fresh, m);
        }
    }

    /// Appends the image `y` = A v_j of the next basis vector and returns
    /// its coefficients (the column of H): those of the basis, then the
    /// norm of the new vector. When A v_j lies in the basis (an invariant
    /// subspace), a random vector continues the basis and A v_j has no
    /// component along it.
    fn expand(&mut self, mut y: Vec<f64>, m: &BandMatrix<f64>, rng: &mut StartVectors) -> Vec<f64> {
        let (mut column, norm) = self.try_append(&mut y, m);
        match norm {
            Some(norm) => column.push(norm),
            None => {
                let mut fresh = rng.next_vec(self.n);
                if self.try_append(&mut fresh, m).1.is_some() {
                    column.push(0.0);
                }
            }
        }
        column
    }
}

/// The lowest `count` eigenpairs (ω², mass-normalised φ) by a dense
/// eigendecomposition: robust for any symmetric K with positive definite M.
///
/// Beam matrices are badly scaled (axial and torsional DOFs are orders of
/// magnitude stiffer and lighter than bending ones), and reducing with the
/// Cholesky factor of M then loses the lowest eigenvalues in round-off. So the
/// problem is first scaled symmetrically to a unit stiffness diagonal, and
/// reduced with the Cholesky factor of the (shifted) stiffness instead:
/// (K + σM) = L Lᵀ, D = L⁻¹ M L⁻ᵀ, whose *largest* eigenvalues
/// μ = 1/(ω² + σ) — computed to full relative accuracy — are the lowest
/// modes. σ = 0 unless K is not positive definite (an unstable state), when it
/// is raised until K + σM is.
pub fn eigenpairs_dense(
    k: &BandMatrix<f64>,
    m: &BandMatrix<f64>,
    count: usize,
) -> Result<Vec<(f64, Vec<f64>)>, ModalError> {
    let n = k.n();
    let count = count.min(n);
    if count == 0 {
        return Ok(Vec::new());
    }
    // Scaling S = diag(1/√K_ii) (diagonal entries of a beam stiffness are
    // positive; guard against zeros anyway).
    let scale: Vec<f64> = (0..n)
        .map(|i| {
            let d = k.get(i, i).abs();
            if d > 0.0 { 1.0 / d.sqrt() } else { 1.0 }
        })
        .collect();
    let ks = Mat::from_fn(n, n, |i, j| scale[i] * k.get(i, j) * scale[j]);
    let ms = Mat::from_fn(n, n, |i, j| scale[i] * m.get(i, j) * scale[j]);
    if ms.llt(Side::Lower).is_err() {
        return Err(ModalError::MassNotPositiveDefinite);
    }
    let m_trace: f64 = (0..n).map(|i| ms[(i, i)]).sum();
    let mut sigma = 0.0;
    let mut llt = None;
    for _ in 0..40 {
        let shifted = Mat::from_fn(n, n, |i, j| ks[(i, j)] + sigma * ms[(i, j)]);
        if let Ok(f) = shifted.llt(Side::Lower) {
            llt = Some(f);
            break;
        }
        // K has unit diagonal after scaling: shifts of order n / tr(M) and up.
        sigma = if sigma == 0.0 {
            1e-3 * n as f64 / m_trace
        } else {
            10.0 * sigma
        };
    }
    let llt = llt.ok_or(ModalError::Eigen)?;
    let l = llt.L();
    let mut x = ms.clone();
    l.solve_lower_triangular_in_place(&mut x);
    let mut d = x.transpose().to_owned();
    l.solve_lower_triangular_in_place(&mut d);
    let eig = d
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| ModalError::Eigen)?;
    let mu = eig.S();
    let v = eig.U();
    let mut out = Vec::with_capacity(count);
    // Eigenvalues come in nondecreasing order: the lowest modes are at the end.
    for j in (n - count..n).rev() {
        let mu_j = mu[j];
        if mu_j <= 0.0 {
            return Err(ModalError::Eigen);
        }
        let omega_sq = 1.0 / mu_j - sigma;
        let mut phi = Mat::from_fn(n, 1, |i, _| v[(i, j)]);
        l.transpose().solve_upper_triangular_in_place(&mut phi);
        // Back to unscaled DOFs, then mass-normalise.
        let mut shape: Vec<f64> = (0..n).map(|i| phi[(i, 0)] * scale[i]).collect();
        let mphi = m.mul_vec(&shape);
        let gen_mass: f64 = shape.iter().zip(&mphi).map(|(a, b)| a * b).sum();
        let norm = gen_mass.sqrt();
        // Deterministic sign: the largest component positive.
        let sign = sign_of_largest(&shape);
        shape.iter_mut().for_each(|x| *x *= sign / norm);
        out.push((omega_sq, shape));
    }
    Ok(out)
}

/// Kinetic energy shares of a shape: φ_i (M φ)_i summed by DOF kind.
pub fn energy_shares(shape: &[f64], m: &BandMatrix<f64>) -> EnergyShares {
    let mphi = m.mul_vec(shape);
    let mut e = [0.0; NODE_DOFS];
    for (i, (a, b)) in shape.iter().zip(&mphi).enumerate() {
        e[i % NODE_DOFS] += a * b;
    }
    let e = e.map(|x| x.max(0.0));
    let total: f64 = e.iter().sum::<f64>().max(f64::MIN_POSITIVE);
    EnergyShares {
        axial: e[0] / total,
        lag: (e[1] + e[5]) / total,
        flap: (e[2] + e[4]) / total,
        torsion: e[3] / total,
    }
}

/// Modal assurance criterion of two shapes with respect to M:
/// (aᵀMb)² / ((aᵀMa)(bᵀMb)), 1 for the same shape, 0 for M-orthogonal ones.
pub fn mac(a: &[f64], b: &[f64], m: &BandMatrix<f64>) -> f64 {
    let mb = m.mul_vec(b);
    let ma = m.mul_vec(a);
    let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(p, q)| p * q).sum::<f64>();
    let ab = dot(a, &mb);
    ab * ab / (dot(a, &ma) * dot(b, &mb))
}

/// Modes from (K, M) at rotor speed `omega` (rad/s).
pub fn modes_from_matrices(
    k: &BandMatrix<f64>,
    m: &BandMatrix<f64>,
    omega: f64,
    count: usize,
) -> Result<Vec<Mode>, ModalError> {
    modes_and_method(k, m, omega, count).map(|x| x.0)
}

/// As [`modes_from_matrices`], with the method used.
pub fn modes_and_method(
    k: &BandMatrix<f64>,
    m: &BandMatrix<f64>,
    omega: f64,
    count: usize,
) -> Result<(Vec<Mode>, EigenMethod), ModalError> {
    let e = eigenpairs(k, m, count)?;
    let modes = e
        .pairs
        .into_iter()
        .enumerate()
        .map(|(i, (w2, shape))| {
            let w = w2.max(0.0).sqrt();
            let energy = energy_shares(&shape, m);
            Mode {
                index: i + 1,
                omega_squared: w2,
                frequency_hz: w / (2.0 * std::f64::consts::PI),
                per_rev: (omega > 0.0).then(|| w / omega),
                kind: energy.kind(),
                energy,
                shape,
            }
        })
        .collect();
    Ok((modes, e.method))
}

/// Natural modes about the centrifugally loaded static state at `omega`
/// (in vacuo: no aerodynamic loads or stiffness).
pub fn natural_modes(
    model: &BeamModel,
    omega: f64,
    count: usize,
    options: StaticOptions,
) -> Result<ModalAnalysis, ModalError> {
    let state = model.static_equilibrium(omega, None, options)?;
    natural_modes_about(model, state, count)
}

/// Natural modes about a given static state (e.g. the steady aeroelastic
/// equilibrium: the geometric stiffness of the loaded, deflected blade; the
/// aerodynamic loads act as static loads, without aerodynamic stiffness or
/// damping).
pub fn natural_modes_about(
    model: &BeamModel,
    state: StaticSolution,
    count: usize,
) -> Result<ModalAnalysis, ModalError> {
    natural_modes_and_stiffness_about(model, state, count).map(|(analysis, _)| analysis)
}

/// [`natural_modes_about`] and the tangent stiffness the modes were solved
/// with ([`BeamModel::stiffness_about`] of the state), for a harmonic
/// response about the same state (which then need not assemble it again).
pub fn natural_modes_and_stiffness_about(
    model: &BeamModel,
    state: StaticSolution,
    count: usize,
) -> Result<(ModalAnalysis, BandMatrix<f64>), ModalError> {
    let omega = state.omega;
    // On the geometry of `structure.linearise_about` (the undeformed one's
    // mass read in place, not copied).
    let deformed;
    let (k, m) = match model.linearise_about() {
        LineariseAbout::Undeformed => (model.stiffness_about(&state), model.mass_matrix()),
        LineariseAbout::Deformed => {
            let (k, m) = model.matrices_about(&state);
            deformed = m;
            (k, &deformed)
        }
    };
    let (modes, method) = modes_and_method(&k, m, omega, count)?;
    Ok((
        ModalAnalysis {
            omega,
            state,
            modes,
            method,
        },
        k,
    ))
}

/// One tracked mode of a Campbell diagram.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CampbellMode {
    /// Kind at the first speed.
    pub kind: ModeKind,
    /// Kind at each speed: a tracked mode keeps its shape family from speed
    /// to speed, but its dominant energy can change (lag and flap exchange
    /// energy as centrifugal stiffening moves them apart).
    pub kinds: Vec<ModeKind>,
    /// Frequency at each speed, Hz.
    pub frequency_hz: Vec<f64>,
}

/// Natural frequencies over rotor speed, tracked mode by mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Campbell {
    /// Rotor speeds, rad/s.
    pub omegas: Vec<f64>,
    /// Tracked modes.
    pub modes: Vec<CampbellMode>,
    /// The speeds (rad/s) at which the Krylov eigensolver failed and the
    /// dense one was used, with the reason.
    #[serde(skip)]
    pub dense_fallbacks: Vec<(f64, KrylovFailure)>,
}

impl Campbell {
    /// The index of the speed nearest `omega` (rad/s), `None` without speeds.
    pub fn nearest_speed(&self, omega: f64) -> Option<usize> {
        (0..self.omegas.len()).min_by(|&a, &b| {
            (self.omegas[a] - omega)
                .abs()
                .total_cmp(&(self.omegas[b] - omega).abs())
        })
    }

    /// The kind of tracked mode `track` at the speed nearest `omega` (rad/s),
    /// e.g. the operating speed: the kind a designer sees in the modes table
    /// there, not the kind at the first speed.
    pub fn kind_near(&self, track: usize, omega: f64) -> Option<ModeKind> {
        let k = self.nearest_speed(omega)?;
        self.modes.get(track)?.kinds.get(k).copied()
    }
}

/// The Campbell diagram: the lowest `count` modes at each speed, followed
/// from speed to speed by the modal assurance criterion (so veering modes
/// keep their identity instead of being sorted by value). Speeds are solved
/// in parallel; `tick` is called once per finished speed (for progress).
pub fn campbell(
    model: &BeamModel,
    omegas: &[f64],
    count: usize,
    options: StaticOptions,
    tick: &(dyn Fn() + Sync),
) -> Result<Campbell, ModalError> {
    campbell_with(
        model,
        omegas,
        count,
        &|w| Ok(model.static_equilibrium(w, None, options)?),
        tick,
    )
}

/// The Campbell diagram about the static states that `state_at(Ω)` gives
/// (e.g. the steady aeroelastic state at each speed), otherwise as [`campbell`].
pub fn campbell_with(
    model: &BeamModel,
    omegas: &[f64],
    count: usize,
    state_at: &(dyn Fn(f64) -> Result<StaticSolution, ModalError> + Sync),
    tick: &(dyn Fn() + Sync),
) -> Result<Campbell, ModalError> {
    // A few extra modes per speed, so a tracked mode that drops out of the
    // lowest `count` can still be found.
    let extra = count + 4;
    let m = model.mass();
    let solved: Vec<(Vec<Mode>, EigenMethod)> = omegas
        .par_iter()
        .map(|&w| {
            let r = state_at(w)
                .and_then(|st| natural_modes_about(model, st, extra))
                .map(|a| (a.modes, a.method));
            tick();
            r
        })
        .collect::<Result<_, _>>()?;
    let dense_fallbacks = omegas
        .iter()
        .zip(&solved)
        .filter_map(|(&w, (_, method))| match method {
            EigenMethod::DenseFallback(why) => Some((w, why.clone())),
            _ => None,
        })
        .collect();
    let per_speed: Vec<Vec<Mode>> = solved.into_iter().map(|x| x.0).collect();
    let count = count.min(per_speed.first().map_or(0, |m| m.len()));
    let mut tracks: Vec<CampbellMode> = Vec::with_capacity(count);
    let mut shapes: Vec<Vec<f64>> = Vec::with_capacity(count);
    if let Some(first) = per_speed.first() {
        for mode in first.iter().take(count) {
            tracks.push(CampbellMode {
                kind: mode.kind,
                kinds: vec![mode.kind],
                frequency_hz: vec![mode.frequency_hz],
            });
            shapes.push(mode.shape.clone());
        }
    }
    for modes in per_speed.iter().skip(1) {
        // Greedy assignment by descending MAC.
        let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
        for (t, s) in shapes.iter().enumerate() {
            for (j, mode) in modes.iter().enumerate() {
                pairs.push((mac(s, &mode.shape, &m), t, j));
            }
        }
        pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut track_done = vec![false; shapes.len()];
        let mut mode_used = vec![false; modes.len()];
        for (_, t, j) in pairs {
            if track_done[t] || mode_used[j] {
                continue;
            }
            track_done[t] = true;
            mode_used[j] = true;
            tracks[t].frequency_hz.push(modes[j].frequency_hz);
            tracks[t].kinds.push(modes[j].kind);
            shapes[t] = modes[j].shape.clone();
        }
    }
    Ok(Campbell {
        omegas: omegas.to_vec(),
        modes: tracks,
        dense_fallbacks,
    })
}
