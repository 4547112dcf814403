//! Eigenvalues of the small dense matrix of the quasi-steady damped modes,
//! and eigenvectors only where the callers need them.
//!
//! The quasi-steady first-order system of the damped modes
//! ([`crate::harmonic::aeroelastic_modes`], 2m × 2m real, m = 10 natural
//! modes) is solved at every design point, and only the displacement parts
//! of the m reported roots' eigenvectors are used. A general dense
//! eigensolver computes every eigenvector, and at this size its set-up
//! costs as much as the arithmetic. Here the eigenvalues come from the
//! classical algorithms without vectors — balancing, Householder reduction
//! to Hessenberg form and the Francis double-shift QR iteration (Wilkinson
//! & Reinsch, *Handbook for Automatic Computation II*, 1971: `balanc`,
//! `orthes`, `hqr`) — and each wanted vector from inverse iteration on the
//! m × m quadratic eigenproblem at its computed eigenvalue, orthogonalised
//! against those of an equal root (as LAPACK's `dstein` does for a
//! cluster). Every function returns `None` where it cannot certify its
//! result (no convergence, a residual above the tolerance); the caller
//! then uses faer's dense eigensolver.

use num_complex::Complex64;

/// Eigenvalues of the real n × n matrix `a` (row-major, overwritten): the
/// matrix balanced (`balanc`, powers of two: exact), reduced to upper
/// Hessenberg form by Householder reflections (`orthes`) and brought to
/// quasi-triangular form by the Francis double-shift QR iteration (`hqr`).
/// Complex eigenvalues come in exactly conjugate pairs, real ones have an
/// imaginary part of exactly 0. `None` if an eigenvalue takes more than 30
/// iterations (EISPACK's limit) or is not finite.
pub fn real_eigenvalues(a: &mut [f64], n: usize) -> Option<Vec<Complex64>> {
    assert_eq!(a.len(), n * n, "an n × n matrix");
    balance(a, n);
    hessenberg(a, n);
    hqr(a, n).filter(|w| w.iter().all(|z| z.is_finite()))
}

/// Balancing by powers of two (`balanc`): row and column norms of each
/// index made comparable by a diagonal similarity, exact in floating point;
/// the companion-like first-order systems have blocks of very different
/// magnitude (I beside ω²), and the QR iteration's error is relative to the
/// matrix norm.
fn balance(a: &mut [f64], n: usize) {
    const RADIX: f64 = 2.0;
    let mut done = false;
    while !done {
        done = true;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    c += a[j * n + i].abs();
                    r += a[i * n + j].abs();
                }
            }
            // Nothing to balance; and a non-finite sum would never leave
            // the scaling loops (the QR iteration then reports failure).
            if c == 0.0 || r == 0.0 || !(c + r).is_finite() {
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            let mut g = r / RADIX;
            while c < g {
                f *= RADIX;
                c *= RADIX * RADIX;
            }
            g = r * RADIX;
            while c > g {
                f /= RADIX;
                c /= RADIX * RADIX;
            }
            if (c + r) / f < 0.95 * s {
                done = false;
                let g = 1.0 / f;
                for j in 0..n {
                    a[i * n + j] *= g;
                }
                for j in 0..n {
                    a[j * n + i] *= f;
                }
            }
        }
    }
}

/// Householder reduction to upper Hessenberg form, in place (`orthes`
/// without the transformation).
fn hessenberg(a: &mut [f64], n: usize) {
    let mut v = vec![0.0; n];
    for k in 0..n.saturating_sub(2) {
        let scale: f64 = (k + 1..n).map(|i| a[i * n + k].abs()).sum();
        if scale == 0.0 {
            continue;
        }
        let mut norm2 = 0.0;
        for i in k + 1..n {
            v[i] = a[i * n + k] / scale;
            norm2 += v[i] * v[i];
        }
        let x0 = v[k + 1];
        let alpha = if x0 >= 0.0 {
            -norm2.sqrt()
        } else {
            norm2.sqrt()
        };
        v[k + 1] = x0 - alpha;
        let h = alpha * alpha - alpha * x0;
        // Left: rows k+1.. of columns k+1.. (column k becomes α e₁).
        for j in k + 1..n {
            let f = (k + 1..n).map(|i| v[i] * a[i * n + j]).sum::<f64>() / h;
            for i in k + 1..n {
                a[i * n + j] -= f * v[i];
            }
        }
        // Right: columns k+1.. of every row.
        for i in 0..n {
            let row = &mut a[i * n + k + 1..i * n + n];
            let f = row
                .iter()
                .zip(&v[k + 1..n])
                .map(|(x, y)| x * y)
                .sum::<f64>()
                / h;
            row.iter_mut()
                .zip(&v[k + 1..n])
                .for_each(|(x, y)| *x -= f * y);
        }
        a[(k + 1) * n + k] = alpha * scale;
        for i in k + 2..n {
            a[i * n + k] = 0.0;
        }
    }
}

