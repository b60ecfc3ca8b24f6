//! Errors in files the user gave: the file, the line and column, what is
//! wrong and how to fix it. One type for every kind of file, so every
//! reader reports the same way.

use std::ops::Range;

use miette::{Diagnostic, NamedSource, SourceSpan};
use thiserror::Error;

/// A file (part, plan, drawing) that could not be loaded: where, what,
/// and how to fix it. Shown with the offending line and a caret (miette),
/// or on one line in status bars.
#[derive(Debug, Clone, Error, Diagnostic)]
#[error("{}", self.one_line_plain())]
pub struct FileError {
    /// The file's path as given.
    pub path: String,
    /// 1-based line of the offending text (0 when the file could not be read).
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// What is wrong.
    pub message: String,
    /// How to fix it.
    #[help]
    pub help: Option<String>,
    #[source_code]
    src: NamedSource<String>,
    #[label("{label}")]
    span: Option<SourceSpan>,
    label: String,
}

impl FileError {
    pub fn new(
        path: &str,
        text: &str,
        span: Option<Range<usize>>,
        message: String,
        help: &str,
    ) -> Self {
        let (line, column) = span
            .as_ref()
            .map(|s| line_col(text, s.start))
            .unwrap_or((0, 0));
        let label = message.clone();
        FileError {
            path: path.to_string(),
            line,
            column,
            message,
            help: (!help.is_empty()).then(|| help.to_string()),
            src: NamedSource::new(path, text.to_string()),
            span: span.map(|s| SourceSpan::from(s.start..s.end.max(s.start))),
            label,
        }
    }

    /// An error reading the file itself (missing, unreadable): `what` is
    /// the kind of file (`part`, `plan`).
    pub fn io(path: &str, what: &str, err: &std::io::Error) -> Self {
        FileError::new(
            path,
            "",
            None,
            format!("cannot read the {what} file: {err}"),
            "check the path",
        )
    }

    /// `file:line:col: message`, or `file: message` when there is no
    /// position (the file could not be read at all).
    pub fn one_line_plain(&self) -> String {
        if self.line > 0 {
            format!(
                "{}:{}:{}: {}",
                self.path, self.line, self.column, self.message
            )
        } else {
            format!("{}: {}", self.path, self.message)
        }
    }

    /// One line, for status bars: `file:line:col: message (help)`.
    pub fn one_line(&self) -> String {
        let loc = if self.line > 0 {
            format!("{}:{}:{}", self.path, self.line, self.column)
        } else {
            self.path.clone()
        };
        match &self.help {
            Some(h) => format!("{loc}: {} ({h})", self.message),
            None => format!("{loc}: {}", self.message),
        }
    }
}

/// 1-based line and column (in characters) of a byte offset.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_counts_characters() {
        assert_eq!(line_col("ab\ncd", 4), (2, 2));
        assert_eq!(line_col("é\nx", 3), (2, 1));
        assert_eq!(line_col("", 10), (1, 1));
    }
}
