//! Eigenvalues of a small dense real matrix: balancing, reduction to upper
//! Hessenberg form by stabilised elimination, then the Francis double-shift
//! QR iteration (the classic EISPACK `balanc`/`elmhes`/`hqr` sequence).
//!
//! Used to compute the realised closed-loop poles from the Jacobian of the
//! whole 12-state loop.

use crate::complex::Complex;

/// Eigenvalues of the n×n matrix `a` (row-major), or None if the QR iteration
/// does not converge (30 iterations per eigenvalue) or the input is not finite.
pub fn eigenvalues(a: &[Vec<f64>]) -> Option<Vec<Complex>> {
    let n = a.len();
    if a.iter()
        .any(|r| r.len() != n || r.iter().any(|v| !v.is_finite()))
    {
        return None;
    }
    if n == 0 {
        return Some(Vec::new());
    }
    // 1-based copy, so the algorithm reads as it is usually written.
    let mut m = vec![vec![0.0; n + 1]; n + 1];
    for i in 0..n {
        for j in 0..n {
            m[i + 1][j + 1] = a[i][j];
        }
    }
    balance(&mut m, n);
    hessenberg(&mut m, n);
    for i in 1..=n {
        for j in 1..i.saturating_sub(1) {
            m[i][j] = 0.0;
        }
    }
    hqr(&mut m, n)
}

fn balance(a: &mut [Vec<f64>], n: usize) {
    const RADIX: f64 = 2.0;
    let sqrdx = RADIX * RADIX;
    let mut done = false;
    while !done {
        done = true;
        for i in 1..=n {
            let (mut r, mut c) = (0.0, 0.0);
            for j in 1..=n {
                if j != i {
                    c += a[j][i].abs();
                    r += a[i][j].abs();
                }
            }
            if c != 0.0 && r != 0.0 {
                let mut g = r / RADIX;
                let mut f = 1.0;
                let s = c + r;
                while c < g {
                    f *= RADIX;
                    c *= sqrdx;
                }
                g = r * RADIX;
                while c > g {
                    f /= RADIX;
                    c /= sqrdx;
                }
                if (c + r) / f < 0.95 * s {
                    done = false;
                    let g = 1.0 / f;
                    for j in 1..=n {
                        a[i][j] *= g;
                    }
                    for j in 1..=n {
                        a[j][i] *= f;
                    }
                }
            }
        }
    }
}

fn hessenberg(a: &mut [Vec<f64>], n: usize) {
    for m in 2..n {
        let mut x = 0.0;
        let mut i = m;
        for j in m..=n {
            if a[j][m - 1].abs() > f64::abs(x) {
                x = a[j][m - 1];
                i = j;
            }
        }
        if i != m {
            for j in (m - 1)..=n {
                let t = a[i][j];
                a[i][j] = a[m][j];
                a[m][j] = t;
            }
            for row in a.iter_mut().take(n + 1).skip(1) {
                row.swap(i, m);
            }
        }
        if x != 0.0 {
            for i in (m + 1)..=n {
                let mut y = a[i][m - 1];
                if y != 0.0 {
                    y /= x;
                    a[i][m - 1] = y;
                    for j in m..=n {
                        a[i][j] -= y * a[m][j];
                    }
                    for j in 1..=n {
                        a[j][m] += y * a[j][i];
                    }
                }
            }
        }
    }
}

fn sign(a: f64, b: f64) -> f64 {
    if b >= 0.0 { a.abs() } else { -a.abs() }
}

