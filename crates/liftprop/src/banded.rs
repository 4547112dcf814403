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
    + kernels::Kernels
{
    /// The additive identity.
    const ZERO: Self;
    /// The multiplicative identity.
    const ONE: Self;
    /// The size used to choose pivots: |x| for reals, |re| + |im| for complex
    /// numbers (as LAPACK does; cheaper than the modulus and as good for pivoting).
    fn pivot_size(self) -> f64;
}

impl Scalar for f64 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    fn pivot_size(self) -> f64 {
        self.abs()
    }
}

impl Scalar for Complex64 {
    const ZERO: Self = Complex64::new(0.0, 0.0);
    const ONE: Self = Complex64::new(1.0, 0.0);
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
        let mut y = vec![T::ZERO; self.n];
        self.mul_vec_into(x, &mut y);
        y
    }

    /// y = A x into a caller's buffer (its contents are overwritten): the
    /// repeated products of an iteration without an allocation each.
    pub fn mul_vec_into(&self, x: &[T], y: &mut [T]) {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        assert_eq!(x.len(), n, "vector length must equal the matrix order");
        assert_eq!(y.len(), n, "result length must equal the matrix order");
        y.fill(T::ZERO);
        let ldab = self.ldab();
        // Column j's band entries, rows lo..=hi, are contiguous; columns
        // ku..n − kl hold the full band, rows j − ku..=j + kl (from storage
        // row kl): for a beam's band in one fixed-length sweep.
        let (j0, j1) = (ku, n.saturating_sub(kl));
        if kl + ku + 1 == BEAM_BAND && j0 < j1 {
            // In column order (the same sums as column by column).
            let edges = kl == ku && n > 2 * kl;
            if edges {
                edge_columns::<T, BEAM_HALF_BANDWIDTH, false>(y, &self.ab, x);
            } else {
                generic_columns(y, &self.ab, x, (kl, ku), 0..j0);
            }
            shifted_columns::<T, BEAM_BAND, { BEAM_BAND + 1 }>(
                &mut y[j0 - ku..],
                &self.ab[kl + j0 * ldab..],
                ldab,
                &x[j0..j1],
            );
            if edges {
                edge_columns::<T, BEAM_HALF_BANDWIDTH, true>(y, &self.ab, x);
            } else {
                generic_columns(y, &self.ab, x, (kl, ku), j1..n);
            }
        } else {
            generic_columns(y, &self.ab, x, (kl, ku), 0..n);
        }
    }

    /// LU factorisation with threshold partial pivoting (row interchanges),
    /// LAPACK `gbtf2` with the pivot rule of [`PIVOT_THRESHOLD`].
    pub fn lu(mut self) -> Result<BandLu<T>, SingularMatrix> {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        let ldab = self.ldab();
        let kv = kl + ku;
        let mut ipiv = vec![0usize; n];
        let mut inv_diag = vec![T::ZERO; n];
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
            let column = &ab[at(j, j)..=at(j + km, j)];
            let diag = column[0].pivot_size();
            let mut best = diag;
            for (t, v) in column.iter().enumerate().skip(1) {
                let s = v.pivot_size();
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
            // Zero, infinite or NaN (a size is never negative).
            if !(best > 0.0 && best <= f64::MAX) {
                return Err(SingularMatrix { column: j, n });
            }
            ju = ju.max((j + ku + jp).min(n - 1));
            ku_fill = ku_fill.max(ju - j);
            if jp != 0 {
                for c in j..=ju {
                    ab.swap(at(j, c), at(j + jp, c));
                }
            }
            // The multipliers by one reciprocal of the pivot (as LAPACK's
            // gbtf2), kept for the solves' back substitution: one division
            // per column instead of km + 1 (a complex division is two).
            let r = T::ONE / ab[at(j, j)];
            inv_diag[j] = r;
            if km == 0 {
                continue;
            }
            T::scale(&mut ab[at(j + 1, j)..=at(j + km, j)], r);
            // Rank-1 update of the trailing block (right-looking). Rows
            // j+1..=j+km of a column are contiguous in the band storage, so
            // each column is one call of the slice kernel.
            let (left, right) = ab.split_at_mut((j + 1) * ldab);
            let mult = &left[at(j + 1, j)..=at(j + km, j)];
            if let Ok(mult) = <&[T; BEAM_HALF_BANDWIDTH]>::try_from(mult) {
                // The beam's band: the multipliers and their rotations
                // (i·l for complex) once per step in local arrays. Column
                // c = j + 1 + t has U(j, c) at kv − 1 + t (ldab − 1) of
                // `right`, its rows below j right after.
                let m = *mult;
                let im = m.map(T::rotated);
                lu_step(right, kv - 1, ldab - 1, ju - j, &m, &im);
            } else {
                for c in j + 1..=ju {
                    let base = (c - j - 1) * ldab;
                    let u = right[base + kv + j - c];
                    if u != T::ZERO {
                        let first = base + kv + j + 1 - c;
                        T::sub_scaled(&mut right[first..first + km], mult, u);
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
            inv_diag,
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
    /// 1 / U(j, j): the back substitution multiplies instead of dividing
    /// (a division on the critical path of every row).
    inv_diag: Vec<T>,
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
        // L: interchanges and multipliers, column by column; columns
        // 0..n − kl have all kl multipliers (rows j+1..=j+kl, contiguous).
        if kl > 0 {
            let full = n.saturating_sub(kl);
            let mut first = 0;
            if kl == BEAM_HALF_BANDWIDTH {
                unit_lower_forward::<T, BEAM_HALF_BANDWIDTH, { BEAM_HALF_BANDWIDTH + 1 }>(
                    b,
                    &ab[kv + 1..],
                    ldab,
                    full,
                    Some(&self.ipiv),
                );
                first = full;
            }
            for j in first..n.saturating_sub(1) {
                let km = kl.min(n - 1 - j);
                let l = self.ipiv[j];
                if l != j {
                    b.swap(l, j);
                }
                let bj = b[j];
                T::sub_scaled(
                    &mut b[j + 1..=j + km],
                    &ab[at(j + 1, j)..=at(j + km, j)],
                    bj,
                );
            }
        }
        // U: upper triangular with the bandwidth w the fill-in reached; the
        // entries of a column above the diagonal are contiguous, all w of
        // them in columns w..n.
        let w = self.ku_fill;
        let generic_below = match w {
            BEAM_HALF_BANDWIDTH => {
                upper_backward::<T, BEAM_HALF_BANDWIDTH, { BEAM_HALF_BANDWIDTH + 1 }>(
                    b,
                    &ab[kv - w..],
                    ldab,
                    Some(&self.inv_diag),
                    w,
                    n,
                );
                w.min(n)
            }
            BEAM_FILLED => {
                upper_backward::<T, BEAM_FILLED, { BEAM_FILLED + 1 }>(
                    b,
                    &ab[kv - w..],
                    ldab,
                    Some(&self.inv_diag),
                    w,
                    n,
                );
                w.min(n)
            }
            _ => n,
        };
        for j in (0..generic_below).rev() {
            b[j] *= self.inv_diag[j];
            let bj = b[j];
            let lo = j.saturating_sub(w);
            T::sub_scaled(&mut b[lo..j], &ab[at(lo, j)..at(j, j)], bj);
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
    /// For the beam's band, L by rows (the columns of Lᵀ): L(i, k) at
    /// i bw + k + bw − i for i − bw ≤ k < i, k ≥ 0, so that the back
    /// substitution with Lᵀ is a column sweep like the LU's (a chain of
    /// one multiply-add per row) instead of a dot product per row (whose
    /// sum is on the critical path); empty for other bandwidths.
    lt: Vec<f64>,
}

impl BandMatrix<f64> {
    /// LDLᵀ factorisation of this symmetric matrix (lower band, bandwidth kl).
    ///
    /// Right-looking (outer-product) form: at step j the pivot d_j is the
    /// updated diagonal, column j is scaled to the multipliers l = s / d_j
    /// and the trailing triangle takes A(i, c) −= l_i s_c for
    /// j < c ≤ i ≤ j + bw, with s the column before the scaling (s_c =
    /// l_c d_j). The same pivots and multipliers as the dot (left-looking)
    /// form up to the order of the roundings; the inner loops run down
    /// contiguous columns with independent updates instead of a chain of
    /// dependent multiply-adds along a row.
    pub fn ldlt(&self) -> Result<BandLdlt, SingularMatrix> {
        let (n, bw) = (self.n, self.kl);
        let ld = bw + 1;
        let mut l = vec![0.0; ld * n];
        let mut d = vec![0.0; n];
        for j in 0..n {
            // Rows j..=j+bw of column j are contiguous in both layouts.
            let m = bw.min(n - 1 - j);
            let start = self.index(j, j);
            l[j * ld..=j * ld + m].copy_from_slice(&self.ab[start..=start + m]);
        }
        // The column of the generic path before its scaling.
        let mut s = vec![0.0; bw];
        for j in 0..n {
            let dj = l[j * ld];
            if dj == 0.0 || !dj.is_finite() {
                return Err(SingularMatrix { column: j, n });
            }
            d[j] = dj;
            l[j * ld] = 1.0;
            let m = bw.min(n - 1 - j);
            if m == 0 {
                continue;
            }
            let r = 1.0 / dj;
            let (head, tail) = l.split_at_mut((j + 1) * ld);
            let col = &mut head[j * ld + 1..=j * ld + m];
            // The fixed-length step assumes the beam's column stride too.
            if bw == BEAM_HALF_BANDWIDTH
                && let Ok(col) = <&mut [f64; BEAM_HALF_BANDWIDTH]>::try_from(&mut *col)
            {
                let sj = *col;
                *col = sj.map(|v| v * r);
                ldlt_step(tail, col, &sj);
            } else {
                let s = &mut s[..m];
                s.copy_from_slice(col);
                for v in col.iter_mut() {
                    *v *= r;
                }
                for (c, &sc) in s.iter().enumerate() {
                    // Column j+1+c, rows j+1+c..=j+m: its storage from 0.
                    let dst = &mut tail[c * ld..c * ld + m - c];
                    <f64 as kernels::Kernels>::sub_scaled(dst, &col[c..], sc);
                }
            }
        }
        let mut lt = Vec::new();
        if bw == BEAM_HALF_BANDWIDTH {
            const BW: usize = BEAM_HALF_BANDWIDTH;
            lt = vec![0.0; BW * n];
            // Row i of L: L(i, i − BW + k) at (i − BW)(BW + 1) + BW + k BW
            // of the column-major band, k < BW (stride BW).
            for i in 0..n {
                let row = &mut lt[i * BW..(i + 1) * BW];
                if i >= BW {
                    let base = (i - BW) * ld + BW;
                    let src = &l[base..=base + (BW - 1) * BW];
                    for (k, v) in row.iter_mut().enumerate() {
                        *v = src[k * BW];
                    }
                } else {
                    for (k, v) in row.iter_mut().enumerate().skip(BW - i) {
                        *v = l[(i + k - BW) * ld + BW - k];
                    }
                }
            }
        }
        Ok(BandLdlt { n, bw, l, d, lt })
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
        assert_eq!(
            b.len(),
            n,
            "right-hand side length must equal the matrix order"
        );
        let ld = bw + 1;
        // Columns 0..n − bw have all bw sub-diagonal entries; for a beam's
        // band they go through the fixed-length sweeps.
        let full = if bw == BEAM_HALF_BANDWIDTH {
            n.saturating_sub(bw)
        } else {
            0
        };
        if full > 0 {
            unit_lower_forward::<f64, BEAM_HALF_BANDWIDTH, { BEAM_HALF_BANDWIDTH + 1 }>(
                b,
                &self.l[1..],
                ld,
                full,
                None,
            );
        }
        for j in full..n {
            let bj = b[j];
            let hi = (j + bw + 1).min(n);
            <f64 as kernels::Kernels>::sub_scaled(
                &mut b[j + 1..hi],
                &self.l[1 + j * ld..(hi - j) + j * ld],
                bj,
            );
        }
        for (bj, dj) in b.iter_mut().zip(&self.d) {
            *bj /= dj;
        }
        if bw == BEAM_HALF_BANDWIDTH {
            // Lᵀ x = y by the columns of Lᵀ (rows of L), i = n − 1 down:
            // x_i is final, then b[i − bw..i] −= L(i, i − bw..i) x_i.
            upper_backward::<f64, BEAM_HALF_BANDWIDTH, { BEAM_HALF_BANDWIDTH + 1 }>(
                b,
                &self.lt,
                bw,
                None,
                bw.min(n),
                n,
            );
            for i in (1..bw.min(n)).rev() {
                let xi = b[i];
                <f64 as kernels::Kernels>::sub_scaled(
                    &mut b[..i],
                    &self.lt[i * bw + bw - i..(i + 1) * bw],
                    xi,
                );
            }
        } else {
            for j in (0..n).rev() {
                let hi = (j + bw + 1).min(n);
                b[j] -= dot(&b[j + 1..hi], &self.l[1 + j * ld..(hi - j) + j * ld]);
            }
        }
    }
}

mod kernels {
    //! The innermost operation of the band kernels, y ← y − a s, per scalar
    //! type. Baseline x86-64 (SSE2): a packed register holds two reals, or
    //! one complex number (re, im).

    use num_complex::Complex64;

    /// The per-scalar inner loops (sealed: only `f64` and [`Complex64`]).
    pub trait Kernels: Sized {
        /// i·a for complex numbers, a for reals: the second operand of
        /// [`Kernels::sub_scaled_rot`], prepared once for many columns.
        fn rotated(self) -> Self;
        /// y ← y − a s, arrays of length N.
        fn sub_scaled_fixed<const N: usize>(y: &mut [Self; N], a: &[Self; N], s: Self);
        /// y ← y − a s with ia[k] = a[k].rotated() prepared by the caller.
        fn sub_scaled_rot<const N: usize>(
            y: &mut [Self; N],
            a: &[Self; N],
            ia: &[Self; N],
            s: Self,
        );
        /// y ← y − a s over the shorter of the two slices.
        fn sub_scaled(y: &mut [Self], a: &[Self], s: Self);
        /// Two successive columns of a band product, the second one row
        /// lower: y[k] ← y[k] − a0[k] s0 (k < N), then y[k] ← y[k] −
        /// a1[k − 1] s1 (1 ≤ k ≤ N); M = N + 1. Each y is loaded and stored
        /// once for both columns, the same operations in the same order as
        /// two calls of [`Kernels::sub_scaled_fixed`].
        fn sub_scaled_pair<const N: usize, const M: usize>(
            y: &mut [Self; M],
            a0: &[Self; N],
            s0: Self,
            a1: &[Self; N],
            s1: Self,
        );
        /// The mirror of [`Kernels::sub_scaled_pair`] for a sweep upwards,
        /// the second column one row higher: y[k] ← y[k] − a0[k − 1] s0
        /// (1 ≤ k ≤ N), then y[k] ← y[k] − a1[k] s1 (k < N).
        fn sub_scaled_pair_up<const N: usize, const M: usize>(
            y: &mut [Self; M],
            a0: &[Self; N],
            s0: Self,
            a1: &[Self; N],
            s1: Self,
        );
        /// y ← y r.
        fn scale(y: &mut [Self], r: Self);
    }

    impl Kernels for f64 {
        #[inline(always)]
        fn rotated(self) -> Self {
            self
        }
        #[inline(always)]
        fn sub_scaled_fixed<const N: usize>(y: &mut [f64; N], a: &[f64; N], s: f64) {
            for k in 0..N {
                y[k] -= a[k] * s;
            }
        }
        #[inline(always)]
        fn sub_scaled_rot<const N: usize>(y: &mut [f64; N], a: &[f64; N], _: &[f64; N], s: f64) {
            Self::sub_scaled_fixed(y, a, s);
        }
        #[inline(always)]
        fn sub_scaled(y: &mut [f64], a: &[f64], s: f64) {
            for (y, &a) in y.iter_mut().zip(a) {
                *y -= a * s;
            }
        }
        #[inline(always)]
        fn sub_scaled_pair<const N: usize, const M: usize>(
            y: &mut [f64; M],
            a0: &[f64; N],
            s0: f64,
            a1: &[f64; N],
            s1: f64,
        ) {
            debug_assert_eq!(M, N + 1);
            y[0] -= a0[0] * s0;
            for k in 1..N {
                y[k] = (y[k] - a0[k] * s0) - a1[k - 1] * s1;
            }
            y[N] -= a1[N - 1] * s1;
        }
        #[inline(always)]
        fn sub_scaled_pair_up<const N: usize, const M: usize>(
            y: &mut [f64; M],
            a0: &[f64; N],
            s0: f64,
            a1: &[f64; N],
            s1: f64,
        ) {
            debug_assert_eq!(M, N + 1);
            y[0] -= a1[0] * s1;
            for k in 1..N {
                y[k] = (y[k] - a0[k - 1] * s0) - a1[k] * s1;
            }
            y[N] -= a0[N - 1] * s0;
        }
        #[inline(always)]
        fn scale(y: &mut [f64], r: f64) {
            for v in y {
                *v *= r;
            }
        }
    }

    impl Kernels for Complex64 {
        #[inline(always)]
        fn rotated(self) -> Self {
            Complex64::new(-self.im, self.re)
        }
        #[inline(always)]
        fn sub_scaled_fixed<const N: usize>(
            y: &mut [Complex64; N],
            a: &[Complex64; N],
            s: Complex64,
        ) {
            let (sv, is) = lanes(s);
            for k in 0..N {
                complex_entry(&mut y[k], a[k], sv, is);
            }
        }
        #[inline(always)]
        fn sub_scaled_rot<const N: usize>(
            y: &mut [Complex64; N],
            a: &[Complex64; N],
            ia: &[Complex64; N],
            s: Complex64,
        ) {
            // a s = s.re a + s.im (i a): two packed multiplications and one
            // addition per entry, a and i a loaded whole (8 instructions).
            // The same roundings as num-complex's product (a.re s.re −
            // a.im s.im, a.re s.im + a.im s.re): s.im (−a.im) is
            // −(a.im s.im) exactly, and the sums have the same two terms.
            for k in 0..N {
                y[k].re -= s.re * a[k].re + s.im * ia[k].re;
                y[k].im -= s.re * a[k].im + s.im * ia[k].im;
            }
        }
        #[inline(always)]
        fn sub_scaled(y: &mut [Complex64], a: &[Complex64], s: Complex64) {
            let (sv, is) = lanes(s);
            for (y, &a) in y.iter_mut().zip(a) {
                complex_entry(y, a, sv, is);
            }
        }
        #[inline(always)]
        fn sub_scaled_pair<const N: usize, const M: usize>(
            y: &mut [Complex64; M],
            a0: &[Complex64; N],
            s0: Complex64,
            a1: &[Complex64; N],
            s1: Complex64,
        ) {
            debug_assert_eq!(M, N + 1);
            let ((sv0, is0), (sv1, is1)) = (lanes(s0), lanes(s1));
            complex_entry(&mut y[0], a0[0], sv0, is0);
            for k in 1..N {
                complex_entry(&mut y[k], a0[k], sv0, is0);
                complex_entry(&mut y[k], a1[k - 1], sv1, is1);
            }
            complex_entry(&mut y[N], a1[N - 1], sv1, is1);
        }
        #[inline(always)]
        fn sub_scaled_pair_up<const N: usize, const M: usize>(
            y: &mut [Complex64; M],
            a0: &[Complex64; N],
            s0: Complex64,
            a1: &[Complex64; N],
            s1: Complex64,
        ) {
            debug_assert_eq!(M, N + 1);
            let ((sv0, is0), (sv1, is1)) = (lanes(s0), lanes(s1));
            complex_entry(&mut y[0], a1[0], sv1, is1);
            for k in 1..N {
                complex_entry(&mut y[k], a0[k - 1], sv0, is0);
                complex_entry(&mut y[k], a1[k], sv1, is1);
            }
            complex_entry(&mut y[N], a0[N - 1], sv0, is0);
        }
        #[inline(always)]
        fn scale(y: &mut [Complex64], r: Complex64) {
            // y r = y.re (r.re, r.im) + y.im (−r.im, r.re), packed.
            let (rv, ir) = lanes(r);
            for v in y {
                *v = Complex64::new(v.re * rv[0] + v.im * ir[0], v.re * rv[1] + v.im * ir[1]);
            }
        }
    }

    /// (s.re, s.im) and (0 − s.im, s.re), the two factors of
    /// a s = a.re (s.re, s.im) + a.im (−s.im, s.re). 0 − x rather than −x:
    /// the compiler may not turn it into a negation (the two differ in the
    /// sign of a zero), so the product stays one packed addition; with −x
    /// it rewrote the sum into an addition in one lane and a subtraction in
    /// the other, which took shuffles (13 instead of 10 instructions per
    /// entry). The result is num-complex's product but for the sign of an
    /// exact zero.
    #[inline(always)]
    fn lanes(s: Complex64) -> ([f64; 2], [f64; 2]) {
        ([s.re, s.im], [0.0 - s.im, s.re])
    }

    #[inline(always)]
    fn complex_entry(y: &mut Complex64, a: Complex64, s: [f64; 2], is: [f64; 2]) {
        y.re -= a.re * s[0] + a.im * is[0];
        y.im -= a.re * s[1] + a.im * is[1];
    }
}

/// The half-bandwidth of the beam matrices (two nodes of six DOFs), the
/// matrices liftprop solves: their kernels get fixed-length fast paths.
const BEAM_HALF_BANDWIDTH: usize = 11;
/// The full band of a beam matrix, 2 · 11 + 1.
const BEAM_BAND: usize = 2 * BEAM_HALF_BANDWIDTH + 1;
/// The upper bandwidth of the LU factor U of a beam matrix with the
/// largest fill-in of the row interchanges, ku + kl.
const BEAM_FILLED: usize = 2 * BEAM_HALF_BANDWIDTH;

// The column sweeps below are the loops over the columns of a band with
// the fixed length N of the beam's band. They are not inlined, so that
// their slice arguments keep the no-alias guarantee of separate arguments:
// the compiler then loads and stores packed pairs without runtime overlap
// checks (inlined into a caller that reads and writes the same band it
// could not, and kept the loops scalar); one call per sweep, not per
// column. Each column's update is the same operation as in the generic
// loops, so both paths give the same bits.

/// y[t..t + N] ← y[t..t + N] + a[t·stride..][..N] x[t] for t < x.len():
/// the band product's full columns (as y − a (−x), the same bits: the
/// negation is exact), two columns at a time (M = N + 1 rows).
#[inline(never)]
fn shifted_columns<T: Scalar, const N: usize, const M: usize>(
    y: &mut [T],
    a: &[T],
    stride: usize,
    x: &[T],
) {
    let pairs = x.len() / 2;
    for p in 0..pairs {
        let t = 2 * p;
        let (Ok(yt), Ok(a0), Ok(a1)) = (
            <&mut [T; M]>::try_from(&mut y[t..t + M]),
            <&[T; N]>::try_from(&a[t * stride..t * stride + N]),
            <&[T; N]>::try_from(&a[(t + 1) * stride..(t + 1) * stride + N]),
        ) else {
            return;
        };
        T::sub_scaled_pair(yt, a0, -x[t], a1, -x[t + 1]);
    }
    if x.len() % 2 == 1 {
        let t = x.len() - 1;
        if let (Ok(yt), Ok(at)) = (
            <&mut [T; N]>::try_from(&mut y[t..t + N]),
            <&[T; N]>::try_from(&a[t * stride..t * stride + N]),
        ) {
            T::sub_scaled_fixed(yt, at, -x[t]);
        }
    }
}

/// The band product's columns `cols` of any length (rows
/// j − ku..=j + kl within 0..n), y += A(.., j) x_j, as y − a (−x_j).
#[inline(never)]
fn generic_columns<T: Scalar>(
    y: &mut [T],
    ab: &[T],
    x: &[T],
    (kl, ku): (usize, usize),
    cols: std::ops::Range<usize>,
) {
    let (n, ldab, kv) = (y.len(), 2 * kl + ku + 1, kl + ku);
    for j in cols {
        let lo = j.saturating_sub(ku);
        let hi = (j + kl).min(n - 1);
        let start = kv + lo - j + j * ldab;
        let len = hi - lo + 1;
        T::sub_scaled(&mut y[lo..lo + len], &ab[start..start + len], -x[j]);
    }
}

/// The band product's first K columns (`LAST` false) or its last K ones
/// for a band of K sub- and K super-diagonals (n ≥ 2 K + 1): column q < K
/// has rows 0..=q + K, column n − K + q rows n − 2 K + q..n, lengths known
/// at compile time once the loop over q is unrolled; the same operations
/// as [`generic_columns`].
#[inline(never)]
fn edge_columns<T: Scalar, const K: usize, const LAST: bool>(y: &mut [T], ab: &[T], x: &[T]) {
    let n = y.len();
    let (ldab, kv) = (3 * K + 1, 2 * K);
    if n < 2 * K + 1 {
        return;
    }
    for q in 0..K {
        let (j, lo, len) = if LAST {
            (n - K + q, n - 2 * K + q, 2 * K - q)
        } else {
            (q, 0, q + K + 1)
        };
        let start = kv + lo - j + j * ldab;
        let (ys, a) = (&mut y[lo..lo + len], &ab[start..start + len]);
        for (y, &a) in ys.iter_mut().zip(a) {
            *y -= a * -x[j];
        }
    }
}

/// The rank-1 update of one LU step for `count` columns: the column t has
/// U(j, c) at `u0 + t·stride` and the N rows below it right after, each
/// less l U(j, c) (skipped for a zero U(j, c), a fill-in position not
/// reached); `ia` = i·l for complex scalars.
#[inline(never)]
fn lu_step<T: Scalar, const N: usize>(
    band: &mut [T],
    u0: usize,
    stride: usize,
    count: usize,
    l: &[T; N],
    il: &[T; N],
) {
    for t in 0..count {
        let p = u0 + t * stride;
        let u = band[p];
        if u != T::ZERO
            && let Ok(d) = <&mut [T; N]>::try_from(&mut band[p + 1..p + 1 + N])
        {
            T::sub_scaled_rot(d, l, il, u);
        }
    }
}

/// Forward substitution with a unit lower band of N sub-diagonals stored
/// by columns, `stride` apart (column t's sub-diagonal entries at
/// a[t·stride..][..N]), for the columns t < count, with the row
/// interchanges `ipiv` of an LU (t ↔ ipiv[t] before column t) if given.
///
/// Two columns at a time (M = N + 1): b[t + 1] is updated by column t
/// first (it is column t + 1's factor), then rows t + 1..=t + N + 1 take
/// both columns in one pass, in column order. The window then moves by
/// two entries, so that its packed loads read exactly what the previous
/// pass stored as pairs (moving by one, each load straddled two earlier
/// stores: the store-to-load forwarding failed on the critical path).
#[inline(never)]
fn unit_lower_forward<T: Scalar, const N: usize, const M: usize>(
    b: &mut [T],
    a: &[T],
    stride: usize,
    count: usize,
    ipiv: Option<&[usize]>,
) {
    let swap = |b: &mut [T], t: usize| {
        if let Some(&p) = ipiv.and_then(|ip| ip.get(t))
            && p != t
        {
            b.swap(p, t);
        }
    };
    let mut t = 0;
    while t + 1 < count {
        swap(b, t);
        let s0 = b[t];
        let (Ok(l0), Ok(l1)) = (
            <&[T; N]>::try_from(&a[t * stride..t * stride + N]),
            <&[T; N]>::try_from(&a[(t + 1) * stride..(t + 1) * stride + N]),
        ) else {
            return;
        };
        // Column t + 1's interchange acts on rows t + 1 and ipiv[t + 1] ≥
        // t + 1, after column t's update of those rows: both updates
        // first, then the interchange, then the factor.
        if let Some(&p) = ipiv.and_then(|ip| ip.get(t + 1))
            && p != t + 1
        {
            // Rows t + 1 and p both take column t's update before the swap.
            let Ok(y) = <&mut [T; N]>::try_from(&mut b[t + 1..t + 1 + N]) else {
                return;
            };
            T::sub_scaled_fixed(y, l0, s0);
            b.swap(p, t + 1);
            let s1 = b[t + 1];
            let Ok(y) = <&mut [T; N]>::try_from(&mut b[t + 2..t + 2 + N]) else {
                return;
            };
            T::sub_scaled_fixed(y, l1, s1);
        } else {
            let mut s1 = b[t + 1];
            s1 -= l0[0] * s0;
            let Ok(y) = <&mut [T; M]>::try_from(&mut b[t + 1..t + 1 + M]) else {
                return;
            };
            T::sub_scaled_pair(y, l0, s0, l1, s1);
        }
        t += 2;
    }
    if t < count {
        swap(b, t);
        let bt = b[t];
        if let (Ok(y), Ok(l)) = (
            <&mut [T; N]>::try_from(&mut b[t + 1..t + 1 + N]),
            <&[T; N]>::try_from(&a[t * stride..t * stride + N]),
        ) {
            T::sub_scaled_fixed(y, l, bt);
        }
    }
}

/// Back substitution with the columns j = hi − 1 down to lo of an upper
/// band of N super-diagonals: b[j] ← b[j] / U(j, j) (by its reciprocal),
/// then b[j − N..j] less U(j − N..j, j) b[j]; column j's entries above the
/// diagonal at a[j·stride..][..N]; without `inv_diag` the diagonal is 1
/// (× 1 is exact). Two columns at a time, as [`unit_lower_forward`]
/// (M = N + 1).
#[inline(never)]
fn upper_backward<T: Scalar, const N: usize, const M: usize>(
    b: &mut [T],
    a: &[T],
    stride: usize,
    inv_diag: Option<&[T]>,
    lo: usize,
    hi: usize,
) {
    // A unit diagonal (Lᵀ of an LDLᵀ) has no reciprocals.
    let inv = |j: usize| inv_diag.map_or(T::ONE, |d| d[j]);
    let mut j = hi;
    while j >= lo + 2 {
        let (j0, j1) = (j - 1, j - 2);
        let (Ok(u0), Ok(u1)) = (
            <&[T; N]>::try_from(&a[j0 * stride..j0 * stride + N]),
            <&[T; N]>::try_from(&a[j1 * stride..j1 * stride + N]),
        ) else {
            return;
        };
        let s0 = b[j0] * inv(j0);
        b[j0] = s0;
        let mut r1 = b[j1];
        r1 -= u0[N - 1] * s0;
        let s1 = r1 * inv(j1);
        let Ok(y) = <&mut [T; M]>::try_from(&mut b[j1 - N..j1 + 1]) else {
            return;
        };
        T::sub_scaled_pair_up(y, u0, s0, u1, s1);
        b[j1] = s1;
        j -= 2;
    }
    if j > lo {
        let j0 = j - 1;
        b[j0] *= inv(j0);
        let bj = b[j0];
        if let (Ok(y), Ok(u)) = (
            <&mut [T; N]>::try_from(&mut b[j0 - N..j0]),
            <&[T; N]>::try_from(&a[j0 * stride..j0 * stride + N]),
        ) {
            T::sub_scaled_fixed(y, u, bj);
        }
    }
}

/// The trailing update of a right-looking LDLᵀ step for a band of N
/// sub-diagonals: columns c < N of `tail` (the next columns, N + 1 apart),
/// rows c..N less l[c..] s_c.
#[inline(never)]
fn ldlt_step<const N: usize>(tail: &mut [f64], l: &[f64; N], s: &[f64; N]) {
    let ld = N + 1;
    let Some(tail) = tail.get_mut(..N * ld) else {
        return;
    };
    for c in 0..N {
        let sc = s[c];
        let dst = &mut tail[c * ld..c * ld + N - c];
        for (v, &lr) in dst.iter_mut().zip(&l[c..]) {
            *v -= lr * sc;
        }
    }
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

    /// The band product by columns in column order, as the kernels must
    /// compute it (the oracle for bit-identical results).
    fn product_by_columns<T: Scalar>(a: &BandMatrix<T>, x: &[T]) -> Vec<T> {
        let n = a.n();
        let mut y = vec![T::ZERO; n];
        for (j, &xj) in x.iter().enumerate() {
            for (i, yi) in y.iter_mut().enumerate() {
                if a.in_band(i, j) {
                    *yi += a.get(i, j) * xj;
                }
            }
        }
        y
    }

    /// Shapes for the fixed-length paths and around them: the beam's band
    /// at the smallest order with a full column (n = 2·11 + 1) and above,
    /// an odd and an even number of full columns (the product takes them
    /// in pairs), the full band of 23 with kl ≠ ku (no edge kernel) and
    /// bands next to the beam's.
    const BEAM_SHAPES: &[(usize, usize, usize)] = &[
        (12, 11, 11),
        (23, 11, 11),
        (24, 11, 11),
        (25, 11, 11),
        (126, 11, 11),
        (127, 11, 11),
        (40, 12, 10),
        (40, 10, 12),
        (40, 11, 10),
        (40, 10, 11),
        (40, 12, 12),
    ];

    /// mul_vec and mul_vec_into against the column-by-column product,
    /// exactly (the same products summed in the same order), real and
    /// complex, for the beam's band (first, interior and last columns) and
    /// the others; mul_vec_into overwrites a used buffer.
    #[test]
    fn band_product_is_the_column_order_product_exactly() {
        let mut rng = Rng(0x51ED_2701);
        for &(n, kl, ku) in BEAM_SHAPES.iter().chain(SHAPES) {
            let a = random_band(&mut rng, n, kl, ku, |r| r.uniform());
            let x: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
            let expected = product_by_columns(&a, &x);
            assert_eq!(a.mul_vec(&x), expected, "real, n {n} kl {kl} ku {ku}");
            let mut y = vec![7.0; n];
            a.mul_vec_into(&x, &mut y);
            assert_eq!(y, expected);
            let c = random_band(&mut rng, n, kl, ku, |r| {
                Complex64::new(r.uniform(), r.uniform())
            });
            let z: Vec<Complex64> = (0..n)
                .map(|_| Complex64::new(rng.uniform(), rng.uniform()))
                .collect();
            assert_eq!(
                c.mul_vec(&z),
                product_by_columns(&c, &z),
                "complex, n {n} kl {kl} ku {ku}"
            );
        }
    }

    /// A beam-band matrix (kl = ku = 11), diagonally dominant (diagonal
    /// 30 + u, 22 entries u off it) but for one forced row interchange
    /// (j, j + t): A(j + t, j) = 3000 (the diagonal 30 is below the 0.1
    /// threshold of it), and A(j, j + t) = 30, A(j + t, j + t) = 1, so that
    /// row j lands dominant at j + t and no other interchange follows.
    /// U then reaches j + ku + t: ku_fill = ku + t.
    fn forced_pivot<T: Scalar>(
        rng: &mut Rng,
        n: usize,
        forced: Option<(usize, usize)>,
        make: impl Fn(&mut Rng) -> T,
        lift: impl Fn(f64) -> T,
    ) -> BandMatrix<T> {
        let k = BEAM_HALF_BANDWIDTH;
        let mut a = random_band(rng, n, k, k, make);
        for j in 0..n {
            a.add(j, j, lift(30.0));
        }
        if let Some((j, t)) = forced {
            a.set(j + t, j, lift(3000.0));
            a.set(j, j + t, lift(30.0));
            a.set(j + t, j + t, lift(1.0));
        }
        a
    }

    fn dense_solve_real(a: &BandMatrix<f64>, b: &[f64]) -> Vec<f64> {
        let n = a.n();
        let dense = Mat::<f64>::from_fn(n, n, |i, j| a.get(i, j));
        let rhs = Mat::<f64>::from_fn(n, 1, |i, _| b[i]);
        let x = dense.partial_piv_lu().solve(&rhs);
        (0..n).map(|i| x[(i, 0)]).collect()
    }

    fn dense_solve_complex(a: &BandMatrix<Complex64>, b: &[Complex64]) -> Vec<Complex64> {
        let n = a.n();
        let dense = Mat::<faer::c64>::from_fn(n, n, |i, j| {
            let v = a.get(i, j);
            faer::c64::new(v.re, v.im)
        });
        let rhs = Mat::<faer::c64>::from_fn(n, 1, |i, _| faer::c64::new(b[i].re, b[i].im));
        let x = dense.partial_piv_lu().solve(&rhs);
        (0..n)
            .map(|i| Complex64::new(x[(i, 0)].re, x[(i, 0)].im))
            .collect()
    }

    /// The LU of the beam's band through its fixed-length update and
    /// solves, with the three widths of U the back substitution treats
    /// apart — no interchange (ku_fill 11, fixed), an interchange of rows
    /// 5 and 8 (14, generic), of rows 0 and 11 (22, fixed) — real and
    /// complex, against faer's dense LU (the oracle), relative to the
    /// largest |x|.
    #[test]
    fn beam_band_lu_with_forced_pivots_matches_dense_lu() {
        let mut rng = Rng(0x00B1_ADE5);
        for n in [23, 60, 126] {
            for (forced, fill) in [(None, 11), (Some((5, 3)), 14), (Some((0, 11)), 22)] {
                let a = forced_pivot(&mut rng, n, forced, |r| r.uniform(), |v| v);
                let b: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
                let lu = a.clone().lu().unwrap();
                assert_eq!(lu.ku_fill, fill, "n {n}");
                let (x, xd) = (lu.solve(&b), dense_solve_real(&a, &b));
                let scale = xd.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
                for (p, q) in x.iter().zip(&xd) {
                    assert!(
                        (p - q).abs() <= 1e-12 * scale,
                        "n {n} fill {fill}: {p} vs {q}"
                    );
                }
                let c = forced_pivot(
                    &mut rng,
                    n,
                    forced,
                    |r| Complex64::new(r.uniform(), r.uniform()),
                    |v| Complex64::new(v, 0.0),
                );
                let z: Vec<Complex64> = (0..n)
                    .map(|_| Complex64::new(rng.uniform(), rng.uniform()))
                    .collect();
                let lu = c.clone().lu().unwrap();
                assert_eq!(lu.ku_fill, fill, "n {n}");
                let (x, xd) = (lu.solve(&z), dense_solve_complex(&c, &z));
                let scale = xd.iter().fold(1.0_f64, |m, v| m.max(v.norm()));
                for (p, q) in x.iter().zip(&xd) {
                    assert!(
                        (p - q).norm() <= 1e-12 * scale,
                        "n {n} fill {fill}: {p} vs {q}"
                    );
                }
            }
        }
    }

    /// A symmetric indefinite band, diagonally dominant (so that LDLᵀ
    /// without pivoting is stable): diagonal ±(5 + 5 u), off-diagonal
    /// entries 0.2 u (at most 24 of them, |row sum| ≤ 4.8).
    fn indefinite_band(rng: &mut Rng, n: usize, bw: usize) -> BandMatrix<f64> {
        let mut a = BandMatrix::<f64>::zeros(n, bw, bw);
        for j in 0..n {
            let sign = if rng.uniform() < -0.2 { -1.0 } else { 1.0 };
            a.set(j, j, sign * (7.5 + 2.5 * rng.uniform()));
            for i in j + 1..(j + bw + 1).min(n) {
                let v = 0.2 * rng.uniform();
                a.set(i, j, v);
                a.set(j, i, v);
            }
        }
        a
    }

    /// LDLᵀ of symmetric indefinite bands through the fixed-length path
    /// (bw = 11: first, interior and last columns) and the generic one
    /// (bw 5, 10, 12, a dense 25 × 25): the negative pivots count the
    /// negative eigenvalues that faer's dense symmetric eigensolver finds
    /// (Sylvester's law of inertia), and the solutions match faer's dense
    /// LU.
    #[test]
    fn indefinite_ldlt_inertia_and_solution_match_dense_ones() {
        let mut rng = Rng(0x001D_E7F1);
        for &(n, bw) in &[
            (12, 11),
            (23, 11),
            (24, 11),
            (60, 11),
            (126, 11),
            (40, 5),
            (40, 10),
            (40, 12),
            (25, 24),
        ] {
            let a = indefinite_band(&mut rng, n, bw);
            let dense = Mat::<f64>::from_fn(n, n, |i, j| a.get(i, j));
            let eigenvalues = dense.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
            let negative = eigenvalues.iter().filter(|&&l| l < 0.0).count();
            // The eigenvalues are bounded away from zero (Gershgorin:
            // |λ| ≥ 5 − 4.8), so the count is unambiguous.
            assert!(eigenvalues.iter().all(|l| l.abs() > 0.1));
            assert!(
                negative > 0 && negative < n,
                "n {n}: a definite test matrix"
            );
            let f = a.ldlt().unwrap();
            assert_eq!(f.negative_pivots(), negative, "n {n} bw {bw}");
            let b: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
            let mut x = b.clone();
            f.solve_in_place(&mut x);
            for (p, q) in x.iter().zip(dense_solve_real(&a, &b)) {
                assert!((p - q).abs() <= 1e-12, "n {n} bw {bw}: {p} vs {q}");
            }
        }
    }
}
