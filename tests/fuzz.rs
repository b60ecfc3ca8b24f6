//! The fuzzing harness (issue 16): random bytes, valid files with one
//! mutation, and flag values in and out of their ranges, fed to the
//! readers (in process) and to every subcommand (the binary, with a time
//! and memory bound). Every run must end with exit 0, 1, 2 or 3, a message
//! on stderr when it is not 0, no panic (101), no abort, no hang.
//!
//! `cargo test --test fuzz` runs a fast, fixed set (seeded, under a minute
//! in the debug profile). `ONEJOC_FUZZ=SECONDS cargo test --release --test
//! fuzz -- --nocapture` keeps drawing new cases (from the clock's seed,
//! printed; `ONEJOC_FUZZ_SEED` replays one) for that long. A case that fails is written to
//! `target/fuzz-failures/`; keep it as a regression in `tests/fuzz_cases/`
//! (every file there is run every time, by its extension: `.toml` part or
//! plan, `.svg`, `.dxf`, `.args` a command line).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use onejoc::part::samples::Lcg;

/// Seconds of the long mode (0: the fast set only).
fn long_secs() -> u64 {
    std::env::var("ONEJOC_FUZZ")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0)
}

fn seed() -> u64 {
    if let Some(s) = std::env::var("ONEJOC_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
    {
        return s;
    }
    if long_secs() > 0 {
        let s = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(1, |d| d.as_nanos() as u64);
        eprintln!("fuzz seed {s}");
        s
    } else {
        20261216
    }
}

/// The shipped inputs: `(path, text)`.
fn corpus() -> Vec<(PathBuf, Vec<u8>)> {
    let mut v = Vec::new();
    let mut dirs: Vec<String> = ["parts", "plans", "tests/parts"].map(String::from).to_vec();
    // The real drawings of the CAD corpus (issue 17).
    if let Ok(rd) = std::fs::read_dir("tests/cad") {
        let mut cad: Vec<String> = rd
            .filter_map(|e| e.ok())
            .filter(|e| e.path().is_dir())
            .map(|e| e.path().to_string_lossy().into_owned())
            .collect();
        cad.sort();
        dirs.extend(cad);
    }
    for dir in &dirs {
        let Ok(rd) = std::fs::read_dir(dir) else {
            continue;
        };
        let mut files: Vec<PathBuf> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
        files.sort();
        for p in files {
            let ext = p
                .extension()
                .and_then(|e| e.to_str())
                .unwrap_or("")
                .to_lowercase();
            if matches!(ext.as_str(), "toml" | "svg" | "dxf")
                && let Ok(b) = std::fs::read(&p)
            {
                v.push((p, b));
            }
        }
    }
    v
}

const NUMBERS: &[&str] = &[
    "nan",
    "-nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e-300",
    "-0",
    "0",
    "\"\"",
    "-1",
    "1e9",
    "123456789012345678901234567890",
    "0x10",
    "[]",
    "{}",
    "true",
];

/// One random mutation of `text`.
fn mutate(g: &mut Lcg, text: &[u8]) -> Vec<u8> {
    let mut t = text.to_vec();
    if t.is_empty() {
        return b"[".to_vec();
    }
    let pick = |g: &mut Lcg, n: usize| (g.next_f64() * n as f64) as usize % n.max(1);
    match pick(g, 7) {
        // Delete a bracket or quote.
        0 => {
            let at: Vec<usize> = t
                .iter()
                .enumerate()
                .filter(|(_, c)| b"[]{}\"<>".contains(c))
                .map(|(i, _)| i)
                .collect();
            if !at.is_empty() {
                t.remove(at[pick(g, at.len())]);
            }
        }
        // Replace a number by a hostile value.
        1 | 2 => {
            let s = String::from_utf8_lossy(&t).to_string();
            let nums: Vec<(usize, usize)> = number_spans(&s);
            if !nums.is_empty() {
                let (a, b) = nums[pick(g, nums.len())];
                let rep = NUMBERS[pick(g, NUMBERS.len())];
                let mut out = s[..a].to_string();
                out.push_str(rep);
                out.push_str(&s[b..]);
                t = out.into_bytes();
            }
        }
        // Duplicate a line (a duplicated key).
        3 => {
            let s = String::from_utf8_lossy(&t).to_string();
            let lines: Vec<&str> = s.lines().collect();
            let k = pick(g, lines.len());
            let mut out: Vec<&str> = lines.clone();
            out.insert(k, lines[k]);
            t = out.join("\n").into_bytes();
        }
        // Truncate.
        4 => {
            let n = pick(g, t.len());
            t.truncate(n);
        }
        // Overwrite a few bytes with random ones.
        5 => {
            for _ in 0..1 + pick(g, 4) {
                let i = pick(g, t.len());
                t[i] = (g.next_f64() * 256.0) as u8;
            }
        }
        // Scale every number by a huge factor (a part 1e12 across).
        _ => {
            let s = String::from_utf8_lossy(&t).to_string();
            let mut out = String::new();
            let mut last = 0;
            for (a, b) in number_spans(&s) {
                out.push_str(&s[last..a]);
                match s[a..b].parse::<f64>() {
                    Ok(x) => out.push_str(&format!("{}", x * 1e12)),
                    Err(_) => out.push_str(&s[a..b]),
                }
                last = b;
            }
            out.push_str(&s[last..]);
            t = out.into_bytes();
        }
    }
    t
}

/// Byte ranges of the decimal numbers in `s`.
fn number_spans(s: &str) -> Vec<(usize, usize)> {
    let b = s.as_bytes();
    let mut v = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() && (i == 0 || !b[i - 1].is_ascii_alphanumeric()) {
            let a = if i > 0 && b[i - 1] == b'-' { i - 1 } else { i };
            let mut j = i;
            while j < b.len() && (b[j].is_ascii_digit() || b"._eE+-".contains(&b[j])) {
                j += 1;
            }
            v.push((a, j));
            i = j;
        } else {
            i += 1;
        }
    }
    v
}

