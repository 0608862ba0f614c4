//! Independent references for coupled cantilever vibration: a shooting solution of
//! a linear ODE system `y' = f(x, ω, y)` on [0, L] (RK4), with the root state spanned
//! by `k` unknowns and `k` tip conditions; the natural frequencies are the sign
//! changes of the k×k boundary determinant, refined by bisection.
#![allow(dead_code)]

/// `dy/dx = f(x, ω, y)`.
pub type Rhs<'a> = &'a dyn Fn(f64, f64, &[f64]) -> Vec<f64>;

/// A linear boundary-value problem for the shooter.
pub struct Shooter<'a> {
    /// Number of states.
    pub states: usize,
    /// Root state of unknown `j` (the others zero).
    pub root: &'a dyn Fn(usize) -> Vec<f64>,
    /// Number of unknowns = number of tip conditions.
    pub unknowns: usize,
    /// `dy/dx` at `x` for frequency `omega`.
    pub rhs: Rhs<'a>,
    /// The tip conditions (zero at a natural frequency).
    pub tip: &'a dyn Fn(&[f64], f64) -> Vec<f64>,
    pub length: f64,
}

fn det(mut a: Vec<Vec<f64>>) -> f64 {
    let n = a.len();
    let mut d = 1.0;
    for c in 0..n {
        let p = (c..n)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap();
        if a[p][c] == 0.0 {
            return 0.0;
        }
        if p != c {
            a.swap(p, c);
            d = -d;
        }
        d *= a[c][c];
        let pivot = a[c].clone();
        for row in a.iter_mut().skip(c + 1) {
            let f = row[c] / pivot[c];
            for (x, p) in row.iter_mut().zip(&pivot).skip(c) {
                *x -= f * p;
            }
        }
    }
    d
}

impl Shooter<'_> {
    fn determinant(&self, omega: f64, steps: usize) -> f64 {
        let h = self.length / steps as f64;
        let mut cols = vec![];
        for j in 0..self.unknowns {
            let mut y = (self.root)(j);
            for i in 0..steps {
                let x = i as f64 * h;
                let add = |a: &[f64], b: &[f64], s: f64| -> Vec<f64> {
                    a.iter().zip(b).map(|(p, q)| p + s * q).collect()
                };
                let k1 = (self.rhs)(x, omega, &y);
                let k2 = (self.rhs)(x + 0.5 * h, omega, &add(&y, &k1, 0.5 * h));
                let k3 = (self.rhs)(x + 0.5 * h, omega, &add(&y, &k2, 0.5 * h));
                let k4 = (self.rhs)(x + h, omega, &add(&y, &k3, h));
                for s in 0..self.states {
                    y[s] += h / 6.0 * (k1[s] + 2.0 * k2[s] + 2.0 * k3[s] + k4[s]);
                }
            }
            let t = (self.tip)(&y, omega);
            let n = y.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-300);
            cols.push(t.into_iter().map(|v| v / n).collect::<Vec<f64>>());
        }
        let rows: Vec<Vec<f64>> = (0..self.unknowns)
            .map(|i| cols.iter().map(|c| c[i]).collect())
            .collect();
        det(rows)
    }

    /// The lowest `count` natural frequencies [rad/s], scanning in steps of `dw`.
    pub fn frequencies(&self, count: usize, dw: f64) -> Vec<f64> {
        let steps = 1000;
        let mut out = vec![];
        let mut w0 = 1e-3 * dw;
        let mut d0 = self.determinant(w0, steps);
        while out.len() < count {
            let w1 = w0 + dw;
            let d1 = self.determinant(w1, steps);
            if d0.signum() != d1.signum() {
                let (mut a, mut b, mut da) = (w0, w1, d0);
                for _ in 0..70 {
                    let m = 0.5 * (a + b);
                    let dm = self.determinant(m, steps);
                    if dm.signum() == da.signum() {
                        a = m;
                        da = dm;
                    } else {
                        b = m;
                    }
                }
                out.push(0.5 * (a + b));
            }
            w0 = w1;
            d0 = d1;
            assert!(w0 < 1e5 * dw, "no root found");
        }
        out
    }
}
