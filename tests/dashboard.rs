//! The dashboard as a debugger (issue 14): each defect seen, and each
//! feature, driven through messages (and the binary under a
//! pseudo-terminal where only a terminal shows it).

mod common;

use std::path::{Path, PathBuf};
use std::time::Duration;

use common::pty::{Session, noisy_circle, rounded_circle};
use onejoc::part::load_part;
use onejoc::plan::PlanOptions;
use onejoc::plan::file::load_plan;
use onejoc::tui::app::{App, Effect, Focus, Init, Msg, Overlay, StepKind};
use onejoc::tui::jobs::{Cancel, Job, JobDone, JobKind};
use onejoc::tui::{open, render_text, send, settle};
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

fn init(name: &str) -> Init {
    let path = PathBuf::from(format!("parts/{name}.toml"));
    Init::new(
        load_part(&path).unwrap(),
        Some(path),
        PlanOptions::default(),
    )
}

fn debug_init(plan: &str, part: Option<&Path>) -> Init {
    let pp = PathBuf::from(plan);
    let file = load_plan(&pp).unwrap();
    let part_path = part.map_or_else(
        || onejoc::plan::file::part_path_of(&pp, &file.part),
        Path::to_path_buf,
    );
    let mut i = Init::new(
        load_part(&part_path).unwrap(),
        Some(part_path),
        file.options.clone(),
    );
    i.saved = Some((pp.clone(), file));
    i.plan_path = Some(pp);
    i
}

fn key(a: &mut App, code: KeyCode) -> Vec<Effect> {
    send(a, Msg::Key(KeyEvent::new(code, KeyModifiers::NONE)))
}

fn chars(a: &mut App, s: &str) {
    for c in s.chars() {
        key(a, KeyCode::Char(c));
    }
}

fn frame(a: &App, w: u16, h: u16) -> String {
    render_text(a, w, h)
}

// 1. A read of a watched file is not a change: no reload loop, and a real
// change reloads once and runs the analysis again.

#[test]
fn reading_a_watched_file_does_not_reload_it() {
    let dir = tempfile::tempdir().unwrap();
    let part = dir.path().join("tri.toml");
    std::fs::write(&part, "vertices = [[0, 0], [60, 0], [0, 30]]\n").unwrap();
    let plan = dir.path().join("tri.plan.toml");
    let text = std::fs::read_to_string("plans/right_triangle.toml")
        .unwrap()
        .replace("../parts/right_triangle.toml", "tri.toml");
    std::fs::write(&plan, &text).unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    let _w = onejoc::watch::watch_files(Some(part.clone()), Some(plan.clone()), false, move |e| {
        tx.send(e).is_ok()
    });
    std::thread::sleep(Duration::from_millis(100));
    // What `cat`, `diff`, `onejoc check` and `render --plan` do.
    for _ in 0..20 {
        let _ = std::fs::read(&plan).unwrap();
        let _ = std::fs::read(&part).unwrap();
        std::thread::sleep(Duration::from_millis(10));
    }
    // Saving the same bytes is not a change either.
    std::fs::write(&plan, &text).unwrap();
    assert!(
        rx.recv_timeout(Duration::from_millis(600)).is_err(),
        "a read or an identical save was reported"
    );
    // A real change is reported once.
    std::fs::write(&part, "vertices = [[0, 0], [70, 0], [0, 30]]\n").unwrap();
    let e = rx.recv_timeout(Duration::from_secs(5)).expect("the change");
    assert_eq!(e.file, onejoc::watch::Watched::Part);
    assert!(rx.recv_timeout(Duration::from_millis(400)).is_err(), "once");
}

#[test]
fn a_reload_runs_the_stable_push_analysis_again() {
    let mut a = open(init("right_triangle")).unwrap();
    assert!(a.pushes.is_some());
    let fx = a.update(Msg::PartText {
        text: "vertices = [[0, 0], [70, 0], [0, 30]]\n".into(),
        at: "12:00:00".into(),
    });
    assert!(a.pushes.is_none(), "the old analysis is for the old part");
    settle(&mut a, fx);
    let rep = a.pushes.as_ref().expect("analysed again");
    // Every stage, then the final tilt.
    assert_eq!(
        rep.stages.len(),
        a.shown.as_ref().unwrap().trace.stages.len() + 1
    );
    // The new part's unstable pushes are marked again in the timeline.
    assert!(!rep.stable);
    let f = frame(&a, 120, 40);
    assert!(f.contains("! 3 stage 1: push"), "{f}");
}

