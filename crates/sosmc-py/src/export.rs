//! `sosmc.export(...)`: the design a firmware needs, as `sosmc export` writes it.

use pyo3::prelude::*;
use sosmc::Scenario;

/// The export of a scenario (JSON text; `None`: the paper's) in `format`
/// (`c`, `rust` or `json`), naming `source`. An unstable or diverging design
/// raises ValueError unless `force` (then the text is flagged).
#[pyfunction]
#[pyo3(signature = (text, format, source, force = false))]
pub fn export_design(
    py: Python<'_>,
    text: Option<&str>,
    format: &str,
    source: &str,
    force: bool,
) -> PyResult<String> {
    let fmt = sosmc_export::Format::from_name(format).map_err(super::value_error)?;
    let text = text.map(str::to_owned);
    let source = source.to_owned();
    py.detach(move || {
        let sc = match text {
            None => Scenario::default(),
            Some(t) => Scenario::from_json(&t).map_err(|e| e.to_string())?,
        };
        sosmc_export::export(&sc, &source, force).map(|e| e.render(fmt))
    })
    .map_err(super::value_error)
}
