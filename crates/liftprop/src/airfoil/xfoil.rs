//! Reader of XFOIL polar save files (the `PACC` output of XFOIL 6.9x).
//!
//! The header carries the Mach and Reynolds numbers on one line,
//! ` Mach =   0.250     Re =     0.400 e 6     Ncrit =   9.000`, with XFOIL's
//! split mantissa/exponent form of Re; after a dashed rule come rows of
//! alpha (deg), CL, CD, CDp, CM, Top_Xtr, Bot_Xtr (and, in 6.99, Top_Itr,
//! Bot_Itr). Rows may be in any α order (a sweep up from 0°, then down).

use super::PolarTable;

/// A polar file that cannot be read: the file, the line and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{origin}{}: {message}", line.map_or(String::new(), |l| format!(":{l}")))]
pub struct PolarFileError {
    /// File name.
    pub origin: String,
    /// 1-based line, where one applies.
    pub line: Option<usize>,
    /// What is wrong and what was expected.
    pub message: String,
}

/// Parses the text of an XFOIL polar save file into a table (α in radians,
/// sorted, duplicates removed).
///
/// ```
/// let f = &liftprop::airfoil::builtin::polar_files("naca4412").unwrap()[0];
/// let t = liftprop::airfoil::xfoil::parse(f.text, f.name).unwrap();
/// assert_eq!(t.reynolds, 1.0e5);
/// ```
pub fn parse(text: &str, origin: &str) -> Result<PolarTable, PolarFileError> {
    let err = |line: Option<usize>, message: String| PolarFileError {
        origin: origin.to_string(),
        line,
        message,
    };
    let mut mach = None;
    let mut reynolds = None;
    let mut rows: Vec<(f64, f64, f64, f64)> = Vec::new();
    let mut in_table = false;
    for (i, raw) in text.lines().enumerate() {
        let lineno = i + 1;
        let line = raw.trim();
        if !in_table {
            if line.contains("Mach =") && line.contains("Re =") {
                let (m, re) = parse_mach_re(line)
                    .ok_or_else(|| err(Some(lineno), format!("cannot read Mach and Re from `{line}`; expected `Mach = 0.250  Re = 0.400 e 6`")))?;
                mach = Some(m);
                reynolds = Some(re);
            } else if line.starts_with("------") {
                if mach.is_none() {
                    return Err(err(
                        Some(lineno),
                        "table starts before the `Mach = ... Re = ...` header line".into(),
                    ));
                }
                in_table = true;
            }
            continue;
        }
        if line.is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split_whitespace().collect();
        if fields.len() < 5 {
            return Err(err(
                Some(lineno),
                format!(
                    "expected at least 5 columns (alpha CL CD CDp CM ...), found {}: the file may be truncated",
                    fields.len()
                ),
            ));
        }
        let num = |k: usize, name: &str| {
            fields[k]
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    err(
                        Some(lineno),
                        format!("column {name}: `{}` is not a number", fields[k]),
                    )
                })
        };
        let alpha = num(0, "alpha")?;
        let cl = num(1, "CL")?;
        let cd = num(2, "CD")?;
        let cm = num(4, "CM")?;
        if cd <= 0.0 {
            return Err(err(Some(lineno), format!("CD = {cd} must be positive")));
        }
        rows.push((alpha.to_radians(), cl, cd, cm));
    }
    let (Some(mach), Some(reynolds)) = (mach, reynolds) else {
        if text.trim().is_empty() {
            return Err(err(
                Some(1),
                "the file is empty: expected an XFOIL polar save file".into(),
            ));
        }
        return Err(err(
            Some(1),
            "no `Mach = ... Re = ...` header line: not an XFOIL polar save file".into(),
        ));
    };
    if !in_table {
        return Err(err(
            Some(text.lines().count().max(1)),
            "the file ends before the table (no `------` rule under the column names): the \
             file may be truncated"
                .into(),
        ));
    }
    if rows.len() < 2 {
        return Err(err(
            Some(text.lines().count().max(1)),
            format!(
                "the table ends with {} row{}; at least 2 angles of attack are needed",
                rows.len(),
                if rows.len() == 1 { "" } else { "s" }
            ),
        ));
    }
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    rows.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-9);
    Ok(PolarTable {
        reynolds,
        mach,
        alpha: rows.iter().map(|r| r.0).collect(),
        cl: rows.iter().map(|r| r.1).collect(),
        cd: rows.iter().map(|r| r.2).collect(),
        cm: rows.iter().map(|r| r.3).collect(),
    })
}

/// Mach and Re from ` Mach =   0.250     Re =     0.400 e 6     Ncrit = ...`.
fn parse_mach_re(line: &str) -> Option<(f64, f64)> {
    let after = |key: &str| line.split_once(key).map(|(_, r)| r.trim_start());
    let mach: f64 = after("Mach =")?.split_whitespace().next()?.parse().ok()?;
    let re_text = after("Re =")?;
    let mut it = re_text.split_whitespace();
    let mantissa: f64 = it.next()?.parse().ok()?;
    let re = match (it.next(), it.next()) {
        (Some("e"), Some(exp)) => mantissa * 10f64.powi(exp.parse().ok()?),
        _ => mantissa,
    };
    (mach.is_finite() && re.is_finite() && re > 0.0 && mach >= 0.0).then_some((mach, re))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_numbers() {
        assert_eq!(
            parse_mach_re(" Mach =   0.250     Re =     0.400 e 6     Ncrit =   9.000  9.000"),
            Some((0.25, 4.0e5))
        );
        assert_eq!(
            parse_mach_re(" Mach =   0.000     Re =     1.200 e 6     Ncrit =   9.000"),
            Some((0.0, 1.2e6))
        );
        assert_eq!(parse_mach_re(" Mach = x Re = 1 e 6"), None);
    }
}
