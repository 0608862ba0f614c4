//! Mode tracking along a sweep: which mode at one point is which at the next.
//!
//! Between consecutive points a and b the modes are compared by the weighted modal
//! assurance criterion ([`mac`]) and assigned one to one by the Hungarian algorithm
//! ([`super::assign`]) on the cost `1 − MAC`. Each assigned pair gets a
//! **confidence**: its MAC minus the best MAC either of its two modes has with any
//! candidate outside its *group* (the margin by which the assignment beats the
//! nearest alternative that would be a different line; 1 for two orthogonal
//! families, 0 when two candidates fit equally).
//!
//! **Groups.** Modes with (nearly) the same eigenvalue form clusters whose basis the
//! solver chooses freely (an isotropic rotor's backward / forward pair in the
//! rotating frame, a locked hub's N-fold modes, a near-quadruplet of the blade
//! modes of 4 nearly uncoupled blades): they are compared per subspace
//! ([`super::subspace`]). Where such a cluster is resolved into single modes at one
//! end of a step and not at the other (the splitting grows with the speed), its
//! members at both ends are one group: the subspace MAC says the group as a whole
//! continues (a line group: the collective, cyclic and differential members of one
//! blade-mode family), the vector MAC and then the mode names
//! ([`super::name`]) pair the members inside it, and members of one group never
//! count as rivals nor as a suspicious crossing.
//!
//! **Refinement.** A step is *uncertain* when a watched link's MAC is below
//! [`TrackParams::refine_mac`], its confidence below
//! [`TrackParams::refine_confidence`] (unless the MAC is near 1: a rival that stays
//! similar is not a doubt a midpoint removes), or two links of different groups swap
//! their frequency order with a MAC below [`TrackParams::crossing_mac`] (an exact
//! crossing of modes that do not couple keeps MAC ≈ 1 and is accepted; a coarse step
//! over a veering links each mode to the *other* branch with a high but not perfect
//! MAC and is resolved by bisection). Uncertain steps are bisected in rounds: every
//! round evaluates all sub-steps of the current depth, chooses the most doubtful ones
//! (lowest MAC / confidence first, then sweep order: the choice depends on the data
//! only, never on timing) within the sweep's budget
//! ([`TrackParams::refine_fraction`] of its steps, at least
//! [`TrackParams::min_refinements`]), and solves their midpoints in parallel; at
//! most [`TrackParams::max_depth`] rounds. A link reported for a step is the weakest
//! of its sub-steps (smallest MAC and confidence).
//!
//! A pair with MAC below [`TrackParams::accept_mac`] even after refinement is not
//! linked: the line ends ([`LineEnd::Lost`]) and a new one starts; a line whose mode
//! moves above the tracked window ends as [`LineEnd::LeftWindow`].

use super::assign::assign;
use super::modes::ModalSet;
use super::subspace::{clusters, mac_matrices};
use faer::c64;
use rayon::prelude::*;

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
    /// Bisection rounds (2^depth sub-steps per step at most).
    pub max_depth: usize,
    /// Midpoints of the whole sweep at most, as a fraction of its steps (rounded
    /// up): the extra cost of the tracking relative to the sweep's own solves.
    pub refine_fraction: f64,
    /// The budget of a short sweep at least (a sweep of a few points may need a few
    /// midpoints to resolve one veering).
    pub min_refinements: usize,
}

impl Default for TrackParams {
    fn default() -> Self {
        Self {
            refine_mac: 0.8,
            refine_confidence: 0.3,
            accept_mac: 0.5,
            crossing_mac: 0.98,
            max_depth: 4,
            refine_fraction: 0.1,
            min_refinements: 4,
        }
    }
}

impl TrackParams {
    /// The most midpoints of a sweep of `steps` steps.
    pub fn budget(&self, steps: usize) -> usize {
        if steps == 0 {
            return 0;
        }
        let f = (self.refine_fraction.max(0.0) * steps as f64).ceil() as usize;
        f.max(self.min_refinements)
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

/// How a tracked line ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LineEnd {
    /// At the sweep's last point.
    SweepEnd,
    /// Its mode moved above every tracked mode of the next point (out of the
    /// tracked window).
    LeftWindow,
    /// No mode of the next point continues it (MAC below
    /// [`TrackParams::accept_mac`] after refinement, or no counterpart returned by
    /// the solver there).
    Lost,
}

/// A tracked mode: its point at each sweep point (`None` where it is not present).
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    pub points: Vec<Option<LinePoint>>,
    /// How the line ends.
    pub end: LineEnd,
}

