//! Rerun recordings of maneuvers: the 3D scene (hull, fins, pose, trajectory, force arrows), the time series and the
//! run's parameters, with a default blueprint. Depends on the model and the maneuvers; nothing depends on it.
//!
//! Entity paths, under an optional prefix (`runs/rudder_10/...` in a sweep):
//! `world` (FRD axes), `world/trajectory`, `world/vehicle` (pose on the `sim_time` timeline, body axes),
//! `world/vehicle/hull`, `world/vehicle/fins/<fin>`, `world/vehicle/forces/<family>` (arrows in the body frame,
//! [`FORCE_ARROW_N_PER_M`] newtons per metre), `plots/motion`, `plots/forces/{X,Y,N}` (and `{Z,K,M}` in 6-DOF), `info/parameters`;
//! on a mission `world/waypoints`, `world/path` and `plots/mission`; in a current `world/current` and `plots/current`.

pub mod file;

pub use crate::track::Track;

use rerun::{RecordingStream, RecordingStreamResult};

use crate::mesh;
use crate::style::{
    application_point, arrow_vector, family_color, CURRENT_ARROW_M_PER_M_S, CURRENT_COLOR, DORSAL_COLOR, FIN_COLOR,
    FORCE_ARROW_N_PER_M, HULL_COLOR, PATH_COLOR,
};
use crate::track::{families, fin_mounts};
use dorsal_core::engine::RunResult;
use dorsal_core::model::forces::Wrench;
use dorsal_core::model::motion::{Dof, FinnedModel, Model};
use dorsal_core::model::table::coefficient_table;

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

/// The run's parameters, the events that fired and the derived coefficients as Markdown.
pub fn parameters_markdown(model: &Model, run: &RunResult) -> String {
    let v = &model.vehicle;
    let m = &run.maneuver;
    let mut s = format!("# {}: {}\n\n", m.name, v.name);
    s += &format!(
        "* dorsal fin: {}\n* {}-DOF, {:.1} s, sampled every {:.3} s\n* {}\n* force arrows: {} N per m\n\n",
        v.dorsal_fin.describe(),
        m.dof,
        run.end_time_s,
        1.0 / m.sample_rate_hz,
        run.ending_line(),
        FORCE_ARROW_N_PER_M
    );
    s += "## Events\n\n| t (s) | event |\n|---|---|\n";
    for event in &run.events {
        s += &format!("| {:.4} | {} |\n", event.time_s, event.label);
    }
    s += "\n## Derived coefficients\n\n| coefficient | value | unit | Prestero |\n|---|---|---|---|\n";
    for e in coefficient_table(model) {
        let p = e.prestero.map_or("—".to_string(), |p| format!("{p}"));
        s += &format!("| {} | {:.5} | {} | {} |\n", e.key, e.value, e.unit, p);
    }
    s
}

