//! The flat, columnar view of sweep records: one column per scalar, named
//! after the record's fields, so that Parquet, CSV and data-frame columns all
//! come from the one `serde::Serialize` definition of [`super::Record`].
//!
//! Naming rules of the flattening (applied to the record's serialized form):
//! a field of a nested table keeps its own name (tables are flattened into
//! the record by `#[serde(flatten)]`); a sequence `name` becomes one column
//! per element, `name` with `{i}` replaced by the 1-based position (or `_i`
//! appended when it has no `{i}`); a table inside a sequence prefixes its
//! fields with the element's name and `_`. Non-finite numbers become null
//! (as in the JSON documents).

use serde::Serialize;
use serde_json::Value;

/// The type of a column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// true / false.
    Bool,
    /// 64-bit signed integer.
    Int,
    /// 64-bit float.
    Float,
    /// UTF-8 text.
    Text,
}

impl Kind {
    /// The kind that holds values of both kinds (integers widen to floats;
    /// anything else mixed becomes text).
    pub fn union(self, other: Kind) -> Kind {
        match (self, other) {
            (a, b) if a == b => a,
            (Kind::Int, Kind::Float) | (Kind::Float, Kind::Int) => Kind::Float,
            _ => Kind::Text,
        }
    }
}

/// One value of the flat view.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Cell {
    /// Missing (not computed for this point, or not finite).
    Null,
    /// A flag.
    Bool(bool),
    /// An integer.
    Int(i64),
    /// A float.
    Float(f64),
    /// Text.
    Text(String),
}

impl Cell {
    /// The kind of a non-null cell.
    pub fn kind(&self) -> Option<Kind> {
        match self {
            Cell::Null => None,
            Cell::Bool(_) => Some(Kind::Bool),
            Cell::Int(_) => Some(Kind::Int),
            Cell::Float(_) => Some(Kind::Float),
            Cell::Text(_) => Some(Kind::Text),
        }
    }

    /// The cell as a value of `kind`: integers widen to floats, anything
    /// becomes text; a cell that does not convert becomes null.
    pub fn into_kind(self, kind: Kind) -> Cell {
        match (self, kind) {
            (Cell::Null, _) => Cell::Null,
            (c @ Cell::Bool(_), Kind::Bool)
            | (c @ Cell::Int(_), Kind::Int)
            | (c @ Cell::Float(_), Kind::Float)
            | (c @ Cell::Text(_), Kind::Text) => c,
            (Cell::Int(i), Kind::Float) => Cell::Float(i as f64),
            (c, Kind::Text) => Cell::Text(c.to_text()),
            _ => Cell::Null,
        }
    }

    /// The value as a number (floats and integers), if it is one.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Cell::Int(i) => Some(*i as f64),
            Cell::Float(x) => Some(*x),
            _ => None,
        }
    }

    /// The value as text: floats in their shortest round-trip form, null as
    /// the empty string.
    pub fn to_text(&self) -> String {
        match self {
            Cell::Null => String::new(),
            Cell::Bool(b) => b.to_string(),
            Cell::Int(i) => i.to_string(),
            Cell::Float(x) => x.to_string(),
            Cell::Text(s) => s.clone(),
        }
    }
}

/// A named, typed column.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Column {
    /// Column name.
    pub name: String,
    /// Value type.
    pub kind: Kind,
}

/// Why a value has no flat view.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("cannot flatten the record: {0}")]
pub struct FlatError(String);

/// The flat view of a serializable value whose serialized form is a table:
/// (column name, cell) in field order.
pub fn flatten<T: Serialize>(value: &T) -> Result<Vec<(String, Cell)>, FlatError> {
    let tree = serde_json::to_value(value).map_err(|e| FlatError(e.to_string()))?;
    let Value::Object(map) = tree else {
        return Err(FlatError("expected a table of fields".into()));
    };
    let mut out = Vec::new();
    for (k, v) in map {
        walk(k, v, &mut out);
    }
    Ok(out)
}

fn element_name(name: &str, i: usize) -> String {
    if name.contains("{i}") {
        name.replace("{i}", &i.to_string())
    } else {
        format!("{name}_{i}")
    }
}

fn walk(name: String, value: Value, out: &mut Vec<(String, Cell)>) {
    match value {
        Value::Null => out.push((name, Cell::Null)),
        Value::Bool(b) => out.push((name, Cell::Bool(b))),
        Value::Number(n) => {
            let cell = if let Some(i) = n.as_i64() {
                Cell::Int(i)
            } else if n.is_u64() {
                // Beyond i64: only as a float.
                n.as_f64().map_or(Cell::Null, Cell::Float)
            } else {
                n.as_f64()
                    .filter(|x| x.is_finite())
                    .map_or(Cell::Null, Cell::Float)
            };
            out.push((name, cell));
        }
        Value::String(s) => out.push((name, Cell::Text(s))),
        Value::Array(items) => {
            for (i, v) in items.into_iter().enumerate() {
                walk(element_name(&name, i + 1), v, out);
            }
        }
        Value::Object(map) => {
            for (k, v) in map {
                walk(format!("{name}_{k}"), v, out);
            }
        }
    }
}

/// The columns of a table of records and the position of each name.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    columns: Vec<Column>,
    position: std::collections::HashMap<String, usize>,
}

impl Layout {
    /// The layout of these columns (names must be unique; a repeated name
    /// keeps its first position).
    pub fn new(columns: Vec<Column>) -> Layout {
        let mut position = std::collections::HashMap::with_capacity(columns.len());
        for (i, c) in columns.iter().enumerate() {
            position.entry(c.name.clone()).or_insert(i);
        }
        Layout { columns, position }
    }

