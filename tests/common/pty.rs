//! Driving the real binary under a pseudo-terminal, as a user's terminal
//! would: its screen output (escape sequences stripped) and its exit.

use std::io::{Read, Write};
use std::path::Path;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use portable_pty::{Child, CommandBuilder, PtySize, native_pty_system};

/// A program running in a pseudo-terminal.
pub struct Session {
    child: Box<dyn Child + Send + Sync>,
    writer: Box<dyn Write + Send>,
    output: Arc<Mutex<Vec<u8>>>,
    /// When it was started.
    pub started: Instant,
    // The master side must live as long as the session.
    _master: Box<dyn portable_pty::MasterPty + Send>,
}

/// `bytes` as text without escape sequences (CSI and OSC), so words the
/// terminal draws can be searched for.
pub fn strip(bytes: &[u8]) -> String {
    let s = String::from_utf8_lossy(bytes);
    let mut out = String::with_capacity(s.len());
    let mut it = s.chars().peekable();
    while let Some(c) = it.next() {
        if c != '\u{1b}' {
            out.push(c);
            continue;
        }
        match it.next() {
            Some('[') => {
                // CSI: parameters, then a final byte in @..~.
                for d in it.by_ref() {
                    if ('@'..='~').contains(&d) {
                        break;
                    }
                }
                // A cursor move is where a new run of text starts.
                out.push(' ');
            }
            Some(']') => {
                // OSC: up to BEL or ESC \.
                while let Some(d) = it.next() {
                    if d == '\u{7}' {
                        break;
                    }
                    if d == '\u{1b}' {
                        it.next();
                        break;
                    }
                }
            }
            _ => {}
        }
    }
    out
}

impl Session {
    /// Start `bin` with `args` in `cwd` on a `cols x rows` terminal.
    pub fn spawn(bin: &Path, args: &[&str], cwd: &Path, cols: u16, rows: u16) -> Session {
        let pair = native_pty_system()
            .openpty(PtySize {
                rows,
                cols,
                pixel_width: 0,
                pixel_height: 0,
            })
            .expect("a pseudo-terminal");
        let mut cmd = CommandBuilder::new(bin);
        for a in args {
            cmd.arg(a);
        }
        cmd.cwd(cwd);
        cmd.env("TERM", "xterm-256color");
        cmd.env_remove("NO_COLOR");
        let started = Instant::now();
        let child = pair.slave.spawn_command(cmd).expect("the program starts");
        drop(pair.slave);
        let mut reader = pair.master.try_clone_reader().expect("a reader");
        let writer = pair.master.take_writer().expect("a writer");
        let output = Arc::new(Mutex::new(Vec::new()));
        let sink = output.clone();
        std::thread::spawn(move || {
            let mut buf = [0u8; 8192];
            while let Ok(n) = reader.read(&mut buf) {
                if n == 0 {
                    break;
                }
                if let Ok(mut o) = sink.lock() {
                    o.extend_from_slice(&buf[..n]);
                }
            }
        });
        Session {
            child,
            writer,
            output,
            started,
            _master: pair.master,
        }
    }

    /// The screen output so far, as text.
    pub fn text(&self) -> String {
        strip(&self.output.lock().map(|o| o.clone()).unwrap_or_default())
    }

    /// Wait until the output holds `needle`; how long after the start it
    /// came, or `None` by `timeout`.
    pub fn wait_for(&self, needle: &str, timeout: Duration) -> Option<Duration> {
        let end = Instant::now() + timeout;
        while Instant::now() < end {
            if self.text().contains(needle) {
                return Some(self.started.elapsed());
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        None
    }

    /// Type `s`.
    pub fn send(&mut self, s: &str) {
        let _ = self.writer.write_all(s.as_bytes());
        let _ = self.writer.flush();
    }

    /// Wait for the program to exit: its exit code and how long it took
    /// from now, or `None` by `timeout` (then it is killed).
    pub fn wait_exit(&mut self, timeout: Duration) -> Option<(u32, Duration)> {
        let t0 = Instant::now();
        while t0.elapsed() < timeout {
            if let Ok(Some(status)) = self.child.try_wait() {
                return Some((status.exit_code(), t0.elapsed()));
            }
            std::thread::sleep(Duration::from_millis(1));
        }
        let _ = self.child.kill();
        None
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        let _ = self.child.kill();
    }
}

/// A near-circle of `n` vertices of radius 50 written with 6 decimals
/// (what a CAD export of a washer looks like): the part that took the
/// planner half a minute.
pub fn rounded_circle(n: usize) -> String {
    let v: Vec<String> = (0..n)
        .map(|i| {
            let a = i as f64 * std::f64::consts::TAU / n as f64;
            format!("[{:.6}, {:.6}]", 50.0 * a.cos(), 50.0 * a.sin())
        })
        .collect();
    // Exact (tolerance 0): at the default 0.01 mm it is round, answered at
    // once, and the tests that need a slow planner would not have one.
    format!(
        "name = \"washer\"\ntolerance = 0\nvertices = [{}]\n",
        v.join(", ")
    )
}

/// A near-circle of `n` vertices whose radius varies at random by up to 5%
/// (fixed seed): a few dozen orientations to tell apart and a planner that
/// searches for seconds before it answers that none of its plans fits.
#[allow(dead_code)] // used by the dashboard tests, not by the benches that share this file
pub fn noisy_circle(n: usize) -> String {
    let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
    let v: Vec<String> = (0..n)
        .map(|i| {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (x >> 11) as f64 / (1u64 << 53) as f64;
            let a = i as f64 * std::f64::consts::TAU / n as f64;
            let r = 50.0 * (1.0 + 0.05 * u);
            format!("[{:.6}, {:.6}]", r * a.cos(), r * a.sin())
        })
        .collect();
    format!("name = \"noisy\"\nvertices = [{}]\n", v.join(", "))
}
