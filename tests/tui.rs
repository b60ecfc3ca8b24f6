//! The dashboard core without a terminal: messages in, state and frames
//! out. Frames are rendered as `onejoc render` renders them
//! ([`onejoc::tui::render_frame`]), background work included.

use std::path::{Path, PathBuf};

use onejoc::part::load_part;
use onejoc::plan::PlanOptions;
use onejoc::plan::file::load_plan;
use onejoc::tui::app::{App, Effect, Init, Msg, Overlay, StepKind};
use onejoc::tui::jobs::{Cancel, Job};
use onejoc::tui::{FrameRequest, open, render_frame, render_text, send};
use proptest::prelude::*;
use ratatui::crossterm::event::{
    KeyCode, KeyEvent, KeyModifiers, MouseButton, MouseEvent, MouseEventKind,
};

fn init(name: &str) -> Init {
    let path = PathBuf::from(format!("parts/{name}.toml"));
    Init::new(
        load_part(&path).unwrap(),
        Some(path),
        PlanOptions::default(),
    )
}

fn app(name: &str) -> App {
    open(init(name)).unwrap()
}

fn saved_init(plan: &str, part: Option<&Path>) -> Init {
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
    i.saved = Some((pp, file));
    i
}

fn key(a: &mut App, code: KeyCode) -> Vec<Effect> {
    send(a, Msg::Key(KeyEvent::new(code, KeyModifiers::NONE)))
}

fn stages(a: &App) -> usize {
    a.shown.as_ref().unwrap().trace.stages.len()
}

#[test]
fn keys_move_through_the_plan() {
    let mut a = app("right_triangle");
    assert_eq!(a.steps().len(), 8); // catch, 2 x (tilt, push, catch), final tilt
    assert_eq!(a.step, 0);
    key(&mut a, KeyCode::Right);
    assert_eq!(a.steps()[a.step].kind, StepKind::Tilt);
    key(&mut a, KeyCode::Char('l'));
    assert_eq!(a.steps()[a.step].kind, StepKind::Push);
    assert_eq!(a.possible().len(), 3);
    key(&mut a, KeyCode::Right);
    assert_eq!(a.steps()[a.step].kind, StepKind::Catch);
    assert_eq!(a.possible().len(), 2);
    key(&mut a, KeyCode::End);
    assert_eq!(a.step, 7);
    assert_eq!(a.steps()[a.step].kind, StepKind::FinalTilt);
    assert_eq!(a.possible().len(), 1);
    key(&mut a, KeyCode::Right);
    assert_eq!(a.step, 7, "stays on the last step");
    key(&mut a, KeyCode::Char('h'));
    assert_eq!(a.step, 6);
    key(&mut a, KeyCode::Home);
    assert_eq!(a.step, 0);
    key(&mut a, KeyCode::Left);
    assert_eq!(a.step, 0);
}

#[test]
fn presets_and_min_range_replan() {
    // The half turn's push near 180° needs a machine whose fence can
    // release it (issue 21): its saved plan's (a slow belt, a rolling pivot).
    let mut i = init("half_turn");
    i.opts.machine = load_plan(Path::new("plans/half_turn.toml"))
        .unwrap()
        .options
        .machine;
    let mut a = open(i).unwrap();
    assert_eq!(stages(&a), 1);
    key(&mut a, KeyCode::Char('p')); // full -> half
    assert_eq!(a.opts.push_range_deg, [-90.0, 90.0]);
    assert!(
        a.shown.as_ref().unwrap().failure.is_some(),
        "the half-turn part needs a push near 180°"
    );
    assert!(render_text(&a, 120, 40).contains("not orientable"));
    key(&mut a, KeyCode::Char('P')); // back to full
    assert_eq!(a.opts.push_range_deg, [-180.0, 180.0]);
    assert!(a.shown.as_ref().unwrap().failure.is_none());
    assert!(
        !render_text(&a, 120, 40).contains("not orientable"),
        "the plan that arrived clears the last one's failure from the footer"
    );
    let mut t = app("right_triangle");
    key(&mut t, KeyCode::Char('+'));
    assert_eq!(t.opts.min_range_deg, 6.0);
    key(&mut t, KeyCode::Char('-'));
    key(&mut t, KeyCode::Char('-'));
    assert_eq!(t.opts.min_range_deg, 4.0);
    for _ in 0..10 {
        key(&mut t, KeyCode::Char('-'));
    }
    assert_eq!(t.opts.min_range_deg, 0.0);
    assert_eq!(stages(&t), 2);
}

