//! The ROS 2 messages an MCAP log holds, as serde structs whose fields follow their `.msg` definitions in order (so
//! that [`encode`] writes them in ROS 2's CDR, little-endian with its 4-byte encapsulation header), and their
//! definitions for the `ros2msg` schemas (ROS 2 Humble's field declarations, their comments left out; the custom
//! `dorsal_msgs/msg/Controls` is dorsal's own).
//!
//! CDR aligns each primitive to its size from the start of the payload after the encapsulation header; a string is
//! a `uint32` length (counting its terminating NUL), its bytes and the NUL; a sequence a `uint32` count and its
//! elements; a fixed array its elements. The `cdr` crate does exactly that.

use serde::{Deserialize, Serialize};

/// `builtin_interfaces/msg/Time`: seconds and nanoseconds.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Time {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds, 0 to 999,999,999.
    pub nanosec: u32,
}

impl Time {
    /// The time of `ns` nanoseconds.
    pub fn from_nanos(ns: u64) -> Self {
        Self {
            sec: (ns / 1_000_000_000) as i32,
            nanosec: (ns % 1_000_000_000) as u32,
        }
    }
}

/// `builtin_interfaces/msg/Duration`: seconds and nanoseconds.
pub type Duration = Time;

/// `std_msgs/msg/Header`: a stamp and a frame.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// When.
    pub stamp: Time,
    /// The coordinate frame.
    pub frame_id: String,
}

/// `geometry_msgs/msg/Point` and `geometry_msgs/msg/Vector3`: three float64.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Vector3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

impl From<nalgebra::Vector3<f64>> for Vector3 {
    fn from(v: nalgebra::Vector3<f64>) -> Self {
        Self { x: v.x, y: v.y, z: v.z }
    }
}

impl From<[f32; 3]> for Vector3 {
    fn from(v: [f32; 3]) -> Self {
        Self {
            x: v[0].into(),
            y: v[1].into(),
            z: v[2].into(),
        }
    }
}

/// `geometry_msgs/msg/Point`.
pub type Point = Vector3;

/// `geometry_msgs/msg/Quaternion`: x, y, z, w.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

impl Default for Quaternion {
    /// The identity.
    fn default() -> Self {
        Self {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }
    }
}

impl From<nalgebra::UnitQuaternion<f64>> for Quaternion {
    fn from(q: nalgebra::UnitQuaternion<f64>) -> Self {
        Self {
            x: q.i,
            y: q.j,
            z: q.k,
            w: q.w,
        }
    }
}

impl From<[f32; 4]> for Quaternion {
    /// From [x, y, z, w].
    fn from(q: [f32; 4]) -> Self {
        Self {
            x: q[0].into(),
            y: q[1].into(),
            z: q[2].into(),
            w: q[3].into(),
        }
    }
}

/// `geometry_msgs/msg/Pose`: a position and an orientation.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Position.
    pub position: Point,
    /// Orientation.
    pub orientation: Quaternion,
}

/// `geometry_msgs/msg/PoseStamped`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PoseStamped {
    /// Stamp and frame.
    pub header: Header,
    /// The pose in the header's frame.
    pub pose: Pose,
}

/// `geometry_msgs/msg/Transform`: a translation and a rotation.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Transform {
    /// Translation of the child frame's origin in the parent frame.
    pub translation: Vector3,
    /// Parent-from-child rotation.
    pub rotation: Quaternion,
}

/// `geometry_msgs/msg/TransformStamped`: the transform from `header.frame_id` to `child_frame_id`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TransformStamped {
    /// Stamp and parent frame.
    pub header: Header,
    /// The child frame.
    pub child_frame_id: String,
    /// The child's pose in the parent.
    pub transform: Transform,
}

/// `tf2_msgs/msg/TFMessage`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TfMessage {
    /// The transforms.
    pub transforms: Vec<TransformStamped>,
}

/// `geometry_msgs/msg/Twist`: linear and angular velocity.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Twist {
    /// Linear (m/s).
    pub linear: Vector3,
    /// Angular (rad/s).
    pub angular: Vector3,
}

