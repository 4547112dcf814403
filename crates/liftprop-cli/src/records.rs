//! Tables of sweep records in files: CSV (RFC 4180, one header line) and
//! Parquet (one row group, uncompressed, every column optional), both
//! written and read back with the columns of a [`Layout`].

use std::io::{BufRead, Write};
use std::path::Path;
use std::sync::Arc;

use anyhow::{Context, bail};
use liftprop::sweep::{Cell, Kind, Layout};
use parquet::basic::{LogicalType, Repetition, Type as Physical};
use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::file::writer::SerializedFileWriter;
use parquet::record::Field;
use parquet::schema::types::Type;

/// The format of a records file, by extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Csv,
    Parquet,
}

impl Format {
    pub fn of(path: &Path) -> Option<Format> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "csv" => Some(Format::Csv),
            "parquet" | "pq" => Some(Format::Parquet),
            _ => None,
        }
    }
}

/// A float in its shortest round-trip form, with an exponent outside
/// 1e-4 ≤ |x| < 1e15 (Rust's plain form would spell out every zero),
/// appended to `out`.
fn push_float(out: &mut String, x: f64) {
    use std::fmt::Write;
    let a = x.abs();
    // (Writing to a String cannot fail.)
    let _ = if a == 0.0 || (1e-4..1e15).contains(&a) {
        write!(out, "{x}")
    } else {
        write!(out, "{x:e}")
    };
}

/// One CSV field, appended to `out`.
fn push_field(out: &mut String, c: &Cell) {
    match c {
        Cell::Float(x) => push_float(out, *x),
        Cell::Text(s) if s.contains([',', '"', '\n', '\r']) || s.is_empty() => {
            out.push('"');
            out.push_str(&s.replace('"', "\"\""));
            out.push('"');
        }
        Cell::Text(s) => out.push_str(s),
        other => out.push_str(&other.to_text()),
    }
}

/// The CSV header line (with its newline).
pub fn csv_header(layout: &Layout) -> String {
    let names: Vec<Cell> = layout
        .columns()
        .iter()
        .map(|c| Cell::Text(c.name.clone()))
        .collect();
    csv_line(&names)
}

/// One CSV line (with its newline).
pub fn csv_line(cells: &[Cell]) -> String {
    // One string grown in place (a sweep writes a line per point).
    let mut s = String::with_capacity(16 * cells.len() + 1);
    for (i, c) in cells.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        push_field(&mut s, c);
    }
    s.push('\n');
    s
}

/// Splits a CSV line into fields (quoted fields may hold commas and
/// doubled quotes; records never span lines). `None` for an unterminated
/// quote.
fn split_line(line: &str) -> Option<Vec<(String, bool)>> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut was_quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(ch) = chars.next() {
        match (quoted, ch) {
            (true, '"') if chars.peek() == Some(&'"') => {
                chars.next();
                cur.push('"');
            }
            (true, '"') => quoted = false,
            (true, c) => cur.push(c),
            (false, '"') if cur.is_empty() => {
                quoted = true;
                was_quoted = true;
            }
            (false, ',') => {
                out.push((std::mem::take(&mut cur), was_quoted));
                was_quoted = false;
            }
            (false, c) => cur.push(c),
        }
    }
    if quoted {
        return None;
    }
    out.push((cur, was_quoted));
    Some(out)
}

/// A CSV field as a cell of `kind` (empty and unquoted: null).
fn parse_cell(text: &str, quoted: bool, kind: Kind) -> Option<Cell> {
    if text.is_empty() && !quoted {
        return Some(Cell::Null);
    }
    match kind {
        Kind::Text => Some(Cell::Text(text.to_string())),
        Kind::Float => text.parse().ok().map(Cell::Float),
        Kind::Int => text.parse().ok().map(Cell::Int),
        Kind::Bool => text.parse().ok().map(Cell::Bool),
    }
}

