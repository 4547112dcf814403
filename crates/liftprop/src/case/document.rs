//! The untyped case document: text in one of three formats parsed into one
//! tree, `--set` overrides applied to that tree, and key paths located back in
//! the source text so that errors can name a line.

use std::fmt;

use toml::{Table, Value};

use super::error::{CaseError, Location, Problem};

/// The text format of a case file, chosen by file extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// `.toml` (the default and the format of the built-in example).
    Toml,
    /// `.json`.
    Json,
    /// `.yaml` or `.yml`.
    Yaml,
}

impl Format {
    /// The format for a file name, by its extension; `None` for an unknown one.
    pub fn from_extension(path: &std::path::Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "toml" => Some(Format::Toml),
            "json" => Some(Format::Json),
            "yaml" | "yml" => Some(Format::Yaml),
            _ => None,
        }
    }

    /// Writes a document tree in this format.
    pub fn write(self, table: &Table) -> Result<String, String> {
        match self {
            Format::Toml => toml::to_string(table).map_err(|e| e.to_string()),
            Format::Json => serde_json::to_string_pretty(table)
                .map(|s| s + "\n")
                .map_err(|e| e.to_string()),
            Format::Yaml => serde_saphyr::to_string(table).map_err(|e| e.to_string()),
        }
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Format::Toml => "TOML",
            Format::Json => "JSON",
            Format::Yaml => "YAML",
        })
    }
}

/// One `--set KEY=VALUE` override: a dotted key path into the case document
/// (array elements as `blade.chord[3]`) and a value parsed as a TOML value
/// (a bare word that is not valid TOML is taken as a string); or one
/// `--unset KEY` ([`Override::unset`]), which removes the key.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// The key path as written, e.g. `operating.v_inf`.
    pub key: String,
    path: Vec<Segment>,
    value: Value,
    /// Remove the key instead of setting it.
    unset: bool,
}