/// The result of tracking a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Tracking {
    pub lines: Vec<Line>,
    /// Midpoints analysed to resolve uncertain steps.
    pub refinements: usize,
    /// The most midpoints the sweep was allowed ([`TrackParams::budget`]).
    pub budget: usize,
}

/// A link from a mode at one point to the next: `(row at b, mac, confidence)`.
type Link = Option<(usize, f64, f64)>;

/// Weight of the vector-by-vector MAC in the assignment cost, `1 − MAC_sub +
/// TIE_BREAK · (1 − MAC_raw) + NAME_BREAK · [names differ]`: small, so that it only
/// orders the pairings inside a cluster (where the subspace MAC ties), never
/// overrides the subspace MAC.
const TIE_BREAK: f64 = 1e-3;

/// Weight of a change of name in the assignment cost (see [`TIE_BREAK`]): inside a
/// group, where the subspace MAC ties and the vector MAC is that of a basis the
/// solver chose, the member keeps its harmonic (collective, BW, FW, differential).
const NAME_BREAK: f64 = 5e-4;

/// A subspace MAC at or above this between a member of a cluster (more than one
/// mode) at one end of a step and a mode at the other joins them into one group.
const GROUP_MAC: f64 = 0.9;

/// A link MAC at or above this is not refined for a low confidence alone (measured:
/// the 4-bladed example's hub-coupled collective edge mode links with MAC
/// 1 − 1e-10 and confidence 0.07 at every step; bisection spent the sweep's whole
/// budget on it without changing either).
const SURE_MAC: f64 = 0.9999;

/// The root of `x` in the union–find forest `p` (path halving).
fn find(p: &mut [usize], mut x: usize) -> usize {
    while p[x] != x {
        p[x] = p[p[x]];
        x = p[x];
    }
    x
}

/// Joins the sets of `x` and `y` (the smaller root wins: deterministic ids).
fn union(p: &mut [usize], x: usize, y: usize) {
    let (rx, ry) = (find(p, x), find(p, y));
    if rx != ry {
        p[rx.max(ry)] = rx.min(ry);
    }
}

/// The group of each row of `a` (clusters `ca`) and each candidate of `b` (clusters
/// `cb`), one id space for both ends (module docs): clusters at either end, joined
/// where a member of a cluster of several modes has a subspace MAC `m` of at least
/// [`GROUP_MAC`] with a mode at the other end.
fn groups(m: &[Vec<f64>], ca: &[usize], cb: &[usize]) -> (Vec<usize>, Vec<usize>) {
    let (nr, nc) = (ca.len(), cb.len());
    let size = |ids: &[usize], c: usize| ids.iter().filter(|&&x| x == c).count();
    let (sa, sb): (Vec<usize>, Vec<usize>) = (
        ca.iter().map(|&c| size(ca, c)).collect(),
        cb.iter().map(|&c| size(cb, c)).collect(),
    );
    let mut p: Vec<usize> = (0..nr + nc).collect();
    for i in 0..nr {
        for k in i + 1..nr {
            if ca[i] == ca[k] {
                union(&mut p, i, k);
            }
        }
    }
    for j in 0..nc {
        for k in j + 1..nc {
            if cb[j] == cb[k] {
                union(&mut p, nr + j, nr + k);
            }
        }
    }
    for i in 0..nr {
        for j in 0..nc {
            if (sa[i] > 1 || sb[j] > 1) && m[i][j] >= GROUP_MAC {
                union(&mut p, i, nr + j);
            }
        }
    }
    let ga = (0..nr).map(|i| find(&mut p, i)).collect();
    let gb = (0..nc).map(|j| find(&mut p, nr + j)).collect();
    (ga, gb)
}

/// The links of one step and the group of each linked row (module docs).
struct Step {
    links: Vec<Link>,
    /// Group id of each row of `a`.
    groups: Vec<usize>,
}

