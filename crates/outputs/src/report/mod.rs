//! `dorsal report`: the thesis's studies (chapters 4–5, Appendix A, Table 5) and the standard maneuvers regenerated as
//! PNG plots and a Markdown report, for the physically consistent default model and the thesis as published, side by
//! side.

pub mod error;
pub mod fins;
pub mod maneuvers;
pub mod markdown;
pub mod ocean;
pub mod plots;
pub mod stability;
pub mod studies;
pub mod style;
pub mod tank;
pub mod waves;

use std::path::Path;

use rayon::prelude::*;

use crate::output::AtomicDir;
use studies::{run_studies, Studies, StudyGrid};

pub use error::{ReportError, Result};

/// The two models every study runs for: the default (strip-theory sign) and the thesis as published.
pub const PRESETS: [&str; 2] = ["remus100-trakht2019", "remus100-trakht2019-published"];

/// Runs every study for both models.
pub fn run_all(grid: &StudyGrid) -> Result<Vec<Studies>> {
    Ok(PRESETS
        .par_iter()
        .map(|p| run_studies(p, grid))
        .collect::<Result<Vec<_>, _>>()?)
}

/// Writes the report (`report.md` and its PNG figures) into `dir`, each file atomically; returns the studies.
pub fn write_report(target: &Path, grid: &StudyGrid) -> Result<Vec<Studies>> {
    // The whole report is written into a staging directory, reserved before any work, and put in place at the end.
    let staged = AtomicDir::reserve(target, "--out")?;
    let all = write_files(staged.path(), grid).map_err(|e| staged.error(&e))?;
    staged.commit()?;
    Ok(all)
}

/// Writes the report's files into `dir`.
fn write_files(dir: &Path, grid: &StudyGrid) -> Result<Vec<Studies>> {
    let all = run_all(grid)?;
    let refs: Vec<&Studies> = all.iter().collect();
    let maneuvers = PRESETS
        .par_iter()
        .map(|p| maneuvers::run_maneuver_studies(p))
        .collect::<Result<Vec<_>, _>>()?;
    let maneuver_refs: Vec<&maneuvers::ManeuverStudies> = maneuvers.iter().collect();
    maneuvers::zigzag_figure(&dir.join("zigzag.png"), &maneuver_refs)?;
    maneuvers::pullout_spiral_figure(&dir.join("pullout_spiral.png"), &maneuver_refs)?;
    maneuvers::depth_figure(&dir.join("depth.png"), &maneuver_refs)?;
    let oceans = PRESETS
        .par_iter()
        .map(|p| ocean::run_ocean_studies(p))
        .collect::<Result<Vec<_>, _>>()?;
    let ocean_refs: Vec<&ocean::OceanStudies> = oceans.iter().collect();
    ocean::figure_ocean(&dir.join("currents_guidance.png"), &ocean_refs)?;
    let loci = PRESETS
        .par_iter()
        .map(|p| stability::root_locus(p))
        .collect::<Result<Vec<_>>>()?;
    stability::root_locus_figure(&dir.join("root_locus.png"), &loci)?;
    let sweeps = PRESETS
        .par_iter()
        .map(|p| stability::fin_sweeps(p))
        .collect::<Result<Vec<_>>>()?;
    stability::fin_sweeps_figure(&dir.join("fin_area_angle.png"), &sweeps)?;
    let sensitivity = stability::turn_sensitivity()?;
    stability::tornado_figure(&dir.join("tornado.png"), &sensitivity)?;
    let mut bands = Vec::new();
    for p in PRESETS {
        bands.extend(stability::gain_bands(p)?);
    }
    let models = ["remus100-prestero2001", "remus100-prestero2001-table"]
        .into_iter()
        .map(stability::model_summary)
        .collect::<Result<Vec<_>>>()?;
    plots::circles(&dir.join("circles.png"), &refs)?;
    plots::rudder_summary(&dir.join("rudder_summary.png"), &refs)?;
    plots::force_balance(&dir.join("force_balance.png"), &refs)?;
    plots::yaw_rate_histories(&dir.join("yaw_rate_histories.png"), &refs)?;
    for s in &all {
        plots::fin_location(
            &dir.join(format!("fin_location_{}.png", s.preset)),
            s,
            &plots::STEADY_METRICS,
        )?;
        plots::fin_angle_maps(&dir.join(format!("fin_angle_maps_{}.png", s.preset)), s)?;
        plots::fin_location(
            &dir.join(format!("transient_{}.png", s.preset)),
            s,
            &plots::TRANSIENT_METRICS,
        )?;
    }
    let tank = tank::run_tank_studies()?;
    let fin_studies = fins::run_fin_studies()?;
    fins::fins_figure(&dir.join("fins.png"), &fin_studies)?;
    tank::tank_figure(&dir.join("tank.png"), &tank)?;
    tank::amplitude_figure(&dir.join("tank_amplitude.png"), &tank)?;
    let wave_studies = waves::run_wave_studies()?;
    waves::waves_figure(&dir.join("waves.png"), &wave_studies)?;
    let text = markdown::report(&refs)
        + "\n"
        + &maneuvers::markdown(&maneuver_refs)
        + "\n"
        + &ocean::markdown(&ocean_refs)
        + "\n"
        + &stability::markdown(&loci)?
        + &stability::markdown_more(&sensitivity, &bands, &models)?
        + "\n"
        + &tank::markdown(&tank)
        + "\n"
        + &fins::markdown(&fin_studies)
        + "\n"
        + &waves::markdown(&wave_studies);
    std::fs::write(dir.join("report.md"), dorsal_core::format::tidy_numbers(&text))
        .map_err(|e| ReportError::Write(format!("cannot write report.md: {e}")))?;
    Ok(all)
}
