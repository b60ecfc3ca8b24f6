//! Everything that can happen to the dashboard ([`Msg`]) and everything it
//! asks its runner to do ([`Effect`]).

use std::path::PathBuf;

use ratatui::crossterm::event::{KeyEvent, MouseEvent};

use super::jobs::{Job, JobDone, JobKind};

/// Everything that can happen.
#[derive(Debug, Clone, PartialEq)]
pub enum Msg {
    /// A key press.
    Key(KeyEvent),
    /// A mouse event.
    Mouse(MouseEvent),
    /// The terminal was resized.
    Resize(u16, u16),
    /// `dt` seconds passed (sent while playing, while a message is shown,
    /// and while planning).
    Tick(f64),
    /// The part file now reads `text` (at wall-clock time `at`, for the status bar).
    PartText {
        /// File content.
        text: String,
        /// When it was read, e.g. `12:04:31`.
        at: String,
    },
    /// The part file could not be read (deleted, renamed away, unreadable).
    PartMissing {
        /// Why.
        why: String,
    },
    /// The plan file now reads `text`.
    PlanText {
        /// File content.
        text: String,
        /// When it was read.
        at: String,
    },
    /// The plan file could not be read.
    PlanMissing {
        /// Why.
        why: String,
    },
    /// A save finished (or failed): the message for the status bar.
    Saved(Result<String, String>),
    /// A save would replace `path`, which exists: ask; `free` is the first
    /// free name beside it.
    SaveExists {
        /// The file that exists.
        path: PathBuf,
        /// A name that does not.
        free: PathBuf,
        /// What was to be written.
        text: String,
    },
    /// A background job finished.
    Job(JobDone),
    /// How far the planning job has got (units of work).
    Progress(u64),
    /// Go to step `step` (0-based) at `phase` of its motion (0: its start,
    /// 1: at rest), as `onejoc render --step --phase` asks.
    Seek {
        /// The step.
        step: usize,
        /// The phase.
        phase: f64,
    },
    /// Show the stable-push view on possible orientation `case` (0-based)
    /// of the current stage, or hide it.
    PushView(Option<usize>),
}

impl Msg {
    /// The message for a change the file watcher saw.
    pub fn of_watch(e: crate::watch::WatchEvent) -> Msg {
        use crate::watch::{FileEvent, Watched};
        match (e.file, e.event) {
            (Watched::Part, FileEvent::Changed(text)) => Msg::PartText { text, at: e.at },
            (Watched::Part, FileEvent::Missing(why)) => Msg::PartMissing { why },
            (Watched::Plan, FileEvent::Changed(text)) => Msg::PlanText { text, at: e.at },
            (Watched::Plan, FileEvent::Missing(why)) => Msg::PlanMissing { why },
        }
    }
}

/// Requests from `update` that the runner carries out (effects stay out of
/// the pure core).
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    /// Write `text` to `path` (atomically; an existing file only when
    /// `replace`, else the runner answers [`Msg::SaveExists`]).
    Save {
        /// Where.
        path: PathBuf,
        /// The plan file's text.
        text: String,
        /// Replace an existing file.
        replace: bool,
    },
    /// Start a job (replacing a waiting one of its kind).
    Spawn(Job),
    /// Cancel the running job of this kind, if any, and drop a waiting one.
    Cancel(JobKind),
}
