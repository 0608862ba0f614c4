//! The findings and the targets of the performance section, as sentences computed
//! from the benchmark files. Every comparison with a peer uses the peer's best
//! configuration (the smallest median time among all configurations tried); the
//! naive configurations (library defaults) are only described, with why they are slow.

use super::context::{order, short};
use super::data::{Peers, Pencil, Scaling};
use super::{
    TARGET_FLOOR_ORDER, TARGET_LAPACK, TARGET_LARGE_ORDER, TARGET_LOWER_BOUND, TARGET_NEVER_SLOWER,
    TARGET_SPEEDUP_LARGE,
};
use crate::math::median;
use crate::report::format;

pub(super) fn scaling_findings(s: &Scaling, out: &mut Vec<String>) {
    let (Some(first), Some(last)) = (
        s.cases.iter().min_by_key(|c| c.order),
        s.cases.iter().max_by_key(|c| c.order),
    ) else {
        return;
    };
    if first.order != last.order {
        let grow = last.krylov.total / first.krylov.total;
        let size = last.order as f64 / first.order as f64;
        out.push(format!(
            "The Krylov–Schur path per operating point: {} s at order {} ({} elements per blade) to {} s at order {} ({} elements per blade), {}× the time for {}× the unknowns.",
            format::real(first.krylov.total, 3),
            order(first.order),
            first.elements_per_blade,
            format::real(last.krylov.total, 3),
            order(last.order),
            last.elements_per_blade,
            format::real(grow, 3),
            format::real(size, 3),
        ));
    }
    let newton_share = 100.0 * last.krylov.newton / last.krylov.total;
    out.push(format!(
        "At the largest mesh (order {}), the Newton iteration for the operating point takes {} s of the {} s ({} %{}); the eigen stage takes {} s, {}× the lower bound.",
        order(last.order),
        format::real(last.krylov.newton, 3),
        format::real(last.krylov.total, 3),
        format::real(newton_share, 2),
        last.newton_iterations
            .map(|k| format!(", {k} iterations"))
            .unwrap_or_default(),
        format::real(last.krylov.eigen, 3),
        format::real(last.eigen_over_lower_bound, 3),
    ));
    if let Some((c, d)) = s
        .cases
        .iter()
        .filter_map(|c| Some((c, c.dense.as_ref()?)))
        .max_by_key(|(c, _)| c.order)
    {
        out.push(format!(
            "The largest mesh with a dense run ({} elements per blade, order {}): dense path {} s, Krylov–Schur {} s, {}× faster{}.",
            c.elements_per_blade,
            order(c.order),
            format::real(d.total, 3),
            format::real(c.krylov.total, 3),
            format::real(d.total / c.krylov.total, 3),
            c.krylov_vs_dense_relative
                .map(|a| format!("; the free rotation values agree to {} (relative)", format::real(a, 2)))
                .unwrap_or_default(),
        ));
    }
}

/// "2.95× faster than SLEPc (mumps_qamd)" or "1.08× slower than …" from peer / ours.
pub(super) fn speed(ratio: f64, peer: &str) -> String {
    if ratio >= 1.0 {
        format!("{}× faster than {peer}", format::real(ratio, 3))
    } else {
        format!("{}× slower than {peer}", format::real(1.0 / ratio, 3))
    }
}

/// The smaller of the two peers' best times over ours, with the peer's name.
fn best_peer(c: &Pencil) -> Option<(f64, String)> {
    let a = c
        .arpack_best_over_ours
        .map(|r| (r, format!("ARPACK ({})", name(&c.arpack_best_config))));
    let s = c
        .slepc_best_over_ours
        .map(|r| (r, format!("SLEPc ({})", name(&c.slepc_best_config))));
    match (a, s) {
        (Some(a), Some(s)) => Some(if a.0 <= s.0 { a } else { s }),
        (a, s) => a.or(s),
    }
}

fn name(c: &Option<String>) -> &str {
    c.as_deref().unwrap_or("?")
}