// 2. A large part: the screen comes up at once, planning runs in the
// background and can be cancelled, q quits at any time.

#[test]
fn the_screen_comes_up_before_the_plan_and_planning_can_be_cancelled() {
    let (mut a, fx) = App::new(init("octagon")).unwrap();
    assert!(a.shown.is_none() && a.planning);
    let f = frame(&a, 120, 40);
    assert!(f.contains("planning…"), "{f}");
    assert!(f.contains("Esc"), "it says how to cancel: {f}");
    // Esc cancels: the runner is asked to stop the job, and its answer, if
    // it still comes, is dropped.
    let plan = fx
        .into_iter()
        .find_map(|e| match e {
            Effect::Spawn(j @ Job::Plan(_)) => Some(j),
            _ => None,
        })
        .unwrap();
    let esc = a.update(Msg::Key(KeyEvent::new(KeyCode::Esc, KeyModifiers::NONE)));
    assert!(esc.contains(&Effect::Cancel(JobKind::Plan)));
    assert!(!a.planning);
    a.update(plan.run(&Cancel::default()));
    assert!(a.shown.is_none(), "a cancelled plan's answer is dropped");
    assert!(a.status.as_ref().unwrap().0.contains("cancelled"));
    // r plans again.
    let fx = a.update(Msg::Key(KeyEvent::new(
        KeyCode::Char('r'),
        KeyModifiers::NONE,
    )));
    settle(&mut a, fx);
    assert!(a.shown.is_some());
}

#[test]
fn a_cancelled_planning_job_stops_early() {
    // A near-circle the planner searches for seconds.
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("noisy.toml");
    std::fs::write(&p, noisy_circle(300)).unwrap();
    let part = load_part(&p).unwrap();
    let (_, fx) = App::new(Init::new(part, Some(p), PlanOptions::default())).unwrap();
    let job = fx
        .into_iter()
        .find_map(|e| match e {
            Effect::Spawn(j @ Job::Plan(_)) => Some(j),
            _ => None,
        })
        .unwrap();
    let cancel = Cancel::default();
    let c = cancel.clone();
    let worker = std::thread::spawn(move || job.run(&c));
    std::thread::sleep(Duration::from_millis(300));
    assert!(cancel.work() > 0, "the planner reports progress");
    let t = std::time::Instant::now();
    cancel.cancel();
    let msg = worker.join().unwrap();
    assert_eq!(msg, Msg::Job(JobDone::Cancelled(JobKind::Plan)));
    // Far below the half minute the plan takes.
    assert!(t.elapsed() < Duration::from_secs(5), "{:?}", t.elapsed());
}

#[test]
fn on_a_huge_part_the_binary_draws_at_once_and_q_quits() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("washer.toml");
    std::fs::write(&p, rounded_circle(10_000)).unwrap();
    let mut s = Session::spawn(
        Path::new(env!("CARGO_BIN_EXE_onejoc")),
        &[p.to_str().unwrap()],
        dir.path(),
        120,
        40,
    );
    // Generous bounds (the benchmark measures): before, nothing was drawn
    // for half a minute and q was echoed.
    assert!(
        s.wait_for("planning", Duration::from_secs(10)).is_some(),
        "no first frame: {}",
        s.text()
    );
    s.send("q");
    let (code, _) = s.wait_exit(Duration::from_secs(5)).expect("q quits");
    assert_eq!(code, 0);
}

// 3. Debugger mode: changing options opens an exploration beside the
// saved plan, with a key back; saving asks before replacing a file and
// records the plan's real planner.

