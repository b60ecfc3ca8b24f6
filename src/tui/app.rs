//! The dashboard's state and its one `update` (The Elm Architecture): every
//! input, tick, file event and job's answer arrives as a [`Msg`]; nothing
//! else changes the state. Pure: no terminal, no files, no clock. Slow
//! work is asked of the runner as [`Effect`]s.

use std::path::PathBuf;

use ratatui::crossterm::event::{KeyEvent, KeyEventKind, MouseButton, MouseEvent, MouseEventKind};

use super::jobs::{AnalysisJob, Job, JobDone, JobKind, PictureJob, PlanJob};
use super::keys::{Action, action_for};
use super::layout::Areas;
pub use super::model::{Saved, Shown, ShownRun};
pub use super::msg::{Effect, Msg};
use crate::angle::rad;
use crate::mechanics::PushFunction;
use crate::part::{Part, parse_part};
use crate::plan::file::{PlanFile, parse_plan, sha256_hex};
pub use crate::plan::program::{Step, StepKind};
use crate::plan::replay::StageTrace;
use crate::plan::{self, PlanOptions, Preset};
use crate::stability::{PlanStability, PushPicture, PushStage, StageReport};

/// Largest grid of the stable-push view's region map.
pub const PUSH_VIEW_GRID: (usize, usize) = (100, 60);

/// Seconds one step's motion takes when playing.
pub const STEP_SECONDS: f64 = 1.4;

/// How the dashboard starts.
#[derive(Debug, Clone)]
pub struct Init {
    /// The part (the bundled one when there is no file).
    pub part: Part,
    /// The part file, `None` for the bundled default.
    pub part_path: Option<PathBuf>,
    /// The part file's text as read (for the digest and identical saves).
    pub part_text: Option<String>,
    /// Planner options.
    pub opts: PlanOptions,
    /// A saved plan to debug.
    pub saved: Option<(PathBuf, PlanFile)>,
    /// The center radius follows the part file's `center_uncertainty` on
    /// reload (no `--center-radius` override).
    pub center_from_file: bool,
    /// Use colour.
    pub color: bool,
}

impl Init {
    /// A dashboard on `part` from `path`, with default options.
    pub fn new(part: Part, part_path: Option<PathBuf>, opts: PlanOptions) -> Init {
        let part_text = part_path
            .as_ref()
            .and_then(|p| std::fs::read_to_string(p).ok());
        Init {
            part,
            part_path,
            part_text,
            opts,
            saved: None,
            center_from_file: true,
            color: false,
        }
    }
}

/// The dashboard.
#[derive(Debug, Clone)]
pub struct App {
    /// The part on screen (the last good one).
    pub part: Part,
    /// Its push function.
    pub pf: PushFunction,
    /// The part file, `None` for the bundled default.
    pub part_path: Option<PathBuf>,
    /// Text of the part file last analysed (identical saves do not replan).
    pub part_text: Option<String>,
    /// Planner options.
    pub opts: PlanOptions,
    /// A saved plan being debugged.
    pub saved: Option<Saved>,
    /// The plan on screen, once the first planning job has answered.
    pub shown: Option<Shown>,
    /// A planning job is running (the screen may show an older plan).
    pub planning: bool,
    /// Current step.
    pub step: usize,
    /// Progress through the current step's motion, `0..=1` (1: at rest).
    pub phase: f64,
    /// Playing the animation.
    pub playing: bool,
    /// The help overlay is open.
    pub help: bool,
    /// Quit requested.
    pub quit: bool,
    /// Terminal size.
    pub size: (u16, u16),
    /// Error banner (`error: ...`).
    pub error: Option<String>,
    /// Informational status message.
    pub status: Option<String>,
    /// Last good reload time.
    pub last_reload: Option<String>,
    /// Successful reloads (re-analysed and replanned).
    pub reloads: usize,
    /// Use color.
    pub color: bool,
    /// `r(theta)` sampled for the chart: `(degrees, r)`.
    pub radius_samples: Vec<(f64, f64)>,
    /// The stable-push view is on (it replaces the function plots).
    pub push_view: bool,
    /// Which possible orientation of the stage the view shows.
    pub push_case: usize,
    /// The view's picture, for `(stage, orientation index)`, once its job
    /// has answered.
    pub push_picture: Option<(usize, usize, PushPicture)>,
    /// The terminal size the picture was framed for.
    push_picture_size: (u16, u16),
    /// The picture asked for and not yet back: `(stage, case, size)`.
    picture_asked: Option<(usize, usize, (u16, u16))>,
    /// The center radius planned for follows the part file's
    /// `center_uncertainty` on reload (no `--center-radius` override).
    pub center_from_file: bool,
    /// The stable-push analysis of the plan on screen, once it has come.
    pub pushes: Option<PlanStability>,
    /// Which plan is on screen (counts replans).
    pub generation: u64,
}

