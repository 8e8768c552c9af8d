//! The paper's run (50 s, RK4, dt = 1 ms, Φ = 0.05): the figure the speed goal is stated in.
//! `cargo bench -p sosmc` (native only; criterion does not build for wasm32).

#[cfg(not(target_arch = "wasm32"))]
mod native {
    use criterion::{Criterion, criterion_group};
    use std::hint::black_box;

    fn paper_run(c: &mut Criterion) {
        let sc = sosmc::Scenario::default();
        c.bench_function("paper_run_rk4_1ms", |b| {
            b.iter(|| sosmc::run(black_box(&sc)).map(|r| r.metrics.rmse.x))
        });
    }

    criterion_group! {
        name = benches;
        config = Criterion::default().sample_size(30);
        targets = paper_run
    }
}

#[cfg(not(target_arch = "wasm32"))]
criterion::criterion_main!(native::benches);

#[cfg(target_arch = "wasm32")]
fn main() {}
