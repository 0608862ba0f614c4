//! One row per mode: the spectrum's conjugate pairs merged into their representative
//! with `Im λ ≥ 0`, real roots on rows of their own, repeated eigenvalues written in
//! pure blade harmonics ([`super::cluster`]), each row decomposed, classified and
//! named ([`super::participation`], [`super::name`]).

use super::cluster::canonicalize;
use super::layout::Layout;
use super::name::{classify, name, Harmonic, Motion};
use super::participation::{decompose, Participation};
use crate::linalg::Triplets;
use crate::model::Model;
use faer::c64;
use std::sync::Arc;

/// Which modes an engineer asked for: the first `count` (by |λ|) and/or every mode
/// up to `max_frequency_hz` (both: the modes that satisfy both). Neither: the first
/// [`DEFAULT_MODE_COUNT`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModeLimit {
    pub count: Option<usize>,
    pub max_frequency_hz: Option<f64>,
}

/// The number of modes shown when nothing else is asked for.
pub const DEFAULT_MODE_COUNT: usize = 20;

impl Default for ModeLimit {
    fn default() -> Self {
        Self {
            count: Some(DEFAULT_MODE_COUNT),
            max_frequency_hz: None,
        }
    }
}

impl ModeLimit {
    /// Whether the mode at row `index` with frequency `f` [Hz] is within the limit.
    pub fn admits(&self, index: usize, f: f64) -> bool {
        let by_count = match (self.count, self.max_frequency_hz) {
            (Some(c), _) => index < c,
            (None, Some(_)) => true,
            (None, None) => index < DEFAULT_MODE_COUNT,
        };
        by_count && self.max_frequency_hz.is_none_or(|fm| f <= fm)
    }

    /// A wider limit for tracking (modes move in and out of the window along a
    /// sweep): 1.5 × count + 4 and 1.3 × the frequency.
    pub fn widened(&self) -> ModeLimit {
        ModeLimit {
            count: self
                .count
                .map(|c| c + c / 2 + 4)
                .or(match self.max_frequency_hz {
                    None => Some(DEFAULT_MODE_COUNT + DEFAULT_MODE_COUNT / 2 + 4),
                    Some(_) => None,
                }),
            max_frequency_hz: self.max_frequency_hz.map(|f| 1.3 * f),
        }
    }
}

/// One mode (a row of the mode table).
#[derive(Clone, Debug)]
pub struct Mode {
    /// Row index (rows sorted by |λ|).
    pub index: usize,
    /// Eigenvalue λ [1/s], the representative with Im λ ≥ 0.
    pub lambda: c64,
    /// Positions in the solver's spectrum of the values merged into this row.
    pub spectrum_index: Vec<usize>,
    /// Backward error (relative residual) of the eigenpair on the full pencil.
    pub residual: f64,
    /// Estimated bound on |δλ| [1/s] (see [`accuracy_bound`]).
    pub accuracy: f64,
    /// A real root (|Im λ| within the accuracy bound).
    pub real: bool,
    /// One of the free rotation values (the 2·d smallest).
    pub free_rotation: bool,
    pub harmonic: Harmonic,
    pub motion: Motion,
    /// Frame shift s: seen from the ground at `|f + s·Ω/2π|`.
    pub shift: i32,
    /// 1-based order among the rows of the same harmonic and motion.
    pub order: usize,
    pub name: String,
    pub participation: Participation,
    /// Structural eigenvector, physical floating-frame coordinates, unit weighted norm
    /// (`Σ w_j |z_j|² = 1`, weights [`Layout::dof_weights`]) with the largest
    /// weighted component real and positive; empty where dropped
    /// ([`ModalSet::keep_vectors`]).
    pub vector: Vec<c64>,
}

impl Mode {
    /// Damped frequency Im λ / 2π [Hz] (0 for real roots).
    pub fn frequency_hz(&self) -> f64 {
        if self.real {
            0.0
        } else {
            self.lambda.im / (2.0 * std::f64::consts::PI)
        }
    }
    /// Ground-frame frequency `|f + s·Ω/2π|` [Hz] at rotor speed `speed` [rad/s].
    pub fn ground_frequency_hz(&self, speed: f64) -> f64 {
        (self.frequency_hz() + f64::from(self.shift) * speed.abs() / (2.0 * std::f64::consts::PI))
            .abs()
    }
    /// Frequency per revolution f / (Ω/2π); `None` at Ω = 0.
    pub fn per_rev(&self, speed: f64) -> Option<f64> {
        (speed != 0.0).then(|| 2.0 * std::f64::consts::PI * self.frequency_hz() / speed.abs())
    }
    /// Damping ratio −Re λ / |λ| as computed; `None` for λ = 0.
    pub fn damping_ratio(&self) -> Option<f64> {
        let m = self.lambda.norm();
        (m > 0.0).then(|| -self.lambda.re / m)
    }
    /// The bound on the damping ratio the accuracy allows, `accuracy / |λ|`.
    pub fn damping_bound(&self) -> Option<f64> {
        let m = self.lambda.norm();
        (m > 0.0).then(|| self.accuracy / m)
    }
    /// Whether the damping is resolved (|Re λ| above the accuracy bound).
    pub fn damping_resolved(&self) -> bool {
        self.lambda.re.abs() > self.accuracy
    }
}