impl App {
    /// A dashboard, and the jobs it needs to fill its screen.
    pub fn new(init: Init) -> Result<(App, Vec<Effect>), String> {
        let pf = PushFunction::from_part(&init.part).map_err(|e| e.to_string())?;
        let mut app = App {
            radius_samples: Vec::new(),
            push_view: false,
            push_case: 0,
            push_picture: None,
            push_picture_size: (0, 0),
            picture_asked: None,
            center_from_file: init.center_from_file,
            pushes: None,
            generation: 0,
            part: init.part,
            pf,
            part_path: init.part_path,
            part_text: init.part_text,
            opts: init.opts,
            saved: init.saved.map(|(path, file)| Saved { path, file }),
            shown: None,
            planning: false,
            step: 0,
            phase: 1.0,
            playing: false,
            help: false,
            quit: false,
            size: (120, 40),
            error: None,
            status: None,
            last_reload: None,
            reloads: 0,
            color: init.color,
        };
        app.radius_samples = app.sample_radius();
        let fx = app.replan();
        Ok((app, fx))
    }

    fn sample_radius(&self) -> Vec<(f64, f64)> {
        (0..=720)
            .map(|i| {
                let d = i as f64 * 0.5;
                (d, self.pf.radius(rad(d)))
            })
            .collect()
    }

    /// The layout for the current size.
    pub fn areas(&self) -> Option<Areas> {
        Areas::new(self.size.0, self.size.1, self.error.is_some())
    }

    /// The timeline's steps (none before the first plan).
    pub fn steps(&self) -> &[Step] {
        self.shown.as_ref().map_or(&[], |s| &s.steps)
    }

    /// Ask for a new plan of the part on screen: a new generation, and a
    /// planning job (the current plan stays on screen until it answers).
    fn replan(&mut self) -> Vec<Effect> {
        self.generation += 1;
        self.planning = true;
        self.pushes = None;
        self.push_picture = None;
        self.picture_asked = None;
        let digest = self
            .part_text
            .as_ref()
            .map_or_else(String::new, |t| sha256_hex(t.as_bytes()));
        vec![Effect::Spawn(Job::Plan(Box::new(PlanJob {
            generation: self.generation,
            part: self.part.clone(),
            pf: self.pf.clone(),
            opts: self.opts.clone(),
            saved: self
                .saved
                .as_ref()
                .map(|s| (s.path.clone(), s.file.clone())),
            part_sha256: digest,
        })))]
    }

    /// The plan on screen arrived: keep the cursor on the same step, ask
    /// for its stable-push analysis.
    fn on_planned(&mut self, shown: Shown) -> Vec<Effect> {
        let keep = self.steps().get(self.step).copied();
        let at_end = self.step + 1 >= self.steps().len();
        self.step = match keep {
            Some(k) if !at_end => shown.steps.iter().position(|s| *s == k).unwrap_or(0),
            _ if self.shown.is_none() => 0,
            _ => shown.steps.len().saturating_sub(1),
        };
        self.step = self.step.min(shown.steps.len().saturating_sub(1));
        self.phase = 1.0;
        self.planning = false;
        self.picture_asked = None;
        let stages: Vec<PushStage> = PushStage::of_trace(&self.pf, &shown.trace);
        self.shown = Some(shown);
        if stages.is_empty() {
            return vec![];
        }
        vec![Effect::Spawn(Job::Analysis(Box::new(AnalysisJob {
            generation: self.generation,
            part: self.part.clone(),
            pf: self.pf.clone(),
            stages,
            machine: self.opts.machine.clone(),
        })))]
    }

    /// The analysis of the current step's stage, once it has come.
    pub fn stage_pushes(&self) -> Option<&StageReport> {
        let k = self.steps().get(self.step)?.stage?;
        self.pushes.as_ref()?.stages.get(k)
    }

    /// The stage the stable-push view is about: the current step's, the
    /// first before the stages begin, the last after them.
    pub fn push_view_stage(&self) -> Option<usize> {
        let n = self.shown.as_ref()?.trace.stages.len();
        if n == 0 {
            return None;
        }
        Some(match self.steps().get(self.step) {
            Some(Step { stage: Some(k), .. }) => (*k).min(n - 1),
            Some(Step {
                kind: StepKind::InitialCatch,
                ..
            }) => 0,
            _ => n - 1,
        })
    }

