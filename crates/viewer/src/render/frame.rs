//! What one frame shows, computed on the CPU from the simulation: object transforms, arrows and line vertices.
//! The GPU side only uploads these.

use glam::{Mat4, Quat, Vec3};

use super::camera::OrbitCamera;
use dorsal_core::engine::RunResult;
use dorsal_core::model::forces::{Controls, Family, ForceBreakdown};
use dorsal_core::model::motion::{Model, State};
use dorsal_core::waves::Sea;
use dorsal_outputs::mesh::{body_from_fin_rotation, erects_with_dorsal, fin_mounts, mount_deflection_rad};
use dorsal_outputs::style::{
    application_point, family_color, CURRENT_ARROW_M_PER_M_S, CURRENT_COLOR, DORSAL_COLOR, FIN_COLOR,
    FORCE_ARROW_N_PER_M, HULL_COLOR, PATH_COLOR,
};

/// Which mesh an object draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshKind {
    /// The revolved hull (built once per hull).
    Hull,
    /// The unit fin plate (scaled per fin).
    Fin,
    /// The unit arrow (scaled per force).
    Arrow,
}

/// One mesh instance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Object {
    /// The mesh.
    pub mesh: MeshKind,
    /// world_from_local.
    pub world_from_local: Mat4,
    /// Linear RGBA colour.
    pub color: [f32; 4],
    /// The force family an arrow draws (None for the hull and fins).
    pub family: Option<Family>,
}

/// One vertex of a line list.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct LineVertex {
    /// Earth-frame position (m).
    pub position: [f32; 3],
    /// Linear RGBA colour.
    pub color: [f32; 4],
}

/// Everything the renderer needs for one frame.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Frame {
    /// clip_from_world.
    pub clip_from_world: Mat4,
    /// Camera position (m).
    pub camera_m: Vec3,
    /// Mesh instances.
    pub objects: Vec<Object>,
    /// Line-list vertices (pairs).
    pub lines: Vec<LineVertex>,
}

/// What to show of the forces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArrowOptions {
    /// Visible families, in the order of [`Family::ALL`].
    pub visible: [bool; Family::COUNT],
    /// Newtons per metre of arrow.
    pub newtons_per_m: f64,
}

/// A second vehicle drawn translucent beside the first, with its own trail (the lab's ghost).
#[derive(Clone, Copy)]
pub struct GhostInput<'a> {
    /// Its model (geometry for the fins).
    pub model: &'a Model,
    /// Its state.
    pub state: &'a State,
    /// Its control angles.
    pub controls: &'a Controls,
    /// Its dorsal fin's erected fraction (0 … 1).
    pub dorsal_deploy: f32,
    /// Its trail (earth frame, m).
    pub trail: &'a [[f64; 3]],
}

/// The vehicle's ocean: its mission's path and the current it is in.
#[derive(Clone, Copy)]
pub struct OceanInput<'a> {
    /// The mission's waypoints (earth frame, m; empty without a mission).
    pub waypoints: &'a [[f64; 3]],
    /// Their acceptance radius (m).
    pub acceptance_radius_m: f64,
    /// The leg being sailed (from waypoint `leg` to `leg + 1`), drawn brighter.
    pub leg: Option<usize>,
    /// The water's velocity at the vehicle (earth frame, NED, m/s).
    pub current_m_s: [f64; 3],
    /// The simulated time (s): the current's arrows drift with the water.
    pub time_s: f64,
}

/// The water surface above a 6-DOF vehicle: the mean surface z = 0, or in waves the sea's elevation at the time
/// shown (the lab's animated sea).
#[derive(Clone, Copy)]
pub struct WaterSurface<'a> {
    /// The sea, in waves (none: a flat surface).
    pub sea: Option<&'a Sea>,
    /// The simulated time (s).
    pub time_s: f64,
}

/// Half the side of the animated sea's square around the vehicle (m) and the length of its segments (m): fine
/// enough for a 1 s wave (1.6 m long) to show as a wave, coarse enough that a 50-component sea costs well under a
/// millisecond a frame.
const SEA_HALF_M: f32 = 30.0;
const SEA_SEGMENT_M: f32 = 0.75;