    /// The layout of a template: its flat view with every cell non-null.
    pub fn of_template<T: Serialize>(template: &T) -> Result<Layout, FlatError> {
        let cells = flatten(template)?;
        let mut columns = Vec::with_capacity(cells.len());
        for (name, cell) in cells {
            let kind = cell
                .kind()
                .ok_or_else(|| FlatError(format!("the template leaves column `{name}` null")))?;
            columns.push(Column { name, kind });
        }
        Ok(Layout::new(columns))
    }

    /// The columns, in order.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// The position of a column.
    pub fn position(&self, name: &str) -> Option<usize> {
        self.position.get(name).copied()
    }

    /// The cells of a flat view in column order, each converted to its
    /// column's kind; null where the view has no such column. Returns also
    /// the names of the view that the layout lacks (empty when the layout
    /// was made for these records).
    pub fn row(&self, flat: Vec<(String, Cell)>) -> (Vec<Cell>, Vec<String>) {
        let mut cells = vec![Cell::Null; self.columns.len()];
        let mut unknown = Vec::new();
        // A record's names come in the layout's order (both are the same
        // serialized form), so the column after the last one found is tried
        // before the hash map; only with unique names, where a name has no
        // other position.
        let unique = self.position.len() == self.columns.len();
        let mut next = 0;
        for (name, cell) in flat {
            let found = match self.columns.get(next) {
                Some(c) if unique && c.name == name => Some(next),
                _ => self.position(&name),
            };
            match found {
                Some(i) => {
                    cells[i] = cell.into_kind(self.columns[i].kind);
                    next = i + 1;
                }
                None => unknown.push(name),
            }
        }
        (cells, unknown)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Inner {
        hz: f64,
        kind: &'static str,
    }

    #[derive(Serialize)]
    struct Section {
        thrust_n: f64,
        #[serde(rename = "moment_{i}p_nm")]
        moment: Vec<f64>,
        #[serde(rename = "mode_{i}")]
        modes: Vec<Inner>,
        plain: Vec<i64>,
    }

    #[derive(Serialize)]
    struct Row {
        index: u64,
        #[serde(flatten)]
        section: Option<Section>,
        missing: Option<f64>,
    }

    #[test]
    fn names_follow_the_rules_and_none_sections_vanish() {
        let row = Row {
            index: 7,
            section: Some(Section {
                thrust_n: 1.5,
                moment: vec![2.0, f64::NAN],
                modes: vec![Inner {
                    hz: 3.0,
                    kind: "flap",
                }],
                plain: vec![4, 5],
            }),
            missing: None,
        };
        let flat = flatten(&row).unwrap();
        let names: Vec<&str> = flat.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            names,
            [
                "index",
                "thrust_n",
                "moment_1p_nm",
                "moment_2p_nm",
                "mode_1_hz",
                "mode_1_kind",
                "plain_1",
                "plain_2",
                "missing"
            ]
        );
        assert_eq!(flat[0].1, Cell::Int(7));
        assert_eq!(flat[3].1, Cell::Null, "NaN is null");
        assert_eq!(flat[5].1, Cell::Text("flap".into()));
        let none = flatten(&Row {
            index: 1,
            section: None,
            missing: Some(2.0),
        })
        .unwrap();
        assert_eq!(none.len(), 2);
    }

    #[test]
    fn layout_places_cells_and_converts_kinds() {
        let layout = Layout::new(vec![
            Column {
                name: "a".into(),
                kind: Kind::Float,
            },
            Column {
                name: "b".into(),
                kind: Kind::Text,
            },
            Column {
                name: "c".into(),
                kind: Kind::Int,
            },
        ]);
        let (cells, unknown) = layout.row(vec![
            ("c".into(), Cell::Int(3)),
            ("a".into(), Cell::Int(2)),
            ("x".into(), Cell::Bool(true)),
        ]);
        assert_eq!(cells, [Cell::Float(2.0), Cell::Null, Cell::Int(3)]);
        assert_eq!(unknown, ["x"]);
        assert_eq!(
            Cell::Float(0.1).into_kind(Kind::Text),
            Cell::Text("0.1".into())
        );
        assert_eq!(Kind::Int.union(Kind::Float), Kind::Float);
        assert_eq!(Kind::Int.union(Kind::Text), Kind::Text);
    }

    /// The in-order shortcut of `Layout::row` places what the map places:
    /// names in order, skipping columns, out of order; and with a repeated
    /// column name every cell of that name goes to its first position (as
    /// `Layout::new` says), even where the next column has that name.
    #[test]
    fn layout_rows_in_order_and_with_repeated_names() {
        let column = |name: &str| Column {
            name: name.into(),
            kind: Kind::Int,
        };
        let layout = Layout::new(["a", "b", "c", "d"].map(column).to_vec());
        let (cells, unknown) = layout.row(vec![
            ("a".into(), Cell::Int(1)),
            ("c".into(), Cell::Int(3)),
            ("d".into(), Cell::Int(4)),
            ("b".into(), Cell::Int(2)),
        ]);
        assert_eq!(cells, [1, 2, 3, 4].map(Cell::Int));
        assert!(unknown.is_empty());
        let repeated = Layout::new(["a", "b", "a"].map(column).to_vec());
        let (cells, _) = repeated.row(vec![
            ("a".into(), Cell::Int(1)),
            ("b".into(), Cell::Int(2)),
            ("a".into(), Cell::Int(3)),
        ]);
        assert_eq!(cells, [Cell::Int(3), Cell::Int(2), Cell::Null]);
    }
}