/// The readers, in process: they must return, never panic.
/// A reader that takes longer than this on one small input is kept too:
/// every reader must answer in bounded time.
const SLOW_READ: Duration = Duration::from_secs(5);

fn read_all_ways(name: &str, bytes: &[u8]) {
    let text = String::from_utf8_lossy(bytes).to_string();
    let start = Instant::now();
    let r = std::panic::catch_unwind(|| {
        let _ = onejoc::part::parse_part(name, &text, "fuzz");
        let _ = onejoc::plan::file::parse_plan(name, &text);
        use onejoc::part::import::{Format, ImportOptions, import};
        let o = ImportOptions::default();
        let _ = import(text.as_bytes(), Format::Svg, &o);
        let _ = import(bytes, Format::Dxf, &o);
    });
    if r.is_err() {
        keep_failure(name, bytes);
        panic!("a reader panicked on {name} (kept in target/fuzz-failures)");
    }
    if start.elapsed() > SLOW_READ {
        let kept = keep_failure(name, bytes);
        panic!(
            "the readers took {:.1} s on a mutated {name} (kept in {})",
            start.elapsed().as_secs_f64(),
            kept.display()
        );
    }
}

fn keep_failure(name: &str, bytes: &[u8]) -> PathBuf {
    let dir = Path::new("target/fuzz-failures");
    let _ = std::fs::create_dir_all(dir);
    let ext = Path::new(name)
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("toml");
    let n = std::fs::read_dir(dir).map_or(0, |d| d.count());
    let p = dir.join(format!("case{n}.{ext}"));
    let _ = std::fs::write(&p, bytes);
    p
}

/// Run the binary with `args` under a time bound and a memory bound (4 GiB
/// of address space); check how it ended.
fn run(args: &[String], what: &str) {
    run_on(args, what, None);
}

/// [`run`], keeping `input` (the mutated file the command reads) beside
/// the command line when it fails.
fn run_on(args: &[String], what: &str, input: Option<&Path>) {
    let bin = env!("CARGO_BIN_EXE_onejoc");
    let start = Instant::now();
    let mut cmd = Command::new("sh");
    cmd.arg("-c")
        .arg("ulimit -v 4194304; exec \"$@\"")
        .arg("sh")
        .arg(bin)
        .args(args)
        .env("NO_COLOR", "1");
    let out = assert_cmd::Command::from_std(cmd)
        .timeout(Duration::from_secs(60))
        .output()
        .unwrap();
    let code = out.status.code();
    let stderr = String::from_utf8_lossy(&out.stderr);
    // 3 is `check`'s "no longer orients", said on stdout.
    let said = match code {
        Some(3) => !out.stdout.is_empty(),
        _ => !stderr.trim().is_empty(),
    };
    let ok = matches!(code, Some(0..=3)) && (code == Some(0) || said);
    if !ok {
        let mut args = args.to_vec();
        if let Some(f) = input
            && let Ok(b) = std::fs::read(f)
        {
            let kept = keep_failure(&f.display().to_string(), &b);
            for a in &mut args {
                if Path::new(a.as_str()) == f {
                    *a = kept.display().to_string();
                }
            }
        }
        let p = keep_failure("args.args", args.join("\n").as_bytes());
        panic!(
            "{what}: onejoc {} ended with {code:?} after {:.1} s (kept in {}): {stderr}",
            args.join(" "),
            start.elapsed().as_secs_f64(),
            p.display()
        );
    }
}

