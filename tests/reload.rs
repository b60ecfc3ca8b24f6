//! Hot reload against a real notify watcher in a temporary directory,
//! driving the app core without a terminal. Each test waits (with a
//! timeout) for the expected state instead of sleeping a fixed time.

use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, Receiver};
use std::time::{Duration, Instant};

use onejoc::part::load_part;
use onejoc::plan::PlanOptions;
use onejoc::tui::app::{App, Init, Msg};
use onejoc::tui::{open, send};
use onejoc::watch::{WatchHandle, watch_files};

const TRI: &str = "name = \"tri\"\nvertices = [[0, 0], [60, 0], [0, 30]]\n";

fn shape(name: &str, x: u32) -> String {
    format!("name = \"{name}\"\nvertices = [[0, 0], [{x}, 0], [0, 30]]\n")
}

struct Rig {
    _dir: tempfile::TempDir,
    path: PathBuf,
    app: App,
    rx: Receiver<Msg>,
    _watch: Vec<WatchHandle>,
}

fn rig(poll: bool) -> Rig {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("part.toml");
    std::fs::write(&path, TRI).unwrap();
    let part = load_part(&path).unwrap();
    let app = open(Init::new(part, Some(path.clone()), PlanOptions::default())).unwrap();
    assert_eq!(app.part_text.as_deref(), Some(TRI));
    let (tx, rx) = mpsc::channel();
    let watch = watch_files(Some(path.clone()), None, poll, move |e| {
        tx.send(Msg::of_watch(e)).is_ok()
    });
    assert_eq!(watch.len(), 1);
    // Let the watcher settle before the first edit.
    std::thread::sleep(Duration::from_millis(if poll { 400 } else { 50 }));
    Rig {
        _dir: dir,
        path,
        app,
        rx,
        _watch: watch,
    }
}

impl Rig {
    /// Apply messages until `pred` holds; false on timeout.
    fn wait(&mut self, timeout: Duration, pred: impl Fn(&App) -> bool) -> bool {
        let end = Instant::now() + timeout;
        while !pred(&self.app) {
            let left = end.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return false;
            }
            if let Ok(m) = self.rx.recv_timeout(left.min(Duration::from_millis(50))) {
                send(&mut self.app, m);
            }
        }
        true
    }

    /// Drain what arrives within `d` (to see that nothing else comes).
    fn settle(&mut self, d: Duration) {
        let end = Instant::now() + d;
        while let Ok(m) = self
            .rx
            .recv_timeout(end.saturating_duration_since(Instant::now()))
        {
            send(&mut self.app, m);
        }
    }
}

const T: Duration = Duration::from_secs(5);

fn dir(p: &Path) -> &Path {
    p.parent().unwrap()
}

#[test]
fn in_place_write() {
    let mut r = rig(false);
    std::fs::write(&r.path, shape("in place", 80)).unwrap();
    assert!(r.wait(T, |a| a.part.name == "in place"));
    assert!(r.app.error.is_none());
    r.settle(Duration::from_millis(200));
    assert_eq!(r.app.reloads, 1, "one save, one reload");
}

#[test]
fn write_temp_then_rename() {
    let mut r = rig(false);
    let tmp = dir(&r.path).join(".part.toml.tmp123");
    std::fs::write(&tmp, shape("renamed", 70)).unwrap();
    std::fs::rename(&tmp, &r.path).unwrap();
    assert!(r.wait(T, |a| a.part.name == "renamed"));
    // The watch survives the rename: a second save is seen too.
    let tmp2 = dir(&r.path).join(".part.toml.tmp456");
    std::fs::write(&tmp2, shape("renamed again", 75)).unwrap();
    std::fs::rename(&tmp2, &r.path).unwrap();
    assert!(r.wait(T, |a| a.part.name == "renamed again"));
}

#[test]
fn delete_then_recreate() {
    let mut r = rig(false);
    std::fs::remove_file(&r.path).unwrap();
    assert!(r.wait(T, |a| {
        a.error
            .as_deref()
            .is_some_and(|e| e.contains("waiting for"))
    }));
    assert_eq!(r.app.part.name, "tri", "last good part kept");
    std::fs::write(&r.path, shape("recreated", 90)).unwrap();
    assert!(r.wait(T, |a| a.part.name == "recreated" && a.error.is_none()));
}

#[test]
fn vim_backup_dance() {
    let mut r = rig(false);
    let d = dir(&r.path).to_path_buf();
    // vim: probe file 4913, rename the original to a backup, write anew,
    // remove the backup; plus a swap file being touched throughout.
    std::fs::write(d.join(".part.toml.swp"), "swap").unwrap();
    std::fs::write(d.join("4913"), "").unwrap();
    std::fs::remove_file(d.join("4913")).unwrap();
    std::fs::rename(&r.path, d.join("part.toml~")).unwrap();
    std::fs::write(&r.path, shape("vim", 66)).unwrap();
    std::fs::remove_file(d.join("part.toml~")).unwrap();
    std::fs::write(d.join(".part.toml.swp"), "swap2").unwrap();
    assert!(r.wait(T, |a| a.part.name == "vim" && a.error.is_none()));
    r.settle(Duration::from_millis(200));
    assert!(r.app.reloads <= 2, "{} reloads", r.app.reloads);
    // Backup and swap files alone never trigger a reload.
    let before = r.app.reloads;
    std::fs::write(d.join(".part.toml.swp"), "swap3").unwrap();
    std::fs::write(d.join("part.toml~"), "junk").unwrap();
    r.settle(Duration::from_millis(300));
    assert_eq!(r.app.reloads, before);
    assert!(r.app.error.is_none());
}

