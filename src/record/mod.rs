//! Rerun recordings of maneuvers: the 3D scene (hull, fins, pose, trajectory, force arrows), the time series and the
//! run's parameters, with a default blueprint. Depends on the model and the maneuvers; nothing depends on it.
//!
//! Entity paths, under an optional prefix (`runs/rudder_10/...` in a sweep):
//! `world` (FRD axes), `world/trajectory`, `world/vehicle` (pose on the `sim_time` timeline, body axes),
//! `world/vehicle/hull`, `world/vehicle/fins/<fin>`, `world/vehicle/forces/<family>` (arrows in the body frame,
//! [`FORCE_ARROW_N_PER_M`] newtons per metre), `plots/motion`, `plots/forces/{X,Y,N}`, `info/parameters`.

use rerun::{RecordingStream, RecordingStreamResult};

use crate::maneuver::live::LiveSample;
use crate::maneuver::turn::Turn;
use crate::mesh::{self, FinMount};
use crate::model::forces::{Controls, Family, ForceBreakdown, Wrench};
use crate::model::motion::{Model, State};
use crate::model::table::coefficient_table;
use crate::style::{
    application_point, arrow_vector, family_color, DORSAL_COLOR, FIN_COLOR, FORCE_ARROW_N_PER_M, HULL_COLOR,
};

/// The timeline every sample is logged on (a duration, seconds from the rudder step).
pub const TIMELINE: &str = "sim_time";

/// Names of the motion series in `plots/motion`, in order, with their units.
pub const MOTION_SERIES: [&str; 9] = [
    "u (m/s)",
    "v (m/s)",
    "r (rad/s)",
    "yaw rate (deg/s)",
    "drift (deg)",
    "heading (deg)",
    "speed (m/s)",
    "rudder (deg)",
    "dorsal fin (deg)",
];

fn join(prefix: &str, path: &str) -> String {
    if prefix.is_empty() {
        path.to_string()
    } else {
        format!("{}/{path}", prefix.trim_end_matches('/'))
    }
}

fn rgb(c: [u8; 3]) -> rerun::Color {
    rerun::Color::from_rgb(c[0], c[1], c[2])
}

fn mesh3d(m: &mesh::Mesh, color: [u8; 3]) -> rerun::Mesh3D {
    rerun::Mesh3D::new(m.positions.clone())
        .with_vertex_normals(m.normals.clone())
        .with_triangle_indices(m.triangles.iter().map(|t| rerun::TriangleIndices::from(*t)))
        .with_albedo_factor(rerun::Rgba32::from_rgb(color[0], color[1], color[2]))
}

/// The default layout: the 3D scene beside the motion and force plots, and the parameters.
pub fn blueprint(prefix: &str) -> rerun::blueprint::Blueprint {
    use rerun::blueprint::{Blueprint, Horizontal, Spatial3DView, TextDocumentView, TimeSeriesView, Vertical};
    let scene = Spatial3DView::new("vehicle and trajectory").with_origin(join(prefix, "world"));
    let motion = TimeSeriesView::new("motion").with_origin(join(prefix, "plots/motion"));
    let forces_y = TimeSeriesView::new("Y forces (N)").with_origin(join(prefix, "plots/forces/Y"));
    let forces_n = TimeSeriesView::new("N moments (N·m)").with_origin(join(prefix, "plots/forces/N"));
    let text = TextDocumentView::new("parameters").with_origin(join(prefix, "info/parameters"));
    Blueprint::new(Horizontal::new([
        scene.into(),
        Vertical::new([motion.into(), forces_y.into(), forces_n.into(), text.into()]).into(),
    ]))
}

/// The run's parameters and derived coefficients as Markdown.
pub fn parameters_markdown(model: &Model, turn: &Turn) -> String {
    let v = &model.vehicle;
    let mut s = format!("# {}\n\n", v.name);
    s += &format!(
        "* rudder: {:+.2}°\n* dorsal fin: {}\n* {}-DOF, {:.1} s, sampled every {:.3} s\n* force arrows: {} N per m\n\n",
        turn.spec.rudder_deg,
        v.dorsal_fin.describe(),
        turn.spec.dof.count(),
        turn.spec.duration_s,
        turn.spec.sample_interval_s,
        FORCE_ARROW_N_PER_M
    );
    let m = &turn.metrics;
    s += &format!(
        "## Steady turn\n\n| metric | value |\n|---|---|\n| radius (fit) | {} m |\n| yaw rate | {:.3} deg/s |\n| drift | {:.3} deg |\n| surge | {:.4} m/s |\n\n",
        m.radius_m.map_or("—".to_string(), |r| format!("{r:.3}")),
        m.yaw_rate_deg_s,
        m.drift_deg,
        m.surge_m_s
    );
    s += "## Derived coefficients\n\n| coefficient | value | unit | Prestero |\n|---|---|---|---|\n";
    for e in coefficient_table(model) {
        let p = e.prestero.map_or("—".to_string(), |p| format!("{p}"));
        s += &format!("| {} | {:.5} | {} | {} |\n", e.key, e.value, e.unit, p);
    }
    s
}

