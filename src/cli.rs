//! Command-line definitions (clap).

use std::path::PathBuf;

use clap::{Parser, Subcommand};

/// Plan and debug sensorless part orienting with a one-joint fence over a
/// conveyor.
///
/// With no subcommand, opens the dashboard on PART (or on the bundled right
/// triangle).
#[derive(Debug, Parser)]
#[command(name = "onejoc", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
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
}