#[test]
fn changing_options_explores_beside_the_saved_plan_and_e_comes_back() {
    let mut a = open(debug_init("plans/octagon.toml", None)).unwrap();
    assert!(a.debugging());
    let saved_stages = a.shown.as_ref().unwrap().trace.stages.len();
    key(&mut a, KeyCode::Char('p')); // full -> half
    assert!(a.exploring && a.saved.is_some(), "the saved plan is kept");
    assert_eq!(a.opts.push_range_deg, [-90.0, 90.0]);
    assert!(frame(&a, 120, 40).contains("exploration"));
    key(&mut a, KeyCode::Char('e'));
    assert!(a.debugging());
    assert_eq!(a.opts.push_range_deg, [-180.0, 180.0]);
    assert_eq!(a.shown.as_ref().unwrap().trace.stages.len(), saved_stages);
    // s on the saved plan itself saves nothing.
    assert!(
        !key(&mut a, KeyCode::Char('s'))
            .iter()
            .any(|e| matches!(e, Effect::Save { .. }))
    );
}

#[test]
fn saving_asks_before_replacing_and_records_the_real_planner() {
    let dir = tempfile::tempdir().unwrap();
    let parts = dir.path().join("parts");
    std::fs::create_dir_all(&parts).unwrap();
    let p = parts.join("tri.toml");
    std::fs::copy("parts/right_triangle.toml", &p).unwrap();
    let mut a = open(Init::new(
        load_part(&p).unwrap(),
        Some(p.clone()),
        PlanOptions::default(),
    ))
    .unwrap();
    // The project's plans/ folder, not the current directory's.
    let want = dir.path().join("plans").join("tri.toml");
    let run = |a: &mut App, fx: Vec<Effect>| {
        let mut jobs = onejoc::tui::run::Jobs::default();
        let (tx, _rx) = std::sync::mpsc::channel();
        for e in fx {
            if let Some(back) = onejoc::tui::run::perform(e, &tx, &mut jobs) {
                let more = a.update(back);
                assert!(more.is_empty());
            }
        }
    };
    let fx = key(&mut a, KeyCode::Char('s'));
    run(&mut a, fx);
    let f = load_plan(&want).unwrap();
    // The default planner is the robust one, and the file says so.
    assert_eq!(f.planner, onejoc::plan::Planner::Robust);
    assert_eq!(f.part, "../parts/tri.toml");
    // Saving again asks; n saves under a free name.
    let fx = key(&mut a, KeyCode::Char('s'));
    run(&mut a, fx);
    let Overlay::SaveAsk { path, free, .. } = a.overlay.clone() else {
        panic!("{:?}", a.overlay)
    };
    assert_eq!(path, want);
    assert_eq!(free, dir.path().join("plans").join("tri-2.toml"));
    assert!(frame(&a, 120, 40).contains("exists"));
    let fx = key(&mut a, KeyCode::Char('n'));
    run(&mut a, fx);
    assert!(free.exists());
    // y replaces it; Esc saves nothing.
    let fx = key(&mut a, KeyCode::Char('s'));
    run(&mut a, fx);
    let before = std::fs::metadata(&want).unwrap().modified().unwrap();
    key(&mut a, KeyCode::Esc);
    assert_eq!(a.overlay, Overlay::None);
    assert_eq!(
        std::fs::metadata(&want).unwrap().modified().unwrap(),
        before
    );
    let fx = key(&mut a, KeyCode::Char('s'));
    run(&mut a, fx);
    let fx = key(&mut a, KeyCode::Char('y'));
    run(&mut a, fx);
    assert!(a.status.as_ref().unwrap().0.starts_with("saved"));
}

// 4. Long messages wrap; the log keeps every message in full; footer
// messages expire.

#[test]
fn long_messages_wrap_and_the_log_keeps_them_all() {
    let mut a = open(init("right_triangle")).unwrap();
    let long = format!(
        "vertices = [[0, 0], [60, 0]]\ncenter_uncertainty = {}\n",
        "1".repeat(3)
    );
    send(
        &mut a,
        Msg::PartText {
            text: long,
            at: "12:00:00".into(),
        },
    );
    let e = a.error.clone().unwrap();
    assert!(e.len() > 80, "{e}");
    // At 80 columns the banner wraps: its last words are on screen.
    let f = frame(&a, 80, 24);
    let tail: String = e
        .chars()
        .rev()
        .take(12)
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect();
    assert!(f.replace('\n', "").contains(tail.trim()), "{f}");
    // Messages expire, the log keeps them.
    key(&mut a, KeyCode::Char('n')); // "no warning after this step" or a jump
    let said = a.status.clone();
    send(&mut a, Msg::Tick(60.0));
    assert!(a.status.is_none() || said.is_none());
    key(&mut a, KeyCode::Char('L'));
    assert_eq!(a.overlay, Overlay::Log(0));
    let f = frame(&a, 200, 60);
    assert!(f.contains("message log"), "{f}");
    assert!(a.log.iter().any(|l| l.error && l.text == e));
    key(&mut a, KeyCode::Esc);
    assert_eq!(a.overlay, Overlay::None);
}

