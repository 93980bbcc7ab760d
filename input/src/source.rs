//! Reading an input file within bounds: every robot, URDF and scenario file
//! goes through here, so no input can make a tool read without end, and YAML
//! that nests without end is refused before the YAML parser sees it (its
//! time grows with the square of the nesting).

use std::io::Read;
use std::path::Path;

/// The largest robot or scenario YAML file read (bytes). The largest bundled
/// one is under 4 KiB; a 64-joint table is under 40 KiB.
pub const MAX_YAML_BYTES: u64 = 1 << 20;

/// The largest URDF file read (bytes). URDFs keep their meshes in other
/// files; the largest manufacturer URDFs are a few hundred KiB.
pub const MAX_URDF_BYTES: u64 = 16 << 20;

/// The deepest nesting of YAML flow collections (`[..]`, `{..}`) accepted.
pub const MAX_NESTING: usize = 32;

/// Reads a text file of at most `limit` bytes. The error says why, in the
/// words a message after the file name needs.
pub fn read_text(path: &Path, limit: u64) -> Result<String, String> {
    let file = std::fs::File::open(path).map_err(|e| format!("cannot read the file: {e}"))?;
    let mut bytes = Vec::new();
    file.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("cannot read the file: {e}"))?;
    if bytes.len() as u64 > limit {
        return Err(format!(
            "the file is larger than {} KiB, the most projdyn reads of a file of this kind",
            limit / 1024
        ));
    }
    let text = String::from_utf8(bytes)
        .map_err(|e| format!("cannot read the file: it is not UTF-8 text ({e})"))?;
    Ok(match without_bom(&text).len() {
        length if length == text.len() => text,
        _ => without_bom(&text).to_string(),
    })
}

/// The text after a UTF-8 byte-order mark, which is not part of the
/// document (editors on Windows write one).
pub fn without_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// Where YAML's flow collections nest deeper than [`MAX_NESTING`], as a
/// 1-based line and column. Brackets in quoted strings and comments do not count.
pub fn too_deep(text: &str) -> Option<(usize, usize)> {
    let (mut depth, mut line, mut column) = (0usize, 1usize, 0usize);
    let mut quote: Option<char> = None;
    let mut comment = false;
    let mut previous = '\n';
    for c in text.chars() {
        column += 1;
        if c == '\n' {
            line += 1;
            column = 0;
            comment = false;
            previous = c;
            continue;
        }
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => {}
            None if comment => {}
            None => match c {
                '"' | '\'' => quote = Some(c),
                '#' if previous.is_whitespace() => comment = true,
                '[' | '{' => {
                    depth += 1;
                    if depth > MAX_NESTING {
                        return Some((line, column));
                    }
                }
                ']' | '}' => depth = depth.saturating_sub(1),
                _ => {}
            },
        }
        previous = c;
    }
    None
}

/// Reads YAML text into `T`: a byte-order mark dropped, the nesting bound
/// checked, then serde. The error is where (line and column, when known) and
/// what, in the file's words ([`yaml_error_parts`]); the caller adds the file.
pub fn from_yaml<T: serde::de::DeserializeOwned>(
    text: &str,
) -> Result<T, (Option<(usize, usize)>, String)> {
    let text = without_bom(text);
    if let Some(line_col) = too_deep(text) {
        return Err((
            Some(line_col),
            format!("brackets nest more than {MAX_NESTING} deep"),
        ));
    }
    serde_yaml::from_str(text).map_err(|e| yaml_error_parts(&e, text))
}

/// The location and the message of a YAML error, in the words of the file:
/// list entries under `joints` become ``joint 3 (elbow)``, the parser's
/// internal type names and tag jargon are gone, and the position serde_yaml
/// appends moves into the location.
pub fn yaml_error_parts(error: &serde_yaml::Error, text: &str) -> (Option<(usize, usize)>, String) {
    let mut message = error.to_string();
    if let Some(cut) = message.find(" at line ") {
        message.truncate(cut);
    }
    let message = message
        .replace(
            "expected a YAML tag starting with '!'",
            "expected a single name, not a list or a map",
        )
        .replace(" as u128", "")
        .replace(" as i128", "")
        .replace("expected usize", "expected a whole number, 0 or more")
        .replace("expected u64", "expected a whole number, 0 or more")
        .replace("expected u32", "expected a whole number, 0 or more");
    let message = without_type_names(&message);
    let line_col = error.location().map(|l| (l.line(), l.column()));
    (
        line_col,
        with_joint_names(&message, text, line_col.map(|(l, _)| l)),
    )
}

