//! The benchmarks' hand-written PUMA 560 FK is only a fair reference if it is right:
//! it must equal the interpreter (and so the generated code) everywhere.

#[path = "../benches/support/puma_hand.rs"]
mod puma_hand;

use kinematics::Kinematics;

#[test]
fn hand_written_puma_fk_equals_interpreter() {
    let interpreted = robots::find("puma560").unwrap().interpreted();
    let mut x = 0.3f64;
    for _ in 0..500 {
        let mut q = [0.0; 6];
        for v in &mut q {
            // A simple deterministic sequence covering [-π, π).
            x = (x * 7.31 + 0.917).fract();
            *v = (x - 0.5) * std::f64::consts::TAU;
        }
        let hand = puma_hand::puma_fk_hand(&q);
        let t = interpreted.fk_unchecked(&q);
        for r in 0..3 {
            for c in 0..4 {
                assert!(
                    (hand[r * 4 + c] - t[(r, c)]).abs() < 1e-12,
                    "({r},{c}) at {q:?}"
                );
            }
        }
    }
}
