//! Triangle meshes of the vehicle, built from the same geometry as the model: the revolved Myring hull and the fin
//! plates. One builder, two consumers (the recordings and the renderer). Body frame, metres, z down.

use dorsal_core::model::forces::Controls;
use dorsal_core::model::hull::MyringHull;
use dorsal_core::model::vehicle::Vehicle;

/// An indexed triangle mesh with per-vertex normals (body frame, m).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// Unit vertex normals.
    pub normals: Vec<[f32; 3]>,
    /// Triangles, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
}

/// Stations along the hull (cosine-spaced: dense at the nose and tail) and segments around it of the revolved
/// hull mesh: ~2,200 triangles, smooth with interpolated normals and cheap on the CPU driver.
const HULL_STATIONS: usize = 40;
const HULL_SEGMENTS: usize = 28;

/// The hull surface of revolution r = R(x), closed at both ends, with normals from the profile's slope.
pub fn hull(hull: &MyringHull) -> Mesh {
    let (aft, fwd) = (hull.tail_x_m(), hull.nose_x_m);
    let mut mesh = Mesh::default();
    // Cosine spacing puts more stations at the nose and tail, where the profile curves.
    let xs: Vec<f64> = (0..HULL_STATIONS)
        .map(|i| {
            let t = i as f64 / (HULL_STATIONS - 1) as f64;
            aft + (fwd - aft) * 0.5 * (1.0 - (std::f64::consts::PI * t).cos())
        })
        .collect();
    let dx = 1e-4;
    for &x in &xs {
        let r = hull.radius_m(x.clamp(aft + 1e-9, fwd - 1e-9));
        let slope = (hull.radius_m((x + dx).min(fwd - 1e-9)) - hull.radius_m((x - dx).max(aft + 1e-9))) / (2.0 * dx);
        for j in 0..HULL_SEGMENTS {
            let phi = 2.0 * std::f64::consts::PI * j as f64 / HULL_SEGMENTS as f64;
            let (s, c) = phi.sin_cos();
            mesh.positions.push([x as f32, (r * c) as f32, (r * s) as f32]);
            let n = normalize([-slope, c, s]);
            mesh.normals.push(n);
        }
    }
    let ring = |i: usize, j: usize| (i * HULL_SEGMENTS + j % HULL_SEGMENTS) as u32;
    for i in 0..HULL_STATIONS - 1 {
        for j in 0..HULL_SEGMENTS {
            // Outward winding: x increases along i, the angle about +x along j.
            mesh.triangles.push([ring(i, j), ring(i, j + 1), ring(i + 1, j + 1)]);
            mesh.triangles.push([ring(i, j), ring(i + 1, j + 1), ring(i + 1, j)]);
        }
    }
    // End caps (flat discs at the truncated nose and tail).
    for (i, x, normal_x) in [(0, aft, -1.0f32), (HULL_STATIONS - 1, fwd, 1.0)] {
        let centre = mesh.positions.len() as u32;
        mesh.positions.push([x as f32, 0.0, 0.0]);
        mesh.normals.push([normal_x, 0.0, 0.0]);
        for j in 0..HULL_SEGMENTS {
            let (a, b) = (ring(i, j), ring(i, j + 1));
            mesh.triangles
                .push(if normal_x > 0.0 { [centre, a, b] } else { [centre, b, a] });
        }
    }
    mesh
}

/// A fin as a thin plate in its local frame: the root chord along x centred on the origin, the span along −z
/// (from the root at z = 0 up to the tip at z = −span), thickness 6 % of the chord. Place it with a transform.
pub fn fin_plate(chord_m: f64, span_m: f64) -> Mesh {
    let (half_chord, half_thickness) = (0.5 * chord_m, 0.03 * chord_m);
    // The tip chord is 70 % of the root chord, swept back, as the REMUS fins.
    let tip_fwd = half_chord - 0.3 * chord_m;
    let corners = |y: f64| -> [[f32; 3]; 4] {
        [
            [half_chord as f32, y as f32, 0.0],
            [-half_chord as f32, y as f32, 0.0],
            [-half_chord as f32, y as f32, -span_m as f32],
            [tip_fwd as f32, y as f32, -span_m as f32],
        ]
    };
    let mut mesh = Mesh::default();
    for (side, normal_y) in [(half_thickness, 1.0f32), (-half_thickness, -1.0)] {
        let base = mesh.positions.len() as u32;
        for p in corners(side) {
            mesh.positions.push(p);
            mesh.normals.push([0.0, normal_y, 0.0]);
        }
        let quad = [[base, base + 1, base + 2], [base, base + 2, base + 3]];
        for t in quad {
            mesh.triangles.push(if normal_y > 0.0 { [t[0], t[2], t[1]] } else { t });
        }
    }
    mesh
}

