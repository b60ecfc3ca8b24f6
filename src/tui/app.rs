//! The dashboard's state and its one `update` (The Elm Architecture): every
//! input, tick, file event and job's answer arrives as a [`Msg`]; nothing
//! else changes the state. Pure: no terminal, no files, no clock. Slow
//! work is asked of the runner as [`Effect`]s, and the screen never waits
//! for it.

use std::path::{Path, PathBuf};

use ratatui::crossterm::event::{
    KeyCode, KeyEvent, KeyEventKind, KeyModifiers, MouseButton, MouseEvent, MouseEventKind,
};

use super::jobs::{AnalysisJob, Job, JobDone, JobKind, PictureJob, PlanJob, TrialJob};
use super::keys::{Action, Hint, action_for};
use super::layout::Areas;
pub use super::model::{Saved, Shown, ShownRun, ShownTrial};
pub use super::msg::{Effect, Msg};
use crate::angle::{deg, rad};
use crate::mechanics::PushFunction;
use crate::part::{Part, parse_part};
use crate::plan::file::{PlanFile, parse_plan, sha256_hex};
pub use crate::plan::program::{Step, StepKind};
use crate::plan::replay::StageTrace;
use crate::plan::{self, PlanOptions, Preset};
use crate::sim::physics::Physics;
use crate::stability::{PlanStability, PushPicture, PushStage, StageReport};

/// Largest grid of the stable-push view's region map.
pub const PUSH_VIEW_GRID: (usize, usize) = (100, 60);

/// Seconds one step's motion takes when playing at 1×.
pub const STEP_SECONDS: f64 = 1.4;

/// Seconds a footer message stays.
pub const MESSAGE_SECONDS: f64 = 8.0;

/// What the footer says of a plan that failed for `reason`.
fn failure_text(reason: &str) -> String {
    format!("not orientable: {reason}")
}

/// How the dashboard starts.
#[derive(Debug, Clone)]
pub struct Init {
    /// The part (a placeholder while `part_error`).
    pub part: Part,
    /// The part file, `None` for the bundled default.
    pub part_path: Option<PathBuf>,
    /// The part file's text as read (for the digest and identical saves).
    pub part_text: Option<String>,
    /// Planner options.
    pub opts: PlanOptions,
    /// A saved plan to debug.
    pub saved: Option<(PathBuf, PlanFile)>,
    /// The plan file given with `--plan`, even when it could not be read
    /// at start (then the dashboard waits for a good save of it).
    pub plan_path: Option<PathBuf>,
    /// The center radius follows the part file's `center_uncertainty` on
    /// reload (no `--center-radius` override).
    pub center_from_file: bool,
    /// Colors: dark or light terminal, or none.
    pub palette: super::theme::Palette,
    /// The part file could not be loaded: why (the dashboard opens and
    /// waits for a good save of it).
    pub part_error: Option<String>,
    /// The plan file could not be loaded: why (the dashboard waits for a
    /// good save of it).
    pub plan_error: Option<String>,
    /// The physics of the trials the `t` key runs.
    pub physics: Physics,
    /// A physics trial to show from the start (`--trial SEED`).
    pub trial: Option<u64>,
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
            plan_path: None,
            center_from_file: true,
            palette: super::theme::Palette::Plain,
            part_error: None,
            plan_error: None,
            physics: Physics::default(),
            trial: None,
        }
    }
}

/// Something the dashboard said, kept in the message log.
#[derive(Debug, Clone, PartialEq)]
pub struct LogEntry {
    /// Wall-clock time, when a file event gave one.
    pub at: Option<String>,
    /// The message, in full.
    pub text: String,
    /// An error rather than information.
    pub error: bool,
}

/// Conditions that stop playing (and `c`) at a step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Breakpoints {
    /// A catch after which as many orientations remain as before it.
    pub no_shrink: bool,
    /// A push the stable-push analysis says the stop cannot hold.
    pub unstable_push: bool,
    /// A tilt within this many degrees of an edge's limit.
    pub tilt_margin: Option<f64>,
    /// A push whose equivalence range is narrower than this, degrees.
    pub narrow_range: Option<f64>,
}

impl Breakpoints {
    /// The rows of the breakpoint menu.
    pub const ROWS: usize = 4;
}

/// A window over the main screen.
#[derive(Debug, Clone, PartialEq)]
pub enum Overlay {
    /// None.
    None,
    /// The help, scrolled.
    Help(u16),
    /// The message log, scrolled (0: the newest at the bottom).
    Log(u16),
    /// The breakpoint menu, with its cursor.
    Breakpoints(usize),
    /// Saving would replace a file: ask.
    SaveAsk {
        /// The file that exists.
        path: PathBuf,
        /// The free name beside it.
        free: PathBuf,
        /// The plan's text.
        text: String,
    },
}

/// Which panel the arrow keys move in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Focus {
    /// The timeline: steps.
    Timeline,
    /// The state panel: the orientation to follow.
    State,
}

