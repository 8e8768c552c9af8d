//! A batch's rows are the same whether its runs fly one at a time or in
//! lockstep groups: a Monte Carlo study (with wind, noise seeds, diverging
//! draws) and a pole sweep (unstable cells, diverging cells), every field of
//! every row equal, in order.

use sosmc::batch::{self, Spec, Status, Variant};
use sosmc::sweep::{Axis, Sweep};
use sosmc::{MonteCarlo, Preset, Scenario};

fn short(p: Preset, duration: f64) -> Scenario {
    let mut sc = Scenario::default().with_preset(p);
    sc.duration = duration;
    sc
}

/// Rows compared through Debug, which prints every f64 to its bits (NaN too).
fn same(a: &[batch::Row], b: &[batch::Row]) {
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        assert_eq!(format!("{x:?}"), format!("{y:?}"), "run {}", x.run);
    }
}

#[test]
fn monte_carlo_rows_are_the_scalar_rows() {
    let mut noisy = short(Preset::S33, 6.0);
    noisy.noise.sigma_angle = 0.002;
    noisy.noise.sigma_position = 0.01;
    let mut mc = MonteCarlo::new(
        11,
        60.0,
        7,
        vec![
            Variant {
                name: "reference".into(),
                scenario: short(Preset::Reference, 5.0),
            },
            Variant {
                name: "noisy".into(),
                scenario: noisy,
            },
            Variant {
                name: "eq19".into(),
                scenario: short(Preset::Eq19Complex, 4.0),
            },
        ],
    );
    mc.wind = 1.5;
    mc.vary_noise = true;
    let spec = Spec::MonteCarlo(mc);
    let all: Vec<usize> = (0..spec.len()).collect();
    let scalar = batch::run_serial_lanes(&spec, all.iter().copied(), 1);
    for lanes in [4, 2] {
        same(
            &batch::run_serial_lanes(&spec, all.iter().copied(), lanes),
            &scalar,
        );
    }
    // A subset out of order gives the same rows as the whole, in its order.
    let pick = [9, 2, 30, 4, 5, 17];
    let some = batch::run_serial_lanes(&spec, pick, 4);
    let want: Vec<_> = pick.iter().map(|&i| scalar[i].clone()).collect();
    same(&some, &want);
    same(&batch::run_serial(&spec, all.iter().copied()), &scalar);
}

#[test]
fn sweep_rows_are_the_scalar_rows() {
    let axis = |s: &str| Axis::parse(s).unwrap_or_else(|e| panic!("{s}: {e}"));
    let spec = Spec::Sweep(Box::new(Sweep {
        base: short(Preset::Reference, 4.0),
        x: axis("real=0.3:-8:5"),
        y: axis("re=0.3:-8:4"),
        hold: vec![(sosmc::sweep::Param::Im, 3.0)],
    }));
    let all: Vec<usize> = (0..spec.len()).collect();
    let scalar = batch::run_serial_lanes(&spec, all.iter().copied(), 1);
    let kinds: std::collections::BTreeSet<&str> = scalar.iter().map(|r| r.status.name()).collect();
    assert!(
        kinds.contains(Status::Ok.name()) && kinds.len() > 1,
        "the grid must hold flying and failing cells: {kinds:?}"
    );
    same(
        &batch::run_serial_lanes(&spec, all.iter().copied(), 4),
        &scalar,
    );
}
