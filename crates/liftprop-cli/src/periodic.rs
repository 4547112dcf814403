//! What the dynamic-response commands (`harmonic`, `transient`, `compare`)
//! share: the rotation check and the table forms of a periodic response
//! (mean and harmonics of the tip and r75 deflections and of the root
//! loads); their JSON forms are the library's [`liftprop::schema`].

use liftprop::case::Case;
use liftprop::inflow::Harmonics;

pub use liftprop::analyses::Setup;
pub use liftprop::schema::{Periodic, ROOT_LOADS};

use crate::BadInput;
use crate::table::Table;

/// Exit 2 unless the case rotates: `command` needs it, `why` says why.
pub fn need_rotation(case: &Case, command: &str, why: &str) -> Result<(), BadInput> {
    if case.operating.omega <= 0.0 {
        return Err(BadInput(format!(
            "{command} needs rotation: operating.omega is 0 ({why})"
        )));
    }
    Ok(())
}

/// The fixed-frame hub harmonics worth showing: only multiples of the blade
/// count reach the hub, and of those only the ones the computed blade
/// harmonics 1..`n` determine. Returns each order with whether its in-plane
/// components (F_x, F_y, M_x, M_y) are complete: fixed-frame harmonic m of an
/// in-plane component comes from blade harmonics m ± 1, of an axial one
/// (F_z, M_z) from m, so at m = n the in-plane ones would need the blade's
/// (n + 1)P, which is not computed.
pub fn hub_orders(blades: usize, n: usize, available: usize) -> Vec<(usize, bool)> {
    let blades = blades.max(1);
    (1..=n.min(available))
        .filter(|m| m % blades == 0)
        .map(|m| (m, m < n))
        .collect()
}

/// A phase in degrees for a table cell ("-" for a vanishing amplitude).
pub fn phase_cell(h: &Harmonics, i: usize) -> String {
    let a = h.amplitudes[i];
    if a.norm() > 0.0 {
        format!("{:.1}", a.arg().to_degrees())
    } else {
        "-".into()
    }
}

/// Mean, amplitude and phase per harmonic of the tip u_z, u_y, θ_x and of
/// u_z at 75 % radius.
pub fn deflection_table(p: Periodic) -> Table {
    let mm = |x: f64| format!("{:.3}", 1e3 * x);
    let mut t = Table::new(
        &[
            "harmonic",
            "tip u_z [mm]",
            "phase [°]",
            "tip u_y [mm]",
            "phase [°]",
            "tip θ_x [°]",
            "phase [°]",
            "r75 u_z [mm]",
            "phase [°]",
        ],
        &[true; 9],
    );
    let (tip, r75) = (p.tip, p.r75);
    t.row(vec![
        "mean".into(),
        mm(tip[2].mean),
        String::new(),
        mm(tip[1].mean),
        String::new(),
        format!("{:.4}", tip[3].mean.to_degrees()),
        String::new(),
        mm(r75[2].mean),
        String::new(),
    ]);
    for (k, i) in p.orders().into_iter().enumerate() {
        t.row(vec![
            format!("{i}P"),
            mm(tip[2].amplitudes[k].norm()),
            phase_cell(&tip[2], k),
            mm(tip[1].amplitudes[k].norm()),
            phase_cell(&tip[1], k),
            format!("{:.4}", tip[3].amplitudes[k].norm().to_degrees()),
            phase_cell(&tip[3], k),
            mm(r75[2].amplitudes[k].norm()),
            phase_cell(&r75[2], k),
        ]);
    }
    t
}

/// Mean, alternating value and amplitude per harmonic of the root loads.
pub fn root_load_table(p: Periodic) -> Table {
    let mut header: Vec<String> = ["root load (rotating frame)", "unit", "mean", "alternating"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    header.extend(p.orders().iter().map(|i| format!("{i}P")));
    let hdr: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    let mut numeric = vec![true; hdr.len()];
    numeric[0] = false;
    numeric[1] = false;
    let mut t = Table::new(&hdr, &numeric);
    for (_, label, c, unit) in ROOT_LOADS {
        let h = &p.root[c];
        let mut row = vec![
            label.to_string(),
            unit.to_string(),
            format!("{:.2}", h.mean),
            format!("{:.2}", h.alternating()),
        ];
        row.extend(h.amplitudes.iter().map(|a| format!("{:.2}", a.norm())));
        t.row(row);
    }
    t
}