/// The dashboard.
#[derive(Debug, Clone)]
pub struct App {
    /// The part on screen (the last good one).
    pub part: Part,
    /// Its push function.
    pub pf: PushFunction,
    /// A good part has been loaded (false while the dashboard waits for a
    /// part file that was broken or missing at start).
    pub part_ok: bool,
    /// The part file, `None` for the bundled default.
    pub part_path: Option<PathBuf>,
    /// Text of the part file last analysed (identical saves do not replan).
    pub part_text: Option<String>,
    /// Planner options (of the fresh plan or the exploration).
    pub opts: PlanOptions,
    /// A saved plan being debugged.
    pub saved: Option<Saved>,
    /// The plan file given with `--plan` (watched; it may not have been
    /// readable yet).
    pub plan_path: Option<PathBuf>,
    /// Beside a saved plan: the screen shows an exploration (a fresh plan
    /// under `opts`), and `e` brings the saved plan back.
    pub exploring: bool,
    /// The plan on screen, once the first planning job has answered.
    pub shown: Option<Shown>,
    /// A planning job is running (the screen may show an older plan).
    pub planning: bool,
    /// How far the planning job has got (units of work), while it runs.
    pub progress: Option<u64>,
    /// Current step.
    pub step: usize,
    /// Progress through the current step's motion, `0..=1` (1: at rest).
    pub phase: f64,
    /// Playing the animation.
    pub playing: bool,
    /// Play speed, steps per [`STEP_SECONDS`].
    pub speed: f64,
    /// The window over the main screen.
    pub overlay: Overlay,
    /// The panel the arrow keys move in.
    pub focus: Focus,
    /// The run (one per starting orientation) the part view and the
    /// timeline follow.
    pub selected: Option<usize>,
    /// The state panel's scroll.
    pub state_scroll: u16,
    /// Digits typed for "jump to step N".
    pub goto: String,
    /// Conditions that stop playing.
    pub breakpoints: Breakpoints,
    /// Quit requested.
    pub quit: bool,
    /// Terminal size.
    pub size: (u16, u16),
    /// Error banner (a condition: a broken or missing file).
    pub error: Option<String>,
    /// Footer message, and whether it is an error.
    pub status: Option<(String, bool)>,
    /// Seconds the footer message has left.
    status_ttl: f64,
    /// Every message and error since the start.
    pub log: Vec<LogEntry>,
    /// Last good reload time.
    pub last_reload: Option<String>,
    /// Successful reloads (re-analysed and replanned).
    pub reloads: usize,
    /// Colors: dark or light terminal, or none.
    pub palette: super::theme::Palette,
    /// `r(theta)` sampled for the chart: `(degrees, r)`.
    pub radius_samples: Vec<(f64, f64)>,
    /// The stable-push view is on (it replaces the function plots).
    pub push_view: bool,
    /// The design view is on (it replaces the function plots).
    pub design_view: bool,
    /// The design view's designs, once its search has answered.
    pub designs: Option<super::model::DesignShown>,
    /// The design search asked for and not yet back.
    design_asked: bool,
    /// A design was taken (`u`): once its plan is on screen, the step and
    /// case of the push or return that binds its belt.
    pending_binding: Option<crate::stability::Binding>,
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
    /// The physics of the trials `t` runs.
    pub physics: Physics,
    /// The physics trial on screen (the `t` key), if any.
    pub trial: Option<Trial>,
}

/// A physics trial the dashboard shows over the plan's prediction.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// Its seed (as `simulate --model physics --replay` takes it).
    pub seed: u64,
    /// Which trial of `simulate --seed 1` it is, when `T` chose it.
    pub index: Option<u64>,
    /// The trial, once its job has answered for the plan on screen.
    pub shown: Option<ShownTrial>,
    /// Why it could not run.
    pub error: Option<String>,
}

/// Where `s` saves a plan for the part file `part`: the `plans/` folder of
/// its project (beside the `parts/` folder it is in, else beside it).
pub fn default_plan_path(part: &Path) -> PathBuf {
    let stem = part
        .file_stem()
        .map_or("part".into(), |s| s.to_string_lossy().into_owned());
    let dir = part.parent().unwrap_or(Path::new(""));
    let project = if dir.file_name().is_some_and(|n| n == "parts") {
        dir.parent().unwrap_or(Path::new(""))
    } else {
        dir
    };
    project.join("plans").join(format!("{stem}.toml"))
}