pub(super) fn peer_findings(p: &Peers, out: &mut Vec<String>) {
    let Some(last) = p.pencils.iter().max_by_key(|c| c.order) else {
        return;
    };
    let mut parts = vec![];
    if let Some(r) = last.arpack_best_over_ours {
        parts.push(speed(
            r,
            &format!("the best ARPACK ({})", name(&last.arpack_best_config)),
        ));
    }
    if let Some(r) = last.slepc_best_over_ours {
        parts.push(speed(
            r,
            &format!("the best SLEPc ({})", name(&last.slepc_best_config)),
        ));
    }
    if !parts.is_empty() {
        out.push(format!(
            "At the largest pencil (order {}), ours ({} s) is {}.",
            order(last.order),
            format::real(last.ours_krylov_schur, 3),
            parts.join(" and ")
        ));
    }
    // where a best-configured peer beats ours, said plainly
    for (peer, ratio, config) in [
        (
            "ARPACK",
            (|c: &Pencil| c.arpack_best_over_ours) as fn(&Pencil) -> Option<f64>,
            (|c: &Pencil| c.arpack_best_config.clone()) as fn(&Pencil) -> Option<String>,
        ),
        (
            "SLEPc",
            |c: &Pencil| c.slepc_best_over_ours,
            |c: &Pencil| c.slepc_best_config.clone(),
        ),
    ] {
        let slower: Vec<String> = p
            .pencils
            .iter()
            .filter_map(|c| Some((c, ratio(c)?)))
            .filter(|(_, r)| *r < 1.0)
            .map(|(c, r)| {
                format!(
                    "order {} ({}, ours {}× slower)",
                    order(c.order),
                    name(&config(c)),
                    format::real(1.0 / r, 3)
                )
            })
            .collect();
        if !slower.is_empty() {
            out.push(format!(
                "The best-configured {peer} is faster than ours at {}.",
                slower.join(", ")
            ));
        }
    }
    load_finding(p, out);
    naive_finding(p, out);
    lower_bound_finding(last, out);
    agreement_finding(p, out);
}

/// How loaded the machine was and how much the rounds of ours spread: the limits of
/// the ratios above.
fn load_finding(p: &Peers, out: &mut Vec<String>) {
    let peak = p
        .pencils
        .iter()
        .flat_map(|c| c.load_average_during.iter())
        .filter_map(|v| v.as_ref().and_then(|v| v.first().copied()))
        .reduce(f64::max);
    let spread = p
        .pencils
        .iter()
        .filter_map(|c| {
            let t = &c.ours.total_runs;
            let (lo, hi) = t
                .iter()
                .fold((f64::INFINITY, 0.0_f64), |(a, b), &x| (a.min(x), b.max(x)));
            (t.len() > 1 && lo > 0.0).then_some((hi / lo, lo, hi, c.order))
        })
        .reduce(|a, b| if b.0 > a.0 { b } else { a });
    if let (Some(peak), Some(cpus)) = (peak, p.nproc) {
        if peak > cpus as f64 {
            let mut s = format!(
                "These runs shared the machine with other jobs: the 1-minute load average reached {} on {cpus} CPUs",
                short(peak)
            );
            if let Some((r, lo, hi, o)) = spread {
                s.push_str(&format!(
                    ", and our own rounds spread by up to {}× (order {}: {} to {} s)",
                    format::real(r, 3),
                    order(o),
                    format::real(lo, 3),
                    format::real(hi, 3)
                ));
            }
            s.push_str(". The rounds are interleaved, but the libraries do not suffer alike from an oversubscribed machine (the peers' LU packages call a multithreaded BLAS), so these ratios are indicative; a run on an otherwise idle machine is the reference.");
            out.push(s);
        }
    }
}

