//! The metrics of the running maneuver as they become known: the maneuver's own metrics (the same functions as
//! its subcommand) computed on the run as it stood at the playhead, as labelled rows for the panel.

use dorsal_core::engine::RunResult;
use dorsal_core::maneuvers::{mission, turn};

use super::choice::ManeuverChoice;

pub use dorsal_core::maneuvers::standard::MetricRow;

/// Shortest run (s) whose metrics are shown: before it every metric is still unknown.
pub const MIN_SPAN_S: f64 = 0.5;

/// The metrics of `choice`'s standard maneuver known at `t_s` of `run` (the catalogue's live rows, computed on the
/// run as it stood then); `None` (a maneuver file, or a maneuver the user took over) or a free run shows a
/// mission's rows when it has waypoints, else the turn metrics without the circle fit.
pub fn live_metrics(choice: Option<&ManeuverChoice>, run: &RunResult, t_s: f64) -> Vec<MetricRow> {
    let run = run.until(t_s);
    if run.end_time_s < MIN_SPAN_S {
        return Vec::new();
    }
    match choice.and_then(ManeuverChoice::standard) {
        Some(standard) => standard.live_rows(&run),
        None if run.maneuver.mission().is_some() => mission::live_rows(&run),
        None => turn::live_rows(&run, false),
    }
}
