//! MCAP logs of maneuvers with ROS 2 messages (`--mcap FILE`), for Foxglove, `ros2 bag` and the Python `mcap` /
//! `rosbags` readers: messages CDR-encoded (message encoding `cdr`), schemas the `.msg` definitions (schema encoding
//! `ros2msg`, ROS 2 Humble's types), chunks zstd-compressed, timestamps on simulated time (a sample's log time,
//! publish time and header stamp are its time in nanoseconds from the run's start). docs/mcap.md lists it all.
//!
//! Topics of a run, under `/runs/<label>` when a file holds several (a sweep, `--compare`), at the root for one:
//! `/pose` (`geometry_msgs/msg/PoseStamped` in `world`), `/tf` (`tf2_msgs/msg/TFMessage`: `world` → `base_link` →
//! `fin/<name>`), `/twist` (`geometry_msgs/msg/TwistStamped` in `base_link`), `/forces/<family>`
//! (`geometry_msgs/msg/WrenchStamped` in `base_link`), `/controls` (`dorsal_msgs/msg/Controls`, [`msg::CONTROLS_MSG`]),
//! `/path` (`nav_msgs/msg/Path`, once at the end), `/events` (`rcl_interfaces/msg/Log`), `/vehicle/hull` and
//! `/vehicle/fins` (`visualization_msgs/msg/Marker` triangle lists at t = 0). Metadata records: `dorsal` (the
//! version, the runs) and one `run` per run (its label, namespace, vehicle, maneuver, fin).
//!
//! Frames: `world` is dorsal's earth frame, **NED** (x north, y east, z down; not ROS's ENU), shared by every run;
//! `base_link` the body frame, **FRD** (x forward, y starboard, z down; not ROS's FLU), at the body origin (the
//! centre of gravity's station); `fin/<name>` each fin's root. A run under a label has `<label>/base_link` and
//! `<label>/fin/<name>`, so that the runs' trees hang side by side from the one `world`.

pub mod msg;

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;

use crate::mesh;
use crate::output::{AtomicOutput, OutputError};
use crate::style::{DORSAL_COLOR, FIN_COLOR, HULL_COLOR};
use crate::track::{display_model, families, fin_mounts, laid_out, world_from_body, Track};
use dorsal_core::engine::{EndedBy, RunResult};
use dorsal_core::maneuvers::LabelledRun;
use dorsal_core::model::motion::{FinnedModel, Model};

/// The MCAP container crate, for readers of these files (the tests).
pub use ::mcap as container;

/// The shared world frame (NED: x north, y east, z down).
pub const WORLD_FRAME: &str = "world";

/// ROS's map frame (REP 103/105: ENU, x east, y north, z up), the parent of [`WORLD_FRAME`] on `/tf_static`: a
/// viewer whose fixed frame is `map` shows the vehicle the right way up.
pub const MAP_FRAME: &str = "map";

/// Why an MCAP log could not be written; each message names the target (`--mcap PATH`).
#[derive(Debug, thiserror::Error)]
pub enum McapError {
    /// The reserved file could not be opened.
    #[error("{target}: cannot open the MCAP file: {why}")]
    Open {
        /// The flag and path.
        target: String,
        /// Why.
        why: String,
    },
    /// A message could not be encoded in CDR.
    #[error("{target}: cannot encode a {message} message: {why}")]
    Encode {
        /// The flag and path.
        target: String,
        /// The message type.
        message: String,
        /// Why.
        why: String,
    },
    /// Writing the file failed (a full disk).
    #[error("{target}: cannot write the MCAP file (is the disk full?): {why}")]
    Write {
        /// The flag and path.
        target: String,
        /// Why.
        why: String,
    },
    /// The file could not be put in place.
    #[error(transparent)]
    Place(#[from] OutputError),
}

/// Nanoseconds of simulated time `t_s` (clamped at 0).
fn nanos(t_s: f64) -> u64 {
    (t_s.max(0.0) * 1e9).round() as u64
}

/// A run's names in the file, made once per run: its topics' namespace (empty at the root, else `/runs/` and its
/// prefix's segments as ROS 2 tokens) and its frames' prefix (empty, or the prefix and `/`).
struct RunNames {
    namespace: String,
    frame_prefix: String,
}

impl RunNames {
    /// The names of a run under `prefix` (empty: at the root).
    fn of(prefix: &str) -> Self {
        match prefix.trim_matches('/') {
            "" => Self {
                namespace: String::new(),
                frame_prefix: String::new(),
            },
            p => {
                let tokens: Vec<String> = p.split('/').map(ros_name_token).collect();
                Self {
                    namespace: format!("/runs/{}", tokens.join("/")),
                    frame_prefix: format!("{p}/"),
                }
            }
        }
    }