// 5. The timeline moves like a list.

#[test]
fn the_timeline_moves_like_a_list() {
    let mut a = open(init("octagon")).unwrap();
    let n = a.steps().len();
    key(&mut a, KeyCode::Down);
    assert_eq!(a.step, 1);
    key(&mut a, KeyCode::Char('j'));
    key(&mut a, KeyCode::Char('j'));
    assert_eq!(a.step, 3);
    key(&mut a, KeyCode::Up);
    key(&mut a, KeyCode::Char('k'));
    assert_eq!(a.step, 1);
    send(&mut a, Msg::Resize(120, 40));
    key(&mut a, KeyCode::PageDown);
    assert!(a.step > 5, "{}", a.step);
    key(&mut a, KeyCode::PageUp);
    assert_eq!(a.step, 1);
    key(&mut a, KeyCode::Char('G'));
    assert_eq!(a.step, n - 1);
    key(&mut a, KeyCode::Char('g'));
    assert_eq!(a.step, 0);
    // Jump to step 12: type it, then Enter.
    chars(&mut a, "12");
    assert!(frame(&a, 120, 40).contains("go to step 12_"));
    key(&mut a, KeyCode::Enter);
    assert_eq!(a.step, 11);
    chars(&mut a, "999");
    key(&mut a, KeyCode::Enter);
    assert_eq!(a.step, 11);
    assert!(a.status.as_ref().unwrap().0.contains("no step 999"));
}

// 6. After a replan the cursor keeps its stage and step kind, or the end.

#[test]
fn after_a_replan_the_cursor_keeps_its_step() {
    let mut a = open(init("right_triangle")).unwrap();
    // At the end: stays at the end of a longer plan.
    key(&mut a, KeyCode::End);
    key(&mut a, KeyCode::Char('p')); // half range: the same or another plan
    for _ in 0..30 {
        key(&mut a, KeyCode::Char('+'));
    }
    assert_eq!(a.step + 1, a.steps().len(), "at the end");
    // Mid plan: the same stage and kind.
    let mut b = open(init("right_triangle")).unwrap();
    for _ in 0..5 {
        key(&mut b, KeyCode::Right);
    }
    let before = b.steps()[b.step];
    assert_eq!((before.kind, before.stage), (StepKind::Push, Some(1)));
    key(&mut b, KeyCode::Char('-'));
    assert_eq!(b.steps()[b.step], before);
}

// 7. At 80x24 every panel's essential lines are there.

#[test]
fn at_80x24_the_timeline_and_the_state_show_what_matters() {
    let a = open(debug_init(
        "plans/right_triangle.toml",
        Some(Path::new("tests/parts/triangle_moved_vertex.toml")),
    ))
    .unwrap();
    let mut a = a;
    send(
        &mut a,
        Msg::Seek {
            step: 1,
            phase: 1.0,
        },
    );
    let f = frame(&a, 80, 24);
    // All 8 steps, no line cut.
    for n in 1..=8 {
        assert!(f.contains(&format!(" {n} ")), "step {n}: {f}");
    }
    assert!(f.contains("≤32.5 s"), "{f}");
    // The verdict, the failing edge's tilt line, the stage's figures.
    assert!(f.contains("✗ no longer orients: stage 1"), "{f}");
    assert!(f.contains("B 161.6° tilt 45.0° > 41.6°"), "{f}");
    assert!(f.contains("range 7.5°"), "{f}");
    // The help fits and scrolls.
    key(&mut a, KeyCode::Char('?'));
    let f = frame(&a, 80, 24);
    assert!(f.contains("more"), "{f}");
    key(&mut a, KeyCode::PageDown);
    key(&mut a, KeyCode::PageDown);
    key(&mut a, KeyCode::PageDown);
    let f = frame(&a, 80, 24);
    assert!(f.contains("symbols"), "{f}");
}

// 8. The help is modal and consistent, with a legend.