/// A unit arrow along +x from the origin to (1, 0, 0): a shaft of radius 0.012 and a cone head 0.15 long of
/// radius 0.035 (scale its x to the arrow's length).
pub fn arrow() -> Mesh {
    const SEGMENTS: usize = 16;
    let (shaft_r, head_r, head_start) = (0.012f32, 0.035f32, 0.85f32);
    let mut mesh = Mesh::default();
    let ring = |x: f32, r: f32, normal_x: f32, mesh: &mut Mesh| -> u32 {
        let start = mesh.positions.len() as u32;
        for j in 0..SEGMENTS {
            let phi = 2.0 * std::f32::consts::PI * j as f32 / SEGMENTS as f32;
            let (s, c) = phi.sin_cos();
            mesh.positions.push([x, r * c, r * s]);
            let n = normalize([normal_x as f64, c as f64, s as f64]);
            mesh.normals.push(n);
        }
        start
    };
    let band = |a: u32, b: u32, mesh: &mut Mesh| {
        for j in 0..SEGMENTS as u32 {
            let k = (j + 1) % SEGMENTS as u32;
            mesh.triangles.push([a + j, a + k, b + k]);
            mesh.triangles.push([a + j, b + k, b + j]);
        }
    };
    let s0 = ring(0.0, shaft_r, 0.0, &mut mesh);
    let s1 = ring(head_start, shaft_r, 0.0, &mut mesh);
    band(s0, s1, &mut mesh);
    let h0 = ring(head_start, head_r, 0.3, &mut mesh);
    let tip = mesh.positions.len() as u32;
    mesh.positions.push([1.0, 0.0, 0.0]);
    mesh.normals.push([1.0, 0.0, 0.0]);
    for j in 0..SEGMENTS as u32 {
        mesh.triangles.push([h0 + j, h0 + (j + 1) % SEGMENTS as u32, tip]);
    }
    // The back of the head.
    let back = mesh.positions.len() as u32;
    mesh.positions.push([head_start, 0.0, 0.0]);
    mesh.normals.push([-1.0, 0.0, 0.0]);
    for j in 0..SEGMENTS as u32 {
        mesh.triangles.push([back, h0 + (j + 1) % SEGMENTS as u32, h0 + j]);
    }
    mesh
}

/// Where a fin sits on the vehicle: its root centre in the body frame and the rotation that stands it on the hull.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinMount {
    /// Entity-style name (`rudder_upper`, `rudder_lower`, `stern_port`, `stern_starboard`, `dorsal`).
    pub name: &'static str,
    /// Root centre (body frame, m).
    pub root_m: [f64; 3],
    /// Rotation of the plate about the body x axis that points its span outward (rad): 0 up, π down, ±π/2 sideways.
    pub roll_rad: f64,
    /// Chord (m).
    pub chord_m: f64,
    /// Span (m).
    pub span_m: f64,
}

/// The four tail fins, the dorsal fin and (where the vehicle has one) the ventral fin, as mounts for [`fin_plate`].
pub fn fin_mounts(vehicle: &Vehicle) -> Vec<FinMount> {
    let h = &vehicle.hull;
    let (r, s) = (&vehicle.rudder, &vehicle.stern_plane);
    let rr = h.radius_m(r.x_m);
    let rs = h.radius_m(s.x_m);
    let d = &vehicle.dorsal_fin;
    let rd = h.radius_m(d.x_m);
    let half_pi = std::f64::consts::FRAC_PI_2;
    let ventral = vehicle.ventral_fin.as_ref().map(|v| FinMount {
        name: "ventral",
        root_m: [v.x_m, 0.0, h.radius_m(v.x_m)],
        roll_rad: std::f64::consts::PI,
        chord_m: v.chord_m(),
        span_m: v.span_m,
    });
    let mut mounts = vec![
        FinMount {
            name: "rudder_upper",
            root_m: [r.x_m, 0.0, -rr],
            roll_rad: 0.0,
            chord_m: r.area_m2 / r.span_m,
            span_m: r.span_m,
        },
        FinMount {
            name: "rudder_lower",
            root_m: [r.x_m, 0.0, rr],
            roll_rad: std::f64::consts::PI,
            chord_m: r.area_m2 / r.span_m,
            span_m: r.span_m,
        },
        FinMount {
            name: "stern_starboard",
            root_m: [s.x_m, rs, 0.0],
            roll_rad: half_pi,
            chord_m: s.area_m2 / s.span_m,
            span_m: s.span_m,
        },
        FinMount {
            name: "stern_port",
            root_m: [s.x_m, -rs, 0.0],
            roll_rad: -half_pi,
            chord_m: s.area_m2 / s.span_m,
            span_m: s.span_m,
        },
        FinMount {
            name: "dorsal",
            root_m: [d.x_m, 0.0, -rd],
            roll_rad: 0.0,
            chord_m: d.chord_m(),
            span_m: d.span_m,
        },
    ];
    mounts.extend(ventral);
    mounts
}