    /// The run's topic `name` (`/pose`, `/runs/<namespace>/pose`).
    fn topic(&self, name: &str) -> String {
        format!("{}/{name}", self.namespace)
    }

    /// The run's frame `name` (`base_link`, `<prefix>/base_link`).
    fn frame(&self, name: &str) -> String {
        format!("{}{name}", self.frame_prefix)
    }
}

/// A label's path segment as a ROS 2 name's token (letters, digits and `_`, not starting with a digit): `-` becomes
/// `m` (minus), `.` `p` (point), anything else `_`, and a leading digit gets `n` before it (`fin_-10` → `fin_m10`,
/// `x_0.15` → `x_0p15`). The run's exact label stays in its `run` metadata record.
fn ros_name_token(segment: &str) -> String {
    let mut token: String = segment
        .chars()
        .map(|c| match c {
            'a'..='z' | 'A'..='Z' | '0'..='9' | '_' => c,
            '-' => 'm',
            '.' => 'p',
            _ => '_',
        })
        .collect();
    if token.is_empty() || token.starts_with(|c: char| c.is_ascii_digit()) {
        token.insert(0, 'n');
    }
    token
}

/// The most poses `/path` holds: a long run's trajectory thinned to every k-th sample (and its last), so that one
/// message stays a few hundred kilobytes (10,000 poses of 88 bytes: 0.9 MB).
const MAX_PATH_POSES: usize = 10_000;

/// An MCAP file being written into a reserved output: runs go in with [`McapWriter::write_run`], and
/// [`McapWriter::finish`] writes the summary and puts the file in place (an error before leaves no file).
pub struct McapWriter {
    writer: ::mcap::Writer<BufWriter<File>>,
    out: AtomicOutput,
    target: String,
    schemas: BTreeMap<&'static str, u16>,
    channels: BTreeMap<String, u16>,
    sequence: u32,
    labels: Vec<String>,
    single: Option<BTreeMap<String, String>>,
}

impl McapWriter {
    /// Opens an MCAP writer on the reserved file `out` (zstd-compressed chunks, with the summary's indexes).
    pub fn create(out: AtomicOutput) -> Result<Self, McapError> {
        let target = format!("{} {}", out.flag(), out.target().display());
        let file = std::fs::OpenOptions::new()
            .write(true)
            .truncate(true)
            .open(out.temp_path())
            .map_err(|e| McapError::Open {
                target: target.clone(),
                why: out.without_temp_name(&e.to_string()),
            })?;
        let writer = ::mcap::WriteOptions::new()
            .profile("ros2")
            // One thread and zstd's fastest level: a run's many small messages, compressed as they come, cost zstd's
            // workers more than they save, and its default level 40 % more time for a file no smaller (a 65 s turn:
            // 94 ms and 1.79 MB by default, 57 ms and 1.78 MB so; measured).
            .compression_threads(0)
            .compression_level(1)
            .library(format!("dorsal {}", env!("CARGO_PKG_VERSION")))
            .create(BufWriter::new(file))
            .map_err(|e| McapError::Open {
                target: target.clone(),
                why: e.to_string(),
            })?;
        Ok(Self {
            writer,
            out,
            target,
            schemas: BTreeMap::new(),
            channels: BTreeMap::new(),
            sequence: 0,
            labels: Vec::new(),
            single: None,
        })
    }

    fn write_error(&self, e: impl std::fmt::Display) -> McapError {
        McapError::Write {
            target: self.target.clone(),
            why: self.out.without_temp_name(&e.to_string()),
        }
    }

