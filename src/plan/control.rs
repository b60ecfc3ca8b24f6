//! Cancelling a planner and following its progress from another thread
//! (the dashboard's "planning… press Esc to cancel").
//!
//! A [`Control`] is installed for the duration of a call with [`with`];
//! the planners' long loops call [`checkpoint`], which counts their work
//! and says whether to stop. Outside [`with`] a checkpoint costs one
//! thread-local read and never stops anything, so the command line and
//! the tests plan as before. A planner that stops returns
//! [`super::PlanOutcome::SearchLimit`] with the reason "cancelled".
//!
//! ```
//! use onejoc::plan::control::{self, Control};
//! let ctl = Control::default();
//! ctl.cancel();
//! assert!(control::with(&ctl, || control::checkpoint(1)));
//! assert!(!control::checkpoint(1), "outside `with` nothing stops");
//! ```

use std::cell::RefCell;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// A handle shared by the thread that plans and the one that watches.
#[derive(Debug, Clone, Default)]
pub struct Control {
    cancelled: Arc<AtomicBool>,
    work: Arc<AtomicU64>,
}

impl Control {
    /// Ask the planner to stop at its next checkpoint.
    pub fn cancel(&self) {
        self.cancelled.store(true, Ordering::Relaxed);
    }

    /// Whether it was asked to.
    pub fn is_cancelled(&self) -> bool {
        self.cancelled.load(Ordering::Relaxed)
    }

    /// Units of work done so far (states visited, layers built).
    pub fn work(&self) -> u64 {
        self.work.load(Ordering::Relaxed)
    }
}

thread_local! {
    static CURRENT: RefCell<Option<Control>> = const { RefCell::new(None) };
}

/// Run `f` with `ctl` installed on this thread.
pub fn with<T>(ctl: &Control, f: impl FnOnce() -> T) -> T {
    let prev = CURRENT.with(|c| c.replace(Some(ctl.clone())));
    let out = f();
    CURRENT.with(|c| *c.borrow_mut() = prev);
    out
}

/// Count `n` units of work; `true` when the planner should stop.
pub fn checkpoint(n: u64) -> bool {
    CURRENT.with(|c| {
        c.borrow().as_ref().is_some_and(|ctl| {
            ctl.work.fetch_add(n, Ordering::Relaxed);
            ctl.is_cancelled()
        })
    })
}

/// Whether the installed control asks to stop (without counting work).
pub fn cancelled() -> bool {
    CURRENT.with(|c| c.borrow().as_ref().is_some_and(Control::is_cancelled))
}

/// The reason a cancelled planner gives.
pub const CANCELLED: &str = "cancelled";
