//! Banded matrices and their LU factorisation with partial pivoting, for real
//! and complex scalars.
//!
//! The beam matrices of a blade are banded (a node couples only to its
//! neighbours), and every solve in liftprop — the static equilibrium (3), the
//! dynamic stiffness K_dyn(iΩ) û = F̂ (10) — is one banded solve. No
//! well-kept Rust crate offers a banded *complex* LU, so this is the LAPACK
//! `gbtf2`/`gbtrs` algorithm written out, tested against faer's dense LU.
//!
//! Storage follows LAPACK's band layout with room for the fill-in of row
//! interchanges: column-major, `2 kl + ku + 1` rows per column, element
//! A(i, j) at row `kl + ku + i − j` of column j.
//!
//! ```
//! use liftprop::banded::BandMatrix;
//! // [ 2 -1  0 ]       [1]
//! // [-1  2 -1 ] x  =  [0]
//! // [ 0 -1  2 ]       [1]
//! let mut a = BandMatrix::<f64>::zeros(3, 1, 1);
//! for i in 0..3 {
//!     a.set(i, i, 2.0);
//!     if i > 0 {
//!         a.set(i, i - 1, -1.0);
//!         a.set(i - 1, i, -1.0);
//!     }
//! }
//! let x = a.lu().unwrap().solve(&[1.0, 0.0, 1.0]);
//! assert!((x[0] - 1.0).abs() < 1e-14 && (x[1] - 1.0).abs() < 1e-14);
//! ```

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

use num_complex::Complex64;

/// The scalars a banded matrix holds: `f64` and [`Complex64`].
pub trait Scalar:
    Copy
    + Debug
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + Send
    + Sync
    + 'static
{
    /// The additive identity.
    const ZERO: Self;
    /// The size used to choose pivots: |x| for reals, |re| + |im| for complex
    /// numbers (as LAPACK does; cheaper than the modulus and as good for pivoting).
    fn pivot_size(self) -> f64;
}

impl Scalar for f64 {
    const ZERO: Self = 0.0;
    fn pivot_size(self) -> f64 {
        self.abs()
    }
}

impl Scalar for Complex64 {
    const ZERO: Self = Complex64::new(0.0, 0.0);
    fn pivot_size(self) -> f64 {
        self.re.abs() + self.im.abs()
    }
}

/// The factorisation failed: an exactly zero (or non-finite) pivot.
/// Relative pivot tolerance of the LU: the diagonal is kept as pivot while
/// it is at least this fraction of the column's largest entry.
pub const PIVOT_THRESHOLD: f64 = 0.1;

#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("the banded matrix is singular: zero pivot in column {column} of {n}")]
pub struct SingularMatrix {
    /// The column (0-based) where no usable pivot was found.
    pub column: usize,
    /// The matrix order.
    pub n: usize,
}

/// A square banded matrix with `kl` sub- and `ku` super-diagonals.
#[derive(Debug, Clone, PartialEq)]
pub struct BandMatrix<T> {
    n: usize,
    kl: usize,
    ku: usize,
    /// Column-major band storage, `ldab = 2 kl + ku + 1` entries per column.
    ab: Vec<T>,
}

impl BandMatrix<Complex64> {
    /// The dynamic stiffness K − ω²M + jωC (9) of real band matrices of the
    /// same band structure, in one pass (two real multiply-adds per entry).
    pub fn dynamic(
        k: &BandMatrix<f64>,
        c: &BandMatrix<f64>,
        m: &BandMatrix<f64>,
        omega: f64,
    ) -> BandMatrix<Complex64> {
        assert!(
            [c, m]
                .iter()
                .all(|a| a.n == k.n && a.kl == k.kl && a.ku == k.ku),
            "band structures differ"
        );
        let w2 = omega * omega;
        let ab =
            k.ab.iter()
                .zip(&c.ab)
                .zip(&m.ab)
                .map(|((&kk, &cc), &mm)| Complex64::new(kk - w2 * mm, omega * cc))
                .collect();
        BandMatrix {
            n: k.n,
            kl: k.kl,
            ku: k.ku,
            ab,
        }
    }
}