    /// The channel of `topic` with messages of type `schema` (`pkg/msg/Type`), added on first use.
    fn channel(&mut self, topic: &str, schema: &'static str) -> Result<u16, McapError> {
        if let Some(&id) = self.channels.get(topic) {
            return Ok(id);
        }
        let schema_id = match self.schemas.get(schema) {
            Some(&id) => id,
            None => {
                let data = msg::schema(schema).expect("every message type written has a definition");
                let id = self
                    .writer
                    .add_schema(schema, "ros2msg", data.as_bytes())
                    .map_err(|e| self.write_error(e))?;
                self.schemas.insert(schema, id);
                id
            }
        };
        let id = self
            .writer
            .add_channel(schema_id, topic, "cdr", &BTreeMap::new())
            .map_err(|e| self.write_error(e))?;
        self.channels.insert(topic.to_string(), id);
        Ok(id)
    }

    /// Writes `message` (of type `schema`) on `topic` at simulated time `t_ns`.
    fn publish<T: serde::Serialize>(
        &mut self,
        topic: &str,
        schema: &'static str,
        t_ns: u64,
        message: &T,
    ) -> Result<(), McapError> {
        let channel_id = self.channel(topic, schema)?;
        let data = msg::encode(message).map_err(|e| McapError::Encode {
            target: self.target.clone(),
            message: schema.to_string(),
            why: e.to_string(),
        })?;
        self.sequence = self.sequence.wrapping_add(1);
        let header = ::mcap::records::MessageHeader {
            channel_id,
            sequence: self.sequence,
            log_time: t_ns,
            publish_time: t_ns,
        };
        self.writer
            .write_to_known_channel(&header, &data)
            .map_err(|e| self.write_error(e))
    }

    /// Writes a metadata record.
    fn metadata(&mut self, name: &str, entries: BTreeMap<String, String>) -> Result<(), McapError> {
        let record = ::mcap::records::Metadata {
            name: name.to_string(),
            metadata: entries,
        };
        self.writer.write_metadata(&record).map_err(|e| self.write_error(e))
    }

    /// Writes a finished run (labelled `label` in the metadata) with its topics and frames under `prefix` (empty: at
    /// the root; see the module's documentation).
    pub fn write_run(
        &mut self,
        label: &str,
        prefix: &str,
        models: &FinnedModel,
        run: &RunResult,
    ) -> Result<(), McapError> {
        let model = display_model(models, run);
        let track = Track::of_run(models, run);
        let names = RunNames::of(prefix);
        let m = &run.maneuver;
        let description = BTreeMap::from([
            ("label".to_string(), label.to_string()),
            ("namespace".to_string(), names.namespace.clone()),
            ("frame_prefix".to_string(), names.frame_prefix.clone()),
            ("vehicle".to_string(), model.vehicle.name.clone()),
            ("maneuver".to_string(), m.name.clone()),
            ("dof".to_string(), m.dof.to_string()),
            ("dorsal_fin".to_string(), model.vehicle.dorsal_fin.describe()),
            ("duration_s".to_string(), format!("{}", run.end_time_s)),
            ("sample_rate_hz".to_string(), format!("{}", m.sample_rate_hz)),
            ("ending".to_string(), run.ending_line()),
        ]);
        self.metadata("run", description.clone())?;
        if self.labels.is_empty() {
            self.write_map_frame()?;
        }
        self.single = self.labels.is_empty().then_some(description);
        self.labels.push(label.to_string());
        self.write_markers(&names, model)?;
        let mut events = run
            .events
            .iter()
            .map(|e| (e.time_s, format!("t = {:.4} s: {}", e.time_s, e.label), msg::Log::INFO))
            .chain(std::iter::once((
                run.end_time_s,
                run.ending_line(),
                match run.ended_by {
                    EndedBy::Broached | EndedBy::Seabed => msg::Log::WARN,
                    _ => msg::Log::INFO,
                },
            )))
            .peekable();
        let logger = match prefix.trim_matches('/') {
            "" => "dorsal".to_string(),
            p => format!("dorsal/{p}"),
        };
        let mut path = msg::Path::default();
        let samples = track.times_s.len();
        let every = samples.div_ceil(MAX_PATH_POSES).max(1);
        for i in 0..samples {
            let t_ns = nanos(track.times_s[i]);
            // The events up to this sample first, each at its own time: the file stays in time order.
            while let Some((t_s, line, level)) = events.next_if(|e| nanos(e.0) <= t_ns) {
                self.write_event(&names, &logger, nanos(t_s), line, level)?;
            }
            let pose = self.write_sample(&names, model, &track, run, i)?;
            if i % every == 0 || i + 1 == samples {
                path.poses.push(pose);
            }
        }
        let end_ns = nanos(run.end_time_s.max(track.times_s.last().copied().unwrap_or(0.0)));
        for (t_s, line, level) in events {
            self.write_event(&names, &logger, nanos(t_s), line, level)?;
        }
        path.header = msg::Header {
            stamp: msg::Time::from_nanos(end_ns),
            frame_id: WORLD_FRAME.to_string(),
        };
        self.publish(&names.topic("path"), "nav_msgs/msg/Path", end_ns, &path)
    }

