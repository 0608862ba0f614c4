//! Reuse of solved operating points between the analyses of one run.
//!
//! The operating point depends only on the model (as the formulation sees it) and
//! the Newton parameters, not on the terms a case includes nor on the K_g length of
//! its linearization: the cases of a paper table at one speed, or the curves of a
//! sweep that differ only in their linearization, solve the same Newton problem.
//! [`OperatingPointCache`] solves it once and hands out copies; a copy is bitwise
//! the point a fresh [`super::solve`] computes (the key identifies the exact model),
//! so every result is the same with or without the cache, and for any thread count.
//!
//! **Key.** The model's `Debug` text (every field, floats in their shortest
//! round-trip form: equal texts ⇔ bitwise-equal models) is streamed through a
//! [`fmt::Write`] sink into two keyed SipHash-1-3 hashers (independent random keys,
//! [`RandomState`]): a 128-bit digest, no text is kept. On a digest match the entry
//! must also agree on the length of the text [bytes], the DOF count and the Newton
//! parameters (compared exactly). A false match needs two different models with
//! the same length, DOF count and 128-bit keyed digest; among the ≤
//! [`MAX_CACHED_POINTS`] stored entries and the ≤ 10⁶ lookups of a study its
//! probability is below 10⁻³⁰ — far below that of a memory bit flip — so it is not a
//! practical risk, and the keys are random per run, so no input can be crafted to
//! collide.
//!
//! **Memory.** Only recently used points are kept: at most [`MAX_CACHED_POINTS`]
//! points and [`MAX_CACHED_BYTES`] bytes (estimated from the vector lengths), the
//! least recently used evicted first. Reuse is local in a run (the cases of one
//! table at one speed, the rows of one sweep value, run one after another), so a
//! small cache answers them, while a sweep whose points are all different keeps
//! O(1) points instead of one per row. The byte budget is part of the address space
//! the thread pool keeps free for the rows in flight (`run::pool::RESERVE`, 1 GiB).
//! Failed solves are not stored (their error is computed again).

use super::{solve, NewtonParams, OperatingPoint, OperatingPointError};
use crate::model::Model;
use std::collections::hash_map::RandomState;
use std::fmt::{self, Write as _};
use std::hash::{BuildHasher, Hasher};
use std::sync::Mutex;

/// Most points one cache keeps.
pub const MAX_CACHED_POINTS: usize = 32;

/// Most bytes (estimated, [`point_bytes`]) the points of one cache take: 64 MiB.
pub const MAX_CACHED_BYTES: usize = 64 << 20;

/// Solved operating points of one run, shared by its worker threads.
pub struct OperatingPointCache {
    hashers: [RandomState; 2],
    inner: Mutex<Stored>,
}

impl Default for OperatingPointCache {
    fn default() -> Self {
        Self {
            hashers: [RandomState::new(), RandomState::new()],
            inner: Mutex::default(),
        }
    }
}

/// What identifies a model and parameters: the digest and the cheap exact checks.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Key {
    digest: [u64; 2],
    text_bytes: usize,
    dofs: usize,
    params: NewtonParams,
}

struct Entry {
    key: Key,
    point: OperatingPoint,
    bytes: usize,
    /// Tick of the last use (store or hit), for the LRU eviction.
    used: u64,
}

#[derive(Default)]
struct Stored {
    entries: Vec<Entry>,
    bytes: usize,
    tick: u64,
    hits: usize,
    solves: usize,
}

/// Counts of a cache's use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CacheStats {
    /// Points handed out from the cache.
    pub hits: usize,
    /// Points solved (stored or not).
    pub solves: usize,
    /// Points stored now.
    pub entries: usize,
    /// Estimated bytes of the stored points now.
    pub bytes: usize,
}

/// A [`fmt::Write`] sink feeding every byte written to two hashers and counting them.
struct DigestSink<H: Hasher> {
    h: [H; 2],
    bytes: usize,
}

impl<H: Hasher> fmt::Write for DigestSink<H> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        // `Hasher::write` is a byte stream: the split of the text into pieces
        // does not change the digest
        for h in &mut self.h {
            h.write(s.as_bytes());
        }
        self.bytes += s.len();
        Ok(())
    }
}

