//! Mode tracking along a sweep: which mode at one point is which at the next.
//!
//! Between consecutive points a and b the modes are compared by the weighted modal
//! assurance criterion ([`mac`]) and assigned one to one by the Hungarian algorithm
//! ([`super::assign`]) on the cost `1 − MAC`. Each assigned pair gets a
//! **confidence**: its MAC minus the best MAC either of its two modes has with any
//! other candidate (the margin by which the assignment beats the nearest
//! alternative; 1 for two orthogonal families, 0 when two candidates fit equally).
//! When a step is uncertain — an assigned MAC below [`TrackParams::refine_mac`] or a
//! confidence below [`TrackParams::refine_confidence`] — the interval is bisected:
//! the analysis runs at the midpoint (the `refine` callback) and the modes are
//! tracked a → mid → b, recursively up to [`TrackParams::max_depth`] levels. A step
//! whose assignment makes two lines swap their frequency order is refined too when
//! either link's MAC is below [`TrackParams::crossing_mac`]: an exact crossing of
//! modes that do not couple keeps MAC ≈ 1 and is accepted as it is, while a coarse
//! step over a veering links each mode to the *other* branch with a high but not
//! perfect MAC (the shapes have exchanged) and is resolved by bisection. Mode
//! shapes change continuously with the parameter, so a fine enough step follows
//! every eigenvalue branch: through a crossing of modes that do not couple (their
//! MAC stays ≈ 0) the lines cross; through a veering (coupled modes exchange their
//! shapes over a short interval) each line stays on its own branch and its point
//! names record the change of character. A pair with MAC below
//! [`TrackParams::accept_mac`] even after refinement is not linked: the line ends
//! and a new one starts. A mode reported for a step is the weakest link: the smallest
//! MAC and confidence over the sub-steps.
//!
//! Modes with (nearly) the same eigenvalue form clusters whose basis the solver
//! chooses freely (an isotropic rotor's backward / forward pair in the rotating
//! frame, a locked hub's N-fold modes): they are compared per subspace
//! ([`super::subspace`]), the vector MAC only orders the pairing inside a cluster, a
//! link's confidence is taken against rivals outside its cluster and members of one
//! cluster never count as a suspicious crossing.

use super::assign::assign;
use super::modes::ModalSet;
use super::subspace::{clusters, mac_matrices};
use faer::c64;

/// The weighted MAC `|aᴴWb|² / ((aᴴWa)(bᴴWb))` ∈ [0, 1] (0 if either vector is
/// empty or null).
pub fn mac(a: &[c64], b: &[c64], w: &[f64]) -> f64 {
    if a.len() != b.len() || a.is_empty() {
        return 0.0;
    }
    let (mut ab, mut aa, mut bb) = (c64::new(0.0, 0.0), 0.0, 0.0);
    for ((x, y), wj) in a.iter().zip(b).zip(w) {
        ab += x.conj() * y * *wj;
        aa += wj * x.norm_sqr();
        bb += wj * y.norm_sqr();
    }
    if aa > 0.0 && bb > 0.0 {
        (ab.norm_sqr() / (aa * bb)).min(1.0)
    } else {
        0.0
    }
}

/// Tracking thresholds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackParams {
    /// Refine a step whose smallest assigned MAC is below this.
    pub refine_mac: f64,
    /// Refine a step whose smallest confidence is below this.
    pub refine_confidence: f64,
    /// Link two modes only with a MAC of at least this.
    pub accept_mac: f64,
    /// Refine a step in which two assigned lines swap their frequency order and
    /// one of the two links has a MAC below this (a possible veering).
    pub crossing_mac: f64,
    /// Bisection levels per step (2^depth sub-steps at most).
    pub max_depth: usize,
    /// Midpoints analysed per sweep step on average at most (the budget of a
    /// sweep: this × its steps; a bound on the cost where some link stays
    /// uncertain at every depth, e.g. near-degenerate modes).
    pub refinements_per_step: usize,
}

