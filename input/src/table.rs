//! CSV tables of samples: a header naming the columns, then rows of finite
//! numbers. Blank lines and lines starting with `#` are skipped; a field
//! may be enclosed in double quotes (RFC 4180, `""` a quote within), as
//! spreadsheets write them; every problem names the file, the line and the
//! column.

use crate::error::{Error, ErrorKind};
use std::io::Read;
use std::path::Path;

/// A samples file: its header and numeric rows.
///
/// The values are held in one flat row-major vector (8 bytes a field: at
/// most 4 times the file, whose shortest field is 2 bytes, and twice that
/// while it grows; a vector a row was 32 times a one-column file).
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// The file as the user named it.
    pub file: String,
    /// Column names.
    pub header: Vec<String>,
    /// Every row's values, row after row, each row as long as the header.
    values: Vec<f64>,
}

/// Reads a samples file (bounded in size).
///
/// # Errors
/// The file cannot be read, is too large, has no header or no rows, or a
/// row with a wrong field count or a field that is not a finite number
/// (named by line and column).
pub fn read_csv(path: &Path, display: &str, max_bytes: u64) -> Result<Table, Error> {
    let file = std::fs::File::open(path)
        .map_err(|e| Error::at(display, "", ErrorKind::Read(e.to_string())))?;
    read_table(file, display, max_bytes)
}

/// Reads a samples table from `reader` (a file, standard input), at most
/// `max_bytes`; a UTF-8 byte-order mark (spreadsheets write one) is dropped.
///
/// # Errors
/// As [`read_csv`].
pub fn read_table(reader: impl Read, display: &str, max_bytes: u64) -> Result<Table, Error> {
    read_table_checked(reader, display, max_bytes, |_| Ok(()))
}

/// [`read_table`], with `check` run on the header (a table of no rows)
/// before any row is read: a file that lacks a column the caller needs
/// is told so first, as the header is the first thing in it, not after a
/// bad field further down.
///
/// # Errors
/// As [`read_csv`], and `check`'s error.
pub fn read_table_checked(
    reader: impl Read,
    display: &str,
    max_bytes: u64,
    check: impl FnOnce(&Table) -> Result<(), Error>,
) -> Result<Table, Error> {
    let mut text = String::new();
    reader
        .take(max_bytes + 1)
        .read_to_string(&mut text)
        .map_err(|e| Error::at(display, "", ErrorKind::Read(e.to_string())))?;
    if text.len() as u64 > max_bytes {
        return Err(Error::invalid(
            display,
            "",
            format!("is larger than {max_bytes} bytes"),
        ));
    }
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    // Lone carriage returns (old Mac line ends) end lines too.
    let separator = if !text.contains('\n') && text.contains('\r') {
        '\r'
    } else {
        '\n'
    };
    let mut lines = text
        .split(separator)
        .map(|l| l.strip_suffix('\r').unwrap_or(l))
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((header_index, header_line)) = lines.next() else {
        return Err(Error::invalid(
            display,
            "",
            "is empty; its first line names the columns",
        ));
    };
    let header: Vec<String> = fields(header_line)
        .map(|field| field.map(|(name, _)| name.into_owned()))
        .collect::<Result<_, _>>()
        .map_err(|(column, message)| Error::at_line(display, header_index + 1, column, message))?;
    if let [only] = &header[..] {
        if let Some(separator) = [';', '\t'].into_iter().find(|c| only.contains(*c)) {
            return Err(Error::at_line(
                display,
                header_index + 1,
                1,
                format!("names one column, `{only}`, its fields separated by {separator:?}: separate them with commas"),
            ));
        }
    }
    let mut table = Table {
        file: display.to_string(),
        header,
        values: Vec::new(),
    };
    check(&table)?;
    let (header, mut values) = (&table.header, Vec::new());
    for (index, line) in lines {
        let start = values.len();
        for field in fields(line) {
            let at = |column, message| Error::at_line(display, index + 1, column, message);
            let (text, column) = field.map_err(|(column, message)| at(column, message))?;
            let value: f64 = text
                .parse()
                .map_err(|_| at(column, format!("`{text}` is not a number")))?;
            if !value.is_finite() {
                return Err(at(column, format!("`{text}` is not finite")));
            }
            values.push(value);
        }
        let fields = values.len() - start;
        if fields != header.len() {
            return Err(Error::at_line(
                display,
                index + 1,
                1,
                format!("has {fields} fields; the header names {}", header.len()),
            ));
        }
    }
    if values.is_empty() {
        return Err(Error::invalid(display, "", "has a header but no samples"));
    }
    values.shrink_to_fit();
    table.values = values;
    Ok(table)
}

