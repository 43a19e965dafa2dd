//! `dorsal report`: the thesis's studies for both models, as PNG plots and a Markdown report.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

use crate::report::studies::StudyGrid;
use crate::report::write_report;

/// Flags of `dorsal report`.
#[derive(Debug, Clone, Args)]
pub struct ReportArgs {
    /// Directory for report.md and its figures (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// A small grid (3 rudder angles, 3 fin angles, 4 positions): the same report structure, in seconds.
    #[arg(long)]
    pub quick: bool,
}

/// Runs `dorsal report`.
pub fn run(args: &ReportArgs) -> Result<()> {
    let grid = if args.quick {
        StudyGrid::quick()
    } else {
        StudyGrid::full()
    };
    let started = std::time::Instant::now();
    write_report(&args.out, &grid)?;
    eprintln!(
        "report written to {} in {:.1} s",
        args.out.join("report.md").display(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
