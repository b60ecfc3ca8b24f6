//! The `onejoc` binary: parse the command line, dispatch to the core and
//! the writers, map errors to exit codes (0 success, 1 bad input or
//! failure, 2 usage, 3 a checked plan no longer orients the part).

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Parser;
use miette::{Diagnostic, GraphicalReportHandler, GraphicalTheme};

use onejoc::diag::FileError;
use onejoc::mechanics::PushFunction;
use onejoc::out;
use onejoc::part::{Part, load_part};
use onejoc::plan::check::{CheckStatus, check_plan};
use onejoc::plan::file::{PlanFile, load_plan, relative_path, sha256_hex};
use onejoc::plan::program::FenceProgram;
use onejoc::plan::replay::{Trace, replay_file};
use onejoc::plan::{Plan, PlanOptions, PlanOutcome};
use onejoc::sim::Program;
use onejoc::stability::PushStage;
use onejoc::tui::app::{App, Init, Msg};
use onejoc::tui::theme::Palette;

mod cli;

use cli::{AnalysisArg, Cli, Command, DesignArgs, PivotChoice, PlanArgs, PlannerArg};

/// Write to stderr; a closed stderr is not worth a panic.
fn err_out(s: &str) {
    let mut e = std::io::stderr().lock();
    let _ = e.write_all(s.as_bytes()).and_then(|_| e.flush());
}

/// Write a diagnostic to stderr with the offending line and a caret.
fn print_diagnostic(d: &dyn Diagnostic) {
    let color = std::env::var_os("NO_COLOR").is_none() && std::io::stderr().is_terminal();
    let theme = if color {
        GraphicalTheme::unicode()
    } else {
        GraphicalTheme::unicode_nocolor()
    };
    let mut out = String::new();
    let handler = GraphicalReportHandler::new_themed(theme);
    if handler.render_report(&mut out, d).is_err() {
        out = d.to_string();
    }
    err_out(&format!("{out}\n"));
}

enum Failure {
    File(Box<FileError>),
    Message(String),
}

impl From<FileError> for Failure {
    fn from(e: FileError) -> Self {
        Failure::File(Box::new(e))
    }
}

fn msg(s: impl Into<String>) -> Failure {
    Failure::Message(s.into())
}

/// Print to stdout; a closed pipe (`onejoc ... | head`) is not an error.
fn out(s: &str) -> Result<(), Failure> {
    let mut o = std::io::stdout().lock();
    match o.write_all(s.as_bytes()).and_then(|_| o.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(msg(format!("cannot write output: {e}"))),
    }
}

/// Write a file atomically; an existing one only with `--force`.
fn write_file(path: &Path, bytes: impl AsRef<[u8]>, force: bool) -> Result<(), Failure> {
    onejoc::files::write(path, bytes.as_ref(), force).map_err(|e| msg(e.to_string()))
}

fn push_function(part: &Part, path: &Path) -> Result<PushFunction, Failure> {
    PushFunction::from_part(part).map_err(|e| msg(format!("{}: {e}", path.display())))
}

fn analyze(path: &Path, json: bool) -> Result<(), Failure> {
    let part = load_part(path)?;
    let pf = push_function(&part, path)?;
    let a = out::analyze::analysis(&part, &pf);
    out(&if json {
        out::json(&a)
    } else {
        out::analyze::analysis_text(&a)
    })
}

/// Run the planner the flags ask for.
fn run_planner(
    pf: &PushFunction,
    opts: &PlanOptions,
    which: PlannerArg,
) -> Result<PlanOutcome, Failure> {
    onejoc::plan::run::run(pf, opts, which.into()).map_err(msg)
}

/// The saved plan (if `--plan`), and the part it or `PART` names, analysed,
/// with the part file's digest.
/// A saved plan's part is loaded at the tolerance it was planned at (the
/// command line's `--part-tolerance`, set first, still wins).
fn adopt_tolerance(plan_path: &Path, f: &PlanFile) {
    if let Some(t) = f.part_tolerance {
        onejoc::part::file::override_tolerance_from(
            t,
            &format!("{}: part_tolerance", plan_path.display()),
        );
    }
}

fn part_and_plan(
    part_arg: Option<&Path>,
    plan_arg: Option<&Path>,
    cmd: &str,
) -> Result<(Option<PlanFile>, Part, PushFunction, String), Failure> {
    let saved = plan_arg.map(load_plan).transpose()?;
    if let (Some(f), Some(pp)) = (&saved, plan_arg) {
        adopt_tolerance(pp, f);
    }
    let part_path: PathBuf = match (part_arg, &saved, plan_arg) {
        (Some(p), _, _) => p.to_path_buf(),
        (None, Some(f), Some(pp)) => onejoc::plan::file::part_path_of(pp, &f.part),
        _ => return Err(msg(format!("{cmd} needs a PART (or --plan PLAN)"))),
    };
    let part = load_part(&part_path)?;
    let pf = push_function(&part, &part_path)?;
    let digest = std::fs::read(&part_path).map_or_else(|_| String::new(), |b| sha256_hex(&b));
    Ok((saved, part, pf, digest))
}

/// A fresh plan replayed (the trace every view reads).
fn trace_of(pf: &PushFunction, p: &Plan) -> Trace {
    onejoc::plan::replay::replay_plan(pf, p)
}