/// What the defaults cost, with the fill that explains it (never a claim of ours).
fn naive_finding(p: &Peers, out: &mut Vec<String>) {
    let mut worst_fill: Option<(f64, u64, &str)> = None;
    for c in &p.pencils {
        for (peer, cs, best) in [
            ("ARPACK", &c.configurations.arpack, &c.arpack_best_config),
            ("SLEPc", &c.configurations.slepc, &c.slepc_best_config),
        ] {
            let naive = cs.values().find(|r| r.naive).and_then(|r| r.fill);
            let best = best.as_ref().and_then(|b| cs.get(b)).and_then(|r| r.fill);
            if let (Some(n), Some(b)) = (naive, best.filter(|&b| b > 0)) {
                let r = n as f64 / b as f64;
                if worst_fill.is_none_or(|w| r > w.0) {
                    worst_fill = Some((r, c.order, peer));
                }
            }
        }
    }
    let slowest = |f: fn(&Pencil) -> Option<f64>| {
        p.pencils
            .iter()
            .filter_map(|c| Some((f(c)?, c.order)))
            .reduce(|a, b| if b.0 > a.0 { b } else { a })
    };
    let mut s = String::from(
        "With their defaults the peers are far slower, and those configurations are not used for any comparison above: SciPy's splu (COLAMD, partial pivoting with threshold 1) pivots off the tiny −σ velocity diagonal and the zero multiplier diagonal and fills in, and Debian's MUMPS, built with PORD as its only external ordering, picks PORD under the automatic choice from order ≈ 1e4",
    );
    let mut parts = vec![];
    if let Some((r, o)) = slowest(|c| {
        c.naive_arpack
            .or(c.naive_arpack_at_least)
            .map(|t| t / c.arpack_best.unwrap_or(f64::NAN))
    }) {
        parts.push(format!(
            "naive ARPACK up to {}× its best configuration (order {})",
            format::real(r, 3),
            order(o)
        ));
    }
    if let Some((r, o)) = slowest(|c| {
        c.naive_slepc
            .or(c.naive_slepc_at_least)
            .map(|t| t / c.slepc_best.unwrap_or(f64::NAN))
    }) {
        parts.push(format!(
            "naive SLEPc up to {}× (order {})",
            format::real(r, 3),
            order(o)
        ));
    }
    if let Some((r, o, peer)) = worst_fill {
        parts.push(format!(
            "the largest fill ratio against the best configuration {}× ({peer}, order {})",
            format::real(r, 3),
            order(o)
        ));
    }
    if !parts.is_empty() {
        s.push_str(": ");
        s.push_str(&parts.join("; "));
    }
    s.push('.');
    out.push(s);
}

/// Our LU + solves against the best peer's at the largest pencil.
fn lower_bound_finding(last: &Pencil, out: &mut Vec<String>) {
    let best = last
        .lower_bounds
        .iter()
        .filter(|(k, _)| !k.ends_with("_naive"))
        .min_by(|a, b| a.1.seconds.total_cmp(&b.1.seconds));
    if let (Some(ours), Some((lib, b))) = (last.ours_lower_bound_faer, best) {
        out.push(format!(
            "Lower bounds at order {} (one factorization of A − σE + 2·nev solves, the same library throughout): ours (faer) {} s, the best peer library {lib} ({}) {} s; our Krylov–Schur takes {}× its own bound.",
            order(last.order),
            format::real(ours, 3),
            b.config,
            format::real(b.seconds, 3),
            last.ours_over_lower_bound_faer
                .map(|r| format::real(r, 3))
                .unwrap_or_else(|| "?".into()),
        ));
    }
}

fn agreement_finding(p: &Peers, out: &mut Vec<String>) {
    let worst = |f: fn(&Pencil) -> Option<f64>| {
        p.pencils
            .iter()
            .filter_map(|c| Some((f(c)?, c.order)))
            .reduce(|a, b| if b.0 > a.0 { b } else { a })
    };
    let fr: Vec<String> = [
        ("ARPACK", worst(|c| c.arpack_best_agreement_free_rotation)),
        ("SLEPc", worst(|c| c.slepc_best_agreement_free_rotation)),
        ("LAPACK", worst(|c| c.scipy_eig_agreement_free_rotation)),
    ]
    .iter()
    .filter_map(|(n, w)| w.map(|(a, o)| format!("{n} {} (order {})", format::real(a, 2), order(o))))
    .collect();
    if !fr.is_empty() {
        out.push(format!(
            "On the free rotation pair the peers' best configurations agree with ours to at worst (relative): {}.",
            fr.join(", ")
        ));
    }
    for c in &p.pencils {
        disagreement_finding(c, out);
    }
}

