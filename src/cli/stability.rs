//! `dorsal stability`: the straight run's trim and linear stability (eigenvalues and modes, criteria C and C_v,
//! neutral point, Nomoto K and T, the linear derivatives), for one configuration or one row per point of a
//! product of dorsal-fin x, area, angle and speed (the fin's root locus).

use std::path::PathBuf;

use anyhow::{bail, Result};
use clap::Args;
use nalgebra::Complex;
use rayon::prelude::*;

use super::args::{apply_dorsal, load_vehicle};
use super::sweep::parse_range;
use crate::analysis::stability::{damping_ratio, period_s, time_constant_s, Stability};
use crate::analysis::stability_report::StabilityReport;
use crate::analysis::trim::TrimError;
use crate::model::motion::Model;
use crate::model::vehicle::{DorsalOverride, Vehicle, DEFAULT_PRESET};
use crate::output::check_distinct;

/// Flags of `dorsal stability`. Each fin flag and `--speed` takes one value, `START:STOP:STEP` or a comma list.
#[derive(Debug, Clone, Args)]
pub struct StabilityArgs {
    /// Vehicle file (TOML) or preset name.
    #[arg(long, value_name = "FILE|PRESET", default_value = DEFAULT_PRESET)]
    pub vehicle: String,
    /// Dorsal-fin centre x (m, positive forward of the CG; the chord must lie on the hull); deploys the fin.
    #[arg(long, value_name = "M|RANGE", allow_hyphen_values = true)]
    pub dorsal_x: Option<String>,
    /// Dorsal-fin planform area (m², in (0, 1]; the chord must fit on the hull); deploys the fin.
    #[arg(long, value_name = "M2|RANGE", allow_hyphen_values = true)]
    pub dorsal_area: Option<String>,
    /// Dorsal-fin angle (deg, within the vehicle's limit, ±45° for the presets); deploys the fin.
    #[arg(long, value_name = "DEG|RANGE", allow_hyphen_values = true)]
    pub dorsal_angle: Option<String>,
    /// Retract the dorsal fin.
    #[arg(long, conflicts_with_all = ["dorsal_x", "dorsal_area", "dorsal_angle"])]
    pub no_dorsal: bool,
    /// The fins' planforms and the ventral fin.
    #[command(flatten)]
    pub fins: super::args::FinShapeArgs,
    /// Speed of the straight run (m/s, at most 10); default the vehicle's steady speed. The thrust is trimmed to
    /// suit; below about 0.5 m/s (the presets) the stern planes cannot hold it level, and the speed is refused so.
    #[arg(long, value_name = "M_S|RANGE", allow_hyphen_values = true)]
    pub speed: Option<String>,
    /// Print JSON (one object, or an array with one object per point).
    #[arg(long)]
    pub json: bool,
    /// Write one CSV row per point here (`-`: standard output).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
}

/// Most points one call may ask for.
const MAX_POINTS: usize = 100_000;
/// Fastest speed a trim is sought at (m/s).
const MAX_SPEED_M_S: f64 = 10.0;

/// One configuration: the fin's settings and the speed (`None`: the vehicle's steady speed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// The dorsal-fin changes.
    pub dorsal: DorsalOverride,
    /// The speed (m/s).
    pub speed_m_s: Option<f64>,
}

/// The CSV header of the rows.
pub const CSV_HEADER: &str = "dorsal_deployed,dorsal_x_m,dorsal_area_m2,dorsal_angle_deg,speed_m_s,criterion,stable,\
slow_eigenvalue_re,slow_eigenvalue_im,fast_eigenvalue_re,fast_eigenvalue_im,slow_time_constant_s,neutral_point_x_m,\
nomoto_K_per_s,nomoto_T_s,trim_rudder_deg,vertical_criterion,vertical_stable,vertical_slowest_re,vertical_slowest_im";