/// `geometry_msgs/msg/TwistStamped`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TwistStamped {
    /// Stamp and frame.
    pub header: Header,
    /// The velocities, in the header's frame.
    pub twist: Twist,
}

/// `geometry_msgs/msg/Wrench`: force and torque.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Wrench {
    /// Force (N).
    pub force: Vector3,
    /// Torque (N·m).
    pub torque: Vector3,
}

/// `geometry_msgs/msg/WrenchStamped`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct WrenchStamped {
    /// Stamp and frame.
    pub header: Header,
    /// The wrench, in the header's frame.
    pub wrench: Wrench,
}

/// `nav_msgs/msg/Path`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Path {
    /// Stamp and frame.
    pub header: Header,
    /// The poses, in order.
    pub poses: Vec<PoseStamped>,
}

/// `rcl_interfaces/msg/Log`: a log line.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Log {
    /// When.
    pub stamp: Time,
    /// Severity ([`Log::INFO`], [`Log::WARN`], …).
    pub level: u8,
    /// The logger's name.
    pub name: String,
    /// The message.
    pub msg: String,
    /// Source file (empty).
    pub file: String,
    /// Function (empty).
    pub function: String,
    /// Line (0).
    pub line: u32,
}

impl Log {
    /// The informational level.
    pub const INFO: u8 = 20;
    /// The warning level.
    pub const WARN: u8 = 30;
}

/// `std_msgs/msg/ColorRGBA`: components in 0–1.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct ColorRgba {
    /// Red.
    pub r: f32,
    /// Green.
    pub g: f32,
    /// Blue.
    pub b: f32,
    /// Opacity.
    pub a: f32,
}

impl ColorRgba {
    /// An opaque colour from 8-bit components.
    pub fn opaque(c: [u8; 3]) -> Self {
        Self {
            r: f32::from(c[0]) / 255.0,
            g: f32::from(c[1]) / 255.0,
            b: f32::from(c[2]) / 255.0,
            a: 1.0,
        }
    }
}

/// `sensor_msgs/msg/CompressedImage` (a marker's texture: empty here).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct CompressedImage {
    /// Stamp and frame.
    pub header: Header,
    /// Image format.
    pub format: String,
    /// The image.
    pub data: Vec<u8>,
}

/// `visualization_msgs/msg/UVCoordinate`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct UvCoordinate {
    /// u.
    pub u: f32,
    /// v.
    pub v: f32,
}

/// `visualization_msgs/msg/MeshFile` (a marker's embedded mesh file: empty here).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MeshFile {
    /// File name.
    pub filename: String,
    /// Its bytes.
    pub data: Vec<u8>,
}

/// `visualization_msgs/msg/Marker` (ROS 2 Humble's, with the texture and mesh-file fields).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Marker {
    /// Stamp and frame.
    pub header: Header,
    /// Namespace.
    pub ns: String,
    /// Id within the namespace.
    pub id: i32,
    /// Kind ([`Marker::TRIANGLE_LIST`]).
    #[serde(rename = "type")]
    pub kind: i32,
    /// Action (0: add).
    pub action: i32,
    /// Pose in the header's frame.
    pub pose: Pose,
    /// Scale.
    pub scale: Vector3,
    /// Colour.
    pub color: ColorRgba,
    /// Lifetime (0: forever).
    pub lifetime: Duration,
    /// Whether it moves with its frame.
    pub frame_locked: bool,
    /// Points (a triangle list: three per triangle).
    pub points: Vec<Point>,
    /// Per-point colours (none or one per point).
    pub colors: Vec<ColorRgba>,
    /// Texture resource (empty).
    pub texture_resource: String,
    /// Texture (empty).
    pub texture: CompressedImage,
    /// Texture coordinates (none).
    pub uv_coordinates: Vec<UvCoordinate>,
    /// Text (empty).
    pub text: String,
    /// Mesh resource (empty).
    pub mesh_resource: String,
    /// Mesh file (empty).
    pub mesh_file: MeshFile,
    /// Whether a mesh resource uses its own materials.
    pub mesh_use_embedded_materials: bool,
}