/// Logs the static scene of a vehicle under `prefix`: axes, hull, fin meshes, series styles.
pub fn log_static_scene(rec: &RecordingStream, prefix: &str, model: &Model, waves: bool) -> RecordingStreamResult<()> {
    rec.log_static(join(prefix, "world"), &rerun::ViewCoordinates::FRD())?;
    rec.log_static(join(prefix, "world/vehicle"), &rerun::TransformAxes3D::new(0.25))?;
    rec.log_static(
        join(prefix, "world/vehicle/hull"),
        &mesh3d(&mesh::hull(&model.vehicle.hull), HULL_COLOR),
    )?;
    for mount in fin_mounts(model) {
        let color = if matches!(mount.name, "dorsal" | "ventral") {
            DORSAL_COLOR
        } else {
            FIN_COLOR
        };
        rec.log_static(
            join(prefix, &format!("world/vehicle/fins/{}", mount.name)),
            &mesh3d(&mesh::fin_plate(mount.chord_m, mount.span_m), color),
        )?;
    }
    for family in families(model, waves) {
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
    declare_force_series(rec, prefix, model, waves, &["X", "Y", "N"])
}

/// Declares the `plots/forces/<axis>` series of `axes`: one line per force family the model has, named and
/// coloured.
fn declare_force_series(
    rec: &RecordingStream,
    prefix: &str,
    model: &Model,
    waves: bool,
    axes: &[&str],
) -> RecordingStreamResult<()> {
    let families = families(model, waves);
    for axis in axes {
        rec.log_static(
            join(prefix, &format!("plots/forces/{axis}")),
            &rerun::SeriesLines::new()
                .with_names(families.iter().map(|f| f.label()))
                .with_colors(families.iter().map(|&f| rgb(family_color(f)))),
        )?;
    }
    Ok(())
}

/// Names of the control series in `plots/controls`, in order.
pub const CONTROL_SERIES: [&str; 11] = [
    "rudder commanded (deg)",
    "rudder (deg)",
    "stern planes commanded (deg)",
    "stern planes (deg)",
    "dorsal fin commanded (deg)",
    "dorsal fin erected fraction",
    "heading setpoint (deg)",
    "yaw-rate setpoint (deg/s)",
    "depth setpoint (m)",
    "pitch setpoint (deg)",
    "depth (m)",
];

/// A run and the models it ran with.
pub type ModelledRun<'a> = (&'a FinnedModel, &'a RunResult);

/// Logs a lab session up to its playhead `t_s`: the vehicle's run under `vehicle/`, the ghost's under `ghost/`, and
/// the session's program as a maneuver file (`maneuver`, Markdown) that `dorsal run` replays.
pub fn log_session(
    rec: &RecordingStream,
    vehicle: ModelledRun,
    ghost: Option<ModelledRun>,
    t_s: f64,
    maneuver_toml: &str,
) -> RecordingStreamResult<()> {
    log_run(rec, "vehicle", vehicle.0, &vehicle.1.until(t_s))?;
    if let Some((models, run)) = ghost {
        log_run(rec, "ghost", models, &run.until(t_s))?;
    }
    rec.log_static(
        "maneuver",
        &rerun::TextDocument::from_markdown(format!(
            "# The session's maneuver file\n\nRun it again with `dorsal run FILE`.\n\n```toml\n{maneuver_toml}```\n"
        )),
    )
}

/// Logs a finished run under `prefix`: the scene and series of [`log_track`], the commanded and actual control
/// angles, setpoints and fin fraction, the events as text on [`TIMELINE`], and in 6-DOF the water surface.
pub fn log_run(
    rec: &RecordingStream,
    prefix: &str,
    models: &FinnedModel,
    run: &RunResult,
) -> RecordingStreamResult<()> {
    let model = crate::track::display_model(models, run);
    let track = Track::of_run(models, run);
    log_track(rec, prefix, model, &track, &parameters_markdown(model, run))?;
    rec.log_static(
        join(prefix, "plots/controls"),
        &rerun::SeriesLines::new().with_names(CONTROL_SERIES),
    )?;
    let nan = f64::NAN;
    let deg = |v: Option<f64>| v.map_or(nan, f64::to_degrees);
    let mut values = Vec::with_capacity(run.samples.len() * CONTROL_SERIES.len());
    for s in &run.samples {
        values.extend([
            s.commanded.rudder_rad.to_degrees(),
            s.actual.rudder_rad.to_degrees(),
            s.commanded.stern_plane_rad.to_degrees(),
            s.actual.stern_plane_rad.to_degrees(),
            s.commanded.dorsal_rad.to_degrees(),
            s.fin_fraction,
            deg(s.setpoints.heading_rad),
            deg(s.setpoints.yaw_rate_rad_s),
            s.setpoints.depth_m.unwrap_or(nan),
            deg(s.setpoints.pitch_rad),
            s.state.position_m.z,
        ]);
    }
    rec.send_columns(
        join(prefix, "plots/controls"),
        [rerun::TimeColumn::new_duration_secs(
            TIMELINE,
            track.times_s.iter().copied(),
        )],
        rerun::Scalars::new(values).columns(vec![CONTROL_SERIES.len(); run.samples.len()])?,
    )?;
    for event in &run.events {
        rec.set_duration_secs(TIMELINE, event.time_s);
        rec.log(
            join(prefix, "events"),
            &rerun::TextLog::new(format!("t = {:.4} s: {}", event.time_s, event.label)),
        )?;
    }
    rec.set_duration_secs(TIMELINE, run.end_time_s);
    rec.log(join(prefix, "events"), &rerun::TextLog::new(run.ending_line()))?;
    rec.reset_time();
    log_ocean(rec, prefix, run, &track.times_s)?;
    if run.maneuver.dof() == Dof::Six {
        let (x0, x1, y0, y1) = track.states.iter().fold(
            (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY),
            |(a, b, c, d), s| {
                (
                    a.min(s.position_m.x),
                    b.max(s.position_m.x),
                    c.min(s.position_m.y),
                    d.max(s.position_m.y),
                )
            },
        );
        let margin = 10.0;
        let corners = [
            [x0 - margin, y0 - margin],
            [x1 + margin, y0 - margin],
            [x1 + margin, y1 + margin],
            [x0 - margin, y1 + margin],
        ]
        .map(|[x, y]| [x as f32, y as f32, 0.0]);
        rec.log_static(
            join(prefix, "world/surface"),
            &rerun::Mesh3D::new(corners)
                .with_triangle_indices([[0u32, 1, 2], [0, 2, 3]].map(rerun::TriangleIndices::from))
                .with_albedo_factor(rerun::Rgba32::from_unmultiplied_rgba(70, 150, 220, 70)),
        )?;
    }
    Ok(())
}

/// Names of the mission series in `plots/mission`, in order, with their units.
pub const MISSION_SERIES: [&str; 3] = ["cross-track (m)", "along-track (m)", "leg"];

/// Names of the current series in `plots/current`, in order, with their units.
pub const CURRENT_SERIES: [&str; 5] = [
    "current north (m/s)",
    "current east (m/s)",
    "current down (m/s)",
    "course (deg)",
    "crab (deg)",
];

/// Logs a run's ocean under `prefix`: a mission's waypoints (`world/waypoints`, labelled, static), its planned path
/// (`world/path`) and its leg, cross- and along-track errors (`plots/mission`); a current's vector at the vehicle
/// (`world/current`, an arrow from the vehicle [`CURRENT_ARROW_M_PER_M_S`] long per m/s, on [`TIMELINE`]) and its
/// components with the course and crab angle (`plots/current`). Nothing for a run in still water without waypoints.
fn log_ocean(rec: &RecordingStream, prefix: &str, run: &RunResult, times_s: &[f64]) -> RecordingStreamResult<()> {
    let timeline = || [rerun::TimeColumn::new_duration_secs(TIMELINE, times_s.iter().copied())];
    if let Some(track) = run.track() {
        let points: Vec<[f32; 3]> = run.waypoints_m().iter().map(|p| p.map(|v| v as f32)).collect();
        rec.log_static(
            join(prefix, "world/waypoints"),
            &rerun::Points3D::new(points.clone())
                .with_radii([0.5])
                .with_colors([rgb(PATH_COLOR)])
                .with_labels((0..points.len()).map(|k| format!("WP{k}"))),
        )?;
        rec.log_static(
            join(prefix, "world/path"),
            &rerun::LineStrips3D::new([points]).with_colors([rgb(PATH_COLOR)]),
        )?;
        rec.log_static(
            join(prefix, "plots/mission"),
            &rerun::SeriesLines::new().with_names(MISSION_SERIES),
        )?;
        let values: Vec<f64> = track
            .iter()
            .flat_map(|p| [p.errors.cross_m, p.errors.along_m, p.leg as f64])
            .collect();
        rec.send_columns(
            join(prefix, "plots/mission"),
            timeline(),
            rerun::Scalars::new(values).columns(vec![MISSION_SERIES.len(); track.len()])?,
        )?;
    }
    if run.current.is_some() {
        let currents: Vec<_> = run.samples.iter().map(|s| run.current_at(s)).collect();
        let origins: Vec<[f32; 3]> = run
            .samples
            .iter()
            .map(|s| s.state.position_m.cast::<f32>().into())
            .collect();
        let vectors: Vec<[f32; 3]> = currents
            .iter()
            .map(|c| (c * CURRENT_ARROW_M_PER_M_S).cast::<f32>().into())
            .collect();
        rec.log_static(
            join(prefix, "world/current"),
            &rerun::Arrows3D::update_fields().with_colors([rgb(CURRENT_COLOR)]),
        )?;
        rec.send_columns(
            join(prefix, "world/current"),
            timeline(),
            rerun::Arrows3D::update_fields()
                .with_vectors(vectors)
                .with_origins(origins)
                .columns_of_unit_batches()?,
        )?;
        rec.log_static(
            join(prefix, "plots/current"),
            &rerun::SeriesLines::new().with_names(CURRENT_SERIES),
        )?;
        let values: Vec<f64> = run
            .samples
            .iter()
            .zip(&currents)
            .flat_map(|(s, c)| {
                [
                    c.x,
                    c.y,
                    c.z,
                    run.course_rad(s).to_degrees(),
                    run.crab_rad(s).to_degrees(),
                ]
            })
            .collect();
        rec.send_columns(
            join(prefix, "plots/current"),
            timeline(),
            rerun::Scalars::new(values).columns(vec![CURRENT_SERIES.len(); run.samples.len()])?,
        )?;
    }
    Ok(())
}

/// Most trajectory points a sweep recording keeps per run.
const SWEEP_TRAJECTORY_POINTS: usize = 200;

/// Logs one run of a sweep compactly, so that a sweep's recording grows with its runs, not their samples: the
/// run's trajectory decimated to at most 200 points as static data under `sweep/trajectories/{path}`, and each
/// numeric cell of its CSV row on the `run` sequence timeline (the point's index) under `sweep/metrics/{column}`.
pub fn log_sweep_run(
    rec: &RecordingStream,
    index: usize,
    path: &str,
    run: &RunResult,
    columns: &[&str],
    row: &str,
) -> RecordingStreamResult<()> {
    let stride = run.samples.len().div_ceil(SWEEP_TRAJECTORY_POINTS).max(1);
    let mut points: Vec<[f32; 3]> = run
        .samples
        .iter()
        .step_by(stride)
        .map(|s| s.state.position_m.cast::<f32>().into())
        .collect();
    if let Some(last) = run.samples.last() {
        points.push(last.state.position_m.cast::<f32>().into());
    }
    rec.log_static(
        join("sweep/trajectories", path),
        &rerun::LineStrips3D::new([points]).with_colors([rgb([40, 120, 220])]),
    )?;
    rec.set_time_sequence(SWEEP_TIMELINE, index as i64);
    for (column, cell) in columns.iter().zip(row.trim_end().split(',')) {
        if let Ok(value) = cell.parse::<f64>() {
            rec.log(join("sweep/metrics", column), &rerun::Scalars::single(value))?;
        }
    }
    rec.log("sweep/runs", &rerun::TextLog::new(path.to_string()))?;
    rec.reset_time();
    Ok(())
}

/// The timeline of a sweep recording's metrics: the run's index.
pub const SWEEP_TIMELINE: &str = "run";

/// The force and moment axes recorded as `plots/forces/<axis>` series (the index in a [`Wrench`]): X, Y, N, and
/// in 6-DOF also Z, K, M.
pub fn force_axes(dof: Dof) -> &'static [(&'static str, usize)] {
    match dof {
        Dof::Three => &[("X", 0), ("Y", 1), ("N", 5)],
        Dof::Six => &[("X", 0), ("Y", 1), ("N", 5), ("Z", 2), ("K", 3), ("M", 4)],
    }
}

