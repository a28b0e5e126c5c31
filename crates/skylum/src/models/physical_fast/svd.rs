//! A truncated singular value decomposition by the randomized range finder with power
//! iterations (Halko, Martinsson & Tropp 2011, SIAM Review 53(2), algorithms 4.4 and 5.1):
//! `X ~ Q Q^T X` with `Q` an orthonormal basis of `X Omega` refined by `(X X^T)^q`, then the
//! small matrix `B = Q^T X` decomposed through the eigenvectors of `B B^T` (Jacobi's method).
//! Deterministic: a fixed pseudo-random `Omega`, and every parallel loop writes its own
//! elements, so the same matrix gives the same bits on any number of threads.

/// Runs `f(i)` for `i` in `0..n` into a vector, in parallel with the feature `parallel`.
fn par_map<T: Send>(n: usize, f: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        (0..n).into_par_iter().map(f).collect()
    }
    #[cfg(not(feature = "parallel"))]
    {
        (0..n).map(f).collect()
    }
}

/// SplitMix64 (Steele, Lea & Flood 2014), uniform in `[-1, 1)`.
fn uniform(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// Orthonormalises the `k` columns of the `n x k` row-major `a` in place (modified
/// Gram-Schmidt, twice); a column that vanishes is left zero.
fn orthonormalise(a: &mut [f64], n: usize, k: usize) {
    for _ in 0..2 {
        for j in 0..k {
            for p in 0..j {
                let d: f64 = (0..n).map(|i| a[i * k + j] * a[i * k + p]).sum();
                for i in 0..n {
                    a[i * k + j] -= d * a[i * k + p];
                }
            }
            let norm = (0..n).map(|i| a[i * k + j].powi(2)).sum::<f64>().sqrt();
            let inv = if norm > 1e-300 { 1.0 / norm } else { 0.0 };
            for i in 0..n {
                a[i * k + j] *= inv;
            }
        }
    }
}

/// `X M`: `X` is `rows x cols`, `M` `cols x k`; the result `rows x k`.
fn mul(x: &[f64], rows: usize, cols: usize, m: &[f64], k: usize) -> Vec<f64> {
    par_map(rows, |i| {
        let xi = &x[i * cols..(i + 1) * cols];
        let mut out = vec![0.0; k];
        for (c, &v) in xi.iter().enumerate() {
            let mc = &m[c * k..(c + 1) * k];
            for j in 0..k {
                out[j] += v * mc[j];
            }
        }
        out
    })
    .concat()
}

/// `X^T M`: `X` is `rows x cols`, `M` `rows x k`; the result `cols x k`.
fn mul_t(x: &[f64], rows: usize, cols: usize, m: &[f64], k: usize) -> Vec<f64> {
    const CHUNK: usize = 64;
    let chunks = cols.div_ceil(CHUNK);
    par_map(chunks, |ch| {
        let (c0, c1) = (ch * CHUNK, ((ch + 1) * CHUNK).min(cols));
        let mut out = vec![0.0; (c1 - c0) * k];
        for i in 0..rows {
            let mi = &m[i * k..(i + 1) * k];
            for c in c0..c1 {
                let v = x[i * cols + c];
                let o = &mut out[(c - c0) * k..(c - c0 + 1) * k];
                for j in 0..k {
                    o[j] += v * mi[j];
                }
            }
        }
        out
    })
    .concat()
}

/// Eigen-decomposition of the symmetric `k x k` `a` by cyclic Jacobi rotations: the
/// eigenvalues, decreasing, and the eigenvectors as the columns of a row-major `k x k`.
fn jacobi(mut a: Vec<f64>, k: usize) -> (Vec<f64>, Vec<f64>) {
    let mut v = vec![0.0; k * k];
    for i in 0..k {
        v[i * k + i] = 1.0;
    }
    for _sweep in 0..100 {
        let off: f64 = (0..k)
            .flat_map(|p| (0..k).filter(move |&q| q != p).map(move |q| (p, q)))
            .map(|(p, q)| a[p * k + q].powi(2))
            .sum();
        let diag: f64 = (0..k).map(|p| a[p * k + p].powi(2)).sum();
        if off <= 1e-30 * diag || off == 0.0 {
            break;
        }
        for p in 0..k {
            for q in p + 1..k {
                let apq = a[p * k + q];
                if apq == 0.0 {
                    continue;
                }
                let theta = (a[q * k + q] - a[p * k + p]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for r in 0..k {
                    let (arp, arq) = (a[r * k + p], a[r * k + q]);
                    a[r * k + p] = c * arp - s * arq;
                    a[r * k + q] = s * arp + c * arq;
                }
                for r in 0..k {
                    let (apr, aqr) = (a[p * k + r], a[q * k + r]);
                    a[p * k + r] = c * apr - s * aqr;
                    a[q * k + r] = s * apr + c * aqr;
                }
                for r in 0..k {
                    let (vrp, vrq) = (v[r * k + p], v[r * k + q]);
                    v[r * k + p] = c * vrp - s * vrq;
                    v[r * k + q] = s * vrp + c * vrq;
                }
            }
        }
    }
    let mut order: Vec<usize> = (0..k).collect();
    order.sort_by(|&i, &j| a[j * k + j].total_cmp(&a[i * k + i]).then(i.cmp(&j)));
    let vals = order.iter().map(|&i| a[i * k + i]).collect();
    let mut vecs = vec![0.0; k * k];
    for (n, &i) in order.iter().enumerate() {
        for r in 0..k {
            vecs[r * k + n] = v[r * k + i];
        }
    }
    (vals, vecs)
}

/// The rank-`rank` approximation `X ~ U V` of the row-major `rows x cols` `x`: `U` is
/// `rows x rank`, `V` `rank x cols` (rows of `V` orthonormal).
pub fn truncated(x: &[f64], rows: usize, cols: usize, rank: usize) -> (Vec<f64>, Vec<f64>) {
    let k = (rank + 10).min(rows).min(cols);
    let mut state = 0x005E_ED0F_5C1E_u64;
    let omega: Vec<f64> = (0..cols * k).map(|_| uniform(&mut state)).collect();
    let mut q = mul(x, rows, cols, &omega, k);
    orthonormalise(&mut q, rows, k);
    for _ in 0..3 {
        let mut z = mul_t(x, rows, cols, &q, k);
        orthonormalise(&mut z, cols, k);
        q = mul(x, rows, cols, &z, k);
        orthonormalise(&mut q, rows, k);
    }
    // B = Q^T X (k x cols), from X^T Q (cols x k).
    let bt = mul_t(x, rows, cols, &q, k);
    let mut bbt = vec![0.0; k * k];
    for i in 0..k {
        for j in 0..k {
            bbt[i * k + j] = (0..cols).map(|c| bt[c * k + i] * bt[c * k + j]).sum();
        }
    }
    let (_, w) = jacobi(bbt, k);
    let r = rank.min(k);
    // U = Q W_r (rows x r); V = W_r^T B (r x cols).
    let mut u = vec![0.0; rows * r];
    for i in 0..rows {
        for n in 0..r {
            u[i * r + n] = (0..k).map(|j| q[i * k + j] * w[j * k + n]).sum();
        }
    }
    let mut v = vec![0.0; r * cols];
    for n in 0..r {
        for c in 0..cols {
            v[n * cols + c] = (0..k).map(|j| w[j * k + n] * bt[c * k + j]).sum();
        }
    }
    (u, v)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A matrix of exact rank 3 is reproduced to rounding; a rank-2 cut of it leaves the third
    /// singular value's share.
    #[test]
    fn recovers_a_low_rank_matrix() {
        let (rows, cols) = (40, 30);
        let f = |i: usize, c: usize| {
            let (x, y) = (i as f64 / 40.0, c as f64 / 30.0);
            3.0 * (x + 1.0) * (y * y + 0.5) + (2.0 * x).sin() * (3.0 * y).cos() + 0.01 * x * x * y
        };
        let x: Vec<f64> = (0..rows * cols).map(|k| f(k / cols, k % cols)).collect();
        let (u, v) = truncated(&x, rows, cols, 3);
        let err = (0..rows * cols)
            .map(|k| {
                let (i, c) = (k / cols, k % cols);
                let y: f64 = (0..3).map(|n| u[i * 3 + n] * v[n * cols + c]).sum();
                (y - x[k]).abs()
            })
            .fold(0.0, f64::max);
        assert!(err < 1e-10, "{err}");
        let (u2, v2) = truncated(&x, rows, cols, 2);
        let err2 = (0..rows * cols)
            .map(|k| {
                let (i, c) = (k / cols, k % cols);
                let y: f64 = (0..2).map(|n| u2[i * 2 + n] * v2[n * cols + c]).sum();
                (y - x[k]).abs()
            })
            .fold(0.0, f64::max);
        assert!(err2 > 1e-4 && err2 < 0.05, "{err2}");
    }

    /// The same input gives the same bits.
    #[test]
    fn is_deterministic() {
        let x: Vec<f64> = (0..600).map(|k| ((k * 7919) % 113) as f64).collect();
        assert_eq!(truncated(&x, 30, 20, 4), truncated(&x, 30, 20, 4));
    }
}