impl BandMatrix<f64> {
    /// S A S for the diagonal S = diag(`scale`): a symmetric equilibration
    /// that keeps the band.
    pub fn scaled(&self, scale: &[f64]) -> BandMatrix<f64> {
        assert_eq!(scale.len(), self.n, "one scale per row");
        let mut out = self.clone();
        let (ldab, kv) = (self.ldab(), self.kl + self.ku);
        for (j, &sj) in scale.iter().enumerate() {
            let lo = j.saturating_sub(self.ku);
            let hi = (j + self.kl).min(self.n.saturating_sub(1));
            // Column j's band entries, rows lo..=hi, are contiguous: the
            // same products as entry by entry, without the index arithmetic.
            let start = kv + lo - j + j * ldab;
            let col = &mut out.ab[start..start + (hi - lo + 1)];
            for (a, &si) in col.iter_mut().zip(&scale[lo..=hi]) {
                *a *= si * sj;
            }
        }
        out
    }
}

impl<T: Scalar> BandMatrix<T> {
    /// The n × n zero matrix with `kl` sub- and `ku` super-diagonals.
    pub fn zeros(n: usize, kl: usize, ku: usize) -> Self {
        let ldab = 2 * kl + ku + 1;
        BandMatrix {
            n,
            kl,
            ku,
            ab: vec![T::ZERO; ldab * n],
        }
    }

    /// Matrix order n.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Sub-diagonals kl.
    pub fn kl(&self) -> usize {
        self.kl
    }

    /// Super-diagonals ku.
    pub fn ku(&self) -> usize {
        self.ku
    }

    fn ldab(&self) -> usize {
        2 * self.kl + self.ku + 1
    }

    /// Whether (i, j) lies inside the band.
    pub fn in_band(&self, i: usize, j: usize) -> bool {
        i < self.n && j < self.n && i <= j + self.kl && j <= i + self.ku
    }

    fn index(&self, i: usize, j: usize) -> usize {
        (self.kl + self.ku + i - j) + j * self.ldab()
    }

    /// A(i, j); zero outside the band.
    pub fn get(&self, i: usize, j: usize) -> T {
        if self.in_band(i, j) {
            self.ab[self.index(i, j)]
        } else {
            T::ZERO
        }
    }

    /// Storage index of (i, j). Entries outside the band are a programming
    /// error of the caller (the band is fixed by the mesh), hence the assertion.
    fn checked_index(&self, i: usize, j: usize) -> usize {
        assert!(
            self.in_band(i, j),
            "({i}, {j}) outside the band (n {}, kl {}, ku {})",
            self.n,
            self.kl,
            self.ku
        );
        self.index(i, j)
    }

    /// Sets A(i, j); (i, j) must lie inside the band.
    pub fn set(&mut self, i: usize, j: usize, v: T) {
        let k = self.checked_index(i, j);
        self.ab[k] = v;
    }

    /// Adds to A(i, j) (finite-element assembly); (i, j) must lie inside the band.
    pub fn add(&mut self, i: usize, j: usize, v: T) {
        let k = self.checked_index(i, j);
        self.ab[k] += v;
    }

    /// Adds the dense block `block[skip.., skip..]` at rows and columns
    /// `first..first + N − skip` (finite-element assembly of an element
    /// whose DOFs are consecutive; `skip` leading DOFs are left out, e.g.
    /// a clamped node's). The block must lie inside the band. One bounds
    /// check per block and contiguous column slices instead of an
    /// index check per entry: the assembly runs in every structural
    /// iteration.
    pub fn add_block<const N: usize>(&mut self, first: usize, block: &[[T; N]; N], skip: usize) {
        let size = N.saturating_sub(skip);
        if size == 0 {
            return;
        }
        let last = first + size - 1;
        assert!(
            last < self.n && size - 1 <= self.kl.min(self.ku),
            "block at {first}..={last} outside the band (n {}, kl {}, ku {})",
            self.n,
            self.kl,
            self.ku
        );
        let ldab = self.ldab();
        let kv = self.kl + self.ku;
        for b in 0..size {
            let j = first + b;
            // Rows first..=last of column j are contiguous.
            let start = kv + first - j + j * ldab;
            let col = &mut self.ab[start..start + size];
            for (a, c) in col.iter_mut().enumerate() {
                *c += block[skip + a][skip + b];
            }
        }
    }