/// Eigenvalues of the upper Hessenberg `a` (destroyed) by the Francis
/// double-shift QR iteration with exceptional shifts after 10 and 20
/// iterations (`hqr`).
fn hqr(a: &mut [f64], n: usize) -> Option<Vec<Complex64>> {
    let at = |i: usize, j: usize| i * n + j;
    let mut w = vec![Complex64::new(0.0, 0.0); n];
    let mut anorm = 0.0;
    for i in 0..n {
        for j in i.saturating_sub(1)..n {
            anorm += a[at(i, j)].abs();
        }
    }
    // nn: the last row of the active block, 1-based as in `hqr` (0: done).
    let mut nn = n;
    let mut t = 0.0;
    while nn >= 1 {
        let mut its = 0;
        loop {
            // l (1-based): the start of the active block.
            let mut l = nn;
            while l >= 2 {
                let mut s = a[at(l - 2, l - 2)].abs() + a[at(l - 1, l - 1)].abs();
                if s == 0.0 {
                    s = anorm;
                }
                if a[at(l - 1, l - 2)].abs() + s == s {
                    a[at(l - 1, l - 2)] = 0.0;
                    break;
                }
                l -= 1;
            }
            let x = a[at(nn - 1, nn - 1)];
            if l == nn {
                // One real eigenvalue deflates.
                w[nn - 1] = Complex64::new(x + t, 0.0);
                nn -= 1;
                break;
            }
            let y = a[at(nn - 2, nn - 2)];
            let ww = a[at(nn - 1, nn - 2)] * a[at(nn - 2, nn - 1)];
            if l == nn - 1 {
                // A 2 × 2 block deflates: two real or a conjugate pair.
                let p = 0.5 * (y - x);
                let q = p * p + ww;
                let z = q.abs().sqrt();
                let x = x + t;
                if q >= 0.0 {
                    let z = p + z.copysign(p);
                    w[nn - 2] = Complex64::new(x + z, 0.0);
                    w[nn - 1] = Complex64::new(if z != 0.0 { x - ww / z } else { x + z }, 0.0);
                } else {
                    w[nn - 2] = Complex64::new(x + p, -z);
                    w[nn - 1] = Complex64::new(x + p, z);
                }
                nn -= 2;
                break;
            }
            if its == 30 {
                return None;
            }
            let (mut x, mut y, mut ww) = (x, y, ww);
            if its == 10 || its == 20 {
                // Exceptional shift.
                t += x;
                for i in 0..nn {
                    a[at(i, i)] -= x;
                }
                let s = a[at(nn - 1, nn - 2)].abs() + a[at(nn - 2, nn - 3)].abs();
                x = 0.75 * s;
                y = x;
                ww = -0.4375 * s * s;
            }
            its += 1;
            // Look for two consecutive small subdiagonal entries (m, 1-based).
            let (mut p, mut q, mut r);
            let mut m = nn - 2;
            loop {
                let z = a[at(m - 1, m - 1)];
                let rr = x - z;
                let ss = y - z;
                p = (rr * ss - ww) / a[at(m, m - 1)] + a[at(m - 1, m)];
                q = a[at(m, m)] - z - rr - ss;
                r = a[at(m + 1, m)];
                let s = p.abs() + q.abs() + r.abs();
                p /= s;
                q /= s;
                r /= s;
                if m == l {
                    break;
                }
                let u = a[at(m - 1, m - 2)].abs() * (q.abs() + r.abs());
                let v = p.abs() * (a[at(m - 2, m - 2)].abs() + z.abs() + a[at(m, m)].abs());
                if u + v == v {
                    break;
                }
                m -= 1;
            }
            for i in m + 2..=nn {
                a[at(i - 1, i - 3)] = 0.0;
                if i != m + 2 {
                    a[at(i - 1, i - 4)] = 0.0;
                }
            }
            // The double QR step on rows and columns l..nn.
            let mut k = m;
            while k < nn {
                if k != m {
                    p = a[at(k - 1, k - 2)];
                    q = a[at(k, k - 2)];
                    r = if k != nn - 1 {
                        a[at(k + 1, k - 2)]
                    } else {
                        0.0
                    };
                    x = p.abs() + q.abs() + r.abs();
                    if x != 0.0 {
                        p /= x;
                        q /= x;
                        r /= x;
                    }
                }
                let s = (p * p + q * q + r * r).sqrt().copysign(p);
                if s != 0.0 {
                    if k == m {
                        if l != m {
                            a[at(k - 1, k - 2)] = -a[at(k - 1, k - 2)];
                        }
                    } else {
                        a[at(k - 1, k - 2)] = -s * x;
                    }
                    p += s;
                    x = p / s;
                    y = q / s;
                    let z = r / s;
                    q /= p;
                    r /= p;
                    // Rows k, k+1 (and k+2), columns k..nn (1-based), as
                    // slices: no index arithmetic in the loops.
                    let (r0, rest) = a[(k - 1) * n..].split_at_mut(n);
                    let (r1, r2) = rest.split_at_mut(n);
                    let cols = k - 1..nn;
                    if k != nn - 1 {
                        for ((a0, a1), a2) in r0[cols.clone()]
                            .iter_mut()
                            .zip(&mut r1[cols.clone()])
                            .zip(&mut r2[cols])
                        {
                            let pp = *a0 + q * *a1 + r * *a2;
                            *a2 -= pp * z;
                            *a1 -= pp * y;
                            *a0 -= pp * x;
                        }
                    } else {
                        for (a0, a1) in r0[cols.clone()].iter_mut().zip(&mut r1[cols]) {
                            let pp = *a0 + q * *a1;
                            *a1 -= pp * y;
                            *a0 -= pp * x;
                        }
                    }
                    let mmin = if nn < k + 3 { nn } else { k + 3 };
                    for row in a[(l - 1) * n..mmin * n].chunks_exact_mut(n) {
                        if k != nn - 1 {
                            let c = &mut row[k - 1..k + 2];
                            let pp = x * c[0] + y * c[1] + z * c[2];
                            c[2] -= pp * r;
                            c[1] -= pp * q;
                            c[0] -= pp;
                        } else {
                            let c = &mut row[k - 1..k + 1];
                            let pp = x * c[0] + y * c[1];
                            c[1] -= pp * q;
                            c[0] -= pp;
                        }
                    }
                }
                k += 1;
            }
        }
    }
    Some(w)
}