/// Estimated heap and inline size of an operating point [bytes]: its vectors'
/// lengths times their element sizes.
pub fn point_bytes(op: &OperatingPoint) -> usize {
    use std::mem::size_of;
    let s = &op.state;
    let vectors = (s.x.len() + s.u.len()) * size_of::<nalgebra::Vector3<f64>>()
        + s.r.len() * size_of::<nalgebra::Matrix3<f64>>();
    let joints: usize = op
        .constraints
        .list
        .iter()
        .map(|a| size_of_val(a) + a.joint.name.len())
        .sum();
    let released: usize = op
        .released
        .iter()
        .map(|r| size_of_val(r) + r.joint.len() + r.component.len())
        .sum();
    size_of::<OperatingPoint>() + vectors + op.gamma.len() * size_of::<f64>() + joints + released
}

impl OperatingPointCache {
    pub fn new() -> Self {
        Self::default()
    }

    fn key(&self, model: &Model, params: &NewtonParams) -> Key {
        let mut sink = DigestSink {
            h: [
                self.hashers[0].build_hasher(),
                self.hashers[1].build_hasher(),
            ],
            bytes: 0,
        };
        // writing into the sink cannot fail; a `Debug` impl that fails would only
        // shorten the text, which the length check then tells apart
        let _ = write!(sink, "{model:?}");
        let [a, b] = sink.h;
        Key {
            digest: [a.finish(), b.finish()],
            text_bytes: sink.bytes,
            dofs: model.dof_count(),
            params: *params,
        }
    }

    /// [`super::solve`]`(model, params)`, from the cache when the same model and
    /// parameters were solved recently. Two threads asking for the same new point
    /// at the same time both solve it (with the same result).
    pub fn solve(
        &self,
        model: &Model,
        params: &NewtonParams,
    ) -> Result<OperatingPoint, OperatingPointError> {
        let key = self.key(model, params);
        {
            let mut s = self.lock();
            s.tick += 1;
            let tick = s.tick;
            if let Some(e) = s.entries.iter_mut().find(|e| e.key == key) {
                e.used = tick;
                let op = e.point.clone();
                s.hits += 1;
                return Ok(op);
            }
        }
        let op = solve(model, params)?;
        let bytes = point_bytes(&op);
        let mut s = self.lock();
        s.solves += 1;
        if bytes <= MAX_CACHED_BYTES && !s.entries.iter().any(|e| e.key == key) {
            while s.entries.len() >= MAX_CACHED_POINTS || s.bytes + bytes > MAX_CACHED_BYTES {
                s.evict_oldest();
            }
            s.tick += 1;
            let used = s.tick;
            s.bytes += bytes;
            s.entries.push(Entry {
                key,
                point: op.clone(),
                bytes,
                used,
            });
        }
        Ok(op)
    }

    /// How often the cache answered and how often it solved, and what it holds.
    pub fn stats(&self) -> CacheStats {
        let s = self.lock();
        CacheStats {
            hits: s.hits,
            solves: s.solves,
            entries: s.entries.len(),
            bytes: s.bytes,
        }
    }

    /// The lock; a panic in another thread while it held the lock leaves only
    /// complete entries behind (every change is made after the solve, without a
    /// call that can panic between its steps), so the data stay usable.
    fn lock(&self) -> std::sync::MutexGuard<'_, Stored> {
        self.inner.lock().unwrap_or_else(|p| p.into_inner())
    }
}

