//! The report's section stresses and Goodman fatigue check: tables, CSV,
//! the Goodman (Haigh) diagram and the SF < 1 warnings.

use std::fmt::Write as _;

use liftprop::case::Case;
use liftprop::fatigue::{self, Goodman};
use liftprop::inflow::Harmonics;
use liftprop::schema::stress::StressDoc;
use liftprop::stress::{self, NodeStress};

use crate::plots::{self, Plot, Series, Style};

/// The stresses of the run: harmonic result at every node, the transient's
/// at the root, and the Goodman check when the case gives `[fatigue]`.
pub struct Stresses {
    /// The stress points' names, in the case's order.
    pub names: Vec<String>,
    /// From the harmonic result (mean and 1..nP), per node.
    pub harmonic: Vec<NodeStress>,
    /// From the transient's root loads, per point.
    pub transient_root: Vec<Harmonics>,
    /// The Goodman check of the harmonic stresses.
    pub goodman: Option<Goodman>,
}

impl Stresses {
    /// `None` when the case has no stress points.
    pub fn of(
        case: &Case,
        model: &liftprop::beam::BeamModel,
        h: &liftprop::harmonic::HarmonicResponse,
        t: &liftprop::transient::TransientResponse,
    ) -> Option<Stresses> {
        if case.stress_points.is_empty() {
            return None;
        }
        let harmonic = stress::recover(case, model, h.nodes.iter().map(|n| &n.internal));
        let goodman = case.fatigue.map(|f| fatigue::check(&harmonic, &f));
        Some(Stresses {
            names: case.stress_points.iter().map(|p| p.name.clone()).collect(),
            transient_root: stress::at_root(case, model, &t.root),
            harmonic,
            goodman,
        })
    }

    /// One warning per station and point with SF < 1.
    pub fn warnings(&self) -> Vec<String> {
        let Some(g) = &self.goodman else {
            return Vec::new();
        };
        g.failing()
            .map(|p| {
                format!(
                    "fatigue: Goodman safety factor {:.2} < 1 at {} (s = {:.3} m): σ_m = {:.1} MPa, \
                     σ_a = {:.1} MPa exceed the allowable (k S_e = {:.0} MPa, S_u = {:.0} MPa)",
                    p.safety_factor,
                    self.names[p.point],
                    p.s,
                    1e-6 * p.sigma_mean,
                    1e-6 * p.sigma_alternating,
                    1e-6 * g.material.knock_down * g.material.endurance_limit,
                    1e-6 * g.material.ultimate_strength
                )
            })
            .collect()
    }

    /// The critical location as one line.
    pub fn critical_line(&self) -> Option<String> {
        let g = self.goodman.as_ref()?;
        let c = g.critical_point()?;
        Some(format!(
            "worst Goodman safety factor {:.2} at {}, s = {:.3} m (σ_m {:.1} MPa, σ_a {:.1} MPa)",
            c.safety_factor,
            self.names[c.point],
            c.s,
            1e-6 * c.sigma_mean,
            1e-6 * c.sigma_alternating
        ))
    }

    /// `stress.csv`: per node and point the mean and alternating stress
    /// (and the safety factor with `[fatigue]`).
    pub fn csv(&self) -> String {
        let mut s = String::from("s_m,point,sigma_mean_mpa,sigma_alternating_mpa,safety_factor\n");
        for (j, n) in self.harmonic.iter().enumerate() {
            for (k, h) in n.sigma.iter().enumerate() {
                let sf = self
                    .goodman
                    .as_ref()
                    .and_then(|g| g.points.iter().find(|p| p.node == j && p.point == k))
                    .map_or(String::new(), |p| format!("{:.4}", p.safety_factor));
                let _ = writeln!(
                    s,
                    "{:.4},{},{:.4},{:.4},{sf}",
                    n.s,
                    self.names[k],
                    1e-6 * h.mean,
                    1e-6 * h.alternating()
                );
            }
        }
        s
    }

    /// `stress` of summary.json.
    pub fn json(&self) -> StressDoc {
        StressDoc::new(
            &self.names,
            &self.harmonic,
            &self.transient_root,
            self.goodman.as_ref(),
        )
    }

