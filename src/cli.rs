//! Command-line definitions (clap).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

use onejoc::plan::{PlanOptions, Preset, options::DEFAULT_MAX_STATES};

/// Plan and debug sensorless part orienting with a one-joint fence over a
/// conveyor.
///
/// With no subcommand, opens the dashboard on PART (or on the bundled right
/// triangle).
#[derive(Debug, Parser)]
#[command(name = "onejoc", version, about, long_about = None, args_conflicts_with_subcommands = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    /// Part file to open in the dashboard (default: the bundled right triangle).
    pub part: Option<PathBuf>,
    /// Step through this saved plan (debugger mode) instead of planning.
    #[arg(long, value_name = "PLAN")]
    pub plan: Option<PathBuf>,
    /// Poll the files for changes instead of waiting for events (network
    /// mounts, some containers).
    #[arg(long)]
    pub poll: bool,
    /// Colors for a dark or a light terminal, or none (NO_COLOR also turns
    /// them off).
    #[arg(long, value_enum, default_value_t = onejoc::tui::theme::Palette::Dark)]
    pub theme: onejoc::tui::theme::Palette,
    /// Show this physics trial over the plan's prediction (a seed as
    /// `simulate --model physics --replay` takes it; the `t` key in the
    /// dashboard).
    #[arg(long, value_name = "SEED")]
    pub trial: Option<u64>,
    /// Geometric tolerance of every part loaded, in its units: dips of the
    /// radius function shallower than this are merged, symmetry is found up
    /// to it, and a part round within it has nothing to orient (default: the
    /// part file's `tolerance`, else 0.01 mm; 0: exact).
    #[arg(long, global = true, value_name = "LEN", value_parser = tolerance)]
    pub part_tolerance: Option<f64>,
    #[command(flatten)]
    pub physics: PhysicsArgs,
    #[command(flatten)]
    pub opts: PlanArgs,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Analyze a part: hull, stable and divergent orientations, push function.
    Analyze {
        /// Part file (TOML).
        part: PathBuf,
        /// Print one JSON object instead of the table.
        #[arg(long)]
        json: bool,
    },
    /// Plan the shortest sensorless plan: initial catch, stages of (tilt,
    /// stable push, catch), final tilt.
    Plan {
        /// Part file (TOML).
        part: PathBuf,
        #[command(flatten)]
        opts: PlanArgs,
        /// Print one JSON object instead of the step list.
        #[arg(long)]
        json: bool,
        /// Save the plan as a plan file (TOML), e.g. plans/NAME.toml.
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
        /// Write the fence command profile (time, angle, angular velocity,
        /// step) to FILE.csv or FILE.json.
        #[arg(long, value_name = "FILE")]
        trajectory: Option<PathBuf>,
        /// Sample rate of the trajectory, Hz.
        #[arg(long, value_name = "HZ", default_value_t = 50.0)]
        sample_rate: f64,
        /// Also show the best robustness of plans up to K stages longer.
        #[arg(long, value_name = "K")]
        extra_stages: Option<usize>,
        /// Whether the stable-push report runs (`plan`: the plan, its
        /// tolerances, reach and cycle only, as `batch --analysis plan`).
        #[arg(long, value_enum, default_value_t = AnalysisArg::Full)]
        analysis: AnalysisArg,
        /// Replace files that exist (without it, an existing file is an
        /// error and stays as it was).
        #[arg(long)]
        force: bool,
    },
    /// Plan many parts with the same options, in parallel: one row a part
    /// (stages, narrowest range, tolerances, top belt speed, cycle time, or
    /// why not), and a summary of the library.
    ///
    /// A part that fails to load is a row with its error; the run goes on.
    /// Exit status 0 when every part loaded and planned (orientable or
    /// not), 1 when some failed.
    Batch {
        /// Part files (TOML).
        #[arg(required = true)]
        parts: Vec<PathBuf>,
        #[command(flatten)]
        opts: PlanArgs,
        /// Parts planned at once (default: the machine's cores).
        #[arg(long, value_name = "N")]
        jobs: Option<usize>,
        /// Whether the stable-push report runs for each plan.
        #[arg(long, value_enum, default_value_t = AnalysisArg::Full)]
        analysis: AnalysisArg,
        /// Write the rows as CSV to this file (the summary still goes to
        /// the terminal).
        #[arg(long, value_name = "FILE", conflicts_with = "json")]
        csv: Option<PathBuf>,
        /// Print one JSON object: the rows and the summary.
        #[arg(long)]
        json: bool,
        /// Replace the CSV file if it exists.
        #[arg(long)]
        force: bool,
    },
    /// Design the machine: search fence lengths, pivots and push speeds for
    /// the designs that feed every given part (each its own plan, every
    /// push and tilt return stable for every pressure distribution) at the
    /// fastest belt that allows, and print the Pareto front of parts per
    /// minute against fence length. The tilt speed and the planner's
    /// options come from the usual flags.
    Design {
        /// Part files (TOML); one machine serves them all.
        #[arg(required = true)]
        parts: Vec<PathBuf>,
        #[command(flatten)]
        opts: PlanArgs,
        #[command(flatten)]
        design: DesignArgs,
        /// Print one JSON object: the front, and the designs rejected with
        /// why.
        #[arg(long)]
        json: bool,
        /// Save the chosen design's plan, its machine with it (one part: a
        /// plan file; several: a directory, one plan file per part), for
        /// check, simulate and the dashboard.
        #[arg(long, value_name = "PLAN.toml|DIR")]
        out: Option<PathBuf>,
        /// The design to save: its row on the front (1 = the shortest
        /// fence) [default: the most parts per minute].
        #[arg(long, value_name = "N")]
        pick: Option<usize>,
        /// Replace plan files that exist.
        #[arg(long)]
        force: bool,
    },
    /// Run a plan many times from random starts: in the planner's own
    /// (kinematic) model, or with rigid-body physics (--model physics).
    Simulate {
        /// Part file (TOML); optional with --plan.
        part: Option<PathBuf>,
        /// Simulate this saved plan instead of planning.
        #[arg(long, value_name = "PLAN")]
        plan: Option<PathBuf>,
        /// Number of trials.
        #[arg(long, default_value_t = 1000)]
        trials: usize,
        /// Seed (the same seed gives the same trials).
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Standard deviation of the error on every push, degrees.
        #[arg(long, value_name = "SD", default_value_t = 0.0)]
        push_noise_deg: f64,
        /// Standard deviation of the error on every tilt, degrees.
        #[arg(long, value_name = "SD", default_value_t = 0.0)]
        tilt_noise_deg: f64,
        /// Standard deviation of the true center of friction, per axis, mm.
        #[arg(long, value_name = "MM", default_value_t = 0.0)]
        center_noise: f64,
        /// The true center uniformly anywhere within this radius (mm).
        #[arg(long, value_name = "MM", default_value_t = 0.0)]
        center_disk: f64,
        /// Replay the one trial with this seed (from a report) and print its events.
        #[arg(long, value_name = "SEED")]
        replay: Option<u64>,
        /// The model: kinematic (the planner's own, fast) or physics (rigid
        /// bodies, friction, the fence program driving the fence).
        #[arg(long, value_enum, default_value_t = ModelArg::Kinematic)]
        model: ModelArg,
        /// Kinematic model: fail a push that is not guaranteed stable for
        /// every pressure distribution (by default it is counted, not
        /// failed).
        #[arg(long)]
        strict_push: bool,
        /// Do not check the pushes at all (faster; nothing is counted).
        #[arg(long, hide = true)]
        no_push_check: bool,
        #[command(flatten)]
        physics: PhysicsArgs,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        opts: PlanArgs,
    },
    /// Reproduce the paper's experiments (Section 5): its two parts, the
    /// plans the planner finds for them at the paper's settings, trials from
    /// different starts along the fence in the physics, for fence friction
    /// 0, 0.1, 0.2 and 0.3, beside the paper's 20/20 and 16/20.
    Experiment {
        /// Trials per part and fence friction (the paper ran 20).
        #[arg(long, default_value_t = 20)]
        trials: usize,
        /// Seed (the same seed gives the same trials).
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Fence friction coefficients to run, comma-separated.
        #[arg(long, value_name = "MU,...", value_delimiter = ',', default_values_t = vec![0.0, 0.1, 0.2, 0.3])]
        fence_friction: Vec<f64>,
        /// Belt friction coefficient.
        #[arg(long, value_name = "MU", default_value_t = onejoc::sim::physics::DEFAULT_BELT_FRICTION)]
        belt_friction: f64,
        /// How the part presses on the belt.
        #[arg(long, value_enum, default_value_t = onejoc::sim::physics::Pressure::Uniform)]
        pressure: onejoc::sim::physics::Pressure,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Print the frame the dashboard would show at a step, as plain text.
    Render {
        /// Part file (TOML); optional with --plan (the plan names its part).
        part: Option<PathBuf>,
        /// Step number as the timeline shows it (1 = initial catch).
        #[arg(long, default_value_t = 1)]
        step: usize,
        /// Frame size COLSxROWS.
        #[arg(long, default_value = "120x40", value_parser = parse_size)]
        size: (u16, u16),
        /// Progress through the step's motion, 0 (start) to 1 (at rest).
        #[arg(long, default_value_t = 1.0)]
        phase: f64,
        /// Step through this saved plan instead of planning.
        #[arg(long, value_name = "PLAN")]
        plan: Option<PathBuf>,
        /// Show the stable-push view (the `v` key) for the step's stage,
        /// with this possible orientation (1 = the first; the `o` key).
        #[arg(long, value_name = "N", num_args = 0..=1, default_missing_value = "1")]
        push_view: Option<usize>,
        /// Show this physics trial over the plan's prediction (the `t` key).
        #[arg(long, value_name = "SEED")]
        trial: Option<u64>,
        #[command(flatten)]
        physics: PhysicsArgs,
        #[command(flatten)]
        opts: PlanArgs,
    },
    /// Write pictures for reports: the part, radius and push functions, the
    /// compact diagram and the plan storyboard (SVG); with --design, the
    /// design search's front and the chosen design's binding push.
    Export {
        /// Part file (TOML); optional with --plan. With --design, one or
        /// more parts (one machine serves them all).
        parts: Vec<PathBuf>,
        /// Draw this saved plan's storyboard instead of planning.
        #[arg(long, value_name = "PLAN")]
        plan: Option<PathBuf>,
        /// Folder to write the pictures to.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Picture format: svg, or png (rendered from the SVG at twice its size).
        #[arg(long, default_value = "svg")]
        format: String,
        /// Replace files that exist (without it, an existing file is an
        /// error and stays as it was).
        #[arg(long)]
        force: bool,
        /// Draw the machine design search (as `onejoc design` runs it):
        /// design_front.svg, parts a minute against fence length, and
        /// design_push.svg, the stable-push view of the push or tilt
        /// return that sets the chosen design's belt.
        #[arg(long, conflicts_with = "plan")]
        design: bool,
        /// With --design: the design to draw, its row on the front (1 =
        /// the shortest fence) [default: the most parts per minute].
        #[arg(long, value_name = "N", requires = "design")]
        pick: Option<usize>,
        #[command(flatten, next_help_heading = "Design search (with --design)")]
        search: DesignArgs,
        #[command(flatten)]
        opts: PlanArgs,
    },
    /// Import a part from a CAD drawing (SVG or DXF).
    ///
    /// Lines and curves are joined into closed outlines; a closed outline
    /// inside another is a hole. When the drawing holds several separate
    /// outlines and none is clearly the part, the import lists them and
    /// asks for one (--pick N, or --layer/--id to narrow the drawing).
    Import {
        /// The drawing: .svg or .dxf.
        file: PathBuf,
        /// List the drawing's outlines (number, size, holes, source) and stop.
        #[arg(long)]
        list: bool,
        /// Take outline N of the list (1 is the largest).
        #[arg(long, value_name = "N")]
        pick: Option<usize>,
        /// Keep only geometry on this layer (DXF layer; SVG group id or
        /// Inkscape layer label).
        #[arg(long, value_name = "NAME")]
        layer: Option<String>,
        /// Keep only geometry with this id (SVG element or group id; DXF
        /// entity handle).
        #[arg(long, value_name = "ID")]
        id: Option<String>,
        /// The drawing's unit, over what it says or what is assumed: mm, cm,
        /// m, in, ft, pt, px (for SVG: the unit of one user unit).
        #[arg(long, value_name = "UNIT")]
        units: Option<String>,
        /// Pixels per inch of an SVG that gives no absolute size (default
        /// 96, CSS; Illustrator writes 72).
        #[arg(long, value_name = "N")]
        dpi: Option<f64>,
        /// Multiply every coordinate (after units) by this.
        #[arg(long, default_value_t = 1.0)]
        scale: f64,
        /// Largest deviation of flattened curves from the true curve, and
        /// the distance within which ends join and points snap, mm.
        #[arg(long, value_name = "MM", default_value_t = 0.05)]
        tolerance: f64,
        /// Write the part file here (default: print it).
        #[arg(short = 'o', long = "out", value_name = "PART.toml")]
        out: Option<PathBuf>,
        /// Replace files that exist (without it, an existing file is an
        /// error and stays as it was).
        #[arg(long)]
        force: bool,
    },
    /// Re-execute a saved plan against the current part file.
    ///
    /// Exit status 0: still valid; 3: no longer orients the part; 1: bad input.
    Check {
        /// Plan file (TOML).
        plan: PathBuf,
        /// Check against this part file instead of the one the plan names.
        #[arg(long)]
        part: Option<PathBuf>,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
}

/// The design search's grid and belt (`design`, and `export --design`).
#[derive(Debug, Clone, PartialEq, Args)]
pub struct DesignArgs {
    /// The longest fence to consider, mm [default: 16 times the
    /// largest part radius].
    #[arg(long, value_name = "MM")]
    pub fence_max: Option<f64>,
    /// How many fence lengths to try (geometric steps from 2.5 part
    /// radii to --fence-max).
    #[arg(long, value_name = "N", default_value_t = onejoc::design::FENCES)]
    pub fences: usize,
    /// Which pivots to try: a fixed joint, rolling pivots of a quarter
    /// and half the largest part radius, or both kinds.
    #[arg(long, value_enum, default_value_t = PivotChoice::Both)]
    pub pivot: PivotChoice,
    /// The fastest push to consider, °/s (the search tries it and half
    /// of it).
    #[arg(long, value_name = "DEG_S", default_value_t = onejoc::design::PUSH_SPEED_MAX)]
    pub push_speed_max: f64,
    /// The fastest belt to consider, mm/s.
    #[arg(long, value_name = "MM_S", default_value_t = onejoc::design::BELT_MAX)]
    pub belt_max: f64,
    /// The tilt caps to try, degrees, comma-separated (each plan tilts by
    /// the least tilt limit of its orientations, capped) [default:
    /// 30,45,60, or --tilt-cap's value when it is given].
    #[arg(long, value_name = "DEG,...", value_delimiter = ',')]
    pub tilt_caps: Option<Vec<f64>>,
    /// Run the belt this much below the top speed every push and tilt
    /// return is stable at, percent (the plans are planned and checked
    /// again at the slower belt).
    #[arg(long, value_name = "PCT", default_value_t = 0.0)]
    pub margin: f64,
}

impl DesignArgs {
    /// Whether every flag is at its default (as clap has them).
    pub fn is_default(&self) -> bool {
        use clap::FromArgMatches;
        let cmd = <Self as Args>::augment_args(clap::Command::new("defaults"));
        cmd.try_get_matches_from(["defaults"])
            .ok()
            .and_then(|m| Self::from_arg_matches(&m).ok())
            .is_some_and(|d| &d == self)
    }
}

/// The pivots `design` tries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PivotChoice {
    /// A fixed joint at the fence's middle.
    Fixed,
    /// Rolling pivots.
    Rolling,
    /// Both.
    Both,
}

