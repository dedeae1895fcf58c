//! Small, dependency-free linear algebra for the exact solve and the critic fits.
//!
//! The policy system M = I - gamma P_pi is diagonally dominant by rows (strictly when
//! gamma < 1; with gamma = 1 it is a nonsingular M-matrix because every live cell can reach a
//! terminal, and every Schur complement of an M-matrix is one too), so Gaussian elimination
//! needs no pivoting and keeps the band: a grid move changes the state index by at most `cols`, so LU
//! costs O(n * cols^2) instead of O(n^3). That is what keeps larger worlds interactive.

use crate::error::{Error, Result};

/// An n x n matrix stored by diagonals within half-bandwidth `bw`, factored in place as LU.
#[derive(Debug, Clone)]
pub(crate) struct BandLu {
    n: usize,
    bw: usize,
    /// Row-major band: entry (i, j), |i - j| <= bw, at `i * (2 bw + 1) + (j + bw - i)`.
    band: Vec<f64>,
}

impl BandLu {
    /// A zero matrix of size n with half-bandwidth bw.
    pub fn zeros(n: usize, bw: usize) -> Self {
        BandLu {
            n,
            bw,
            band: vec![0.0; n * (2 * bw + 1)],
        }
    }

    #[inline]
    fn at(&self, i: usize, j: usize) -> usize {
        i * (2 * self.bw + 1) + (j + self.bw - i)
    }

    /// Add `x` to entry (i, j); |i - j| must be within the band.
    pub(crate) fn add(&mut self, i: usize, j: usize, x: f64) {
        debug_assert!(i.abs_diff(j) <= self.bw);
        let k = self.at(i, j);
        self.band[k] += x;
    }

    /// Factor M = L U in place (L unit lower). A pivot that is not clearly nonzero is `Singular`.
    pub fn factor(&mut self) -> Result<()> {
        let (n, bw) = (self.n, self.bw);
        let width = 2 * bw + 1;
        for k in 0..n {
            let piv = self.band[k * width + bw];
            if piv.is_nan() || piv.abs() <= 1e-14 {
                return Err(Error::Singular);
            }
            let end = (k + bw).min(n - 1);
            // Row k's entries (k, k+1..=end) are contiguous, and so are row i's.
            let (upper, lower) = self.band.split_at_mut((k + 1) * width);
            let row_k = &upper[k * width + bw + 1..k * width + bw + 1 + (end - k)];
            for i in k + 1..=end {
                let base = (i - k - 1) * width;
                let ik = base + (k + bw - i);
                let l = lower[ik] / piv;
                lower[ik] = l;
                if l == 0.0 {
                    continue;
                }
                let row_i = &mut lower[ik + 1..ik + 1 + (end - k)];
                for (x, &u) in row_i.iter_mut().zip(row_k) {
                    *x -= l * u;
                }
            }
        }
        Ok(())
    }

    /// Solve M x = b with the factors; b is overwritten by x.
    pub fn solve(&self, x: &mut [f64]) {
        let (n, bw) = (self.n, self.bw);
        let width = 2 * bw + 1;
        // Forward: L y = b, row i's L entries (i, i-bw..i) sit just left of its diagonal.
        for i in 0..n {
            let lo = i.saturating_sub(bw);
            let row = &self.band[i * width + bw - (i - lo)..i * width + bw];
            let acc: f64 = row.iter().zip(&x[lo..i]).map(|(l, y)| l * y).sum();
            x[i] -= acc;
        }
        // Backward: U x = y, row i's U entries (i, i+1..=i+bw) sit just right of it.
        for i in (0..n).rev() {
            let hi = (i + bw).min(n - 1);
            let row = &self.band[i * width + bw..i * width + bw + 1 + (hi - i)];
            let acc: f64 = row[1..]
                .iter()
                .zip(&x[i + 1..=hi])
                .map(|(u, v)| u * v)
                .sum();
            x[i] = (x[i] - acc) / row[0];
        }
    }