#[test]
fn play_animates_through_steps_on_ticks() {
    let mut a = app("right_triangle");
    key(&mut a, KeyCode::Char(' '));
    assert!(a.playing);
    assert_eq!(a.phase, 0.0);
    send(&mut a, Msg::Tick(0.7));
    assert_eq!(a.step, 0);
    assert!(a.phase > 0.4 && a.phase < 0.6);
    send(&mut a, Msg::Tick(0.8));
    assert_eq!(a.step, 1);
    for _ in 0..100 {
        send(&mut a, Msg::Tick(0.5));
    }
    assert_eq!(a.step, 7);
    assert!(!a.playing, "stops at the end");
    key(&mut a, KeyCode::Char(' '));
    assert_eq!(a.step, 0, "playing again from the end restarts");
    key(&mut a, KeyCode::Char(' '));
    assert!(!a.playing);
    let before = (a.step, a.phase);
    send(&mut a, Msg::Tick(10.0));
    assert_eq!((a.step, a.phase), before, "ticks do nothing while paused");
}

#[test]
fn help_quit_and_mouse() {
    let mut a = app("right_triangle");
    key(&mut a, KeyCode::Char('?'));
    assert_eq!(a.overlay, Overlay::Help(0));
    assert!(render_text(&a, 120, 40).contains("keys and symbols"));
    key(&mut a, KeyCode::Esc);
    assert!(a.overlay == Overlay::None && !a.quit, "Esc closes the help");
    send(&mut a, Msg::Resize(120, 40));
    let t = a.areas().unwrap().timeline_inner;
    send(
        &mut a,
        Msg::Mouse(MouseEvent {
            kind: MouseEventKind::Down(MouseButton::Left),
            column: t.x + 3,
            row: t.y + 4,
            modifiers: KeyModifiers::NONE,
        }),
    );
    assert_eq!(a.step, 4);
    send(
        &mut a,
        Msg::Mouse(MouseEvent {
            kind: MouseEventKind::ScrollDown,
            column: 0,
            row: 0,
            modifiers: KeyModifiers::NONE,
        }),
    );
    assert_eq!(a.step, 5);
    key(&mut a, KeyCode::Char('q'));
    assert!(a.quit);
    let mut b = app("square");
    send(
        &mut b,
        Msg::Key(KeyEvent::new(KeyCode::Char('c'), KeyModifiers::CONTROL)),
    );
    assert!(b.quit);
}

#[test]
fn save_asks_the_runner_to_write_a_checkable_plan() {
    let mut a = app("right_triangle");
    let eff = key(&mut a, KeyCode::Char('s'));
    let [
        Effect::Save {
            path,
            text,
            replace: false,
        },
    ] = eff.as_slice()
    else {
        panic!("{eff:?}")
    };
    // The part's project's plans/ folder (parts/x.toml → plans/x.toml).
    assert_eq!(path, Path::new("plans/right_triangle.toml"));
    let f = onejoc::plan::file::PlanFile::from_toml(text).unwrap();
    assert_eq!(f.part, "../parts/right_triangle.toml");
    // The saved plan checks valid on the part it was made for.
    let part = load_part(Path::new("parts/right_triangle.toml")).unwrap();
    let pf = onejoc::mechanics::PushFunction::from_part(&part).unwrap();
    let digest =
        onejoc::plan::file::sha256_hex(&std::fs::read("parts/right_triangle.toml").unwrap());
    let (rep, _) = onejoc::plan::check::check_plan(&pf, &f, &part.name, &digest);
    assert_eq!(rep.status, onejoc::plan::check::CheckStatus::Valid);
    assert!(!rep.part_changed);
    // The bundled part has no file to name.
    let mut d = open(Init::new(
        onejoc::default_part(),
        None,
        PlanOptions::default(),
    ))
    .unwrap();
    assert!(
        !key(&mut d, KeyCode::Char('s'))
            .iter()
            .any(|e| matches!(e, Effect::Save { .. }))
    );
    assert!(d.status.as_ref().unwrap().0.contains("bundled"));
}

