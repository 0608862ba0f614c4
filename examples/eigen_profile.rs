//! Times the parts of the free-rotation Krylov–Schur eigen stage (development aid).
use faer::c64;
use rotorfrm::eigen::krylov_schur::{krylov_schur, KrylovSchurParams, ShiftInvertOperator};
use rotorfrm::eigen::sparse::{constraint_rank, free_rotation_krylov, FreeRotationParams};
use rotorfrm::linearize::{linearize, Include, LinearizeOptions};
use rotorfrm::model::rotor::{build_rotor, RootFreedom, RotorParams};
use rotorfrm::model::samples::{paper_blade, PaperLoads};
use rotorfrm::operating_point::{solve, NewtonParams};
use rotorfrm::system::SecondOrder;
use std::time::Instant;

fn main() -> anyhow::Result<()> {
    let els: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    for el in els {
        let model = build_rotor(&RotorParams {
            root: RootFreedom::XAxis,
            speed: std::f64::consts::PI,
            loads: PaperLoads::Follower.blade_loads(1.0),
            blade: Some(paper_blade(el)),
            ..RotorParams::default()
        })?;
        let op = solve(&model, &NewtonParams::default())?;
        let terms = linearize(&model, &op, &LinearizeOptions::default());
        let inc = Include::ALL_PAPER;
        let so = SecondOrder {
            mass: terms.mass.clone(),
            damping: terms.damping(&inc),
            stiffness: terms.stiffness(&inc),
            cq: terms.cq.clone(),
        };
        let tm =
            |name: &str, t: Instant| eprintln!("  {name:28} {:8.4} s", t.elapsed().as_secs_f64());
        eprintln!("{el} elements");
        for _ in 0..2 {
            let t = Instant::now();
            let k = free_rotation_krylov(&so, 2, &FreeRotationParams::default())?;
            tm("free_rotation_krylov", t);
            let t = Instant::now();
            free_rotation_krylov(
                &so,
                2,
                &FreeRotationParams {
                    condition: false,
                    ..Default::default()
                },
            )?;
            tm("  without condition", t);
            eprintln!(
                "  opapps {} left {}",
                k.operator_applications, k.left_operator_applications
            );
        }
        let t = Instant::now();
        let (a, e) = so.descriptor();
        tm("descriptor", t);
        let t = Instant::now();
        let (asp, esp) = (a.to_sparse(), e.to_sparse());
        tm("2x to_sparse", t);
        let t = Instant::now();
        let _ = (a.norm_inf(), e.norm_inf());
        tm("2x norm_inf", t);
        let t = Instant::now();
        let (dr, dc) = a.ruiz(&e, 8);
        tm("ruiz", t);
        let t = Instant::now();
        let (ab, eb) = (
            a.scaled(&dr, &dc).to_sparse(),
            e.scaled(&dr, &dc).to_sparse(),
        );
        tm("scaled to_sparse x2", t);
        let t = Instant::now();
        let _ = constraint_rank(&so.cq)?;
        tm("constraint_rank", t);
        let t = Instant::now();
        let mut opx = ShiftInvertOperator::new(ab.as_ref(), eb.as_ref(), c64::new(0.05, 0.0))?;
        tm("operator (assemble + LU)", t);
        let mut y = vec![1.0; asp.nrows()];
        let t = Instant::now();
        opx.solve_in_place_real(&mut y);
        tm("one solve", t);
        let t = Instant::now();
        let r = krylov_schur(
            &ab,
            &eb,
            &KrylovSchurParams {
                nev: 6,
                shift: c64::new(0.05, 0.0),
                ncv: Some(12),
                ..Default::default()
            },
        )?;
        tm("krylov_schur nev 6", t);
        eprintln!(
            "  opapps {} restarts {}",
            r.operator_applications, r.restarts
        );
        let t = Instant::now();
        let mut sh = a.scaled(&dr, &dc);
        sh.add_scaled(&e.scaled(&dr, &dc), -0.05);
        let shs = sh.to_sparse();
        tm("A - sE triplets to_sparse", t);
        let t = Instant::now();
        let lu = rotorfrm::linalg::sparse_lu::SparseLu::new(shs.as_ref())?;
        tm("SparseLu::new", t);
        eprintln!("  border {}", lu.border_size());
        let t = Instant::now();
        let _ = shs.sp_lu();
        tm("plain sp_lu", t);
        let _ = (asp, esp);
    }
    Ok(())
}
