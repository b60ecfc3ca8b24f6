//! Hot-reload latency: from the moment a save completes to the moment the
//! new frame is drawn, through a real notify watcher, for three kinds of
//! save and two part sizes. `cargo bench --bench reload_latency`.

use std::sync::mpsc;
use std::time::{Duration, Instant};

use onejoc::part::samples::wobbly_circle;
use onejoc::plan::PlanOptions;
use onejoc::tui::app::{App, Effect, Init, Msg};
use onejoc::tui::jobs::{Cancel, Job};
use onejoc::tui::view;
use ratatui::Terminal;
use ratatui::backend::TestBackend;

fn part_text(n: usize, k: usize) -> String {
    // A different but valid part each save: the lobes' phase moves.
    let v = wobbly_circle(n, 9, k as u64);
    let body: Vec<String> = v.iter().map(|[x, y]| format!("[{x:.6}, {y:.6}]")).collect();
    format!("name = \"save {k}\"\nvertices = [{}]\n", body.join(", "))
}

fn pct(v: &mut [Duration], p: f64) -> Duration {
    v.sort();
    v[((v.len() as f64 - 1.0) * p).round() as usize]
}

fn main() {
    let filter: Option<String> = std::env::args().skip(1).find(|a| !a.starts_with("--"));
    println!("kind | vertices | saves | p50 | p95 | max | reloads");
    for n in [3usize, 1000] {
        for kind in ["in-place", "rename", "delete+recreate"] {
            if filter.as_ref().is_some_and(|f| !kind.contains(f.as_str())) {
                continue;
            }
            let dir = tempfile::tempdir().unwrap();
            let path = dir.path().join("part.toml");
            let first = if n == 3 {
                "vertices = [[0, 0], [60, 0], [0, 30]]\n".to_string()
            } else {
                part_text(n, 0)
            };
            std::fs::write(&path, &first).unwrap();
            let part = onejoc::part::load_part(&path).unwrap();
            let mut app =
                onejoc::tui::open(Init::new(part, Some(path.clone()), PlanOptions::default()))
                    .unwrap();
            assert_eq!(app.part_text.as_deref(), Some(first.as_str()));
            let (tx, rx) = mpsc::channel();
            let _w = onejoc::watch::watch_files(Some(path.clone()), None, false, move |e| {
                tx.send(onejoc::tui::app::Msg::of_watch(e)).is_ok()
            });
            let Ok(mut term) = Terminal::new(TestBackend::new(200, 60));
            std::thread::sleep(Duration::from_millis(100));
            let mut lat = Vec::new();
            for k in 1..=100 {
                let text = if n == 3 {
                    format!(
                        "name = \"save {k}\"\nvertices = [[0, 0], [{}, 0], [0, 30]]\n",
                        50 + k
                    )
                } else {
                    part_text(n, k)
                };
                let want = format!("save {k}");
                match kind {
                    "in-place" => std::fs::write(&path, &text).unwrap(),
                    "rename" => {
                        let tmp = dir.path().join(".part.toml.swp~");
                        std::fs::write(&tmp, &text).unwrap();
                        std::fs::rename(&tmp, &path).unwrap();
                    }
                    _ => {
                        std::fs::remove_file(&path).unwrap();
                        std::fs::write(&path, &text).unwrap();
                    }
                }
                let t0 = Instant::now();
                let deadline = t0 + Duration::from_secs(5);
                // The new part's plan on screen: the planning job is run
                // here, as the runner's worker would (the stable-push
                // analysis that follows it is not waited for).
                while (app.part.name != want || app.planning) && Instant::now() < deadline {
                    if let Ok(m) = rx.recv_timeout(Duration::from_millis(100)) {
                        plan_now(&mut app, m);
                    }
                }
                term.draw(|f| view(&app, f)).unwrap();
                lat.push(t0.elapsed());
                // Let the burst end before the next save.
                std::thread::sleep(Duration::from_millis(60));
                while let Ok(m) = rx.try_recv() {
                    plan_now(&mut app, m);
                }
            }
            let reloads = app.reloads;
            println!(
                "{kind} | {n} | {} | {:.1} ms | {:.1} ms | {:.1} ms | {reloads}",
                lat.len(),
                pct(&mut lat, 0.5).as_secs_f64() * 1e3,
                pct(&mut lat, 0.95).as_secs_f64() * 1e3,
                pct(&mut lat, 1.0).as_secs_f64() * 1e3
            );
        }
    }
}

/// Update `app` with `m`, running a planning job it asks for at once.
fn plan_now(app: &mut App, m: Msg) {
    for e in app.update(m) {
        if let Effect::Spawn(job @ Job::Plan(_)) = e {
            let back = job.run(&Cancel::default());
            app.update(back);
        }
    }
}