/// Logs any track under `prefix` with a parameters document.
pub fn log_track(
    rec: &RecordingStream,
    prefix: &str,
    model: &Model,
    track: &Track,
    parameters: &str,
) -> RecordingStreamResult<()> {
    log_static_scene(rec, prefix, model, track.in_waves())?;
    rec.log_static(
        join(prefix, "info/parameters"),
        &rerun::TextDocument::from_markdown(parameters),
    )?;
    log_vehicle_motion(rec, prefix, track)?;
    log_fin_motion(rec, prefix, model, track)?;
    log_force_arrows(rec, prefix, model, track)?;
    log_track_plots(rec, prefix, model, track)
}

/// The simulated-time column of a track's samples.
fn timeline(times_s: &[f64]) -> [rerun::TimeColumn; 1] {
    [rerun::TimeColumn::new_duration_secs(TIMELINE, times_s.iter().copied())]
}

/// The trajectory and the vehicle's pose at every sample.
fn log_vehicle_motion(rec: &RecordingStream, prefix: &str, track: &Track) -> RecordingStreamResult<()> {
    let positions: Vec<[f32; 3]> = track.states.iter().map(|s| s.position_m.cast::<f32>().into()).collect();
    rec.log_static(
        join(prefix, "world/trajectory"),
        &rerun::LineStrips3D::new([positions.clone()]).with_colors([rgb([40, 120, 220])]),
    )?;
    let rotations: Vec<rerun::Quaternion> = track
        .states
        .iter()
        .map(|s| {
            let q = crate::track::world_from_body(s);
            rerun::Quaternion::from_xyzw([q.i as f32, q.j as f32, q.k as f32, q.w as f32])
        })
        .collect();
    rec.send_columns(
        join(prefix, "world/vehicle"),
        timeline(&track.times_s),
        rerun::Transform3D::update_fields()
            .with_many_translation(positions)
            .with_many_quaternion(rotations)
            .columns_of_unit_batches()?,
    )?;
    Ok(())
}