    /// self += factor · other, for matrices of the same order and band.
    pub fn add_scaled(&mut self, other: &BandMatrix<T>, factor: T) {
        assert!(
            self.n == other.n && self.kl == other.kl && self.ku == other.ku,
            "add_scaled needs matrices of the same band structure"
        );
        for (a, &b) in self.ab.iter_mut().zip(&other.ab) {
            *a += factor * b;
        }
    }

    /// y = A x.
    pub fn mul_vec(&self, x: &[T]) -> Vec<T> {
        assert_eq!(x.len(), self.n, "vector length must equal the matrix order");
        let mut y = vec![T::ZERO; self.n];
        let ldab = self.ldab();
        let kv = self.kl + self.ku;
        let width = self.kl + self.ku + 1;
        for (j, &xj) in x.iter().enumerate() {
            let lo = j.saturating_sub(self.ku);
            let hi = (j + self.kl).min(self.n - 1);
            // Column j's band entries, rows lo..=hi, are contiguous.
            let start = kv + lo - j + j * ldab;
            let len = hi - lo + 1;
            let (col, ys) = (&self.ab[start..start + len], &mut y[lo..lo + len]);
            // The full band of a beam (all but its first and last columns)
            // with a length known at compile time: unrolled, about 30 %
            // fewer instructions.
            if len == width && width == BEAM_BAND {
                axpy_fixed::<T, BEAM_BAND>(ys, col, xj);
            } else {
                for (yi, &a) in ys.iter_mut().zip(col) {
                    *yi += a * xj;
                }
            }
        }
        y
    }

    /// LU factorisation with threshold partial pivoting (row interchanges),
    /// LAPACK `gbtf2` with the pivot rule of [`PIVOT_THRESHOLD`].
    pub fn lu(mut self) -> Result<BandLu<T>, SingularMatrix> {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        let ldab = self.ldab();
        let kv = kl + ku;
        let mut ipiv = vec![0usize; n];
        // Last column touched by the row interchanges so far.
        let mut ju = 0usize;
        let mut ku_fill = ku.min(n.saturating_sub(1));
        let ab = &mut self.ab;
        let at = |i: usize, j: usize| kv + i - j + j * ldab;
        for j in 0..n {
            let km = kl.min(n - 1 - j);
            // Threshold partial pivoting (as UMFPACK, relative tolerance
            // PIVOT_THRESHOLD): keep the diagonal unless another entry of the
            // column is larger by more than 1/threshold, else take the
            // largest. Row interchanges widen the band of U (fill-in), so
            // avoiding needless ones saves work; the growth per step stays
            // bounded by 1 + 1/threshold.
            let mut jp = 0;
            let diag = ab[at(j, j)].pivot_size();
            let mut best = diag;
            for t in 1..=km {
                let s = ab[at(j + t, j)].pivot_size();
                if s > best {
                    best = s;
                    jp = t;
                }
            }
            if jp != 0 && diag >= PIVOT_THRESHOLD * best {
                jp = 0;
                best = diag;
            }
            ipiv[j] = j + jp;
            if best == 0.0 || !best.is_finite() {
                return Err(SingularMatrix { column: j, n });
            }
            ju = ju.max((j + ku + jp).min(n - 1));
            ku_fill = ku_fill.max(ju - j);
            if jp != 0 {
                for c in j..=ju {
                    ab.swap(at(j, c), at(j + jp, c));
                }
            }
            if km > 0 {
                let piv = ab[at(j, j)];
                for t in 1..=km {
                    let k = at(j + t, j);
                    ab[k] = ab[k] / piv;
                }
                // Rank-1 update of the trailing block. Rows j+1..=j+km of a
                // column are contiguous in the band storage, so each column is
                // one slice operation (no index arithmetic in the inner loop).
                let (left, right) = ab.split_at_mut((j + 1) * ldab);
                let mult = &left[at(j + 1, j)..=at(j + km, j)];
                for c in j + 1..=ju {
                    let base = (c - j - 1) * ldab;
                    let u = right[base + kv + j - c];
                    if u != T::ZERO {
                        let first = base + kv + j + 1 - c;
                        let d = &mut right[first..first + km];
                        // d += l (−u) is d −= l u exactly (negation is exact).
                        if km == BEAM_HALF_BANDWIDTH {
                            axpy_fixed::<T, BEAM_HALF_BANDWIDTH>(d, mult, -u);
                        } else {
                            for (d, &l) in d.iter_mut().zip(mult) {
                                *d -= l * u;
                            }
                        }
                    }
                }
            }
        }
        Ok(BandLu {
            n,
            kl,
            ku,
            ab: std::mem::take(ab),
            ipiv,
            ku_fill,
        })
    }
}

