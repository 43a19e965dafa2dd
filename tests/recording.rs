//! Headless tests through recordings: record a maneuver, decode it, and check what a viewer would show.

mod common;

use std::collections::BTreeMap;

use dorsal::maneuvers::turn::{run_turn, Turn, TurnSpec};
use dorsal::model::forces::Family;
use dorsal::model::motion::{FinnedModel, Model};
use dorsal::model::vehicle::Vehicle;
use dorsal::record::{self, MOTION_SERIES};
use dorsal::style::arrow_vector;
use dorsal::Simulator;
use rerun::log::{Chunk, LogMsg};

fn finned_turn() -> (Model, Turn) {
    let vehicle = common::counter_rotated_fin_vehicle();
    let model = Model::new(&vehicle).expect("the vehicle has a model");
    let turn = run_turn(
        &Simulator::new(model.vehicle.clone()).expect("the vehicle is valid"),
        &TurnSpec {
            rudder_deg: 10.0,
            ..Default::default()
        },
    )
    .unwrap();
    (model, turn)
}

/// Decoded recording: data chunks by entity path, and whether a blueprint store was sent.
struct Decoded {
    chunks: BTreeMap<String, Vec<Chunk>>,
    has_blueprint: bool,
}

fn decode(messages: impl IntoIterator<Item = LogMsg>) -> Decoded {
    let mut chunks: BTreeMap<String, Vec<Chunk>> = BTreeMap::new();
    let mut has_blueprint = false;
    for msg in messages {
        if let LogMsg::ArrowMsg(store, arrow) = &msg {
            if store.kind() == rerun::StoreKind::Blueprint {
                has_blueprint = true;
                continue;
            }
            let chunk = Chunk::from_arrow_msg(arrow).expect("a valid chunk");
            chunks.entry(chunk.entity_path().to_string()).or_default().push(chunk);
        }
    }
    Decoded { chunks, has_blueprint }
}

fn record_in_memory(model: &Model, turn: &Turn) -> Decoded {
    let (rec, storage) = rerun::RecordingStreamBuilder::new("dorsal-test")
        .with_blueprint(record::blueprint(""))
        .memory()
        .unwrap();
    record::log_run(&rec, "", &FinnedModel::fixed(model.clone()), &turn.run).unwrap();
    rec.flush_blocking().unwrap();
    decode(storage.take())
}

fn temporal_rows(chunks: &[Chunk]) -> usize {
    chunks.iter().filter(|c| !c.is_static()).map(Chunk::num_rows).sum()
}

#[test]
fn recording_holds_the_scene_the_series_and_a_blueprint() {
    let (model, turn) = finned_turn();
    let decoded = record_in_memory(&model, &turn);
    let paths: Vec<&String> = decoded.chunks.keys().collect();
    for expected in [
        "/world",
        "/world/trajectory",
        "/world/vehicle",
        "/world/vehicle/hull",
        "/world/vehicle/fins/rudder_upper",
        "/world/vehicle/fins/stern_port",
        "/world/vehicle/fins/dorsal",
        "/plots/motion",
        "/plots/forces/X",
        "/plots/forces/Y",
        "/plots/forces/N",
        "/info/parameters",
    ] {
        assert!(
            decoded.chunks.contains_key(expected),
            "missing {expected}; have {paths:?}"
        );
    }
    for absent in [
        "/plots/forces/Z",
        "/plots/forces/K",
        "/plots/forces/M",
        "/world/vehicle/forces/ventral_fin",
    ] {
        assert!(
            !decoded.chunks.contains_key(absent),
            "a 3-DOF turn of the bare vehicle has no {absent}"
        );
    }
    // Every family of a vehicle without a ventral fin in a calm sea; the waves' are absent.
    for family in Family::ALL {
        let path = format!("/world/vehicle/forces/{}", family.key());
        if matches!(family, Family::VentralFin | Family::FroudeKrylov | Family::Diffraction) {
            assert!(!decoded.chunks.contains_key(&path), "{path} in a calm sea");
            continue;
        }
        let chunks = decoded.chunks.get(&path).unwrap_or_else(|| panic!("missing {path}"));
        assert_eq!(
            temporal_rows(chunks),
            turn.samples().len(),
            "{path}: one arrow per sample"
        );
    }
    assert_eq!(temporal_rows(&decoded.chunks["/world/vehicle"]), turn.samples().len());
    assert!(
        decoded.has_blueprint,
        "the default blueprint travels with the recording"
    );
    // The hull mesh has normals.
    let hull = &decoded.chunks["/world/vehicle/hull"];
    let normals = rerun::Mesh3D::descriptor_vertex_normals().component;
    assert!(hull.iter().any(|c| c
        .iter_component::<rerun::components::Vector3D>(normals)
        .next()
        .is_some()));
}