impl Stored {
    /// Drops the least recently used entry (nothing if empty).
    fn evict_oldest(&mut self) {
        let oldest = self
            .entries
            .iter()
            .enumerate()
            .min_by_key(|(_, e)| e.used)
            .map(|(i, _)| i);
        if let Some(i) = oldest {
            let e = self.entries.swap_remove(i);
            self.bytes -= e.bytes;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::rotor::RootFreedom;
    use crate::model::samples;

    fn rotor(spin: f64) -> Model {
        samples::paper_flexible_rotor(
            RootFreedom::XAxis,
            spin,
            samples::PaperLoads::Follower.blade_loads(1.0),
        )
        .unwrap()
    }

    /// A cached point is bitwise the point a fresh solve gives, a changed model is
    /// solved again, and the counts say which happened.
    #[test]
    fn cached_points_are_the_fresh_points_and_keys_are_exact() {
        let model = rotor(std::f64::consts::PI);
        let params = NewtonParams::default();
        let cache = OperatingPointCache::new();
        let fresh = solve(&model, &params).unwrap();
        let a = cache.solve(&model, &params).unwrap();
        let b = cache.solve(&model, &params).unwrap();
        let st = cache.stats();
        assert_eq!((st.hits, st.solves, st.entries), (1, 1, 1));
        assert_eq!(st.bytes, point_bytes(&fresh));
        for op in [&a, &b] {
            assert_eq!(format!("{:?}", op.state), format!("{:?}", fresh.state));
            assert_eq!(op.gamma, fresh.gamma);
            assert_eq!(op.newton, fresh.newton);
            assert_eq!(op.released, fresh.released);
        }
        // the smallest change of the speed is another model
        let mut faster = model.clone();
        faster.spin.x = f64::from_bits(faster.spin.x.to_bits() + 1);
        let c = cache.solve(&faster, &params).unwrap();
        assert_eq!((cache.stats().hits, cache.stats().solves), (1, 2));
        let c_fresh = solve(&faster, &params).unwrap();
        assert_eq!(format!("{:?}", c.state), format!("{:?}", c_fresh.state));
        // other Newton parameters are another key too
        let loose = NewtonParams {
            tolerance: 1e-8,
            ..params
        };
        cache.solve(&model, &loose).unwrap();
        assert_eq!((cache.stats().hits, cache.stats().solves), (1, 3));
    }

    /// The digest is the text's: pieces written separately hash as the whole, and
    /// the byte count is the text's length.
    #[test]
    fn the_digest_streams_the_debug_text() {
        let cache = OperatingPointCache::new();
        let model = rotor(2.0);
        let text = format!("{model:?}");
        let k = cache.key(&model, &NewtonParams::default());
        assert_eq!(k.text_bytes, text.len());
        let mut sink = DigestSink {
            h: [
                cache.hashers[0].build_hasher(),
                cache.hashers[1].build_hasher(),
            ],
            bytes: 0,
        };
        let (head, tail) = text.split_at(text.len() / 3);
        sink.write_str(head).unwrap();
        sink.write_str(tail).unwrap();
        let [a, b] = sink.h;
        assert_eq!([a.finish(), b.finish()], k.digest);
        assert_ne!(k.digest[0], k.digest[1], "two independent hashers");
    }

    /// A 1000-row speed sweep (every point different) leaves a bounded cache, and
    /// a point used again soon after still comes from it. Uses a rigid 6-DOF model
    /// (fast Newton): the bound is on the entries, whatever their size.
    #[test]
    fn a_long_sweep_keeps_a_bounded_cache_and_repeats_still_hit() {
        let params = NewtonParams::default();
        let cache = OperatingPointCache::new();
        let body = |spin: f64| {
            samples::rigid_body(
                2.0,
                [1.0, 2.0, 3.0],
                nalgebra::Vector3::new(spin, 0.0, 0.0),
                samples::BodyFreedom::Free,
            )
            .unwrap()
        };
        let base = body(1.0);
        let mut peak = CacheStats::default();
        for k in 0..1000 {
            let m = body(1.0 + k as f64 * 1e-3);
            cache.solve(&m, &params).unwrap();
            // the second case of the same sweep value (another linearization)
            cache.solve(&m, &params).unwrap();
            let st = cache.stats();
            peak.entries = peak.entries.max(st.entries);
            peak.bytes = peak.bytes.max(st.bytes);
        }
        let st = cache.stats();
        assert_eq!((st.solves, st.hits), (1000, 1000));
        assert!(peak.entries <= MAX_CACHED_POINTS, "{peak:?}");
        assert_eq!(st.entries, MAX_CACHED_POINTS);
        let one = st.bytes / st.entries;
        assert!(peak.bytes <= MAX_CACHED_POINTS * one, "{peak:?}");
        // the most recent point is still there, the first one is gone
        cache.solve(&body(1.0 + 999.0 * 1e-3), &params).unwrap();
        assert_eq!(cache.stats().hits, 1001);
        cache.solve(&base, &params).unwrap();
        assert_eq!(cache.stats().solves, 1001);
    }

    /// Eviction keeps the byte count of the stored points.
    #[test]
    fn eviction_keeps_the_byte_count() {
        let params = NewtonParams::default();
        let cache = OperatingPointCache::new();
        let mut sizes = vec![];
        for spin in [1.0, 2.0, 3.0] {
            cache.solve(&rotor(spin), &params).unwrap();
            sizes.push(cache.stats().bytes);
        }
        let mut s = cache.lock();
        let total: usize = s.entries.iter().map(|e| e.bytes).sum();
        assert_eq!(total, s.bytes);
        s.evict_oldest();
        let left: Vec<u64> = s.entries.iter().map(|e| e.used).collect();
        assert_eq!(left.len(), 2);
        assert!(s.bytes < total);
        assert_eq!(sizes[0] * 3, sizes[2], "same model size, three points");
    }
}