/// The LU factors of a [`BandMatrix`]: P A = L U, ready to solve.
#[derive(Debug, Clone, PartialEq)]
pub struct BandLu<T> {
    n: usize,
    kl: usize,
    ku: usize,
    ab: Vec<T>,
    ipiv: Vec<usize>,
    /// Upper bandwidth of U actually reached (ku plus the fill-in of the
    /// row interchanges, at most kl + ku).
    ku_fill: usize,
}

impl<T: Scalar> BandLu<T> {
    /// Matrix order n.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Solves A x = b in place (b becomes x), LAPACK `gbtrs`.
    pub fn solve_in_place(&self, b: &mut [T]) {
        assert_eq!(
            b.len(),
            self.n,
            "right-hand side length must equal the matrix order"
        );
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        let kv = kl + ku;
        let ldab = 2 * kl + ku + 1;
        let at = |i: usize, j: usize| kv + i - j + j * ldab;
        let ab = &self.ab;
        // L: interchanges and multipliers, column by column.
        if kl > 0 {
            for j in 0..n.saturating_sub(1) {
                let km = kl.min(n - 1 - j);
                let l = self.ipiv[j];
                if l != j {
                    b.swap(l, j);
                }
                let bj = b[j];
                // Rows j+1..=j+km of column j are contiguous.
                let col = &ab[at(j + 1, j)..=at(j + km, j)];
                if km == BEAM_HALF_BANDWIDTH {
                    axpy_fixed::<T, BEAM_HALF_BANDWIDTH>(&mut b[j + 1..=j + km], col, -bj);
                } else {
                    for (bi, &m) in b[j + 1..=j + km].iter_mut().zip(col) {
                        *bi -= m * bj;
                    }
                }
            }
        }
        // U: upper triangular with the bandwidth the fill-in reached; the
        // entries of a column above the diagonal are contiguous.
        for j in (0..n).rev() {
            b[j] = b[j] / ab[at(j, j)];
            let bj = b[j];
            let lo = j.saturating_sub(self.ku_fill);
            let col = &ab[at(lo, j)..at(j, j)];
            for (bi, &u) in b[lo..j].iter_mut().zip(col) {
                *bi -= u * bj;
            }
        }
    }

    /// Solves A x = b.
    pub fn solve(&self, b: &[T]) -> Vec<T> {
        let mut x = b.to_vec();
        self.solve_in_place(&mut x);
        x
    }
}

/// The LDLᵀ factorisation of a symmetric banded matrix, without pivoting.
///
/// Only for symmetric matrices (the lower band is read). Without pivoting it
/// exists when every leading minor is nonzero — always for positive definite
/// matrices, and in practice for the shifted stiffness K − σM at a shift σ
/// between eigenvalues, where its inertia (the count of negative pivots) is
/// the number of eigenvalues below σ (Sylvester's law of inertia): the Sturm
/// check of the modal solver.
#[derive(Debug, Clone, PartialEq)]
pub struct BandLdlt {
    n: usize,
    bw: usize,
    /// Unit lower factor, column-major band: L(i, j) at (i − j) + j (bw + 1).
    l: Vec<f64>,
    d: Vec<f64>,
}