/// The assignment of `rows` (modes of `a`) to `cand` (modes of `b`) on the
/// subspace MAC ([`super::subspace`]); the confidence of a link is its MAC minus the
/// best MAC of either mode with a mode *outside* its group (members of one group
/// are interchangeable, not rivals).
fn assign_step(a: &ModalSet, rows: &[usize], b: &ModalSet, cand: &[usize]) -> Step {
    let ca = clusters(a, rows);
    let cb = clusters(b, cand);
    let (raw, m) = mac_matrices(a, rows, &ca, b, cand, &cb);
    let (ga, gb) = groups(&m, &ca, &cb);
    let cost: Vec<Vec<f64>> = (0..rows.len())
        .map(|i| {
            (0..cand.len())
                .map(|j| {
                    // inside a group the subspace MAC ties (its spread is the
                    // projection's round-off): the vector MAC and the name decide
                    let sub = if ga[i] == gb[j] { 0.0 } else { 1.0 - m[i][j] };
                    let renamed = a.modes[rows[i]].name != b.modes[cand[j]].name;
                    sub + TIE_BREAK * (1.0 - raw[i][j]) + if renamed { NAME_BREAK } else { 0.0 }
                })
                .collect()
        })
        .collect();
    let pick = assign(&cost);
    let links = pick
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let j = (*j)?;
            let v = m[i][j];
            // rivals: every other mode outside the link's group (the partner itself
            // is not its own rival, also when it is a singleton of another group id)
            let other_row = (0..cand.len())
                .filter(|&k| k != j && gb[k] != ga[i])
                .map(|k| m[i][k])
                .fold(0.0, f64::max);
            let other_col = (0..rows.len())
                .filter(|&k| k != i && ga[k] != gb[j])
                .map(|k| m[k][j])
                .fold(0.0, f64::max);
            Some((cand[j], v, (v - other_row.max(other_col)).max(0.0)))
        })
        .collect();
    Step { links, groups: ga }
}

/// Whether the links of `rows` (modes of `a`, groups `groups`) to `b` make two lines
/// of different groups swap their frequency order with a link MAC below
/// `crossing_mac`.
fn suspicious_crossing(
    a: &ModalSet,
    rows: &[usize],
    b: &ModalSet,
    step: &Step,
    keep: &[usize],
    crossing_mac: f64,
) -> bool {
    let ends: Vec<(f64, f64, f64, usize)> = keep
        .iter()
        .filter_map(|&k| {
            let (c, m, _) = step.links[k]?;
            Some((
                a.modes[rows[k]].lambda.im,
                b.modes[c].lambda.im,
                m,
                step.groups[k],
            ))
        })
        .collect();
    let apart = |p: f64, q: f64| (p - q).abs() > 1e-9 * p.abs().max(q.abs());
    ends.iter().enumerate().any(|(i, x)| {
        ends[i + 1..].iter().any(|y| {
            (x.0 - y.0) * (x.1 - y.1) < 0.0
                && x.3 != y.3
                && apart(x.0, y.0)
                && apart(x.1, y.1)
                && x.2.min(y.2) < crossing_mac
        })
    })
}

/// What a tracking run needs at every step.
struct Ctx<'a> {
    candidates: &'a (dyn Fn(&ModalSet) -> Vec<usize> + Sync),
    watched: &'a (dyn Fn(&ModalSet, usize) -> bool + Sync),
    params: &'a TrackParams,
}

