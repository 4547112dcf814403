//! The XFOIL polar parser and the interpolants built on its table: any
//! bytes give a table or a `PolarFileError`, a table gives a polar or an
//! `AirfoilError`, and a polar gives finite coefficients at any angle.
#![no_main]

use libfuzzer_sys::fuzz_target;
use liftprop::airfoil::{AirfoilModel, Polar, PolarSet, plausibility, xfoil};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let Ok(table) = xfoil::parse(&text, "fuzz.pol") else {
        return;
    };
    let Ok(polar) = Polar::new(table, "fuzz.pol") else {
        return;
    };
    for deg in [-180.0, -90.0, -30.0, -5.0, 0.0, 0.5, 7.0, 45.0, 179.0] {
        let c = polar.eval(f64::to_radians(deg));
        assert!(
            c.cl.is_finite() && c.cd.is_finite() && c.cm.is_finite(),
            "non-finite coefficients at {deg}°: {c:?}"
        );
    }
    if let Ok(set) = PolarSet::new(vec![polar]) {
        let model = AirfoilModel::Tables(set);
        let _ = model.coefficients(0.1, 1e5, 0.3);
        let _ = model.zero_lift_angle(1e5, 0.3);
        let _ = plausibility(&[model], &["fuzz"]);
    }
});