    /// How many possible orientations the stable-push view can show for
    /// the current stage (the `o` key cycles through them).
    pub fn push_view_cases(&self) -> usize {
        self.push_view_stage()
            .map_or(0, |k| self.push_view_members(k).len())
    }

    /// The possible orientations (stable edges, every member) the current
    /// stage's push may start from, for the stable-push view.
    fn push_view_members(&self, k: usize) -> Vec<usize> {
        self.shown
            .as_ref()
            .and_then(|s| s.trace.stages.get(k))
            .map_or_else(Vec::new, |st| plan::members(&self.pf, &st.before))
    }

    /// Ask for the stable-push picture the view needs, if it is not on
    /// screen or on its way.
    fn sync_push_picture(&mut self) -> Vec<Effect> {
        // While a plan is on its way the one on screen is stale: ask for
        // the picture of the new one when it comes.
        if !self.push_view || self.planning {
            return vec![];
        }
        let Some(k) = self.push_view_stage() else {
            self.push_picture = None;
            return vec![];
        };
        let possible = self.push_view_members(k);
        if possible.is_empty() {
            self.push_picture = None;
            return vec![];
        }
        let case = self.push_case % possible.len();
        let want = (k, case, self.size);
        if self.push_picture_size == self.size
            && matches!(&self.push_picture, Some((s, c, _)) if *s == k && *c == case)
        {
            return vec![];
        }
        if self.picture_asked == Some(want) {
            return vec![];
        }
        let Some(st) = self.shown.as_ref().and_then(|s| s.trace.stages.get(k)) else {
            return vec![];
        };
        // Frame the picture for its panel (a cell is about twice as tall as
        // it is wide), and sample it at about the panel's braille dots.
        let (aspect, grid) = match self.areas() {
            Some(a) => {
                let r = a.radius.union(a.push);
                let (w, h) = (
                    r.width.saturating_sub(2).max(1),
                    r.height.saturating_sub(2).max(1),
                );
                (
                    Some(w as f64 / (2.0 * h as f64)),
                    (
                        (w as usize).min(PUSH_VIEW_GRID.0),
                        (2 * h as usize).min(PUSH_VIEW_GRID.1),
                    ),
                )
            }
            None => (None, PUSH_VIEW_GRID),
        };
        self.picture_asked = Some(want);
        vec![Effect::Spawn(Job::Picture(Box::new(PictureJob {
            generation: self.generation,
            stage: k,
            case,
            part: self.part.clone(),
            pf: self.pf.clone(),
            push: PushStage {
                stop: st.command.tilt.stop(),
                push: st.command.push,
                possible: possible.clone(),
            },
            stable: possible[case],
            machine: self.opts.machine.clone(),
            grid,
            aspect,
            size: self.size,
        })))]
    }

    fn go(&mut self, step: usize) {
        self.step = step.min(self.steps().len().saturating_sub(1));
        self.phase = 1.0;
    }

    /// The one place state changes. Returns effects for the runner.
    pub fn update(&mut self, msg: Msg) -> Vec<Effect> {
        let mut fx = self.update_inner(msg);
        fx.extend(self.sync_push_picture());
        fx
    }

    fn update_inner(&mut self, msg: Msg) -> Vec<Effect> {
        match msg {
            Msg::Key(k) if k.kind != KeyEventKind::Release => return self.on_key(k),
            Msg::Key(_) => {}
            Msg::Mouse(m) => self.on_mouse(m),
            Msg::Resize(w, h) => self.size = (w, h),
            Msg::Tick(dt) => self.on_tick(dt),
            Msg::PartText { text, at } => return self.on_part_text(text, at),
            Msg::PartMissing { why } => {
                let name = self
                    .part_path
                    .as_ref()
                    .map_or("the part".into(), |p| p.display().to_string());
                self.error = Some(format!(
                    "error: waiting for {name} ({why}); showing the last good part"
                ));
            }
            Msg::PlanText { text, at } => return self.on_plan_text(text, at),
            Msg::PlanMissing { why } => {
                let name = self
                    .saved
                    .as_ref()
                    .map_or("the plan".into(), |p| p.path.display().to_string());
                self.error = Some(format!(
                    "error: waiting for {name} ({why}); showing the last good plan"
                ));
            }
            Msg::Saved(r) => match r {
                Ok(s) => self.status = Some(s),
                Err(e) => self.error = Some(format!("error: {e}")),
            },
            Msg::Job(done) => return self.on_job(done),
            Msg::Seek { step, phase } => {
                self.playing = false;
                self.go(step);
                self.phase = phase.clamp(0.0, 1.0);
            }
            Msg::PushView(case) => {
                self.push_view = case.is_some();
                self.push_case = case.unwrap_or(0);
                self.push_picture = None;
            }
        }
        Vec::new()
    }