/// The subcommands a file can be given to.
fn commands_for(path: &Path, is_plan: bool) -> Vec<Vec<String>> {
    let p = path.display().to_string();
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    let tmp = std::env::temp_dir().join("onejoc-fuzz-out");
    let t = tmp.display().to_string();
    if is_plan {
        vec![
            s(&["check", &p]),
            s(&["simulate", "--plan", &p, "--trials", "20"]),
            s(&["render", "--plan", &p, "--step", "3"]),
            s(&["export", "--plan", &p, "--out", &t, "--force"]),
        ]
    } else {
        vec![
            s(&["analyze", &p]),
            s(&["plan", &p, "--json"]),
            s(&["simulate", &p, "--trials", "20"]),
            s(&["render", &p, "--step", "2"]),
        ]
    }
}

#[test]
fn the_readers_survive_random_bytes_and_mutated_files() {
    let mut g = Lcg::new(seed());
    let files = corpus();
    assert!(files.len() >= 20, "{}", files.len());
    let deadline = Instant::now() + Duration::from_secs(long_secs());
    let mut cases = 0;
    loop {
        // Random bytes, of random length.
        let n = (g.next_f64() * 600.0) as usize;
        let bytes: Vec<u8> = (0..n).map(|_| (g.next_f64() * 256.0) as u8).collect();
        read_all_ways("random.toml", &bytes);
        // Every shipped file with one mutation.
        for (p, b) in &files {
            let m = mutate(&mut g, b);
            read_all_ways(&p.display().to_string(), &m);
            cases += 2;
        }
        if Instant::now() >= deadline && cases >= 1000 {
            break;
        }
    }
    eprintln!("{cases} reader cases");
}

#[test]
fn every_subcommand_survives_mutated_files() {
    let mut g = Lcg::new(seed() ^ 0x5eed);
    let dir = tempfile::tempdir().unwrap();
    // Small inputs for the fast set (the debug binary plans them quickly).
    let files: Vec<(PathBuf, Vec<u8>)> = corpus()
        .into_iter()
        .filter(|(p, _)| {
            let s = p.display().to_string();
            long_secs() > 0
                || s.contains("right_triangle")
                || s.contains("rectangle")
                || s.contains("square.toml")
                || s.contains("plate.dxf")
                || s.contains("bracket.svg")
        })
        .collect();
    let deadline = Instant::now() + Duration::from_secs(long_secs());
    let mut runs = 0;
    loop {
        for (p, b) in &files {
            let m = mutate(&mut g, b);
            let is_plan = p.starts_with("plans");
            let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("toml");
            // A mutated plan names its part relative to plans/: keep it there.
            let target = if is_plan {
                PathBuf::from(format!("plans/.fuzz-{}.toml", std::process::id()))
            } else {
                dir.path().join(format!("m.{ext}"))
            };
            std::fs::write(&target, &m).unwrap();
            let cmds: Vec<Vec<String>> = if ext == "toml" {
                commands_for(&target, is_plan)
            } else {
                vec![vec![
                    "import".into(),
                    target.display().to_string(),
                    "-o".into(),
                    dir.path().join("out.toml").display().to_string(),
                    "--force".into(),
                ]]
            };
            // The fast set runs one command per file; the long mode all.
            let k = (g.next_f64() * cmds.len() as f64) as usize % cmds.len();
            for (i, c) in cmds.iter().enumerate() {
                if long_secs() > 0 || i == k {
                    run_on(c, &format!("mutated {}", p.display()), Some(&target));
                    runs += 1;
                }
            }
            if is_plan {
                let _ = std::fs::remove_file(&target);
            }
        }
        if Instant::now() >= deadline && runs >= 30 {
            break;
        }
    }
    eprintln!("{runs} runs");
}