#[test]
fn a_saved_plan_that_no_longer_collapses_is_flagged_where_check_says() {
    let text = std::fs::read_to_string("plans/right_triangle.toml").unwrap();
    let mut f = onejoc::plan::file::PlanFile::from_toml(&text).unwrap();
    f.stages.truncate(1);
    let mut i = init("right_triangle");
    i.opts = f.options.clone();
    i.saved = Some((PathBuf::from("plans/x.toml"), f));
    let a = open(i).unwrap();
    let shown = a.shown.as_ref().unwrap();
    let b = shown.trace.verdict.broken().unwrap();
    // One stage leaves {63.4°, 180°}: two orientations remain after it.
    assert_eq!(b.at.number(), 1);
    assert_eq!(
        b.reason.to_string(),
        "after the last stage 2 orientations remain: {63.435°, 180.000°}"
    );
    // The timeline marks the catch of stage 1, the state panel gives
    // check's words, and the final tilt is still a step.
    assert_eq!(a.steps().len(), 5);
    assert_eq!(shown.break_step(), Some(3));
    let frame = render_text(&a, 120, 40);
    assert!(frame.contains("✗ 4 stage 1: release, catch"), "{frame}");
    assert!(
        frame.contains("✗ no longer orients: stage 1: after the last"),
        "{frame}"
    );
    assert!(frame.contains("breaks at stage 1"), "{frame}");
}

#[test]
fn reload_keeps_the_last_good_part_and_the_step() {
    let mut a = app("right_triangle");
    key(&mut a, KeyCode::Right);
    key(&mut a, KeyCode::Right);
    let good = a.part.clone();
    send(
        &mut a,
        Msg::PartText {
            text: "vertices = [[0, 0], [60, 0]".into(),
            at: "12:00:00".into(),
        },
    );
    assert_eq!(a.part, good);
    let e = a.error.clone().unwrap();
    assert!(e.starts_with("error: parts/right_triangle.toml:1:"), "{e}");
    assert_eq!(a.step, 2);
    let frame = render_text(&a, 120, 40);
    assert!(
        frame.contains("error: parts/right_triangle.toml:1:"),
        "{frame}"
    );
    // A fixed file recovers and keeps the step.
    send(
        &mut a,
        Msg::PartText {
            text: "vertices = [[0, 0], [80, 0], [0, 30]]\n".into(),
            at: "12:00:01".into(),
        },
    );
    assert!(a.error.is_none());
    assert_eq!(a.step, 2);
    assert_eq!(a.reloads, 1);
    assert_eq!(a.last_reload.as_deref(), Some("12:00:01"));
    // Identical content does not replan.
    let g = a.generation;
    send(
        &mut a,
        Msg::PartText {
            text: "vertices = [[0, 0], [80, 0], [0, 30]]\n".into(),
            at: "12:00:02".into(),
        },
    );
    assert_eq!((a.reloads, a.generation), (1, g));
    send(
        &mut a,
        Msg::PartMissing {
            why: "the file is gone".into(),
        },
    );
    assert!(
        a.error
            .as_deref()
            .unwrap()
            .contains("waiting for parts/right_triangle.toml")
    );
}

/// A snapshot of the frame `onejoc render PART --step S --phase P --size WxH`
/// prints.
fn snap(name: &str, i: Init, step: usize, phase: f64, (w, h): (u16, u16), view: Option<usize>) {
    let frame = render_frame(
        i,
        FrameRequest {
            step,
            phase,
            size: (w, h),
            push_view: view,
        },
    )
    .unwrap();
    insta::assert_snapshot!(name, frame);
}