/// Spacing of the current's arrows in the water (m): the seabed grid's cell.
pub const CURRENT_ARROW_SPACING_M: f64 = 5.0;

/// Longest current arrow drawn (m): a strong current's arrows stay shorter than their spacing.
pub const CURRENT_ARROW_MAX_M: f64 = 4.0;

/// Depth of the current's arrows below the vehicle (m): under its hull, above the seabed grid.
pub const CURRENT_ARROW_BELOW_M: f64 = 1.0;

/// Opacity of the ghost vehicle.
pub const GHOST_ALPHA: f32 = 0.35;

/// The inputs of one frame.
pub struct FrameInput<'a> {
    /// The model (geometry for the fins and force points).
    pub model: &'a Model,
    /// The vehicle's state.
    pub state: &'a State,
    /// The control angles.
    pub controls: &'a Controls,
    /// Dorsal-fin deployment, 0 (retracted) to 1 (erect), animated by the caller.
    pub dorsal_deploy: f32,
    /// Forces to draw, if any.
    pub forces: Option<(&'a ForceBreakdown, ArrowOptions)>,
    /// The trail (earth frame, m).
    pub trail: &'a [[f64; 3]],
    /// The camera.
    pub camera: &'a OrbitCamera,
    /// Viewport width / height.
    pub aspect: f32,
    /// The ghost vehicle, if shown.
    pub ghost: Option<GhostInput<'a>>,
    /// Draw the water surface above the vehicle (6-DOF): flat at z = 0, or the sea's.
    pub water_surface: Option<WaterSurface<'a>>,
    /// A force family to highlight (the others' arrows are dimmed).
    pub highlight: Option<Family>,
    /// The mission's path and the current, if the run has either.
    pub ocean: Option<OceanInput<'a>>,
}

/// sRGB byte colour to linear RGBA.
pub fn linear(c: [u8; 3], alpha: f32) -> [f32; 4] {
    let f = |v: u8| {
        let s = v as f32 / 255.0;
        if s <= 0.04045 {
            s / 12.92
        } else {
            ((s + 0.055) / 1.055).powf(2.4)
        }
    };
    [f(c[0]), f(c[1]), f(c[2]), alpha]
}

/// world_from_body of a state: translation, then the ZYX Euler rotation.
pub fn world_from_body(state: &State) -> Mat4 {
    let a = state.attitude_rad;
    let q = Quat::from_euler(glam::EulerRot::ZYX, a.z as f32, a.y as f32, a.x as f32);
    let p = state.position_m;
    Mat4::from_rotation_translation(q, Vec3::new(p.x as f32, p.y as f32, p.z as f32))
}

/// The last instant of a finished turn, every force arrow shown at the standard scale, the whole track as trail, seen
/// by `camera` (for screenshots and the frame benchmark).
pub fn turn_end(model: &Model, turn: &RunResult, camera: &OrbitCamera, aspect: f32) -> Frame {
    let last = turn.last();
    let state = last.state;
    let trail: Vec<[f64; 3]> = turn.samples.iter().map(|s| s.state.position_m.into()).collect();
    let forces = model.forces(&state, &last.actual);
    build(&FrameInput {
        model,
        state: &state,
        controls: &last.actual,
        dorsal_deploy: 1.0,
        forces: Some((
            &forces,
            ArrowOptions {
                visible: [true; Family::COUNT],
                newtons_per_m: FORCE_ARROW_N_PER_M,
            },
        )),
        trail: &trail,
        camera,
        aspect,
        ghost: None,
        water_surface: None,
        highlight: None,
        ocean: None,
    })
}

/// Depth of the seabed grid below the vehicle's start (m, z down).
pub const SEABED_DEPTH_M: f32 = 6.0;

