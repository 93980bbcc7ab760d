//! Where in an input file a problem sits, and how a message shows it: on
//! one line, with long quotations cut.

use std::fmt;

/// An expression as a message quotes it: whole up to 60 characters, else its
/// start and its length.
pub fn shortened(text: &str) -> String {
    let length = text.chars().count();
    if length <= 60 {
        text.to_string()
    } else {
        let start: String = text.chars().take(40).collect();
        format!("{start}... ({length} characters)")
    }
}

/// `text` on one line: control characters (a line break quoted from the
/// file, a tab in a name) shown escaped, as `\n`.
pub fn one_line(text: &str) -> String {
    text.chars()
        .map(|c| match c {
            c if c.is_control() => c.escape_default().to_string(),
            c => c.to_string(),
        })
        .collect()
}

/// Where in an input file a problem sits.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Location {
    /// The file as the user named it (never made absolute).
    pub file: String,
    /// 1-based line and column, where the parser knows them.
    pub line_col: Option<(usize, usize)>,
    /// 1-based joint index and joint name.
    pub joint: Option<(usize, String)>,
    /// An element of a URDF file: ``joint `elbow` `` or ``link `forearm` ``.
    pub element: Option<String>,
    /// The field, dotted from the joint (`link.inertia`) or the document root.
    pub field: Option<String>,
}

impl Location {
    /// `field` of `file` (no field when it is empty).
    pub fn field(file: &str, field: &str) -> Self {
        Location {
            file: file.to_string(),
            field: (!field.is_empty()).then(|| field.to_string()),
            ..Location::default()
        }
    }

    /// Line `line`, column `column` (both 1-based) of `file`.
    pub fn line_col(file: &str, line: usize, column: usize) -> Self {
        Location {
            file: file.to_string(),
            line_col: Some((line, column)),
            ..Location::default()
        }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some((line, col)) = self.line_col {
            write!(f, ":{line}:{col}")?;
        }
        if let Some((index, name)) = &self.joint {
            if name.is_empty() {
                write!(f, ": joint {index}")?;
            } else {
                write!(f, ": joint {index} ({name})")?;
            }
        }
        if let Some(element) = &self.element {
            write!(f, ": {element}")?;
        }
        if let Some(field) = &self.field {
            write!(f, ": {field}")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_location_prints_file_line_joint_and_field_in_that_order() {
        let location = Location {
            joint: Some((3, "elbow".into())),
            field: Some("link.mass".into()),
            ..Location::line_col("arm.yaml", 12, 5)
        };
        assert_eq!(
            location.to_string(),
            "arm.yaml:12:5: joint 3 (elbow): link.mass"
        );
        assert_eq!(Location::field("s.yaml", "").to_string(), "s.yaml");
    }

    #[test]
    fn control_characters_are_escaped_and_long_text_cut() {
        assert_eq!(one_line("a\nb\tc"), "a\\nb\\tc");
        let long = "x".repeat(100);
        assert_eq!(
            shortened(&long),
            format!("{}... (100 characters)", "x".repeat(40))
        );
    }
}