    fn on_job(&mut self, done: JobDone) -> Vec<Effect> {
        match done {
            JobDone::Planned {
                generation, shown, ..
            } if generation == self.generation => return self.on_planned(*shown),
            JobDone::Analysis { generation, report } if generation == self.generation => {
                self.pushes = Some(*report);
            }
            JobDone::Picture {
                generation,
                stage,
                case,
                size,
                picture,
            } if generation == self.generation => {
                if self.picture_asked == Some((stage, case, size)) {
                    self.picture_asked = None;
                }
                self.push_picture = Some((stage, case, *picture));
                self.push_picture_size = size;
            }
            JobDone::Cancelled(JobKind::Plan) => self.planning = false,
            _ => {}
        }
        vec![]
    }

    fn on_key(&mut self, k: KeyEvent) -> Vec<Effect> {
        let Some(action) = action_for(&k) else {
            return vec![];
        };
        if self.help {
            // Any bound key closes the help; quit keys only close it.
            self.help = false;
            if action != Action::Help && action != Action::Quit {
                return self.on_key(k);
            }
            return vec![];
        }
        match action {
            Action::Next => {
                self.playing = false;
                self.go(self.step + 1)
            }
            Action::Prev => {
                self.playing = false;
                self.go(self.step.saturating_sub(1))
            }
            Action::First => {
                self.playing = false;
                self.go(0)
            }
            Action::Last => {
                self.playing = false;
                self.go(usize::MAX)
            }
            Action::PlayPause => {
                self.playing = !self.playing;
                if self.playing {
                    if self.step + 1 >= self.steps().len() && self.phase >= 1.0 {
                        self.step = 0;
                    }
                    self.phase = 0.0;
                }
            }
            Action::NextPreset | Action::PrevPreset => {
                let cur = self
                    .opts
                    .preset()
                    .and_then(|p| Preset::ALL.iter().position(|q| *q == p));
                let n = Preset::ALL.len();
                let i = match (cur, action) {
                    (Some(i), Action::NextPreset) => (i + 1) % n,
                    (Some(i), _) => (i + n - 1) % n,
                    (None, _) => 0,
                };
                let (lo, hi) = Preset::ALL[i].range_deg();
                self.opts.push_range_deg = [lo, hi];
                self.saved_to_live();
                return self.replan();
            }
            Action::WiderMin | Action::NarrowerMin => {
                let d = if action == Action::WiderMin {
                    1.0
                } else {
                    -1.0
                };
                self.opts.min_range_deg = (self.opts.min_range_deg.round() + d).clamp(0.0, 90.0);
                self.saved_to_live();
                return self.replan();
            }
            Action::Save => return self.save(),
            Action::PushView => {
                self.push_view = !self.push_view;
                if !self.push_view {
                    self.push_picture = None;
                }
            }
            Action::NextCase => {
                self.push_view = true;
                if self.push_picture.is_some() {
                    self.push_case += 1;
                }
            }
            Action::Help => self.help = true,
            Action::Quit => self.quit = true,
        }
        vec![]
    }

    /// Changing the options leaves debugger mode: the dashboard plans anew.
    fn saved_to_live(&mut self) {
        if self.saved.take().is_some() {
            self.status =
                Some("options changed: planning anew (the saved plan is no longer shown)".into());
        }
    }

    fn on_mouse(&mut self, m: MouseEvent) {
        match m.kind {
            MouseEventKind::ScrollDown => self.go(self.step + 1),
            MouseEventKind::ScrollUp => self.go(self.step.saturating_sub(1)),
            MouseEventKind::Down(MouseButton::Left) => {
                if let Some(a) = self.areas() {
                    let t = a.timeline_inner;
                    if m.column >= t.x
                        && m.column < t.x + t.width
                        && m.row >= t.y
                        && m.row < t.y + t.height
                    {
                        let first = super::widgets::timeline::first_visible(
                            self.step,
                            self.steps().len(),
                            t.height as usize,
                        );
                        let idx = first + (m.row - t.y) as usize;
                        if idx < self.steps().len() {
                            self.playing = false;
                            self.go(idx);
                        }
                    }
                }
            }
            _ => {}
        }
    }