/// The modes of one analysed point.
#[derive(Clone, Debug)]
pub struct ModalSet {
    pub modes: Vec<Mode>,
    /// Rotor speed Ω about X [rad/s] (0 for non-rotors).
    pub speed: f64,
    pub layout: Arc<Layout>,
    /// DOF weights of the inner product ([`Layout::dof_weights`]).
    pub weights: Arc<Vec<f64>>,
}

impl ModalSet {
    /// Drops the eigenvectors of rows outside `limit` (memory along sweeps).
    pub fn keep_vectors(&mut self, limit: &ModeLimit) {
        for m in &mut self.modes {
            if !limit.admits(m.index, m.frequency_hz()) {
                m.vector = vec![];
            }
        }
    }
}

/// The spectrum of one analysis, in physical floating-frame coordinates.
pub struct SpectrumInput<'a> {
    /// Eigenvalues sorted by |λ| (conjugate pairs both present where computed).
    pub eigenvalues: &'a [c64],
    /// Structural eigenvectors (physical floating-frame coordinates).
    pub vectors: &'a [Vec<c64>],
    /// Backward errors.
    pub residuals: &'a [f64],
    /// Accuracy bound |δλ| per eigenvalue [1/s].
    pub accuracy: &'a [f64],
    /// Number of free rotation values (2·d, the first ones).
    pub free_rotation: usize,
}

/// Normwise accuracy estimate of an eigenvalue from its backward error `η`:
/// `max(η, ε)·(‖A‖ + |λ|‖E‖)/‖E‖` [1/s]. It assumes a condition number `1/‖E‖`
/// (a well-conditioned eigenvalue of a well-scaled pencil) and is **not a bound**
/// on badly scaled models (issue 13: on the NREL 5-MW blade, where ‖A‖ is the
/// stiff EA, it claimed 2.3e-7·|λ| for a dense value 2.3e-5·|λ| off). Used only
/// where no condition-aware accuracy exists: the dense path brings its own
/// ([`crate::eigen::dense::Spectrum::accuracy`]), the Krylov–Schur path its
/// attainable accuracy, combined by max with this one.
pub fn accuracy_bound(residual: f64, lambda: c64, norm_a: f64, norm_e: f64) -> f64 {
    let ne = norm_e.max(f64::MIN_POSITIVE);
    residual.max(f64::EPSILON) * (norm_a + lambda.norm() * ne) / ne
}

/// Unit weighted norm, largest weighted component real positive.
fn normalize(v: &mut [c64], w: &[f64]) {
    let mut nw: f64 = v.iter().zip(w).map(|(x, w)| w * x.norm_sqr()).sum();
    let weighted = nw > 0.0;
    if !weighted {
        nw = v.iter().map(|x| x.norm_sqr()).sum();
    }
    if !(nw > 0.0) {
        return;
    }
    let key = |j: usize| {
        if weighted {
            w[j] * v[j].norm_sqr()
        } else {
            v[j].norm_sqr()
        }
    };
    let big = (0..v.len())
        .max_by(|&a, &b| key(a).total_cmp(&key(b)))
        .unwrap_or(0);
    let phase = if v[big].norm() > 0.0 {
        v[big].conj() / v[big].norm()
    } else {
        c64::new(1.0, 0.0)
    };
    let s = phase / nw.sqrt();
    v.iter_mut().for_each(|x| *x *= s);
}

/// A provisional row: merged values and the representative vector.
struct Row {
    lambda: c64,
    idx: Vec<usize>,
    residual: f64,
    accuracy: f64,
    real: bool,
    vector: Vec<c64>,
}

/// Merges conjugate pairs (rows in |λ| order).
fn merge_pairs(s: &SpectrumInput) -> Vec<Row> {
    let n = s.eigenvalues.len();
    let mut used = vec![false; n];
    let mut rows = vec![];
    for i in 0..n {
        if used[i] {
            continue;
        }
        used[i] = true;
        let l = s.eigenvalues[i];
        let acc = s.accuracy.get(i).copied().unwrap_or(0.0);
        let res = s.residuals.get(i).copied().unwrap_or(0.0);
        let vec_i = s.vectors.get(i).cloned().unwrap_or_default();
        let real = l.im.abs() <= acc.max(1e-14 * l.norm());
        let mut idx = vec![i];
        let mut row = Row {
            lambda: if real { c64::new(l.re, 0.0) } else { l },
            idx: vec![],
            residual: res,
            accuracy: acc,
            real,
            vector: vec_i,
        };
        if !real {
            let tol = (4.0 * acc).max(1e-9 * l.norm());
            let partner = (i + 1..n)
                .take_while(|&j| s.eigenvalues[j].norm() <= l.norm() + 2.0 * tol)
                .find(|&j| !used[j] && (s.eigenvalues[j] - l.conj()).norm() <= tol);
            if let Some(j) = partner {
                used[j] = true;
                idx.push(j);
                row.residual = row.residual.max(s.residuals.get(j).copied().unwrap_or(0.0));
                row.accuracy = row.accuracy.max(s.accuracy.get(j).copied().unwrap_or(0.0));
                if l.im < 0.0 {
                    row.lambda = s.eigenvalues[j];
                    row.vector = s.vectors.get(j).cloned().unwrap_or_default();
                }
            }
            if row.lambda.im < 0.0 {
                row.lambda = row.lambda.conj();
                row.vector.iter_mut().for_each(|x| *x = x.conj());
            }
        }
        row.idx = idx;
        rows.push(row);
    }
    rows
}

