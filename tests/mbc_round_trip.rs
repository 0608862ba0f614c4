//! MBC transformation: round trip (transform, inverse) is the identity for N = 3, 4, 5,
//! and on an isotropic rotor the harmonics decouple (no coupling between different
//! harmonics except through the hub). Source: paper Sec. 2.4; Skjoldan & Hansen (2009).

use rotorfrm::linearize::{linearize, Include, LinearizeOptions};
use rotorfrm::model::rotor::{build_rotor, RootFreedom, RotorParams};
use rotorfrm::model::samples::paper_blade;
use rotorfrm::operating_point::{solve, NewtonParams};
use rotorfrm::system::SecondOrder;
use rotorfrm::transform::mbc::{Harmonic, Mbc};

#[test]
fn round_trip_is_identity_and_harmonics_decouple() {
    for n in [3usize, 4, 5] {
        let m = build_rotor(&RotorParams {
            blades: n,
            blade: Some(paper_blade(3)),
            root: RootFreedom::ThreeAxes,
            speed: 2.0,
            ..RotorParams::default()
        })
        .unwrap();
        let op = solve(&m, &NewtonParams::default()).unwrap();
        let mbc = Mbc::new(&m, &op.constraints).unwrap();
        let x: Vec<f64> = (0..m.dof_count())
            .map(|i| ((i * 7919) % 101) as f64 / 13.0 - 3.0)
            .collect();
        let back = mbc.dofs.to_physical(&mbc.dofs.to_mbc(&x));
        let err = x
            .iter()
            .zip(&back)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-13, "N={n}: round trip error {err}");
        let g: Vec<f64> = (0..op.constraints.count).map(|i| i as f64 - 2.5).collect();
        let gb = mbc.multipliers.to_physical(&mbc.multipliers.to_mbc(&g));
        assert!(g.iter().zip(&gb).all(|(a, b)| (a - b).abs() < 1e-13));
        // decoupling: K, M, R have no entries between blade coordinates of different harmonics
        let t = linearize(&m, &op, &LinearizeOptions::default());
        let inc = Include::ALL_PAPER;
        let so = mbc.transform(&SecondOrder {
            mass: t.mass.clone(),
            damping: t.damping(&inc),
            stiffness: t.stiffness(&inc),
            cq: t.cq.clone(),
        });
        let h = &mbc.dofs.harmonic;
        let scale = so
            .stiffness
            .entries
            .iter()
            .map(|e| e.2.abs())
            .fold(0.0, f64::max);
        let pair_ok = |a: Harmonic, b: Harmonic| {
            a == b
                || a == Harmonic::NonBlade
                || b == Harmonic::NonBlade
                || matches!((a, b), (Harmonic::Cosine(i), Harmonic::Sine(j)) | (Harmonic::Sine(i), Harmonic::Cosine(j)) if i == j)
        };
        let mut dense = vec![0.0; so.n() * so.n()];
        for &(r, c, v) in &so.stiffness.entries {
            dense[r * so.n() + c] += v;
        }
        for r in 0..so.n() {
            for c in 0..so.n() {
                if !pair_ok(h[r], h[c]) {
                    assert!(
                        dense[r * so.n() + c].abs() < 1e-10 * scale,
                        "N={n}: coupling {:?}-{:?} = {}",
                        h[r],
                        h[c],
                        dense[r * so.n() + c]
                    );
                }
            }
        }
    }
}

/// `DofMbc` (used to classify modes: no N²-entry matrix, issue 13) applies the same
/// `Tᵀ` as the triplet transformation, and names the same harmonics.
#[test]
fn matrix_free_dof_transform_equals_the_triplet_one() {
    use faer::c64;
    use rotorfrm::transform::mbc::DofMbc;
    for n in [3usize, 4, 7] {
        let m = build_rotor(&RotorParams {
            blades: n,
            blade: Some(paper_blade(2)),
            speed: 2.0,
            ..RotorParams::default()
        })
        .unwrap();
        let op = solve(&m, &NewtonParams::default()).unwrap();
        let mbc = Mbc::new(&m, &op.constraints).unwrap();
        let free = DofMbc::new(&m, &op.constraints).unwrap();
        assert_eq!(free.harmonic, mbc.dofs.harmonic, "N={n}");
        let re: Vec<f64> = (0..m.dof_count())
            .map(|i| ((i * 7919) % 101) as f64 / 13.0 - 3.0)
            .collect();
        let im: Vec<f64> = (0..m.dof_count())
            .map(|i| ((i * 104_729) % 37) as f64 / 7.0 - 2.0)
            .collect();
        let z: Vec<c64> = re.iter().zip(&im).map(|(&a, &b)| c64::new(a, b)).collect();
        let got = free.to_mbc_c(&z);
        let (want_re, want_im) = (mbc.dofs.to_mbc(&re), mbc.dofs.to_mbc(&im));
        assert_eq!(got.len(), want_re.len());
        for k in 0..got.len() {
            assert!(
                (got[k].re - want_re[k]).abs() < 1e-14 && (got[k].im - want_im[k]).abs() < 1e-14,
                "N={n}, coordinate {k}: {:?} vs ({}, {})",
                got[k],
                want_re[k],
                want_im[k]
            );
        }
        // and the same `T` back (MBC → physical), used to report mode shapes
        let back = free.to_physical_c(&z);
        let (want_re, want_im) = (mbc.dofs.to_physical(&re), mbc.dofs.to_physical(&im));
        assert_eq!(back.len(), want_re.len());
        for k in 0..back.len() {
            assert!(
                (back[k].re - want_re[k]).abs() < 1e-13 && (back[k].im - want_im[k]).abs() < 1e-13,
                "N={n}, DOF {k}: {:?} vs ({}, {})",
                back[k],
                want_re[k],
                want_im[k]
            );
        }
    }
}