/// The rows of a CSV file written with `layout`. The header must name the
/// layout's columns; a last line without its newline (cut off by an
/// interrupted run) and lines that do not parse are dropped and counted.
pub fn read_csv(path: &Path, layout: &Layout) -> anyhow::Result<(Vec<Vec<Cell>>, usize)> {
    let file = std::fs::File::open(path).with_context(|| format!("reading {}", path.display()))?;
    let mut reader = std::io::BufReader::new(file);
    let mut header = String::new();
    reader.read_line(&mut header)?;
    let names: Vec<String> = split_line(header.trim_end_matches(['\n', '\r']))
        .unwrap_or_default()
        .into_iter()
        .map(|(n, _)| n)
        .collect();
    check_columns(path, &names, layout)?;
    let kinds: Vec<Kind> = layout.columns().iter().map(|c| c.kind).collect();
    let mut rows = Vec::new();
    let mut dropped = 0;
    let mut line = String::new();
    loop {
        line.clear();
        if reader.read_line(&mut line)? == 0 {
            break;
        }
        let complete = line.ends_with('\n');
        let text = line.trim_end_matches(['\n', '\r']);
        let parsed = complete
            .then(|| split_line(text))
            .flatten()
            .filter(|f| f.len() == kinds.len())
            .and_then(|fields| {
                fields
                    .iter()
                    .zip(&kinds)
                    .map(|((t, q), k)| parse_cell(t, *q, *k))
                    .collect::<Option<Vec<Cell>>>()
            })
            .filter(|cells| matches!(cells.first(), Some(Cell::Int(_))));
        match parsed {
            Some(cells) => rows.push(cells),
            None => dropped += 1,
        }
    }
    Ok((rows, dropped))
}

fn check_columns(path: &Path, names: &[String], layout: &Layout) -> anyhow::Result<()> {
    let want: Vec<&str> = layout.columns().iter().map(|c| c.name.as_str()).collect();
    if names.iter().map(|s| s.as_str()).ne(want.iter().copied()) {
        let missing: Vec<&str> = want
            .iter()
            .copied()
            .filter(|w| !names.iter().any(|n| n == w))
            .take(5)
            .collect();
        let extra: Vec<&str> = names
            .iter()
            .map(|s| s.as_str())
            .filter(|n| !want.contains(n))
            .take(5)
            .collect();
        bail!(
            "{} was not written by this sweep: its columns differ (missing: {}; not in this \
             sweep: {}); use another output file or run without --resume to overwrite it",
            path.display(),
            if missing.is_empty() {
                "none".into()
            } else {
                missing.join(", ")
            },
            if extra.is_empty() {
                "none".into()
            } else {
                extra.join(", ")
            },
        );
    }
    Ok(())
}

/// Writes rows as CSV to `out`.
pub fn write_csv(out: &mut dyn Write, layout: &Layout, rows: &[Vec<Cell>]) -> std::io::Result<()> {
    out.write_all(csv_header(layout).as_bytes())?;
    for r in rows {
        out.write_all(csv_line(r).as_bytes())?;
    }
    out.flush()
}