#[test]
fn recorded_arrows_equal_the_force_breakdown() {
    let (model, turn) = finned_turn();
    let decoded = record_in_memory(&model, &turn);
    let vectors = rerun::Arrows3D::descriptor_vectors().component;
    for family in [
        Family::Rudder,
        Family::DorsalFin,
        Family::Gyroscopic,
        Family::CrossflowDrag,
    ] {
        let chunks = &decoded.chunks[&format!("/world/vehicle/forces/{}", family.key())];
        let recorded: Vec<[f32; 3]> = chunks
            .iter()
            .filter(|c| !c.is_static())
            .flat_map(|c| {
                c.iter_component::<rerun::components::Vector3D>(vectors)
                    .map(|batch| batch[0].0.into())
                    .collect::<Vec<[f32; 3]>>()
            })
            .collect();
        assert_eq!(recorded.len(), turn.samples().len());
        for i in [0, 10, turn.samples().len() / 2, turn.samples().len() - 1] {
            let expected = arrow_vector(&turn.forces_at(&model, i).get(family));
            assert_eq!(recorded[i], expected, "{family:?} arrow at sample {i}");
        }
    }
    // The dorsal fin pushes to starboard when counter-rotated: its arrow has y > 0 at the end.
    let end = arrow_vector(&turn.forces_at(&model, turn.samples().len() - 1).get(Family::DorsalFin));
    assert!(end[1] > 0.0);
}

#[test]
fn recorded_trajectory_ends_at_the_final_state_and_series_have_every_sample() {
    let (model, turn) = finned_turn();
    let decoded = record_in_memory(&model, &turn);
    let strips = rerun::LineStrips3D::descriptor_strips().component;
    let strip = decoded.chunks["/world/trajectory"]
        .iter()
        .find_map(|c| {
            c.iter_component::<rerun::components::LineStrip3D>(strips)
                .next()
                .map(|b| b[0].clone())
        })
        .expect("a trajectory strip");
    assert_eq!(strip.0.len(), turn.samples().len());
    let end = strip.0.last().unwrap();
    let p = turn.last().state.position_m;
    assert!((end.x() as f64 - p.x).abs() < 1e-4 && (end.y() as f64 - p.y).abs() < 1e-4);

    let scalars = rerun::Scalars::descriptor_scalars().component;
    let motion: Vec<Vec<f64>> = decoded.chunks["/plots/motion"]
        .iter()
        .filter(|c| !c.is_static())
        .flat_map(|c| c.iter_slices::<f64>(scalars).map(|s| s.to_vec()).collect::<Vec<_>>())
        .collect();
    assert_eq!(motion.len(), turn.samples().len());
    assert_eq!(motion[0].len(), MOTION_SERIES.len());
    let last = motion.last().unwrap();
    assert!(
        (last[3] - turn.last().state.rate_rad_s.z.to_degrees()).abs() < 1e-9,
        "yaw-rate series"
    );
}

