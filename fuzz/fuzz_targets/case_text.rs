//! Case text in the three formats (the first byte chooses TOML, JSON or
//! YAML): parsing, typing and validation, and the derived quantities of a
//! valid case, must return a result or a `CaseError`, never panic.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use liftprop::case::{Case, Format};

fuzz_target!(|data: &[u8]| {
    let Some((&first, rest)) = data.split_first() else {
        return;
    };
    let format = match first % 3 {
        0 => Format::Toml,
        1 => Format::Json,
        _ => Format::Yaml,
    };
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    if let Ok(case) = Case::from_text(text, format, "fuzz", Path::new("/nonexistent"), &[]) {
        let _ = case.derived();
        let _ = case.warnings();
    }
});
