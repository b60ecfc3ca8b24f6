//! File watching for hot reload (notify).
//!
//! Editors save in many ways: in place, write-a-temporary-then-rename,
//! delete-and-recreate, with backup and lock files beside the file. Watching
//! the file itself stops after the first rename-save, so each file's
//! *directory* is watched and events are filtered to the file's name. One
//! save produces a burst of events; they are coalesced: the file is read once
//! the directory has been quiet for [`DEBOUNCE`] (or [`MAX_DELAY`] into a
//! continuous burst), so one save gives one reload.
//!
//! Only changes of content are reported: access events (a `cat`, a `diff`,
//! the watcher's own read) are ignored, and a file read with the same bytes
//! as last time is not a change. The watcher knows nothing of the dashboard:
//! it reports [`WatchEvent`]s to a sink, which the dashboard maps to its own
//! messages.

use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use notify::{Config, PollWatcher, RecommendedWatcher, RecursiveMode, Watcher};

use notify::EventKind;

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

/// Which of the dashboard's files an event is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Watched {
    /// The part file.
    Part,
    /// The plan file being debugged.
    Plan,
}

/// A change of one watched file, as the sink receives it.
#[derive(Debug, Clone, PartialEq)]
pub struct WatchEvent {
    /// Which file.
    pub file: Watched,
    /// What it now holds.
    pub event: FileEvent,
    /// Wall-clock time of the read, `HH:MM:SS`.
    pub at: String,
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
    let kick = tx.clone();
    // The file as it is before the watch starts: a change made while the
    // watch is being set up is then a difference, not the baseline (the
    // thread used to read its baseline after the watch started, and a file
    // created in between was never reported).
    let first = read(&path);
    let handler = move |res: notify::Result<notify::Event>| {
        if let Ok(ev) = res
            && !matches!(ev.kind, EventKind::Access(_))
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
    // A change before the watch was listening has no event: look once.
    if read(&path) != first {
        let _ = kick.send(());
    }
    std::thread::spawn(move || {
        // What the sink was last told: a burst that leaves the bytes as
        // they were (a touch, a save without changes) is not reported.
        let mut last: Option<FileEvent> = Some(first);
        while rx.recv().is_ok() {
            let start = Instant::now();
            loop {
                match rx.recv_timeout(DEBOUNCE) {
                    Ok(()) if start.elapsed() < MAX_DELAY => continue,
                    Ok(()) | Err(RecvTimeoutError::Timeout) => break,
                    Err(RecvTimeoutError::Disconnected) => return,
                }
            }
            let now = read(&path);
            if last.as_ref() == Some(&now) {
                continue;
            }
            last = Some(now.clone());
            if !sink(now) {
                return;
            }
        }
    });
    Ok(WatchHandle { _watcher: watcher })
}

/// Watch the dashboard's part and plan files, calling `sink` with each
/// change (it returns `false` to stop). A watch that cannot start is
/// reported to the sink as the file missing, with why.
pub fn watch_files(
    part: Option<PathBuf>,
    plan: Option<PathBuf>,
    poll: bool,
    sink: impl Fn(WatchEvent) -> bool + Clone + Send + 'static,
) -> Vec<WatchHandle> {
    let mut handles = Vec::new();
    for (file, path) in [(Watched::Part, part), (Watched::Plan, plan)] {
        let Some(p) = path else { continue };
        let s = sink.clone();
        match watch_file(&p, poll, move |event| {
            s(WatchEvent {
                file,
                event,
                at: clock_hms(),
            })
        }) {
            Ok(h) => handles.push(h),
            Err(e) => {
                sink(WatchEvent {
                    file,
                    event: FileEvent::Missing(format!("cannot watch {}: {e}", p.display())),
                    at: clock_hms(),
                });
            }
        }
    }
    handles
}
