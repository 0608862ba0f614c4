//! Parameter sweeps of the free rotation mode (paper Figs. 6–7): rotor speed or
//! follower-force amplitude, each point with its own quasi-static operating point,
//! run in parallel with results in a deterministic order.
//!
//! The speed sweep also locates the speed where the free-rotation pair crosses zero
//! (real → imaginary) by root finding on λ² (Illinois false position between the grid
//! points that bracket the sign change), and the force sweep fits |Re λ| against the
//! amplitude (least squares, R²).

use super::RunError;
use crate::analysis::{analyze, analyze_at, AnalysisOptions};
use crate::linearize::Formulation;
use crate::model::beam_euler::KgLength;
use crate::operating_point::solve;
use crate::results::Complex2;
use crate::study::build::build_model;
use crate::study::description::{include_of, ModelSpec, StudyError, Term};
use faer::c64;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// The swept parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SweepParameter {
    /// Rotor speed about X [rpm].
    RotorSpeedRpm,
    /// Fraction of the study's external loads [−].
    ForceFraction,
}

/// One curve of a sweep: the paper-faithful formulation with K_g on either length,
/// or the consistent formulation at a relative equilibrium.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SweepVariant {
    /// The paper's split, K_g on the unstretched length L₀ (the paper's choice).
    Reference,
    /// The paper's split, K_g on the current chord length.
    Current,
    /// The consistent formulation (exact beam tangent, K_f), loads' driving torque
    /// balanced by a hub torque: the physical free rotation pair.
    Consistent,
}

impl SweepVariant {
    /// The analysis options of this curve on top of `base`.
    pub fn options(self, base: &AnalysisOptions) -> AnalysisOptions {
        let mut o = *base;
        match self {
            Self::Reference => o.linearize.kg_length = KgLength::Reference,
            Self::Current => o.linearize.kg_length = KgLength::Current,
            Self::Consistent => {
                o.linearize.formulation = Formulation::Consistent;
                o.balance_hub_torque = true;
            }
        }
        o
    }
}

/// A published point to overlay: parameter value and eigenvalue.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperPoint {
    pub label: String,
    pub parameter: f64,
    pub re: f64,
    pub im: f64,
}

/// A sweep study file (`studies/figure*.toml`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    pub title: String,
    pub figure: u32,
    #[serde(default)]
    pub description: String,
    pub parameter: SweepParameter,
    /// `[first, last]` value of the parameter.
    pub range: [f64; 2],
    /// Number of points (≥ 2).
    pub count: usize,
    pub include: Vec<Term>,
    /// The curves to sweep ("reference", "current", "consistent").
    pub variants: Vec<SweepVariant>,
    #[serde(default)]
    pub find_crossing: bool,
    #[serde(default)]
    pub fit_real_part: bool,
    pub model: ModelSpec,
    #[serde(default)]
    pub paper: Vec<PaperPoint>,
}

/// A sweep's result for one variant (the `results.json` `sweeps` entry).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepResult {
    pub figure: u32,
    pub parameter: SweepParameter,
    /// The curve: "reference" (the paper's), "current" or "consistent".
    pub variant: SweepVariant,
    pub values: Vec<f64>,
    /// The free-rotation pair at each value, ordered (Re, Im) descending-first.
    pub eigenvalues: Vec<[Complex2; 2]>,
    /// Speed [rpm] where λ² changes sign from + (real pair) to − (imaginary pair).
    pub crossing: Option<f64>,
    /// Least-squares slope [1/s per unit fraction] and R² of |Re λ| against the parameter.
    pub slope: Option<f64>,
    pub r_squared: Option<f64>,
}

impl SweepSpec {
    pub fn parse(text: &str, path: &str) -> Result<Self, StudyError> {
        let s: SweepSpec = toml::from_str(text).map_err(|e| StudyError::Parse {
            path: path.into(),
            message: e.to_string(),
        })?;
        let bad = |f: &str, r: String| {
            Err(StudyError::Invalid {
                field: f.into(),
                rule: r,
            })
        };
        if s.count < 2 {
            return bad(
                "count",
                format!("a sweep needs at least 2 points, got {}", s.count),
            );
        }
        if !(s.range[0].is_finite() && s.range[1].is_finite()) || s.range[1] <= s.range[0] {
            return bad(
                "range",
                format!("range must be finite with first < last, got {:?}", s.range),
            );
        }
        if s.variants.is_empty() {
            return bad(
                "variants",
                "give at least one of \"reference\", \"current\", \"consistent\"".into(),
            );
        }
        if !matches!(s.model, ModelSpec::Rotor(_)) {
            return bad("model.kind", "sweeps need a rotor model".into());
        }
        Ok(s)
    }

    /// The parameter values of the grid.
    pub fn values(&self) -> Vec<f64> {
        let [a, b] = self.range;
        (0..self.count)
            .map(|i| a + (b - a) * i as f64 / (self.count - 1) as f64)
            .collect()
    }