/// Logs the static scene of a vehicle under `prefix`: axes, hull, fin meshes, series styles.
pub fn log_static_scene(rec: &RecordingStream, prefix: &str, model: &Model) -> RecordingStreamResult<()> {
    rec.log_static(join(prefix, "world"), &rerun::ViewCoordinates::FRD())?;
    rec.log_static(join(prefix, "world/vehicle"), &rerun::TransformAxes3D::new(0.25))?;
    rec.log_static(
        join(prefix, "world/vehicle/hull"),
        &mesh3d(&mesh::hull(&model.vehicle.hull), HULL_COLOR),
    )?;
    for mount in fin_mounts(model) {
        let color = if mount.name == "dorsal" {
            DORSAL_COLOR
        } else {
            FIN_COLOR
        };
        rec.log_static(
            join(prefix, &format!("world/vehicle/fins/{}", mount.name)),
            &mesh3d(&mesh::fin_plate(mount.chord_m, mount.span_m), color),
        )?;
    }
    for family in Family::ALL {
        rec.log_static(
            join(prefix, &format!("world/vehicle/forces/{}", family.key())),
            &rerun::Arrows3D::update_fields()
                .with_colors([rgb(family_color(family))])
                .with_labels([family.label()]),
        )?;
    }
    rec.log_static(
        join(prefix, "plots/motion"),
        &rerun::SeriesLines::new().with_names(MOTION_SERIES),
    )?;
    for axis in ["X", "Y", "N"] {
        rec.log_static(
            join(prefix, &format!("plots/forces/{axis}")),
            &rerun::SeriesLines::new()
                .with_names(Family::ALL.map(|f| f.label()))
                .with_colors(Family::ALL.map(|f| rgb(family_color(f)))),
        )?;
    }
    Ok(())
}

/// The fins shown: the four tail fins, and the dorsal fin when deployed.
fn fin_mounts(model: &Model) -> Vec<FinMount> {
    mesh::fin_mounts(&model.vehicle)
        .into_iter()
        .filter(|m| m.name != "dorsal" || model.coefficients.dorsal.is_some())
        .collect()
}

/// A sampled maneuver to record: times with the state, controls and forces at each.
#[derive(Debug, Clone, Default)]
pub struct Track {
    /// Sample times (s).
    pub times_s: Vec<f64>,
    /// States.
    pub states: Vec<State>,
    /// Controls in force at each sample.
    pub controls: Vec<Controls>,
    /// Force breakdown at each sample.
    pub forces: Vec<ForceBreakdown>,
}

impl Track {
    /// The track of a finished turn.
    pub fn of_turn(model: &Model, turn: &Turn) -> Self {
        Self {
            times_s: turn.samples().iter().map(|s| s.time_s).collect(),
            states: turn.samples().iter().map(|s| s.state).collect(),
            controls: vec![turn.controls(); turn.samples().len()],
            forces: (0..turn.samples().len()).map(|i| turn.forces_at(model, i)).collect(),
        }
    }

    /// The track of a live session.
    pub fn of_live(samples: &[LiveSample]) -> Self {
        Self {
            times_s: samples.iter().map(|s| s.time_s).collect(),
            states: samples.iter().map(|s| s.state).collect(),
            controls: samples.iter().map(|s| s.controls).collect(),
            forces: samples.iter().map(|s| s.forces).collect(),
        }
    }
}

/// Logs a finished turn under `prefix`: the static scene, then every sample in columns on [`TIMELINE`].
pub fn log_turn(rec: &RecordingStream, prefix: &str, model: &Model, turn: &Turn) -> RecordingStreamResult<()> {
    log_track(
        rec,
        prefix,
        model,
        &Track::of_turn(model, turn),
        &parameters_markdown(model, turn),
    )
}