/// Groups of rows with the same eigenvalue (complex rows only): indices into `rows`.
fn clusters(rows: &[Row]) -> Vec<Vec<usize>> {
    let mut order: Vec<usize> = (0..rows.len()).filter(|&r| !rows[r].real).collect();
    order.sort_by(|&a, &b| rows[a].lambda.im.total_cmp(&rows[b].lambda.im));
    let mut out: Vec<Vec<usize>> = vec![];
    for r in order {
        let joins = out.last().and_then(|g| g.last()).is_some_and(|&p| {
            let (a, b) = (&rows[p], &rows[r]);
            // the tracking's cluster tolerance: a degenerate pair from Krylov–Schur can
            // be split by ~1e-6 relative (NREL 5-MW flap pair); the fit of
            // `canonicalize` decides whether the cluster is a rotor symmetry's
            let tol = (4.0 * a.accuracy.max(b.accuracy))
                .max(super::subspace::CLUSTER_REL * b.lambda.norm());
            (a.lambda - b.lambda).norm() <= tol
        });
        match (joins, out.last_mut()) {
            (true, Some(g)) => g.push(r),
            _ => out.push(vec![r]),
        }
    }
    out.retain(|g| g.len() > 1);
    out
}

/// The largest blade-harmonic share of a participation relative to the blades' share.
fn purity(p: &Participation) -> f64 {
    let parts = std::iter::once(p.collective)
        .chain(p.backward.iter().copied())
        .chain(p.forward.iter().copied())
        .chain(std::iter::once(p.differential));
    let (mut big, mut sum) = (0.0_f64, 0.0);
    for x in parts {
        big = big.max(x);
        sum += x;
    }
    if sum > 0.0 {
        big / sum
    } else {
        1.0
    }
}

/// The rows of a spectrum on `model` (`mass`: its mass matrix in physical
/// floating-frame coordinates; `blade_frames`: the linearization option).
pub fn modes(model: &Model, mass: &Triplets, blade_frames: bool, s: SpectrumInput) -> ModalSet {
    let layout = Layout::new(model, mass, blade_frames);
    let w = layout.dof_weights(mass);
    let mut rows = merge_pairs(&s);
    for r in &mut rows {
        if r.vector.len() == layout.n {
            normalize(&mut r.vector, &w);
        }
    }
    for g in clusters(&rows) {
        if g.iter().any(|&r| rows[r].vector.len() != layout.n) {
            continue;
        }
        let impure = g
            .iter()
            .any(|&r| purity(&decompose(&rows[r].vector, &layout).participation) < 0.99);
        if !impure {
            continue;
        }
        let mut vs: Vec<Vec<c64>> = g.iter().map(|&r| rows[r].vector.clone()).collect();
        if canonicalize(&layout, &w, &mut vs) {
            for (&r, mut v) in g.iter().zip(vs) {
                normalize(&mut v, &w);
                rows[r].vector = v;
            }
        }
    }
    let mut out: Vec<Mode> = rows
        .into_iter()
        .enumerate()
        .map(|(k, r)| {
            let free_rotation = r.idx.iter().any(|&i| i < s.free_rotation);
            let d = if r.vector.len() == layout.n {
                decompose(&r.vector, &layout)
            } else {
                Default::default()
            };
            let (harmonic, motion, shift) = classify(&d, free_rotation, r.real);
            Mode {
                index: k,
                lambda: r.lambda,
                spectrum_index: r.idx,
                residual: r.residual,
                accuracy: r.accuracy,
                real: r.real,
                free_rotation,
                harmonic,
                motion,
                shift,
                order: 0,
                name: String::new(),
                participation: d.participation,
                vector: r.vector,
            }
        })
        .collect();
    let mut seen: std::collections::HashMap<(Harmonic, Motion), usize> = Default::default();
    for m in &mut out {
        let c = seen.entry((m.harmonic, m.motion)).or_insert(0);
        *c += 1;
        m.order = *c;
        m.name = name(m.harmonic, m.motion, m.order);
    }
    ModalSet {
        modes: out,
        speed: layout.speed,
        layout: Arc::new(layout),
        weights: Arc::new(w),
    }
}