    /// The model at parameter value `x`.
    pub fn model_at(&self, x: f64) -> Result<crate::model::Model, RunError> {
        let mut spec = self.model.clone();
        if let ModelSpec::Rotor(r) = &mut spec {
            match self.parameter {
                SweepParameter::RotorSpeedRpm => {
                    r.speed = None;
                    r.speed_rpm = Some(x);
                }
                SweepParameter::ForceFraction => match &mut r.loads {
                    crate::study::description::LoadSpec::Follower { fraction, .. }
                    | crate::study::description::LoadSpec::ConstantDirection { fraction, .. } => {
                        *fraction = x
                    }
                    crate::study::description::LoadSpec::None => {}
                },
            }
        }
        Ok(build_model(&spec)?)
    }

    /// The free-rotation pair at parameter `x` for each variant (one operating point).
    pub fn point(&self, x: f64, opts: &AnalysisOptions) -> Result<Vec<[c64; 2]>, RunError> {
        let model = self.model_at(x)?;
        let op = solve(&model, &opts.newton).map_err(crate::analysis::AnalysisError::from)?;
        let inc = include_of(&self.include);
        self.variants
            .iter()
            .map(|v| {
                let mut o = v.options(opts);
                o.free_rotation_only = true;
                // the shared operating point serves the paper-faithful curves; a
                // curve with its own force model or a balancing torque solves its own
                let a = if o.balance_hub_torque || o.linearize.formulation != Formulation::Paper {
                    analyze(&model, &inc, &o)?
                } else {
                    analyze_at(&model, op.clone(), &inc, &o)?
                };
                let mut pair = [a.free_rotation[0], a.free_rotation[1]];
                pair.sort_by(|p, q| (p.re + p.im).total_cmp(&(q.re + q.im)).reverse());
                Ok(pair)
            })
            .collect()
    }
}

/// λ² of a free-rotation pair (±λ): `−λ₁λ₂`, real up to round-off.
pub fn lambda_squared(pair: &[c64; 2]) -> f64 {
    -(pair[0] * pair[1]).re
}

/// Runs a sweep (points in parallel, deterministic order), then crossing and fit.
pub fn run_sweep(spec: &SweepSpec, opts: &AnalysisOptions) -> Result<Vec<SweepResult>, RunError> {
    let xs = spec.values();
    let done = AtomicUsize::new(0);
    let t0 = Instant::now();
    let pts: Vec<Result<Vec<[c64; 2]>, RunError>> = xs
        .par_iter()
        .map(|&x| {
            let r = spec.point(x, opts);
            let k = done.fetch_add(1, Ordering::Relaxed) + 1;
            if t0.elapsed().as_secs_f64() > 1.0 && (k.is_multiple_of(10) || k == xs.len()) {
                eprint!("\rsweep figure {}: {k}/{} points", spec.figure, xs.len());
                if k == xs.len() {
                    eprintln!();
                }
            }
            r
        })
        .collect();
    let pts: Vec<Vec<[c64; 2]>> = pts.into_iter().collect::<Result<_, _>>()?;
    let mut out = vec![];
    for (vi, v) in spec.variants.iter().enumerate() {
        let pairs: Vec<[c64; 2]> = pts.iter().map(|p| p[vi]).collect();
        let crossing = if spec.find_crossing && *v != SweepVariant::Consistent {
            find_crossing(spec, vi, &xs, &pairs, opts)?
        } else {
            None
        };
        let (slope, r2) = if spec.fit_real_part {
            let ys: Vec<f64> = pairs
                .iter()
                .map(|p| p[0].re.abs().max(p[1].re.abs()))
                .collect();
            let (s, r) = linear_fit(&xs, &ys);
            (Some(s), Some(r))
        } else {
            (None, None)
        };
        out.push(SweepResult {
            figure: spec.figure,
            parameter: spec.parameter,
            variant: *v,
            values: xs.clone(),
            eigenvalues: pairs
                .iter()
                .map(|p| [Complex2::from(&p[0]), Complex2::from(&p[1])])
                .collect(),
            crossing,
            slope,
            r_squared: r2,
        });
    }
    Ok(out)
}

/// Refines the first + → − sign change of λ² on the grid to 0.01 (parameter units)
/// by the Illinois variant of false position; `None` if λ² never changes sign.
pub fn find_crossing(
    spec: &SweepSpec,
    variant: usize,
    xs: &[f64],
    pairs: &[[c64; 2]],
    opts: &AnalysisOptions,
) -> Result<Option<f64>, RunError> {
    let f: Vec<f64> = pairs.iter().map(lambda_squared).collect();
    let Some(i) = (0..f.len() - 1).find(|&i| f[i] > 0.0 && f[i + 1] <= 0.0) else {
        return Ok(None);
    };
    let eval =
        |x: f64| -> Result<f64, RunError> { Ok(lambda_squared(&spec.point(x, opts)?[variant])) };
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
}