impl Ctx<'_> {
    /// Every candidate of `a` linked to the candidates of `b` (no refinement).
    fn direct(&self, a: &ModalSet, b: &ModalSet) -> (Vec<usize>, Step) {
        let rows = (self.candidates)(a);
        let step = assign_step(a, &rows, b, &(self.candidates)(b));
        (rows, step)
    }

    /// How doubtful the step a → b is (lower: more), `None` when it is certain
    /// (module docs: only links of watched modes, at either end, count).
    fn doubt(&self, a: &ModalSet, b: &ModalSet) -> Option<f64> {
        let p = self.params;
        let (rows, step) = self.direct(a, b);
        let keep: Vec<usize> = (0..rows.len())
            .filter(|&k| {
                (self.watched)(a, rows[k]) || step.links[k].is_some_and(|l| (self.watched)(b, l.0))
            })
            .collect();
        let mut worst: Option<f64> = None;
        let mut note = |s: f64| worst = Some(worst.map_or(s, |w: f64| w.min(s)));
        for &k in &keep {
            if let Some((_, m, c)) = step.links[k] {
                if m < p.refine_mac {
                    note(m);
                }
                if c < p.refine_confidence && m < SURE_MAC {
                    note(c);
                }
            }
        }
        if suspicious_crossing(a, &rows, b, &step, &keep, p.crossing_mac) {
            note(p.crossing_mac);
        }
        worst
    }

    /// Every candidate of `chain[0]` linked through the chain to the last set: `(rows
    /// of the first set, their links to the last)`, each link the weakest of its
    /// sub-steps.
    /// A row whose chain breaks (its mode missing at a midpoint, e.g. a member of a
    /// near-degenerate group the solver did not return there) keeps its direct link
    /// when that is acceptable and its target is free.
    fn through(&self, chain: &[&ModalSet]) -> (Vec<usize>, Vec<Link>) {
        let (rows, first) = self.direct(chain[0], chain[1]);
        let mut links = first.links;
        if chain.len() == 2 {
            return (rows, links);
        }
        for w in chain[1..].windows(2) {
            let (mid_rows, step) = self.direct(w[0], w[1]);
            links = links
                .iter()
                .map(|l| {
                    let (r, m1, c1) = (*l)?;
                    let k = mid_rows.iter().position(|&x| x == r)?;
                    let (row, m2, c2) = step.links[k]?;
                    Some((row, m1.min(m2), c1.min(c2)))
                })
                .collect();
        }
        let (_, direct) = self.direct(chain[0], chain[chain.len() - 1]);
        let mut used: Vec<usize> = links.iter().flatten().map(|l| l.0).collect();
        for (l, d) in links.iter_mut().zip(&direct.links) {
            if let (None, Some(d)) = (*l, *d) {
                if d.1 >= self.params.accept_mac && !used.contains(&d.0) {
                    used.push(d.0);
                    *l = Some(d);
                }
            }
        }
        (rows, links)
    }
}

/// Tracks the modes of a sweep's points (in sweep order). `candidates(set)`: the
/// rows of a point that are tracked (with vectors); `refine(x_a, x_b)`: the modes at
/// the midpoint of two points' speeds, or `None` (no refinement).
pub fn track(
    points: &[&ModalSet],
    candidates: &(dyn Fn(&ModalSet) -> Vec<usize> + Sync),
    refine: &(dyn Fn(f64, f64) -> Option<ModalSet> + Sync),
    params: &TrackParams,
) -> Tracking {
    track_watched(points, candidates, &|_, _| true, refine, params)
}

/// The midpoints of each step of a sweep, in speed order, with the depth of each
/// sub-step (`depth[k][i]`: sub-step i of step k; [`usize::MAX`]: not to refine).
struct Refined {
    mids: Vec<Vec<ModalSet>>,
    depth: Vec<Vec<usize>>,
    solved: usize,
}

