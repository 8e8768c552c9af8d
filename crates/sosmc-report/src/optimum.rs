//! The runs behind the verdict on "optimum": the two questions the word can
//! ask of a characteristic equation, each answered on the paper's scenario.
//!
//! 1. **The optimum shape at a fixed speed** (what the paper's title claims,
//!    asked so that speed cannot win it): [`sosmc::shape_search`] at the
//!    reference's ω0 = 2, priced by tracking (RMSE x + RMSE y), from every
//!    prototype and preset shape.
//! 2. **The fastest design within the bounds** (what a user flying it
//!    wants): [`sosmc::fastest`], every shape's largest ω0 with peak |φ|,
//!    |θ| ≤ [`MAX_TILT`], and how well it tracks there: the shapes compared at
//!    an equal tilt budget.

use sosmc::batch::{Row, Spec};
use sosmc::control::shape::{self, ShapeName};
use sosmc::cost::Cost;
use sosmc::fastest::{Bounds, Fastest, Range, fastest};
use sosmc::shape_search::{ShapeFound, ShapeSearch, optimum_shape};
use sosmc::{Preset, Scenario};

/// The tilt bound of question 2, rad.
pub const MAX_TILT: f64 = 0.1;
/// The cost of question 1.
pub const COST: &str = "rmse.x + rmse.y";
/// Flights of question 1's search, the candidates' included.
pub const EVALS: usize = 40;

/// Both answers.
#[derive(Clone, Debug)]
pub struct OptimumRuns {
    pub omega0: f64,
    pub at_speed: ShapeFound,
    pub fastest: Vec<Fastest>,
}

/// Answers both questions on `base`.
pub fn gather(base: &Scenario, runner: &dyn Fn(&Spec) -> Vec<Row>) -> Result<OptimumRuns, String> {
    let omega0 = shape::omega0(&Preset::Reference.design().cubic());
    let mut quiet = base.clone();
    quiet.record_every = u32::MAX;
    quiet.controller.kind = sosmc::ControllerKind::Sosmc;
    let s = ShapeSearch {
        base: quiet.clone(),
        omega0,
        cost: Cost::parse(COST)?,
        max_evals: EVALS,
        constraints: Default::default(),
    };
    let at_speed = optimum_shape(&s, runner)?;
    let shapes: Vec<(String, [f64; 2])> = ShapeName::all()
        .into_iter()
        .map(|n| (n.name().to_string(), n.coefficients()))
        .collect();
    let fastest = fastest(
        &quiet,
        &shapes,
        &Bounds {
            max_tilt: MAX_TILT,
            realisable: false,
            settled: false,
        },
        &Range::default(),
        runner,
    )?;
    Ok(OptimumRuns {
        omega0,
        at_speed,
        fastest,
    })
}