impl Default for TrackParams {
    fn default() -> Self {
        Self {
            refine_mac: 0.8,
            refine_confidence: 0.3,
            accept_mac: 0.5,
            crossing_mac: 0.98,
            max_depth: 4,
            refinements_per_step: 4,
        }
    }
}

/// One point of a tracked line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinePoint {
    /// Row of the mode in that point's [`ModalSet`].
    pub mode: usize,
    /// MAC with the line's mode at the previous point (the smallest over the
    /// refinement sub-steps); `None` at the line's first point.
    pub mac: Option<f64>,
    /// Confidence of that link (module docs); `None` at the first point.
    pub confidence: Option<f64>,
}

/// A tracked mode: its point at each sweep point (`None` where it is not present).
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    pub points: Vec<Option<LinePoint>>,
}

/// The result of tracking a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Tracking {
    pub lines: Vec<Line>,
    /// Midpoints analysed to resolve uncertain steps.
    pub refinements: usize,
}

/// A link from a mode at one point to the next: `(row at b, mac, confidence)`.
type Link = Option<(usize, f64, f64)>;

/// Weight of the vector-by-vector MAC in the assignment cost, `1 − MAC_sub +
/// TIE_BREAK · (1 − MAC_raw)`: small, so that it only orders the pairings inside a
/// cluster (where the subspace MAC ties), never overrides the subspace MAC.
const TIE_BREAK: f64 = 1e-3;

/// A link MAC at or above this is not refined for a low confidence alone (measured:
/// the 4-bladed example's hub-coupled collective edge mode links with MAC
/// 1 − 1e-10 and confidence 0.07 at every step; bisection spent the sweep's whole
/// budget on it without changing either).
const SURE_MAC: f64 = 0.9999;

/// The assignment of `rows` (modes of `a`) to `cand` (modes of `b`) on the
/// subspace MAC ([`super::subspace`]); the confidence of a link is its MAC minus the
/// best MAC of either mode with a candidate *outside* the other's cluster (members
/// of one cluster are interchangeable, not rivals).
fn assign_step(a: &ModalSet, rows: &[usize], b: &ModalSet, cand: &[usize]) -> Vec<Link> {
    let ca = clusters(a, rows);
    let cb = clusters(b, cand);
    let (raw, m) = mac_matrices(a, rows, &ca, b, cand, &cb);
    let cost: Vec<Vec<f64>> = m
        .iter()
        .zip(&raw)
        .map(|(row, r)| {
            row.iter()
                .zip(r)
                .map(|(x, y)| 1.0 - x + TIE_BREAK * (1.0 - y))
                .collect()
        })
        .collect();
    let pick = assign(&cost);
    pick.iter()
        .enumerate()
        .map(|(i, j)| {
            let j = (*j)?;
            let v = m[i][j];
            let other_row = (0..cand.len())
                .filter(|&k| cb[k] != cb[j])
                .map(|k| m[i][k])
                .fold(0.0, f64::max);
            let other_col = (0..rows.len())
                .filter(|&k| ca[k] != ca[i])
                .map(|k| m[k][j])
                .fold(0.0, f64::max);
            Some((cand[j], v, (v - other_row.max(other_col)).max(0.0)))
        })
        .collect()
}

