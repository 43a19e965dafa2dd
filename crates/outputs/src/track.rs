//! What every recording format takes from a finished run: its [`Track`] (times, states, controls, forces, the
//! fin's erected fraction), the force families it has, the fins it shows, the model that draws it and the
//! vehicle's attitude as a quaternion. Shared by the rerun recordings ([`crate::record`]) and the MCAP logs
//! (`crate::mcap`), so that both show the same thing.

use nalgebra::UnitQuaternion;

use crate::mesh::{self, FinMount};
use dorsal_core::engine::RunResult;
use dorsal_core::maneuvers::LabelledRun;
use dorsal_core::model::forces::{Controls, Family, ForceBreakdown};
use dorsal_core::model::motion::{Dof, FinnedModel, Model, State};

/// How a maneuver's runs are laid out in a recording (`without_fin`: `--compare`'s runs without the fin): each run
/// with its label (its own, or `with_fin/LABEL` and `without_fin/LABEL` in a comparison) and its prefix (empty for a
/// single run, which goes at the root; else the label).
pub fn laid_out<'a>(
    runs: &'a [LabelledRun],
    without_fin: Option<&'a [LabelledRun]>,
) -> Vec<(String, String, &'a LabelledRun)> {
    let single = runs.len() == 1 && without_fin.is_none();
    let groups = std::iter::once(("with_fin", runs)).chain(without_fin.map(|r| ("without_fin", r)));
    let mut out = Vec::new();
    for (group, group_runs) in groups {
        for r in group_runs {
            let label = if without_fin.is_some() {
                format!("{group}/{}", r.label)
            } else {
                r.label.clone()
            };
            let prefix = if single { String::new() } else { label.clone() };
            out.push((label, prefix, r));
        }
    }
    out
}

/// The force families the model has: every one, the ventral fin's only where the vehicle has that fin, the waves'
/// only in `waves`.
pub fn families(model: &Model, waves: bool) -> Vec<Family> {
    Family::ALL
        .into_iter()
        .filter(|&f| match f {
            Family::VentralFin => model.coefficients.has_ventral_fin,
            Family::FroudeKrylov | Family::Diffraction => waves,
            _ => true,
        })
        .collect()
}

/// The fins shown: the four tail fins, and the dorsal (and ventral) fin when deployed.
pub fn fin_mounts(model: &Model) -> Vec<FinMount> {
    mesh::fin_mounts(&model.vehicle)
        .into_iter()
        .filter(|m| match m.name {
            "dorsal" => model.coefficients.dorsal.is_some(),
            "ventral" => model.coefficients.ventral.is_some(),
            _ => true,
        })
        .collect()
}

/// The model that draws a run: the erected one if the fin was erected at any sample, else the retracted one.
pub fn display_model<'a>(models: &'a FinnedModel, run: &RunResult) -> &'a Model {
    let erected = run.samples.iter().any(|s| s.fin_fraction > 0.0);
    models.nearest(if erected { 1.0 } else { 0.0 })
}

/// The vehicle's attitude as the world-from-body rotation (Euler angles φ, θ, ψ in the z-y-x order, NED world,
/// FRD body).
pub fn world_from_body(state: &State) -> UnitQuaternion<f64> {
    let a = state.attitude_rad;
    UnitQuaternion::from_euler_angles(a.x, a.y, a.z)
}

/// A sampled maneuver to record: times with the state, controls and forces at each.
#[derive(Debug, Clone)]
pub struct Track {
    /// Sample times (s).
    pub times_s: Vec<f64>,
    /// States.
    pub states: Vec<State>,
    /// Controls in force at each sample.
    pub controls: Vec<Controls>,
    /// Force breakdown at each sample.
    pub forces: Vec<ForceBreakdown>,
    /// Erected fraction of the dorsal fin's span at each sample (its mesh's span follows it).
    pub fin_fractions: Vec<f64>,
    /// Degrees of freedom: a 6-DOF track also has each family's Z, K and M series.
    pub dof: Dof,
}

impl Track {
    /// Whether the track ran in waves (its breakdowns have the waves' families).
    pub fn in_waves(&self) -> bool {
        self.forces.first().is_some_and(|b| b.has_waves)
    }

    /// The track of a finished run (the actual control angles, the fin at its erected fraction).
    pub fn of_run(models: &FinnedModel, run: &RunResult) -> Self {
        Self {
            times_s: run.samples.iter().map(|s| s.time_s).collect(),
            states: run.samples.iter().map(|s| s.state).collect(),
            controls: run.samples.iter().map(|s| s.actual).collect(),
            forces: (0..run.samples.len()).map(|i| run.forces_at(models, i)).collect(),
            fin_fractions: run.samples.iter().map(|s| s.fin_fraction).collect(),
            dof: run.maneuver.dof(),
        }
    }
}