/// The hull and fins of one vehicle (its fins deflected by `controls`, the dorsal fin at `dorsal_deploy`).
fn vehicle_objects(
    model: &Model,
    state: &State,
    controls: &Controls,
    dorsal_deploy: f32,
    tint: Option<([u8; 3], f32)>,
) -> Vec<Object> {
    let body = world_from_body(state);
    let color = |base: [u8; 3]| match tint {
        Some((c, alpha)) => linear(c, alpha),
        None => linear(base, 1.0),
    };
    let mut objects = vec![Object {
        mesh: MeshKind::Hull,
        world_from_local: body,
        color: color(HULL_COLOR),
        family: None,
    }];
    for mount in fin_mounts(&model.vehicle) {
        let is_dorsal = matches!(mount.name, "dorsal" | "ventral");
        let deploy = if erects_with_dorsal(&model.vehicle, &mount) {
            dorsal_deploy
        } else if mount.name == "ventral" && model.coefficients.ventral.is_none() {
            0.0
        } else {
            1.0
        };
        if deploy <= 0.01 {
            continue;
        }
        let deflection = mount_deflection_rad(&model.vehicle, &mount, controls);
        let q = body_from_fin_rotation(&mount, deflection);
        let root = Vec3::new(mount.root_m[0] as f32, mount.root_m[1] as f32, mount.root_m[2] as f32);
        let chord = mount.chord_m as f32;
        let local = Mat4::from_scale_rotation_translation(
            Vec3::new(chord, chord, mount.span_m as f32 * deploy),
            Quat::from_xyzw(q[0], q[1], q[2], q[3]),
            root,
        );
        objects.push(Object {
            mesh: MeshKind::Fin,
            world_from_local: body * local,
            color: color(if is_dorsal { DORSAL_COLOR } else { FIN_COLOR }),
            family: None,
        });
    }
    objects
}

/// Line-list vertices of a polyline.
fn polyline(points: &[[f64; 3]], color: [f32; 4], lines: &mut Vec<LineVertex>) {
    for pair in points.windows(2) {
        for p in pair {
            lines.push(LineVertex {
                position: [p[0] as f32, p[1] as f32, p[2] as f32],
                color,
            });
        }
    }
}

/// A square grid of 5 m cells, 120 m across, at depth `z`, centred near (x, y).
fn grid(x: f64, y: f64, z: f32, color: [f32; 4], lines: &mut Vec<LineVertex>) {
    let (cx, cy) = ((x / 5.0).round() as f32 * 5.0, (y / 5.0).round() as f32 * 5.0);
    let half = 60.0;
    let mut k = -half;
    while k <= half {
        for (a, b) in [
            ([cx + k, cy - half], [cx + k, cy + half]),
            ([cx - half, cy + k], [cx + half, cy + k]),
        ] {
            lines.push(LineVertex {
                position: [a[0], a[1], z],
                color,
            });
            lines.push(LineVertex {
                position: [b[0], b[1], z],
                color,
            });
        }
        k += 5.0;
    }
}

/// The sea's surface as a grid around (x, y), each line a polyline at z = −η(x, y, t) (NED: up is −z), its lines
/// 5 m apart as the flat grid's, fixed to the earth so that the waves run through them.
fn sea_grid(sea: &Sea, time_s: f64, x: f64, y: f64, color: [f32; 4], lines: &mut Vec<LineVertex>) {
    let (cx, cy) = ((x / 5.0).round() as f32 * 5.0, (y / 5.0).round() as f32 * 5.0);
    let steps = (2.0 * SEA_HALF_M / SEA_SEGMENT_M).round() as usize;
    let point = |px: f32, py: f32| LineVertex {
        position: [px, py, -sea.elevation_m(f64::from(px), f64::from(py), time_s) as f32],
        color,
    };
    let mut k = -SEA_HALF_M;
    while k <= SEA_HALF_M {
        for along_north in [true, false] {
            let at = |i: usize| {
                let s = -SEA_HALF_M + i as f32 * SEA_SEGMENT_M;
                if along_north {
                    point(cx + s, cy + k)
                } else {
                    point(cx + k, cy + s)
                }
            };
            let mut previous = at(0);
            for i in 1..=steps {
                let next = at(i);
                lines.push(previous);
                lines.push(next);
                previous = next;
            }
        }
        k += 5.0;
    }
}