#[test]
fn snapshots() {
    let t = || init("right_triangle");
    snap("triangle_120x40_step1", t(), 1, 1.0, (120, 40), None);
    snap("triangle_80x24_step1", t(), 1, 1.0, (80, 24), None);
    snap("triangle_120x40_step3_push", t(), 3, 1.0, (120, 40), None);
    snap("triangle_200x60_step4_catch", t(), 4, 1.0, (200, 60), None);
    snap("triangle_120x40_step8_final", t(), 8, 1.0, (120, 40), None);
    snap(
        "triangle_120x40_step4_mid_catch",
        t(),
        4,
        0.2,
        (120, 40),
        None,
    );
    snap("triangle_too_small", t(), 4, 0.5, (60, 20), None);
    snap(
        "octagon_120x40_step1",
        init("octagon"),
        1,
        1.0,
        (120, 40),
        None,
    );
    snap(
        "octagon_120x40_step6",
        init("octagon"),
        6,
        1.0,
        (120, 40),
        None,
    );
    snap("square_80x24", init("square"), 1, 1.0, (80, 24), None);
    snap(
        "l_bracket_120x40_step4",
        init("l_bracket"),
        4,
        1.0,
        (120, 40),
        None,
    );
    snap(
        "triangle_120x40_step3_push_view",
        t(),
        3,
        1.0,
        (120, 40),
        Some(1),
    );
    snap(
        "triangle_120x40_step3_push_view_180",
        t(),
        3,
        1.0,
        (120, 40),
        Some(2),
    );
    // Debugger mode on a plan that breaks: the triangle's plan on a copy
    // whose third vertex moved, where the stage-1 tilt is too steep.
    let moved = Path::new("tests/parts/triangle_moved_vertex.toml");
    for (name, step, size) in [
        ("debugger_breaking_120x40_step2", 2, (120, 40)),
        ("debugger_breaking_80x24_step2", 2, (80, 24)),
        ("debugger_breaking_120x40_step4", 4, (120, 40)),
    ] {
        snap(
            name,
            saved_init("plans/right_triangle.toml", Some(moved)),
            step,
            1.0,
            size,
            None,
        );
    }
    let mut h = app("rectangle");
    key(&mut h, KeyCode::Char('?'));
    insta::assert_snapshot!("rectangle_help_100x30", render_text(&h, 100, 30));
}

#[test]
fn the_stable_push_view_follows_the_stage_and_the_orientation() {
    let mut a = app("right_triangle");
    send(&mut a, Msg::Resize(120, 40));
    key(&mut a, KeyCode::Char('v'));
    assert!(a.push_view);
    let trace = a.shown.as_ref().unwrap().trace.clone();
    // At the initial catch it shows the first stage's push, first
    // possible orientation.
    let (stage, case, pic) = a.push_picture.clone().unwrap();
    assert_eq!((stage, case), (0, 0));
    assert!((pic.push - trace.stages[0].command.push).abs() < 1e-12);
    let first = pic.orientation;
    // Its verdict is the analysis's.
    let c = &a.pushes.as_ref().unwrap().stages[0].cases[0];
    assert_eq!(pic.exit.map(f64::to_degrees), c.leaves_at_deg);
    assert_eq!(pic.top_belt_speed, c.top_belt_speed);
    // o: the next orientation, wrapping after the last.
    key(&mut a, KeyCode::Char('o'));
    let (_, case, pic) = a.push_picture.clone().unwrap();
    assert_eq!(case, 1);
    assert!(pic.orientation != first);
    key(&mut a, KeyCode::Char('o'));
    key(&mut a, KeyCode::Char('o'));
    assert_eq!(a.push_picture.as_ref().unwrap().1, 0, "3 orientations wrap");
    // Stepping into stage 2 shows stage 2's push.
    for _ in 0..5 {
        key(&mut a, KeyCode::Right);
    }
    assert_eq!(a.steps()[a.step].stage, Some(1));
    let (stage, _, pic) = a.push_picture.clone().unwrap();
    assert_eq!(stage, 1);
    assert!((pic.push - trace.stages[1].command.push).abs() < 1e-12);
    // Replanning (another preset) recomputes it for the new plan.
    key(&mut a, KeyCode::Char('p'));
    let (k, _, pic) = a.push_picture.clone().unwrap();
    let now = &a.shown.as_ref().unwrap().trace;
    assert!((pic.push - now.stages[k].command.push).abs() < 1e-12);
    // v again: off, and the plots are back.
    key(&mut a, KeyCode::Char('v'));
    assert!(!a.push_view && a.push_picture.is_none());
    assert!(render_text(&a, 120, 40).contains("radius r(θ)"));
}

