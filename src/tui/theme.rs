//! Colors and styles, made once (after gitui's `ui/style.rs`): plain with
//! `NO_COLOR`, and a palette for dark or for light terminals
//! (`--theme light`). Labels and symbols carry the meaning, never color
//! alone.

use ratatui::style::{Color, Modifier, Style};

pub use crate::out::label;

/// Which terminal background the colors are for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Palette {
    /// Light text on a dark background.
    #[default]
    Dark,
    /// Dark text on a light background.
    Light,
    /// No color at all (what `NO_COLOR` asks for).
    Plain,
}

/// The dashboard's styles.
#[derive(Debug, Clone, Copy)]
pub struct Theme {
    /// Whether there is color at all.
    pub color: bool,
    classes: [Color; 8],
    fg: Color,
    fence: Color,
    dim: Color,
    highlight: Style,
    warn: Style,
    error: Style,
    ok: Style,
    status: Style,
    focus: Style,
}

const DARK: [Color; 8] = [
    Color::Cyan,
    Color::Magenta,
    Color::Yellow,
    Color::Green,
    Color::LightBlue,
    Color::LightRed,
    Color::LightGreen,
    Color::LightMagenta,
];

const LIGHT: [Color; 8] = [
    Color::Blue,
    Color::Magenta,
    Color::Rgb(150, 100, 0),
    Color::Rgb(0, 120, 0),
    Color::Rgb(0, 90, 160),
    Color::Red,
    Color::Rgb(0, 130, 110),
    Color::Rgb(140, 0, 140),
];

impl Theme {
    /// The theme for a palette.
    pub fn new(p: Palette) -> Theme {
        let bold = Style::default().add_modifier(Modifier::BOLD);
        let rev = Style::default().add_modifier(Modifier::REVERSED | Modifier::BOLD);
        match p {
            Palette::Plain => Theme {
                color: false,
                classes: [Color::Reset; 8],
                fg: Color::Reset,
                fence: Color::Reset,
                dim: Color::Reset,
                highlight: rev,
                warn: Style::default(),
                error: bold,
                ok: Style::default(),
                status: Style::default().add_modifier(Modifier::REVERSED),
                focus: bold,
            },
            Palette::Dark => Theme {
                color: true,
                classes: DARK,
                fg: Color::Gray,
                fence: Color::White,
                dim: Color::DarkGray,
                highlight: rev.fg(Color::Yellow).bg(Color::Black),
                warn: Style::default().fg(Color::Yellow),
                error: bold.fg(Color::White).bg(Color::Red),
                ok: Style::default().fg(Color::Black).bg(Color::Green),
                status: Style::default().fg(Color::Black).bg(Color::Gray),
                focus: bold.fg(Color::Yellow),
            },
            Palette::Light => Theme {
                color: true,
                classes: LIGHT,
                fg: Color::Black,
                fence: Color::Black,
                dim: Color::Gray,
                highlight: rev.fg(Color::Blue).bg(Color::White),
                warn: Style::default().fg(Color::Rgb(160, 80, 0)),
                error: bold.fg(Color::White).bg(Color::Red),
                ok: Style::default().fg(Color::White).bg(Color::Rgb(0, 120, 0)),
                status: Style::default().fg(Color::White).bg(Color::DarkGray),
                focus: bold.fg(Color::Blue),
            },
        }
    }

    /// Color of a possible orientation (by symmetry class).
    pub fn class(&self, c: usize) -> Color {
        self.classes[c % self.classes.len()]
    }

    /// Plain foreground.
    pub fn fg(&self) -> Color {
        self.fg
    }

    /// The fence, stops and marks.
    pub fn fence(&self) -> Color {
        self.fence
    }

    /// Dim things (belt arrows, axes, runs not followed).
    pub fn dim(&self) -> Color {
        self.dim
    }

    /// The current step.
    pub fn highlight(&self) -> Style {
        self.highlight
    }

    /// Warnings.
    pub fn warn(&self) -> Style {
        self.warn
    }

    /// Errors and the break.
    pub fn error(&self) -> Style {
        self.error
    }

    /// A valid verdict.
    pub fn ok(&self) -> Style {
        self.ok
    }

    /// The status bar.
    pub fn status(&self) -> Style {
        self.status
    }

    /// The focused panel's title.
    pub fn focus(&self) -> Style {
        self.focus
    }
}