/// What `onejoc simulate` was asked.
struct SimRequest<'a> {
    part: Option<&'a Path>,
    plan: Option<&'a Path>,
    opts: &'a PlanArgs,
    trials: usize,
    seed: u64,
    noise: onejoc::sim::trials::Noise,
    replay: Option<u64>,
    model: cli::ModelArg,
    strict_push: bool,
    check_pushes: bool,
    physics: &'a cli::PhysicsArgs,
    json: bool,
}

/// A progress bar on the terminal for a long batch (none when stdout or
/// stderr is not a terminal).
fn progress_bar(n: usize, long: bool, what: &str) -> Option<indicatif::ProgressBar> {
    if !long || !std::io::stdout().is_terminal() || !std::io::stderr().is_terminal() {
        return None;
    }
    let pb = indicatif::ProgressBar::new(n as u64);
    if let Ok(style) = indicatif::ProgressStyle::with_template(&format!(
        "{{bar:40}} {{pos}}/{{len}} {what}  {{per_sec}}  eta {{eta}}"
    )) {
        pb.set_style(style);
    }
    Some(pb)
}

fn simulate_cmd(req: SimRequest) -> Result<(), Failure> {
    use onejoc::sim::trials::{self, Bench, Model};
    let noise = req.noise;
    {
        use onejoc::limits as l;
        for (lim, x) in [
            (&l::PUSH_NOISE, noise.push_deg),
            (&l::TILT_NOISE, noise.tilt_deg),
            (&l::CENTER_NOISE, noise.center_mm),
            (&l::CENTER_DISK, noise.center_disk_mm),
            (&l::TRIALS, req.trials as f64),
        ] {
            lim.check(x).map_err(|e| msg(e.flag_text()))?;
        }
    }
    let model = match req.model {
        cli::ModelArg::Kinematic => {
            if let Some(flag) = req.physics.given() {
                return Err(msg(format!(
                    "{flag} is a physics setting: add --model physics"
                )));
            }
            Model::Kinematic
        }
        cli::ModelArg::Physics => {
            if req.strict_push {
                return Err(msg(
                    "--strict-push is for the kinematic model (the physics finds out whether a push holds)",
                ));
            }
            Model::Physics(req.physics.physics().map_err(msg)?)
        }
    };
    let (saved, part, pf, _) = part_and_plan(req.part, req.plan, "simulate")?;
    let args = req.opts;
    let (mut prog, machine) = match &saved {
        Some(f) => {
            let opts = args.over_saved(&f.options);
            opts.validate().map_err(|e| msg(e.to_string()))?;
            onejoc::limits::fence_fits(&opts.machine, part.max_radius()).map_err(msg)?;
            (Program::of_file(&part, &pf, f, &opts.machine), opts.machine)
        }
        None => {
            let opts = args.options_for(&part);
            match run_planner(&pf, &opts, args.planner)? {
                PlanOutcome::Plan(p) => (
                    Program::of_plan(&part, &pf, &p, &opts.machine),
                    opts.machine.clone(),
                ),
                PlanOutcome::NotOrientable { reason } | PlanOutcome::SearchLimit { reason, .. } => {
                    return Err(msg(format!("nothing to simulate: {reason}")));
                }
            }
        }
    };
    let checked = req.check_pushes && model == Model::Kinematic;
    if checked {
        prog.check_pushes(&part, &pf, &machine, req.strict_push);
    }
    let bench = Bench::new(&part, &pf, &prog, &machine, model).map_err(msg)?;
    if let Some(ts) = req.replay {
        let r = trials::one_trial_on(&part, &pf, &prog, &machine, noise, &bench, ts, true);
        return out(&if req.json {
            out::json(&r)
        } else {
            out::simulate::replay_text(&r)
        });
    }
    let n = req.trials;
    let pb = progress_bar(n, model != Model::Kinematic || n >= 200_000, "trials");
    let done = || {
        if let Some(p) = &pb {
            p.inc(1);
        }
    };
    let rep = trials::trials_on(
        &part, &pf, &prog, &machine, noise, &bench, n, req.seed, &done,
    );
    if let Some(p) = &pb {
        p.finish_and_clear();
    }
    let top = (checked && rep.unguaranteed > 0)
        .then(|| onejoc::stability::top_belt_speed(&part, &pf, &prog.push_stages(), &machine))
        .flatten();
    out(&if req.json {
        out::json(&rep)
    } else {
        out::simulate::trials_text(&part.name, &rep, top)
    })
}

fn experiment_cmd(
    trials: usize,
    seed: u64,
    frictions: &[f64],
    belt: f64,
    pressure: onejoc::sim::physics::Pressure,
    json: bool,
) -> Result<(), Failure> {
    use onejoc::sim::physics::{Physics, check};
    onejoc::limits::TRIALS
        .check(trials as f64)
        .map_err(|e| msg(e.flag_text()))?;
    for &mu in frictions {
        check(&Physics {
            fence_friction: mu,
            belt_friction: belt,
            ..Physics::default()
        })
        .map_err(msg)?;
    }
    if frictions.is_empty() {
        return Err(msg("--fence-friction needs at least one coefficient"));
    }
    let total = trials * frictions.len() * onejoc::sim::experiment::PAPER.len();
    let pb = progress_bar(total, true, "trials");
    let done = || {
        if let Some(p) = &pb {
            p.inc(1);
        }
    };
    let e = onejoc::sim::experiment::run(trials, seed, frictions, belt, pressure, &done)
        .map_err(msg)?;
    if let Some(p) = &pb {
        p.finish_and_clear();
    }
    out(&if json {
        out::json(&e)
    } else {
        out::simulate::experiment_text(&e)
    })
}