    /// The HTML section.
    pub fn html(&self, esc: &dyn Fn(&str) -> String) -> String {
        let mut h = String::from("<section id=\"stress\"><h2>Stresses and fatigue</h2>\n");
        let _ = writeln!(
            h,
            "<p class=\"small\">Axial stress at the case's stress points from the harmonic \
             result's internal loads, σ = E (N/EA − z M_flap/EI_flap + y M_lag/EI_edge) in the \
             section's principal axes; mean and alternating (half the peak-to-peak over a \
             revolution), MPa{}.</p>",
            if self.goodman.is_some() {
                "; SF the Goodman safety factor 1/(σ_a/(k S_e) + σ_m/S_u), a compressive mean \
                 given no credit"
            } else {
                " (no [fatigue] data in the case: no safety factors)"
            }
        );
        if let Some(line) = self.critical_line() {
            let _ = writeln!(h, "<p><strong>{}</strong></p>", esc(&line));
        }
        h.push_str("<table><tr><th>s [m]</th>");
        for n in &self.names {
            let _ = write!(
                h,
                "<th>{0} σ_m</th><th>{0} σ_a</th>{1}",
                esc(n),
                if self.goodman.is_some() {
                    format!("<th>{} SF</th>", esc(n))
                } else {
                    String::new()
                }
            );
        }
        h.push_str("</tr>\n");
        let last = self.harmonic.len().saturating_sub(1);
        for (j, n) in self.harmonic.iter().enumerate().take(last) {
            let _ = write!(h, "<tr><td>{:.3}</td>", n.s);
            for (k, s) in n.sigma.iter().enumerate() {
                let _ = write!(
                    h,
                    "<td>{:.1}</td><td>{:.1}</td>",
                    1e-6 * s.mean,
                    1e-6 * s.alternating()
                );
                if let Some(g) = &self.goodman {
                    let p = g.points.iter().find(|p| p.node == j && p.point == k);
                    let sf = p.map_or(f64::NAN, |p| p.safety_factor);
                    let style = if sf < 1.0 {
                        " style=\"color:#b00;font-weight:700\""
                    } else {
                        ""
                    };
                    let _ = write!(h, "<td{style}>{sf:.2}</td>");
                }
            }
            h.push_str("</tr>\n");
        }
        h.push_str("</table>\n");
        let _ = write!(
            h,
            "<p class=\"small\">At the root from the transient (full polars): "
        );
        let parts: Vec<String> = self
            .names
            .iter()
            .zip(&self.transient_root)
            .map(|(n, s)| {
                format!(
                    "{} {:.1} ± {:.1} MPa",
                    esc(n),
                    1e-6 * s.mean,
                    1e-6 * s.alternating()
                )
            })
            .collect();
        let _ = writeln!(h, "{}.</p>", parts.join("; "));
        h.push_str("</section>\n");
        h
    }

    /// The Goodman (Haigh) diagram: every station's (σ_m, σ_a) per stress
    /// point, the allowable line through (0, k S_e) and (S_u, 0) (flat for
    /// a compressive mean), the material's line without the knock-down, and
    /// the critical point.
    pub fn goodman_plot(&self) -> Option<Plot> {
        let g = self.goodman.as_ref()?;
        let (su, kse, se) = (
            1e-6 * g.material.ultimate_strength,
            1e-6 * g.material.knock_down * g.material.endurance_limit,
            1e-6 * g.material.endurance_limit,
        );
        let lo = g
            .points
            .iter()
            .map(|p| 1e-6 * p.sigma_mean)
            .fold(0.0f64, f64::min);
        let left = (1.15 * lo).min(-0.1 * su);
        let mut series = vec![
            Series::new(
                format!("allowable: k S_e = {kse:.0} MPa to S_u = {su:.0} MPa (SF = 1)"),
                vec![(left, kse), (0.0, kse), (su, 0.0)],
                Style::Line,
                3,
            )
            .black(),
            Series::reference(
                format!("material without knock-down (S_e = {se:.0} MPa)"),
                vec![(left, se), (0.0, se), (su, 0.0)],
            ),
        ];
        for (k, name) in self.names.iter().enumerate() {
            series.push(Series::new(
                name.clone(),
                g.points
                    .iter()
                    .filter(|p| p.point == k)
                    .map(|p| (1e-6 * p.sigma_mean, 1e-6 * p.sigma_alternating))
                    .collect(),
                Style::Points,
                k,
            ));
        }
        if let Some(c) = g.critical_point() {
            series.push(
                Series::new(
                    format!(
                        "critical: {} at s = {:.3} m, SF {:.2}",
                        self.names[c.point], c.s, c.safety_factor
                    ),
                    vec![(1e-6 * c.sigma_mean, 1e-6 * c.sigma_alternating)],
                    Style::Rings,
                    0,
                )
                .black(),
            );
        }
        let top = g
            .points
            .iter()
            .map(|p| 1e-6 * p.sigma_alternating)
            .fold(se, f64::max);
        Some(
            Plot::new(
                "Goodman diagram (every station and stress point, harmonic result)",
                "mean stress σ_m [MPa]",
                "alternating stress σ_a [MPa]",
                series,
            )
            .x_range(left, 1.05 * su)
            .y_range(0.0, 1.1 * top),
        )
    }

    /// The SVG of the Goodman diagram.
    pub fn goodman_svg(&self) -> Option<String> {
        self.goodman_plot().map(|p| plots::svg(&[p], "goodman"))
    }
}