/// A pencil on which no configuration of a peer agreed with ours on every one of
/// the nev values: said, with the closest agreements, instead of a ratio.
fn disagreement_finding(c: &Pencil, out: &mut Vec<String>) {
    let runs = [
        ("ARPACK", &c.arpack_best_config, &c.configurations.arpack),
        ("SLEPc", &c.slepc_best_config, &c.configurations.slepc),
    ];
    let mut parts = vec![];
    for (peer, best, cs) in runs {
        let other: Vec<_> = cs
            .values()
            .filter(|r| r.status == "other eigenvalues")
            .collect();
        if best.is_some() || other.is_empty() {
            continue;
        }
        let min = |f: fn(&super::data::ConfigRun) -> Option<f64>| {
            other.iter().filter_map(|r| f(r)).reduce(f64::min)
        };
        if let (Some(all), Some(fr)) = (min(|r| r.agreement), min(|r| r.agreement_free_rotation)) {
            parts.push(format!(
                "{peer} ({} configurations; closest agreement on all {} values {}, on the free rotation pair {})",
                other.len(),
                c.nev,
                format::real(all, 2),
                format::real(fr, 2),
            ));
        }
    }
    if !parts.is_empty() {
        out.push(format!(
            "At order {} no configuration of a peer agreed with ours on every value within the agreement limit {} (relative): {}, so no ratio is given for that pencil. {}",
            order(c.order),
            c.agreement_limit.map_or("—".into(), |a| format::real(a, 2)),
            parts.join("; "),
            odd_one_out(c),
        ));
    }
}

/// Whose values are the odd ones on a pencil where the peers disagree with ours:
/// the median agreement of the peers' configurations (both peers, every run that
/// returned nev values) with one another, against their median agreement with ours.
fn odd_one_out(c: &Pencil) -> String {
    let nev = c.nev as usize;
    // a run's nev values nearest the shift (SLEPc may return more)
    let nearest = |v: &[[f64; 2]]| {
        let mut v = v.to_vec();
        v.sort_by(|a, b| {
            (a[0] - c.shift)
                .hypot(a[1])
                .total_cmp(&(b[0] - c.shift).hypot(b[1]))
        });
        v.truncate(nev);
        v
    };
    let runs: Vec<&super::data::ConfigRun> = [&c.configurations.arpack, &c.configurations.slepc]
        .into_iter()
        .flat_map(|cs| cs.values())
        .filter(|r| r.eigenvalues.len() >= nev && r.agreement.is_some())
        .collect();
    let mut mutual = vec![];
    for (i, x) in runs.iter().enumerate() {
        for (j, y) in runs.iter().enumerate() {
            if i != j {
                mutual.push(agreement(&nearest(&x.eigenvalues), &y.eigenvalues));
            }
        }
    }
    let mut ours: Vec<f64> = runs.iter().filter_map(|r| r.agreement).collect();
    let (Some(m), Some(o)) = (median(&mut mutual), median(&mut ours)) else {
        return "Too few peer runs returned all values to tell whose are the odd ones.".into();
    };
    let limit = c.agreement_limit.unwrap_or(f64::INFINITY);
    let verdict = if m <= limit && o > limit {
        "the odd values are ours (bench/README.md, \"The order-36 125 anomaly\")"
    } else {
        "the peers disagree among themselves as well"
    };
    format!(
        "Over the {} peer runs that returned all {} values, the median agreement with one another is {} and with ours {} (relative): {verdict}.",
        runs.len(),
        c.nev,
        format::real(m, 2),
        format::real(o, 2),
    )
}

/// bench/peerlib/common.py's agreement: each of `ours` (by increasing modulus)
/// matched greedily to the nearest unused value of `theirs`; the largest relative
/// distance (infinite when `theirs` runs out).
fn agreement(ours: &[[f64; 2]], theirs: &[[f64; 2]]) -> f64 {
    let mut left: Vec<[f64; 2]> = theirs.to_vec();
    let mut mine = ours.to_vec();
    mine.sort_by(|a, b| a[0].hypot(a[1]).total_cmp(&b[0].hypot(b[1])));
    let mut worst = 0.0f64;
    for z in mine {
        let dist = |w: &[f64; 2]| (w[0] - z[0]).hypot(w[1] - z[1]);
        let Some(j) = (0..left.len()).min_by(|&a, &b| dist(&left[a]).total_cmp(&dist(&left[b])))
        else {
            return f64::INFINITY;
        };
        let d = dist(&left.swap_remove(j));
        worst = worst.max(d / z[0].hypot(z[1]).max(1e-300));
    }
    worst
}