/// The null vector x of the quadratic matrix Q(λ) = λ² I + λ C + K (m × m,
/// row-major; the first-order system [0 I; −K −C] of which λ is a computed
/// eigenvalue), unit 2-norm, by inverse iteration; `cluster` holds the
/// vectors of earlier eigenvalues equal to λ to 1e-8 relative, against which
/// this one is orthogonalised (a multiple eigenvalue gets independent
/// vectors). `None` if the residual ‖Q x‖ stays above 1e-10 (|λ|²‖I‖ +
/// |λ|‖C‖ + ‖K‖) after three steps.
pub fn quadratic_null_vector(
    c: &[f64],
    k: &[f64],
    m: usize,
    lambda: Complex64,
    cluster: &[&[Complex64]],
) -> Option<Vec<Complex64>> {
    let l2 = lambda * lambda;
    let q: Vec<Complex64> = (0..m * m)
        .map(|ij| {
            let diag = if ij / m == ij % m {
                l2
            } else {
                Complex64::new(0.0, 0.0)
            };
            diag + lambda * c[ij] + k[ij]
        })
        .collect();
    // The scale of the backward error of a quadratic eigenpair (Tisseur,
    // Linear Algebra Appl. 309, 2000): |λ|²‖I‖ + |λ|‖C‖ + ‖K‖, Frobenius
    // norms; ‖Q(λ)‖ itself is tiny at an eigenvalue of a 1 × 1 problem.
    let frobenius = |a: &[f64]| a.iter().map(|x| x * x).sum::<f64>().sqrt();
    let norm = l2.norm() * (m as f64).sqrt() + lambda.norm() * frobenius(c) + frobenius(k);
    if norm == 0.0 || !norm.is_finite() {
        return None;
    }
    // LU with partial pivoting; a zero pivot (λ exact) becomes ε‖Q‖.
    let mut lu = q.clone();
    let mut perm: Vec<usize> = (0..m).collect();
    for col in 0..m {
        let piv = (col..m).max_by(|&i, &j| {
            lu[i * m + col]
                .norm_sqr()
                .total_cmp(&lu[j * m + col].norm_sqr())
        })?;
        if piv != col {
            for j in 0..m {
                lu.swap(col * m + j, piv * m + j);
            }
            perm.swap(col, piv);
        }
        if lu[col * m + col].norm_sqr() == 0.0 {
            lu[col * m + col] = Complex64::new(f64::EPSILON * norm, 0.0);
        }
        let inv = lu[col * m + col].inv();
        for i in col + 1..m {
            let f = lu[i * m + col] * inv;
            lu[i * m + col] = f;
            if f != Complex64::new(0.0, 0.0) {
                for j in col + 1..m {
                    let u = lu[col * m + j];
                    lu[i * m + j] -= f * u;
                }
            }
        }
    }
    let solve = |b: &mut Vec<Complex64>| {
        let mut y: Vec<Complex64> = perm.iter().map(|&p| b[p]).collect();
        for i in 0..m {
            for j in 0..i {
                let l = lu[i * m + j];
                let yj = y[j];
                y[i] -= l * yj;
            }
        }
        for i in (0..m).rev() {
            for j in i + 1..m {
                let u = lu[i * m + j];
                let yj = y[j];
                y[i] -= u * yj;
            }
            y[i] /= lu[i * m + i];
        }
        *b = y;
    };
    // Start vectors differing per cluster member.
    let mut x: Vec<Complex64> = (0..m)
        .map(|i| Complex64::new(1.0 + ((i * (cluster.len() + 1)) % 7) as f64 * 0.1, 0.0))
        .collect();
    for _ in 0..3 {
        solve(&mut x);
        for prev in cluster {
            let c: Complex64 = prev.iter().zip(&x).map(|(p, xi)| p.conj() * xi).sum();
            x.iter_mut()
                .zip(prev.iter())
                .for_each(|(xi, p)| *xi -= c * p);
        }
        let len = x.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        if !(len > 0.0 && len.is_finite()) {
            return None;
        }
        x.iter_mut().for_each(|z| *z /= len);
        let res = (0..m)
            .map(|i| {
                (0..m)
                    .map(|j| q[i * m + j] * x[j])
                    .sum::<Complex64>()
                    .norm_sqr()
            })
            .sum::<f64>()
            .sqrt();
        if res <= 1e-10 * norm {
            return Some(x);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;
    use faer::linalg::solvers::DenseSolveCore;

    /// xorshift64*, uniform in [−0.5, 0.5).
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        }
    }

    fn sorted(mut v: Vec<Complex64>) -> Vec<Complex64> {
        v.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        v
    }

    /// Oracle: known eigenvalues a ± ib of 2 × 2 blocks (and real ones),
    /// hidden by a similarity S B S⁻¹ with a random S.
    #[test]
    fn real_eigenvalues_of_a_similarity_transform_are_the_blocks() {
        let mut rng = Rng(7);
        let n = 12;
        let mut exact = Vec::new();
        let mut b = Mat::<f64>::zeros(n, n);
        for k in 0..5 {
            let (re, im) = (-0.1 * (k + 1) as f64, 1.0 + k as f64);
            b[(2 * k, 2 * k)] = re;
            b[(2 * k + 1, 2 * k + 1)] = re;
            b[(2 * k, 2 * k + 1)] = im;
            b[(2 * k + 1, 2 * k)] = -im;
            exact.push(Complex64::new(re, im));
            exact.push(Complex64::new(re, -im));
        }
        b[(10, 10)] = 3.0;
        b[(11, 11)] = -2.0;
        exact.push(Complex64::new(3.0, 0.0));
        exact.push(Complex64::new(-2.0, 0.0));
        let s = Mat::from_fn(n, n, |i, j| rng.next() + if i == j { 2.0 } else { 0.0 });
        let sinv = s.partial_piv_lu().inverse();
        let a = &s * &b * &sinv;
        let mut dense: Vec<f64> = (0..n * n).map(|ij| a[(ij / n, ij % n)]).collect();
        let got = sorted(real_eigenvalues(&mut dense, n).unwrap());
        let exact = sorted(exact);
        for (g, e) in got.iter().zip(&exact) {
            assert!((g - e).norm() < 1e-12 * 5.0, "{g} vs {e}");
        }
        // Complex roots in exactly conjugate pairs, real ones exactly real.
        for g in &got {
            assert!(g.im == 0.0 || got.iter().any(|h| *h == g.conj()));
        }
    }

    /// Oracle: faer's dense eigensolution, on a first-order system
    /// [0 I; −K −C] scaled as the damped modes' (K ~ 1e7, C ~ 1e2).
    #[test]
    fn real_eigenvalues_match_the_dense_eigensolution() {
        let mut rng = Rng(11);
        for m in [1usize, 3, 10] {
            let n = 2 * m;
            let a = Mat::from_fn(n, n, |i, j| match (i < m, j < m) {
                (true, true) => 0.0,
                (true, false) => f64::from(i == j - m),
                (false, true) => {
                    let w = 300.0 * (1 + i - m) as f64;
                    -(if i - m == j { w * w } else { 0.0 }) + 1e5 * rng.next()
                }
                (false, false) => -(if i == j { 30.0 } else { 0.0 }) + 5.0 * rng.next(),
            });
            let eig = a.eigen().unwrap();
            let oracle = sorted(
                (0..n)
                    .map(|k| Complex64::new(eig.S()[k].re, eig.S()[k].im))
                    .collect(),
            );
            let mut dense: Vec<f64> = (0..n * n).map(|ij| a[(ij / n, ij % n)]).collect();
            let got = sorted(real_eigenvalues(&mut dense, n).unwrap());
            // The random coupling makes the matrix far from normal: the two
            // solutions agree to the eigenvalues' conditioning (≈ 1e-11 here).
            for (g, e) in got.iter().zip(&oracle) {
                assert!((g - e).norm() < 1e-9 * e.norm(), "m = {m}: {g} vs {e}");
            }
            // Each root is one of the quadratic λ² + λC + K to round-off
            // (the null vector's backward error ≤ 1e-10 is certified).
            let c: Vec<f64> = (0..m * m).map(|ij| -a[(m + ij / m, m + ij % m)]).collect();
            let k: Vec<f64> = (0..m * m).map(|ij| -a[(m + ij / m, ij % m)]).collect();
            for g in &got {
                assert!(quadratic_null_vector(&c, &k, m, *g, &[]).is_some(), "{g}");
            }
        }
    }

    /// A matrix with an infinite or NaN entry: `None` (the caller falls
    /// back to the dense solver, which reports the error), no endless loop.
    #[test]
    fn non_finite_matrices_fail_instead_of_looping() {
        for bad in [f64::INFINITY, f64::NAN] {
            let mut a = vec![1.0, 2.0, 0.5, bad, 3.0, 1.0, 0.25, 1.0, 2.0];
            assert!(real_eigenvalues(&mut a, 3).is_none());
        }
    }

    /// The null vectors of λ² + λC + K: residual at round-off; a double root
    /// (two uncoupled identical oscillators) gets two independent vectors.
    #[test]
    fn quadratic_null_vectors_of_a_double_root_are_independent() {
        let m = 3;
        // Oscillators 1 and 2 identical (ω = 10, c = 1), 3 different.
        let k = [100.0, 0.0, 0.0, 0.0, 100.0, 0.0, 0.0, 0.0, 400.0];
        let c = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 2.0];
        // λ² + λ + 100 = 0.
        let l = Complex64::new(-0.5, (100.0f64 - 0.25).sqrt());
        let x1 = quadratic_null_vector(&c, &k, m, l, &[]).unwrap();
        let x2 = quadratic_null_vector(&c, &k, m, l, &[&x1]).unwrap();
        for x in [&x1, &x2] {
            assert!(x[2].norm() < 1e-12);
        }
        let overlap: Complex64 = x1.iter().zip(&x2).map(|(a, b)| a.conj() * b).sum();
        assert!(overlap.norm() < 1e-12);
        // A simple root: the third oscillator, λ² + 2λ + 400 = 0.
        let l3 = Complex64::new(-1.0, (400.0f64 - 1.0).sqrt());
        let x3 = quadratic_null_vector(&c, &k, m, l3, &[]).unwrap();
        assert!((x3[2].norm() - 1.0).abs() < 1e-12);
    }
}