/// Whether the links of `rows` (modes of `a`) to `b` make two lines swap their
/// frequency order with a link MAC below `crossing_mac`.
fn suspicious_crossing(
    a: &ModalSet,
    rows: &[usize],
    b: &ModalSet,
    links: &[Link],
    crossing_mac: f64,
) -> bool {
    let linked: Vec<(usize, usize, f64)> = rows
        .iter()
        .zip(links)
        .filter_map(|(&r, l)| {
            let (c, m, _) = (*l)?;
            Some((r, c, m))
        })
        .collect();
    // members of one cluster (at either end) have no order to swap
    let ra: Vec<usize> = linked.iter().map(|x| x.0).collect();
    let rb: Vec<usize> = linked.iter().map(|x| x.1).collect();
    let (ca, cb) = (clusters(a, &ra), clusters(b, &rb));
    let ends: Vec<(f64, f64, f64, usize, usize)> = linked
        .iter()
        .enumerate()
        .map(|(k, &(r, c, m))| (a.modes[r].lambda.im, b.modes[c].lambda.im, m, ca[k], cb[k]))
        .collect();
    let apart = |p: f64, q: f64| (p - q).abs() > 1e-9 * p.abs().max(q.abs());
    ends.iter().enumerate().any(|(i, x)| {
        ends[i + 1..].iter().any(|y| {
            (x.0 - y.0) * (x.1 - y.1) < 0.0
                && x.3 != y.3
                && x.4 != y.4
                && apart(x.0, y.0)
                && apart(x.1, y.1)
                && x.2.min(y.2) < crossing_mac
        })
    })
}

/// What a tracking run needs at every step.
struct Ctx<'a> {
    candidates: &'a dyn Fn(&ModalSet) -> Vec<usize>,
    watched: &'a dyn Fn(&ModalSet, usize) -> bool,
    refine: &'a mut dyn FnMut(f64, f64) -> Option<ModalSet>,
    params: &'a TrackParams,
    refinements: usize,
    /// Most midpoints of the whole sweep.
    budget: usize,
}

impl Ctx<'_> {
    /// Tracks `rows` of `a` to the candidates of `b`, bisecting uncertain steps.
    fn link(&mut self, a: &ModalSet, rows: &[usize], b: &ModalSet, depth: usize) -> Vec<Link> {
        let p = *self.params;
        let direct = assign_step(a, rows, b, &(self.candidates)(b));
        // only links of watched modes (at either end) are worth a midpoint
        let watched = |k: usize| {
            (self.watched)(a, rows[k]) || direct[k].is_some_and(|l| (self.watched)(b, l.0))
        };
        let keep: Vec<usize> = (0..rows.len()).filter(|&k| watched(k)).collect();
        let w_rows: Vec<usize> = keep.iter().map(|&k| rows[k]).collect();
        let w_links: Vec<Link> = keep.iter().map(|&k| direct[k]).collect();
        // a near-perfect MAC is not made surer by a midpoint: a low confidence there
        // is a rival that stays similar (e.g. two hub-coupled modes), not a doubt
        let uncertain = w_links
            .iter()
            .flatten()
            .any(|&(_, m, c)| m < p.refine_mac || (c < p.refine_confidence && m < SURE_MAC))
            || suspicious_crossing(a, &w_rows, b, &w_links, p.crossing_mac);
        if !(uncertain && depth < p.max_depth && self.refinements < self.budget) {
            return direct;
        }
        let Some(mid) = (self.refine)(a.speed, b.speed) else {
            return direct;
        };
        self.refinements += 1;
        let first = self.link(a, rows, &mid, depth + 1);
        let carried: Vec<usize> = first.iter().flatten().map(|l| l.0).collect();
        let second = self.link(&mid, &carried, b, depth + 1);
        let mut k = 0;
        first
            .iter()
            .map(|l| {
                let (_, m1, c1) = (*l)?;
                let s = second[k];
                k += 1;
                let (row, m2, c2) = s?;
                Some((row, m1.min(m2), c1.min(c2)))
            })
            .collect()
    }
}

/// Tracks the modes of a sweep's points (in sweep order). `candidates(set)`: the
/// rows of a point that are tracked (with vectors); `refine(x_a, x_b)`: the modes at
/// the midpoint of two points' speeds, or `None` (no refinement).
pub fn track(
    points: &[&ModalSet],
    candidates: &dyn Fn(&ModalSet) -> Vec<usize>,
    refine: &mut dyn FnMut(f64, f64) -> Option<ModalSet>,
    params: &TrackParams,
) -> Tracking {
    track_watched(points, candidates, &|_, _| true, refine, params)
}

