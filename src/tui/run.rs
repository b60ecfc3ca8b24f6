//! The terminal runner: input thread, animation ticks, file watcher, all on
//! one channel of [`Msg`]s; draws after each batch of messages.

use std::io;
use std::sync::mpsc::{self, RecvTimeoutError, Sender};
use std::time::{Duration, Instant};

use ratatui::crossterm::event::{self, DisableMouseCapture, EnableMouseCapture, Event};
use ratatui::crossterm::execute;

use super::app::{App, Effect, Msg};
use super::view;

/// Animation frame interval while playing.
pub const FRAME: Duration = Duration::from_millis(33);

/// Carry out an effect, reporting back as a message.
pub fn perform(effect: Effect) -> Msg {
    match effect {
        Effect::Save { path, text } => {
            let r = path
                .parent()
                .map_or(Ok(()), std::fs::create_dir_all)
                .and_then(|_| std::fs::write(&path, text));
            Msg::Saved(match r {
                Ok(()) => Ok(format!("saved {}", path.display())),
                Err(e) => Err(format!("cannot save {}: {e}", path.display())),
            })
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

/// Run the dashboard until the user quits. `setup` gets the channel's
/// sender (for the file watcher) before the first frame.
pub fn run(mut app: App, setup: impl FnOnce(Sender<Msg>)) -> io::Result<()> {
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
        setup(tx);
        let size = terminal.size()?;
        app.update(Msg::Resize(size.width, size.height));
        let mut last_tick = Instant::now();
        while !app.quit {
            terminal.draw(|f| view(&app, f))?;
            // Block until something happens; tick only while playing.
            let wait = if app.playing {
                FRAME.saturating_sub(last_tick.elapsed())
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
            if app.playing && last_tick.elapsed() >= FRAME {
                batch.push(Msg::Tick(last_tick.elapsed().as_secs_f64()));
                last_tick = Instant::now();
            } else if !app.playing {
                last_tick = Instant::now();
            }
            for m in batch {
                for e in app.update(m) {
                    let back = perform(e);
                    app.update(back);
                }
            }
        }
        Ok(())
    })();
    let _ = execute!(io::stdout(), DisableMouseCapture);
    ratatui::restore();
    result
}
