//! Small, dependency-free linear algebra for the exact solve and the critic fits.
//!
//! The policy system M = I - gamma P_pi is strictly diagonally dominant by rows (each row's
//! off-diagonal mass is at most gamma < 1 below its diagonal), so Gaussian elimination needs no
//! pivoting and keeps the band: a grid move changes the state index by at most `cols`, so LU
//! costs O(n * cols^2) instead of O(n^3). That is what keeps larger worlds interactive.

use crate::error::{Error, Result};

/// An n x n matrix stored by diagonals within half-bandwidth `bw`, factored in place as LU.
#[derive(Debug, Clone)]
pub struct BandLu {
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
    pub fn add(&mut self, i: usize, j: usize, x: f64) {
        debug_assert!(i.abs_diff(j) <= self.bw);
        let k = self.at(i, j);
        self.band[k] += x;
    }

    /// Factor M = L U in place (L unit lower). A pivot that is not clearly nonzero is `Singular`.
    pub fn factor(&mut self) -> Result<()> {
        let (n, bw) = (self.n, self.bw);
        for k in 0..n {
            let piv = self.band[self.at(k, k)];
            if !(piv.abs() > 1e-14) {
                return Err(Error::Singular);
            }
            let end = (k + bw).min(n - 1);
            for i in k + 1..=end {
                let ik = self.at(i, k);
                let l = self.band[ik] / piv;
                self.band[ik] = l;
                if l == 0.0 {
                    continue;
                }
                for j in k + 1..=end {
                    let (ij, kj) = (self.at(i, j), self.at(k, j));
                    self.band[ij] -= l * self.band[kj];
                }
            }
        }
        Ok(())
    }

    /// Solve M x = b with the factors; b is overwritten by x.
    pub fn solve(&self, x: &mut [f64]) {
        let (n, bw) = (self.n, self.bw);
        for i in 0..n {
            let mut acc = x[i];
            for j in i.saturating_sub(bw)..i {
                acc -= self.band[self.at(i, j)] * x[j];
            }
            x[i] = acc;
        }
        for i in (0..n).rev() {
            let mut acc = x[i];
            for j in i + 1..=(i + bw).min(n - 1) {
                acc -= self.band[self.at(i, j)] * x[j];
            }
            x[i] = acc / self.band[self.at(i, i)];
        }
    }

    /// Solve M^T x = b with the same factors (U^T z = b, then L^T x = z); b is overwritten.
    pub fn solve_transposed(&self, x: &mut [f64]) {
        let (n, bw) = (self.n, self.bw);
        for i in 0..n {
            let mut acc = x[i];
            for j in i.saturating_sub(bw)..i {
                acc -= self.band[self.at(j, i)] * x[j];
            }
            x[i] = acc / self.band[self.at(i, i)];
        }
        for i in (0..n).rev() {
            let mut acc = x[i];
            for j in i + 1..=(i + bw).min(n - 1) {
                acc -= self.band[self.at(j, i)] * x[j];
            }
            x[i] = acc;
        }
    }
}

/// Minimum-norm solution of a consistent K x K system G w = b with G symmetric positive
/// semi-definite (a Gram matrix), i.e. w = G^+ b.
///
/// Pivoted Cholesky gives G = B B^T with B of full column rank r; then
/// G^+ = B (B^T B)^-2 B^T. Directions whose remaining diagonal falls below `1e-11 * max diag`
/// are the null space (the compatible features sum to zero over actions, so G always has one).
pub fn min_norm_psd_solve<const K: usize>(g: &[[f64; K]; K], b: &[f64; K]) -> [f64; K] {
    let max_diag = (0..K).map(|i| g[i][i]).fold(0.0, f64::max);
    let mut w = [0.0; K];
    if !(max_diag > 0.0) || !max_diag.is_finite() {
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
            let mut s = c[i][j];
            for k in 0..j {
                s -= ch[i][k] * ch[j][k];
            }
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
        for i in 0..4 {
            assert!((w[i] - w_true[i]).abs() < 1e-10, "{w:?}");
        }
    }
}
