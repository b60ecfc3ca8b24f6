//! The `onejoc` binary: parse the command line, dispatch, map errors to exit
//! codes (0 success, 1 bad input or failure, 2 usage, 3 a checked plan no
//! longer orients the part).

use std::io::IsTerminal;
use std::process::ExitCode;

use clap::Parser;
use miette::{Diagnostic, GraphicalReportHandler, GraphicalTheme};

use onejoc::mechanics::PushFunction;
use onejoc::part::{PartFileError, load_part};
use onejoc::report;

mod cli;

use cli::{Cli, Command};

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
    eprintln!("{out}");
}

enum Failure {
    Part(PartFileError),
    Message(String),
}

impl From<PartFileError> for Failure {
    fn from(e: PartFileError) -> Self {
        Failure::Part(e)
    }
}

/// Print to stdout; a closed pipe (`onejoc ... | head`) is not an error.
fn out(s: &str) -> Result<(), Failure> {
    use std::io::Write;
    let mut o = std::io::stdout().lock();
    match o.write_all(s.as_bytes()).and_then(|_| o.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(Failure::Message(format!("cannot write output: {e}"))),
    }
}

fn analyze(path: &std::path::Path, json: bool) -> Result<(), Failure> {
    let part = load_part(path)?;
    let pf = PushFunction::from_part(&part)
        .map_err(|e| Failure::Message(format!("{}: {e}", path.display())))?;
    let a = report::analysis(&part, &pf);
    if json {
        let s = serde_json::to_string_pretty(&a).map_err(|e| Failure::Message(e.to_string()))?;
        out(&format!("{s}\n"))?;
    } else {
        out(&report::analysis_text(&a))?;
    }
    Ok(())
}

fn run(cli: Cli) -> Result<ExitCode, Failure> {
    match cli.command {
        Some(Command::Analyze { part, json }) => analyze(&part, json).map(|_| ExitCode::SUCCESS),
        None => {
            let part = onejoc::default_part();
            let pf = PushFunction::from_part(&part).map_err(|e| Failure::Message(e.to_string()))?;
            out(&report::analysis_text(&report::analysis(&part, &pf)))?;
            out("\n(the interactive dashboard is coming; run `onejoc --help` for the commands)\n")?;
            Ok(ExitCode::SUCCESS)
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(code) => code,
        Err(Failure::Part(e)) => {
            print_diagnostic(&e);
            ExitCode::from(1)
        }
        Err(Failure::Message(m)) => {
            eprintln!("error: {m}");
            ExitCode::from(1)
        }
    }
}