    /// Solve M^T x = b with the same factors (U^T z = b, then L^T x = z); b is overwritten.
    ///
    /// Column-oriented: once `x[i]` is known, it is pushed into the later (earlier) entries
    /// along row i of U (of L), which is contiguous in the band.
    pub fn solve_transposed(&self, x: &mut [f64]) {
        let (n, bw) = (self.n, self.bw);
        let width = 2 * bw + 1;
        for i in 0..n {
            let hi = (i + bw).min(n - 1);
            let row = &self.band[i * width + bw..i * width + bw + 1 + (hi - i)];
            let xi = x[i] / row[0];
            x[i] = xi;
            for (v, u) in x[i + 1..=hi].iter_mut().zip(&row[1..]) {
                *v -= u * xi;
            }
        }
        for i in (0..n).rev() {
            let lo = i.saturating_sub(bw);
            let row = &self.band[i * width + bw - (i - lo)..i * width + bw];
            let xi = x[i];
            for (v, l) in x[lo..i].iter_mut().zip(row) {
                *v -= l * xi;
            }
        }
    }
}

/// Minimum-norm solution of a consistent K x K system G w = b with G symmetric positive
/// semi-definite (a Gram matrix), i.e. w = G^+ b.
///
/// Pivoted Cholesky gives G = B B^T with B of full column rank r; then
/// G^+ = B (B^T B)^-2 B^T. Directions whose remaining diagonal falls below `1e-11 * max diag`
/// are the null space (the compatible features sum to zero over actions, so G always has one).
pub(crate) fn min_norm_psd_solve<const K: usize>(g: &[[f64; K]; K], b: &[f64; K]) -> [f64; K] {
    let max_diag = (0..K).map(|i| g[i][i]).fold(0.0, f64::max);
    let mut w = [0.0; K];
    if !(max_diag.is_finite() && max_diag > 0.0) {
        return w;
    }
    let tol = 1e-11 * max_diag;
    // Pivoted Cholesky on a working copy: columns of `l` (in original coordinates) form B.
    let mut a = *g;
    let mut l = [[0.0; K]; K]; // l[col][row]
    let mut used = [false; K];
    let mut r = 0;
    while r < K {
        let mut p = K;
        let mut best = tol;
        for (i, &u) in used.iter().enumerate() {
            if !u && a[i][i] > best {
                best = a[i][i];
                p = i;
            }
        }
        if p == K {
            break;
        }
        used[p] = true;
        let root = best.sqrt();
        let mut col = [0.0; K];
        for (i, c) in col.iter_mut().enumerate() {
            if i == p {
                *c = root;
            } else if !used[i] {
                *c = a[i][p] / root;
            }
        }
        for i in 0..K {
            for j in 0..K {
                a[i][j] -= col[i] * col[j];
            }
        }
        l[r] = col;
        r += 1;
    }
    if r == 0 {
        return w;
    }
    // C = B^T B (r x r, positive definite), y = B^T b.
    let mut c = [[0.0; K]; K];
    let mut y = [0.0; K];
    for i in 0..r {
        y[i] = dot(&l[i], b);
        for j in 0..r {
            c[i][j] = dot(&l[i], &l[j]);
        }
    }
    // Cholesky of C, then u = C^-1 C^-1 y.
    let mut ch = [[0.0; K]; K];
    for i in 0..r {
        for j in 0..=i {
            let s = c[i][j]
                - ch[i][..j]
                    .iter()
                    .zip(&ch[j][..j])
                    .map(|(a, b)| a * b)
                    .sum::<f64>();
            ch[i][j] = if i == j {
                s.max(f64::MIN_POSITIVE).sqrt()
            } else {
                s / ch[j][j]
            };
        }
    }
    let chol_solve = |v: &mut [f64; K]| {
        for i in 0..r {
            let mut s = v[i];
            for k in 0..i {
                s -= ch[i][k] * v[k];
            }
            v[i] = s / ch[i][i];
        }
        for i in (0..r).rev() {
            let mut s = v[i];
            for k in i + 1..r {
                s -= ch[k][i] * v[k];
            }
            v[i] = s / ch[i][i];
        }
    };
    chol_solve(&mut y);
    chol_solve(&mut y);
    for (i, col) in l.iter().enumerate().take(r) {
        for (wk, &bk) in w.iter_mut().zip(col) {
            *wk += bk * y[i];
        }
    }
    w
}

