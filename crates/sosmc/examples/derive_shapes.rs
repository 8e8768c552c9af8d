//! Derives this loop's ITAE- and IAE-optimal shapes (the constants in
//! `control::shape`): Nelder–Mead on the quadrature of the linear on-surface
//! loop, from the standard ITAE form. `cargo run --release -p sosmc --example derive_shapes`
use sosmc::control::linear_step::{Criterion, Loop, optimal_shape};

fn main() {
    for (name, l, c) in [
        ("ITAE_OPT", Loop::Held, Criterion::Itae),
        ("IAE_OPT", Loop::Held, Criterion::Iae),
        ("ITAE_OPT_FF", Loop::FedForward, Criterion::Itae),
    ] {
        let (x, cost) = optimal_shape(l, c, [1.75, 2.15]);
        println!("{name}: [{:.6}, {:.6}] cost {cost:.8}", x[0], x[1]);
    }
    // The fed-forward loop has no IAE optimum at fixed ω0 (IAE → 0 as a1 → ∞):
    // the same search from the ITAE form runs off to a1 ≈ 1e6.
}