// p, q, r carry values between the shift search and the bulge chase; the
// compiler cannot see that every path assigns them before reading.
#[allow(clippy::many_single_char_names, unused_assignments)]
fn hqr(a: &mut [Vec<f64>], n: usize) -> Option<Vec<Complex>> {
    let mut wr = vec![0.0; n + 1];
    let mut wi = vec![0.0; n + 1];
    let mut anorm = 0.0;
    for i in 1..=n {
        for j in i.saturating_sub(1).max(1)..=n {
            anorm += a[i][j].abs();
        }
    }
    let mut nn = n as isize;
    let mut t = 0.0;
    let (mut p, mut q, mut r, mut s, mut w, mut x, mut y, mut z);
    p = 0.0;
    q = 0.0;
    r = 0.0;
    while nn >= 1 {
        let mut its = 0;
        loop {
            let nu = nn as usize;
            let mut l = nu;
            while l >= 2 {
                s = a[l - 1][l - 1].abs() + a[l][l].abs();
                if s == 0.0 {
                    s = anorm;
                }
                if a[l][l - 1].abs() + s == s {
                    a[l][l - 1] = 0.0;
                    break;
                }
                l -= 1;
            }
            x = a[nu][nu];
            if l == nu {
                wr[nu] = x + t;
                wi[nu] = 0.0;
                nn -= 1;
            } else {
                y = a[nu - 1][nu - 1];
                w = a[nu][nu - 1] * a[nu - 1][nu];
                if l == nu - 1 {
                    p = 0.5 * (y - x);
                    q = p * p + w;
                    z = q.abs().sqrt();
                    x += t;
                    if q >= 0.0 {
                        z = p + sign(z, p);
                        wr[nu - 1] = x + z;
                        wr[nu] = x + z;
                        if z != 0.0 {
                            wr[nu] = x - w / z;
                        }
                        wi[nu - 1] = 0.0;
                        wi[nu] = 0.0;
                    } else {
                        wr[nu - 1] = x + p;
                        wr[nu] = x + p;
                        wi[nu - 1] = -z;
                        wi[nu] = z;
                    }
                    nn -= 2;
                } else {
                    if its == 30 {
                        return None;
                    }
                    if its == 10 || its == 20 {
                        t += x;
                        for i in 1..=nu {
                            a[i][i] -= x;
                        }
                        s = a[nu][nu - 1].abs() + a[nu - 1][nu - 2].abs();
                        x = 0.75 * s;
                        y = x;
                        w = -0.4375 * s * s;
                    }
                    its += 1;
                    let mut m = nu - 2;
                    loop {
                        z = a[m][m];
                        r = x - z;
                        s = y - z;
                        p = (r * s - w) / a[m + 1][m] + a[m][m + 1];
                        q = a[m + 1][m + 1] - z - r - s;
                        r = a[m + 2][m + 1];
                        s = p.abs() + q.abs() + r.abs();
                        p /= s;
                        q /= s;
                        r /= s;
                        if m == l {
                            break;
                        }
                        let u = a[m][m - 1].abs() * (q.abs() + r.abs());
                        let v = p.abs() * (a[m - 1][m - 1].abs() + z.abs() + a[m + 1][m + 1].abs());
                        if u + v == v {
                            break;
                        }
                        m -= 1;
                    }
                    for i in (m + 2)..=nu {
                        a[i][i - 2] = 0.0;
                        if i != m + 2 {
                            a[i][i - 3] = 0.0;
                        }
                    }
                    let mut k = m;
                    while k < nu {
                        if k != m {
                            p = a[k][k - 1];
                            q = a[k + 1][k - 1];
                            r = 0.0;
                            if k != nu - 1 {
                                r = a[k + 2][k - 1];
                            }
                            x = p.abs() + q.abs() + r.abs();
                            if x != 0.0 {
                                p /= x;
                                q /= x;
                                r /= x;
                            }
                        }
                        s = sign((p * p + q * q + r * r).sqrt(), p);
                        if s != 0.0 {
                            if k == m {
                                if l != m {
                                    a[k][k - 1] = -a[k][k - 1];
                                }
                            } else {
                                a[k][k - 1] = -s * x;
                            }
                            p += s;
                            x = p / s;
                            y = q / s;
                            z = r / s;
                            q /= p;
                            r /= p;
                            for j in k..=nu {
                                p = a[k][j] + q * a[k + 1][j];
                                if k != nu - 1 {
                                    p += r * a[k + 2][j];
                                    a[k + 2][j] -= p * z;
                                }
                                a[k + 1][j] -= p * y;
                                a[k][j] -= p * x;
                            }
                            let mmin = nu.min(k + 3);
                            for i in l..=mmin {
                                p = x * a[i][k] + y * a[i][k + 1];
                                if k != nu - 1 {
                                    p += z * a[i][k + 2];
                                    a[i][k + 2] -= p * r;
                                }
                                a[i][k + 1] -= p * q;
                                a[i][k] -= p;
                            }
                        }
                        k += 1;
                    }
                }
            }
            if nn < 1 || (l as isize) >= nn - 1 {
                break;
            }
        }
    }
    let mut out: Vec<Complex> = (1..=n).map(|i| Complex::new(wr[i], wi[i])).collect();
    out.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn has(ev: &[Complex], z: Complex, tol: f64) -> bool {
        ev.iter().any(|e| (*e - z).abs() < tol)
    }

    #[test]
    fn companion_matrix_of_a_cubic() {
        // λ³ + 4.9λ² + 11.88λ + 4.84: roots −0.5, −2.2 ± 2.2j.
        let a = vec![
            vec![0.0, 1.0, 0.0],
            vec![0.0, 0.0, 1.0],
            vec![-4.84, -11.88, -4.9],
        ];
        let ev = eigenvalues(&a).expect("converges");
        assert_eq!(ev.len(), 3);
        for z in [
            Complex::new(-0.5, 0.0),
            Complex::new(-2.2, 2.2),
            Complex::new(-2.2, -2.2),
        ] {
            assert!(has(&ev, z, 1e-9), "{z} not in {ev:?}");
        }
    }

    #[test]
    fn similarity_transformed_block_matrix() {
        // T·D·T⁻¹ with D = diag(rotation block (−1 ± 3j), −2, 5, −7): a dense matrix
        // with known eigenvalues.
        let d = [
            [-1.0, 3.0, 0.0, 0.0, 0.0],
            [-3.0, -1.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, -2.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 5.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, -7.0],
        ];
        // T = I + L (unit lower triangular) has an easy inverse by forward substitution;
        // use T = I + N with N strictly lower, N² ≠ 0; T⁻¹ = I − N + N² − N³ + N⁴.
        let n = 5;
        let mut nm = vec![vec![0.0; n]; n];
        for i in 0..n {
            for j in 0..i {
                nm[i][j] = 0.3 * (i + 2 * j + 1) as f64;
            }
        }
        let mul = |a: &Vec<Vec<f64>>, b: &Vec<Vec<f64>>| {
            let mut c = vec![vec![0.0; n]; n];
            for i in 0..n {
                for k in 0..n {
                    for j in 0..n {
                        c[i][j] += a[i][k] * b[k][j];
                    }
                }
            }
            c
        };
        let id: Vec<Vec<f64>> = (0..n)
            .map(|i| (0..n).map(|j| f64::from(i == j)).collect())
            .collect();
        let add = |a: &Vec<Vec<f64>>, b: &Vec<Vec<f64>>, s: f64| {
            (0..n)
                .map(|i| (0..n).map(|j| a[i][j] + s * b[i][j]).collect())
                .collect::<Vec<Vec<f64>>>()
        };
        let t = add(&id, &nm, 1.0);
        let n2 = mul(&nm, &nm);
        let n3 = mul(&n2, &nm);
        let n4 = mul(&n3, &nm);
        let tinv = add(
            &add(&add(&add(&id, &nm, -1.0), &n2, 1.0), &n3, -1.0),
            &n4,
            1.0,
        );
        let dm: Vec<Vec<f64>> = d.iter().map(|r| r.to_vec()).collect();
        let a = mul(&mul(&t, &dm), &tinv);
        let ev = eigenvalues(&a).expect("converges");
        for z in [
            Complex::new(-1.0, 3.0),
            Complex::new(-1.0, -3.0),
            Complex::new(-2.0, 0.0),
            Complex::new(5.0, 0.0),
            Complex::new(-7.0, 0.0),
        ] {
            assert!(has(&ev, z, 1e-8), "{z} not in {ev:?}");
        }
    }

    #[test]
    fn non_finite_input_is_refused() {
        assert!(eigenvalues(&[vec![f64::NAN]]).is_none());
    }
}