/// Runs `dorsal stability`.
pub fn run(args: &StabilityArgs) -> Result<()> {
    let base = load_vehicle("--vehicle", &args.vehicle)?;
    let points = points_of(args)?;
    check_distinct(&[("--csv", args.csv.as_deref())])?;
    let csv = args
        .csv
        .as_deref()
        .map(|p| super::stdout::TextOutput::reserve(p, "--csv", args.json))
        .transpose()?;
    let csv_to_stdout = matches!(csv, Some(super::stdout::TextOutput::Stdout));
    let (stabilities, vehicles) = analyse_points(&points, &base)?;
    let results: Vec<(Stability, &Vehicle)> = stabilities
        .into_iter()
        .zip(&points)
        .map(|(s, p)| (s, &vehicles[&fin_key(&p.dorsal)]))
        .collect();
    if let Some(out) = csv {
        let mut text = String::from(CSV_HEADER);
        text.push('\n');
        for (s, vehicle) in &results {
            text.push_str(&csv_row(s, vehicle));
            text.push('\n');
        }
        out.write_all(&text)?;
    }
    if csv_to_stdout {
        return Ok(());
    }
    if args.json {
        let reports: Vec<StabilityReport> = results.iter().map(|(s, v)| StabilityReport::new(s, v)).collect();
        match reports.as_slice() {
            [one] => crate::cli::stdout::write_json(one)?,
            all => crate::cli::stdout::write_json(&all)?,
        }
    } else if results.len() == 1 {
        print_report(&results[0].0, results[0].1)?;
    } else if args.csv.is_none() {
        // CSV, as it is (the text's tidying is for people).
        let mut csv = format!("{CSV_HEADER}\n");
        for (s, vehicle) in &results {
            csv.push_str(&csv_row(s, vehicle));
            csv.push('\n');
        }
        crate::cli::stdout::write(&csv)?;
    }
    Ok(())
}

/// The points of the flags' axes (every fin × speed), within their bounds.
fn points_of(args: &StabilityArgs) -> Result<Vec<Point>> {
    let axis = |flag: &str, v: &Option<String>| -> Result<Vec<Option<f64>>> {
        Ok(match v {
            Some(text) => parse_range(flag, text)?.into_iter().map(Some).collect(),
            None => vec![None],
        })
    };
    let (xs, areas, angles, speeds) = (
        axis("--dorsal-x", &args.dorsal_x)?,
        axis("--dorsal-area", &args.dorsal_area)?,
        axis("--dorsal-angle", &args.dorsal_angle)?,
        axis("--speed", &args.speed)?,
    );
    if let Some(bad) = speeds.iter().flatten().find(|s| !(**s > 0.0 && **s <= MAX_SPEED_M_S)) {
        bail!("--speed {bad}: allowed (0, {MAX_SPEED_M_S}] m/s");
    }
    let count = xs.len() * areas.len() * angles.len() * speeds.len();
    if count > MAX_POINTS {
        bail!("the axes ask for {count} points, at most {MAX_POINTS}");
    }
    let mut points = Vec::with_capacity(count);
    for &area_m2 in &areas {
        for &x_m in &xs {
            for &angle_deg in &angles {
                for &speed_m_s in &speeds {
                    points.push(Point {
                        dorsal: DorsalOverride {
                            x_m,
                            area_m2,
                            angle_deg,
                            retract: args.no_dorsal,
                            planform: args.fins.dorsal_planform(),
                            ventral: args.fins.ventral(),
                        },
                        speed_m_s,
                    });
                }
            }
        }
    }
    Ok(points)
}

/// The vehicle of each distinct fin setting, by [`fin_key`].
type FinVehicles = std::collections::HashMap<[u64; 4], Vehicle>;