/// [`min_norm_psd_solve`] for a K x K system of any size, `g` row-major (K^2 entries; only
/// the lower triangle is read).
///
/// Pivoted Cholesky gives P G P^T = [L11; L21] [L11; L21]^T with L11 (r x r) nonsingular.
/// The basic solution z = [L11^-T L11^-1 (P b)_1; 0] is then projected off the null space,
/// spanned by the columns of N = [-M; I] with M = L11^-T L21^T:
/// w = z - N (N^T N)^-1 N^T z. About K^3 / 3 + (K - r) r^2 multiply-adds.
///
/// `g` is taken by value: it is factored in place.
pub(crate) fn min_norm_psd_solve_dyn(g: Vec<f64>, b: &[f64]) -> Vec<f64> {
    let k = b.len();
    debug_assert_eq!(g.len(), k * k);
    let Some(ch) = PivotedCholesky::new(g, k) else {
        return vec![0.0; k];
    };
    let r = ch.r;
    let mut z: Vec<f64> = (0..r).map(|i| b[ch.perm[i]]).collect();
    ch.forward(&mut z);
    ch.backward(&mut z);
    let mut wp = vec![0.0; k];
    wp[..r].copy_from_slice(&z);
    let n = k - r;
    if n > 0 {
        let m = ch.null_m();
        // N^T z = -M^T z (z is 0 below r); N^T N = M^T M + I, solved by Cholesky.
        let mut rhs: Vec<f64> = (0..n)
            .map(|c| -dot_dyn(&m[c * r..(c + 1) * r], &z))
            .collect();
        let ntn = null_gram_cholesky(&m, r, n);
        for c in 0..n {
            let s: f64 = (0..c).map(|t| ntn[c * n + t] * rhs[t]).sum();
            rhs[c] = (rhs[c] - s) / ntn[c * n + c];
        }
        for c in (0..n).rev() {
            let s: f64 = (c + 1..n).map(|t| ntn[t * n + c] * rhs[t]).sum();
            rhs[c] = (rhs[c] - s) / ntn[c * n + c];
        }
        // w = z - N u = [z + M u; -u].
        for (c, &u) in rhs.iter().enumerate() {
            for (t, x) in m[c * r..(c + 1) * r].iter().enumerate() {
                wp[t] += x * u;
            }
            wp[r + c] = -u;
        }
    }
    let mut w = vec![0.0; k];
    for (i, &p) in ch.perm.iter().enumerate() {
        w[p] = wp[i];
    }
    w
}

/// The orthogonal projector onto the null space of a K x K Gram matrix `g` (row-major, lower
/// triangle read), as a full row-major K x K matrix: P = Q Q^T with Q = N C^-T, where N spans
/// the null space (as in [`min_norm_psd_solve_dyn`]) and C C^T = N^T N.
pub(crate) fn null_space_projector(g: Vec<f64>, k: usize) -> Vec<f64> {
    let mut p = vec![0.0; k * k];
    let Some(ch) = PivotedCholesky::new(g, k) else {
        // G = 0: everything is null.
        for i in 0..k {
            p[i * k + i] = 1.0;
        }
        return p;
    };
    let (r, n) = (ch.r, k - ch.r);
    if n == 0 {
        return p;
    }
    let m = ch.null_m();
    let c = null_gram_cholesky(&m, r, n);
    // Row i (permuted coordinates) of N is -M[i, .] for i < r, e_(i - r) below; Q = N C^-T
    // row by row: solve C q = N[i, .]^T.
    let mut q = vec![0.0; k * n];
    for i in 0..k {
        let row = &mut q[i * n..(i + 1) * n];
        for (col, x) in row.iter_mut().enumerate() {
            *x = if i < r {
                -m[col * r + i]
            } else {
                f64::from(u8::from(i - r == col))
            };
        }
        for t in 0..n {
            let s: f64 = (0..t).map(|e| c[t * n + e] * row[e]).sum();
            row[t] = (row[t] - s) / c[t * n + t];
        }
    }
    for i in 0..k {
        for j in 0..k {
            let v = dot_dyn(&q[i * n..(i + 1) * n], &q[j * n..(j + 1) * n]);
            p[ch.perm[i] * k + ch.perm[j]] = v;
        }
    }
    p
}