/// A flat arrow of line segments from `tail` along `vector` (m), its head a quarter of its length.
fn line_arrow(tail: [f64; 3], vector: [f64; 3], color: [f32; 4], lines: &mut Vec<LineVertex>) {
    let v = glam::DVec3::from(vector);
    let length = v.length();
    if length < 1e-6 {
        return;
    }
    let tail = glam::DVec3::from(tail);
    let tip = tail + v;
    let along = v / length;
    // The head's barbs lie in the horizontal plane (sideways of a horizontal current), or in a vertical one.
    let side = along.cross(glam::DVec3::Z).try_normalize().unwrap_or(glam::DVec3::X);
    let head = 0.25 * length;
    let mut segment = |a: glam::DVec3, b: glam::DVec3| {
        for p in [a, b] {
            lines.push(LineVertex {
                position: p.as_vec3().to_array(),
                color,
            });
        }
    };
    segment(tail, tip);
    segment(tip, tip - head * along + 0.5 * head * side);
    segment(tip, tip - head * along - 0.5 * head * side);
}

/// The ocean's lines: the planned path (the leg being sailed brighter) with a ring of the acceptance radius at each
/// waypoint, and a lattice of current arrows around the vehicle, just below it, drifting with the water (each
/// [`CURRENT_ARROW_M_PER_M_S`] long per m/s, at most [`CURRENT_ARROW_MAX_M`]).
fn ocean_lines(ocean: &OceanInput, vehicle_m: [f64; 3], lines: &mut Vec<LineVertex>) {
    let w = ocean.waypoints;
    for (k, pair) in w.windows(2).enumerate() {
        let alpha = if ocean.leg == Some(k) { 1.0 } else { 0.45 };
        polyline(pair, linear(PATH_COLOR, alpha), lines);
    }
    const RING_SEGMENTS: usize = 24;
    for p in w {
        let ring: Vec<[f64; 3]> = (0..=RING_SEGMENTS)
            .map(|i| {
                let a = i as f64 / RING_SEGMENTS as f64 * std::f64::consts::TAU;
                [
                    p[0] + ocean.acceptance_radius_m * a.cos(),
                    p[1] + ocean.acceptance_radius_m * a.sin(),
                    p[2],
                ]
            })
            .collect();
        polyline(&ring, linear(PATH_COLOR, 0.7), lines);
    }
    let c = ocean.current_m_s;
    if c.iter().all(|v| v.abs() < 1e-9) {
        return;
    }
    let speed = c.iter().map(|v| v * v).sum::<f64>().sqrt();
    let scale = CURRENT_ARROW_M_PER_M_S.min(CURRENT_ARROW_MAX_M / speed);
    let vector = c.map(|v| v * scale);
    let spacing = CURRENT_ARROW_SPACING_M;
    // The lattice moves with the water (wrapped to one cell), so the arrows drift past a vehicle holding station.
    let drift = [0, 1].map(|i| (c[i] * ocean.time_s).rem_euclid(spacing));
    let cell = [0, 1].map(|i| (vehicle_m[i] / spacing).floor() * spacing);
    let color = linear(CURRENT_COLOR, 0.8);
    for i in -6..=6 {
        for j in -6..=6 {
            let tail = [
                cell[0] + i as f64 * spacing + drift[0],
                cell[1] + j as f64 * spacing + drift[1],
                vehicle_m[2] + CURRENT_ARROW_BELOW_M,
            ];
            line_arrow(tail, vector, color, lines);
        }
    }
}