    /// `/tf_static`: `map` (ENU) → `world` (NED), the half turn about the bisector of north and east
    /// (x, y, z, w) = (1/√2, 1/√2, 0, 0), which takes north to y, east to x and down to −z.
    fn write_map_frame(&mut self) -> Result<(), McapError> {
        let half = std::f64::consts::FRAC_1_SQRT_2;
        let tf = msg::TfMessage {
            transforms: vec![msg::TransformStamped {
                header: msg::Header {
                    stamp: msg::Time::default(),
                    frame_id: MAP_FRAME.to_string(),
                },
                child_frame_id: WORLD_FRAME.to_string(),
                transform: msg::Transform {
                    translation: msg::Vector3 { x: 0.0, y: 0.0, z: 0.0 },
                    rotation: msg::Quaternion {
                        x: half,
                        y: half,
                        z: 0.0,
                        w: 0.0,
                    },
                },
            }],
        };
        self.publish("/tf_static", "tf2_msgs/msg/TFMessage", 0, &tf)
    }

    fn write_event(
        &mut self,
        names: &RunNames,
        logger: &str,
        t_ns: u64,
        line: String,
        level: u8,
    ) -> Result<(), McapError> {
        let log = msg::Log {
            stamp: msg::Time::from_nanos(t_ns),
            level,
            name: logger.to_string(),
            msg: line,
            ..Default::default()
        };
        self.publish(&names.topic("events"), "rcl_interfaces/msg/Log", t_ns, &log)
    }

    /// The hull's and the fins' triangle-list markers, at t = 0, locked to their frames.
    fn write_markers(&mut self, names: &RunNames, model: &Model) -> Result<(), McapError> {
        let marker = |frame_id: String, ns: &str, id: i32, m: &mesh::Mesh, color: [u8; 3]| msg::Marker {
            header: msg::Header {
                stamp: msg::Time::default(),
                frame_id,
            },
            ns: ns.to_string(),
            id,
            kind: msg::Marker::TRIANGLE_LIST,
            action: 0,
            pose: msg::Pose::default(),
            scale: msg::Vector3 { x: 1.0, y: 1.0, z: 1.0 },
            color: msg::ColorRgba::opaque(color),
            frame_locked: true,
            points: m
                .triangles
                .iter()
                .flat_map(|t| t.map(|k| msg::Point::from(m.positions[k as usize])))
                .collect(),
            ..Default::default()
        };
        let hull = marker(
            names.frame("base_link"),
            "hull",
            0,
            &mesh::hull(&model.vehicle.hull),
            HULL_COLOR,
        );
        self.publish(&names.topic("vehicle/hull"), "visualization_msgs/msg/Marker", 0, &hull)?;
        for (id, mount) in fin_mounts(model).iter().enumerate() {
            let color = if matches!(mount.name, "dorsal" | "ventral") {
                DORSAL_COLOR
            } else {
                FIN_COLOR
            };
            let fin = marker(
                names.frame(&format!("fin/{}", mount.name)),
                mount.name,
                id as i32,
                &mesh::fin_plate(mount.chord_m, mount.span_m),
                color,
            );
            self.publish(&names.topic("vehicle/fins"), "visualization_msgs/msg/Marker", 0, &fin)?;
        }
        Ok(())
    }