/// w = G^+ b for a consistent Gram system whose null space is known to be range(P), `p` its
/// orthogonal projector: (G + c P) w = b is then positive definite, and its solution has no
/// component in range(P) (P b = 0 and P G = 0), so it is the minimum-norm one. One plain
/// Cholesky, no pivoting and no projection. `None` when a pivot falls below
/// `1e-11 * max diag` (the null space is larger than P says; use [`min_norm_psd_solve_dyn`]).
pub(crate) fn completed_psd_solve(g: &[f64], b: &[f64], p: &[f64]) -> Option<Vec<f64>> {
    let k = b.len();
    debug_assert!(g.len() == k * k && p.len() == k * k);
    let max_diag = (0..k).map(|i| g[i * k + i]).fold(0.0, f64::max);
    if !(max_diag.is_finite() && max_diag > 0.0) {
        return None;
    }
    let tol = 1e-11 * max_diag;
    let mut a = vec![0.0; k * k];
    for i in 0..k {
        let (gi, pi) = (&g[i * k..=i * k + i], &p[i * k..=i * k + i]);
        for ((x, &gv), &pv) in a[i * k..=i * k + i].iter_mut().zip(gi).zip(pi) {
            *x = gv + max_diag * pv;
        }
    }
    // Row by row (Cholesky-Banachiewicz): L[i][j] = (A[i][j] - L[i][..j] . L[j][..j]) / L[j][j],
    // each a dot product of two contiguous row prefixes.
    for i in 0..k {
        let (done, row) = a.split_at_mut(i * k);
        let row = &mut row[..=i];
        for j in 0..i {
            let lj = &done[j * k..=j * k + j];
            row[j] = (row[j] - dot4(&row[..j], &lj[..j])) / lj[j];
        }
        let d = row[i] - dot4(&row[..i], &row[..i]);
        if d.is_nan() || d <= tol {
            return None;
        }
        row[i] = d.sqrt();
    }
    let mut w = b.to_vec();
    for i in 0..k {
        let s = dot4(&a[i * k..i * k + i], &w[..i]);
        w[i] = (w[i] - s) / a[i * k + i];
    }
    for i in (0..k).rev() {
        let s: f64 = (i + 1..k).map(|t| a[t * k + i] * w[t]).sum();
        w[i] = (w[i] - s) / a[i * k + i];
    }
    w.iter().all(|x| x.is_finite()).then_some(w)
}

/// The trailing block of a lower-triangular factorisation loses column j's outer product,
/// in its lower triangle only; the column is copied out first so the inner loop runs over
/// contiguous memory.
fn rank_one_down(a: &mut [f64], k: usize, j: usize, col: &mut Vec<f64>) {
    col.clear();
    col.extend((j + 1..k).map(|t| a[t * k + j]));
    for (n, &li) in col.iter().enumerate() {
        if li == 0.0 {
            continue;
        }
        let i = j + 1 + n;
        let row = &mut a[i * k + j + 1..=i * k + i];
        for (x, &lt) in row.iter_mut().zip(&col[..=n]) {
            *x -= li * lt;
        }
    }
}

/// A pivoted Cholesky factorisation P G P^T = L L^T of rank r, L in the lower triangle of `a`.
struct PivotedCholesky {
    a: Vec<f64>,
    k: usize,
    r: usize,
    perm: Vec<usize>,
}

impl PivotedCholesky {
    /// Factor until the largest remaining diagonal is at most `1e-11 * max diag`; `None` when
    /// G has no positive finite diagonal.
    fn new(g: Vec<f64>, k: usize) -> Option<Self> {
        let max_diag = (0..k).map(|i| g[i * k + i]).fold(0.0, f64::max);
        if !(max_diag.is_finite() && max_diag > 0.0) {
            return None;
        }
        let tol = 1e-11 * max_diag;
        let mut a = g;
        let mut perm: Vec<usize> = (0..k).collect();
        let mut col = Vec::with_capacity(k);
        let mut r = k;
        for j in 0..k {
            let mut q = j;
            for x in j + 1..k {
                if a[x * k + x] > a[q * k + q] {
                    q = x;
                }
            }
            if a[q * k + q] <= tol {
                r = j;
                break;
            }
            if q != j {
                // Swap rows and columns j and q of the symmetric matrix held in its lower
                // triangle (P G P^T one transposition at a time; only lower entries move).
                a.swap(j * k + j, q * k + q);
                for t in 0..j {
                    a.swap(j * k + t, q * k + t);
                }
                for t in j + 1..q {
                    a.swap(t * k + j, q * k + t);
                }
                for t in q + 1..k {
                    a.swap(t * k + j, t * k + q);
                }
                perm.swap(j, q);
            }
            let root = a[j * k + j].sqrt();
            a[j * k + j] = root;
            for i in j + 1..k {
                a[i * k + j] /= root;
            }
            rank_one_down(&mut a, k, j, &mut col);
        }
        Some(PivotedCholesky { a, k, r, perm })
    }

