//! Paper Tables 4–6: the three-bladed flexible rotor.
//!
//! Sketch: the rigid rotor plus three steel blades (6 m, 0.6 m × 0.2 m, 10 lumped
//! Euler–Bernoulli elements each) fixed to the bearings; no loads (Table 4), follower
//! loads Fx = 725 630 N, Fy = 439 010 N per blade (Table 5), constant-direction Fx
//! (Table 6). Goal: every row of the same kind as the paper (real pair / imaginary
//! pair / near zero), |λ| within 1 % of the paper where |λ_paper| ≥ 0.1, and the
//! entries the paper attributes to numerical error below 0.02. Tip deflections at
//! ω = 0 within 2 % of 0.2410 m / 0.01620 m. Source: paper Sec. 3.3; verified-facts.

mod common;
use common::*;
use rotorfrm::results::Status;

fn check_table(file: &str) {
    let (_, rows) = run(file);
    for r in &rows {
        let cmp = r.comparison.as_ref().unwrap();
        for (k, p) in r.paper.iter().enumerate() {
            let p = c(&p.0);
            let o = c(&cmp.matched[k].0);
            if p.norm() < 0.02 {
                assert!(
                    o.norm() < 0.02,
                    "{file} {} {:?} ω={}: noise entry {o} ≥ 0.02",
                    r.subcase,
                    r.include,
                    r.omega[0]
                );
            } else {
                let same_kind = (p.im.abs() > p.re.abs()) == (o.im.abs() > o.re.abs());
                assert!(
                    same_kind,
                    "{file} {} {:?}: kind differs: {o} vs {p}",
                    r.subcase, r.include
                );
                assert!(
                    (o.norm() - p.norm()).abs() <= 0.01 * p.norm(),
                    "{file} {} {:?} ω={}: {o} vs {p}",
                    r.subcase,
                    r.include,
                    r.omega[0]
                );
            }
        }
        assert!(
            cmp.row_status != Status::Deviation,
            "{file} {}: {:?}",
            r.subcase,
            cmp
        );
        assert!(r.max_residual < 1e-9, "residual {}", r.max_residual);
        // equilibrium to round-off: forces here are 1e5–1e6 N, stiffnesses EA/L ≈ 4e10 N/m
        assert!(
            r.newton_residual < 1e-2,
            "Newton residual {} N",
            r.newton_residual
        );
    }
}

#[test]
fn table4_no_external_forces() {
    check_table("table4_flexible_rotor.toml");
}

#[test]
fn table5_follower_forces() {
    check_table("table5_flexible_rotor_follower.toml");
}

#[test]
fn table6_constant_direction_forces() {
    check_table("table6_flexible_rotor_constant_direction.toml");
}

#[test]
fn tip_deflections_at_zero_speed_match_the_paper() {
    let (_, rows) = run("table5_flexible_rotor_follower.toml");
    let r = rows.iter().find(|r| r.omega[0] == 0.0).unwrap();
    let t = r.tip_deflection.unwrap();
    assert!((t.out_of_plane - 0.2410).abs() < 0.02 * 0.2410, "{t:?}");
    assert!((t.in_plane - 0.01620).abs() < 0.02 * 0.01620, "{t:?}");
    // the in-plane follower loads drive the rotor: the released lock carries 3 × 1.405e6 N·m
    let q: f64 = r
        .released
        .iter()
        .filter(|x| x.component == "rx")
        .map(|x| x.value)
        .sum();
    assert!(
        (q.abs() - 3.0 * 439_010.0 * 3.2).abs() < 0.01 * 3.0 * 1.405e6,
        "driving torque {q}"
    );
}