impl BandMatrix<f64> {
    /// LDLᵀ factorisation of this symmetric matrix (lower band, bandwidth kl).
    pub fn ldlt(&self) -> Result<BandLdlt, SingularMatrix> {
        let (n, bw) = (self.n, self.kl);
        let ld = bw + 1;
        let mut l = vec![0.0; ld * n];
        let mut d = vec![0.0; n];
        for j in 0..n {
            for i in j..(j + bw + 1).min(n) {
                l[(i - j) + j * ld] = self.get(i, j);
            }
        }
        for j in 0..n {
            // d_j = a_jj − Σ_k L(j,k)² d_k, and column j of L below the diagonal.
            let k0 = j.saturating_sub(bw);
            let mut dj = l[j * ld];
            for k in k0..j {
                let ljk = l[(j - k) + k * ld];
                dj -= ljk * ljk * d[k];
            }
            if dj == 0.0 || !dj.is_finite() {
                return Err(SingularMatrix { column: j, n });
            }
            d[j] = dj;
            l[j * ld] = 1.0;
            for i in j + 1..(j + bw + 1).min(n) {
                let mut v = l[(i - j) + j * ld];
                for k in i.saturating_sub(bw)..j {
                    v -= l[(i - k) + k * ld] * l[(j - k) + k * ld] * d[k];
                }
                l[(i - j) + j * ld] = v / dj;
            }
        }
        Ok(BandLdlt { n, bw, l, d })
    }
}

impl BandLdlt {
    /// Number of negative pivots: the number of negative eigenvalues.
    pub fn negative_pivots(&self) -> usize {
        self.d.iter().filter(|&&x| x < 0.0).count()
    }

    /// Solves A x = b in place.
    pub fn solve_in_place(&self, b: &mut [f64]) {
        let (n, bw) = (self.n, self.bw);
        let ld = bw + 1;
        // Columns of full length bw with a length known at compile time
        // when the band is a beam's (about 30 % fewer instructions).
        let fixed = bw == BEAM_HALF_BANDWIDTH;
        for j in 0..n {
            let bj = b[j];
            let hi = (j + bw + 1).min(n);
            let col = &self.l[1 + j * ld..(hi - j) + j * ld];
            if fixed && hi - j - 1 == bw {
                axpy_fixed::<f64, BEAM_HALF_BANDWIDTH>(&mut b[j + 1..hi], col, -bj);
            } else {
                for (bi, &lij) in b[j + 1..hi].iter_mut().zip(col) {
                    *bi -= lij * bj;
                }
            }
        }
        for (bj, dj) in b.iter_mut().zip(&self.d) {
            *bj /= dj;
        }
        for j in (0..n).rev() {
            let hi = (j + bw + 1).min(n);
            let col = &self.l[1 + j * ld..(hi - j) + j * ld];
            b[j] -= if fixed && hi - j - 1 == bw {
                dot_fixed::<BEAM_HALF_BANDWIDTH>(&b[j + 1..hi], col)
            } else {
                dot(&b[j + 1..hi], col)
            };
        }
    }
}

/// The half-bandwidth of the beam matrices (two nodes of six DOFs), the
/// matrices liftprop solves: their kernels get fixed-length fast paths.
const BEAM_HALF_BANDWIDTH: usize = 11;
/// The full band of a beam matrix, 2 · 11 + 1.
const BEAM_BAND: usize = 2 * BEAM_HALF_BANDWIDTH + 1;