    fn l(&self, i: usize, j: usize) -> f64 {
        self.a[i * self.k + j]
    }

    /// v <- L11^-1 v.
    fn forward(&self, v: &mut [f64]) {
        let k = self.k;
        for i in 0..self.r {
            let s = dot_dyn(&self.a[i * k..i * k + i], &v[..i]);
            v[i] = (v[i] - s) / self.l(i, i);
        }
    }

    /// v <- L11^-T v.
    fn backward(&self, v: &mut [f64]) {
        for i in (0..self.r).rev() {
            let s: f64 = (i + 1..self.r).map(|t| self.l(t, i) * v[t]).sum();
            v[i] = (v[i] - s) / self.l(i, i);
        }
    }

    /// M = L11^-T L21^T, r x (K - r), column c at `m[c * r..(c + 1) * r]`.
    fn null_m(&self) -> Vec<f64> {
        let (r, n) = (self.r, self.k - self.r);
        let mut m = vec![0.0; n * r];
        for c in 0..n {
            let col = &mut m[c * r..(c + 1) * r];
            for (t, x) in col.iter_mut().enumerate() {
                *x = self.l(r + c, t);
            }
            self.backward(col);
        }
        m
    }
}

/// The Cholesky factor (lower, row-major n x n) of N^T N = M^T M + I.
fn null_gram_cholesky(m: &[f64], r: usize, n: usize) -> Vec<f64> {
    let mut ntn = vec![0.0; n * n];
    for c in 0..n {
        for e in 0..=c {
            let d = dot_dyn(&m[c * r..(c + 1) * r], &m[e * r..(e + 1) * r]);
            ntn[c * n + e] = d + f64::from(u8::from(c == e));
        }
    }
    for c in 0..n {
        for e in 0..=c {
            let s = ntn[c * n + e] - (0..e).map(|t| ntn[c * n + t] * ntn[e * n + t]).sum::<f64>();
            ntn[c * n + e] = if c == e { s.sqrt() } else { s / ntn[e * n + e] };
        }
    }
    ntn
}

/// x . y over four running sums (a fixed order, so the same bits on every target; four
/// independent chains run faster than one).
fn dot4(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len().min(y.len());
    let (x, y) = (&x[..n], &y[..n]);
    let mut acc = [0.0; 4];
    for (p, q) in x.chunks_exact(4).zip(y.chunks_exact(4)) {
        for l in 0..4 {
            acc[l] += p[l] * q[l];
        }
    }
    let mut s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    for t in n - n % 4..n {
        s += x[t] * y[t];
    }
    s
}

fn dot_dyn(x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(y).map(|(p, q)| p * q).sum()
}