/// One part of a batch: its row, whatever happens.
fn batch_row(path: &Path, args: &PlanArgs, analysis: out::plan::Analysis) -> out::batch::Row {
    use out::batch::Row;
    let t = std::time::Instant::now();
    let file = path.display().to_string();
    let ms = |t: std::time::Instant| t.elapsed().as_secs_f64() * 1e3;
    let part = match load_part(path) {
        Ok(p) => p,
        Err(e) => return Row::failed(&file, &e.to_string(), ms(t)),
    };
    let pf = match PushFunction::from_part(&part) {
        Ok(pf) => pf,
        Err(e) => return Row::failed(&file, &e.to_string(), ms(t)),
    };
    let opts = args.options_for(&part);
    let outcome = match onejoc::plan::run::run(&pf, &opts, args.planner.into()) {
        Ok(o) => o,
        Err(e) => return Row::failed(&file, &e, ms(t)),
    };
    let (rep, _) = out::plan::planned(&part, &pf, &opts, &outcome, analysis);
    let vertices = part.outline.len() + part.holes.iter().map(Vec::len).sum::<usize>();
    Row::of(&file, vertices, &rep, ms(t))
}

/// Write `plan` of `part` (its push function, its file) as a plan file at
/// `dest`, naming the part by its path relative to the plan's folder.
fn save_plan_file(
    dest: &Path,
    plan: &Plan,
    (part, pf, part_path): (&Part, &PushFunction, &Path),
    force: bool,
) -> Result<(), Failure> {
    let bytes =
        std::fs::read(part_path).map_err(|e| msg(format!("{}: {e}", part_path.display())))?;
    let dir = dest
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let rel = relative_path(dir, part_path);
    let file = PlanFile::from_plan(
        plan,
        pf,
        &part.name,
        &rel.to_string_lossy().replace('\\', "/"),
        &bytes,
    );
    let text = file
        .to_toml()
        .map_err(|e| msg(format!("cannot write the plan: {e}")))?;
    write_file(dest, text, force)
}

/// A design search as `onejoc design` runs it: the parts, the designs that
/// feed them, their front (each point verified) and the ones rejected.
struct Searched {
    parts: Vec<(Part, PushFunction)>,
    feeding: Vec<onejoc::design::Design>,
    front: Vec<onejoc::design::Design>,
    rejected: Vec<onejoc::design::Rejected>,
    evaluated: usize,
}

/// Load `paths` and search the grid `ask` describes, under `args`.
fn design_search(
    paths: &[PathBuf],
    args: &PlanArgs,
    ask: &DesignArgs,
) -> Result<Searched, Failure> {
    use onejoc::design::{Belt, PivotSet, pareto_front, search, standard_grid};
    let mut parts = Vec::with_capacity(paths.len());
    for p in paths {
        let part = load_part(p)?;
        let pf = push_function(&part, p)?;
        parts.push((part, pf));
    }
    let r = parts
        .iter()
        .map(|(p, _)| p.max_radius())
        .fold(0.0, f64::max);
    let positive = |name: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(msg(format!("--{name} {v}: give a positive number")))
        }
    };
    let fence_min = onejoc::design::FENCE_MIN_RADII * r;
    let fence_max = positive(
        "fence-max",
        ask.fence_max.unwrap_or(onejoc::design::FENCE_MAX_RADII * r),
    )?;
    if fence_max < fence_min {
        return Err(msg(format!(
            "--fence-max {fence_max}: the parts need at least {fence_min:.1} mm (2.5 times the largest radius)"
        )));
    }
    if ask.fences == 0 || ask.fences > 50 {
        return Err(msg(format!("--fences {}: give 1 to 50", ask.fences)));
    }
    let push_max = positive("push-speed-max", ask.push_speed_max)?;
    onejoc::limits::PUSH_SPEED.check(push_max).map_err(|e| {
        msg(e
            .to_string()
            .replacen("--push-speed", "--push-speed-max", 1))
    })?;
    let belt_max = positive("belt-max", ask.belt_max)?;
    onejoc::limits::BELT_SPEED
        .check(belt_max)
        .map_err(|e| msg(e.to_string().replacen("--belt-speed", "--belt-max", 1)))?;
    if !(ask.margin.is_finite() && (0.0..100.0).contains(&ask.margin)) {
        return Err(msg(format!(
            "--margin {}: give a percentage from 0 to below 100",
            ask.margin
        )));
    }
    let caps = ask
        .tilt_caps
        .clone()
        .unwrap_or_else(|| onejoc::design::default_tilt_caps(args.tilt_cap));
    for &c in &caps {
        if !(c > 0.0 && c < 90.0) {
            return Err(msg(format!(
                "--tilt-caps {c}: each tilt cap must be above 0 and below 90 degrees"
            )));
        }
    }
    let pivots = match ask.pivot {
        PivotChoice::Fixed => PivotSet::Fixed,
        PivotChoice::Rolling => PivotSet::Rolling,
        PivotChoice::Both => PivotSet::Both,
    };
    let designs = standard_grid(r, (fence_max, ask.fences), pivots, push_max, &caps);
    let base = args.options_for(&parts[0].0);
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let belt = Belt {
        max: belt_max,
        margin: ask.margin / 100.0,
    };
    let (feeding, rejected) = search(&parts, (&base, args.planner.into()), &designs, belt, cores);
    let mut front = pareto_front(&feeding);
    // Each point of the front as `check` and the simulator see it.
    for d in &mut front {
        onejoc::design::fence_ceiling(&parts, d);
        if !onejoc::design::verify(&parts, d, 1000, 1) {
            err_out(&format!(
                "warning: a plan of the design with the {:.0} mm fence does not replay to one orientation\n",
                d.params.fence_length
            ));
        }
    }
    Ok(Searched {
        parts,
        feeding,
        front,
        rejected,
        evaluated: designs.len(),
    })
}

