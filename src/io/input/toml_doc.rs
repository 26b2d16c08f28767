//! TOML documents whose errors name the field: `initial.r: invalid length 4, expected an array
//! of exactly 3 numbers` (the path comes from `serde_path_to_error`; the position and the excerpt
//! of the line from the TOML parser, cut to a readable length).

use serde::de::DeserializeOwned;

use super::echo::shorten_message;

/// A TOML document that is not a `T`: one line that starts with the field's path (when the
/// error is in a field) and ends with the line and column, cut to a readable length.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct TomlError(pub String);

impl TomlError {
    /// Whether the message mentions `s` (for tests and callers that match on a field).
    pub fn contains(&self, s: &str) -> bool {
        self.0.contains(s)
    }

    /// Whether the message starts with `s` (e.g. the field's path).
    pub fn starts_with(&self, s: &str) -> bool {
        self.0.starts_with(s)
    }
}

/// Parse `text` as a `T`; on error, one line that starts with the field's path.
pub(crate) fn parse_toml<T: DeserializeOwned>(text: &str) -> Result<T, TomlError> {
    let de = toml::Deserializer::new(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        // the parser's message: "TOML parse error at line L, column C | excerpt | ^ | message"
        let msg = inner.message().trim().to_string();
        let unnamed = path == "." || path.is_empty();
        // without a field path (a syntax error), the line itself says where
        let at = inner.span().map(|s| {
            let (l, c) = line_col(text, s.start);
            let line = text.lines().nth(l - 1).unwrap_or("").trim();
            if unnamed && !line.is_empty() {
                format!(" (line {l}, column {c}: `{}`)", super::echo::shown(line))
            } else {
                format!(" (line {l}, column {c})")
            }
        });
        let field = if unnamed { String::new() } else { format!("{path}: ") };
        TomlError(shorten_message(&format!("{field}{msg}{}", at.unwrap_or_default()).replace('\n', " ")))
    })
}

/// 1-based line and column of byte offset `at`.
fn line_col(text: &str, at: usize) -> (usize, usize) {
    let before = &text.as_bytes()[..at.min(text.len())];
    let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
    let col = before.iter().rev().take_while(|&&b| b != b'\n').count() + 1;
    (line, col)
}
