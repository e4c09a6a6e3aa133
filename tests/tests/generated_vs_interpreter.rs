//! Generated code == interpreter to 1e-12 on 1,000 random configurations per built-in robot:
//! FK, Jacobian, determinant and the partial chains of the `[ik]` section.

use kinematics::Kinematics;
use kinematics_tests::{random_q, rng};

const SAMPLES: usize = 1000;
const TOL: f64 = 1e-12;

#[test]
fn every_builtin_agrees_with_the_interpreter() {
    for builtin in robots::BUILTIN {
        let generated = builtin.generated;
        let interpreted = builtin.interpreted();
        assert_eq!(
            generated.model(),
            interpreted.model(),
            "{}: model",
            builtin.name
        );
        let n = generated.dof();
        let mut rng = rng(0x5eed ^ n as u64);
        let mut jg = vec![0.0; 6 * n];
        let mut ji = vec![0.0; 6 * n];
        for _ in 0..SAMPLES {
            let q = random_q(generated.model(), &mut rng);
            let tg = generated.fk_unchecked(&q);
            let ti = interpreted.fk_unchecked(&q);
            assert!(
                (tg - ti).abs().max() < TOL,
                "{}: FK at {q:?}\n{tg}\n{ti}",
                builtin.name
            );
            generated.jacobian_unchecked(&q, &mut jg);
            interpreted.jacobian_unchecked(&q, &mut ji);
            for (k, (a, b)) in jg.iter().zip(&ji).enumerate() {
                assert!(
                    (a - b).abs() < TOL,
                    "{}: J[{}][{}] {a} vs {b} at {q:?}",
                    builtin.name,
                    k % 6,
                    k / 6
                );
            }
            if n == 6 {
                let dg = generated.det_unchecked(&q);
                let di = interpreted.det_unchecked(&q);
                assert!(
                    (dg - di).abs() < TOL * (1.0 + di.abs()),
                    "{}: det {dg} vs {di} at {q:?}",
                    builtin.name
                );
            }
            let fg = generated.forearm_unchecked(&q);
            let fi = interpreted.forearm_unchecked(&q);
            assert_eq!(
                fg.is_some(),
                fi.is_some(),
                "{}: forearm chain presence",
                builtin.name
            );
            if let (Some(a), Some(b)) = (fg, fi) {
                assert!((a - b).abs().max() < TOL, "{}: forearm chain", builtin.name);
                let wa = generated.wrist_unchecked(&q).unwrap();
                let wb = interpreted.wrist_unchecked(&q).unwrap();
                assert!((wa - wb).abs().max() < TOL, "{}: wrist chain", builtin.name);
                assert!(
                    (a * wa - ti).abs().max() < 1e-12,
                    "{}: forearm * wrist == fk",
                    builtin.name
                );
            }
        }
    }
}