/// The design `--pick N` names on the front, else the one with the most
/// parts per minute.
fn chosen_design(
    front: &[onejoc::design::Design],
    pick: Option<usize>,
) -> Result<&onejoc::design::Design, Failure> {
    match pick {
        Some(n) => front.get(n.wrapping_sub(1)).ok_or_else(|| {
            msg(format!(
                "--pick {n}: the front has {} design{} (1 to {})",
                front.len(),
                if front.len() == 1 { "" } else { "s" },
                front.len()
            ))
        }),
        None => onejoc::design::fastest(front)
            .ok_or_else(|| msg("no design feeds the parts: nothing to save or draw")),
    }
}

fn design_cmd(
    paths: &[PathBuf],
    args: &PlanArgs,
    ask: &DesignArgs,
    json: bool,
    (save, pick, force): (Option<&Path>, Option<usize>, bool),
) -> Result<ExitCode, Failure> {
    let Searched {
        parts,
        feeding,
        front,
        rejected,
        evaluated,
    } = design_search(paths, args, ask)?;
    if let Some(dest) = save {
        let chosen = chosen_design(&front, pick)?;
        for (k, ((part, pf), on)) in parts.iter().zip(&chosen.parts).enumerate() {
            let file_path = if parts.len() == 1 {
                dest.to_path_buf()
            } else {
                let stem = paths[k].file_stem().map_or("part".into(), |s| s.to_owned());
                dest.join(stem).with_extension("toml")
            };
            if parts.len() > 1 {
                std::fs::create_dir_all(dest)
                    .map_err(|e| msg(format!("{}: {e}", dest.display())))?;
            }
            save_plan_file(&file_path, &on.plan, (part, pf, &paths[k]), force)?;
            if !json {
                err_out(&format!(
                    "saved {} (fence {:.0} mm, belt {:.2} mm/s)\n",
                    file_path.display(),
                    chosen.machine.fence_length,
                    chosen.machine.belt_speed
                ));
            }
        }
    }
    out(&if json {
        out::design::json((&front, &feeding), &rejected, evaluated)
    } else {
        out::design::text(&parts, (&front, &feeding), &rejected, evaluated)
    })?;
    Ok(if front.is_empty() {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

fn batch_cmd(
    parts: &[PathBuf],
    args: &PlanArgs,
    jobs: Option<usize>,
    analysis: AnalysisArg,
    csv: Option<&Path>,
    json: bool,
    force: bool,
) -> Result<ExitCode, Failure> {
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let jobs = match jobs {
        Some(0) => return Err(msg("--jobs 0: give at least one job")),
        Some(n) => n.min(parts.len().max(1)),
        None if parts.len() <= 1 => 1,
        None => std::thread::available_parallelism()
            .map_or(1, |n| n.get())
            .min(parts.len().max(1)),
    };
    // Options out of range are the command line's fault, not every part's.
    args.options().validate().map_err(|e| msg(e.to_string()))?;
    let analysis = analysis.into();
    let t = std::time::Instant::now();
    let pb = progress_bar(parts.len(), parts.len() > 1, "parts");
    let next = AtomicUsize::new(0);
    let rows: Mutex<Vec<Option<out::batch::Row>>> = Mutex::new(vec![None; parts.len()]);
    let work = || {
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(path) = parts.get(i) else { break };
            let row = batch_row(path, args, analysis);
            if let Ok(mut r) = rows.lock() {
                r[i] = Some(row);
            }
            if let Some(p) = &pb {
                p.inc(1);
            }
        }
    };
    // One job runs on this thread (starting a worker cost a one-part batch
    // about a millisecond).
    if jobs == 1 {
        work();
    } else {
        std::thread::scope(|s| {
            for _ in 0..jobs {
                s.spawn(work);
            }
        });
    }
    if let Some(p) = &pb {
        p.finish_and_clear();
    }
    let rows: Vec<out::batch::Row> = rows
        .into_inner()
        .map_err(|_| msg("a batch worker failed"))?
        .into_iter()
        .enumerate()
        .map(|(i, r)| {
            r.unwrap_or_else(|| {
                out::batch::Row::failed(&parts[i].display().to_string(), "not planned", 0.0)
            })
        })
        .collect();
    let sum = out::batch::Summary::of(&rows, t.elapsed().as_secs_f64(), jobs);
    if let Some(dest) = csv {
        write_file(dest, out::batch::csv(&rows), force)?;
        err_out(&format!(
            "wrote {} rows to {}\n",
            rows.len(),
            dest.display()
        ));
        out(&out::batch::summary_text(&sum))?;
    } else if json {
        out(&out::json(&out::batch::BatchOut {
            rows: &rows,
            summary: &sum,
        }))?;
    } else {
        out(&out::batch::text(&rows, &sum))?;
    }
    Ok(if sum.failed > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

fn import_cmd(
    file: &Path,
    o: &onejoc::part::import::ImportOptions,
    list: bool,
    dest: Option<&Path>,
    force: bool,
) -> Result<(), Failure> {
    use onejoc::limits::{IMPORT_DPI, IMPORT_SCALE, IMPORT_TOLERANCE};
    use onejoc::part::import::{self, Format};
    IMPORT_SCALE
        .check(o.scale)
        .map_err(|e| msg(e.flag_text()))?;
    IMPORT_TOLERANCE
        .check(o.tolerance)
        .map_err(|e| msg(e.flag_text()))?;
    if let Some(d) = o.dpi {
        IMPORT_DPI.check(d).map_err(|e| msg(e.flag_text()))?;
    }
    let shown = file.display().to_string();
    let format = Format::of(file).ok_or_else(|| {
        msg(format!(
            "{shown}: unsupported file type: onejoc imports .svg and .dxf drawings"
        ))
    })?;
    let bytes = std::fs::read(file).map_err(|e| msg(format!("{shown}: cannot read: {e}")))?;
    if list {
        let s = import::survey(&bytes, format, o).map_err(|e| msg(format!("{shown}: {e}")))?;
        err_out(&out::import::survey_notes(&shown, &s));
        return out(&import::list_text(&s.listed));
    }
    let imp = import::import(&bytes, format, o).map_err(|e| msg(format!("{shown}: {e}")))?;
    let name = file
        .file_stem()
        .map_or("part".into(), |s| s.to_string_lossy().into_owned());
    let toml = import::to_part_toml(&name, &imp, &shown);
    // The imported part must be a valid part: check it as the loader would.
    let part = onejoc::part::parse_part(&shown, &toml, &name)?;
    let pf = PushFunction::from_part(&part).ok();
    err_out(&out::import::summary(&shown, &imp, &part, pf.as_ref()));
    match dest {
        Some(d) => write_file(d, toml, force),
        None => out(&toml),
    }
}

/// Write `(file name, SVG)` pictures into `dir` as SVG or PNG, all or
/// nothing: no picture is replaced without `force`. The list of files
/// written.
fn write_pictures(
    pictures: Vec<(String, String)>,
    dir: &Path,
    format: &str,
    force: bool,
) -> Result<String, Failure> {
    let mut files = Vec::new();
    for (name, svg) in pictures {
        files.push(if format == "png" {
            let png = out::export::svg_to_png(&svg).map_err(|e| msg(format!("{name}: {e}")))?;
            (dir.join(name.replace(".svg", ".png")), png)
        } else {
            (dir.join(&name), svg.into_bytes())
        });
    }
    if !force && let Some((p, _)) = files.iter().find(|(p, _)| p.exists()) {
        return Err(msg(format!(
            "{} exists (use --force to replace the pictures in {})",
            p.display(),
            dir.display()
        )));
    }
    let mut written = String::new();
    for (path, bytes) in files {
        write_file(&path, bytes, true)?;
        written.push_str(&format!("wrote {}\n", path.display()));
    }
    Ok(written)
}

/// `export --design`: the search's front, and the chosen design's binding
/// push or tilt return in the stable-push view.
fn export_design(
    paths: &[PathBuf],
    args: &PlanArgs,
    (ask, pick): (&DesignArgs, Option<usize>),
    (dir, format, force): (&Path, &str, bool),
) -> Result<(), Failure> {
    if paths.is_empty() {
        return Err(msg("export --design needs one or more PART files"));
    }
    let found = design_search(paths, args, ask)?;
    let chosen = chosen_design(&found.front, pick).map_err(|e| {
        if found.front.is_empty() {
            msg(format!(
                "no design of the {} tried feeds the parts: nothing to draw (onejoc design {} says why)",
                found.evaluated,
                paths
                    .iter()
                    .map(|p| p.display().to_string())
                    .collect::<Vec<_>>()
                    .join(" ")
            ))
        } else {
            e
        }
    })?;
    let mut pictures = vec![(
        "design_front.svg".to_string(),
        out::export::design_front_svg(&found.parts, (&found.feeding, &found.front), chosen),
    )];
    // The part whose push or return sets the belt (the first when the
    // reach or the cap does), at its own top speed.
    let k = chosen.limited_by.map_or(0, |(i, _)| i);
    let (part, pf) = &found.parts[k];
    let on = &chosen.parts[k];
    let stages = PushStage::of_plan(pf, &on.plan);
    if let Some(l) = onejoc::stability::limiting_push(
        part,
        pf,
        &stages,
        &chosen.machine,
        on.top_belt_speed,
        (136, 68),
        Some(2.0),
    ) {
        pictures.push((
            "design_push.svg".to_string(),
            out::export::stable_push_svg(part, &l, &chosen.machine),
        ));
    }
    out(&write_pictures(pictures, dir, format, force)?)
}

fn export_cmd(
    parts: &[PathBuf],
    plan_arg: Option<&Path>,
    (dir, format, force): (&Path, &str, bool),
    args: &PlanArgs,
    design: Option<(&DesignArgs, Option<usize>)>,
) -> Result<(), Failure> {
    if format != "svg" && format != "png" {
        return Err(msg(format!(
            "format {format:?} is not supported: use --format svg or png"
        )));
    }
    if let Some(d) = design {
        return export_design(parts, args, d, (dir, format, force));
    }
    if parts.len() > 1 {
        return Err(msg(format!(
            "export draws one part ({} given): several parts only with --design",
            parts.len()
        )));
    }
    let part_arg = parts.first().map(PathBuf::as_path);
    let (saved, part, pf, digest) = part_and_plan(part_arg, plan_arg, "export")?;
    let (trace, machine) = match &saved {
        Some(f) => {
            let opts = args.over_saved(&f.options);
            opts.validate().map_err(|e| msg(e.to_string()))?;
            onejoc::limits::fence_fits(&opts.machine, part.max_radius()).map_err(msg)?;
            let machine = opts.machine;
            let fence = onejoc::plan::reach::Fence::new(&machine, machine.fence_len(&part));
            (
                Some(replay_file(&pf, f, &part.name, &digest, Some(&fence))),
                machine,
            )
        }
        None => {
            let opts = args.options_for(&part);
            let t = match run_planner(&pf, &opts, args.planner)? {
                PlanOutcome::Plan(p) => Some(trace_of(&pf, &p)),
                _ => None,
            };
            (t, opts.machine)
        }
    };
    let limiting = trace.as_ref().and_then(|t| {
        let stages = PushStage::of_trace(&pf, t);
        let (_, top) = onejoc::stability::belt_speed_band(&part, &pf, &stages, &machine);
        onejoc::stability::limiting_push(&part, &pf, &stages, &machine, top, (136, 68), Some(2.0))
    });
    let plan = trace.as_ref().map(|t| out::export::PlanPictures {
        trace: t,
        limiting: limiting.as_ref(),
        machine: &machine,
    });
    let mut written = write_pictures(out::export::pictures(&part, &pf, plan), dir, format, force)?;
    if trace.is_none() {
        written.push_str("no plan: the storyboard is left out\n");
    }
    out(&written)
}

fn write_trajectory(
    part: &Part,
    pf: &PushFunction,
    trace: &Trace,
    m: &onejoc::machine::Machine,
    (dest, force): (&Path, bool),
    rate: f64,
) -> Result<(), Failure> {
    onejoc::limits::SAMPLE_RATE
        .check(rate)
        .map_err(|e| msg(e.flag_text()))?;
    let program = FenceProgram::new(trace, part, pf, m);
    let rows = program.sample(rate).map_err(|n| {
        msg(format!(
            "--sample-rate {rate} Hz over the plan's {:.0} s would make {n:.3e} samples, more than {}: lower the rate",
            program.total(),
            onejoc::plan::program::MAX_PROFILE_SAMPLES
        ))
    })?;
    let text = if dest.extension().is_some_and(|e| e == "json") {
        out::trajectory::json(&rows, rate)
    } else {
        out::trajectory::csv(&rows)
    };
    write_file(dest, text, force)
}

#[allow(clippy::too_many_arguments)]
fn plan_cmd(
    path: &Path,
    args: &PlanArgs,
    (json, analysis): (bool, out::plan::Analysis),
    out_path: Option<&Path>,
    traj: Option<&Path>,
    rate: f64,
    extra: Option<usize>,
    force: bool,
) -> Result<(), Failure> {
    let part = load_part(path)?;
    let pf = push_function(&part, path)?;
    let opts = args.options_for(&part);
    let outcome = run_planner(&pf, &opts, args.planner)?;
    let m = &opts.machine;
    let (mut rep, trace) = out::plan::planned(&part, &pf, &opts, &outcome, analysis);
    if let Some(k) = extra {
        rep.tradeoff = onejoc::plan::robust::tradeoff(&pf, &opts, k).map(|rows| {
            rows.into_iter()
                .map(|(stages, r)| out::plan::TradeoffRow {
                    stages,
                    robustness: r,
                })
                .collect()
        });
    }
    if let (Some(dest), PlanOutcome::Plan(p)) = (out_path, &outcome) {
        save_plan_file(dest, p, (&part, &pf, path), force)?;
        if !json {
            err_out(&format!("saved {}\n", dest.display()));
        }
    }
    if let (Some(dest), Some(t)) = (traj, &trace) {
        write_trajectory(&part, &pf, t, m, (dest, force), rate)?;
    }
    out(&if json {
        out::json(&rep)
    } else {
        out::plan::plan_text(&rep)
    })
}

fn check_cmd(
    plan_path: &Path,
    part_override: Option<&Path>,
    json: bool,
) -> Result<ExitCode, Failure> {
    let plan = load_plan(plan_path)?;
    adopt_tolerance(plan_path, &plan);
    let part_path = match part_override {
        Some(p) => p.to_path_buf(),
        None => onejoc::plan::file::part_path_of(plan_path, &plan.part),
    };
    let part = load_part(&part_path)?;
    let bytes =
        std::fs::read(&part_path).map_err(|e| msg(format!("{}: {e}", part_path.display())))?;
    let pf = push_function(&part, &part_path)?;
    let (rep, trace) = check_plan(&pf, &plan, &part.name, &sha256_hex(&bytes));
    let stability = (rep.status == CheckStatus::Valid && !plan.stages.is_empty()).then(|| {
        onejoc::stability::analyze(
            &part,
            &pf,
            &PushStage::of_trace(&pf, &trace),
            &plan.options.machine,
        )
    });
    out(&if json {
        out::check::check_json(&rep, stability.as_ref())
    } else {
        out::check::check_text(&rep, &plan, &part.name, &part.units, stability.as_ref())
    })?;
    Ok(match rep.status {
        CheckStatus::Valid => ExitCode::SUCCESS,
        CheckStatus::NoLongerOrients { .. } => ExitCode::from(3),
    })
}

/// The dashboard's start for a part (or the bundled one) and an optional
/// plan file. A part or plan file that cannot be read is not the end: the
/// dashboard opens and waits for a good save (the error on its banner).
fn dashboard_init(
    part_arg: Option<&Path>,
    plan_arg: Option<&Path>,
    args: &PlanArgs,
    palette: Palette,
    (trial, physics): (Option<u64>, &cli::PhysicsArgs),
) -> Result<Init, Failure> {
    let physics = physics.physics().map_err(msg)?;
    let (saved, plan_error) = match plan_arg {
        Some(p) => match load_plan(p) {
            Ok(f) => {
                adopt_tolerance(p, &f);
                (Some((p.to_path_buf(), f)), None)
            }
            Err(e) => (None, Some(format!("error: {}", e.one_line()))),
        },
        None => (None, None),
    };
    let part_path: Option<PathBuf> = match (part_arg, &saved, plan_arg) {
        (Some(p), _, _) => Some(p.to_path_buf()),
        (None, Some((pp, f)), _) => Some(onejoc::plan::file::part_path_of(pp, &f.part)),
        // A plan that cannot be read still names its part, as a rule.
        (None, None, Some(pp)) => {
            let text = std::fs::read_to_string(pp).unwrap_or_default();
            match onejoc::plan::file::part_named_in(&text) {
                Some(rel) => Some(onejoc::plan::file::part_path_of(pp, &rel)),
                None => {
                    return Err(msg(format!(
                        "{}: cannot read the plan or the part it names; give the part too: onejoc PART --plan {}",
                        pp.display(),
                        pp.display()
                    )));
                }
            }
        }
        (None, None, None) => None,
    };
    let (part, text, part_error) = match &part_path {
        Some(p) => match load_part(p) {
            Ok(part) => (part, std::fs::read_to_string(p).ok(), None),
            Err(e) => (
                onejoc::default_part(),
                None,
                Some(format!("error: {}", e.one_line())),
            ),
        },
        None => (onejoc::default_part(), None, None),
    };
    let opts = match &saved {
        Some((_, f)) => args.over_saved(&f.options),
        None => args.options_for(&part),
    };
    opts.validate().map_err(|e| msg(e.to_string()))?;
    onejoc::limits::fence_fits(&opts.machine, part.max_radius()).map_err(msg)?;
    Ok(Init {
        part,
        part_path,
        part_text: text,
        opts,
        saved,
        plan_path: plan_arg.map(Path::to_path_buf),
        center_from_file: args.center_radius.is_none(),
        palette,
        part_error,
        plan_error,
        physics,
        trial,
    })
}

fn render_cmd(
    part: Option<&Path>,
    plan: Option<&Path>,
    (step, phase): (usize, f64),
    size: (u16, u16),
    push_view: Option<usize>,
    args: &PlanArgs,
    trial: (Option<u64>, &cli::PhysicsArgs),
) -> Result<(), Failure> {
    let init = dashboard_init(part, plan, args, Palette::Plain, trial)?;
    // A frame for a file that cannot be read is an error here.
    if let Some(e) = init.part_error.as_ref().or(init.plan_error.as_ref()) {
        return Err(msg(e.trim_start_matches("error: ")));
    }
    let req = onejoc::tui::FrameRequest {
        step,
        phase,
        size,
        push_view,
    };
    out(&onejoc::tui::render_frame(init, req).map_err(Failure::Message)?)
}

fn dashboard(cli: &Cli) -> Result<ExitCode, Failure> {
    if !std::io::stdout().is_terminal() {
        return Err(msg(
            "the dashboard needs a terminal (stdout is not one); for a frame as text use `onejoc render PART`",
        ));
    }
    let palette = if std::env::var_os("NO_COLOR").is_some() {
        Palette::Plain
    } else {
        cli.theme
    };
    let init = dashboard_init(
        cli.part.as_deref(),
        cli.plan.as_deref(),
        &cli.opts,
        palette,
        (cli.trial, &cli.physics),
    )?;
    let watch_part = init.part_path.clone();
    let watch_plan = init.plan_path.clone();
    let (app, fx) = App::new(init).map_err(Failure::Message)?;
    let poll = cli.poll;
    let mut watchers = Vec::new();
    onejoc::tui::run::run(app, fx, |tx| {
        watchers = onejoc::watch::watch_files(watch_part, watch_plan, poll, move |e| {
            tx.send(Msg::of_watch(e)).is_ok()
        });
    })
    .map_err(|e| msg(format!("terminal error: {e}")))?;
    drop(watchers);
    Ok(ExitCode::SUCCESS)
}

fn run(mut cli: Cli) -> Result<ExitCode, Failure> {
    match cli.command.take() {
        Some(Command::Analyze { part, json }) => analyze(&part, json).map(|_| ExitCode::SUCCESS),
        Some(Command::Plan {
            part,
            opts,
            json,
            out,
            trajectory,
            sample_rate,
            extra_stages,
            analysis,
            force,
        }) => plan_cmd(
            &part,
            &opts,
            (json, analysis.into()),
            out.as_deref(),
            trajectory.as_deref(),
            sample_rate,
            extra_stages,
            force,
        )
        .map(|_| ExitCode::SUCCESS),
        Some(Command::Simulate {
            part,
            plan,
            trials,
            seed,
            push_noise_deg,
            tilt_noise_deg,
            center_noise,
            center_disk,
            replay,
            model,
            strict_push,
            no_push_check,
            physics,
            json,
            opts,
        }) => simulate_cmd(SimRequest {
            part: part.as_deref(),
            plan: plan.as_deref(),
            opts: &opts,
            trials,
            seed,
            noise: onejoc::sim::trials::Noise {
                push_deg: push_noise_deg,
                tilt_deg: tilt_noise_deg,
                center_mm: center_noise,
                center_disk_mm: center_disk,
            },
            replay,
            model,
            strict_push,
            check_pushes: !no_push_check,
            physics: &physics,
            json,
        })
        .map(|_| ExitCode::SUCCESS),
        Some(Command::Experiment {
            trials,
            seed,
            fence_friction,
            belt_friction,
            pressure,
            json,
        }) => experiment_cmd(trials, seed, &fence_friction, belt_friction, pressure, json)
            .map(|_| ExitCode::SUCCESS),
        Some(Command::Check { plan, part, json }) => check_cmd(&plan, part.as_deref(), json),
        Some(Command::Batch {
            parts,
            opts,
            jobs,
            analysis,
            csv,
            json,
            force,
        }) => batch_cmd(&parts, &opts, jobs, analysis, csv.as_deref(), json, force),
        Some(Command::Design {
            parts,
            opts,
            design,
            json,
            out,
            pick,
            force,
        }) => design_cmd(
            &parts,
            &opts,
            &design,
            json,
            (out.as_deref(), pick, force),
        ),
        Some(Command::Import {
            file,
            list,
            pick,
            layer,
            id,
            units,
            dpi,
            scale,
            tolerance,
            out: dest,
            force,
        }) => {
            let units = match units
                .as_deref()
                .map(|u| (u, onejoc::part::import::Units::parse(u)))
            {
                Some((u, None)) => {
                    return Err(msg(format!(
                        "--units {u:?}: use mm, cm, m, in, ft, pt or px"
                    )));
                }
                Some((_, some)) => some,
                None => None,
            };
            let o = onejoc::part::import::ImportOptions {
                scale,
                tolerance,
                layer,
                id,
                pick,
                units,
                dpi,
            };
            import_cmd(&file, &o, list, dest.as_deref(), force).map(|_| ExitCode::SUCCESS)
        }
        Some(Command::Export {
            parts,
            plan,
            out,
            format,
            opts,
            force,
            design,
            pick,
            search,
        }) => {
            if !design && !search.is_default() {
                return Err(msg(
                    "--fence-max, --fences, --pivot, --push-speed-max, --belt-max, --tilt-caps and --margin are for export --design",
                ));
            }
            export_cmd(
                &parts,
                plan.as_deref(),
                (&out, &format, force),
                &opts,
                design.then_some((&search, pick)),
            )
        }
        .map(|_| ExitCode::SUCCESS),
        Some(Command::Render {
            part,
            step,
            size,
            phase,
            plan,
            push_view,
            trial,
            physics,
            opts,
        }) => render_cmd(
            part.as_deref(),
            plan.as_deref(),
            (step, phase),
            size,
            push_view,
            &opts,
            (trial, &physics),
        )
        .map(|_| ExitCode::SUCCESS),
        None => dashboard(&cli),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Some(t) = cli.part_tolerance {
        onejoc::part::file::override_tolerance(t);
    }
    match run(cli) {
        Ok(code) => code,
        Err(Failure::File(e)) => {
            print_diagnostic(e.as_ref());
            ExitCode::from(1)
        }
        Err(Failure::Message(m)) => {
            err_out(&format!("error: {m}\n"));
            ExitCode::from(1)
        }
    }
}