impl App {
    /// A dashboard, and the jobs it needs to fill its screen.
    pub fn new(init: Init) -> Result<(App, Vec<Effect>), String> {
        let pf = PushFunction::from_part(&init.part).map_err(|e| e.to_string())?;
        let waiting = init.part_error.clone().or(init.plan_error.clone());
        let mut app = App {
            radius_samples: Vec::new(),
            push_view: false,
            design_view: false,
            designs: None,
            design_asked: false,
            pending_binding: None,
            push_case: 0,
            push_picture: None,
            push_picture_size: (0, 0),
            picture_asked: None,
            center_from_file: init.center_from_file,
            pushes: None,
            generation: 0,
            physics: init.physics,
            trial: init.trial.map(|seed| Trial {
                seed,
                index: None,
                shown: None,
                error: None,
            }),
            part: init.part,
            pf,
            part_ok: init.part_error.is_none(),
            part_path: init.part_path,
            part_text: init.part_text,
            opts: init.opts,
            plan_path: init
                .plan_path
                .or_else(|| init.saved.as_ref().map(|s| s.0.clone())),
            saved: init.saved.map(|(path, file)| Saved { path, file }),
            exploring: false,
            shown: None,
            planning: false,
            progress: None,
            step: 0,
            phase: 1.0,
            playing: false,
            speed: 1.0,
            overlay: Overlay::None,
            focus: Focus::Timeline,
            selected: None,
            state_scroll: 0,
            goto: String::new(),
            breakpoints: Breakpoints::default(),
            quit: false,
            size: (120, 40),
            error: None,
            status: None,
            status_ttl: 0.0,
            log: Vec::new(),
            last_reload: None,
            reloads: 0,
            palette: init.palette,
        };
        app.radius_samples = app.sample_radius();
        if let Some(why) = waiting {
            app.complain(why, None);
            if !app.part_ok {
                return Ok((app, vec![]));
            }
        }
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

    /// Say something in the footer (and the log).
    fn say(&mut self, text: impl Into<String>) {
        let text = text.into();
        self.log.push(LogEntry {
            at: None,
            text: text.clone(),
            error: false,
        });
        self.status = Some((text, false));
        self.status_ttl = MESSAGE_SECONDS;
    }

    /// Report an operation that failed in the footer (and the log).
    fn warn(&mut self, text: impl Into<String>) {
        let text = text.into();
        self.log.push(LogEntry {
            at: None,
            text: text.clone(),
            error: true,
        });
        self.status = Some((text, true));
        self.status_ttl = MESSAGE_SECONDS;
    }

    /// Raise the error banner (a condition that lasts until it is fixed),
    /// and log it.
    fn complain(&mut self, text: impl Into<String>, at: Option<String>) {
        let text = text.into();
        if self.error.as_deref() != Some(text.as_str()) {
            self.log.push(LogEntry {
                at,
                text: text.clone(),
                error: true,
            });
        }
        self.error = Some(text);
    }

    /// The layout for the current size.
    pub fn areas(&self) -> Option<Areas> {
        Areas::new(self.size.0, self.size.1, self)
    }

    /// The timeline's steps (none before the first plan).
    pub fn steps(&self) -> &[Step] {
        self.shown.as_ref().map_or(&[], |s| &s.steps)
    }

    /// Debugging the saved plan (not an exploration beside it).
    pub fn debugging(&self) -> bool {
        self.saved.is_some() && !self.exploring
    }

    /// The mode whose keys the footer hints at.
    pub fn hint_mode(&self) -> Hint {
        if self.planning && self.shown.is_none() {
            Hint::Planning
        } else if self.design_view {
            Hint::DesignView
        } else if self.push_view {
            Hint::PushView
        } else if self.debugging() {
            Hint::Debug
        } else if self.exploring {
            Hint::Explore
        } else {
            Hint::Plan
        }
    }

    /// Whether the runner should send ticks: while playing, while a footer
    /// message waits to expire.
    pub fn wants_ticks(&self) -> bool {
        self.playing || self.status.is_some()
    }

    /// The design view's search, when the view is on and its designs are
    /// neither here nor asked for.
    fn design_job(&mut self) -> Vec<Effect> {
        if !self.design_view || self.designs.is_some() || self.design_asked || !self.part_ok {
            return vec![];
        }
        self.design_asked = true;
        vec![Effect::Spawn(Job::Design(Box::new(
            super::jobs::DesignJob {
                generation: self.generation,
                part: self.part.clone(),
                pf: self.pf.clone(),
                opts: self.opts.clone(),
            },
        )))]
    }

    /// Ask for a new plan of the part on screen: a new generation, and a
    /// planning job (the current plan stays on screen until it answers).
    fn replan(&mut self) -> Vec<Effect> {
        // Nothing to plan without a part, nor to replay while the plan
        // file given cannot be read.
        if !self.part_ok || (self.plan_path.is_some() && self.saved.is_none()) {
            return vec![];
        }
        self.generation += 1;
        self.planning = true;
        self.progress = Some(0);
        self.pushes = None;
        self.push_picture = None;
        self.picture_asked = None;
        // The designs are for the part and options of the old plan.
        self.designs = None;
        self.design_asked = false;
        let digest = self
            .part_text
            .as_ref()
            .map_or_else(String::new, |t| sha256_hex(t.as_bytes()));
        let saved = if self.debugging() {
            self.saved
                .as_ref()
                .map(|s| (s.path.clone(), s.file.clone()))
        } else {
            None
        };
        vec![
            Effect::Cancel(JobKind::Analysis),
            Effect::Cancel(JobKind::Picture),
            Effect::Spawn(Job::Plan(Box::new(PlanJob {
                generation: self.generation,
                part: self.part.clone(),
                pf: self.pf.clone(),
                opts: self.opts.clone(),
                saved,
                part_sha256: digest,
            }))),
        ]
    }

    /// The plan on screen arrived: keep the cursor on the same step (or at
    /// the end if it was there), ask for its stable-push analysis.
    fn on_planned(&mut self, shown: Shown) -> Vec<Effect> {
        let keep = self.steps().get(self.step).copied();
        let at_end = self.shown.is_some() && self.step + 1 >= self.steps().len();
        let last = shown.steps.len().saturating_sub(1);
        self.step = if at_end {
            last
        } else {
            keep.and_then(|k| shown.steps.iter().position(|s| *s == k))
                .unwrap_or(0)
        }
        .min(last);
        self.phase = 1.0;
        self.planning = false;
        self.progress = None;
        self.picture_asked = None;
        if self.selected.is_some_and(|r| r >= shown.runs.len()) {
            self.selected = None;
        }
        // The footer says why a plan failed; the plan after it takes that
        // back (the log keeps it).
        let said = self
            .shown
            .as_ref()
            .and_then(|s| s.failure.as_deref())
            .map(failure_text);
        if let Some(reason) = &shown.failure {
            self.say(failure_text(reason));
        } else if said.is_some() && self.status.as_ref().map(|(t, _)| t) == said.as_ref() {
            self.status = None;
        }
        let stages: Vec<PushStage> = PushStage::of_trace(&self.pf, &shown.trace);
        self.shown = Some(shown);
        if let Some(b) = self.pending_binding.take() {
            self.show_binding(b);
        }
        // A trial on screen is run again on the new plan, and the design
        // view's search for the new part or options.
        let mut fx = self.trial_job();
        fx.extend(self.design_job());
        // A plan without pushes has no stable-push report (as in `plan`).
        if stages.iter().all(|s| s.final_tilt) {
            return fx;
        }
        fx.push(Effect::Spawn(Job::Analysis(Box::new(AnalysisJob {
            generation: self.generation,
            part: self.part.clone(),
            pf: self.pf.clone(),
            stages,
            machine: self.opts.machine.clone(),
        }))));
        fx
    }

    /// The job that runs the trial on screen for the plan on screen.
    fn trial_job(&mut self) -> Vec<Effect> {
        let (Some(t), Some(shown)) = (&mut self.trial, &self.shown) else {
            return vec![];
        };
        if shown.failure.is_some() {
            t.shown = None;
            t.error = Some("no plan to run a trial of".into());
            return vec![];
        }
        t.shown = None;
        t.error = None;
        vec![Effect::Spawn(Job::Trial(Box::new(TrialJob {
            generation: self.generation,
            part: self.part.clone(),
            pf: self.pf.clone(),
            program: shown.sim.clone(),
            machine: shown.opts.machine.clone(),
            physics: self.physics,
            seed: t.seed,
        })))]
    }

    /// `t`: show a physics trial (the `--trial` seed, else the first trial
    /// of `simulate --seed 1`), or hide it; `T`: the next trial.
    fn toggle_trial(&mut self, next: bool) -> Vec<Effect> {
        let index = match (&self.trial, next) {
            (Some(_), false) => {
                self.trial = None;
                self.say("physics trial hidden (t shows it again)");
                return vec![];
            }
            (Some(t), true) => t.index.map_or(0, |i| i + 1),
            (None, _) => 0,
        };
        let seed = crate::sim::trials::trial_seed(1, index);
        self.trial = Some(Trial {
            seed,
            index: Some(index),
            shown: None,
            error: None,
        });
        self.say(format!(
            "physics trial {} (seed {seed}): simulating…",
            index + 1
        ));
        self.trial_job()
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

    /// Whether the stable-push view waits for its picture.
    pub fn picture_pending(&self) -> bool {
        self.picture_asked.is_some()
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
                tilt: st.command.tilt.fence_angle(st.command.tilt_angle),
                final_tilt: false,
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
        self.state_scroll = 0;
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
                let last = if self.part_ok {
                    "; showing the last good part"
                } else {
                    ""
                };
                self.complain(format!("error: waiting for {name} ({why}){last}"), None);
            }
            Msg::PlanText { text, at } => return self.on_plan_text(text, at),
            Msg::PlanMissing { why } => {
                let name = self
                    .saved
                    .as_ref()
                    .map_or("the plan".into(), |p| p.path.display().to_string());
                self.complain(
                    format!("error: waiting for {name} ({why}); showing the last good plan"),
                    None,
                );
            }
            Msg::Saved(Ok(s)) => self.say(s),
            Msg::Saved(Err(e)) => self.warn(format!("error: {e}")),
            Msg::SaveExists { path, free, text } => {
                self.overlay = Overlay::SaveAsk { path, free, text };
            }
            Msg::Job(done) => return self.on_job(done),
            Msg::Progress(w) => {
                if self.planning {
                    self.progress = Some(w);
                }
            }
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
            JobDone::Planned { generation, shown } if generation == self.generation => {
                return self.on_planned(*shown);
            }
            JobDone::Analysis { generation, report } if generation == self.generation => {
                self.pushes = Some(*report);
            }
            JobDone::Design {
                generation,
                designs,
            } if generation == self.generation => {
                self.design_asked = false;
                self.designs = Some(*designs);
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
            JobDone::Trial {
                generation,
                seed,
                trial,
            } if generation == self.generation => {
                let Some(t) = self.trial.as_mut().filter(|t| t.seed == seed) else {
                    return vec![];
                };
                match trial {
                    Ok(st) => {
                        let what = match &st.differs {
                            Some(d) => format!(
                                "physics trial (seed {seed}): parts from the plan at step {}: {}",
                                d.step + 1,
                                d.what
                            ),
                            None => format!(
                                "physics trial (seed {seed}): follows the plan to the end{}",
                                match st.physical.final_deg {
                                    Some(f) => format!(" ({f:.1}°)"),
                                    None => String::new(),
                                }
                            ),
                        };
                        t.shown = Some(*st);
                        t.error = None;
                        self.say(what);
                    }
                    Err(e) => {
                        t.error = Some(e.clone());
                        self.warn(format!("error: {e}"));
                    }
                }
            }
            JobDone::Cancelled(JobKind::Picture) => self.picture_asked = None,
            _ => {}
        }
        vec![]
    }

    fn on_key(&mut self, k: KeyEvent) -> Vec<Effect> {
        // q and Ctrl-C quit from anywhere, at any time.
        if matches!(k.code, KeyCode::Char('q'))
            && k.modifiers == KeyModifiers::NONE
            && !matches!(self.overlay, Overlay::SaveAsk { .. })
            || (k.code == KeyCode::Char('c') && k.modifiers == KeyModifiers::CONTROL)
        {
            self.quit = true;
            return vec![];
        }
        match self.overlay.clone() {
            Overlay::None => {}
            Overlay::Help(s) => {
                self.overlay = match scroll_key(k.code, s) {
                    Some(s) => Overlay::Help(s),
                    None if matches!(k.code, KeyCode::Esc | KeyCode::Char('?') | KeyCode::F(1)) => {
                        Overlay::None
                    }
                    None => Overlay::Help(s),
                };
                return vec![];
            }
            Overlay::Log(s) => {
                self.overlay = match scroll_key(k.code, s) {
                    Some(s) => Overlay::Log(s),
                    None if matches!(k.code, KeyCode::Esc | KeyCode::Char('L')) => Overlay::None,
                    None => Overlay::Log(s),
                };
                return vec![];
            }
            Overlay::Breakpoints(c) => {
                self.on_breakpoint_key(k.code, c);
                return vec![];
            }
            Overlay::SaveAsk { path, free, text } => {
                return match k.code {
                    KeyCode::Char('y') => {
                        self.overlay = Overlay::None;
                        vec![Effect::Save {
                            path,
                            text,
                            replace: true,
                        }]
                    }
                    KeyCode::Char('n') => {
                        self.overlay = Overlay::None;
                        vec![Effect::Save {
                            path: free,
                            text,
                            replace: false,
                        }]
                    }
                    KeyCode::Esc | KeyCode::Char('q') => {
                        self.overlay = Overlay::None;
                        self.say("not saved");
                        vec![]
                    }
                    _ => vec![],
                };
            }
        }
        let Some(action) = action_for(&k) else {
            return vec![];
        };
        if !matches!(action, Action::Digit(_) | Action::Jump) {
            self.goto.clear();
        }
        let stop = |a: &mut App| a.playing = false;
        match action {
            Action::Next => {
                stop(self);
                self.go(self.step + 1);
            }
            Action::Prev => {
                stop(self);
                self.go(self.step.saturating_sub(1));
            }
            Action::Down | Action::Up => {
                let down = action == Action::Down;
                match self.focus {
                    Focus::Timeline => {
                        stop(self);
                        let to = if down {
                            self.step + 1
                        } else {
                            self.step.saturating_sub(1)
                        };
                        self.go(to);
                    }
                    Focus::State => self.cycle_selection(down),
                }
            }
            Action::PageDown | Action::PageUp => {
                let rows = self
                    .areas()
                    .map_or(10, |a| a.timeline_inner.height.max(1) as usize);
                match self.focus {
                    Focus::Timeline => {
                        stop(self);
                        let to = if action == Action::PageDown {
                            self.step + rows
                        } else {
                            self.step.saturating_sub(rows)
                        };
                        self.go(to);
                    }
                    Focus::State => {
                        self.state_scroll = if action == Action::PageDown {
                            self.state_scroll.saturating_add(rows as u16)
                        } else {
                            self.state_scroll.saturating_sub(rows as u16)
                        };
                    }
                }
            }
            Action::First => {
                stop(self);
                self.go(0);
            }
            Action::Last => {
                stop(self);
                self.go(usize::MAX);
            }
            Action::Digit(d) => {
                if self.goto.len() < 6 {
                    self.goto.push(char::from(b'0' + d));
                }
            }
            Action::Jump => {
                let typed = std::mem::take(&mut self.goto);
                if let Ok(n) = typed.parse::<usize>() {
                    let total = self.steps().len();
                    if n >= 1 && n <= total {
                        stop(self);
                        self.go(n - 1);
                    } else {
                        self.warn(format!("no step {n}: the plan has steps 1 to {total}"));
                    }
                }
            }
            Action::Focus => {
                self.focus = match self.focus {
                    Focus::Timeline => Focus::State,
                    Focus::State => Focus::Timeline,
                };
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
            Action::Slower | Action::Faster => {
                self.speed = if action == Action::Faster {
                    (self.speed * 2.0).min(8.0)
                } else {
                    (self.speed / 2.0).max(0.125)
                };
                let s = self.speed;
                self.say(format!("play speed {s}×"));
            }
            Action::ScrubBack | Action::ScrubOn => {
                stop(self);
                let d = if action == Action::ScrubOn { 0.1 } else { -0.1 };
                self.phase = ((self.phase + d) * 10.0).round() / 10.0;
                self.phase = self.phase.clamp(0.0, 1.0);
            }
            Action::RunToBreak => self.run_to_break(),
            Action::NextWarning | Action::PrevWarning => {
                let next = action == Action::NextWarning;
                let n = self.steps().len();
                let found = if next {
                    (self.step + 1..n).find(|&i| self.marked(i))
                } else {
                    (0..self.step).rev().find(|&i| self.marked(i))
                };
                match found {
                    Some(i) => {
                        stop(self);
                        self.go(i);
                    }
                    None => self.say(if next {
                        "no warning after this step"
                    } else {
                        "no warning before this step"
                    }),
                }
            }
            Action::Breakpoints => self.overlay = Overlay::Breakpoints(0),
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
                self.explore_if_debugging();
                return self.replan();
            }
            Action::WiderMin | Action::NarrowerMin => {
                let d = if action == Action::WiderMin {
                    1.0
                } else {
                    -1.0
                };
                self.opts.min_range_deg = (self.opts.min_range_deg.round() + d).clamp(0.0, 90.0);
                self.explore_if_debugging();
                return self.replan();
            }
            Action::Replan => return self.replan(),
            Action::Explore => {
                let Some(saved) = &self.saved else {
                    self.say("e explores beside a saved plan: open one with --plan PLAN");
                    return vec![];
                };
                let path = saved.path.display().to_string();
                let opts = saved.file.options.clone();
                self.exploring = !self.exploring;
                if self.exploring {
                    self.say(format!(
                        "exploring beside {path} (p P + - change the options; e: back to it)"
                    ));
                } else {
                    self.opts = opts;
                    self.say(format!("back to the saved plan {path}"));
                }
                return self.replan();
            }
            Action::Save => return self.save(),
            Action::Log => self.overlay = Overlay::Log(0),
            Action::DesignView => {
                self.design_view = !self.design_view;
                return self.design_job();
            }
            Action::UseDesign => return self.use_design(),
            Action::PushView => {
                self.design_view = false;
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
            Action::Trial => return self.toggle_trial(false),
            Action::NextTrial => return self.toggle_trial(true),
            Action::Help => self.overlay = Overlay::Help(0),
            Action::Escape => return self.escape(),
            Action::Quit => self.quit = true,
        }
        vec![]
    }

    /// Esc: the first of stop planning, close the push view, drop the
    /// typed step number, stop following an orientation.
    fn escape(&mut self) -> Vec<Effect> {
        if self.planning {
            self.planning = false;
            self.progress = None;
            // Answers of the cancelled plan are dropped.
            self.generation += 1;
            self.say(if self.shown.is_some() {
                "planning cancelled: the plan on screen is the previous one (r plans again)"
            } else {
                "planning cancelled (r plans again)"
            });
            return vec![Effect::Cancel(JobKind::Plan)];
        }
        if self.design_view {
            self.design_view = false;
        } else if self.push_view {
            self.push_view = false;
            self.push_picture = None;
        } else if !self.goto.is_empty() {
            self.goto.clear();
        } else {
            self.selected = None;
        }
        vec![]
    }

    /// `u`: the design view's fastest design becomes the options (its
    /// machine and tilt cap), the part is planned on it, and the
    /// stable-push view opens on what binds its belt once the plan is in.
    fn use_design(&mut self) -> Vec<Effect> {
        let best = self
            .designs
            .as_ref()
            .and_then(|d| crate::design::fastest(&d.front).cloned());
        let Some(best) = best else {
            self.say(if !self.design_view {
                "u uses the design view's fastest design: open the view with D"
            } else if self.designs.is_none() {
                "u: the design search has not answered yet"
            } else {
                "u: no design feeds the part, nothing to use"
            });
            return vec![];
        };
        self.explore_if_debugging();
        self.opts.machine = best.machine.clone();
        self.opts.tilt_cap_deg = best.params.tilt_cap_deg;
        self.design_view = false;
        self.push_view = true;
        self.push_case = 0;
        self.push_picture = None;
        self.pending_binding = best.limited_by.map(|(_, b)| b);
        let what = match best.limited_by {
            Some((_, b)) if b.final_tilt => {
                "the final tilt's return, which sets its belt".to_string()
            }
            Some((_, b)) => format!(
                "stage {}'s {} from {:.1}°, which sets its belt",
                b.stage,
                b.motion.as_str(),
                b.orientation_deg
            ),
            None => "the first push (the reach or the cap sets its belt)".to_string(),
        };
        self.say(format!(
            "using the design: fence {:.0} mm, {}, pushes {}°/s, tilt cap {}°, belt {:.2} mm/s ({:.2} parts/min); the stable-push view shows {what}",
            best.params.fence_length,
            crate::out::export::pivot_long(best.params.pivot),
            best.params.push_speed_deg,
            best.params.tilt_cap_deg,
            best.machine.belt_speed,
            best.parts_per_minute
        ));
        self.replan()
    }

    /// Put the cursor on the push (or the final tilt) of binding `b` and
    /// the stable-push view on its orientation.
    fn show_binding(&mut self, b: crate::stability::Binding) {
        let want = |st: &Step| {
            if b.final_tilt {
                st.kind == StepKind::FinalTilt
            } else {
                st.kind == StepKind::Push && st.stage == Some(b.stage - 1)
            }
        };
        let Some(at) = self.steps().iter().position(want) else {
            return;
        };
        self.go(at);
        if let Some(k) = self.push_view_stage() {
            let pf = &self.pf;
            self.push_case = self
                .push_view_members(k)
                .iter()
                .position(|&j| {
                    (crate::angle::out_deg(pf.stable[j].angle) - b.orientation_deg).abs() < 1e-6
                })
                .unwrap_or(0);
        }
    }

    fn explore_if_debugging(&mut self) {
        if self.debugging() {
            self.exploring = true;
            let path = self
                .saved
                .as_ref()
                .map_or(String::new(), |s| s.path.display().to_string());
            self.say(format!(
                "options changed: exploring beside {path} (e: back to the saved plan)"
            ));
        }
    }

    /// Follow the next (or previous) run in the state panel.
    fn cycle_selection(&mut self, down: bool) {
        let n = self.shown.as_ref().map_or(0, |s| s.runs.len());
        if n == 0 {
            return;
        }
        self.selected = match (self.selected, down) {
            (None, true) => Some(0),
            (None, false) => Some(n - 1),
            (Some(i), true) => (i + 1 < n).then_some(i + 1),
            (Some(i), false) => i.checked_sub(1),
        };
    }

    fn on_breakpoint_key(&mut self, code: KeyCode, cursor: usize) {
        let b = &mut self.breakpoints;
        let mut cursor = cursor;
        match code {
            KeyCode::Esc | KeyCode::Char('b') => {
                self.overlay = Overlay::None;
                return;
            }
            KeyCode::Down | KeyCode::Char('j') => cursor = (cursor + 1) % Breakpoints::ROWS,
            KeyCode::Up | KeyCode::Char('k') => {
                cursor = (cursor + Breakpoints::ROWS - 1) % Breakpoints::ROWS
            }
            KeyCode::Char(' ') | KeyCode::Enter => match cursor {
                0 => b.no_shrink = !b.no_shrink,
                1 => b.unstable_push = !b.unstable_push,
                2 => b.tilt_margin = b.tilt_margin.xor(Some(5.0)),
                _ => b.narrow_range = b.narrow_range.xor(Some(10.0)),
            },
            KeyCode::Char('+') | KeyCode::Char('=') | KeyCode::Char('-') => {
                let d = if code == KeyCode::Char('-') {
                    -1.0
                } else {
                    1.0
                };
                let bump = |v: &mut Option<f64>, start: f64| {
                    *v = Some((v.unwrap_or(start) + d).clamp(0.0, 90.0));
                };
                match cursor {
                    2 => bump(&mut b.tilt_margin, 5.0),
                    3 => bump(&mut b.narrow_range, 10.0),
                    _ => {}
                }
            }
            _ => {}
        }
        self.overlay = Overlay::Breakpoints(cursor);
    }

    /// Whether step `i` is marked in the timeline (a warning or the break).
    pub fn marked(&self, i: usize) -> bool {
        super::widgets::timeline::mark_of(self, i) != super::widgets::timeline::Mark::None
    }

    /// The breakpoint that step `i` hits, in words.
    pub fn breakpoint_at(&self, i: usize) -> Option<String> {
        let shown = self.shown.as_ref()?;
        let st = *shown.steps.get(i)?;
        let stage = st.stage.and_then(|k| shown.trace.stages.get(k));
        let b = &self.breakpoints;
        let n = st.stage.map_or(0, |k| k + 1);
        // The stage's stable-push report, once it has come.
        let report = st
            .stage
            .and_then(|k| self.pushes.as_ref()?.stages.get(k))
            .filter(|_| b.unstable_push);
        match (st.kind, stage) {
            (StepKind::Catch, Some(s)) if b.no_shrink && s.after.len() >= s.before.len() => Some(
                format!("stage {n}: the catch leaves {} orientations", s.after.len()),
            ),
            (StepKind::Push, Some(_)) if report.is_some_and(|r| !r.push_stable) => {
                Some(format!("stage {n}: the push is not stable"))
            }
            (StepKind::Tilt, Some(_)) if report.is_some_and(|r| !r.return_stable) => Some(format!(
                "stage {n}: the fence's return from the tilt is not stable"
            )),
            (StepKind::Tilt, Some(s)) => {
                let m = b.tilt_margin?;
                let least = s
                    .orientations
                    .iter()
                    .map(|o| o.tilt_limit - s.command.tilt_angle)
                    .fold(f64::INFINITY, f64::min);
                (deg(least) < m).then(|| {
                    format!(
                        "stage {n}: the tilt is {:.2}° from an edge's limit",
                        deg(least)
                    )
                })
            }
            (StepKind::Push, Some(s)) => {
                let m = b.narrow_range?;
                let w = deg(s.range.1 - s.range.0);
                (w < m).then(|| format!("stage {n}: the push's range is {w:.2}° wide"))
            }
            _ => None,
        }
    }

    /// `c`: the step where the plan breaks, else the next breakpoint.
    fn run_to_break(&mut self) {
        let n = self.steps().len();
        let brk = self
            .shown
            .as_ref()
            .and_then(Shown::break_step)
            .filter(|&b| b > self.step || (b == self.step && self.phase < 1.0));
        let bp = (self.step + 1..n).find(|&i| self.breakpoint_at(i).is_some());
        // A physics trial on screen stops where it parts from the plan.
        let differs = self
            .trial
            .as_ref()
            .and_then(|t| t.shown.as_ref()?.differs.clone())
            .filter(|d| d.step > self.step);
        let to = [brk, bp, differs.as_ref().map(|d| d.step)]
            .into_iter()
            .flatten()
            .min();
        self.playing = false;
        match to {
            Some(i) => {
                self.go(i);
                if let Some(d) = differs.filter(|d| d.step == i) {
                    self.say(format!(
                        "the physics trial parts from the plan here: {}",
                        d.what
                    ));
                } else if Some(i) == brk {
                    if let Some(b) = self.shown.as_ref().and_then(|s| s.trace.verdict.broken()) {
                        let text = format!("breaks here: {b}");
                        self.say(text);
                    }
                } else if let Some(w) = self.breakpoint_at(i) {
                    self.say(format!("breakpoint: {w}"));
                }
            }
            None => self.say("no break or breakpoint ahead"),
        }
    }

    fn on_mouse(&mut self, m: MouseEvent) {
        match m.kind {
            MouseEventKind::ScrollDown => self.go(self.step + 1),
            MouseEventKind::ScrollUp => self.go(self.step.saturating_sub(1)),
            MouseEventKind::Down(MouseButton::Left) => {
                let Some(a) = self.areas() else { return };
                let inside = |r: ratatui::layout::Rect| {
                    m.column >= r.x
                        && m.column < r.x + r.width
                        && m.row >= r.y
                        && m.row < r.y + r.height
                };
                let t = a.timeline_inner;
                if inside(t) {
                    let first = super::widgets::timeline::first_visible(
                        self.step,
                        self.steps().len(),
                        t.height as usize,
                    );
                    let idx = first + (m.row - t.y) as usize;
                    if idx < self.steps().len() {
                        self.playing = false;
                        self.focus = Focus::Timeline;
                        self.go(idx);
                    }
                } else if inside(a.state) {
                    // A click on an orientation's line follows a run that
                    // is in that orientation now.
                    self.focus = Focus::State;
                    let row = (m.row - a.state.y) as usize + self.state_scroll as usize;
                    let classes = super::widgets::state::row_classes(self);
                    if let Some(&Some(c)) = classes.get(row.saturating_sub(1))
                        && let Some(shown) = &self.shown
                    {
                        self.selected = (0..shown.runs.len())
                            .find(|&r| self.run_class_at(r, self.step, self.phase) == Some(c));
                    }
                }
            }
            _ => {}
        }
    }

    fn on_tick(&mut self, dt: f64) {
        if self.status.is_some() {
            self.status_ttl -= dt;
            if self.status_ttl <= 0.0 {
                self.status = None;
            }
        }
        if !self.playing {
            return;
        }
        self.phase += dt * self.speed / STEP_SECONDS;
        while self.phase >= 1.0 && self.playing {
            if self.step + 1 < self.steps().len() {
                self.step += 1;
                self.phase -= 1.0;
                if let Some(w) = self.breakpoint_at(self.step) {
                    self.playing = false;
                    self.phase = 1.0;
                    self.say(format!("breakpoint: {w}"));
                }
            } else {
                self.phase = 1.0;
                self.playing = false;
            }
        }
    }

    fn on_part_text(&mut self, text: String, at: String) -> Vec<Effect> {
        if self.part_ok && self.part_text.as_deref() == Some(text.as_str()) && self.error.is_none()
        {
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
        let parsed = match self
            .part_path
            .as_deref()
            .and_then(crate::part::file::drawing_not_part)
        {
            Some(e) => Err(e.one_line()),
            None => parse_part(&path, &text, &stem).map_err(|e| e.one_line()),
        };
        match parsed.and_then(|part| {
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
                self.part_ok = true;
                self.part_text = Some(text);
                self.error = None;
                self.log.push(LogEntry {
                    at: Some(at.clone()),
                    text: format!("reloaded {path}"),
                    error: false,
                });
                self.last_reload = Some(at);
                self.reloads += 1;
                self.radius_samples = self.sample_radius();
                self.replan()
            }
            Err(e) => {
                self.part_text = Some(text);
                self.complain(format!("error: {e}"), Some(at));
                vec![]
            }
        }
    }

    fn on_plan_text(&mut self, text: String, at: String) -> Vec<Effect> {
        let Some(path) = self.plan_path.clone() else {
            return vec![];
        };
        match parse_plan(&path.display().to_string(), &text) {
            Ok(f) if self.saved.as_ref().is_some_and(|s| s.file == f) && self.error.is_none() => {
                vec![]
            }
            Ok(f) => {
                let opts = f.options.clone();
                self.saved = Some(Saved {
                    path: path.clone(),
                    file: f,
                });
                self.error = None;
                self.log.push(LogEntry {
                    at: Some(at.clone()),
                    text: format!("reloaded {}", path.display()),
                    error: false,
                });
                self.last_reload = Some(at);
                if self.exploring {
                    self.say("the saved plan changed (e: back to it)");
                    return vec![];
                }
                self.opts = opts;
                self.replan()
            }
            Err(e) => {
                self.complain(format!("error: {}", e.one_line()), Some(at));
                vec![]
            }
        }
    }

    fn save(&mut self) -> Vec<Effect> {
        let Some(part_path) = self.part_path.clone() else {
            self.warn("the bundled part has no file: open a part file (onejoc PART) to save plans");
            return vec![];
        };
        let Some(plan) = self.shown.as_ref().and_then(|s| s.plan.as_ref()) else {
            self.warn("nothing to save: there is no valid plan on screen");
            return vec![];
        };
        if self.debugging() {
            let path = self
                .saved
                .as_ref()
                .map_or(String::new(), |s| s.path.display().to_string());
            self.warn(format!(
                "this is the saved plan {path}; e explores beside it, s then saves the exploration"
            ));
            return vec![];
        }
        // Beside a saved plan the exploration replaces it (after asking);
        // else the part's plans/ folder.
        let dest = match (&self.saved, self.exploring) {
            (Some(s), true) => s.path.clone(),
            _ => default_plan_path(&part_path),
        };
        let dir = dest
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let rel = crate::plan::file::relative_path(dir, &part_path);
        let bytes = self.part_text.clone().unwrap_or_default();
        let file = PlanFile::from_plan(
            plan,
            &self.pf,
            &self.part.name,
            &rel.to_string_lossy().replace('\\', "/"),
            bytes.as_bytes(),
        );
        match file.to_toml() {
            Ok(text) => vec![Effect::Save {
                path: dest,
                text,
                replace: false,
            }],
            Err(e) => {
                self.warn(format!("error: cannot write the plan: {e}"));
                vec![]
            }
        }
    }

    /// Where run `run` has the part at `phase` of step `step`.
    pub fn run_pose(&self, run: usize, step: usize, phase: f64) -> Option<crate::sim::PartPose> {
        let shown = self.shown.as_ref()?;
        let ps = shown.program().steps.get(step)?;
        let t = ps.start + phase.clamp(0.0, 1.0) * ps.duration();
        let fence = shown.program().fence_at(t).0;
        let track = shown.runs.get(run)?.run.track.as_ref()?;
        track.pose_at(&self.pf, &shown.opts.machine.pivot, t, fence)
    }

    /// The possible orientation (class) run `run` is in, or turning
    /// towards, at `phase` of step `step`.
    pub fn run_class_at(&self, run: usize, step: usize, phase: f64) -> Option<usize> {
        let p = self.run_pose(run, step, phase)?;
        p.toward.map(|j| self.pf.class_of(j))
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

/// A scroll key in an overlay: the new scroll, or `None` for another key.
fn scroll_key(code: KeyCode, s: u16) -> Option<u16> {
    match code {
        KeyCode::Down | KeyCode::Char('j') => Some(s.saturating_add(1)),
        KeyCode::Up | KeyCode::Char('k') => Some(s.saturating_sub(1)),
        KeyCode::PageDown | KeyCode::Char(' ') => Some(s.saturating_add(10)),
        KeyCode::PageUp => Some(s.saturating_sub(10)),
        KeyCode::Home | KeyCode::Char('g') => Some(0),
        _ => None,
    }
}