/// Writes rows as a Parquet file: one optional column per layout column
/// (DOUBLE, INT64, BOOLEAN or UTF-8 BYTE_ARRAY), key-value metadata
/// `metadata` in the footer.
pub fn write_parquet(
    path: &Path,
    layout: &Layout,
    rows: &[Vec<Cell>],
    metadata: Vec<(String, String)>,
) -> anyhow::Result<()> {
    let fields = layout
        .columns()
        .iter()
        .map(|c| {
            let b = match c.kind {
                Kind::Float => Type::primitive_type_builder(&c.name, Physical::DOUBLE),
                Kind::Int => Type::primitive_type_builder(&c.name, Physical::INT64),
                Kind::Bool => Type::primitive_type_builder(&c.name, Physical::BOOLEAN),
                Kind::Text => Type::primitive_type_builder(&c.name, Physical::BYTE_ARRAY)
                    .with_logical_type(Some(LogicalType::String)),
            };
            Ok(Arc::new(b.with_repetition(Repetition::OPTIONAL).build()?))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    let schema = Arc::new(
        Type::group_type_builder("liftprop_sweep")
            .with_fields(fields)
            .build()?,
    );
    let props = Arc::new(
        WriterProperties::builder()
            .set_key_value_metadata(Some(
                metadata
                    .into_iter()
                    .map(|(k, v)| KeyValue::new(k, v))
                    .collect(),
            ))
            .build(),
    );
    let file =
        std::fs::File::create(path).with_context(|| format!("creating {}", path.display()))?;
    let mut writer = SerializedFileWriter::new(file, schema, props)?;
    let mut group = writer.next_row_group()?;
    let mut col = 0;
    while let Some(mut w) = group.next_column()? {
        let cells = rows.iter().map(|r| &r[col]);
        let defs: Vec<i16> = cells.clone().map(|c| i16::from(*c != Cell::Null)).collect();
        match layout.columns()[col].kind {
            Kind::Float => {
                let v: Vec<f64> = cells.filter_map(|c| c.as_f64()).collect();
                w.typed::<DoubleType>().write_batch(&v, Some(&defs), None)?;
            }
            Kind::Int => {
                let v: Vec<i64> = cells
                    .filter_map(|c| match c {
                        Cell::Int(i) => Some(*i),
                        _ => None,
                    })
                    .collect();
                w.typed::<Int64Type>().write_batch(&v, Some(&defs), None)?;
            }
            Kind::Bool => {
                let v: Vec<bool> = cells
                    .filter_map(|c| match c {
                        Cell::Bool(b) => Some(*b),
                        _ => None,
                    })
                    .collect();
                w.typed::<BoolType>().write_batch(&v, Some(&defs), None)?;
            }
            Kind::Text => {
                let v: Vec<ByteArray> = cells
                    .filter_map(|c| match c {
                        Cell::Text(s) => Some(ByteArray::from(s.as_str())),
                        _ => None,
                    })
                    .collect();
                w.typed::<ByteArrayType>()
                    .write_batch(&v, Some(&defs), None)?;
            }
        }
        w.close()?;
        col += 1;
    }
    group.close()?;
    writer.close()?;
    Ok(())
}

/// The rows of a Parquet file written with `layout` (columns checked).
pub fn read_parquet(path: &Path, layout: &Layout) -> anyhow::Result<Vec<Vec<Cell>>> {
    let file = std::fs::File::open(path).with_context(|| format!("reading {}", path.display()))?;
    let reader = SerializedFileReader::new(file)
        .with_context(|| format!("{} is not a readable Parquet file", path.display()))?;
    let names: Vec<String> = reader
        .metadata()
        .file_metadata()
        .schema_descr()
        .columns()
        .iter()
        .map(|c| c.name().to_string())
        .collect();
    check_columns(path, &names, layout)?;
    let mut rows = Vec::new();
    for row in reader.get_row_iter(None)? {
        let row = row?;
        let cells = row
            .get_column_iter()
            .map(|(_, f)| match f {
                Field::Null => Cell::Null,
                Field::Bool(b) => Cell::Bool(*b),
                Field::Long(i) => Cell::Int(*i),
                Field::Double(x) => Cell::Float(*x),
                Field::Str(s) => Cell::Text(s.clone()),
                other => Cell::Text(other.to_string()),
            })
            .collect();
        rows.push(cells);
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use liftprop::sweep::Column;

    fn layout() -> Layout {
        let col = |name: &str, kind| Column {
            name: name.into(),
            kind,
        };
        Layout::new(vec![
            col("index", Kind::Int),
            col("x", Kind::Float),
            col("ok", Kind::Bool),
            col("note", Kind::Text),
        ])
    }

    fn rows() -> Vec<Vec<Cell>> {
        vec![
            vec![
                Cell::Int(0),
                Cell::Float(0.1),
                Cell::Bool(true),
                Cell::Text("a, \"b\"".into()),
            ],
            vec![Cell::Int(1), Cell::Float(1e-300), Cell::Null, Cell::Null],
            vec![
                Cell::Int(2),
                Cell::Null,
                Cell::Bool(false),
                Cell::Text(String::new()),
            ],
        ]
    }

    #[test]
    fn csv_round_trip_is_exact_and_drops_a_cut_line() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.csv");
        let mut f = std::fs::File::create(&p).unwrap();
        write_csv(&mut f, &layout(), &rows()).unwrap();
        // An interrupted run leaves a partial last line.
        f.write_all(b"3,0.5,tr").unwrap();
        drop(f);
        let (back, dropped) = read_csv(&p, &layout()).unwrap();
        assert_eq!(back, rows());
        assert_eq!(dropped, 1);
    }

    #[test]
    fn parquet_round_trip_is_exact() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.parquet");
        write_parquet(&p, &layout(), &rows(), vec![("k".into(), "v".into())]).unwrap();
        assert_eq!(read_parquet(&p, &layout()).unwrap(), rows());
    }

    #[test]
    fn other_columns_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.csv");
        std::fs::write(&p, "index,y\n0,1\n").unwrap();
        let e = read_csv(&p, &layout()).unwrap_err().to_string();
        assert!(e.contains("not written by this sweep"), "{e}");
        assert!(e.contains("missing: x, ok, note"), "{e}");
    }
}