impl Marker {
    /// The triangle-list kind.
    pub const TRIANGLE_LIST: i32 = 11;
}

/// `dorsal_msgs/msg/Controls`: the control surfaces and the autopilots' setpoints at one sample ([`CONTROLS_MSG`];
/// NaN where no autopilot holds that setpoint).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Controls {
    /// Stamp (the frame is empty).
    pub header: Header,
    /// Rudder angle asked for (deg).
    pub rudder_commanded_deg: f64,
    /// Rudder angle the rudder has (deg).
    pub rudder_deg: f64,
    /// Stern-plane angle asked for (deg).
    pub stern_planes_commanded_deg: f64,
    /// Stern-plane angle the planes have (deg).
    pub stern_planes_deg: f64,
    /// Dorsal-fin angle asked for (deg).
    pub dorsal_angle_commanded_deg: f64,
    /// Dorsal-fin angle the fin has (deg).
    pub dorsal_angle_deg: f64,
    /// Erected fraction of the dorsal fin's span (0 retracted, 1 erected).
    pub dorsal_erected_fraction: f64,
    /// Propeller thrust as a fraction of the vehicle file's.
    pub thrust_fraction: f64,
    /// Heading setpoint (deg; NaN: none).
    pub heading_setpoint_deg: f64,
    /// Yaw-rate setpoint (deg/s; NaN: none).
    pub yaw_rate_setpoint_deg_s: f64,
    /// Depth setpoint (m; NaN: none).
    pub depth_setpoint_m: f64,
    /// Pitch setpoint, given or commanded by the depth loop (deg; NaN: none).
    pub pitch_setpoint_deg: f64,
}

/// CDR, little-endian, with its encapsulation header (`00 01 00 00`): a message's payload.
pub fn encode<T: Serialize>(message: &T) -> Result<Vec<u8>, cdr::Error> {
    cdr::serialize::<_, _, cdr::CdrLe>(message, cdr::Infinite)
}

/// A message from its CDR payload (either endianness).
pub fn decode<T: serde::de::DeserializeOwned>(payload: &[u8]) -> Result<T, cdr::Error> {
    cdr::deserialize(payload)
}

/// The custom controls message's definition (`dorsal_msgs/msg/Controls`).
pub const CONTROLS_MSG: &str = "\
# The control surfaces and the autopilots' setpoints of a dorsal run at one sample (angles in degrees).
# A setpoint is NaN where no autopilot holds it.
std_msgs/Header header
float64 rudder_commanded_deg
float64 rudder_deg
float64 stern_planes_commanded_deg
float64 stern_planes_deg
float64 dorsal_angle_commanded_deg
float64 dorsal_angle_deg
float64 dorsal_erected_fraction
float64 thrust_fraction
float64 heading_setpoint_deg
float64 yaw_rate_setpoint_deg_s
float64 depth_setpoint_m
float64 pitch_setpoint_deg
";