fn dot<const K: usize>(a: &[f64; K], b: &[f64; K]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn band_lu_matches_direct_solution() {
        // A tridiagonal diagonally dominant system with a known solution.
        let n = 6;
        let mut m = BandLu::zeros(n, 1);
        let x_true: Vec<f64> = (0..n).map(|i| i as f64 - 2.5).collect();
        let mut b = vec![0.0; n];
        let mut bt = vec![0.0; n];
        for i in 0..n {
            m.add(i, i, 4.0);
            b[i] += 4.0 * x_true[i];
            bt[i] += 4.0 * x_true[i];
            if i + 1 < n {
                m.add(i, i + 1, -1.0);
                b[i] += -x_true[i + 1];
                bt[i + 1] += -x_true[i];
                m.add(i + 1, i, -2.0);
                b[i + 1] += -2.0 * x_true[i];
                bt[i] += -2.0 * x_true[i + 1];
            }
        }
        m.factor().unwrap();
        m.solve(&mut b);
        m.solve_transposed(&mut bt);
        for i in 0..n {
            assert!((b[i] - x_true[i]).abs() < 1e-12);
            assert!((bt[i] - x_true[i]).abs() < 1e-12);
        }
    }

    #[test]
    fn singular_is_an_error() {
        let mut m = BandLu::zeros(2, 1);
        m.add(0, 0, 1.0);
        assert_eq!(m.factor(), Err(Error::Singular));
    }

    #[test]
    fn min_norm_solution_is_orthogonal_to_null_space() {
        // G = diag(p) - p p^T has null vector 1; b in its range.
        let p = [0.1, 0.2, 0.3, 0.4];
        let mut g = [[0.0; 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                g[i][j] = if i == j { p[i] } else { 0.0 } - p[i] * p[j];
            }
        }
        let w_true = [1.0, -2.0, 0.5, 0.5]; // sums to 0: the min-norm solution itself
        let mut b = [0.0; 4];
        for i in 0..4 {
            for j in 0..4 {
                b[i] += g[i][j] * w_true[j];
            }
        }
        let w = min_norm_psd_solve(&g, &b);
        let flat: Vec<f64> = g.iter().flatten().copied().collect();
        let wd = min_norm_psd_solve_dyn(flat, &b);
        for i in 0..4 {
            assert!((w[i] - w_true[i]).abs() < 1e-10, "{w:?}");
            assert!((wd[i] - w_true[i]).abs() < 1e-10, "{wd:?}");
        }
    }

    /// A random Gram matrix B B^T of rank r in R^{k x k}, row-major, from a fixed LCG.
    fn low_rank_gram(k: usize, r: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
        let mut x = seed;
        let mut next = || {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let b: Vec<f64> = (0..k * r).map(|_| next()).collect();
        let mut g = vec![0.0; k * k];
        for i in 0..k {
            for j in 0..k {
                g[i * k + j] = (0..r).map(|t| b[i * r + t] * b[j * r + t]).sum();
            }
        }
        (g, b)
    }

    #[test]
    fn null_space_projector_is_the_orthogonal_projector_onto_the_null_space() {
        let (k, r) = (9, 5);
        let (g, _) = low_rank_gram(k, r, 7);
        let p = null_space_projector(g.clone(), k);
        let at = |m: &[f64], i: usize, j: usize| m[i * k + j];
        let mut trace = 0.0;
        for i in 0..k {
            trace += at(&p, i, i);
            for j in 0..k {
                assert!((at(&p, i, j) - at(&p, j, i)).abs() < 1e-12, "symmetric");
                let pp: f64 = (0..k).map(|t| at(&p, i, t) * at(&p, t, j)).sum();
                assert!((pp - at(&p, i, j)).abs() < 1e-10, "idempotent");
                let gp: f64 = (0..k).map(|t| at(&g, i, t) * at(&p, t, j)).sum();
                assert!(gp.abs() < 1e-10, "G P = 0");
            }
        }
        assert!(
            (trace - (k - r) as f64).abs() < 1e-10,
            "rank k - r: {trace}"
        );
    }

    #[test]
    fn completed_solve_is_the_minimum_norm_solve_and_refuses_a_wrong_null_space() {
        let (k, r) = (12, 7);
        let (g, _) = low_rank_gram(k, r, 11);
        // b = G y is consistent.
        let y: Vec<f64> = (0..k).map(|i| (i as f64 * 0.7).cos()).collect();
        let b: Vec<f64> = (0..k)
            .map(|i| (0..k).map(|j| g[i * k + j] * y[j]).sum())
            .collect();
        let p = null_space_projector(g.clone(), k);
        let fast = completed_psd_solve(&g, &b, &p).expect("the null space is range(P)");
        let slow = min_norm_psd_solve_dyn(g.clone(), &b);
        for (a, c) in fast.iter().zip(&slow) {
            assert!((a - c).abs() < 1e-9, "{fast:?} vs {slow:?}");
        }
        // Minimum norm: orthogonal to the null space.
        for i in 0..k {
            let pw: f64 = (0..k).map(|j| p[i * k + j] * fast[j]).sum();
            assert!(pw.abs() < 1e-9);
        }
        // A projector that misses part of the null space: refused, not a wild answer.
        let zero = vec![0.0; k * k];
        assert_eq!(completed_psd_solve(&g, &b, &zero), None);
    }
}