/// `struct RawLink` (or any `Raw...` type) becomes "a map of fields".
fn without_type_names(message: &str) -> String {
    let mut out = String::new();
    let mut rest = message;
    while let Some(start) = rest.find("struct Raw") {
        out.push_str(&rest[..start]);
        let after = &rest[start + "struct ".len()..];
        let end = after
            .find(|c: char| !c.is_ascii_alphanumeric())
            .unwrap_or(after.len());
        out.push_str("a map of fields");
        rest = &after[end..];
    }
    out.push_str(rest);
    out
}

/// `joints[2]` at the start of a message becomes `joint 3 (name)`, the name
/// read from the document where it has one.
fn with_joint_names(message: &str, text: &str, line: Option<usize>) -> String {
    let Some(rest) = message.strip_prefix("joints[") else {
        return message.to_string();
    };
    let Some((index, rest)) = rest.split_once(']') else {
        return message.to_string();
    };
    let Ok(index) = index.parse::<usize>() else {
        return message.to_string();
    };
    let name = serde_yaml::from_str::<serde_yaml::Value>(text)
        .ok()
        .and_then(|doc| {
            doc.get("joints")?
                .get(index)?
                .get("name")?
                .as_str()
                .map(str::to_string)
        })
        // A document that does not parse (a duplicate field): the entry's
        // `name:` at or above the error's line, within its list item.
        .or_else(|| line.and_then(|l| name_near(text, l)));
    let joint = match name {
        Some(name) => format!("joint {} ({name})", index + 1),
        None => format!("joint {}", index + 1),
    };
    let rest = rest
        .strip_prefix('.')
        .map_or_else(|| rest.to_string(), |field| format!(": {field}"));
    format!("{joint}{rest}")
}

/// The `name: value` of the list entry holding 1-based `line` of `text`:
/// on that line or above it, up to the line that starts the entry (`- `).
fn name_near(text: &str, line: usize) -> Option<String> {
    let lines: Vec<&str> = text.lines().take(line).collect();
    for l in lines.iter().rev() {
        if let Some(at) = l.find("name:") {
            let before = l[..at].chars().last();
            if before.map_or(true, |c| matches!(c, ' ' | '{' | ',' | '-')) {
                let value: String = l[at + 5..]
                    .trim_start()
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect();
                if !value.is_empty() {
                    return Some(value);
                }
            }
        }
        if l.trim_start().starts_with("- ") {
            break;
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_duplicate_field_names_its_joint() {
        for text in [
            "joints:\n  - {name: j1, a: 0}\n  - {name: elbow, armature: 0.1, armature: 0.2}\n",
            "joints:\n  - name: j1\n  - name: elbow\n    armature: 0.1\n    armature: 0.2\n",
        ] {
            // The document does not parse: the name is read near the error's line.
            let error = serde_yaml::from_str::<serde_yaml::Value>(text).unwrap_err();
            let located = with_joint_names(
                "joints[1]: duplicate field `armature`",
                text,
                error.location().map(|l| l.line()),
            );
            assert_eq!(
                located, "joint 2 (elbow): duplicate field `armature`",
                "{text}"
            );
        }
    }

    #[test]
    fn deep_flow_nesting_is_found_and_quoted_brackets_are_not() {
        let deep = format!("a: {}1{}", "[".repeat(40), "]".repeat(40));
        assert_eq!(too_deep(&deep), Some((1, 4 + MAX_NESTING)));
        let fine = format!("a: {}1{}", "[".repeat(5), "]".repeat(5));
        assert_eq!(too_deep(&fine), None);
        let quoted = format!("description: \"{}\"\n# {}", "[".repeat(40), "{".repeat(40));
        assert_eq!(too_deep(&quoted), None);
    }

    #[test]
    fn a_file_over_the_limit_is_refused_and_a_byte_order_mark_dropped() {
        let dir = crate::scratch::Scratch::new("source");
        let big = dir.written("big.yaml", vec![b'#'; (MAX_YAML_BYTES + 1) as usize]);
        let error = read_text(&big, MAX_YAML_BYTES).unwrap_err();
        assert!(error.contains("larger than 1024 KiB"), "{error}");
        let marked = dir.written("bom.yaml", "\u{feff}name: x\n");
        assert_eq!(
            read_text(&marked, MAX_YAML_BYTES).ok().as_deref(),
            Some("name: x\n")
        );
    }

    #[test]
    fn a_device_that_never_ends_is_cut_at_the_limit() {
        let zero = Path::new("/dev/zero");
        if zero.exists() {
            let error = read_text(zero, 4096).unwrap_err();
            assert!(error.contains("larger than 4 KiB"), "{error}");
        }
    }
}