/// Each message type's definition (`pkg/msg/Type`, its field declarations, every type named in full `pkg/Type`).
const DEFINITIONS: &[(&str, &str)] = &[
    ("builtin_interfaces/msg/Time", "int32 sec\nuint32 nanosec\n"),
    ("builtin_interfaces/msg/Duration", "int32 sec\nuint32 nanosec\n"),
    (
        "std_msgs/msg/Header",
        "builtin_interfaces/Time stamp\nstring frame_id\n",
    ),
    ("std_msgs/msg/ColorRGBA", "float32 r\nfloat32 g\nfloat32 b\nfloat32 a\n"),
    ("geometry_msgs/msg/Point", "float64 x\nfloat64 y\nfloat64 z\n"),
    ("geometry_msgs/msg/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"),
    (
        "geometry_msgs/msg/Quaternion",
        "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n",
    ),
    (
        "geometry_msgs/msg/Pose",
        "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n",
    ),
    (
        "geometry_msgs/msg/PoseStamped",
        "std_msgs/Header header\ngeometry_msgs/Pose pose\n",
    ),
    (
        "geometry_msgs/msg/Transform",
        "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n",
    ),
    (
        "geometry_msgs/msg/TransformStamped",
        "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n",
    ),
    (
        "tf2_msgs/msg/TFMessage",
        "geometry_msgs/TransformStamped[] transforms\n",
    ),
    (
        "geometry_msgs/msg/Twist",
        "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n",
    ),
    (
        "geometry_msgs/msg/TwistStamped",
        "std_msgs/Header header\ngeometry_msgs/Twist twist\n",
    ),
    (
        "geometry_msgs/msg/Wrench",
        "geometry_msgs/Vector3 force\ngeometry_msgs/Vector3 torque\n",
    ),
    (
        "geometry_msgs/msg/WrenchStamped",
        "std_msgs/Header header\ngeometry_msgs/Wrench wrench\n",
    ),
    (
        "nav_msgs/msg/Path",
        "std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n",
    ),
    (
        "rcl_interfaces/msg/Log",
        "byte DEBUG=10\nbyte INFO=20\nbyte WARN=30\nbyte ERROR=40\nbyte FATAL=50\n\
         builtin_interfaces/Time stamp\nuint8 level\nstring name\nstring msg\nstring file\nstring function\n\
         uint32 line\n",
    ),
    (
        "sensor_msgs/msg/CompressedImage",
        "std_msgs/Header header\nstring format\nuint8[] data\n",
    ),
    ("visualization_msgs/msg/UVCoordinate", "float32 u\nfloat32 v\n"),
    ("visualization_msgs/msg/MeshFile", "string filename\nuint8[] data\n"),
    (
        "visualization_msgs/msg/Marker",
        "int32 ARROW=0\nint32 CUBE=1\nint32 SPHERE=2\nint32 CYLINDER=3\nint32 LINE_STRIP=4\nint32 LINE_LIST=5\n\
         int32 CUBE_LIST=6\nint32 SPHERE_LIST=7\nint32 POINTS=8\nint32 TEXT_VIEW_FACING=9\nint32 MESH_RESOURCE=10\n\
         int32 TRIANGLE_LIST=11\nint32 ADD=0\nint32 MODIFY=0\nint32 DELETE=2\nint32 DELETEALL=3\n\
         std_msgs/Header header\nstring ns\nint32 id\nint32 type\nint32 action\ngeometry_msgs/Pose pose\n\
         geometry_msgs/Vector3 scale\nstd_msgs/ColorRGBA color\nbuiltin_interfaces/Duration lifetime\n\
         bool frame_locked\ngeometry_msgs/Point[] points\nstd_msgs/ColorRGBA[] colors\nstring texture_resource\n\
         sensor_msgs/CompressedImage texture\nvisualization_msgs/UVCoordinate[] uv_coordinates\nstring text\n\
         string mesh_resource\nvisualization_msgs/MeshFile mesh_file\nbool mesh_use_embedded_materials\n",
    ),
    ("dorsal_msgs/msg/Controls", CONTROLS_MSG),
];

/// The separator before each dependency's definition in a `ros2msg` schema.
const SEPARATOR: &str = "================================================================================\n";

/// The definition of `name` (`pkg/msg/Type`), if it is one of [`DEFINITIONS`].
fn definition(name: &str) -> Option<&'static str> {
    DEFINITIONS.iter().find(|(n, _)| *n == name).map(|(_, d)| *d)
}

/// The message types a definition's fields name (`pkg/Type`, as `pkg/msg/Type`), in order.
fn dependencies(text: &str) -> Vec<String> {
    text.lines()
        .map(|l| l.split('#').next().unwrap_or("").trim())
        .filter_map(|l| l.split_whitespace().next())
        .filter(|t| t.contains('/') && !t.contains('='))
        .map(|t| {
            let t = t.split('[').next().unwrap_or(t);
            let (pkg, ty) = t.split_once('/').expect("a field type with a package");
            format!("{pkg}/msg/{ty}")
        })
        .collect()
}