#[test]
fn a_reload_follows_the_files_center_uncertainty() {
    let mut a = app("right_triangle");
    assert_eq!(a.opts.center_radius, 0.0);
    let text = "vertices = [[0, 0], [60, 0], [0, 30]]\ncenter = [20, 10]\ncenter_uncertainty = 3\n";
    send(
        &mut a,
        Msg::PartText {
            text: text.into(),
            at: "12:00:00".into(),
        },
    );
    assert_eq!(a.opts.center_radius, 3.0);
    // A plan proven for the disk of radius 3 takes a third stage (the
    // nominal plan's center tolerance is 2.73 mm).
    assert_eq!(stages(&a), 3);
    let fig = a.shown.as_ref().unwrap().figures.clone().unwrap();
    // (To the bisection's resolution, 1e-6 of the part's 41.2 mm radius.)
    assert!(
        fig.center_tolerance >= 3.0 - 5e-5,
        "{}",
        fig.center_tolerance
    );
    // With the command line's --center-radius, the file does not change it.
    let mut i = init("right_triangle");
    i.center_from_file = false;
    let mut b = open(i).unwrap();
    send(
        &mut b,
        Msg::PartText {
            text: text.into(),
            at: "12:00:00".into(),
        },
    );
    assert_eq!(b.opts.center_radius, 0.0);
    assert_eq!(stages(&b), 2);
}

#[test]
fn the_stable_push_view_follows_a_reload() {
    let mut a = app("right_triangle");
    key(&mut a, KeyCode::Char('v'));
    let before = a.push_picture.clone().unwrap().2;
    // A broken save keeps the last good picture.
    send(
        &mut a,
        Msg::PartText {
            text: "vertices = [[0, 0], [60, 0]".into(),
            at: "12:00:00".into(),
        },
    );
    assert!(a.error.is_some());
    assert_eq!(
        a.push_picture.as_ref().unwrap().2.cfg.r_max,
        before.cfg.r_max
    );
    // A good one replans and redraws it for the new part.
    send(
        &mut a,
        Msg::PartText {
            text: "vertices = [[0, 0], [80, 0], [0, 30]]\n".into(),
            at: "12:00:01".into(),
        },
    );
    assert!(a.error.is_none());
    let (k, _, after) = a.push_picture.clone().unwrap();
    assert!((after.cfg.r_max - a.part.max_radius()).abs() < 1e-9);
    assert!(after.cfg.r_max != before.cfg.r_max);
    let now = &a.shown.as_ref().unwrap().trace;
    assert!((after.push - now.stages[k].command.push).abs() < 1e-12);
}

/// The job of a kind among `fx`.
fn job(fx: &[Effect], want: fn(&Job) -> bool) -> Option<Job> {
    fx.iter().find_map(|e| match e {
        Effect::Spawn(j) if want(j) => Some(j.clone()),
        _ => None,
    })
}

#[test]
fn the_stable_push_analysis_runs_in_the_background_for_each_plan() {
    let is_plan = |j: &Job| matches!(j, Job::Plan(_));
    let is_analysis = |j: &Job| matches!(j, Job::Analysis(_));
    let (mut a, fx) = App::new(init("right_triangle")).unwrap();
    // The dashboard starts with a planning job and nothing on screen.
    assert!(a.shown.is_none() && a.planning);
    assert!(render_text(&a, 120, 40).contains("planning…"));
    let plan = job(&fx, is_plan).expect("a planning job");
    // The plan comes back and asks for its analysis.
    let fx = a.update(plan.run(&Cancel::default()));
    let first = job(&fx, is_analysis).expect("an analysis request");
    assert!(a.pushes.is_none());
    // Until it comes, the push rows carry only the planner's warnings.
    assert!(!render_text(&a, 120, 40).contains("unstable push"));
    // A replan asks again; the old answer, when it comes, is dropped.
    let fx = a.update(Msg::Key(KeyEvent::new(
        KeyCode::Char('+'),
        KeyModifiers::NONE,
    )));
    let replan = job(&fx, is_plan).expect("a new plan");
    a.update(first.run(&Cancel::default()));
    assert!(a.pushes.is_none(), "a stale analysis was kept");
    let fx = a.update(replan.run(&Cancel::default()));
    let second = job(&fx, is_analysis).expect("a new request");
    a.update(second.run(&Cancel::default()));
    let rep = a.pushes.clone().unwrap();
    // Every stage, then the final tilt.
    assert_eq!(rep.stages.len(), stages(&a) + 1);
    // The timeline marks each push the stop cannot hold, and the state
    // panel says so at that step.
    let push_step = a
        .steps()
        .iter()
        .position(|s| s.kind == StepKind::Push)
        .unwrap();
    send(
        &mut a,
        Msg::Seek {
            step: push_step,
            phase: 1.0,
        },
    );
    let frame = render_text(&a, 120, 40);
    assert!(!rep.stages[0].stable);
    assert!(frame.contains("! 3 stage 1: push"), "{frame}");
    assert!(
        frame.contains("! unstable push at 20 mm/s · top"),
        "{frame}"
    );
    // A plan without pushes asks for nothing.
    let (mut s, fx) = App::new(init("square")).unwrap();
    let fx = s.update(job(&fx, is_plan).unwrap().run(&Cancel::default()));
    assert!(job(&fx, is_analysis).is_none());
}