#[test]
fn burst_of_200_saves_ends_on_the_last() {
    let mut r = rig(false);
    for i in 0..200 {
        std::fs::write(&r.path, shape(&format!("save {i}"), 61 + i)).unwrap();
    }
    assert!(r.wait(T, |a| a.part.name == "save 199"));
    r.settle(Duration::from_millis(200));
    assert_eq!(r.app.part.name, "save 199");
    assert!(r.app.error.is_none());
    assert!(
        r.app.reloads < 40,
        "{} reloads for 200 saves",
        r.app.reloads
    );
}

#[test]
fn truncated_then_fixed() {
    let mut r = rig(false);
    std::fs::write(&r.path, "name = \"half\"\nvertices = [[0, 0], [60").unwrap();
    assert!(r.wait(T, |a| {
        a.error
            .as_deref()
            .is_some_and(|e| e.starts_with("error: ") && e.contains(":2:"))
    }));
    assert_eq!(r.app.part.name, "tri");
    std::fs::write(&r.path, shape("fixed", 70)).unwrap();
    assert!(r.wait(T, |a| a.part.name == "fixed" && a.error.is_none()));
}

#[test]
fn deleted_and_never_recreated() {
    let mut r = rig(false);
    let steps = r.app.steps().len();
    std::fs::remove_file(&r.path).unwrap();
    assert!(r.wait(T, |a| {
        a.error
            .as_deref()
            .is_some_and(|e| e.contains("waiting for"))
    }));
    r.settle(Duration::from_millis(300));
    assert_eq!(r.app.part.name, "tri");
    assert_eq!(r.app.steps().len(), steps, "the plan stays on screen");
    assert!(onejoc::tui::render_text(&r.app, 120, 40).contains("waiting for"));
}

#[test]
fn identical_save_does_not_replan() {
    let mut r = rig(false);
    std::fs::write(&r.path, TRI).unwrap();
    r.settle(Duration::from_millis(300));
    assert_eq!(r.app.reloads, 0);
}

#[test]
fn polling_sees_saves_too() {
    let mut r = rig(true);
    std::fs::write(&r.path, shape("polled", 77)).unwrap();
    assert!(r.wait(T, |a| a.part.name == "polled"));
}

#[test]
fn a_watched_plan_file_reloads_too() {
    let dir = tempfile::tempdir().unwrap();
    let part_path = dir.path().join("tri.toml");
    std::fs::write(&part_path, TRI).unwrap();
    let plan_path = dir.path().join("tri.plan.toml");
    let text = std::fs::read_to_string("plans/right_triangle.toml")
        .unwrap()
        .replace("../parts/right_triangle.toml", "tri.toml");
    std::fs::write(&plan_path, &text).unwrap();
    let file = onejoc::plan::file::PlanFile::from_toml(&text).unwrap();
    let part = load_part(&part_path).unwrap();
    let mut i = Init::new(part, Some(part_path.clone()), file.options.clone());
    i.saved = Some((plan_path.clone(), file));
    let mut app = open(i).unwrap();
    let broken = |a: &App| a.shown.as_ref().unwrap().trace.verdict.broken().is_some();
    assert!(!broken(&app));
    let (tx, rx) = mpsc::channel();
    let _w = watch_files(Some(part_path), Some(plan_path.clone()), false, move |e| {
        tx.send(Msg::of_watch(e)).is_ok()
    });
    std::thread::sleep(Duration::from_millis(50));
    // Drop the second stage: the replayed plan now breaks at stage 1.
    let cut = text.find("[[stages]]").unwrap();
    let second = text[cut + 1..].find("[[stages]]").unwrap() + cut + 1;
    let fin = text.find("[final]").unwrap();
    let edited = format!("{}{}", &text[..second], &text[fin..]);
    std::fs::write(&plan_path, edited).unwrap();
    let end = Instant::now() + T;
    while !broken(&app) && Instant::now() < end {
        if let Ok(m) = rx.recv_timeout(Duration::from_millis(50)) {
            send(&mut app, m);
        }
    }
    assert!(broken(&app), "the edited plan is replayed and flagged");
    // A broken plan file keeps the last good plan and shows the error.
    std::fs::write(&plan_path, "stages = [").unwrap();
    let end = Instant::now() + T;
    while app.error.is_none() && Instant::now() < end {
        if let Ok(m) = rx.recv_timeout(Duration::from_millis(50)) {
            send(&mut app, m);
        }
    }
    assert!(app.error.as_deref().unwrap().starts_with("error: "));
    assert_eq!(app.shown.as_ref().unwrap().trace.stages.len(), 1);
}