/// Each fin's deflection (and the dorsal fin's erected span) at every sample.
fn log_fin_motion(rec: &RecordingStream, prefix: &str, model: &Model, track: &Track) -> RecordingStreamResult<()> {
    for mount in fin_mounts(model) {
        let root = mount.root_m.map(|v| v as f32);
        let rotations: Vec<rerun::Quaternion> = track
            .controls
            .iter()
            .map(|c| {
                let deflection = mesh::mount_deflection_rad(&model.vehicle, &mount, c);
                rerun::Quaternion::from_xyzw(mesh::body_from_fin_rotation(&mount, deflection))
            })
            .collect();
        // The dorsal fin's span (the plate's local y) follows its erected fraction.
        let spans: Vec<[f32; 3]> = track
            .fin_fractions
            .iter()
            .map(|&f| {
                [
                    1.0,
                    if mesh::erects_with_dorsal(&model.vehicle, &mount) {
                        f.max(1e-3) as f32
                    } else {
                        1.0
                    },
                    1.0,
                ]
            })
            .collect();
        rec.send_columns(
            join(prefix, &format!("world/vehicle/fins/{}", mount.name)),
            timeline(&track.times_s),
            rerun::Transform3D::update_fields()
                .with_many_translation(vec![root; track.times_s.len()])
                .with_many_quaternion(rotations)
                .with_many_scale(spans)
                .columns_of_unit_batches()?,
        )?;
    }
    Ok(())
}