#[test]
fn the_help_is_modal() {
    let mut a = open(init("right_triangle")).unwrap();
    key(&mut a, KeyCode::Char('?'));
    // Other keys do nothing while it is open (l used to close it and step).
    key(&mut a, KeyCode::Char('l'));
    key(&mut a, KeyCode::Right);
    assert_eq!(a.step, 0);
    assert!(matches!(a.overlay, Overlay::Help(_)));
    // The legend explains the symbols.
    let lines = onejoc::tui::widgets::help::lines().join("\n");
    for s in ["!", "≤", "m ", "▶", "=", "x ^", "✗", "■"] {
        assert!(lines.contains(&format!(" {s}")), "legend lacks {s}");
    }
    key(&mut a, KeyCode::Char('?'));
    assert_eq!(a.overlay, Overlay::None);
    // q quits, even from the help.
    key(&mut a, KeyCode::Char('?'));
    key(&mut a, KeyCode::Char('q'));
    assert!(a.quit);
}

// 9. A broken or missing file at start: the dashboard opens and waits.

#[test]
fn a_broken_part_at_start_waits_for_a_good_save() {
    let mut i = init("right_triangle");
    i.part_error = Some("error: parts/x.toml:1:5: the part file is broken".into());
    let (mut a, fx) = App::new(i).unwrap();
    assert!(fx.is_empty() && !a.part_ok);
    let f = frame(&a, 120, 40);
    assert!(f.contains("waiting for a good part file"), "{f}");
    assert!(f.contains("error: parts/x.toml:1:5"), "{f}");
    let fx = a.update(Msg::PartText {
        text: "vertices = [[0, 0], [60, 0], [0, 30]]\n".into(),
        at: "12:00:00".into(),
    });
    settle(&mut a, fx);
    assert!(a.part_ok && a.error.is_none() && a.shown.is_some());
}

#[test]
fn the_binary_opens_on_a_missing_part_and_waits() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("new.toml");
    let mut s = Session::spawn(
        Path::new(env!("CARGO_BIN_EXE_onejoc")),
        &[p.to_str().unwrap()],
        dir.path(),
        120,
        40,
    );
    assert!(
        s.wait_for("waiting for a good part file", Duration::from_secs(10))
            .is_some(),
        "{}",
        s.text()
    );
    // Writing the file loads it.
    std::fs::write(
        &p,
        "name = \"fresh\"\nvertices = [[0, 0], [60, 0], [0, 30]]\n",
    )
    .unwrap();
    assert!(
        s.wait_for("fresh", Duration::from_secs(10)).is_some(),
        "{}",
        s.text()
    );
    s.send("q");
    assert_eq!(s.wait_exit(Duration::from_secs(5)).map(|r| r.0), Some(0));
}

// Debugger features.

#[test]
fn c_runs_to_the_break_and_n_to_the_next_warning() {
    let mut a = open(debug_init(
        "plans/right_triangle.toml",
        Some(Path::new("tests/parts/triangle_moved_vertex.toml")),
    ))
    .unwrap();
    assert_eq!(a.step, 0);
    key(&mut a, KeyCode::Char('c'));
    assert_eq!(a.step, 1, "the stage-1 tilt");
    assert!(a.status.as_ref().unwrap().0.contains("breaks here"));
    key(&mut a, KeyCode::Char('n'));
    assert_eq!(a.step, 2, "the narrow stage-1 push");
    key(&mut a, KeyCode::Char('N'));
    assert_eq!(a.step, 1);
}