/// The fields of one line, each trimmed, its enclosing double quotes
/// removed and a doubled quote within made one, with its 1-based column
/// (in characters); or the column and what is wrong with a quoted field
/// (its quote unclosed, or text after it).
fn fields(
    line: &str,
) -> impl Iterator<Item = Result<(std::borrow::Cow<'_, str>, usize), (usize, String)>> {
    let mut rest = Some((line, 1));
    std::iter::from_fn(move || {
        let (text, column) = rest.take()?;
        let lead = text.len() - text.trim_start().len();
        let Some(quoted) = text[lead..].strip_prefix('"') else {
            let field = match text.split_once(',') {
                Some((field, next)) => {
                    rest = Some((next, column + field.chars().count() + 1));
                    field
                }
                None => text,
            };
            return Some(Ok((field.trim().into(), column)));
        };
        let at = column + text[..lead].chars().count();
        let Some(close) = closing_quote(quoted) else {
            return Some(Err((
                at,
                "opens a quote that the line does not close".into(),
            )));
        };
        // What follows the closing quote and its spaces: a comma, or nothing.
        let after = quoted[close + 1..].trim_start();
        let after_column = column + text[..text.len() - after.len()].chars().count();
        match after.strip_prefix(',') {
            Some(next) => rest = Some((next, after_column + 1)),
            None if after.trim_end().is_empty() => {}
            None => {
                return Some(Err((after_column, "has text after a quoted field's closing quote; a field is quoted whole or not at all".into())));
            }
        }
        let inner = quoted[..close].trim();
        let inner = if inner.contains("\"\"") {
            inner.replace("\"\"", "\"").into()
        } else {
            inner.into()
        };
        Some(Ok((inner, at)))
    })
}

/// Where in `quoted` (a field after its opening quote) its closing quote
/// is: the first quote not doubled.
fn closing_quote(quoted: &str) -> Option<usize> {
    let mut chars = quoted.char_indices();
    while let Some((i, c)) = chars.next() {
        if c == '"' {
            if !quoted[i + 1..].starts_with('"') {
                return Some(i);
            }
            chars.next();
        }
    }
    None
}