/// How much of the analysis `plan` and `batch` run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum AnalysisArg {
    /// The plan and its figures.
    Plan,
    /// The plan and the stable-push report (top belt speed).
    Full,
}

impl From<AnalysisArg> for onejoc::out::plan::Analysis {
    fn from(a: AnalysisArg) -> Self {
        match a {
            AnalysisArg::Plan => Self::Plan,
            AnalysisArg::Full => Self::Full,
        }
    }
}

/// Which planner to run.
/// The simulator's model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ModelArg {
    /// The planner's own model: push function, catch dynamics, slides.
    Kinematic,
    /// Rigid-body physics with belt and fence friction.
    Physics,
}

/// The physics' parameters on the command line.
#[derive(Debug, Clone, Args)]
pub struct PhysicsArgs {
    /// Physics: friction coefficient between the part and the fence and
    /// its stops [default: 0.2, about delrin on plexiglass, the paper's
    /// pair].
    #[arg(long, value_name = "MU")]
    pub fence_friction: Option<f64>,
    /// Physics: friction coefficient between the part and the belt
    /// [default: 0.3].
    #[arg(long, value_name = "MU")]
    pub belt_friction: Option<f64>,
    /// Physics: how the part presses on the belt [default: uniform].
    #[arg(long, value_enum)]
    pub pressure: Option<onejoc::sim::physics::Pressure>,
    /// Physics: scale every time step (0.5 halves them) [default: 1].
    #[arg(long, value_name = "SCALE")]
    pub time_step: Option<f64>,
}