    /// Sample `i`'s pose, transforms, twist, wrenches and controls; returns its pose for the path.
    fn write_sample(
        &mut self,
        names: &RunNames,
        model: &Model,
        track: &Track,
        run: &RunResult,
        i: usize,
    ) -> Result<msg::PoseStamped, McapError> {
        let t_ns = nanos(track.times_s[i]);
        let stamp = msg::Time::from_nanos(t_ns);
        let header = |frame_id: String| msg::Header { stamp, frame_id };
        let state = &track.states[i];
        let orientation = msg::Quaternion::from(world_from_body(state));
        let position = msg::Point::from(state.position_m);
        let pose = msg::PoseStamped {
            header: header(WORLD_FRAME.to_string()),
            pose: msg::Pose { position, orientation },
        };
        self.publish(&names.topic("pose"), "geometry_msgs/msg/PoseStamped", t_ns, &pose)?;
        let base_link = names.frame("base_link");
        let mut tf = msg::TfMessage {
            transforms: vec![msg::TransformStamped {
                header: header(WORLD_FRAME.to_string()),
                child_frame_id: base_link.clone(),
                transform: msg::Transform {
                    translation: position,
                    rotation: orientation,
                },
            }],
        };
        let controls = &track.controls[i];
        for mount in fin_mounts(model) {
            let deflection = mesh::mount_deflection_rad(&model.vehicle, &mount, controls);
            let rotation = mesh::body_from_fin_rotation(&mount, deflection);
            // A fin that rises with the dorsal fin sinks into the hull by its retracted part (its plate's span is
            // along its local −z, so down its local +z), and shows its erected fraction.
            let mut root = nalgebra::Vector3::from(mount.root_m);
            if mesh::erects_with_dorsal(&model.vehicle, &mount) {
                let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                    f64::from(rotation[3]),
                    f64::from(rotation[0]),
                    f64::from(rotation[1]),
                    f64::from(rotation[2]),
                ));
                let sunk = (1.0 - track.fin_fractions[i].clamp(0.0, 1.0)) * mount.span_m;
                root += q * nalgebra::Vector3::new(0.0, 0.0, sunk);
            }
            tf.transforms.push(msg::TransformStamped {
                header: header(base_link.clone()),
                child_frame_id: names.frame(&format!("fin/{}", mount.name)),
                transform: msg::Transform {
                    translation: root.into(),
                    rotation: rotation.into(),
                },
            });
        }
        self.publish(&names.topic("tf"), "tf2_msgs/msg/TFMessage", t_ns, &tf)?;
        let twist = msg::TwistStamped {
            header: header(base_link.clone()),
            twist: msg::Twist {
                linear: state.velocity_m_s.into(),
                angular: state.rate_rad_s.into(),
            },
        };
        self.publish(&names.topic("twist"), "geometry_msgs/msg/TwistStamped", t_ns, &twist)?;
        for family in families(model, track.in_waves()) {
            let w = track.forces[i].get(family);
            let wrench = msg::WrenchStamped {
                header: header(base_link.clone()),
                wrench: msg::Wrench {
                    force: msg::Vector3 {
                        x: w[0],
                        y: w[1],
                        z: w[2],
                    },
                    torque: msg::Vector3 {
                        x: w[3],
                        y: w[4],
                        z: w[5],
                    },
                },
            };
            self.publish(
                &names.topic(&format!("forces/{}", family.key())),
                "geometry_msgs/msg/WrenchStamped",
                t_ns,
                &wrench,
            )?;
        }
        let s = &run.samples[i];
        let deg = |v: Option<f64>| v.map_or(f64::NAN, f64::to_degrees);
        let controls = msg::Controls {
            header: header(String::new()),
            rudder_commanded_deg: s.commanded.rudder_rad.to_degrees(),
            rudder_deg: s.actual.rudder_rad.to_degrees(),
            stern_planes_commanded_deg: s.commanded.stern_plane_rad.to_degrees(),
            stern_planes_deg: s.actual.stern_plane_rad.to_degrees(),
            dorsal_angle_commanded_deg: s.commanded.dorsal_rad.to_degrees(),
            dorsal_angle_deg: s.actual.dorsal_rad.to_degrees(),
            dorsal_erected_fraction: s.fin_fraction,
            thrust_fraction: s.actual.thrust_fraction,
            heading_setpoint_deg: deg(s.setpoints.heading_rad),
            yaw_rate_setpoint_deg_s: deg(s.setpoints.yaw_rate_rad_s),
            depth_setpoint_m: s.setpoints.depth_m.unwrap_or(f64::NAN),
            pitch_setpoint_deg: deg(s.setpoints.pitch_rad),
        };
        self.publish(&names.topic("controls"), "dorsal_msgs/msg/Controls", t_ns, &controls)?;
        Ok(pose)
    }

    /// Writes a standard maneuver's runs as `record::file::log_runs` lays them out (`without_fin`: `--compare`'s
    /// runs without the fin): a single run at the root, several under `/runs/<label>`, compared ones under
    /// `/runs/with_fin/<label>` and `/runs/without_fin/<label>`.
    pub fn write_runs(&mut self, runs: &[LabelledRun], without_fin: Option<&[LabelledRun]>) -> Result<(), McapError> {
        for (label, prefix, r) in laid_out(runs, without_fin) {
            self.write_run(&label, &prefix, r.run.models(), r.run.result())?;
        }
        Ok(())
    }

    /// Writes the `dorsal` metadata record and the summary, and puts the file in place.
    pub fn finish(mut self) -> Result<(), McapError> {
        let mut entries = BTreeMap::from([
            ("version".to_string(), env!("CARGO_PKG_VERSION").to_string()),
            ("runs".to_string(), self.labels.len().to_string()),
            ("labels".to_string(), self.labels.join(",")),
            (
                "frames".to_string(),
                "map: ENU (x east, y north, z up; /tf_static: map → world); world: NED (x north, y east, z down); base_link: body FRD (x forward, y starboard, z down)"
                    .to_string(),
            ),
        ]);
        if let (1, Some(single)) = (self.labels.len(), self.single.take()) {
            for key in ["vehicle", "maneuver", "dof", "dorsal_fin"] {
                entries.insert(key.to_string(), single[key].clone());
            }
        }
        self.metadata("dorsal", entries)?;
        self.writer.finish().map_err(|e| self.write_error(e))?;
        let Self { writer, out, .. } = self;
        let file = writer.into_inner().into_inner().map_err(|e| McapError::Write {
            target: format!("{} {}", out.flag(), out.target().display()),
            why: out.without_temp_name(&e.error().to_string()),
        })?;
        file.sync_all().map_err(|e| McapError::Write {
            target: format!("{} {}", out.flag(), out.target().display()),
            why: out.without_temp_name(&e.to_string()),
        })?;
        drop(file);
        out.commit()?;
        Ok(())
    }
}

