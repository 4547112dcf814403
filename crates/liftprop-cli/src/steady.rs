//! `liftprop steady`: the steady state (4.1), elastic or rigid blade.

use liftprop::case::Case;

use crate::table::Table;

pub fn run(case: &Case, rigid: bool, as_json: bool) -> anyhow::Result<()> {
    let run = liftprop::analyses::steady_state(case, rigid)?;
    let (s, elastic) = (run.aero(), run.elastic());
    for w in &s.warnings {
        errln!("warning: {w}");
    }
    if as_json {
        let doc = liftprop::schema::Steady::of(case, &run);
        outln!("{}", serde_json::to_string_pretty(&doc)?);
        return Ok(());
    }
    match elastic {
        None => {
            outln!("steady state of the rigid blade (fictive axisymmetric inflow, uniform λ₀ (28))")
        }
        Some(e) => outln!(
            "steady aeroelastic equilibrium (3) of the elastic blade: {} iterations, \
             relative change {:.1e}",
            e.iterations,
            e.residual
        ),
    }
    outln!();
    let mut t = Table::new(&["quantity", "value", "unit"], &[false, true, false]);
    let opt = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.4}"));
    for (q, v, u) in [
        ("thrust T", format!("{:.2}", s.thrust), "N"),
        ("torque Q", format!("{:.3}", s.torque), "N m"),
        ("power P", format!("{:.1}", s.power), "W"),
        ("thrust coefficient c_T", format!("{:.6}", s.ct), "-"),
        ("power coefficient c_P", format!("{:.6}", s.cp), "-"),
        ("inflow ratio λ₀ (28)", format!("{:.5}", s.lambda0), "-"),
        ("advance ratio μ (14)", format!("{:.4}", s.mu), "-"),
        (
            "axial advance ratio μ_z (24)",
            format!("{:.4}", s.mu_z),
            "-",
        ),
        ("figure of merit (hover)", opt(s.figure_of_merit), "-"),
        (
            "propulsive efficiency (axial)",
            opt(s.propulsive_efficiency),
            "-",
        ),
    ] {
        t.row(vec![q.to_string(), v, u.to_string()]);
    }
    out!("{}", t.render());
    outln!();
    let mut t = Table::new(
        &[
            "r [m]",
            "c [m]",
            "θ [°]",
            "Φ [°]",
            "α [°]",
            "c_l",
            "c_d",
            "c_lα",
            "α_z [°]",
            "w [m/s]",
            "Re",
            "M",
            "F",
            "dT/dr [N/m]",
        ],
        &[true; 14],
    );
    for x in &s.sections {
        t.row(vec![
            format!("{:.4}", x.r),
            format!("{:.4}", x.chord),
            format!("{:.2}", x.theta.to_degrees()),
            format!("{:.2}", x.phi.to_degrees()),
            format!(
                "{:.2}{}",
                x.alpha.to_degrees(),
                if x.post_stall { "*" } else { "" }
            ),
            format!("{:.4}", x.cl),
            format!("{:.5}", x.cd),
            format!("{:.3}", x.cl_alpha),
            format!("{:.2}", x.alpha_zero.to_degrees()),
            format!("{:.1}", x.w),
            format!("{:.3e}", x.reynolds),
            format!("{:.3}", x.mach),
            format!("{:.3}", x.loss),
            format!("{:.2}", x.thrust_per_length),
        ]);
    }
    out!("{}", t.render());
    if s.sections.iter().any(|x| x.post_stall) {
        outln!("* post-stall (outside the tabulated polar)");
    }
    Ok(())
}
