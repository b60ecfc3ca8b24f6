//! Colors and styles. With `NO_COLOR` everything falls back to the default
//! style; labels and symbols carry the meaning, never color alone.

use ratatui::style::{Color, Modifier, Style};

/// The dashboard's palette.
#[derive(Debug, Clone, Copy)]
pub struct Theme {
    /// Use color at all.
    pub color: bool,
}

const CLASSES: [Color; 8] = [
    Color::Cyan,
    Color::Magenta,
    Color::Yellow,
    Color::Green,
    Color::LightBlue,
    Color::LightRed,
    Color::LightGreen,
    Color::LightMagenta,
];

impl Theme {
    /// Color of a possible orientation (by symmetry class).
    pub fn class(&self, c: usize) -> Color {
        if self.color {
            CLASSES[c % CLASSES.len()]
        } else {
            Color::Reset
        }
    }

    /// Plain foreground.
    pub fn fg(&self) -> Color {
        if self.color {
            Color::Gray
        } else {
            Color::Reset
        }
    }

    /// The fence, stops and marks.
    pub fn fence(&self) -> Color {
        if self.color {
            Color::White
        } else {
            Color::Reset
        }
    }

    /// Dim things (belt arrows, axes).
    pub fn dim(&self) -> Color {
        if self.color {
            Color::DarkGray
        } else {
            Color::Reset
        }
    }

    /// Highlighted things.
    pub fn highlight(&self) -> Style {
        let s = Style::default().add_modifier(Modifier::REVERSED | Modifier::BOLD);
        if self.color {
            s.fg(Color::Yellow).bg(Color::Black)
        } else {
            s
        }
    }

    /// Warnings.
    pub fn warn(&self) -> Style {
        if self.color {
            Style::default().fg(Color::Yellow)
        } else {
            Style::default()
        }
    }

    /// Errors.
    pub fn error(&self) -> Style {
        let s = Style::default().add_modifier(Modifier::BOLD);
        if self.color {
            s.fg(Color::White).bg(Color::Red)
        } else {
            s
        }
    }

    /// The status bar.
    pub fn status(&self) -> Style {
        if self.color {
            Style::default().fg(Color::Black).bg(Color::Gray)
        } else {
            Style::default().add_modifier(Modifier::REVERSED)
        }
    }
}

pub use crate::out::label;