impl PhysicsArgs {
    /// The physics these flags give, checked; `Err` names the flag.
    pub fn physics(&self) -> Result<onejoc::sim::physics::Physics, String> {
        let d = onejoc::sim::physics::Physics::default();
        let p = onejoc::sim::physics::Physics {
            fence_friction: self.fence_friction.unwrap_or(d.fence_friction),
            belt_friction: self.belt_friction.unwrap_or(d.belt_friction),
            pressure: self.pressure.unwrap_or(d.pressure),
            step: self.time_step.unwrap_or(d.step),
        };
        onejoc::sim::physics::check(&p).map(|()| p)
    }

    /// The first physics flag given, if any (for "only with --model physics").
    pub fn given(&self) -> Option<&'static str> {
        [
            (self.fence_friction.is_some(), "--fence-friction"),
            (self.belt_friction.is_some(), "--belt-friction"),
            (self.pressure.is_some(), "--pressure"),
            (self.time_step.is_some(), "--time-step"),
        ]
        .iter()
        .find(|(g, _)| *g)
        .map(|(_, n)| *n)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PlannerArg {
    /// Backchaining for minimum range 0 (polynomial, same length), the
    /// most robust shortest plan under the rule otherwise.
    Auto,
    /// The most robust of the shortest plans under the rule.
    Robust,
    /// Breadth-first search under the paper's rule.
    Bfs,
    /// Goldberg's backchaining (minimum range 0 only).
    Backchain,
}

impl From<PlannerArg> for onejoc::plan::run::Which {
    fn from(p: PlannerArg) -> Self {
        use onejoc::plan::run::Which;
        match p {
            PlannerArg::Auto => Which::Auto,
            PlannerArg::Robust => Which::Robust,
            PlannerArg::Bfs => Which::Bfs,
            PlannerArg::Backchain => Which::Backchain,
        }
    }
}

/// Planner options on the command line.
#[derive(Debug, Clone, Args)]
pub struct PlanArgs {
    /// Allowed push angles LO,HI in degrees (-180 <= LO < HI <= 180).
    #[arg(long, value_name = "LO,HI", value_parser = parse_range, allow_hyphen_values = true, conflicts_with = "preset")]
    pub push_range: Option<[f64; 2]>,
    /// A named push range: full (-180,180), half (-90,90), right [0,180), left (-180,0].
    #[arg(long, value_enum)]
    pub preset: Option<Preset>,
    /// Minimum width of a valid equivalence range, degrees.
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 5.0,
        allow_hyphen_values = true
    )]
    pub min_range: f64,
    /// Largest tilt, degrees.
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 45.0,
        allow_hyphen_values = true
    )]
    pub tilt_cap: f64,
    /// Bound on the states the breadth-first search may visit.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_STATES)]
    pub max_states: usize,
    /// Which planner to run.
    #[arg(long, value_enum, default_value_t = PlannerArg::Auto)]
    pub planner: PlannerArg,
    /// Belt speed, mm/s [default: 20; with --plan, the plan's machine's].
    #[arg(long, value_name = "MM_S")]
    pub belt_speed: Option<f64>,
    /// Push speed of the fence, °/s [default: 30; with --plan, the plan's].
    #[arg(long, value_name = "DEG_S")]
    pub push_speed: Option<f64>,
    /// Tilt speed of the fence, °/s [default: 6; with --plan, the plan's].
    #[arg(long, value_name = "DEG_S")]
    pub tilt_speed: Option<f64>,
    /// Fence length, mm [default: 8 x the part's largest radius; with
    /// --plan, the plan's].
    #[arg(long, value_name = "MM")]
    pub fence_length: Option<f64>,
    /// Roll the fence on a pivot circle of this radius (mm) instead of a
    /// fixed joint [with --plan, the plan's pivot unless given].
    #[arg(long, value_name = "MM")]
    pub rolling_pivot: Option<f64>,
    /// Plan for every center of friction within this radius of the
    /// nominal one (default: the part file's center_uncertainty, else 0).
    #[arg(long, value_name = "R", allow_hyphen_values = true)]
    pub center_radius: Option<f64>,
    /// Plan on orientations alone: take pushes whose release the fence
    /// cannot make (the part lands off the fence, is met by the returning
    /// fence, or ends under it). `check` still reports them.
    #[arg(long)]
    pub ignore_reach: bool,
}

