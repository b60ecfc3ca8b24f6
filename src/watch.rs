//! File watching for hot reload (notify).
//!
//! Editors save in many ways: in place, write-a-temporary-then-rename,
//! delete-and-recreate, with backup and lock files beside the file. Watching
//! the file itself stops after the first rename-save, so each file's
//! *directory* is watched and events are filtered to the file's name. One
//! save produces a burst of events; they are coalesced: the file is read once
//! the directory has been quiet for [`DEBOUNCE`] (or [`MAX_DELAY`] into a
//! continuous burst), so one save gives one reload.

use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, RecvTimeoutError, Sender};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use notify::{Config, PollWatcher, RecommendedWatcher, RecursiveMode, Watcher};

use crate::tui::app::Msg;

/// Quiet time that ends a burst of events (see BENCHMARKS.md for why).
pub const DEBOUNCE: Duration = Duration::from_millis(30);
/// Longest a continuous burst delays a reload.
pub const MAX_DELAY: Duration = Duration::from_millis(250);
/// Poll interval with `--poll`.
pub const POLL_INTERVAL: Duration = Duration::from_millis(200);

/// What a watched file now holds.
#[derive(Debug, Clone, PartialEq)]
pub enum FileEvent {
    /// Its content (lossily decoded if not UTF-8, so parsing reports it).
    Changed(String),
    /// It cannot be read (deleted, renamed away, unreadable): why.
    Missing(String),
}

/// A running watch; dropping it stops watching.
pub struct WatchHandle {
    _watcher: Box<dyn Watcher + Send>,
}

impl std::fmt::Debug for WatchHandle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("WatchHandle")
    }
}

/// Wall-clock time of day, `HH:MM:SS` (UTC), for the status bar.
pub fn clock_hms() -> String {
    let s = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    format!("{:02}:{:02}:{:02}", (s / 3600) % 24, (s / 60) % 60, s % 60)
}

fn read(path: &Path) -> FileEvent {
    match std::fs::read(path) {
        Ok(bytes) => FileEvent::Changed(String::from_utf8_lossy(&bytes).into_owned()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            FileEvent::Missing("the file is gone".into())
        }
        Err(e) => FileEvent::Missing(e.to_string()),
    }
}

/// Watch `path`; call `sink` with the file's state after each coalesced
/// burst of changes. `poll` uses a polling watcher (for filesystems that
/// send no events).
pub fn watch_file(
    path: &Path,
    poll: bool,
    sink: impl Fn(FileEvent) -> bool + Send + 'static,
) -> notify::Result<WatchHandle> {
    let path = path.to_path_buf();
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path.file_name().map(|n| n.to_os_string());
    let (tx, rx) = mpsc::channel::<()>();
    let handler = move |res: notify::Result<notify::Event>| {
        if let Ok(ev) = res
            && ev
                .paths
                .iter()
                .any(|p| p.file_name().map(|n| n.to_os_string()) == name)
        {
            let _ = tx.send(());
        }
    };
    let mut watcher: Box<dyn Watcher + Send> = if poll {
        let cfg = Config::default()
            .with_poll_interval(POLL_INTERVAL)
            .with_compare_contents(true);
        Box::new(PollWatcher::new(handler, cfg)?)
    } else {
        Box::new(RecommendedWatcher::new(handler, Config::default())?)
    };
    watcher.watch(&dir, RecursiveMode::NonRecursive)?;
    std::thread::spawn(move || {
        while rx.recv().is_ok() {
            let start = Instant::now();
            loop {
                match rx.recv_timeout(DEBOUNCE) {
                    Ok(()) if start.elapsed() < MAX_DELAY => continue,
                    Ok(()) | Err(RecvTimeoutError::Timeout) => break,
                    Err(RecvTimeoutError::Disconnected) => return,
                }
            }
            if !sink(read(&path)) {
                return;
            }
        }
    });
    Ok(WatchHandle { _watcher: watcher })
}

/// Watch the dashboard's part and plan files, feeding the app's channel.
pub fn watch_files(
    part: Option<PathBuf>,
    plan: Option<PathBuf>,
    poll: bool,
    tx: Sender<Msg>,
) -> Vec<WatchHandle> {
    let mut handles = Vec::new();
    if let Some(p) = part {
        let t = tx.clone();
        let shown = p.display().to_string();
        match watch_file(&p, poll, move |e| {
            t.send(match e {
                FileEvent::Changed(text) => Msg::PartText {
                    text,
                    at: clock_hms(),
                },
                FileEvent::Missing(why) => Msg::PartMissing { why },
            })
            .is_ok()
        }) {
            Ok(h) => handles.push(h),
            Err(e) => {
                let _ = tx.send(Msg::PartMissing {
                    why: format!("cannot watch {shown}: {e}"),
                });
            }
        }
    }
    if let Some(p) = plan {
        let t = tx.clone();
        if let Ok(h) = watch_file(&p, poll, move |e| match e {
            FileEvent::Changed(text) => t
                .send(Msg::PlanText {
                    text,
                    at: clock_hms(),
                })
                .is_ok(),
            FileEvent::Missing(_) => true,
        }) {
            handles.push(h);
        }
    }
    handles
}