    fn on_tick(&mut self, dt: f64) {
        if !self.playing {
            return;
        }
        self.phase += dt / STEP_SECONDS;
        if self.phase >= 1.0 {
            if self.step + 1 < self.steps().len() {
                self.step += 1;
                self.phase = 0.0;
            } else {
                self.phase = 1.0;
                self.playing = false;
            }
        }
    }

    fn on_part_text(&mut self, text: String, at: String) -> Vec<Effect> {
        if self.part_text.as_deref() == Some(text.as_str()) && self.error.is_none() {
            return vec![]; // identical content: no replan
        }
        let path = self
            .part_path
            .as_ref()
            .map_or("part".to_string(), |p| p.display().to_string());
        let stem = self
            .part_path
            .as_ref()
            .and_then(|p| p.file_stem())
            .map_or("part".to_string(), |s| s.to_string_lossy().into_owned());
        match parse_part(&path, &text, &stem)
            .map_err(|e| e.one_line())
            .and_then(|part| {
                PushFunction::from_part(&part)
                    .map(|pf| (part, pf))
                    .map_err(|e| format!("{path}: {e}"))
            }) {
            Ok((part, pf)) => {
                if self.center_from_file {
                    self.opts.center_radius = part.center_uncertainty;
                }
                self.part = part;
                self.pf = pf;
                self.part_text = Some(text);
                self.error = None;
                self.last_reload = Some(at);
                self.reloads += 1;
                self.radius_samples = self.sample_radius();
                self.replan()
            }
            Err(e) => {
                self.part_text = Some(text);
                self.error = Some(format!("error: {e}"));
                vec![]
            }
        }
    }

    fn on_plan_text(&mut self, text: String, at: String) -> Vec<Effect> {
        let Some(saved) = &self.saved else {
            return vec![];
        };
        let path = saved.path.clone();
        match parse_plan(&path.display().to_string(), &text) {
            Ok(f) if f == saved.file && self.error.is_none() => vec![],
            Ok(f) => {
                self.opts = f.options.clone();
                self.saved = Some(Saved { path, file: f });
                self.error = None;
                self.last_reload = Some(at);
                self.replan()
            }
            Err(e) => {
                self.error = Some(format!("error: {}", e.one_line()));
                vec![]
            }
        }
    }

    fn save(&mut self) -> Vec<Effect> {
        let Some(part_path) = self.part_path.clone() else {
            self.status = Some(
                "the bundled part has no file: open a part file (onejoc PART) to save plans".into(),
            );
            return vec![];
        };
        let Some(plan) = self.shown.as_ref().and_then(|s| s.plan.as_ref()) else {
            self.status = Some("nothing to save: there is no valid plan on screen".into());
            return vec![];
        };
        let stem = part_path
            .file_stem()
            .map_or("part".into(), |s| s.to_string_lossy().into_owned());
        let dest = PathBuf::from("plans").join(format!("{stem}.toml"));
        let rel = crate::plan::file::relative_path(std::path::Path::new("plans"), &part_path);
        let bytes = self.part_text.clone().unwrap_or_default();
        let file = PlanFile::from_plan(
            plan,
            &self.pf,
            &self.part.name,
            &rel.to_string_lossy().replace('\\', "/"),
            bytes.as_bytes(),
        );
        match file.to_toml() {
            Ok(text) => vec![Effect::Save { path: dest, text }],
            Err(e) => {
                self.error = Some(format!("error: cannot write the plan: {e}"));
                vec![]
            }
        }
    }

    /// Possible orientations (classes) at the current step (after it).
    pub fn possible(&self) -> Vec<usize> {
        self.shown
            .as_ref()
            .map_or_else(Vec::new, |s| s.possible_at(self.step).to_vec())
    }

    /// The stage the current step belongs to, as replayed.
    pub fn current_stage(&self) -> Option<&StageTrace> {
        let k = self.steps().get(self.step)?.stage?;
        self.shown.as_ref()?.trace.stages.get(k)
    }

    /// The plan's options as one line.
    pub fn options_text(&self) -> String {
        let name = self.opts.preset().map_or("custom", |p| p.name());
        format!(
            "{name} {} · min {}°",
            self.opts.range_text(),
            crate::angle::round_deg(self.opts.min_range_deg)
        )
    }

    /// Degrees of a stable edge.
    pub fn stable_deg(&self, j: usize) -> f64 {
        self.pf
            .stable
            .get(j)
            .map_or(0.0, |s| crate::angle::deg360(s.angle))
    }

    /// Radius range of the part (for scaling).
    pub fn radius_bounds(&self) -> (f64, f64) {
        self.radius_samples
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (_, r)| {
                (lo.min(*r), hi.max(*r))
            })
    }
}