/// The `ros2msg` schema data of `name` (`pkg/msg/Type`): its definition, then each type it depends on (depth
/// first, each once) after a line of 80 `=` and `MSG: pkg/Type`, as rosbag2 writes them. None for an unknown type.
pub fn schema(name: &str) -> Option<String> {
    let mut text = definition(name)?.to_string();
    let mut seen = vec![name.to_string()];
    let mut stack: Vec<String> = dependencies(&text).into_iter().rev().collect();
    while let Some(dep) = stack.pop() {
        if seen.contains(&dep) {
            continue;
        }
        let body = definition(&dep)?;
        text.push_str(SEPARATOR);
        text.push_str(&format!("MSG: {}\n", dep.replacen("/msg/", "/", 1)));
        text.push_str(body);
        stack.extend(dependencies(body).into_iter().rev());
        seen.push(dep);
    }
    Some(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mcap_header_and_pose_have_ros2_cdr_layout() {
        let pose = PoseStamped {
            header: Header {
                stamp: Time { sec: 1, nanosec: 2 },
                frame_id: "world".into(),
            },
            pose: Pose {
                position: Point {
                    x: 1.5,
                    y: -2.0,
                    z: 3.0,
                },
                orientation: Quaternion::default(),
            },
        };
        let bytes = encode(&pose).unwrap();
        let mut expected = vec![0x00, 0x01, 0x00, 0x00, 1, 0, 0, 0, 2, 0, 0, 0, 6, 0, 0, 0];
        expected.extend(b"world\0");
        // 18 bytes of payload so far (after the encapsulation header): pad to 24, the f64s' alignment.
        expected.extend([0; 6]);
        for v in [1.5f64, -2.0, 3.0, 0.0, 0.0, 0.0, 1.0] {
            expected.extend(v.to_le_bytes());
        }
        assert_eq!(bytes, expected);
        assert_eq!(decode::<PoseStamped>(&bytes).unwrap(), pose);
    }

    #[test]
    fn mcap_sequences_and_bytes_are_counted_and_aligned() {
        let log = Log {
            stamp: Time::from_nanos(2_500_000_000),
            level: Log::INFO,
            name: "n".into(),
            msg: String::new(),
            line: 7,
            ..Default::default()
        };
        let bytes = encode(&log).unwrap();
        // stamp (8), level (1), pad to 12, "n\0" (4 + 2), pad to 20, "" (4 + 1), pad, file, pad, function, pad,
        // line.
        let mut expected = vec![0x00, 0x01, 0x00, 0x00, 2, 0, 0, 0, 0x00, 0x65, 0xcd, 0x1d, 20, 0, 0, 0];
        expected.extend([2, 0, 0, 0, b'n', 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0]);
        expected.extend([1, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 7, 0, 0, 0]);
        assert_eq!(bytes, expected);
        let path = Path {
            header: Header::default(),
            poses: vec![PoseStamped::default(); 2],
        };
        let back: Path = decode(&encode(&path).unwrap()).unwrap();
        assert_eq!(back, path);
        let marker = Marker {
            points: vec![Point { x: 1.0, y: 2.0, z: 3.0 }; 3],
            ..Default::default()
        };
        assert_eq!(decode::<Marker>(&encode(&marker).unwrap()).unwrap(), marker);
    }

    #[test]
    fn mcap_schemas_append_every_dependency_once() {
        for (name, _) in DEFINITIONS {
            let text = schema(name).unwrap_or_else(|| panic!("{name} has every dependency defined"));
            for dep in dependencies(&text) {
                let short = dep.replacen("/msg/", "/", 1);
                assert_eq!(
                    text.matches(&format!("MSG: {short}\n")).count(),
                    1,
                    "{name}: {short} once"
                );
            }
        }
        let pose = schema("geometry_msgs/msg/PoseStamped").unwrap();
        assert!(
            pose.starts_with("std_msgs/Header header\ngeometry_msgs/Pose pose\n====="),
            "{pose}"
        );
        let marker = schema("visualization_msgs/msg/Marker").unwrap();
        assert_eq!(marker.matches(SEPARATOR).count(), 11, "{marker}");
        assert!(schema("geometry_msgs/msg/Accel").is_none());
    }
}