/// Each force family's arrow at every sample, at its point of application.
fn log_force_arrows(rec: &RecordingStream, prefix: &str, model: &Model, track: &Track) -> RecordingStreamResult<()> {
    for family in families(model, track.in_waves()) {
        let wrenches: Vec<Wrench> = track.forces.iter().map(|b| b.get(family)).collect();
        let vectors: Vec<[f32; 3]> = wrenches.iter().map(arrow_vector).collect();
        let origins: Vec<[f32; 3]> = wrenches
            .iter()
            .map(|w| application_point(model, family, w).map(|v| v as f32))
            .collect();
        rec.send_columns(
            join(prefix, &format!("world/vehicle/forces/{}", family.key())),
            timeline(&track.times_s),
            rerun::Arrows3D::from_vectors(vectors)
                .with_origins(origins)
                .columns_of_unit_batches()?,
        )?;
    }
    Ok(())
}

/// The motion's and the force families' time series (the plots).
fn log_track_plots(rec: &RecordingStream, prefix: &str, model: &Model, track: &Track) -> RecordingStreamResult<()> {
    let per_sample = MOTION_SERIES.len();
    let mut motion = Vec::with_capacity(track.times_s.len() * per_sample);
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
    let lengths = vec![per_sample; track.times_s.len()];
    rec.send_columns(
        join(prefix, "plots/motion"),
        timeline(&track.times_s),
        rerun::Scalars::new(motion).columns(lengths)?,
    )?;
    for &(axis_name, axis) in force_axes(track.dof) {
        if axis_name == "Z" {
            // The vertical plane's series are declared here, for 6-DOF tracks only.
            declare_force_series(rec, prefix, model, track.in_waves(), &["Z", "K", "M"])?;
        }
        let values: Vec<f64> = track
            .forces
            .iter()
            .flat_map(|b| b.families().map(move |(_, w)| w[axis]))
            .collect();
        let lengths = vec![families(model, track.in_waves()).len(); track.times_s.len()];
        rec.send_columns(
            join(prefix, &format!("plots/forces/{axis_name}")),
            timeline(&track.times_s),
            rerun::Scalars::new(values).columns(lengths)?,
        )?;
    }
    Ok(())
}