/// y += s a for slices of length N (callers check the length); the fixed
/// length lets the compiler unroll the loop completely. The update goes
/// through a local copy of y: inlined into its callers, the slices lose
/// the no-alias guarantee of separate arguments, and the compiler kept the
/// loop scalar (a load, multiply, add and store per element); on a local
/// array it uses packed instructions. The same operations on each element,
/// so the same result to the last bit.
#[inline(always)]
fn axpy_fixed<T: Scalar, const N: usize>(y: &mut [T], a: &[T], s: T) {
    if let (Ok(y), Ok(a)) = (<&mut [T; N]>::try_from(y), <&[T; N]>::try_from(a)) {
        let mut t = *y;
        for k in 0..N {
            t[k] += a[k] * s;
        }
        *y = t;
    }
}

/// The dot product of slices of length N (callers check the length), with
/// four accumulators and a fixed length; 0 for other lengths.
#[inline(always)]
fn dot_fixed<const N: usize>(a: &[f64], b: &[f64]) -> f64 {
    let (Ok(a), Ok(b)) = (<&[f64; N]>::try_from(a), <&[f64; N]>::try_from(b)) else {
        return 0.0;
    };
    let mut acc = [0.0; 4];
    for k in 0..N {
        acc[k % 4] += a[k] * b[k];
    }
    // Lanes as in [`dot`].
    (acc[0] + acc[2]) + (acc[1] + acc[3])
}

