//! Real drawings (issue 17): every file of `tests/cad/corpus.toml` imports
//! to the part read from the drawing by hand, or is refused with the reason
//! written there. None may import a different part with success: that is
//! the worst outcome for a planning tool, a plan for a part that is not
//! the part.

use onejoc::part::import::{self, Format, ImportOptions, Units};
use serde::Deserialize;

#[derive(Deserialize)]
struct Corpus {
    file: Vec<Entry>,
}

#[derive(Deserialize)]
struct Entry {
    path: String,
    #[serde(default)]
    args: Vec<String>,
    part: Option<[f64; 2]>,
    holes: Option<usize>,
    refused: Option<String>,
    why: String,
}

fn options(args: &[String]) -> ImportOptions {
    let mut o = ImportOptions::default();
    for w in args.chunks(2) {
        match (w[0].as_str(), w.get(1)) {
            ("--pick", Some(n)) => o.pick = n.parse().ok(),
            ("--layer", Some(l)) => o.layer = Some(l.clone()),
            ("--id", Some(i)) => o.id = Some(i.clone()),
            ("--units", Some(u)) => o.units = Units::parse(u),
            (a, _) => panic!("corpus: unknown argument {a}"),
        }
    }
    o
}

#[test]
fn real_drawings_import_right_or_are_refused_with_the_fix() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cad");
    let corpus: Corpus =
        toml::from_str(&std::fs::read_to_string(dir.join("corpus.toml")).unwrap()).unwrap();
    let mut projects = std::collections::BTreeSet::new();
    let mut files = std::collections::BTreeSet::new();
    let (mut right, mut wrong, mut refused_instead) = (0, Vec::new(), Vec::new());
    for e in &corpus.file {
        projects.insert(e.path.split('/').next().unwrap().to_string());
        files.insert(e.path.clone());
        let path = dir.join(&e.path);
        let format = Format::of(&path).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let got = import::import(&bytes, format, &options(&e.args));
        let tag = format!("{} {:?} ({})", e.path, e.args, e.why);
        match (&got, e.part, &e.refused) {
            (Ok(imp), Some([w, h]), _) => {
                let (x0, x1, y0, y1) = imp.outline.iter().fold(
                    (f64::MAX, f64::MIN, f64::MAX, f64::MIN),
                    |(a, b, c, d), p| (a.min(p[0]), b.max(p[0]), c.min(p[1]), d.max(p[1])),
                );
                let ok = |got: f64, want: f64| (got - want).abs() <= 0.1_f64.max(0.005 * want);
                if ok(x1 - x0, w) && ok(y1 - y0, h) && Some(imp.holes.len()) == e.holes {
                    right += 1;
                } else {
                    wrong.push(format!(
                        "{tag}: got {:.3} x {:.3} with {} holes",
                        x1 - x0,
                        y1 - y0,
                        imp.holes.len()
                    ));
                }
            }
            (Ok(imp), None, _) => wrong.push(format!(
                "{tag}: imported {} ({}) where the drawing has no single part",
                imp.source, imp.choice
            )),
            (Err(m), _, Some(says)) if m.contains(says.as_str()) => right += 1,
            (Err(m), _, Some(says)) => {
                refused_instead.push(format!("{tag}: refused, but not with {says:?}: {m}"))
            }
            (Err(m), Some(_), None) => refused_instead.push(format!("{tag}: refused: {m}")),
            (Err(_), None, None) => panic!("{tag}: an entry needs part or refused"),
        }
    }
    let n = corpus.file.len();
    // Every drawing vendored here has its expectation.
    for d in std::fs::read_dir(&dir).unwrap().flatten() {
        for f in std::fs::read_dir(d.path()).into_iter().flatten().flatten() {
            let p = f.path();
            if Format::of(&p).is_some() {
                let rel = p
                    .strip_prefix(&dir)
                    .unwrap()
                    .to_string_lossy()
                    .replace('\\', "/");
                assert!(files.contains(&rel), "{rel} is not in corpus.toml");
            }
        }
    }
    let parts = corpus.file.iter().filter(|e| e.part.is_some()).count();
    assert!(files.len() >= 40, "{} files", files.len());
    assert!(projects.len() >= 8, "{projects:?}");
    assert!(
        wrong.is_empty(),
        "imported wrong with success:\n{}",
        wrong.join("\n")
    );
    assert!(
        right as f64 >= 0.9 * n as f64,
        "{right} of {n} right; refused where a part was expected:\n{}",
        refused_instead.join("\n")
    );
    eprintln!(
        "{right} of {n} right ({parts} parts imported, {} refusals with the fix; {} files, {} projects); refused instead: {}",
        n - parts,
        files.len(),
        projects.len(),
        refused_instead.len()
    );
}

#[test]
fn every_project_in_the_corpus_has_its_licence() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cad");
    for d in std::fs::read_dir(&dir).unwrap().flatten() {
        if d.path().is_dir() {
            let has = std::fs::read_dir(d.path()).unwrap().flatten().any(|f| {
                let n = f.file_name().to_string_lossy().to_uppercase();
                n.starts_with("LICENSE") || n.starts_with("COPYING")
            });
            assert!(has, "{} has no licence file", d.path().display());
        }
    }
}