impl PlanArgs {
    /// The options for `part`: its `center_uncertainty` unless the flag
    /// overrides it.
    pub fn options_for(&self, part: &onejoc::part::Part) -> PlanOptions {
        PlanOptions {
            center_radius: self.center_radius.unwrap_or(part.center_uncertainty),
            ..self.options()
        }
    }

    /// The planner options these flags give.
    pub fn options(&self) -> PlanOptions {
        let range = match (&self.push_range, self.preset) {
            (Some(v), _) => *v,
            (_, Some(p)) => {
                let (lo, hi) = p.range_deg();
                [lo, hi]
            }
            _ => [-180.0, 180.0],
        };
        PlanOptions {
            push_range_deg: range,
            min_range_deg: self.min_range,
            tilt_cap_deg: self.tilt_cap,
            max_states: self.max_states.max(1),
            machine: self.machine_over(&onejoc::machine::Machine::default()),
            center_radius: self.center_radius.unwrap_or(0.0),
            fence_reach: !self.ignore_reach,
        }
    }

    /// `base` with the machine flags given on the command line in place of
    /// its own: the machine a saved plan runs on with `--plan`.
    pub fn machine_over(&self, base: &onejoc::machine::Machine) -> onejoc::machine::Machine {
        onejoc::machine::Machine {
            belt_speed: self.belt_speed.unwrap_or(base.belt_speed),
            push_speed_deg: self.push_speed.unwrap_or(base.push_speed_deg),
            tilt_speed_deg: self.tilt_speed.unwrap_or(base.tilt_speed_deg),
            fence_length: self.fence_length.unwrap_or(base.fence_length),
            pivot: match self.rolling_pivot {
                Some(radius) => onejoc::machine::Pivot::Rolling { radius },
                None => base.pivot,
            },
            ..base.clone()
        }
    }

