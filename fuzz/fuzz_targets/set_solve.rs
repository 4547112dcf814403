//! Random `--set KEY=VALUE` lines (one per line of the input) applied to the
//! built-in example, then, for a valid case of moderate size, the steady
//! aeroelastic solution and the natural modes about it: a result or an
//! error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use liftprop::case::{Case, Override};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let overrides: Vec<Override> = text
        .lines()
        .take(8)
        .filter_map(|l| match l.strip_prefix('-') {
            Some(key) => Override::unset(key).ok(),
            None => Override::parse(l).ok(),
        })
        .collect();
    let Ok(case) = Case::example(&overrides) else {
        return;
    };
    // Keep one run short (a large mesh is valid but slow, not a finding).
    if case.structure.elements > 40 || case.analysis.sections > 80 {
        return;
    }
    let Ok(airfoils) = liftprop::airfoil::load(&case) else {
        return;
    };
    let model = liftprop::beam::BeamModel::from_case(&case);
    let Ok(state) = liftprop::steady::elastic(
        &case,
        &airfoils,
        &model,
        liftprop::steady::ElasticOptions::default(),
    ) else {
        return;
    };
    let _ = liftprop::modal::natural_modes_about(&model, state.structure.clone(), 6.min(model.dofs()));
});