#[test]
fn play_stops_at_a_breakpoint() {
    let mut a = open(init("octagon")).unwrap();
    key(&mut a, KeyCode::Char('b'));
    assert_eq!(a.overlay, Overlay::Breakpoints(0));
    // The first row: the set does not shrink at a catch.
    key(&mut a, KeyCode::Char(' '));
    assert!(a.breakpoints.no_shrink);
    key(&mut a, KeyCode::Down);
    key(&mut a, KeyCode::Down);
    key(&mut a, KeyCode::Char(' ')); // a tilt within 5° of its limit
    key(&mut a, KeyCode::Char('+'));
    assert_eq!(a.breakpoints.tilt_margin, Some(6.0));
    key(&mut a, KeyCode::Esc);
    a.breakpoints.tilt_margin = None;
    // Play from the start stops at the first catch that does not shrink
    // the set, if the plan has one; the octagon's stages each shrink it.
    key(&mut a, KeyCode::Char(' '));
    for _ in 0..400 {
        send(&mut a, Msg::Tick(0.2));
    }
    assert!(!a.playing);
    assert_eq!(a.step + 1, a.steps().len(), "no catch fails to shrink");
    // A range narrower than 90° holds at every push: play stops at the
    // first one.
    a.breakpoints.narrow_range = Some(90.0);
    key(&mut a, KeyCode::Home);
    key(&mut a, KeyCode::Char(' '));
    for _ in 0..40 {
        send(&mut a, Msg::Tick(0.2));
    }
    assert!(!a.playing);
    assert_eq!(a.steps()[a.step].kind, StepKind::Push);
    assert!(
        a.status
            .as_ref()
            .unwrap()
            .0
            .starts_with("breakpoint: stage 1")
    );
}

#[test]
fn following_an_orientation_highlights_its_run() {
    let mut a = open(init("right_triangle")).unwrap();
    key(&mut a, KeyCode::Tab);
    assert_eq!(a.focus, Focus::State);
    key(&mut a, KeyCode::Down);
    assert_eq!(a.selected, Some(0));
    let f = frame(&a, 120, 40);
    assert!(f.contains("following the start in A"), "{f}");
    // The timeline says where the run is after each step (a label after
    // each time).
    let rows: Vec<&str> = f
        .lines()
        .filter(|l| l.contains(" s A") || l.contains(" s B"))
        .collect();
    assert!(rows.len() >= 6, "{f}");
    key(&mut a, KeyCode::Esc);
    assert_eq!(a.selected, None);
}

#[test]
fn scrub_and_play_speed() {
    let mut a = open(init("right_triangle")).unwrap();
    key(&mut a, KeyCode::Right);
    assert_eq!(a.phase, 1.0);
    key(&mut a, KeyCode::Char(','));
    key(&mut a, KeyCode::Char(','));
    assert!((a.phase - 0.8).abs() < 1e-9);
    key(&mut a, KeyCode::Char('.'));
    assert!((a.phase - 0.9).abs() < 1e-9);
    key(&mut a, KeyCode::Char('>'));
    key(&mut a, KeyCode::Char('>'));
    assert_eq!(a.speed, 4.0);
    key(&mut a, KeyCode::Char('<'));
    assert_eq!(a.speed, 2.0);
    // At 2x a step takes half as long.
    key(&mut a, KeyCode::Home);
    key(&mut a, KeyCode::Char(' '));
    send(
        &mut a,
        Msg::Tick(onejoc::tui::app::STEP_SECONDS / 2.0 + 0.01),
    );
    assert_eq!(a.step, 1);
}

#[test]
fn the_footer_hints_at_the_modes_keys() {
    let mut a = open(debug_init("plans/right_triangle.toml", None)).unwrap();
    let f = frame(&a, 200, 60);
    assert!(
        f.contains("c to break") && f.contains("e explore/back"),
        "{f}"
    );
    key(&mut a, KeyCode::Char('e'));
    send(&mut a, Msg::Tick(60.0)); // let the message expire
    let f = frame(&a, 200, 60);
    assert!(f.contains("s save") && !f.contains("c to break"), "{f}");
    key(&mut a, KeyCode::Char('v'));
    let f = frame(&a, 200, 60);
    assert!(f.contains("o next orientation"), "{f}");
}

#[test]
fn themes_for_dark_and_light_terminals_and_none() {
    use onejoc::tui::theme::{Palette, Theme};
    let (d, l, p) = (
        Theme::new(Palette::Dark),
        Theme::new(Palette::Light),
        Theme::new(Palette::Plain),
    );
    assert!(d.color && l.color && !p.color);
    assert_ne!(d.fg(), l.fg());
    assert_ne!(d.class(2), l.class(2));
    assert_eq!(p.class(3), ratatui::style::Color::Reset);
}

// Issue 15: a physics trial over the plan's prediction.