    /// A saved plan's options, with the machine flags given on the command
    /// line in place of its machine's (the planner's flags do not apply:
    /// the plan is made).
    pub fn over_saved(&self, saved: &PlanOptions) -> PlanOptions {
        PlanOptions {
            machine: self.machine_over(&saved.machine),
            ..saved.clone()
        }
    }
}

/// Parse `LO,HI` (degrees).
fn parse_range(s: &str) -> Result<[f64; 2], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    match parts.as_slice() {
        [a, b] => {
            let lo: f64 = a.parse().map_err(|_| format!("{a:?} is not a number"))?;
            let hi: f64 = b.parse().map_err(|_| format!("{b:?} is not a number"))?;
            Ok([lo, hi])
        }
        _ => Err("write the range as LO,HI in degrees, e.g. -90,90".into()),
    }
}

/// Parse `COLSxROWS`.
fn parse_size(s: &str) -> Result<(u16, u16), String> {
    let (a, b) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| "write the size as COLSxROWS, e.g. 120x40".to_string())?;
    let w: u16 = a
        .trim()
        .parse()
        .map_err(|_| format!("{a:?} is not a column count"))?;
    let h: u16 = b
        .trim()
        .parse()
        .map_err(|_| format!("{b:?} is not a row count"))?;
    if w == 0 || h == 0 || w > 1000 || h > 1000 {
        return Err("columns and rows must be from 1 to 1000".into());
    }
    Ok((w, h))
}

fn tolerance(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a length"))?;
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("the tolerance is a length >= 0, not {s}"))
    }
}