impl fmt::Display for Override {
    /// `KEY=VALUE`, or `--unset KEY`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.unset {
            write!(f, "--unset {}", self.key)
        } else {
            write!(f, "{}={}", self.key, self.value)
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Segment {
    Key(String),
    Index(usize),
}

impl Override {
    /// Parses `KEY=VALUE`.
    ///
    /// ```
    /// use liftprop::case::Override;
    /// let o = Override::parse("operating.v_inf=25").unwrap();
    /// assert_eq!(o.key, "operating.v_inf");
    /// assert!(Override::parse("no-equals-sign").is_err());
    /// ```
    pub fn parse(arg: &str) -> Result<Override, CaseError> {
        let bad = |why: &str| CaseError::Override {
            arg: arg.to_string(),
            message: why.to_string(),
        };
        let (key, raw) = arg
            .split_once('=')
            .ok_or_else(|| bad("expected KEY=VALUE, e.g. operating.v_inf=25"))?;
        let key = key.trim();
        let path = parse_path(key).ok_or_else(|| {
            bad("expected a dotted key path such as `rotor.blades` or `blade.chord[3]`")
        })?;
        let raw = raw.trim();
        if raw.is_empty() {
            return Err(bad("the value is empty"));
        }
        let value = match format!("v = {raw}").parse::<Table>() {
            Ok(mut t) => t
                .remove("v")
                .unwrap_or_else(|| Value::String(raw.to_string())),
            Err(_) => Value::String(raw.to_string()),
        };
        Ok(Override {
            key: key.to_string(),
            path,
            value,
            unset: false,
        })
    }

    /// The removal of `key` (a dotted key path, as in [`Override::parse`],
    /// of a table key: `structure.damping_ratio`, `blade.ga_flap`), so that
    /// its default applies or an alternative can be given. Removing a key
    /// the case does not have is an error when applied.
    ///
    /// ```
    /// use liftprop::case::{Case, Damping, Override};
    /// let o = [
    ///     Override::unset("structure.damping_ratio").unwrap(),
    ///     Override::parse("structure.alpha=2.0").unwrap(),
    /// ];
    /// let c = Case::example(&o).unwrap();
    /// assert!(matches!(c.structure.damping, Damping::Rayleigh { alpha, .. } if alpha == 2.0));
    /// ```
    pub fn unset(key: &str) -> Result<Override, CaseError> {
        let key = key.trim();
        let bad = |message: &str| CaseError::Override {
            arg: format!("--unset {key}"),
            message: message.to_string(),
        };
        let path = parse_path(key)
            .ok_or_else(|| bad("expected a dotted key path such as `structure.damping_ratio`"))?;
        if matches!(path.last(), Some(Segment::Index(_))) {
            return Err(bad(
                "an array entry cannot be removed (the station tables need one entry per \
                 station); set the whole array instead",
            ));
        }
        Ok(Override {
            key: key.to_string(),
            path,
            value: Value::Boolean(false),
            unset: true,
        })
    }

    /// Whether this removes its key ([`Override::unset`]).
    pub fn is_unset(&self) -> bool {
        self.unset
    }

    /// An override of `key` (a dotted key path, as in [`Override::parse`])
    /// with a value given as a TOML value rather than as text.
    ///
    /// ```
    /// use liftprop::case::Override;
    /// let o = Override::new("operating.v_inf", toml::Value::Float(25.0)).unwrap();
    /// assert_eq!(o, Override::parse("operating.v_inf=25.0").unwrap());
    /// ```
    pub fn new(key: &str, value: Value) -> Result<Override, CaseError> {
        let key = key.trim();
        let path = parse_path(key).ok_or_else(|| CaseError::Override {
            arg: format!("{key}={value}"),
            message: "expected a dotted key path such as `rotor.blades` or `blade.chord[3]`".into(),
        })?;
        Ok(Override {
            key: key.to_string(),
            path,
            value,
            unset: false,
        })
    }

    /// The value the key is set to (meaningless for [`Override::unset`]).
    pub fn value(&self) -> &Value {
        &self.value
    }
}

fn parse_path(key: &str) -> Option<Vec<Segment>> {
    let mut out = Vec::new();
    for part in key.split('.') {
        let (name, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        let valid = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-';
        if name.is_empty() || !name.chars().all(valid) {
            return None;
        }
        out.push(Segment::Key(name.to_string()));
        while !rest.is_empty() {
            let close = rest.find(']')?;
            if !rest.starts_with('[') {
                return None;
            }
            out.push(Segment::Index(rest[1..close].parse().ok()?));
            rest = &rest[close + 1..];
        }
    }
    Some(out)
}

/// A parsed, not yet typed, case document with what is needed to point at
/// lines of its source.
#[derive(Debug, Clone)]
pub struct Document {
    pub(crate) table: Table,
    text: String,
    format: Format,
    /// File name (or `<built-in example>`) used in messages.
    pub(crate) origin: String,
    overridden: Vec<String>,
}

impl Document {
    /// Parses case text. Syntax errors carry the line where the format gives one.
    pub fn parse(text: &str, format: Format, origin: &str) -> Result<Document, CaseError> {
        let syntax = |line: Option<usize>, message: String| CaseError::Syntax {
            origin: origin.to_string(),
            format,
            line,
            message,
        };
        let value: Value = match format {
            Format::Toml => text.parse::<Table>().map(Value::Table).map_err(|e| {
                let line = e.span().map(|s| line_of(text, s.start));
                syntax(line, e.message().to_string())
            })?,
            Format::Json => serde_json::from_str::<Value>(text).map_err(|e| {
                let line = (e.line() > 0).then_some(e.line());
                let msg = e.to_string();
                // serde_json appends " at line L column C"; the line is reported separately.
                let msg = msg.split(" at line ").next().unwrap_or(&msg).to_string();
                syntax(line, msg)
            })?,
            Format::Yaml => serde_saphyr::from_str::<Value>(text).map_err(|e| {
                let line = e.location().map(|l| l.line() as usize);
                syntax(line, yaml_message(&first_line(&e.to_string())))
            })?,
        };
        let table = match value {
            Value::Table(t) => t,
            other => {
                return Err(syntax(
                    None,
                    format!(
                        "expected a table of sections ([rotor], [blade], ...), found a {}",
                        other.type_str()
                    ),
                ));
            }
        };
        Ok(Document {
            table,
            text: text.to_string(),
            format,
            origin: origin.to_string(),
            overridden: Vec::new(),
        })
    }

    /// Applies one `--set` override to the tree, creating tables on the way.
    /// A key that has an alternative replaces the alternative written in the
    /// text (`operating.rpm` removes `operating.omega` and the other way
    /// round; `structure.damping_ratio` removes `structure.alpha`/`beta` and
    /// the other way round), so that e.g. `--set operating.rpm=1800` works on
    /// a case that gives omega; two overrides that contradict each other
    /// still fail validation.
    pub fn apply(&mut self, o: &Override) -> Result<(), CaseError> {
        if o.unset {
            return remove_path(&mut self.table, &o.path).map_err(|message| CaseError::Override {
                arg: format!("--unset {}", o.key),
                message,
            });
        }
        set_path(&mut self.table, &o.path, &o.value).map_err(|message| CaseError::Override {
            arg: format!("{}={}", o.key, o.value),
            message,
        })?;
        if let [Segment::Key(section), Segment::Key(key)] = o.path.as_slice() {
            let replaced: &[&str] = match (section.as_str(), key.as_str()) {
                ("operating", "rpm") => &["omega"],
                ("operating", "omega") => &["rpm"],
                ("structure", "damping_ratio") => &["alpha", "beta"],
                ("structure", "alpha" | "beta") => &["damping_ratio"],
                _ => &[],
            };
            if let Some(Value::Table(t)) = self.table.get_mut(section) {
                for r in replaced {
                    let full = format!("{section}.{r}");
                    if !self.overridden.contains(&full) {
                        t.remove(*r);
                    }
                }
            }
        }
        self.overridden.push(o.key.clone());
        Ok(())
    }

    /// The document tree (after overrides).
    pub fn table(&self) -> &Table {
        &self.table
    }

    /// Where a key path (`blade.chord[3]`) stands: the `--set` that gave it,
    /// or the line of the source text where its key (or, for a missing key,
    /// its nearest present parent) is written.
    pub fn locate(&self, key: &str) -> Location {
        let bare = |k: &str| k.split('[').next().unwrap_or(k).to_string();
        let key_bare = bare(key);
        if let Some(o) = self.overridden.iter().rev().find(|o| {
            let ob = bare(o);
            key_bare == ob || key_bare.starts_with(&format!("{ob}."))
        }) {
            return Location {
                origin: format!("--set {o}"),
                line: None,
            };
        }
        Location {
            origin: self.origin.clone(),
            line: find_key_line(&self.text, self.format, key),
        }
    }

    /// Attaches locations to problems found while typing or validating.
    pub(crate) fn located(&self, problems: Vec<Problem>) -> CaseError {
        let problems = problems
            .into_iter()
            .map(|mut p| {
                p.location = Some(self.locate(&p.key));
                p
            })
            .collect();
        CaseError::Invalid {
            origin: self.origin.clone(),
            problems,
        }
    }
}

fn path_prefix(path: &[Segment]) -> String {
    let mut s = String::new();
    for seg in path {
        match seg {
            Segment::Key(k) if s.is_empty() => s.push_str(k),
            Segment::Key(k) => {
                s.push('.');
                s.push_str(k);
            }
            Segment::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

fn set_path(table: &mut Table, path: &[Segment], value: &Value) -> Result<(), String> {
    let Some((Segment::Key(first), rest)) = path.split_first() else {
        return Err("a key path starts with a key".into());
    };
    if rest.is_empty() {
        table.insert(first.clone(), value.clone());
        return Ok(());
    }
    let mut node = table
        .entry(first.clone())
        .or_insert_with(|| Value::Table(Table::new()));
    for (i, seg) in rest.iter().enumerate() {
        let walked = path_prefix(&path[..=i]);
        let last = i + 1 == rest.len();
        node = match (seg, node) {
            (Segment::Key(k), Value::Table(t)) => {
                if last {
                    t.insert(k.clone(), value.clone());
                    return Ok(());
                }
                t.entry(k.clone())
                    .or_insert_with(|| Value::Table(Table::new()))
            }
            (Segment::Index(j), Value::Array(a)) => {
                let n = a.len();
                let slot = a.get_mut(*j).ok_or_else(|| {
                    format!("index {j} is out of range: `{walked}` has {n} entries")
                })?;
                if last {
                    *slot = value.clone();
                    return Ok(());
                }
                slot
            }
            (Segment::Key(k), _) => {
                return Err(format!("`{walked}` is not a table, so it has no key `{k}`"));
            }
            (Segment::Index(_), _) => {
                return Err(format!(
                    "`{walked}` is not an array (a scalar means the same value at every \
                     station); set the whole value instead"
                ));
            }
        };
    }
    Ok(())
}

/// Removes the key at the end of `path` (a path of table keys, with array
/// indices on the way).
fn remove_path(table: &mut Table, path: &[Segment]) -> Result<(), String> {
    let Some((Segment::Key(last), parents)) = path.split_last() else {
        return Err("expected a key path ending in a key".into());
    };
    let mut node: &mut Table = table;
    for (i, seg) in parents.iter().enumerate() {
        let walked = path_prefix(&path[..=i]);
        let next = match seg {
            Segment::Key(k) => node.get_mut(k),
            Segment::Index(_) => None,
        };
        node = match next {
            Some(Value::Table(t)) => t,
            Some(_) => {
                return Err(format!(
                    "`{walked}` is not a table, so it has no key `{last}`"
                ));
            }
            None => {
                return Err(format!(
                    "the case has no `{walked}`, so there is nothing to remove"
                ));
            }
        };
    }
    match node.remove(last) {
        Some(_) => Ok(()),
        None => Err(format!(
            "the case has no key `{}`, so there is nothing to remove",
            path_prefix(path)
        )),
    }
}

fn line_of(text: &str, byte: usize) -> usize {
    text.as_bytes()[..byte.min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// The YAML parser's message in the words of a case file: without its own
/// "line L column C" (the line is reported beside it) and without advice
/// meant for programmers (parser options and functions).
fn yaml_message(m: &str) -> String {
    let mut m = m.trim_start_matches("error: ").to_string();
    if let Some(rest) = m.strip_prefix("line ") {
        if let Some((_, tail)) = rest.split_once(": ") {
            m = tail.to_string();
        }
    }
    if let Some(rest) = m.strip_prefix("duplicate mapping key: ") {
        let key = rest.split(',').next().unwrap_or(rest).trim();
        return format!("the key `{key}` is given twice in the same table; give every key once");
    }
    if m.starts_with("multiple YAML documents detected") {
        return "more than one YAML document (a `---` line starts a second one); a case file \
                holds exactly one"
            .into();
    }
    if m.starts_with("budget breached") {
        return "the document expands to too many values (anchors and aliases nested into \
                each other?); a case file needs only plain values"
            .into();
    }
    m
}

/// Removes the key of the dotted path `key` from `table` (for a path into
/// an array, the whole array): what the typing of the document does to go
/// on past a value of the wrong type. Returns whether something was removed.
pub(crate) fn remove_key(table: &mut Table, key: &str) -> bool {
    let Some(mut path) = parse_path(key) else {
        return false;
    };
    if let Some(i) = path.iter().position(|s| matches!(s, Segment::Index(_))) {
        path.truncate(i);
    }
    !path.is_empty() && remove_path(table, &path).is_ok()
}

fn first_line(s: &str) -> String {
    s.lines().next().unwrap_or(s).trim().to_string()
}

/// Finds the line (1-based) where the last key of `key` is written, walking
/// the path's keys in order through the text. This is a lexical search, not a
/// second parser: it looks for each key written as a key (`name =`, `name:`,
/// `"name":`, `[name]`, `[parent.name]`, `name.child =`) after the previous
/// one, skipping comment lines. For a key that is not in the text it returns
/// the line of the deepest parent found, which is where a missing key belongs.
pub(crate) fn find_key_line(text: &str, format: Format, key: &str) -> Option<usize> {
    let segments: Vec<&str> = key
        .split('.')
        .map(|k| k.split('[').next().unwrap_or(k))
        .filter(|k| !k.is_empty())
        .collect();
    let mut pos = 0;
    let mut found = None;
    for seg in segments {
        match find_key_from(text, format, seg, pos) {
            Some(end) => {
                pos = end;
                found = Some(line_of(text, end));
            }
            None => break,
        }
    }
    found
}

fn find_key_from(text: &str, format: Format, key: &str, from: usize) -> Option<usize> {
    let bytes = text.as_bytes();
    let mut start = from;
    while let Some(off) = text.get(start..)?.find(key) {
        let i = start + off;
        let end = i + key.len();
        start = i + 1;
        // Skip matches inside comments.
        let line_start = text[..i].rfind('\n').map_or(0, |p| p + 1);
        let before_on_line = &text[line_start..i];
        if format != Format::Json && before_on_line.contains('#') {
            continue;
        }
        let prev = if i == 0 { b'\n' } else { bytes[i - 1] };
        let next_non_space = text[end..]
            .bytes()
            .find(|b| !matches!(b, b' ' | b'\t'))
            .unwrap_or(b'\n');
        let quoted = prev == b'"' || prev == b'\'';
        let after_quote = if quoted && matches!(bytes.get(end), Some(b'"') | Some(b'\'')) {
            text[end + 1..]
                .bytes()
                .find(|b| !matches!(b, b' ' | b'\t'))
                .unwrap_or(b'\n')
        } else {
            next_non_space
        };
        let prev_ok = matches!(
            prev,
            b'\n' | b' ' | b'\t' | b'[' | b'.' | b'{' | b',' | b'"' | b'\''
        );
        let next_ok = matches!(after_quote, b'=' | b':' | b'.' | b']');
        if prev_ok && next_ok {
            return Some(end);
        }
    }
    None
}