/// "order 485 (2.09×, 39 % above the target)" for a ratio that must stay ≤ `target`
/// (`upper`) or ≥ `target`.
fn against(c: &Pencil, r: f64, target: f64, upper: bool) -> String {
    let met = if upper { r <= target } else { r >= target };
    if met {
        format!("{} ({}×)", order(c.order), format::real(r, 3))
    } else {
        let miss = if upper {
            100.0 * (r / target - 1.0)
        } else {
            100.0 * (1.0 - r / target)
        };
        format!(
            "{} ({}×, {} % {} the target)",
            order(c.order),
            format::real(r, 3),
            format::real(miss, 2),
            if upper { "above" } else { "below" }
        )
    }
}

/// "met at orders …; missed at orders …" over the pencils that have the ratio.
fn verdict(
    pencils: &[&Pencil],
    ratio: &dyn Fn(&Pencil) -> Option<f64>,
    target: f64,
    upper: bool,
) -> String {
    let (mut met, mut missed) = (vec![], vec![]);
    for c in pencils {
        let Some(r) = ratio(c) else { continue };
        let ok = if upper { r <= target } else { r >= target };
        let text = against(c, r, target, upper);
        if ok {
            met.push(text);
        } else {
            missed.push(text);
        }
    }
    let all = |n: usize| match n {
        1 => "at the only pencil measured, order".to_string(),
        2 => "at both pencils measured, orders".to_string(),
        n => format!("at all {n} pencils measured, orders"),
    };
    let orders = |v: &[String]| {
        format!(
            "{} {}",
            if v.len() == 1 { "order" } else { "orders" },
            v.join(", ")
        )
    };
    match (met.is_empty(), missed.is_empty()) {
        (true, true) => "not measured".into(),
        (false, true) => format!("met {} {}", all(met.len()), met.join(", ")),
        (true, false) => format!("missed {} {}", all(missed.len()), missed.join(", ")),
        (false, false) => format!("met at {}; missed at {}", orders(&met), orders(&missed)),
    }
}

pub(super) fn peer_targets(p: &Peers, out: &mut Vec<String>) {
    let from = |o: u64| -> Vec<&Pencil> { p.pencils.iter().filter(|c| c.order >= o).collect() };
    let floor = from(TARGET_FLOOR_ORDER);
    let large = from(TARGET_LARGE_ORDER);
    let min_peer = |c: &Pencil| best_peer(c).map(|b| b.0);
    out.push(format!(
        "Never slower than the best-configured ARPACK and SLEPc from order {} up (the faster peer's time / ours ≥ {}): {}.",
        format::integer(TARGET_FLOOR_ORDER),
        short(TARGET_NEVER_SLOWER),
        verdict(&floor, &min_peer, TARGET_NEVER_SLOWER, false)
    ));
    out.push(format!(
        "At least {}× faster than the best-configured ARPACK and SLEPc from order {} up: {}.",
        short(TARGET_SPEEDUP_LARGE),
        format::integer(TARGET_LARGE_ORDER),
        verdict(&large, &min_peer, TARGET_SPEEDUP_LARGE, false)
    ));
    out.push(format!(
        "Krylov–Schur within {}× of its lower bound, one faer LU of A − σE plus 2·nev solves{}, from order {} up (ours / lower bound ≤ {}): {}.",
        short(TARGET_LOWER_BOUND),
        p.pencils
            .first()
            .map(|c| format!(", nev = {}", c.nev))
            .unwrap_or_default(),
        format::integer(TARGET_FLOOR_ORDER),
        short(TARGET_LOWER_BOUND),
        verdict(&floor, &|c| c.ours_over_lower_bound_faer, TARGET_LOWER_BOUND, true)
    ));
    let all: Vec<&Pencil> = p.pencils.iter().collect();
    out.push(format!(
        "Dense path within {}× of LAPACK scipy.linalg.eig (ours dense / LAPACK ≤ {}): {}.",
        short(TARGET_LAPACK),
        short(TARGET_LAPACK),
        verdict(&all, &|c| c.ours_dense_over_lapack, TARGET_LAPACK, true)
    ));
}