#[test]
fn the_stable_push_view_on_a_plan_without_pushes() {
    let mut a = app("square");
    key(&mut a, KeyCode::Char('v'));
    assert!(a.push_view && a.push_picture.is_none());
    assert!(render_text(&a, 100, 30).contains("this plan has no pushes"));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(60))]

    #[test]
    fn any_size_renders_without_panic(w in 1u16..=300, h in 1u16..=100, step in 0usize..12, phase in 0.0f64..=1.0, err in any::<bool>()) {
        static OCTAGON: std::sync::OnceLock<App> = std::sync::OnceLock::new();
        let mut a = OCTAGON.get_or_init(|| app("octagon")).clone();
        let n = a.steps().len();
        send(&mut a, Msg::Seek { step: step.min(n - 1), phase });
        if err {
            a.error = Some("error: something".into());
        }
        let text = render_text(&a, w, h);
        prop_assert_eq!(text.lines().count(), h as usize);
    }
}

#[test]
fn readme_lists_every_key_binding() {
    let readme = std::fs::read_to_string("README.md").unwrap();
    for b in onejoc::tui::keys::KEYS {
        let row = format!("| `{}` | {} |", b.label, b.help);
        assert!(readme.contains(&row), "README lacks {row}");
    }
}

/// `frame` is what `file` holds, and the README shows it.
fn frame_is_shown(readme: &str, file: &str, frame: &str) {
    assert_eq!(
        frame,
        std::fs::read_to_string(file).unwrap(),
        "{file} is stale: regenerate with tools/update_frames.sh"
    );
    assert!(
        readme.contains(frame.trim_end()),
        "README does not show {file}"
    );
}