impl Refined {
    /// The sets of step `k`: its two points and the midpoints between them.
    fn chain<'a>(&'a self, points: &[&'a ModalSet], k: usize) -> Vec<&'a ModalSet> {
        let mut c = vec![points[k]];
        c.extend(self.mids[k].iter());
        c.push(points[k + 1]);
        c
    }
}

/// The rounds of bisection of a sweep's uncertain steps (module docs): the chosen
/// sub-steps of each round solved in parallel, the choice deterministic.
fn refine_steps(
    ctx: &Ctx,
    points: &[&ModalSet],
    refine: &(dyn Fn(f64, f64) -> Option<ModalSet> + Sync),
    budget: usize,
) -> Refined {
    let steps = points.len().saturating_sub(1);
    let mut r = Refined {
        mids: (0..steps).map(|_| vec![]).collect(),
        depth: vec![vec![0]; steps],
        solved: 0,
    };
    let mut spent = 0;
    for round in 0..ctx.params.max_depth {
        if spent >= budget {
            break;
        }
        let open: Vec<(usize, usize)> = (0..steps)
            .flat_map(|k| {
                let d = &r.depth[k];
                (0..d.len())
                    .filter(move |&i| d[i] == round)
                    .map(move |i| (k, i))
            })
            .collect();
        let mut doubtful: Vec<(f64, usize, usize)> = open
            .par_iter()
            .filter_map(|&(k, i)| {
                let c = r.chain(points, k);
                ctx.doubt(c[i], c[i + 1]).map(|s| (s, k, i))
            })
            .collect();
        doubtful.sort_by(|x, y| x.0.total_cmp(&y.0).then((x.1, x.2).cmp(&(y.1, y.2))));
        doubtful.truncate(budget - spent);
        if doubtful.is_empty() {
            break;
        }
        spent += doubtful.len();
        let solved: Vec<Option<ModalSet>> = doubtful
            .par_iter()
            .map(|&(_, k, i)| {
                let c = r.chain(points, k);
                refine(c[i].speed, c[i + 1].speed)
            })
            .collect();
        // insert from the back of each step so earlier positions stay valid
        let mut order: Vec<usize> = (0..doubtful.len()).collect();
        order.sort_by_key(|&n| std::cmp::Reverse((doubtful[n].1, doubtful[n].2)));
        let mut solved: Vec<Option<ModalSet>> = solved;
        for n in order {
            let (_, k, i) = doubtful[n];
            match solved[n].take() {
                Some(mid) => {
                    r.mids[k].insert(i, mid);
                    r.depth[k].splice(i..=i, [round + 1, round + 1]);
                    r.solved += 1;
                }
                None => r.depth[k][i] = usize::MAX,
            }
        }
    }
    r
}

/// Most consecutive points at which a line's mode may be missing (not returned by
/// the solver there) and the line still continue after them: a line lost at one
/// point is *bridged* to a new mode of one of the next `MAX_GAP + 1` points when
/// their MAC is at least [`BRIDGE_MAC`]; its points in between stay empty.
/// Measured on the heavy 4-blade repro (Krylov–Schur lowest modes, steps of 0.03
/// rpm at 0 … 0.9 rpm): a member of a near-degenerate blade-mode quadruplet is
/// missing at 1 point in 3 (spurious real roots or a duplicated pair returned in
/// its place), up to 3 points in a row.
pub const MAX_GAP: usize = 4;

/// The MAC a bridge over missing points needs (no midpoint decides it).
pub const BRIDGE_MAC: f64 = 0.9;

/// The last point of a line: `(point, row)`.
fn last_point(l: &Line) -> (usize, usize) {
    l.points
        .iter()
        .enumerate()
        .rev()
        .find_map(|(k, p)| p.map(|p| (k, p.mode)))
        .expect("a line has a point")
}

/// Continues the `active` lines (present at point `k − 1`) with the step's links
/// (`rows` of point `k − 1`, their `links`), marking the rows of point `k` taken;
/// returns the lines that end here (their end marked: [`LineEnd::LeftWindow`] when
/// the mode is above `top`, the largest |λ| tracked at point `k`).
#[allow(clippy::too_many_arguments)]
fn continue_lines(
    lines: &mut [Line],
    active: &mut Vec<usize>,
    points: &[&ModalSet],
    k: usize,
    top: f64,
    rows: &[usize],
    links: &[Link],
    taken: &mut [bool],
    params: &TrackParams,
) -> Vec<usize> {
    let mut next = vec![];
    let mut lost = vec![];
    for &l in active.iter() {
        let row = lines[l].points[k - 1].expect("active").mode;
        let link = rows
            .iter()
            .position(|&r| r == row)
            .and_then(|i| links[i])
            .filter(|&(j, m, _)| m >= params.accept_mac && !taken[j]);
        match link {
            Some((j, m, c)) => {
                taken[j] = true;
                lines[l].points[k] = Some(LinePoint {
                    mode: j,
                    mac: Some(m),
                    confidence: Some(c),
                });
                next.push(l);
            }
            None => {
                let above = points[k - 1].modes[row].lambda.norm() > top;
                lines[l].end = if above {
                    LineEnd::LeftWindow
                } else {
                    LineEnd::Lost
                };
                lost.push(l);
            }
        }
    }
    *active = next;
    lost
}

/// Bridges `dormant` lines (lost at most [`MAX_GAP`] points before `k`) to the
/// candidates `cand` of point `k` not yet taken (module docs of [`MAX_GAP`]), the
/// most recently lost first; a bridged line is active again.
fn bridge(
    lines: &mut [Line],
    active: &mut Vec<usize>,
    dormant: &mut Vec<usize>,
    points: &[&ModalSet],
    k: usize,
    cand: &[usize],
    taken: &mut [bool],
) {
    let mut lasts: Vec<usize> = dormant.iter().map(|&l| last_point(&lines[l]).0).collect();
    lasts.sort_unstable_by(|a, b| b.cmp(a));
    lasts.dedup();
    for kl in lasts {
        let free: Vec<usize> = cand.iter().copied().filter(|&j| !taken[j]).collect();
        let these: Vec<usize> = dormant
            .iter()
            .copied()
            .filter(|&l| last_point(&lines[l]).0 == kl)
            .collect();
        if free.is_empty() || these.is_empty() {
            continue;
        }
        let rows: Vec<usize> = these.iter().map(|&l| last_point(&lines[l]).1).collect();
        let step = assign_step(points[kl], &rows, points[k], &free);
        for (&l, link) in these.iter().zip(&step.links) {
            if let Some((j, m, c)) = *link {
                if m >= BRIDGE_MAC && !taken[j] {
                    taken[j] = true;
                    lines[l].points[k] = Some(LinePoint {
                        mode: j,
                        mac: Some(m),
                        confidence: Some(c),
                    });
                    lines[l].end = LineEnd::SweepEnd;
                    active.push(l);
                    dormant.retain(|&d| d != l);
                }
            }
        }
    }
}

/// [`track`] refining only uncertain links of *watched* modes: `watched(set, row)`
/// (e.g. the modes shown; the wider set of candidates is tracked only to catch the
/// modes that enter the shown window). A mode that leaves the candidates (beyond
/// the tracked window) ends its line without costing midpoints.
pub fn track_watched(
    points: &[&ModalSet],
    candidates: &(dyn Fn(&ModalSet) -> Vec<usize> + Sync),
    watched: &(dyn Fn(&ModalSet, usize) -> bool + Sync),
    refine: &(dyn Fn(f64, f64) -> Option<ModalSet> + Sync),
    params: &TrackParams,
) -> Tracking {
    let np = points.len();
    let ctx = Ctx {
        candidates,
        watched,
        params,
    };
    let budget = params.budget(np.saturating_sub(1));
    let refined = refine_steps(&ctx, points, refine, budget);
    // every step's links (of all candidates) through its midpoints, in parallel
    let steps: Vec<(Vec<usize>, Vec<Link>)> = (0..np.saturating_sub(1))
        .into_par_iter()
        .map(|k| ctx.through(&refined.chain(points, k)))
        .collect();
    let mut lines: Vec<Line> = vec![];
    let mut active: Vec<usize> = vec![]; // lines present at the previous point
    let mut dormant: Vec<usize> = vec![]; // lines lost at most MAX_GAP points ago
    for (k, set) in points.iter().enumerate() {
        let cand = candidates(set);
        let mut taken = vec![false; set.modes.len()];
        if k > 0 {
            let (rows, links) = &steps[k - 1];
            let top = cand
                .iter()
                .map(|&j| set.modes[j].lambda.norm())
                .fold(0.0, f64::max);
            let lost = continue_lines(
                &mut lines,
                &mut active,
                points,
                k,
                top,
                rows,
                links,
                &mut taken,
                params,
            );
            dormant.retain(|&l| k - last_point(&lines[l]).0 <= MAX_GAP + 1);
            bridge(
                &mut lines,
                &mut active,
                &mut dormant,
                points,
                k,
                &cand,
                &mut taken,
            );
            dormant.extend(lost);
        }
        for &row in &cand {
            if !taken[row] {
                let mut pts = vec![None; np];
                pts[k] = Some(LinePoint {
                    mode: row,
                    mac: None,
                    confidence: None,
                });
                lines.push(Line {
                    points: pts,
                    end: LineEnd::SweepEnd,
                });
                active.push(lines.len() - 1);
            }
        }
    }
    Tracking {
        lines,
        refinements: refined.solved,
        budget,
    }
}

#[cfg(test)]
mod tests;
