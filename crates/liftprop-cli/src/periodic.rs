//! What the dynamic-response commands (`harmonic`, `transient`, `compare`)
//! share: the pipeline up to the natural modes about the steady state, and
//! the JSON and table forms of a periodic response (mean and harmonics of
//! the tip and r75 deflections and of the root loads).

use liftprop::airfoil::AirfoilModel;
use liftprop::beam::BeamModel;
use liftprop::case::Case;
use liftprop::inflow::Harmonics;
use liftprop::modal::Mode;
use liftprop::steady::SteadyElastic;
use serde_json::{Value, json};

use crate::BadInput;
use crate::table::Table;

/// Natural modes about the steady state used for Rayleigh damping (and, in
/// `harmonic`, the resonance warnings and the damped aeroelastic modes).
pub const MODE_COUNT: usize = 10;

/// Root load components: (JSON name, table label, index into the internal
/// loads [F_x, F_y, F_z, M_x, M_y, M_z], unit).
pub const ROOT_LOADS: [(&str, &str, usize, &str); 6] = [
    ("flap_bending", "flap bending M_y", 4, "N m"),
    ("lag_bending", "lag bending M_z", 5, "N m"),
    ("torque", "torque M_x", 3, "N m"),
    ("radial_force", "radial force F_x", 0, "N"),
    ("flap_shear", "flap shear F_z", 2, "N"),
    ("lag_shear", "lag shear F_y", 1, "N"),
];

/// Exit 2 unless the case rotates: `command` needs it, `why` says why.
pub fn need_rotation(case: &Case, command: &str, why: &str) -> Result<(), BadInput> {
    if case.operating.omega <= 0.0 {
        return Err(BadInput(format!(
            "{command} needs rotation: operating.omega is 0 ({why})"
        )));
    }
    Ok(())
}

/// The steady aeroelastic state and the natural modes about it: what every
/// dynamic response starts from.
pub struct Setup {
    pub airfoils: Vec<AirfoilModel>,
    pub model: BeamModel,
    pub state: SteadyElastic,
    pub modes: Vec<Mode>,
    /// How the modes were found.
    pub eigen_method: liftprop::modal::EigenMethod,
}

impl Setup {
    pub fn new(case: &Case) -> anyhow::Result<Setup> {
        let airfoils = liftprop::airfoil::load(case)?;
        let model = BeamModel::from_case(case);
        let state = liftprop::steady::elastic(
            case,
            &airfoils,
            &model,
            liftprop::steady::ElasticOptions::default(),
        )?;
        let modal = liftprop::modal::natural_modes_about(
            &model,
            state.structure.clone(),
            MODE_COUNT.min(model.dofs()),
        )?;
        Ok(Setup {
            airfoils,
            model,
            state,
            modes: modal.modes,
            eigen_method: modal.method,
        })
    }

    /// The warnings of the steady state, for stderr.
    pub fn warnings(&self) -> Vec<String> {
        let mut w: Vec<String> = self
            .state
            .aero
            .warnings
            .iter()
            .map(|w| format!("steady state: {w}"))
            .collect();
        w.extend(crate::modes::method_warning(&self.eigen_method).map(|x| format!("modes: {x}")));
        w
    }
}

/// The tip, r75 and root signals of a periodic response (harmonic or
/// transient): the six DOFs at the tip and at 75 % radius, and the root
/// loads [F_x, F_y, F_z, M_x, M_y, M_z].
#[derive(Clone, Copy)]
pub struct Periodic<'a> {
    pub tip: &'a [Harmonics; 6],
    pub r75: &'a [Harmonics; 6],
    pub root: &'a [Harmonics; 6],
}

impl<'a> Periodic<'a> {
    /// The harmonic orders 1..n.
    pub fn orders(&self) -> Vec<usize> {
        (1..=self.tip[2].amplitudes.len()).collect()
    }

    /// `tip`, `r75` and `root_loads` of the JSON documents.
    pub fn json_fields(&self, into: &mut serde_json::Map<String, Value>) {
        into.insert("tip".into(), dofs(self.tip));
        into.insert("r75".into(), dofs(self.r75));
        into.insert("root_loads".into(), root_loads(self.root));
    }
}

/// Amplitudes |x̂_i|.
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

pub fn amplitudes(h: &Harmonics) -> Vec<f64> {
    h.amplitudes.iter().map(|a| a.norm()).collect()
}

/// Phases arg x̂_i in degrees: x = mean + Σ |x̂_i| cos(iΨ + phase_i).
pub fn phases_deg(h: &Harmonics) -> Vec<f64> {
    h.amplitudes.iter().map(|a| a.arg().to_degrees()).collect()
}

/// `{mean, amplitude, phase_deg}` of a periodic signal.
pub fn signal(h: &Harmonics) -> Value {
    json!({
        "mean": h.mean,
        "amplitude": amplitudes(h),
        "phase_deg": phases_deg(h),
    })
}

/// `{mean, amplitude, phase_deg, alternating}` of a periodic load.
pub fn load_signal(h: &Harmonics) -> Value {
    let mut v = signal(h);
    v["alternating"] = json!(h.alternating());
    v
}

/// u_z, u_y, θ_x of the six DOFs.
pub fn dofs(d: &[Harmonics; 6]) -> Value {
    json!({
        "u_z": signal(&d[2]),
        "u_y": signal(&d[1]),
        "theta_x": signal(&d[3]),
    })
}

/// `root_loads`: one load signal per component of [`ROOT_LOADS`].
pub fn root_loads(root: &[Harmonics; 6]) -> Value {
    let mut m = serde_json::Map::new();
    for (name, _, c, _) in ROOT_LOADS {
        m.insert(name.to_string(), load_signal(&root[c]));
    }
    Value::Object(m)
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
