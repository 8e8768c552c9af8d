//! Derives this loop's ITAE- and IAE-optimal shapes (the constants in
//! `control::shape`): Nelder–Mead on the quadrature of the linear on-surface
//! loop, from the standard ITAE form; then every known shape's IAE and ITAE at
//! ω0 = 1 (IAE scales as 1/ω0, ITAE as 1/ω0²).
//! `cargo run --release -p sosmc --example derive_shapes`
use sosmc::control::linear_step::{Criterion, Loop, optimal_shape, shape_cost};
use sosmc::control::shape::ShapeName;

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
    println!("\nshape          a2      a1      IAE held  ITAE held  IAE ff  ITAE ff  (ω0 = 1)");
    for n in ShapeName::all() {
        let [a2, a1] = n.coefficients();
        let f = |l, c| shape_cost(a2, a1, l, c);
        println!(
            "{:<13} {a2:.4}  {a1:.4}  {:.4}    {:.4}     {:.4}  {:.4}",
            n.name(),
            f(Loop::Held, Criterion::Iae),
            f(Loop::Held, Criterion::Itae),
            f(Loop::FedForward, Criterion::Iae),
            f(Loop::FedForward, Criterion::Itae)
        );
    }
}
