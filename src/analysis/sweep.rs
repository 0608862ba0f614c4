//! What a sweep asks of its analyses: λ² of the free rotation pair, the first sign
//! change of λ² located by root finding (the ≈290 rpm crossing of Fig. 6), and the
//! least-squares line of |Re λ| (the slope of Fig. 7).

use faer::c64;

/// λ² of a free-rotation pair (±λ): `−λ₁λ₂`, real up to round-off; > 0 for a real
/// pair, < 0 for an imaginary one.
pub fn lambda_squared(pair: &[c64; 2]) -> f64 {
    -(pair[0] * pair[1]).re
}

/// The free rotation pair of a list of free rotation values (the two of smallest
/// magnitude), ordered by Re λ + Im λ descending; `None` with fewer than two values.
pub fn pair(values: &[c64]) -> Option<[c64; 2]> {
    let mut p = [*values.first()?, *values.get(1)?];
    p.sort_by(|a, b| (a.re + a.im).total_cmp(&(b.re + b.im)).reverse());
    Some(p)
}

/// Refines the first + → − sign change of `f` on the grid `(xs, f)` to 0.01
/// (parameter units) by the Illinois variant of false position, evaluating `eval(x)`
/// (λ² at parameter value x) at the new points; `None` if `f` never changes sign
/// that way.
pub fn find_crossing<E>(
    xs: &[f64],
    f: &[f64],
    eval: &dyn Fn(f64) -> Result<f64, E>,
) -> Result<Option<f64>, E> {
    let Some(i) = (0..f.len().saturating_sub(1)).find(|&i| f[i] > 0.0 && f[i + 1] <= 0.0) else {
        return Ok(None);
    };
    let (mut a, mut b, mut fa, mut fb) = (xs[i], xs[i + 1], f[i], f[i + 1]);
    let mut side = 0;
    for _ in 0..60 {
        let c = (a * fb - b * fa) / (fb - fa);
        let fc = eval(c)?;
        if fc > 0.0 {
            a = c;
            fa = fc;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            b = c;
            fb = fc;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
        if (b - a).abs() < 0.01 || fc == 0.0 {
            return Ok(Some(c));
        }
    }
    Ok(Some(0.5 * (a + b)))
}

/// Least-squares line y = a + s x: returns (s, R²).
pub fn linear_fit(x: &[f64], y: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let syy: f64 = y.iter().map(|b| (b - my).powi(2)).sum();
    let s = sxy / sxx;
    let r2 = if syy > 0.0 {
        sxy * sxy / (sxx * syy)
    } else {
        1.0
    };
    (s, r2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_fit_recovers_a_line() {
        let x = [0.0, 1.0, 2.0, 3.0];
        let y = [1.0, 3.0, 5.0, 7.0];
        let (s, r2) = linear_fit(&x, &y);
        assert!((s - 2.0).abs() < 1e-14 && (r2 - 1.0).abs() < 1e-14);
    }

    #[test]
    fn lambda_squared_sign_tells_real_from_imaginary() {
        assert!(lambda_squared(&[c64::new(0.5, 0.0), c64::new(-0.5, 0.0)]) > 0.0);
        assert!(lambda_squared(&[c64::new(0.0, 0.5), c64::new(0.0, -0.5)]) < 0.0);
    }

    #[test]
    fn the_crossing_of_a_line_is_found_to_the_tolerance() {
        // λ² = 3 − x: the sign changes at x = 3 between the grid points 2 and 4
        let xs = [0.0, 2.0, 4.0, 6.0];
        let f: Vec<f64> = xs.iter().map(|x| 3.0 - x).collect();
        let eval = |x: f64| Ok::<f64, ()>(3.0 - x);
        let c = find_crossing(&xs, &f, &eval).unwrap().unwrap();
        assert!((c - 3.0).abs() < 0.01, "{c}");
        // a curve that stays real has none
        let g = [1.0, 0.5, 0.25, 0.1];
        assert_eq!(find_crossing(&xs, &g, &eval).unwrap(), None);
    }
}