#[test]
fn cli_writes_a_decodable_rrd_file_and_reports_an_unwritable_path_before_running() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("turn.rrd");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_dorsal"))
        .args([
            "turn",
            "--rudder",
            "10",
            "--dorsal-x",
            "0.15",
            "--rrd",
            path.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let size = std::fs::metadata(&path).unwrap().len();
    assert!(size < 5_000_000, "a 65 s turn at 50 Hz is under 5 MB, got {size}");
    let file = std::io::BufReader::new(std::fs::File::open(&path).unwrap());
    let messages = rerun::external::re_log_encoding::DecoderApp::decode_lazy(file).map(|m| m.unwrap());
    let decoded = decode(messages);
    assert!(decoded.has_blueprint);
    assert_eq!(
        temporal_rows(&decoded.chunks["/world/vehicle/forces/dorsal_fin"]),
        65 * 50 + 1
    );
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "no temporary file left behind"
    );

    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_dorsal"))
        .args(["turn", "--rudder", "10", "--rrd", "/nonexistent-dir/x.rrd"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--rrd"));
}

#[test]
fn a_maneuver_recording_holds_controls_setpoints_events_and_the_surface() {
    use dorsal::maneuvers::zigzag::{Plane, ZigzagSpec};
    use dorsal::model::motion::Dof;
    use dorsal::record::CONTROL_SERIES;
    let vehicle = Vehicle::default_remus();
    // A 6-DOF horizontal zig-zag: rudder switches (events), the depth autopilot (setpoints), the surface.
    let spec = ZigzagSpec {
        plane: Plane::Horizontal,
        dof: Dof::Six,
        ..Default::default()
    };
    let maneuver = spec.maneuver(Default::default());
    let done = Simulator::new(vehicle.clone()).unwrap().run(&maneuver).unwrap();
    let (models, run) = (done.models(), done.result());
    let (rec, storage) = rerun::RecordingStreamBuilder::new("dorsal-test").memory().unwrap();
    record::log_run(&rec, "", models, run).unwrap();
    rec.flush_blocking().unwrap();
    let decoded = decode(storage.take());
    assert!(
        decoded.chunks.contains_key("/world/surface"),
        "6-DOF runs show the water surface"
    );
    let texts = rerun::TextLog::descriptor_text().component;
    let logged: Vec<String> = decoded.chunks["/events"]
        .iter()
        .flat_map(|c| {
            c.iter_component::<rerun::components::Text>(texts)
                .flat_map(|batch| batch.iter().map(|t| t.as_str().to_string()).collect::<Vec<_>>())
                .collect::<Vec<_>>()
        })
        .collect();
    assert_eq!(logged.len(), run.events.len() + 1, "{logged:?}");
    assert!(logged.iter().any(|t| t.contains("switch 1")) && logged.last().unwrap().contains("ended"));
    let scalars = rerun::Scalars::descriptor_scalars().component;
    let controls: Vec<Vec<f64>> = decoded.chunks["/plots/controls"]
        .iter()
        .filter(|c| !c.is_static())
        .flat_map(|c| c.iter_slices::<f64>(scalars).map(|s| s.to_vec()).collect::<Vec<_>>())
        .collect();
    assert_eq!(controls.len(), run.samples.len());
    assert_eq!(controls[0].len(), CONTROL_SERIES.len());
    let i = run.samples.len() / 2;
    let s = &run.samples[i];
    assert!((controls[i][0] - s.commanded.rudder_rad.to_degrees()).abs() < 1e-9);
    assert!((controls[i][3] - s.actual.stern_plane_rad.to_degrees()).abs() < 1e-9);
    assert!(
        (controls[i][8] - s.setpoints.depth_m.unwrap()).abs() < 1e-12,
        "the depth setpoint"
    );
    // All six loads: each family's Z, K and M beside X, Y and N, one row per sample, as the breakdown has them.
    let breakdown = run.forces_at(models, i);
    for (axis, index) in [("Z", 2), ("K", 3), ("M", 4)] {
        let rows: Vec<Vec<f64>> = decoded.chunks[&format!("/plots/forces/{axis}")]
            .iter()
            .filter(|c| !c.is_static())
            .flat_map(|c| c.iter_slices::<f64>(scalars).map(|s| s.to_vec()).collect::<Vec<_>>())
            .collect();
        assert_eq!(rows.len(), run.samples.len(), "{axis}");
        // The families the vehicle has (no ventral fin here): one column each.
        assert_eq!(rows[i].len(), breakdown.families().count());
        for (k, (family, wrench)) in breakdown.families().enumerate() {
            assert!((rows[i][k] - wrench[index]).abs() < 1e-9, "{axis} of {family:?}");
        }
    }
}

#[test]
fn a_sweep_recording_holds_decimated_trajectories_and_metrics_per_run_unless_asked_for_everything() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = |name: &str, extra: &[&str]| {
        let path = dir.path().join(name);
        let mut args = vec![
            "sweep",
            "--rudder",
            "2:20:2",
            "--dorsal-angle",
            "-10,0,10",
            "--dorsal-x",
            "0.1,0.2",
        ];
        args.extend(["--csv", "-", "--rrd", path.to_str().unwrap()]);
        args.extend(extra);
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_dorsal"))
            .args(&args)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        assert!(
            String::from_utf8_lossy(&out.stderr).contains("recording: about"),
            "the size estimate is said"
        );
        let size = std::fs::metadata(&path).unwrap().len();
        let file = std::io::BufReader::new(std::fs::File::open(&path).unwrap());
        let messages = rerun::external::re_log_encoding::DecoderApp::decode_lazy(file).map(|m| m.unwrap());
        (size, decode(messages))
    };
    let (compact_size, compact) = sweep("compact.rrd", &[]);
    let runs = 10 * 3 * 2;
    assert_eq!(temporal_rows(&compact.chunks["/sweep/metrics/yaw_rate_deg_s"]), runs);
    let trajectories = compact
        .chunks
        .keys()
        .filter(|p| p.starts_with("/sweep/trajectories/"))
        .count();
    assert_eq!(trajectories, runs);
    assert!(
        compact.chunks.keys().all(|p| !p.starts_with("/runs/")),
        "no per-sample data by default"
    );
    // Well under the 100 MB a 2,730-run sweep may take: about 5 kB per run.
    assert!(
        compact_size < 15_000 * runs as u64,
        "{compact_size} bytes for {runs} runs"
    );
    let (full_size, full) = sweep("full.rrd", &["--rrd-full", "--sample-rate", "5"]);
    assert!(full
        .chunks
        .keys()
        .any(|p| p.ends_with("/world/vehicle/forces/dorsal_fin")));
    assert!(full_size > compact_size);
}

#[test]
fn a_lab_session_records_the_vehicle_the_ghost_and_the_maneuver_file() {
    use dorsal::lab::choice::{ManeuverChoice, ManeuverKind};
    use dorsal::lab::session::{GhostSpec, Session};
    let vehicle = common::finned_vehicle();
    let choice = ManeuverChoice {
        kind: ManeuverKind::Standard("zigzag"),
        ..Default::default()
    };
    let maneuver = choice.maneuver(Default::default());
    let mut session = Session::start(vehicle, maneuver, false, Some(GhostSpec::WithoutFin)).unwrap();
    session.advance(5.0).unwrap();
    let (rec, storage) = rerun::RecordingStreamBuilder::new("dorsal-test").memory().unwrap();
    let toml = session.maneuver.to_toml_string();
    let ghost = session.ghost.as_ref().map(|g| (g.models(), g.run()));
    record::log_session(
        &rec,
        (session.main.models(), session.main.run()),
        ghost,
        session.time_s,
        &toml,
    )
    .unwrap();
    rec.flush_blocking().unwrap();
    let decoded = decode(storage.take());
    for path in [
        "/vehicle/world/vehicle/hull",
        "/ghost/world/vehicle/hull",
        "/ghost/world/trajectory",
        "/maneuver",
    ] {
        assert!(
            decoded.chunks.contains_key(path),
            "{path} in {:?}",
            decoded.chunks.keys()
        );
    }
    // The maneuver file recorded replays: it parses back to the session's program.
    let parsed = dorsal::engine::program::Maneuver::from_toml_str(&toml).unwrap();
    assert_eq!(parsed, session.maneuver);
    let vehicle_rows = temporal_rows(&decoded.chunks["/vehicle/world/vehicle"]);
    let ghost_rows = temporal_rows(&decoded.chunks["/ghost/world/vehicle"]);
    assert!(
        vehicle_rows > 100 && vehicle_rows == ghost_rows,
        "{vehicle_rows} vs {ghost_rows}"
    );
}

#[test]
fn a_mission_recording_in_a_current_holds_the_waypoints_path_current_and_cross_track() {
    use dorsal::engine::current::Current;
    use dorsal::maneuvers::survey::SurveySpec;
    use dorsal::record::{CURRENT_SERIES, MISSION_SERIES};
    let vehicle = Vehicle::default_remus();
    let spec = SurveySpec {
        lanes: 2,
        length_m: 60.0,
        ..Default::default()
    };
    let mut maneuver = spec.maneuver(Default::default());
    maneuver.current = Some(Current::uniform(0.2, 90.0));
    maneuver.sample_rate_hz = 5.0;
    let done = Simulator::new(vehicle.clone()).unwrap().run(&maneuver).unwrap();
    let (models, run) = (done.models(), done.result());
    let (rec, storage) = rerun::RecordingStreamBuilder::new("dorsal-test").memory().unwrap();
    record::log_run(&rec, "", models, run).unwrap();
    rec.flush_blocking().unwrap();
    let decoded = decode(storage.take());
    // The waypoints, as the mission has them.
    let positions = rerun::Points3D::descriptor_positions().component;
    let points: Vec<[f32; 3]> = decoded.chunks["/world/waypoints"]
        .iter()
        .flat_map(|c| {
            c.iter_slices::<[f32; 3]>(positions)
                .flat_map(|s| s.to_vec())
                .collect::<Vec<_>>()
        })
        .collect();
    let (waypoints, _) = maneuver.mission().unwrap();
    assert_eq!(points.len(), waypoints.len());
    assert_eq!(points[1], [waypoints[1].x_m as f32, waypoints[1].y_m as f32, 0.0]);
    assert!(decoded.chunks.contains_key("/world/path"));
    // The cross-track series is the CSV's (the run's track), sample by sample.
    let scalars = rerun::Scalars::descriptor_scalars().component;
    let rows = |path: &str| -> Vec<Vec<f64>> {
        decoded.chunks[path]
            .iter()
            .filter(|c| !c.is_static())
            .flat_map(|c| c.iter_slices::<f64>(scalars).map(|s| s.to_vec()).collect::<Vec<_>>())
            .collect()
    };
    let mission = rows("/plots/mission");
    let track = run.track().unwrap();
    assert_eq!(mission.len(), run.samples.len());
    assert_eq!(mission[0].len(), MISSION_SERIES.len());
    let i = run.samples.len() / 2;
    assert!((mission[i][0] - track[i].errors.cross_m).abs() < 1e-12);
    assert_eq!(mission[i][2], track[i].leg as f64);
    assert!(track.iter().any(|p| p.leg == 2), "the run reached the second lane");
    // The current: 0.2 m/s east at every sample, its arrow from the vehicle.
    let current = rows("/plots/current");
    assert_eq!(current.len(), run.samples.len());
    assert_eq!(current[i].len(), CURRENT_SERIES.len());
    assert!((current[i][1] - 0.2).abs() < 1e-12 && current[i][0].abs() < 1e-12);
    assert!((current[i][4] - run.crab_rad(&run.samples[i]).to_degrees()).abs() < 1e-9);
    let vectors = rerun::Arrows3D::descriptor_vectors().component;
    let arrows: Vec<[f32; 3]> = decoded.chunks["/world/current"]
        .iter()
        .filter(|c| !c.is_static())
        .flat_map(|c| {
            c.iter_slices::<[f32; 3]>(vectors)
                .flat_map(|s| s.to_vec())
                .collect::<Vec<_>>()
        })
        .collect();
    assert_eq!(arrows.len(), run.samples.len());
    let a = arrows[i];
    assert!(
        a[0].abs() < 1e-6 && (a[1] - 2.0).abs() < 1e-6 && a[2] == 0.0,
        "10 m per m/s: {a:?}"
    );
}

#[test]
fn a_still_water_turn_records_no_ocean() {
    let (model, turn) = finned_turn();
    let decoded = record_in_memory(&model, &turn);
    for path in [
        "/world/waypoints",
        "/world/path",
        "/world/current",
        "/plots/mission",
        "/plots/current",
    ] {
        assert!(!decoded.chunks.contains_key(path), "{path}");
    }
}