impl Table {
    /// A table of `header.len()` columns from `values`, row after row (a
    /// table built in memory, e.g. from a Python caller's arrays, named
    /// `display` in errors).
    ///
    /// # Errors
    /// No columns, no rows, a length that is not whole rows, or a value
    /// that is not finite (named by its row and column).
    pub fn from_rows(display: &str, header: Vec<String>, values: Vec<f64>) -> Result<Table, Error> {
        let width = header.len();
        if width == 0 || values.is_empty() || values.len() % width != 0 {
            return Err(Error::invalid(
                display,
                "",
                format!(
                    "has {} values for {width} columns; give whole rows, at least one",
                    values.len()
                ),
            ));
        }
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(Error::invalid(
                display,
                &header[i % width],
                format!(
                    "row {} (0-based) is {}; every value must be finite",
                    i / width,
                    values[i]
                ),
            ));
        }
        Ok(Table {
            file: display.to_string(),
            header,
            values,
        })
    }

    /// The number of rows (samples).
    pub fn len(&self) -> usize {
        self.values.len() / self.header.len().max(1)
    }

    /// Whether the table has no rows (a table read from a file has some).
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Row `s` (0-based), as long as the header.
    pub fn row(&self, s: usize) -> &[f64] {
        let width = self.header.len();
        &self.values[s * width..(s + 1) * width]
    }

    /// Whether the header names `name` (once; see [`Table::column`]).
    ///
    /// # Errors
    /// As [`Table::column`].
    pub fn has_column(&self, name: &str) -> Result<bool, Error> {
        Ok(self.position(name)?.is_some())
    }

    /// The column named `name`, if the header has it. Columns nobody asks
    /// for may share a name; one that is asked for may not.
    ///
    /// # Errors
    /// The header names `name` more than once: which of them holds the
    /// values cannot be told (a column pasted twice, a header mistyped).
    pub fn column(&self, name: &str) -> Result<Option<Vec<f64>>, Error> {
        let Some(k) = self.position(name)? else {
            return Ok(None);
        };
        Ok(Some(
            self.values
                .iter()
                .skip(k)
                .step_by(self.header.len())
                .copied()
                .collect(),
        ))
    }

    /// Where (0-based) the header names `name`, if it does; more than once
    /// is the error of [`Table::column`].
    fn position(&self, name: &str) -> Result<Option<usize>, Error> {
        let mut fields = self.header.iter().enumerate().filter(|(_, h)| *h == name);
        let Some((k, _)) = fields.next() else {
            return Ok(None);
        };
        if let Some((again, _)) = fields.next() {
            let message = format!(
                "names the column `{name}` twice, fields {} and {}: give each column its own name",
                k + 1,
                again + 1
            );
            return Err(Error::invalid(&self.file, "", message));
        }
        Ok(Some(k))
    }

    /// The column named `name`.
    ///
    /// # Errors
    /// The header does not name it (the message lists the header), or
    /// names it twice.
    pub fn required(&self, name: &str) -> Result<Vec<f64>, Error> {
        self.column(name)?.ok_or_else(|| {
            Error::invalid(
                &self.file,
                "",
                format!(
                    "has no column `{name}` (the header: {})",
                    self.header.join(", ")
                ),
            )
        })
    }

    /// Per joint, the columns `prefix1..prefix{count}`, or None if none
    /// is there and they are not `required`; some but not all is an error
    /// naming the first missing one.
    ///
    /// # Errors
    /// Some joints' columns but not all, or none where they are required.
    pub fn joint_columns(
        &self,
        prefix: &str,
        count: usize,
        required: bool,
    ) -> Result<Option<Vec<Vec<f64>>>, Error> {
        let names: Vec<String> = (1..=count).map(|j| format!("{prefix}{j}")).collect();
        self.columns(&names, required)
    }

    /// The columns `names`, or None if none is there and they are not
    /// `required`; some but not all is an error naming the first missing one.
    ///
    /// # Errors
    /// Some of the columns but not all, none where they are required, or
    /// one of them named twice.
    pub fn columns(
        &self,
        names: &[String],
        required: bool,
    ) -> Result<Option<Vec<Vec<f64>>>, Error> {
        let mut present = 0;
        for name in names {
            present += usize::from(self.has_column(name)?);
        }
        if present == 0 && !required {
            return Ok(None);
        }
        names
            .iter()
            .map(|n| self.required(n))
            .collect::<Result<Vec<_>, _>>()
            .map(Some)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scratch::Scratch;

    /// `text` as the file `name` in a folder of its own, removed with the
    /// folder when the returned guard drops.
    fn written(name: &str, text: &str) -> (Scratch, std::path::PathBuf) {
        let dir = Scratch::new(&format!("table-{name}"));
        let path = dir.written(name, text);
        (dir, path)
    }

    #[test]
    fn a_table_reads_its_columns_by_name_and_skips_comments() {
        let (_dir, path) = written(
            "ok.csv",
            "# made by hand\nt, q1, q2\n0, 1, 2\n\n0.5, 3, 4\n",
        );
        let table = read_csv(&path, "ok.csv", 1 << 20).unwrap();
        assert_eq!(table.column("q2").unwrap(), Some(vec![2.0, 4.0]));
        let q = table.joint_columns("q", 2, true).unwrap().unwrap();
        assert_eq!(q, vec![vec![1.0, 3.0], vec![2.0, 4.0]]);
        assert_eq!(table.joint_columns("qd", 2, false).unwrap(), None);
    }

    #[test]
    fn line_ends_of_every_kind_read_alike_and_memory_stays_near_the_files() {
        for (name, text) in [
            ("lf.csv", "t,q1\n0,1\n0.5,3\n"),
            ("crlf.csv", "t,q1\r\n0,1\r\n0.5,3\r\n"),
            ("cr.csv", "t,q1\r0,1\r0.5,3\r"),
        ] {
            let table = read_table(text.as_bytes(), name, 1 << 20).unwrap();
            assert_eq!(table.column("q1").unwrap(), Some(vec![1.0, 3.0]), "{name}");
            assert_eq!((table.len(), table.row(1)), (2, &[0.5, 3.0][..]), "{name}");
        }
        // One column of the shortest fields: 8 bytes held per 2 in the file.
        let text = format!("x\n{}", "0\n".repeat(100_000));
        let table = read_table(text.as_bytes(), "one.csv", 1 << 20).unwrap();
        assert_eq!(table.len(), 100_000);
        assert!(
            table.values.capacity() * 8 <= 4 * text.len(),
            "{}",
            table.values.capacity()
        );
    }

    #[test]
    fn a_bad_field_is_named_by_line_and_column() {
        let (_dir, path) = written("bad.csv", "t,q1\n0,1\n0.1,x\n");
        let error = read_csv(&path, "bad.csv", 1 << 20).unwrap_err();
        assert_eq!(error.to_string(), "bad.csv:3:5: `x` is not a number");
        let error = table_missing_column();
        assert!(
            error.contains("has no column `q2` (the header: t, q1)"),
            "{error}"
        );
    }

    #[test]
    fn a_header_check_comes_before_the_rows_and_sees_no_values() {
        let text = "q1,q2\n0,0\n0,x\n";
        let needs_qd = |header: &Table| {
            assert!(header.is_empty());
            header.joint_columns("qd", 2, true).map(drop)
        };
        let error = read_table_checked(text.as_bytes(), "s.csv", 1 << 20, needs_qd).unwrap_err();
        assert_eq!(
            error.to_string(),
            "s.csv: has no column `qd1` (the header: q1, q2)"
        );
        // Passed, the rows are read as by read_table, their faults included.
        let error = read_table_checked(text.as_bytes(), "s.csv", 1 << 20, |_| Ok(())).unwrap_err();
        assert_eq!(error.to_string(), "s.csv:3:3: `x` is not a number");
        let table = read_table_checked("q1\n1\n".as_bytes(), "s.csv", 1 << 20, |_| Ok(())).unwrap();
        assert_eq!(
            table,
            read_table("q1\n1\n".as_bytes(), "s.csv", 1 << 20).unwrap()
        );
    }

    #[test]
    fn a_column_asked_for_may_not_be_named_twice_and_others_may() {
        let table =
            read_table("q1,note,q1,note\n1,0,2,0\n".as_bytes(), "dup.csv", 1 << 20).unwrap();
        let error = table.joint_columns("q", 1, true).unwrap_err().to_string();
        assert_eq!(
            error,
            "dup.csv: names the column `q1` twice, fields 1 and 3: give each column its own name"
        );
        assert!(table.required("q1").is_err());
        // `note` is named twice too, but nobody reads it.
        assert_eq!(table.column("qd1").unwrap(), None);
        let rows =
            Table::from_rows("arrays", vec!["t".into(), "t".into()], vec![0.0, 1.0]).unwrap();
        assert!(rows
            .column("t")
            .unwrap_err()
            .to_string()
            .contains("fields 1 and 2"));
    }

    #[test]
    fn quoted_fields_read_as_their_text_and_a_bad_quote_is_placed() {
        let text = "\"t\", \"q1\",\"a \"\"b\"\", c\"\n\"0\", 1 ,\"2\"\n";
        let table = read_table(text.as_bytes(), "q.csv", 1 << 20).unwrap();
        assert_eq!(table.header, vec!["t", "q1", "a \"b\", c"]);
        assert_eq!(table.row(0), &[0.0, 1.0, 2.0]);
        let error = |text: &str| {
            read_table(text.as_bytes(), "q.csv", 1 << 20)
                .unwrap_err()
                .to_string()
        };
        assert_eq!(
            error("t,q1\n0,\"1\n"),
            "q.csv:2:3: opens a quote that the line does not close"
        );
        assert_eq!(
            error("t,q1\n0,\"1\"x\n"),
            "q.csv:2:6: has text after a quoted field's closing quote; a field is quoted whole or not at all"
        );
        assert_eq!(error("t,q1\n0, \"y\"\n"), "q.csv:2:4: `y` is not a number");
        assert_eq!(error("t,q1\n0,1,\n"), "q.csv:2:5: `` is not a number");
    }

    #[test]
    fn a_header_of_semicolons_or_tabs_is_told_to_use_commas() {
        let error = read_table("t;q1\n0;1\n".as_bytes(), "s.csv", 1 << 20).unwrap_err();
        assert_eq!(
            error.to_string(),
            "s.csv:1:1: names one column, `t;q1`, its fields separated by ';': separate them with commas"
        );
        let error = read_table("# tabs\nt\tq1\n0\t1\n".as_bytes(), "s.csv", 1 << 20).unwrap_err();
        assert!(
            error.to_string().starts_with("s.csv:2:1: names one column"),
            "{error}"
        );
    }

    #[test]
    fn a_byte_order_mark_is_not_part_of_the_header() {
        let table = read_table("\u{feff}t,q1\n0,1\n".as_bytes(), "bom.csv", 1 << 20).unwrap();
        assert_eq!(table.header, vec!["t", "q1"]);
    }

    fn table_missing_column() -> String {
        let (_dir, path) = written("one.csv", "t,q1\n0,1\n");
        let table = read_csv(&path, "one.csv", 1 << 20).unwrap();
        table.joint_columns("q", 2, true).unwrap_err().to_string()
    }
}