/// Every point's analysis, in order, and the vehicle of each distinct fin (checked before any analysis, naming
/// the flag of a bad value).
fn analyse_points(points: &[Point], base: &Vehicle) -> Result<(Vec<Stability>, FinVehicles)> {
    // The first point alone first: a range that starts where no trim exists fails at once, and its time (its
    // vehicle's check, its analysis) projects the whole range's, said before a long one starts.
    let started = std::time::Instant::now();
    let first_vehicle = apply_dorsal(&points[0].dorsal, base)?;
    let first = analyse(&points[0], &first_vehicle)?;
    let distinct: std::collections::HashSet<[u64; 4]> = points.iter().map(|p| fin_key(&p.dorsal)).collect();
    let threads = rayon::current_num_threads() as f64;
    let projected_s = started.elapsed().as_secs_f64() * (points.len() + distinct.len()) as f64 / threads;
    if projected_s > 20.0 {
        eprintln!("stability: {} points, projected {projected_s:.0} s", points.len());
    }
    // Every point's vehicle is checked before the analyses, naming the flag of a bad value; once per distinct fin
    // (a range of speeds shares one).
    let mut seen = std::collections::HashSet::new();
    let fins: Vec<DorsalOverride> = points
        .iter()
        .map(|p| p.dorsal)
        .filter(|d| seen.insert(fin_key(d)))
        .collect();
    let vehicles: std::collections::HashMap<[u64; 4], Vehicle> = fins
        .par_iter()
        .map(|d| apply_dorsal(d, base).map(|v| (fin_key(d), v)))
        .collect::<Result<_>>()?;
    let mut stabilities = vec![first.0];
    stabilities.extend(
        points[1..]
            .par_iter()
            .map(|p| analyse(p, &vehicles[&fin_key(&p.dorsal)]).map(|(s, _)| s))
            .collect::<Result<Vec<_>, _>>()?,
    );
    Ok((stabilities, vehicles))
}

/// One point's analysis on its vehicle.
fn analyse<'v>(point: &Point, vehicle: &'v Vehicle) -> Result<(Stability, &'v Vehicle), TrimError> {
    let model = Model::new(vehicle)?;
    Stability::analyse(&model, point.speed_m_s).map(|s| (s, vehicle))
}

/// A key of a point's fin settings (its vehicle), for checking each distinct one once.
fn fin_key(d: &DorsalOverride) -> [u64; 4] {
    let bits = |v: Option<f64>| v.map_or(u64::MAX, f64::to_bits);
    [bits(d.x_m), bits(d.area_m2), bits(d.angle_deg), d.retract as u64]
}

/// One CSV row (the columns of [`CSV_HEADER`]).
pub fn csv_row(s: &Stability, vehicle: &Vehicle) -> String {
    let h = &s.horizontal;
    let d = &vehicle.dorsal_fin;
    let [slow, fast] = h.eigenvalues;
    let vslow = s.vertical.eigenvalues[0];
    format!(
        "{},{},{},{},{},{:e},{},{},{},{},{},{},{},{},{},{},{:e},{},{},{}",
        d.deployed,
        d.x_m,
        d.area_m2,
        d.angle_deg,
        s.speed_m_s,
        h.criterion,
        h.stable(),
        slow.re,
        slow.im,
        fast.re,
        fast.im,
        h.slow_time_constant_s(),
        h.neutral_point_x_m,
        h.nomoto_k_per_s,
        h.nomoto_t_s(),
        h.trim.controls.rudder_rad.to_degrees(),
        s.vertical.criterion,
        s.vertical.stable(),
        vslow.re,
        vslow.im
    )
}

/// Formats an eigenvalue with its time constant or period and damping.
fn eigen_text(l: Complex<f64>) -> String {
    match period_s(l) {
        Some(period) => format!(
            "{:+.4} {:+.4}i 1/s  (period {period:.2} s, damping ratio {:.3})",
            l.re,
            l.im,
            damping_ratio(l)
        ),
        None => format!("{:+.4} 1/s          (time constant {:.2} s)", l.re, time_constant_s(l)),
    }
}