/// Writes a standard maneuver's runs (as [`McapWriter::write_runs`] lays them out) to the reserved file `out`.
pub fn save_runs(
    out: AtomicOutput,
    runs: &[LabelledRun],
    without_fin: Option<&[LabelledRun]>,
) -> Result<(), McapError> {
    let mut writer = McapWriter::create(out)?;
    writer.write_runs(runs, without_fin)?;
    writer.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use ::mcap::read::Summary;
    use dorsal_core::maneuvers::turn::TurnSpec;
    use dorsal_core::model::vehicle::Vehicle;
    use dorsal_core::Simulator;
    use dorsal_core::VehicleChoice;

    /// A short finned turn, labelled.
    fn labelled(label: &str, rudder_deg: f64) -> LabelledRun {
        let vehicle = dorsal_core::model::vehicle::DorsalOverride {
            x_m: Some(0.15),
            ..Default::default()
        }
        .apply(&Vehicle::default_remus())
        .unwrap();
        let spec = TurnSpec {
            rudder_deg,
            duration_s: 5.0,
            ..Default::default()
        };
        let run = Simulator::new(vehicle)
            .unwrap()
            .run(&spec.maneuver(VehicleChoice::default()))
            .unwrap();
        LabelledRun {
            label: label.to_string(),
            run,
        }
    }

    fn write(runs: &[LabelledRun]) -> (tempfile::TempDir, Vec<u8>) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.mcap");
        save_runs(AtomicOutput::reserve(&path, "--mcap").unwrap(), runs, None).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        (dir, bytes)
    }

    #[test]
    fn mcap_run_has_every_topic_typed_and_on_simulated_time() {
        let run = labelled("turn", 10.0);
        let (_dir, bytes) = write(std::slice::from_ref(&run));
        let summary = Summary::read(&bytes).unwrap().expect("a summary");
        let samples = &run.run.result().samples;
        let mut topics: BTreeMap<String, String> = BTreeMap::new();
        for channel in summary.channels.values() {
            let schema = channel.schema.as_ref().expect("every channel has a schema");
            assert_ne!(schema.id, 0);
            assert_eq!(schema.encoding, "ros2msg");
            assert_eq!(channel.message_encoding, "cdr");
            topics.insert(channel.topic.clone(), schema.name.clone());
        }
        for (topic, ty) in [
            ("/pose", "geometry_msgs/msg/PoseStamped"),
            ("/tf", "tf2_msgs/msg/TFMessage"),
            ("/twist", "geometry_msgs/msg/TwistStamped"),
            ("/forces/rudder", "geometry_msgs/msg/WrenchStamped"),
            ("/controls", "dorsal_msgs/msg/Controls"),
            ("/path", "nav_msgs/msg/Path"),
            ("/events", "rcl_interfaces/msg/Log"),
            ("/vehicle/hull", "visualization_msgs/msg/Marker"),
            ("/vehicle/fins", "visualization_msgs/msg/Marker"),
            ("/tf_static", "tf2_msgs/msg/TFMessage"),
        ] {
            assert_eq!(topics.get(topic).map(String::as_str), Some(ty), "{topic} in {topics:?}");
        }
        let (mut poses, mut fins, mut last_ns) = (Vec::new(), 0, 0);
        for message in ::mcap::MessageStream::new(&bytes).unwrap() {
            let message = message.unwrap();
            assert!(message.log_time >= last_ns, "in time order");
            last_ns = message.log_time;
            assert_eq!(message.log_time, message.publish_time);
            match message.channel.topic.as_str() {
                "/pose" => {
                    let pose: msg::PoseStamped = msg::decode(&message.data).unwrap();
                    assert_eq!(pose.header.frame_id, "world");
                    let stamp = u64::from(pose.header.stamp.nanosec) + pose.header.stamp.sec as u64 * 1_000_000_000;
                    assert_eq!(stamp, message.log_time);
                    poses.push(pose);
                }
                "/tf" => {
                    let tf: msg::TfMessage = msg::decode(&message.data).unwrap();
                    assert_eq!(tf.transforms[0].child_frame_id, "base_link");
                    assert!(tf.transforms[1..].iter().all(|t| t.header.frame_id == "base_link"));
                    assert!(tf.transforms.iter().any(|t| t.child_frame_id == "fin/dorsal"));
                }
                "/vehicle/fins" => fins += 1,
                "/tf_static" => {
                    // map (ENU) from world (NED): north → y, east → x, down → −z.
                    let tf: msg::TfMessage = msg::decode(&message.data).unwrap();
                    let t = &tf.transforms[0];
                    assert_eq!(
                        (t.header.frame_id.as_str(), t.child_frame_id.as_str()),
                        ("map", "world")
                    );
                    let r = t.transform.rotation;
                    let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(r.w, r.x, r.y, r.z));
                    for (ned, enu) in [
                        ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
                        ([0.0, 1.0, 0.0], [1.0, 0.0, 0.0]),
                        ([0.0, 0.0, 1.0], [0.0, 0.0, -1.0]),
                    ] {
                        let v = q * nalgebra::Vector3::from(ned);
                        assert!((v - nalgebra::Vector3::from(enu)).norm() < 1e-12, "{ned:?} → {v:?}");
                    }
                }
                "/vehicle/hull" => {
                    let hull: msg::Marker = msg::decode(&message.data).unwrap();
                    assert_eq!(hull.kind, msg::Marker::TRIANGLE_LIST);
                    assert_eq!(hull.points.len() % 3, 0);
                    assert!(hull.points.len() > 1000);
                    assert!(hull.frame_locked);
                }
                _ => {}
            }
        }
        assert_eq!(fins, 5, "four tail fins and the dorsal fin");
        assert_eq!(poses.len(), samples.len());
        for (pose, sample) in poses.iter().zip(samples) {
            assert_eq!(pose.pose.position.x, sample.state.position_m.x);
            assert_eq!(pose.pose.position.y, sample.state.position_m.y);
            // The attitude: the quaternion's z-y-x Euler angles are the sample's roll, pitch and heading (wrapped).
            let o = pose.pose.orientation;
            let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(o.w, o.x, o.y, o.z));
            let (roll, pitch, yaw) = q.euler_angles();
            let a = sample.state.attitude_rad;
            let wrapped = |d: f64| (d + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
            for (got, want) in [(roll, a.x), (pitch, a.y), (yaw, a.z)] {
                assert!(
                    wrapped(got - want).abs() < 1e-9,
                    "{got} vs {want} at {} s",
                    sample.time_s
                );
            }
        }
        assert!(
            samples.last().unwrap().state.attitude_rad.z > 0.05,
            "the vehicle turned"
        );
        let metadata: Vec<_> = summary
            .metadata_indexes
            .iter()
            .map(|i| ::mcap::read::metadata(&bytes, i).unwrap())
            .collect();
        let dorsal = metadata.iter().find(|m| m.name == "dorsal").unwrap();
        assert_eq!(dorsal.metadata["version"], env!("CARGO_PKG_VERSION"));
        assert_eq!(dorsal.metadata["dof"], "3");
        assert!(dorsal.metadata["dorsal_fin"].contains("0.15"), "{:?}", dorsal.metadata);
        let run_record = metadata.iter().find(|m| m.name == "run").unwrap();
        assert_eq!(run_record.metadata["label"], "turn");
    }

    #[test]
    fn mcap_runs_under_labels_have_their_own_topics_and_frames() {
        let runs = [labelled("rudder_5", 5.0), labelled("rudder_10", 10.0)];
        let (_dir, bytes) = write(&runs);
        let summary = Summary::read(&bytes).unwrap().unwrap();
        for label in ["rudder_5", "rudder_10"] {
            assert!(summary
                .channels
                .values()
                .any(|c| c.topic == format!("/runs/{label}/pose")));
        }
        for message in ::mcap::MessageStream::new(&bytes).unwrap() {
            let message = message.unwrap();
            if let Some(label) = message
                .channel
                .topic
                .strip_prefix("/runs/")
                .and_then(|t| t.strip_suffix("/tf"))
            {
                let tf: msg::TfMessage = msg::decode(&message.data).unwrap();
                assert_eq!(tf.transforms[0].header.frame_id, "world");
                assert_eq!(tf.transforms[0].child_frame_id, format!("{label}/base_link"));
            }
        }
        let labels: Vec<String> = summary
            .metadata_indexes
            .iter()
            .map(|i| ::mcap::read::metadata(&bytes, i).unwrap())
            .filter(|m| m.name == "run")
            .map(|m| m.metadata["label"].clone())
            .collect();
        assert_eq!(labels, ["rudder_5", "rudder_10"]);
    }

    #[test]
    fn mcap_topics_are_ros2_names_whatever_the_labels() {
        assert_eq!(ros_name_token("fin_-10"), "fin_m10");
        assert_eq!(ros_name_token("x_0.15"), "x_0p15");
        assert_eq!(ros_name_token("10"), "n10");
        assert_eq!(
            RunNames::of("rudder_-5/x_1e-05").topic("pose"),
            "/runs/rudder_m5/x_1em05/pose"
        );
        assert_eq!(RunNames::of("").topic("pose"), "/pose");
        assert_eq!(RunNames::of("a.b/c").frame("base_link"), "a.b/c/base_link");
        // ROS 2's rule: each token letters, digits and `_`, not starting with a digit.
        let valid = |t: &str| {
            t.split('/').skip(1).all(|s| {
                !s.is_empty()
                    && !s.starts_with(|c: char| c.is_ascii_digit())
                    && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
            })
        };
        for label in ["rudder_-5/fin_-10/x_0.15", "with_fin/rudder_10", "3.5", "a b/c"] {
            assert!(
                valid(&RunNames::of(label).topic("forces/dorsal_fin")),
                "{label}: {}",
                RunNames::of(label).topic("pose")
            );
        }
        assert!(!valid("/runs/fin_-10/pose"));
    }

    #[test]
    fn mcap_unfinished_file_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.mcap");
        let writer = McapWriter::create(AtomicOutput::reserve(&path, "--mcap").unwrap()).unwrap();
        drop(writer);
        assert!(!path.exists());
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            0,
            "no temporary file left"
        );
    }
}