#[test]
fn readme_frames_are_what_render_draws() {
    let readme = std::fs::read_to_string("README.md").unwrap();
    let moved = Path::new("tests/parts/triangle_moved_vertex.toml");
    for (file, step, size) in [
        ("assets/debugger_80x24.txt", 2, (80, 24)),
        ("assets/debugger_120x40.txt", 4, (120, 40)),
    ] {
        let frame = render_frame(
            saved_init("plans/right_triangle.toml", Some(moved)),
            FrameRequest {
                step,
                phase: 1.0,
                size,
                push_view: None,
            },
        )
        .unwrap();
        frame_is_shown(&readme, file, &frame);
    }
    for (file, i, step, view) in [
        (
            "assets/triangle_step4_catch.txt",
            init("right_triangle"),
            4,
            None,
        ),
        ("assets/octagon_step1.txt", init("octagon"), 1, None),
        (
            "assets/triangle_push_view.txt",
            init("right_triangle"),
            3,
            Some(2),
        ),
    ] {
        let frame = render_frame(
            i,
            FrameRequest {
                step,
                phase: 1.0,
                size: (100, 32),
                push_view: view,
            },
        )
        .unwrap();
        frame_is_shown(&readme, file, &frame);
    }
    // A physics trial over the plan's prediction, mid-tilt where it turns.
    let mut i = saved_init("plans/octagon.toml", None);
    i.trial = Some(2542264813216185);
    let frame = render_frame(
        i,
        FrameRequest {
            step: 8,
            phase: 0.3,
            size: (100, 32),
            push_view: None,
        },
    )
    .unwrap();
    let file = "assets/trial_octagon_step8.txt";
    frame_is_shown(&readme, file, &frame);
    assert!(frame.contains("≠ step 8: stage 3: turned"), "{frame}");
    // The fence's reach: the half turn's 155° push on a fixed pivot lands
    // over the left end (marked in the part view and the state panel); on
    // a rolling pivot the same push lands clear.
    let half = |rolling: bool| {
        let mut i = init("half_turn");
        i.opts.machine = onejoc::machine::Machine {
            belt_speed: 2.0,
            fence_length: 310.0,
            pivot: if rolling {
                onejoc::machine::Pivot::Rolling { radius: 35.0 }
            } else {
                onejoc::machine::Pivot::Fixed
            },
            ..Default::default()
        };
        i.opts.fence_reach = rolling;
        i
    };
    for (file, rolling, mark) in [
        ("assets/reach_fixed.txt", false, "✗ lands 0.9 mm over"),
        ("assets/reach_rolling.txt", true, "99 mm to spare"),
    ] {
        let frame = render_frame(
            half(rolling),
            FrameRequest {
                step: 4,
                phase: 0.9,
                size: (100, 32),
                push_view: None,
            },
        )
        .unwrap();
        frame_is_shown(&readme, file, &frame);
        assert!(frame.contains(mark), "{frame}");
        assert!(frame.contains("push +155.00°"), "{frame}");
    }
}

/// The part view draws the simulator's runs: each pose is where
/// `sim::run` from that run's start puts the part at that instant of the
/// program (what `simulate --replay` prints for that start), and at rest
/// at the end of each step the part lies where the mechanics say.
#[test]
fn the_part_view_draws_the_simulators_motion() {
    use onejoc::sim::{Perturbation, Program, run};
    use onejoc::tui::scene::Scene;
    let a = app("right_triangle");
    let shown = a.shown.as_ref().unwrap();
    let file_free = Program::of_plan(
        &a.part,
        &a.pf,
        shown.plan.as_ref().unwrap(),
        &a.opts.machine,
    );
    let m = &a.opts.machine;
    for (i, r) in shown.runs.iter().enumerate() {
        // The same start, run again, independently of the dashboard.
        let again = run(
            &a.part,
            &a.pf,
            &file_free,
            m,
            r.start,
            &Perturbation::default(),
            true,
        );
        assert_eq!(again.events, r.run.events, "run {i}");
        assert!(again.failure.is_none());
        let track = again.track.unwrap();
        for step in 0..a.steps().len() {
            for phase in [0.0, 0.3, 0.7, 1.0] {
                // Each run is drawn, or another run in the very same pose.
                let sc = Scene::at(&a, step, phase);
                let want = track
                    .pose_at(&a.pf, &m.pivot, sc.time, sc.fence_angle)
                    .unwrap();
                assert!(
                    sc.poses
                        .iter()
                        .any(|p| (p.center - want.center).norm() < 1e-9
                            && onejoc::angle::circ_dist(p.rot, want.rot) < 1e-9),
                    "step {step} {phase}"
                );
            }
            // At rest the part sits on the fence at its resting edge's
            // height: r(theta) above the fence at the fence's angle.
            let sc = Scene::at(&a, step, 1.0);
            let want = track
                .pose_at(&a.pf, &m.pivot, sc.time, sc.fence_angle)
                .unwrap();
            let pose = sc
                .poses
                .iter()
                .find(|p| (p.center - want.center).norm() < 1e-9)
                .unwrap();
            let e = pose.resting.expect("flush at the end of every step");
            let j = a.pf.stable.iter().position(|s| s.edge == e).unwrap();
            let (dir, nrm) = sc.fence_axes();
            let (left, _) = sc.fence_ends();
            let height = (pose.center - left).dot(&nrm);
            assert!((height - a.pf.stable[j].radius).abs() < 1e-9, "step {step}");
            let along = (pose.center - left).dot(&dir);
            assert!(along > 0.0 && along < sc.fence_len, "on the fence");
        }
    }
}

