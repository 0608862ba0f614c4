#!/usr/bin/env python3
"""CPU of `report` by pipeline stage, from a sampled call-graph profile.

    perf record -F 120 --call-graph dwarf,32768 -o target/report.perf \
        target/release/report --out target/report-profile
    perf script -i target/report.perf -F ip,sym > target/report.stacks
    python3 bench/report_profile.py target/report.stacks

A sample counts for a stage when any frame of its stack is in that stage's
function (stages nest: the dense QZ cross-check is part of the eigen stage, the
sparse LU of Newton part of Newton), so the column does not sum to 100 %.
"""
import collections
import sys

# (stage, substring of a frame's symbol)
STAGES = [
    ("Newton (operating point)", "operating_point::newton"),
    ("  its sparse LU", "operating_point::newton", "SparseLu"),
    ("  its tangent assembly", "operating_point::newton", "consistent_tangent"),
    ("linearization", "linearize::linearize"),
    ("MBC", "transform::mbc"),
    ("eigen: dense deflated solve", "eigen::dense::deflated_with"),
    ("  its inverse-iteration refinement", "eigen::dense::deflated_with", "inverse_iteration::refine_dense_pairs"),
    ("eigen: QZ cross-check", "analysis::check::qz_deviation"),
    ("eigen: Krylov-Schur path", "eigen::sparse::free_rotation_krylov"),
    ("sparse LU (anywhere)", "SparseLu"),
    ("Ruiz balancing", "Triplets::ruiz"),
    ("triplet -> CSC", "Triplets::to_sparse"),
    ("time integration", "integrate::experiment::simulate"),
    ("speed-mode analysis", "speed_mode::speed_mode"),
    ("figures, pages, JSON", "report::generate::paper_figures", "document::to_", "serde_json"),
]


def stacks(path):
    cur = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line:
                if cur:
                    yield cur
                cur = []
                continue
            parts = line.split(" ", 1)
            cur.append(parts[1] if len(parts) > 1 else "?")
    if cur:
        yield cur


def main():
    all_stacks = list(stacks(sys.argv[1]))
    n = len(all_stacks)
    print(f"{n} samples")
    for stage in STAGES:
        name, pats = stage[0], stage[1:]
        if name.startswith("  "):
            # a sub-stage: the first pattern is the parent, the second the child
            hit = sum(
                1
                for s in all_stacks
                if any(pats[0] in f for f in s) and any(pats[1] in f for f in s)
            )
        else:
            hit = sum(1 for s in all_stacks if any(any(p in f for p in pats) for f in s))
        print(f"{name:40s} {100.0 * hit / max(n, 1):5.1f} %")


if __name__ == "__main__":
    main()