#[test]
fn t_shows_a_physics_trial_over_the_prediction_and_hides_it() {
    let mut a = open(debug_init("plans/right_triangle.toml", None)).unwrap();
    send(&mut a, Msg::Resize(120, 40));
    assert!(a.trial.is_none());
    let fx = key(&mut a, KeyCode::Char('t'));
    settle(&mut a, fx);
    let t = a.trial.as_ref().unwrap();
    let st = t.shown.as_ref().expect("the trial ran");
    // The trial is the one `simulate --model physics --replay SEED` runs:
    // the first of `--seed 1`.
    assert_eq!(t.seed, onejoc::sim::trials::trial_seed(1, 0));
    let shown = a.shown.as_ref().unwrap();
    let m = &shown.opts.machine;
    let bench = onejoc::sim::trials::Bench::new(
        &a.part,
        &a.pf,
        &shown.sim,
        m,
        onejoc::sim::trials::Model::Physics(a.physics),
    )
    .unwrap();
    let again = onejoc::sim::trials::one_trial_on(
        &a.part,
        &a.pf,
        &shown.sim,
        m,
        Default::default(),
        &bench,
        t.seed,
        true,
    );
    assert_eq!(st.physical, again);
    let f = frame(&a, 120, 40);
    assert!(f.contains("physics trial, seed"), "{f}");
    assert!(f.contains("physics") && f.contains("plan"), "{f}");
    // The part view draws the trial and its prediction, nothing else.
    let sc = onejoc::tui::scene::Scene::of(&a);
    assert_eq!(sc.poses.len(), 2, "{:?}", sc.poses);
    // T: the next trial.
    let fx = key(&mut a, KeyCode::Char('T'));
    settle(&mut a, fx);
    assert_eq!(
        a.trial.as_ref().unwrap().seed,
        onejoc::sim::trials::trial_seed(1, 1)
    );
    key(&mut a, KeyCode::Char('t'));
    assert!(a.trial.is_none());
    assert!(!frame(&a, 120, 40).contains("physics trial, seed"));
}

#[test]
fn a_failing_trial_is_marked_where_it_parts_from_the_plan() {
    use onejoc::sim::physics::Physics;
    use onejoc::sim::trials::{Bench, Model, Noise, trials_on};
    let physics = Physics {
        fence_friction: 0.3,
        ..Physics::default()
    };
    // A failing trial of the 8-gon's plan on a fence with this much
    // friction, as `simulate --model physics` finds it.
    let i = debug_init("plans/octagon.toml", None);
    let (part, file) = (i.part.clone(), i.saved.clone().unwrap().1);
    let pf = onejoc::mechanics::PushFunction::from_part(&part).unwrap();
    let m = file.options.machine.clone();
    let prog = onejoc::sim::Program::of_file(&part, &pf, &file, &m);
    let bench = Bench::new(&part, &pf, &prog, &m, Model::Physics(physics)).unwrap();
    let rep = trials_on(
        &part,
        &pf,
        &prog,
        &m,
        Noise::default(),
        &bench,
        12,
        1,
        &|| {},
    );
    let (mode, c) = rep.failures.iter().next().expect("some trial fails");
    let mut i = i;
    i.physics = physics;
    i.trial = Some(c.example_seed);
    let mut a = open(i).unwrap();
    send(&mut a, Msg::Resize(120, 40));
    let st = a
        .trial
        .as_ref()
        .unwrap()
        .shown
        .clone()
        .expect("the trial ran");
    assert_eq!(st.physical.failure.map(|f| f.name()), Some(mode.as_str()));
    let d = st.differs.clone().expect("it parts from the plan");
    let anomaly = st.physical.anomaly.clone().unwrap();
    assert_eq!(d.step, anomaly.step);
    assert_eq!(d.what, anomaly.what);
    // The timeline marks the step ≠, the state panel says what happened,
    // and n goes there.
    send(
        &mut a,
        Msg::Seek {
            step: 0,
            phase: 1.0,
        },
    );
    key(&mut a, KeyCode::Char('n'));
    let mut steps = 0;
    while a.step < d.step && steps < 40 {
        key(&mut a, KeyCode::Char('n'));
        steps += 1;
    }
    assert_eq!(a.step, d.step);
    let f = frame(&a, 120, 40);
    let line = f
        .lines()
        .find(|l| l.contains(&format!("{:>2} stage", d.step + 1)))
        .unwrap();
    assert!(line.contains('≠'), "{line}");
    assert!(f.contains(&format!("≠ step {}:", d.step + 1)), "{f}");
}