/// Flag values in and out of their ranges.
const VALUES: &[&str] = &[
    "0", "-0", "-1", "1e-300", "1e-9", "0.5", "5", "20", "1e9", "1e300", "nan", "inf", "-inf", "",
    "abc", "1,2", "-90,90", "1e400",
];

const FLAGS: &[&str] = &[
    "--belt-speed",
    "--push-speed",
    "--tilt-speed",
    "--fence-length",
    "--rolling-pivot",
    "--min-range",
    "--tilt-cap",
    "--center-radius",
    "--max-states",
    "--push-range",
];

#[test]
fn every_flag_survives_values_in_and_out_of_range() {
    let mut g = Lcg::new(seed() ^ 0xf1a9);
    let deadline = Instant::now() + Duration::from_secs(long_secs());
    let part = "parts/right_triangle.toml".to_string();
    let mut runs = 0;
    loop {
        let pick = |g: &mut Lcg, n: usize| (g.next_f64() * n as f64) as usize % n;
        let f = FLAGS[pick(&mut g, FLAGS.len())];
        let v = VALUES[pick(&mut g, VALUES.len())];
        let flag = format!("{f}={v}");
        let sim = [
            ("--trials", &["0", "1", "-5", "1e9", "x"][..]),
            ("--push-noise-deg", &["0", "-1", "nan", "1e300", "400"][..]),
            ("--sample-rate", &["0", "1e-300", "1e9", "nan", "50"][..]),
        ];
        let (sf, sv) = sim[pick(&mut g, sim.len())];
        let sval = sv[pick(&mut g, sv.len())];
        let import_flags = [
            "--tolerance",
            "--scale",
            "--dpi",
            "--pick",
            "--units",
            "--layer",
            "--id",
        ];
        let drawings = [
            "parts/bracket.svg",
            "parts/plate.dxf",
            "tests/cad/openscad/polygons.dxf",
        ];
        let import = vec![
            "import".into(),
            drawings[pick(&mut g, drawings.len())].into(),
            format!("{}={v}", import_flags[pick(&mut g, import_flags.len())]),
        ];
        let cmds: Vec<Vec<String>> = vec![
            import,
            vec!["plan".into(), part.clone(), flag.clone()],
            vec![
                "simulate".into(),
                part.clone(),
                "--trials".into(),
                "20".into(),
                flag.clone(),
            ],
            vec!["render".into(), part.clone(), flag.clone()],
            match sf {
                "--sample-rate" => vec![
                    "plan".into(),
                    part.clone(),
                    "--trajectory".into(),
                    std::env::temp_dir()
                        .join("onejoc-fuzz-t.csv")
                        .display()
                        .to_string(),
                    "--force".into(),
                    format!("{sf}={sval}"),
                ],
                _ => vec![
                    "simulate".into(),
                    part.clone(),
                    format!("{sf}={sval}"),
                    "--trials".into(),
                    "20".into(),
                ],
            },
        ];
        let which = pick(&mut g, cmds.len());
        for (i, c) in cmds.iter().enumerate() {
            if long_secs() > 0 || i == which || runs < 8 {
                run(c, "flags");
                runs += 1;
            }
        }
        if Instant::now() >= deadline && runs >= 80 {
            break;
        }
    }
    eprintln!("{runs} runs");
}

#[test]
fn the_kept_regression_cases_still_pass() {
    let Ok(rd) = std::fs::read_dir("tests/fuzz_cases") else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        let bytes = std::fs::read(&p).unwrap();
        match p.extension().and_then(|e| e.to_str()) {
            Some("md") => {}
            Some("args") => {
                let args: Vec<String> = String::from_utf8_lossy(&bytes)
                    .lines()
                    .map(str::to_string)
                    .collect();
                run(&args, &p.display().to_string());
            }
            Some("dxf" | "svg") => {
                read_all_ways(&p.display().to_string(), &bytes);
                let out = std::env::temp_dir().join("onejoc-fuzz-import.toml");
                run(
                    &[
                        "import".into(),
                        p.display().to_string(),
                        "-o".into(),
                        out.display().to_string(),
                        "--force".into(),
                    ],
                    &p.display().to_string(),
                );
            }
            _ => read_all_ways(&p.display().to_string(), &bytes),
        }
    }
}
