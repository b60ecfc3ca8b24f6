//! The terminal runner: input, animation ticks, the file watcher and the
//! background jobs all send [`Msg`]s on one channel; the screen is drawn
//! after each batch. The UI thread never waits for work: jobs run on
//! worker threads, one of each kind at a time (a newer request replaces a
//! waiting one, and cancels the running one when its answer is no longer
//! wanted).

use std::collections::HashMap;
use std::io;
use std::sync::mpsc::{self, RecvTimeoutError, Sender};
use std::time::{Duration, Instant};

use ratatui::crossterm::event::{self, DisableMouseCapture, EnableMouseCapture, Event};
use ratatui::crossterm::execute;

use super::app::{App, Effect, Msg};
use super::jobs::{Cancel, Job, JobDone, JobKind};
use super::view;

/// Animation frame interval while playing.
pub const FRAME: Duration = Duration::from_millis(33);

/// How often the planner's progress is shown while it plans.
pub const PROGRESS: Duration = Duration::from_millis(100);

/// The background jobs: what runs and what waits, by kind.
#[derive(Debug, Default)]
pub struct Jobs {
    running: HashMap<JobKind, Cancel>,
    queued: HashMap<JobKind, Job>,
}

impl Jobs {
    fn start(&mut self, job: Job, tx: &Sender<Msg>) {
        let cancel = Cancel::default();
        self.running.insert(job.kind(), cancel.clone());
        let tx = tx.clone();
        std::thread::spawn(move || {
            let _ = tx.send(job.run(&cancel));
        });
    }

    /// Start `job`, or queue it behind the running one of its kind.
    pub fn spawn(&mut self, job: Job, tx: &Sender<Msg>) {
        let kind = job.kind();
        if self.running.contains_key(&kind) {
            // A plan for an older generation is not wanted any more.
            if kind == JobKind::Plan
                && let Some(c) = self.running.get(&kind)
            {
                c.cancel();
            }
            self.queued.insert(kind, job);
        } else {
            self.start(job, tx);
        }
    }

    /// Cancel the running job of `kind` and drop a waiting one.
    pub fn cancel(&mut self, kind: JobKind) {
        self.queued.remove(&kind);
        if let Some(c) = self.running.get(&kind) {
            c.cancel();
        }
    }

    /// How far the running job of `kind` has got, if one runs.
    pub fn progress(&self, kind: JobKind) -> Option<u64> {
        self.running.get(&kind).map(Cancel::work)
    }

    /// A job of `kind` answered: start the waiting one, if any.
    pub fn finished(&mut self, kind: JobKind, tx: &Sender<Msg>) {
        self.running.remove(&kind);
        if let Some(job) = self.queued.remove(&kind) {
            self.start(job, tx);
        }
    }
}

/// Carry out an effect, reporting back as a message when it is done here.
pub fn perform(effect: Effect, tx: &Sender<Msg>, jobs: &mut Jobs) -> Option<Msg> {
    match effect {
        Effect::Save {
            path,
            text,
            replace,
        } => Some(match crate::files::write(&path, text.as_bytes(), replace) {
            Ok(()) => Msg::Saved(Ok(format!("saved {}", path.display()))),
            Err(crate::files::WriteError::Exists(_)) => Msg::SaveExists {
                free: crate::files::free_name(&path),
                path,
                text,
            },
            Err(e) => Msg::Saved(Err(e.to_string())),
        }),
        Effect::Spawn(job) => {
            jobs.spawn(job, tx);
            None
        }
        Effect::Cancel(kind) => {
            jobs.cancel(kind);
            None
        }
    }
}

fn spawn_input(tx: Sender<Msg>) {
    std::thread::spawn(move || {
        loop {
            let msg = match event::read() {
                Ok(Event::Key(k)) => Msg::Key(k),
                Ok(Event::Mouse(m)) => Msg::Mouse(m),
                Ok(Event::Resize(w, h)) => Msg::Resize(w, h),
                Ok(_) => continue,
                Err(_) => return,
            };
            if tx.send(msg).is_err() {
                return;
            }
        }
    });
}

fn kind_of(done: &JobDone) -> JobKind {
    match done {
        JobDone::Planned { .. } => JobKind::Plan,
        JobDone::Analysis { .. } => JobKind::Analysis,
        JobDone::Picture { .. } => JobKind::Picture,
        JobDone::Trial { .. } => JobKind::Trial,
        JobDone::Design { .. } => JobKind::Design,
        JobDone::Cancelled(k) => *k,
    }
}

/// Run the dashboard until the user quits. `setup` gets the channel's
/// sender (for the file watcher) before the first frame; `first` are the
/// effects the app asked for when it was made.
pub fn run(mut app: App, first: Vec<Effect>, setup: impl FnOnce(Sender<Msg>)) -> io::Result<()> {
    let mut terminal = ratatui::try_init()?;
    let _ = execute!(io::stdout(), EnableMouseCapture);
    let prev = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let _ = execute!(io::stdout(), DisableMouseCapture);
        prev(info);
    }));
    let result = (|| -> io::Result<()> {
        let (tx, rx) = mpsc::channel();
        spawn_input(tx.clone());
        setup(tx.clone());
        let mut jobs = Jobs::default();
        let size = terminal.size()?;
        let mut pending = first;
        pending.extend(app.update(Msg::Resize(size.width, size.height)));
        while let Some(e) = pending.pop() {
            if let Some(back) = perform(e, &tx, &mut jobs) {
                pending.extend(app.update(back));
            }
        }
        let mut last_tick = Instant::now();
        while !app.quit {
            terminal.draw(|f| view(&app, f))?;
            // Block until something happens; tick only while playing or
            // while a message waits to expire; look at the planner's
            // progress while it plans.
            let planning = jobs.progress(JobKind::Plan).is_some();
            let wait = if app.wants_ticks() {
                FRAME.saturating_sub(last_tick.elapsed())
            } else if planning {
                PROGRESS
            } else {
                Duration::from_secs(3600)
            };
            let first = match rx.recv_timeout(wait) {
                Ok(m) => Some(m),
                Err(RecvTimeoutError::Timeout) => None,
                Err(RecvTimeoutError::Disconnected) => break,
            };
            let mut batch: Vec<Msg> = first.into_iter().collect();
            batch.extend(rx.try_iter());
            if app.wants_ticks() && last_tick.elapsed() >= FRAME {
                batch.push(Msg::Tick(last_tick.elapsed().as_secs_f64()));
                last_tick = Instant::now();
            } else if !app.wants_ticks() {
                last_tick = Instant::now();
            }
            if let Some(w) = jobs.progress(JobKind::Plan) {
                batch.push(Msg::Progress(w));
            }
            for m in batch {
                if let Msg::Job(done) = &m {
                    jobs.finished(kind_of(done), &tx);
                }
                let mut effects = app.update(m);
                while let Some(e) = effects.pop() {
                    if let Some(back) = perform(e, &tx, &mut jobs) {
                        effects.extend(app.update(back));
                    }
                }
                if app.quit {
                    break;
                }
            }
        }
        Ok(())
    })();
    let _ = execute!(io::stdout(), DisableMouseCapture);
    ratatui::restore();
    result
}