#[test]
fn a_reloaded_plan_goes_through_the_same_validation_and_the_last_good_one_stays() {
    // Issue 16: a reloaded fence_length = -50 was taken silently (and the
    // push view then spent seconds on it); `render --plan` rejected it.
    let mut a = open(saved_init("plans/right_triangle.toml", None)).unwrap();
    let good = a.saved.as_ref().unwrap().file.clone();
    let text = std::fs::read_to_string("plans/right_triangle.toml").unwrap();
    let bad = text.replace("fence_length = 0.0", "fence_length = -50.0");
    assert_ne!(bad, text);
    send(
        &mut a,
        Msg::PlanText {
            text: bad,
            at: "12:00:00".into(),
        },
    );
    let e = a.error.clone().expect("the bad value is reported");
    assert!(
        e.contains("fence_length = -50: the fence length must be from 1 to 100000 mm"),
        "{e}"
    );
    assert_eq!(a.saved.as_ref().unwrap().file, good);
    assert_eq!(a.opts.machine.fence_length, 0.0);
}

#[test]
fn the_design_view_shows_the_searchs_fastest_design() {
    use onejoc::design::{
        BELT_MAX, Belt, FENCE_MAX_RADII, PivotSet, TILT_CAPS, pareto_front, search, standard_grid,
    };
    let mut a = app("right_triangle");
    key(&mut a, KeyCode::Char('D'));
    assert!(a.design_view);
    let shown = a.designs.clone().expect("the search answered");
    // The same search `onejoc design PART` runs.
    let part = load_part(Path::new("parts/right_triangle.toml")).unwrap();
    let pf = onejoc::mechanics::PushFunction::from_part(&part).unwrap();
    let r = part.max_radius();
    let grid = standard_grid(
        r,
        (FENCE_MAX_RADII * r, 6),
        PivotSet::Both,
        60.0,
        &TILT_CAPS,
    );
    let (all, _) = search(
        &[(part, pf)],
        (&a.opts, onejoc::plan::run::Which::Auto),
        &grid,
        Belt::capped(BELT_MAX),
        2,
    );
    assert_eq!(shown.tried, grid.len());
    assert_eq!(shown.all, all);
    let front = pareto_front(&all);
    let best = front
        .iter()
        .max_by(|x, y| x.parts_per_minute.total_cmp(&y.parts_per_minute))
        .unwrap();
    let frame = render_text(&a, 120, 40);
    assert!(frame.contains("design: parts/min against fence"), "{frame}");
    assert!(
        frame.contains(&format!(
            "best {:.2}/min: {:.0} mm",
            best.parts_per_minute, best.params.fence_length
        )),
        "{frame}"
    );
    assert!(frame.contains("D close"), "{frame}");
    // Esc closes it; D again shows it without searching again.
    key(&mut a, KeyCode::Esc);
    assert!(!a.design_view);
    let fx = a.update(Msg::Key(KeyEvent::new(
        KeyCode::Char('D'),
        KeyModifiers::NONE,
    )));
    assert!(a.design_view && fx.is_empty());
    // u uses it: its machine and tilt cap become the options, the part is
    // planned on it, and the stable-push view opens on the push that sets
    // its belt, stable at that belt.
    key(&mut a, KeyCode::Char('u'));
    assert_eq!(a.opts.machine, best.machine);
    assert_eq!(a.opts.tilt_cap_deg, best.params.tilt_cap_deg);
    assert!(a.push_view && !a.design_view);
    let (_, b) = best
        .limited_by
        .expect("a push limits the triangle's design");
    let step = a.steps()[a.step];
    assert_eq!(step.kind, StepKind::Push);
    assert_eq!(step.stage, Some(b.stage - 1));
    let frame = render_text(&a, 120, 40);
    assert!(
        frame.contains(&format!("from {:.1}°", b.orientation_deg)),
        "{frame}"
    );
    assert!(
        frame.contains(&format!(
            "push stable at {}",
            onejoc::out::machine_speed(best.machine.belt_speed, "mm")
        )),
        "{frame}"
    );
    assert!(frame.contains("using the design: fence"), "{frame}");
}