/// The human-readable report of one configuration.
fn print_report(s: &Stability, vehicle: &Vehicle) -> Result<()> {
    let h = &s.horizontal;
    let verdict = |stable: bool| if stable { "stable" } else { "UNSTABLE" };
    crate::outln!("{}", vehicle.name);
    crate::outln!("dorsal fin: {}", vehicle.dorsal_fin.describe());
    crate::outln!("straight run at {:.4} m/s", s.speed_m_s);
    let t6 = &s.trim_6dof;
    crate::outln!(
        "  trim (3-DOF): rudder {:+.3}°, sway {:+.4} m/s; (6-DOF): pitch {:+.3}°, roll {:+.3}°, stern planes {:+.3}°, \
         rudder {:+.3}°, thrust {:.3} N",
        h.trim.controls.rudder_rad.to_degrees(),
        h.trim.state.velocity_m_s.y,
        t6.state.attitude_rad.y.to_degrees(),
        t6.state.attitude_rad.x.to_degrees(),
        t6.controls.stern_plane_rad.to_degrees(),
        t6.controls.rudder_rad.to_degrees(),
        t6.thrust_n
    );
    crate::outln!();
    crate::outln!("horizontal plane (sway–yaw):");
    for l in h.eigenvalues {
        crate::outln!("  λ = {}", eigen_text(l));
    }
    crate::outln!(
        "  C = Y′v·N′r − N′v·Y′r = {:+.4e}  → {} (C > 0 is straight-line stable)",
        h.criterion,
        verdict(h.criterion > 0.0)
    );
    crate::outln!("  neutral point x_np = N_v/Y_v = {:+.4} m", h.neutral_point_x_m);
    let [t1, t2, t3] = h.nomoto_t1_t2_t3_s;
    crate::outln!(
        "  Nomoto: K = {:.4} 1/s, T = T1 + T2 − T3 = {:.3} s (T1 {t1:.3} s, T2 {t2:.3} s, T3 {t3:.3} s)",
        h.nomoto_k_per_s,
        h.nomoto_t_s()
    );
    crate::outln!();
    crate::outln!("vertical plane (heave–pitch with θ):");
    for &l in &s.vertical.eigenvalues {
        crate::outln!("  λ = {}", eigen_text(l));
    }
    crate::outln!(
        "  C_v = Z′w·M′q − M′w·Z′q = {:+.4e}  → {} at high speed; with the restoring moment: {}",
        s.vertical.criterion,
        verdict(s.vertical.criterion > 0.0),
        verdict(s.vertical.stable())
    );
    crate::outln!();
    crate::outln!("full 6-DOF system (the position and heading add four zero eigenvalues):");
    for m in &s.six_dof {
        crate::outln!("  {:<12} λ = {}", m.kind.name(), eigen_text(m.eigenvalue));
    }
    crate::outln!();
    let d = &s.derivatives;
    crate::outln!("linear derivatives (dimensional SI | prime):");
    for (name, dim, prime) in [
        ("Y_v", d.Y_v, d.Y_v_prime),
        ("Y_r", d.Y_r, d.Y_r_prime),
        ("N_v", d.N_v, d.N_v_prime),
        ("N_r", d.N_r, d.N_r_prime),
        ("Y_δr", d.Y_delta_r, d.Y_delta_r_prime),
        ("N_δr", d.N_delta_r, d.N_delta_r_prime),
        ("Z_w", d.Z_w, d.Z_w_prime),
        ("Z_q", d.Z_q, d.Z_q_prime),
        ("M_w", d.M_w, d.M_w_prime),
        ("M_q", d.M_q, d.M_q_prime),
        ("M_θ", d.M_theta, d.M_theta_prime),
        ("Z_δs", d.Z_delta_s, d.Z_delta_s_prime),
        ("M_δs", d.M_delta_s, d.M_delta_s_prime),
    ] {
        crate::outln!("  {name:<5} {dim:>12.4} | {prime:>+12.5e}");
    }
    Ok(())
}