/// A mounted fin's deflection under `controls` (rad): the rudder's, the stern planes', the dorsal fin's, and the
/// ventral fin's (the dorsal's when linked, its own vehicle-file angle otherwise).
pub fn mount_deflection_rad(vehicle: &Vehicle, mount: &FinMount, controls: &Controls) -> f64 {
    match mount.name {
        "rudder_upper" | "rudder_lower" => controls.rudder_rad,
        "dorsal" => controls.dorsal_rad,
        "ventral" => match &vehicle.ventral_fin {
            Some(v) if !v.linked => v.angle_deg.to_radians(),
            _ => controls.dorsal_rad,
        },
        _ => controls.stern_plane_rad,
    }
}

/// Whether a mounted fin rises and folds with the dorsal fin's erected fraction (the dorsal, a linked ventral).
pub fn erects_with_dorsal(vehicle: &Vehicle, mount: &FinMount) -> bool {
    match mount.name {
        "dorsal" => true,
        "ventral" => vehicle.ventral_fin.as_ref().is_some_and(|v| v.linked),
        _ => false,
    }
}

/// Body-from-fin rotation of a mounted fin deflected by `deflection_rad` (a quaternion [x, y, z, w]): first the
/// deflection about the fin's own span axis (trailing edge to starboard for a vertical fin with δ > 0, down for a
/// horizontal one, see `model::conventions`), then the mount's roll about the body x axis.
pub fn body_from_fin_rotation(mount: &FinMount, deflection_rad: f64) -> [f32; 4] {
    use nalgebra::{UnitQuaternion, Vector3};
    let roll = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), mount.roll_rad);
    // Spinning the plate by a about its local z moves its trailing edge (local −x) to local y = −c·sin a. The roll
    // maps local y to body +y (upper rudder, dorsal), −y (lower rudder), +z (starboard plane), −z (port plane);
    // the trailing edge must go to body +y for the vertical fins and +z for the horizontal ones.
    let local_y_sign = match mount.name {
        "rudder_lower" | "stern_port" | "ventral" => -1.0,
        _ => 1.0,
    };
    let spin = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -local_y_sign * deflection_rad);
    let q = roll * spin;
    [q.i as f32, q.j as f32, q.k as f32, q.w as f32]
}

fn normalize(v: [f64; 3]) -> [f32; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [(v[0] / n) as f32, (v[1] / n) as f32, (v[2] / n) as f32]
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{UnitQuaternion, Vector3};

    fn rotate(q: [f32; 4], v: [f64; 3]) -> Vector3<f64> {
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            q[3] as f64,
            q[0] as f64,
            q[1] as f64,
            q[2] as f64,
        ));
        q * Vector3::from(v)
    }

    #[test]
    fn hull_mesh_follows_the_profile_with_outward_normals() {
        let vehicle = Vehicle::default_remus();
        let mesh = hull(&vehicle.hull);
        assert_eq!(mesh.positions.len(), mesh.normals.len());
        for (p, n) in mesh
            .positions
            .iter()
            .zip(&mesh.normals)
            .take(HULL_STATIONS * HULL_SEGMENTS)
        {
            let r = (p[1] * p[1] + p[2] * p[2]).sqrt() as f64;
            assert!((r - vehicle.hull.radius_m(p[0] as f64)).abs() < 1e-4);
            assert!(p[1] * n[1] + p[2] * n[2] >= -1e-6, "normal points inward");
        }
        let max_index = *mesh.triangles.iter().flatten().max().unwrap() as usize;
        assert!(max_index < mesh.positions.len());
    }

    #[test]
    fn deflected_fins_move_their_trailing_edges_as_the_conventions_say() {
        let vehicle = Vehicle::default_remus();
        let mounts = fin_mounts(&vehicle);
        let trailing_edge = [-0.05, 0.0, -0.02];
        for m in &mounts {
            let te = rotate(body_from_fin_rotation(m, 0.2), trailing_edge);
            match m.name {
                "rudder_upper" | "rudder_lower" | "dorsal" => assert!(te.y > 0.005, "{}: {te:?}", m.name),
                _ => assert!(te.z > 0.005, "{}: {te:?}", m.name),
            }
            // Undeflected, the span points away from the hull.
            let tip = rotate(body_from_fin_rotation(m, 0.0), [0.0, 0.0, -1.0]);
            let root = Vector3::from(m.root_m);
            assert!(tip.dot(&root) > 0.0, "{}: span points inward", m.name);
        }
    }
}