/// Dot product with four independent accumulators (a single accumulator
/// is bound by the latency of the additions; this one vectorises). The
/// accumulators are summed as (0 + 2) + (1 + 3): lanes 0, 1 and 2, 3 are
/// the two packed registers, added lane by lane before the one horizontal
/// add; the order (0 + 1) + (2 + 3) made the compiler shuffle the lanes in
/// every step of the loop (about twice the instructions).
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    let mut acc = [0.0; 4];
    for (x, y) in ca.zip(cb) {
        for l in 0..4 {
            acc[l] += x[l] * y[l];
        }
    }
    (acc[0] + acc[2]) + (acc[1] + acc[3]) + tail
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;
    use faer::linalg::solvers::Solve;

    /// A small deterministic generator (xorshift64*), so that the tests need no
    /// random-number crate and are reproducible.
    struct Rng(u64);
    impl Rng {
        fn uniform(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
            (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        }
    }

    fn random_band<T: Scalar>(
        rng: &mut Rng,
        n: usize,
        kl: usize,
        ku: usize,
        make: impl Fn(&mut Rng) -> T,
    ) -> BandMatrix<T> {
        let mut a = BandMatrix::zeros(n, kl, ku);
        for j in 0..n {
            for i in j.saturating_sub(ku)..(j + kl + 1).min(n) {
                a.set(i, j, make(rng));
            }
        }
        a
    }

    const SHAPES: &[(usize, usize, usize)] = &[
        (1, 0, 0),
        (2, 1, 1),
        (5, 0, 2),
        (5, 2, 0),
        (8, 1, 3),
        (13, 4, 4),
        (30, 11, 11),
        (60, 11, 11),
        (40, 3, 7),
        (25, 24, 24),
    ];

    /// Real systems: the banded solution matches faer's dense partial-pivoting
    /// LU (the oracle) and has a small residual.
    #[test]
    fn real_banded_lu_matches_dense_lu() {
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        for &(n, kl, ku) in SHAPES {
            for _ in 0..5 {
                let a = random_band(&mut rng, n, kl, ku, |r| r.uniform());
                let b: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
                let x = a.clone().lu().unwrap().solve(&b);
                let dense = Mat::<f64>::from_fn(n, n, |i, j| a.get(i, j));
                let rhs = Mat::<f64>::from_fn(n, 1, |i, _| b[i]);
                let xd = dense.partial_piv_lu().solve(&rhs);
                let scale = (0..n).map(|i| xd[(i, 0)].abs()).fold(1.0, f64::max);
                for i in 0..n {
                    assert!(
                        (x[i] - xd[(i, 0)]).abs() <= 1e-9 * scale,
                        "n {n} kl {kl} ku {ku}: x[{i}] = {} vs dense {}",
                        x[i],
                        xd[(i, 0)]
                    );
                }
                let r = a.mul_vec(&x);
                for i in 0..n {
                    assert!((r[i] - b[i]).abs() < 1e-9 * scale, "residual row {i}");
                }
            }
        }
    }

    /// Complex systems, as in K_dyn(iΩ) û = F̂ (10).
    #[test]
    fn complex_banded_lu_matches_dense_lu() {
        let mut rng = Rng(0xD1B5_4A32_D192_ED03);
        for &(n, kl, ku) in SHAPES {
            let a = random_band(&mut rng, n, kl, ku, |r| {
                Complex64::new(r.uniform(), r.uniform())
            });
            let b: Vec<Complex64> = (0..n)
                .map(|_| Complex64::new(rng.uniform(), rng.uniform()))
                .collect();
            let x = a.clone().lu().unwrap().solve(&b);
            let dense = Mat::<faer::c64>::from_fn(n, n, |i, j| {
                let v = a.get(i, j);
                faer::c64::new(v.re, v.im)
            });
            let rhs = Mat::<faer::c64>::from_fn(n, 1, |i, _| faer::c64::new(b[i].re, b[i].im));
            let xd = dense.partial_piv_lu().solve(&rhs);
            let scale = (0..n).map(|i| xd[(i, 0)].norm()).fold(1.0, f64::max);
            for i in 0..n {
                let d = Complex64::new(xd[(i, 0)].re, xd[(i, 0)].im);
                assert!(
                    (x[i] - d).norm() <= 1e-9 * scale,
                    "n {n} kl {kl} ku {ku}: x[{i}] = {} vs dense {d}",
                    x[i]
                );
            }
        }
    }

    /// A zero diagonal needs the row interchanges: [[0, 1], [1, 0]] x = [2, 3]
    /// gives x = [3, 2] by hand.
    #[test]
    fn pivoting_handles_a_zero_diagonal() {
        let mut a = BandMatrix::<f64>::zeros(2, 1, 1);
        a.set(0, 1, 1.0);
        a.set(1, 0, 1.0);
        assert_eq!(a.lu().unwrap().solve(&[2.0, 3.0]), vec![3.0, 2.0]);
    }

    #[test]
    fn singular_matrix_is_an_error() {
        // Second column equals twice the first: singular.
        let mut a = BandMatrix::<f64>::zeros(2, 1, 1);
        a.set(0, 0, 1.0);
        a.set(1, 0, 2.0);
        a.set(0, 1, 2.0);
        a.set(1, 1, 4.0);
        assert_eq!(a.lu().unwrap_err(), SingularMatrix { column: 1, n: 2 });
        let z = BandMatrix::<Complex64>::zeros(3, 1, 1);
        assert_eq!(z.lu().unwrap_err().column, 0);
    }

    /// LDLᵀ solves symmetric banded systems like the LU, and its inertia
    /// counts the negative eigenvalues of diag(1..n) − σ I exactly.
    #[test]
    fn ldlt_solves_and_counts_negative_eigenvalues() {
        let mut rng = Rng(42);
        for &(n, k) in &[(1usize, 0usize), (7, 2), (40, 11), (25, 24)] {
            let mut a = BandMatrix::<f64>::zeros(n, k, k);
            for j in 0..n {
                for i in j..(j + k + 1).min(n) {
                    let v = if i == j {
                        4.0 * (k as f64 + 1.0)
                    } else {
                        rng.uniform()
                    };
                    a.set(i, j, v);
                    a.set(j, i, v);
                }
            }
            let b: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
            let mut x = b.clone();
            let f = a.ldlt().unwrap();
            f.solve_in_place(&mut x);
            let y = a.clone().lu().unwrap().solve(&b);
            for i in 0..n {
                assert!((x[i] - y[i]).abs() < 1e-12, "n {n}: {} vs {}", x[i], y[i]);
            }
            assert_eq!(f.negative_pivots(), 0);
        }
        let mut d = BandMatrix::<f64>::zeros(6, 1, 1);
        for i in 0..6 {
            d.set(i, i, i as f64 + 1.0 - 3.5);
        }
        assert_eq!(d.ldlt().unwrap().negative_pivots(), 3);
    }

    #[test]
    fn get_outside_the_band_is_zero() {
        let a = BandMatrix::<f64>::zeros(5, 1, 2);
        assert_eq!(a.get(4, 0), 0.0);
        assert!(!a.in_band(3, 0));
        assert!(a.in_band(0, 2));
        assert!(!a.in_band(0, 3));
    }

    /// A dense block added at once equals the entries added one by one
    /// (with and without leading DOFs left out); mul_vec and the dot
    /// product against plain loops.
    #[test]
    fn block_assembly_and_kernels_match_entrywise_ones() {
        let mut rng = Rng(7);
        let block: [[f64; 4]; 4] = std::array::from_fn(|_| std::array::from_fn(|_| rng.uniform()));
        for (first, skip) in [(0, 2), (0, 0), (3, 0), (5, 1)] {
            let mut a = random_band(&mut rng, 9, 3, 3, |r| r.uniform());
            let mut b = a.clone();
            a.add_block(first, &block, skip);
            for (r, row) in block.iter().enumerate().skip(skip) {
                for (c, &v) in row.iter().enumerate().skip(skip) {
                    b.add(first + r - skip, first + c - skip, v);
                }
            }
            assert_eq!(a, b);
        }
        for &(n, kl, ku) in SHAPES {
            let a = random_band(&mut rng, n, kl, ku, |r| r.uniform());
            let x: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
            let y = a.mul_vec(&x);
            for (i, yi) in y.iter().enumerate() {
                let expected: f64 = (0..n).map(|j| a.get(i, j) * x[j]).sum();
                assert!((yi - expected).abs() <= 1e-14 * (1.0 + expected.abs()));
            }
        }
        for n in [0, 1, 3, 4, 7, 13] {
            let a: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
            let b: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
            let plain: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            assert!((dot(&a, &b) - plain).abs() <= 1e-14);
        }
    }

    /// The fixed-length paths of the beam's band (half-bandwidth 11):
    /// mul_vec, the LU solve (real and complex) and the LDLᵀ solve against
    /// dense products and faer's dense LU.
    #[test]
    fn beam_band_kernels_match_dense_ones() {
        let mut rng = Rng(11);
        let n = 40;
        let mut a = random_band(&mut rng, n, 11, 11, |r| r.uniform());
        // Symmetric and diagonally dominant: LDLᵀ without pivoting exists.
        for j in 0..n {
            for i in j + 1..(j + 12).min(n) {
                let v = a.get(i, j);
                a.set(j, i, v);
            }
            a.set(j, j, 30.0 + rng.uniform());
        }
        let x: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
        let dense = Mat::from_fn(n, n, |i, j| a.get(i, j));
        let ax = a.mul_vec(&x);
        for (i, v) in ax.iter().enumerate() {
            let e: f64 = (0..n).map(|j| dense[(i, j)] * x[j]).sum();
            assert!((v - e).abs() <= 1e-13 * (1.0 + e.abs()));
        }
        let by_lu = a.clone().lu().unwrap().solve(&ax);
        let by_ldlt = {
            let mut b = ax.clone();
            a.ldlt().unwrap().solve_in_place(&mut b);
            b
        };
        for ((p, q), e) in by_lu.iter().zip(&by_ldlt).zip(&x) {
            assert!((p - e).abs() <= 1e-12 && (q - e).abs() <= 1e-12);
        }
        let c = random_band(&mut rng, n, 11, 11, |r| {
            Complex64::new(r.uniform(), r.uniform())
        });
        let z: Vec<Complex64> = (0..n)
            .map(|_| Complex64::new(rng.uniform(), rng.uniform()))
            .collect();
        let cz = c.mul_vec(&z);
        let back = c.lu().unwrap().solve(&cz);
        for (p, e) in back.iter().zip(&z) {
            assert!((p - e).norm() <= 1e-9, "{p} vs {e}");
        }
    }
}