/// Logs any track under `prefix` with a parameters document.
pub fn log_track(
    rec: &RecordingStream,
    prefix: &str,
    model: &Model,
    track: &Track,
    parameters: &str,
) -> RecordingStreamResult<()> {
    log_static_scene(rec, prefix, model)?;
    rec.log_static(
        join(prefix, "info/parameters"),
        &rerun::TextDocument::from_markdown(parameters),
    )?;
    let times = &track.times_s;
    let timeline = || [rerun::TimeColumn::new_duration_secs(TIMELINE, times.iter().copied())];
    let breakdowns = &track.forces;

    let positions: Vec<[f32; 3]> = track.states.iter().map(|s| s.position_m.cast::<f32>().into()).collect();
    rec.log_static(
        join(prefix, "world/trajectory"),
        &rerun::LineStrips3D::new([positions.clone()]).with_colors([rgb([40, 120, 220])]),
    )?;
    let rotations: Vec<rerun::Quaternion> = track
        .states
        .iter()
        .map(|s| {
            let a = s.attitude_rad;
            let q = nalgebra::UnitQuaternion::from_euler_angles(a.x, a.y, a.z);
            rerun::Quaternion::from_xyzw([q.i as f32, q.j as f32, q.k as f32, q.w as f32])
        })
        .collect();
    rec.send_columns(
        join(prefix, "world/vehicle"),
        timeline(),
        rerun::Transform3D::update_fields()
            .with_many_translation(positions)
            .with_many_quaternion(rotations)
            .columns_of_unit_batches()?,
    )?;

    for mount in fin_mounts(model) {
        let root = mount.root_m.map(|v| v as f32);
        let rotations: Vec<rerun::Quaternion> = track
            .controls
            .iter()
            .map(|c| {
                let deflection = match mount.name {
                    "rudder_upper" | "rudder_lower" => c.rudder_rad,
                    "dorsal" => c.dorsal_rad,
                    _ => c.stern_plane_rad,
                };
                rerun::Quaternion::from_xyzw(mesh::body_from_fin_rotation(&mount, deflection))
            })
            .collect();
        rec.send_columns(
            join(prefix, &format!("world/vehicle/fins/{}", mount.name)),
            timeline(),
            rerun::Transform3D::update_fields()
                .with_many_translation(vec![root; times.len()])
                .with_many_quaternion(rotations)
                .columns_of_unit_batches()?,
        )?;
    }

    for family in Family::ALL {
        let wrenches: Vec<Wrench> = breakdowns.iter().map(|b| b.get(family)).collect();
        let vectors: Vec<[f32; 3]> = wrenches.iter().map(arrow_vector).collect();
        let origins: Vec<[f32; 3]> = wrenches
            .iter()
            .map(|w| application_point(model, family, w).map(|v| v as f32))
            .collect();
        rec.send_columns(
            join(prefix, &format!("world/vehicle/forces/{}", family.key())),
            timeline(),
            rerun::Arrows3D::from_vectors(vectors)
                .with_origins(origins)
                .columns_of_unit_batches()?,
        )?;
    }

    let per_sample = MOTION_SERIES.len();
    let mut motion = Vec::with_capacity(times.len() * per_sample);
    for (state, controls) in track.states.iter().zip(&track.controls) {
        let (v, r) = (state.velocity_m_s, state.rate_rad_s.z);
        motion.extend([
            v.x,
            v.y,
            r,
            r.to_degrees(),
            state.drift_rad().to_degrees(),
            state.attitude_rad.z.to_degrees(),
            state.speed_m_s(),
            controls.rudder_rad.to_degrees(),
            controls.dorsal_rad.to_degrees(),
        ]);
    }
    let lengths = vec![per_sample; times.len()];
    rec.send_columns(
        join(prefix, "plots/motion"),
        timeline(),
        rerun::Scalars::new(motion).columns(lengths)?,
    )?;
    for (axis_name, axis) in [("X", 0), ("Y", 1), ("N", 5)] {
        let values: Vec<f64> = breakdowns
            .iter()
            .flat_map(|b| b.wrenches.iter().map(move |w| w[axis]))
            .collect();
        let lengths = vec![Family::ALL.len(); times.len()];
        rec.send_columns(
            join(prefix, &format!("plots/forces/{axis_name}")),
            timeline(),
            rerun::Scalars::new(values).columns(lengths)?,
        )?;
    }
    Ok(())
}
