//! The dashboard: ratatui + crossterm, The Elm Architecture on one channel.
//!
//! [`app::App`] holds the state and its one `update(Msg)`; [`view`] only
//! reads it. [`run`] is the terminal runner (input, tick and watcher
//! threads all send `Msg`s); [`render_text`] draws a frame headless.

pub mod app;
pub mod jobs;
pub mod keys;
pub mod layout;
pub mod model;
pub mod msg;
pub mod run;
pub mod scene;
pub mod text;
pub mod theme;
pub mod widgets;

use ratatui::Frame;
use ratatui::backend::TestBackend;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::Paragraph;

use app::App;
use layout::{Areas, MIN_SIZE};
use theme::Theme;

/// Draw the whole dashboard.
pub fn view(app: &App, f: &mut Frame) {
    let area = f.area();
    let theme = Theme::new(app.palette);
    let Some(a) = Areas::new(area.width, area.height, app) else {
        let msg = format!(
            "terminal too small (need {}x{}); q quits",
            MIN_SIZE.0, MIN_SIZE.1
        );
        f.render_widget(
            Paragraph::new(Line::from(msg)).wrap(ratatui::widgets::Wrap { trim: true }),
            area,
        );
        return;
    };
    widgets::part_view::draw(f, a.part, app, theme);
    if app.design_view {
        widgets::design::draw(f, a.radius.union(a.push), app, theme);
    } else if app.push_view {
        widgets::stable_push::draw(f, a.radius.union(a.push), app, theme);
    } else {
        widgets::functions::draw_radius(f, a.radius, app, theme);
        widgets::functions::draw_push(f, a.push, app, theme);
    }
    if let Some(d) = a.diagram {
        widgets::diagram::draw(f, d, app, theme);
    }
    if let Some(v) = a.verdict {
        widgets::verdict::draw(f, v, app, theme);
    }
    widgets::timeline::draw(f, a.timeline, app, theme);
    widgets::state::draw(f, a.state, app, theme);
    widgets::status::draw(f, a.status, a.hints, a.banner, app, theme);
    let full = Rect::new(0, 0, area.width, area.height);
    match &app.overlay {
        app::Overlay::None => {}
        app::Overlay::Help(s) => widgets::help::draw(f, full, *s),
        app::Overlay::Log(s) => widgets::log::draw(f, full, app, *s, theme),
        app::Overlay::Breakpoints(c) => widgets::breakpoints::draw(f, full, app, *c, theme),
        app::Overlay::SaveAsk { path, free, .. } => widgets::prompt::draw(f, full, path, free),
    }
}

/// Carry out `effects` here and now, as a headless runner does (`onejoc
/// render`, tests): jobs run on this thread and their answers go back
/// into `app` until nothing is left to do. Saves are not carried out but
/// returned.
pub fn settle(app: &mut App, mut effects: Vec<app::Effect>) -> Vec<app::Effect> {
    let mut unperformed = Vec::new();
    while !effects.is_empty() {
        let mut next = Vec::new();
        for e in effects {
            match e {
                app::Effect::Spawn(job) => {
                    let msg = job.run(&jobs::Cancel::default());
                    next.extend(app.update(msg));
                }
                app::Effect::Cancel(_) => {}
                other => unperformed.push(other),
            }
        }
        effects = next;
    }
    unperformed
}

/// A dashboard with its first plan and analyses done, as a headless
/// runner has it once the background work is back.
pub fn open(init: app::Init) -> Result<App, String> {
    let (mut app, fx) = App::new(init)?;
    settle(&mut app, fx);
    Ok(app)
}

/// What frame to draw headless: a step (1-based, as the timeline numbers
/// them), a phase of its motion, a size, and optionally the stable-push
/// view on a possible orientation (1-based).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameRequest {
    /// The step, from 1 (the initial catch).
    pub step: usize,
    /// Progress through the step's motion, 0 (start) to 1 (at rest).
    pub phase: f64,
    /// Columns and rows.
    pub size: (u16, u16),
    /// The stable-push view on this possible orientation of the stage.
    pub push_view: Option<usize>,
}

/// The frame the dashboard shows for `init` once its background work is
/// back, at the step, phase and size asked for (`onejoc render`, and the
/// tests' snapshots). `Err` says what is wrong with the request.
pub fn render_frame(init: app::Init, req: FrameRequest) -> Result<String, String> {
    if req.step == 0 {
        return Err("steps are numbered from 1 (the initial catch)".into());
    }
    if !(0.0..=1.0).contains(&req.phase) {
        return Err("--phase must be from 0 to 1".into());
    }
    let mut app = open(init)?;
    send(&mut app, app::Msg::Resize(req.size.0, req.size.1));
    let n = app.steps().len();
    if req.step > n {
        return Err(format!(
            "the plan has {n} steps; --step must be from 1 to {n}"
        ));
    }
    send(
        &mut app,
        app::Msg::Seek {
            step: req.step - 1,
            phase: req.phase,
        },
    );
    if let Some(case) = req.push_view {
        let n = app.push_view_cases();
        if n == 0 {
            return Err("--push-view: this plan has no pushes".into());
        }
        if case == 0 || case > n {
            return Err(format!(
                "--push-view counts this stage's {n} possible orientations from 1 to {n}"
            ));
        }
        send(&mut app, app::Msg::PushView(Some(case - 1)));
    }
    Ok(render_text(&app, req.size.0, req.size.1))
}

/// Send `msg` to `app` and settle what it asks for ([`settle`]).
pub fn send(app: &mut App, msg: app::Msg) -> Vec<app::Effect> {
    let fx = app.update(msg);
    settle(app, fx)
}

/// Draw `app` into a `w x h` buffer and return it as plain text (no escape
/// codes), one line per row.
pub fn render_text(app: &App, w: u16, h: u16) -> String {
    let mut app = app.clone();
    app.size = (w, h);
    let backend = TestBackend::new(w, h);
    let Ok(mut term) = ratatui::Terminal::new(backend);
    if term.draw(|f| view(&app, f)).is_err() {
        return String::new();
    }
    let buf = term.backend().buffer();
    let mut out = String::with_capacity((w as usize + 1) * h as usize);
    for y in 0..h {
        let mut line = String::new();
        for x in 0..w {
            line.push_str(buf[(x, y)].symbol());
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}