/// [`track`] refining only uncertain links of *watched* modes: `watched(set, row)`
/// (e.g. the modes shown; the wider set of candidates is tracked only to catch the
/// modes that enter the shown window). A mode that leaves the candidates (beyond
/// the tracked window) ends its line without costing midpoints.
pub fn track_watched(
    points: &[&ModalSet],
    candidates: &dyn Fn(&ModalSet) -> Vec<usize>,
    watched: &dyn Fn(&ModalSet, usize) -> bool,
    refine: &mut dyn FnMut(f64, f64) -> Option<ModalSet>,
    params: &TrackParams,
) -> Tracking {
    let np = points.len();
    let mut lines: Vec<Line> = vec![];
    let mut active: Vec<usize> = vec![]; // lines present at the previous point
    let mut ctx = Ctx {
        candidates,
        watched,
        refine,
        params,
        refinements: 0,
        budget: params.refinements_per_step * np.saturating_sub(1),
    };
    for (k, set) in points.iter().enumerate() {
        let cand = candidates(set);
        let mut taken = vec![false; set.modes.len()];
        if k > 0 && !active.is_empty() {
            let prev = points[k - 1];
            let rows: Vec<usize> = active
                .iter()
                .map(|&l| lines[l].points[k - 1].expect("active").mode)
                .collect();
            let links = ctx.link(prev, &rows, set, 0);
            let mut next = vec![];
            for (&l, lk) in active.iter().zip(links) {
                if let Some((row, m, c)) = lk {
                    if m >= params.accept_mac && !taken[row] {
                        taken[row] = true;
                        lines[l].points[k] = Some(LinePoint {
                            mode: row,
                            mac: Some(m),
                            confidence: Some(c),
                        });
                        next.push(l);
                    }
                }
            }
            active = next;
        }
        for &row in &cand {
            if !taken[row] {
                let mut pts = vec![None; np];
                pts[k] = Some(LinePoint {
                    mode: row,
                    mac: None,
                    confidence: None,
                });
                lines.push(Line { points: pts });
                active.push(lines.len() - 1);
            }
        }
    }
    Tracking {
        lines,
        refinements: ctx.refinements,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modal::layout::Layout;
    use crate::modal::modes::Mode;
    use crate::modal::name::{Harmonic, Motion};
    use std::sync::Arc;

    /// The modes of the 2-DOF family `K(x) = [[1 + 2x, c], [c, 3 − 2x]]`, `M = I`:
    /// the uncoupled frequencies cross at x = ½; with coupling `c` the branches
    /// veer (the lower one keeps below, its shape turns from e₁ to e₂ over
    /// |Δx| ≈ c). `speed` carries x.
    fn family(x: f64, c: f64) -> ModalSet {
        let (k1, k2) = (1.0 + 2.0 * x, 3.0 - 2.0 * x);
        let (m, d) = (0.5 * (k1 + k2), (0.25 * (k1 - k2).powi(2) + c * c).sqrt());
        let pair = |mu: f64| -> Vec<c64> {
            // (K − μ) v = 0: v = (c, μ − k1), or e₁ / e₂ when uncoupled
            let v = if c == 0.0 {
                if (mu - k1).abs() < (mu - k2).abs() {
                    [1.0, 0.0]
                } else {
                    [0.0, 1.0]
                }
            } else {
                let n = (c * c + (mu - k1).powi(2)).sqrt();
                [c / n, (mu - k1) / n]
            };
            v.iter().map(|&a| c64::new(a, 0.0)).collect()
        };
        let modes = [m - d, m + d]
            .iter()
            .enumerate()
            .map(|(k, &mu)| Mode {
                index: k,
                lambda: c64::new(0.0, mu.sqrt()),
                spectrum_index: vec![k],
                residual: 0.0,
                accuracy: 0.0,
                real: false,
                free_rotation: false,
                harmonic: Harmonic::Collective,
                motion: Motion::Flap,
                shift: 0,
                order: k + 1,
                name: format!("mode {k}"),
                participation: Default::default(),
                vector: pair(mu),
            })
            .collect();
        let layout = Layout {
            n: 2,
            blades: 0,
            hub: 0,
            hub_weight: [0.0; 6],
            generator: None,
            others: vec![],
            bodies: vec![],
            speed: x,
            length: 0.0,
        };
        ModalSet {
            modes,
            speed: x,
            layout: Arc::new(layout),
            weights: Arc::new(vec![1.0, 1.0]),
        }
    }

    fn all(s: &ModalSet) -> Vec<usize> {
        (0..s.modes.len()).collect()
    }

    /// Row of the line that starts on the lower mode, at each point.
    fn lower_line(t: &Tracking) -> Vec<usize> {
        let l = t
            .lines
            .iter()
            .find(|l| l.points[0].map(|p| p.mode) == Some(0))
            .unwrap();
        l.points.iter().map(|p| p.unwrap().mode).collect()
    }

    const XS: [f64; 6] = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0];

    #[test]
    fn a_veering_pair_keeps_its_branches_with_refinement() {
        let c = 0.05;
        let sets: Vec<ModalSet> = XS.iter().map(|&x| family(x, c)).collect();
        let refs: Vec<&ModalSet> = sets.iter().collect();
        let mut refine = |a: f64, b: f64| Some(family(0.5 * (a + b), c));
        let t = track(&refs, &all, &mut refine, &TrackParams::default());
        assert_eq!(t.lines.len(), 2, "both lines run through the sweep");
        assert_eq!(lower_line(&t), vec![0; 6], "the lower branch stays lower");
        assert!(t.refinements > 0);
        // the step over the veering is the least certain link, but it was resolved
        let weakest = t.lines[0].points[3].unwrap();
        assert!(weakest.mac.unwrap() >= TrackParams::default().accept_mac);
        // without refinement the coarse step 0.4 → 0.6 (the shapes have swapped)
        // links the lower mode to the upper one: the test can fail
        let mut none = |_: f64, _: f64| None;
        let coarse = track(&refs, &all, &mut none, &TrackParams::default());
        assert_ne!(lower_line(&coarse), vec![0; 6]);
    }

    #[test]
    fn uncoupled_modes_cross() {
        let sets: Vec<ModalSet> = XS.iter().map(|&x| family(x, 0.0)).collect();
        let refs: Vec<&ModalSet> = sets.iter().collect();
        let mut refine = |a: f64, b: f64| Some(family(0.5 * (a + b), 0.0));
        let t = track(&refs, &all, &mut refine, &TrackParams::default());
        assert_eq!(t.lines.len(), 2);
        assert_eq!(lower_line(&t), vec![0, 0, 0, 1, 1, 1], "the lines cross");
        for l in &t.lines {
            for p in l.points.iter().skip(1) {
                let p = p.unwrap();
                assert!(p.mac.unwrap() > 0.999 && p.confidence.unwrap() > 0.999);
            }
        }
    }

    #[test]
    fn mac_is_scale_and_phase_invariant() {
        let a = vec![c64::new(1.0, 0.0), c64::new(2.0, 0.0)];
        let b: Vec<c64> = a.iter().map(|x| x * c64::new(0.0, -3.0)).collect();
        assert!((mac(&a, &b, &[1.0, 1.0]) - 1.0).abs() < 1e-15);
        let o = vec![c64::new(2.0, 0.0), c64::new(-1.0, 0.0)];
        assert!(mac(&a, &o, &[1.0, 1.0]) < 1e-15);
        assert_eq!(mac(&a, &[], &[1.0, 1.0]), 0.0);
    }
}