/// Builds a frame.
pub fn build(input: &FrameInput) -> Frame {
    let body = world_from_body(input.state);
    let mut objects = vehicle_objects(input.model, input.state, input.controls, input.dorsal_deploy, None);
    if let Some((forces, options)) = input.forces {
        for (i, family) in Family::ALL.iter().enumerate() {
            if !options.visible[i] || !forces.has(*family) {
                continue;
            }
            let w = forces.get(*family);
            let vector = Vec3::new(w[0] as f32, w[1] as f32, w[2] as f32) / options.newtons_per_m as f32;
            let length = vector.length();
            if length < 1e-3 {
                continue;
            }
            let p = application_point(input.model, *family, &w);
            let origin = Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32);
            let rotation = Quat::from_rotation_arc(Vec3::X, vector / length);
            let local = Mat4::from_scale_rotation_translation(Vec3::new(length, 1.0, 1.0), rotation, origin);
            let dimmed = input.highlight.is_some_and(|h| h != *family);
            objects.push(Object {
                mesh: MeshKind::Arrow,
                world_from_local: body * local,
                color: linear(family_color(*family), if dimmed { 0.2 } else { 1.0 }),
                family: Some(*family),
            });
        }
    }

    let mut lines = Vec::new();
    polyline(
        input.trail,
        linear(dorsal_outputs::style::VEHICLE_COLOR, 1.0),
        &mut lines,
    );
    if let Some(g) = &input.ghost {
        objects.extend(vehicle_objects(
            g.model,
            g.state,
            g.controls,
            g.dorsal_deploy,
            Some((dorsal_outputs::style::GHOST_COLOR, GHOST_ALPHA)),
        ));
        polyline(g.trail, linear(dorsal_outputs::style::GHOST_COLOR, 1.0), &mut lines);
    }
    // Seabed grid around the vehicle and a drop line from the vehicle to it: the depth cue.
    let centre = input.state.position_m;
    if let Some(ocean) = &input.ocean {
        ocean_lines(ocean, centre.into(), &mut lines);
    }
    grid(
        centre.x,
        centre.y,
        SEABED_DEPTH_M,
        linear([70, 110, 130], 1.0),
        &mut lines,
    );
    let surface_color = linear([150, 210, 235], 0.5);
    let top = match input.water_surface {
        None => centre.z as f32,
        Some(WaterSurface { sea: None, .. }) => {
            grid(centre.x, centre.y, 0.0, surface_color, &mut lines);
            0.0
        }
        Some(WaterSurface { sea: Some(sea), time_s }) => {
            sea_grid(sea, time_s, centre.x, centre.y, surface_color, &mut lines);
            -sea.elevation_m(centre.x, centre.y, time_s) as f32
        }
    };
    let drop_color = linear([200, 220, 230], 0.6);
    let v = [centre.x as f32, centre.y as f32, centre.z as f32];
    lines.push(LineVertex {
        position: [v[0], v[1], top],
        color: drop_color,
    });
    lines.push(LineVertex {
        position: [v[0], v[1], SEABED_DEPTH_M.max(v[2])],
        color: drop_color,
    });

    Frame {
        clip_from_world: input.camera.clip_from_world(input.aspect),
        camera_m: input.camera.eye_m(),
        objects,
        lines,
    }
}

/// The force family whose arrow passes within `radius_px` of `cursor_px` in a viewport of `size_px`, if any.
pub fn pick_arrow(frame: &Frame, cursor_px: [f32; 2], size_px: [f32; 2], radius_px: f32) -> Option<Family> {
    let to_px = |p: Vec3| {
        let clip = frame.clip_from_world * p.extend(1.0);
        (clip.w > 0.0).then(|| {
            let ndc = clip / clip.w;
            glam::Vec2::new((ndc.x + 1.0) * 0.5 * size_px[0], (1.0 - ndc.y) * 0.5 * size_px[1])
        })
    };
    let cursor = glam::Vec2::from(cursor_px);
    frame
        .objects
        .iter()
        .filter_map(|o| {
            let family = o.family?;
            let (a, b) = (
                to_px(o.world_from_local.transform_point3(Vec3::ZERO))?,
                to_px(o.world_from_local.transform_point3(Vec3::X))?,
            );
            let ab = b - a;
            let t = ((cursor - a).dot(ab) / ab.length_squared().max(1e-6)).clamp(0.0, 1.0);
            let d = (a + t * ab - cursor).length();
            (d <= radius_px).then_some((family, d))
        })
        .min_by(|x, y| x.1.total_cmp(&y.1))
        .map(|(f, _)| f)
}

#[cfg(test)]
mod tests {
    use super::*;
    use dorsal_core::model::vehicle::{DorsalOverride, Vehicle};

    #[test]
    fn frame_holds_hull_fins_arrows_and_trail() {
        let vehicle = DorsalOverride {
            x_m: Some(0.15),
            ..Default::default()
        }
        .apply(&Vehicle::default_remus())
        .unwrap();
        let model = Model::new(&vehicle).expect("the vehicle has a model");
        let mut state = State::straight(1.4);
        state.velocity_m_s.y = -0.1;
        state.rate_rad_s.z = 0.2;
        let controls = model.controls(0.15);
        let forces = model.forces(&state, &controls);
        let camera = OrbitCamera::default();
        let trail = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.1, 0.0]];
        let options = ArrowOptions {
            visible: [true; Family::COUNT],
            newtons_per_m: 10.0,
        };
        let input = FrameInput {
            model: &model,
            state: &state,
            controls: &controls,
            dorsal_deploy: 1.0,
            forces: Some((&forces, options)),
            trail: &trail,
            camera: &camera,
            aspect: 16.0 / 9.0,
            ghost: None,
            water_surface: None,
            highlight: None,
            ocean: None,
        };
        let frame = build(&input);
        let count = |k: MeshKind| frame.objects.iter().filter(|o| o.mesh == k).count();
        assert_eq!(count(MeshKind::Hull), 1);
        assert_eq!(count(MeshKind::Fin), 5, "four tail fins and the dorsal fin");
        assert!(count(MeshKind::Arrow) >= 6);
        assert_eq!(frame.lines.len() % 2, 0);
        // Retracted: no dorsal fin drawn; arrows off: none drawn.
        let frame = build(&FrameInput {
            dorsal_deploy: 0.0,
            forces: None,
            ..input
        });
        assert_eq!(frame.objects.iter().filter(|o| o.mesh == MeshKind::Fin).count(), 4);
        assert_eq!(frame.objects.iter().filter(|o| o.mesh == MeshKind::Arrow).count(), 0);
    }

    #[test]
    fn the_ocean_draws_the_path_its_rings_and_current_arrows_along_the_flow() {
        let model = Model::new(&Vehicle::default_remus()).expect("the vehicle has a model");
        let state = State::straight(1.5);
        let controls = model.controls(0.0);
        let camera = OrbitCamera::default();
        let waypoints = [[0.0, 0.0, 0.0], [100.0, 0.0, 0.0], [100.0, 20.0, 0.0]];
        let input = |current_m_s: [f64; 3]| FrameInput {
            model: &model,
            state: &state,
            controls: &controls,
            dorsal_deploy: 0.0,
            forces: None,
            trail: &[],
            camera: &camera,
            aspect: 1.5,
            ghost: None,
            water_surface: None,
            highlight: None,
            ocean: Some(OceanInput {
                waypoints: &waypoints,
                acceptance_radius_m: 5.0,
                leg: Some(1),
                current_m_s,
                time_s: 3.0,
            }),
        };
        let still = build(&input([0.0; 3])).lines;
        let plain = build(&FrameInput {
            ocean: None,
            ..input([0.0; 3])
        })
        .lines;
        // Two legs (2 vertices each) and a ring of 24 segments at each of the three waypoints.
        assert_eq!(still.len() - plain.len(), 2 * 2 + 3 * 24 * 2);
        let path = linear(PATH_COLOR, 1.0);
        let bright: Vec<_> = still.iter().filter(|v| v.color == path).collect();
        assert_eq!(bright.len(), 2, "the leg being sailed is the bright one");
        assert_eq!(bright[1].position, [100.0, 20.0, 0.0]);
        // A 0.2 m/s current toward the east: 13 × 13 arrows of three segments, each shaft 2 m east, 1 m below.
        let flowing = build(&input([0.0, 0.2, 0.0])).lines;
        let arrows = flowing.len() - still.len();
        assert_eq!(arrows, 13 * 13 * 3 * 2);
        let shaft = &flowing[still.len()..still.len() + 2];
        let d: Vec<f32> = (0..3).map(|k| shaft[1].position[k] - shaft[0].position[k]).collect();
        assert!(
            d[0].abs() < 1e-5 && (d[1] - 2.0).abs() < 1e-5 && d[2].abs() < 1e-5,
            "{d:?}"
        );
        assert!((shaft[0].position[2] - CURRENT_ARROW_BELOW_M as f32).abs() < 1e-6);
        // The lattice drifts with the water: 0.6 m east after 3 s.
        assert!(
            ((shaft[0].position[1] + 30.0).rem_euclid(5.0) - 0.6).abs() < 1e-4,
            "{:?}",
            shaft[0]
        );
    }

    #[test]
    fn the_sea_surface_is_the_waves_elevation_and_a_calm_one_is_flat() {
        let model = Model::new(&Vehicle::default_remus()).expect("the vehicle has a model");
        let mut state = State::straight(1.4);
        state.position_m = nalgebra::Vector3::new(3.0, -2.0, 2.0);
        let controls = model.controls(0.0);
        let camera = OrbitCamera::default();
        let sea = Sea::regular(1.0, 8.0, 210.0, None).unwrap();
        let frame_with = |surface: Option<WaterSurface>| {
            build(&FrameInput {
                model: &model,
                state: &state,
                controls: &controls,
                dorsal_deploy: 0.0,
                forces: None,
                trail: &[],
                camera: &camera,
                aspect: 1.5,
                ghost: None,
                water_surface: surface,
                highlight: None,
                ocean: None,
            })
        };
        let flat = frame_with(Some(WaterSurface { sea: None, time_s: 0.0 }));
        let wavy = frame_with(Some(WaterSurface {
            sea: Some(&sea),
            time_s: 2.5,
        }));
        // The lines above the seabed (z < 6 m, the surface's): flat at 0, or at −η there and then (±0.5 m).
        let surface =
            |f: &Frame| -> Vec<[f32; 3]> { f.lines.iter().map(|l| l.position).filter(|p| p[2] < 1.0).collect() };
        assert!(surface(&flat).iter().all(|p| p[2] == 0.0));
        let points = surface(&wavy);
        assert!(points.len() > 1000, "{}", points.len());
        let (lo, hi) = points
            .iter()
            .fold((f32::MAX, f32::MIN), |(a, b), p| (a.min(p[2]), b.max(p[2])));
        assert!(lo < -0.45 && hi > 0.45, "{lo} {hi}");
        for p in points.iter().step_by(97) {
            let eta = sea.elevation_m(f64::from(p[0]), f64::from(p[1]), 2.5);
            assert!((f64::from(p[2]) + eta).abs() < 1e-5, "{p:?} vs η {eta}");
        }
    }

    #[test]
    fn the_arrow_under_the_pointer_names_its_family() {
        let model = Model::new(&Vehicle::default_remus()).expect("the vehicle has a model");
        let mut state = State::straight(1.4);
        state.rate_rad_s.z = 0.2;
        let controls = model.controls(0.3);
        let forces = model.forces(&state, &controls);
        let camera = OrbitCamera {
            elevation_rad: 1.4,
            distance_m: 3.0,
            ..Default::default()
        };
        let only_rudder = Family::ALL.map(|f| f == Family::Rudder);
        let frame = build(&FrameInput {
            model: &model,
            state: &state,
            controls: &controls,
            dorsal_deploy: 0.0,
            forces: Some((
                &forces,
                ArrowOptions {
                    visible: only_rudder,
                    newtons_per_m: 5.0,
                },
            )),
            trail: &[],
            camera: &camera,
            aspect: 1.5,
            ghost: None,
            water_surface: None,
            highlight: None,
            ocean: None,
        });
        let arrow = frame.objects.iter().find(|o| o.family == Some(Family::Rudder)).unwrap();
        let size = [600.0, 400.0];
        let clip = frame.clip_from_world
            * arrow
                .world_from_local
                .transform_point3(Vec3::new(0.5, 0.0, 0.0))
                .extend(1.0);
        let ndc = clip / clip.w;
        let mid = [(ndc.x + 1.0) * 0.5 * size[0], (1.0 - ndc.y) * 0.5 * size[1]];
        assert_eq!(pick_arrow(&frame, mid, size, 4.0), Some(Family::Rudder));
        assert_eq!(pick_arrow(&frame, [mid[0] + 60.0, mid[1] + 60.0], size, 4.0), None);
    }
}
