//! The report's fin designer (issue 31, `docs/fins.md`, `docs/design.md`): the planform study (span against chord
//! at the thesis's area: lift slope, turn, straight-run drag), the dorsal fin against the dorsal + anal pair in 6-DOF
//! (roll, yaw rate), and the optimiser's Pareto front of turning against drag beside the best of a dense grid.

use std::fmt::Write as _;
use std::path::Path;

use rayon::prelude::*;

use super::error::{ReportError, Result};
use super::plots::{figure, line_panel, Series};
use dorsal_core::maneuvers::turn::{run_turn, TurnSpec};
use dorsal_core::model::motion::Dof;
use dorsal_core::model::table::FinEntry;
use dorsal_core::model::vehicle::{DorsalOverride, PlanformChange, Vehicle, VentralOverride};
use dorsal_core::studies::design::{design, drag_increase_pct, Design, DesignSpec, Goal, Objective, Variable};
use dorsal_core::Simulator;

/// The fin's station in the planform and pair studies (m).
const FIN_X_M: f64 = 0.15;
/// The thesis's fin area (m²).
const AREA_M2: f64 = 0.0062;
/// The spans of the planform study at that area (m).
const SPANS_M: [f64; 7] = [0.05, 0.07, 0.0943, 0.12, 0.15, 0.17, 0.19];
/// The rudder angles of the 6-DOF pair study (deg).
const RUDDERS_DEG: [f64; 6] = [5.0, 10.0, 15.0, 20.0, 25.0, 30.0];
/// The optimiser's budget and the grid it is held against (fin x × angle).
const BUDGET: usize = 200;
const GRID: (usize, usize) = (25, 40);

/// One span of the planform study.
#[derive(Debug, Clone)]
pub struct PlanformRow {
    /// Span (m).
    pub span_m: f64,
    /// Effective aspect ratio 2b²/S.
    pub aspect_ratio: f64,
    /// Lift slope (1/rad).
    pub lift_slope: f64,
    /// The 15° turn's steady yaw rate (deg/s) and radius (m), 3-DOF.
    pub yaw_rate_deg_s: f64,
    /// Radius (m).
    pub radius_m: f64,
    /// The straight run's speed (m/s).
    pub steady_speed_m_s: f64,
}

/// One rudder angle of the pair study: (roll deg, yaw rate deg/s) bare, with the dorsal fin, with the pair.
pub type PairRow = (f64, [(f64, f64); 3]);

/// The fin studies.
#[derive(Debug, Clone)]
pub struct FinStudies {
    /// The planform study.
    pub planform: Vec<PlanformRow>,
    /// The bare vehicle's 15° turn: (yaw rate deg/s, radius m, straight-run speed m/s).
    pub bare: (f64, f64, f64),
    /// The pair study.
    pub pair: Vec<PairRow>,
    /// The optimiser's design with its front.
    pub design: Design,
    /// The best of the grid: (radius m, fin x m, angle deg, its drag increase %).
    pub grid_best: (f64, f64, f64, f64),
    /// The thesis's fin (0.15 m, 0°): (radius m, drag increase %).
    pub thesis_fin: (f64, f64),
}

fn fin(x_m: f64, angle_deg: f64, planform: PlanformChange, ventral: VentralOverride) -> Result<Vehicle> {
    Ok(DorsalOverride {
        x_m: Some(x_m),
        angle_deg: Some(angle_deg),
        planform,
        ventral,
        ..Default::default()
    }
    .apply(&Vehicle::default_remus())?)
}

/// A design's point's metric.
fn metric(p: &dorsal_core::studies::design::DesignPoint, name: &str) -> f64 {
    p.metrics.get(name).copied().flatten().unwrap_or(f64::NAN)
}

/// Runs the fin studies on the default preset.
pub fn run_fin_studies() -> Result<FinStudies> {
    let turn = |vehicle: Vehicle, rudder_deg: f64, dof: Dof| -> Result<(f64, f64, f64, f64)> {
        let simulator = Simulator::new(vehicle)?;
        let spec = TurnSpec {
            rudder_deg,
            dof,
            ..Default::default()
        };
        let m = run_turn(&simulator, &spec)?.metrics;
        Ok((
            m.roll_deg.unwrap_or(0.0),
            m.yaw_rate_deg_s,
            m.radius_m.unwrap_or(f64::NAN),
            simulator.model().steady_speed_m_s(),
        ))
    };
    let planform = SPANS_M
        .par_iter()
        .map(|&span| {
            let v = DorsalOverride {
                x_m: Some(FIN_X_M),
                area_m2: Some(AREA_M2),
                planform: PlanformChange {
                    span_m: Some(span),
                    ..Default::default()
                },
                ..Default::default()
            }
            .apply(&Vehicle::default_remus())?;
            let entry = FinEntry::of(&v).remove(0);
            let (_, yaw_rate_deg_s, radius_m, steady_speed_m_s) = turn(v, 15.0, Dof::Three)?;
            Ok(PlanformRow {
                span_m: span,
                aspect_ratio: entry.aspect_ratio,
                lift_slope: entry.lift_slope,
                yaw_rate_deg_s,
                radius_m,
                steady_speed_m_s,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let (_, r, radius, speed) = turn(Vehicle::default_remus(), 15.0, Dof::Three)?;
    let linked = VentralOverride {
        linked: true,
        ..Default::default()
    };
    let pair = RUDDERS_DEG
        .par_iter()
        .map(|&rudder| {
            let vehicles = [
                Vehicle::default_remus(),
                fin(FIN_X_M, 0.0, PlanformChange::default(), VentralOverride::default())?,
                fin(FIN_X_M, 0.0, PlanformChange::default(), linked)?,
            ];
            let mut row = [(0.0, 0.0); 3];
            for (cell, v) in row.iter_mut().zip(vehicles) {
                let (roll, yaw, _, _) = turn(v, rudder, Dof::Six)?;
                *cell = (roll, yaw);
            }
            Ok((rudder, row))
        })
        .collect::<Result<Vec<_>>>()?;
    let mut spec = DesignSpec::tightest_turn(
        15.0,
        vec![
            Variable::new("dorsal_x", 0.0, 0.4),
            Variable::new("dorsal_angle", -20.0, 20.0),
        ],
        BUDGET,
    )
    .map_err(|e| ReportError::Write(e.to_string()))?;
    spec.second = Some(Objective {
        metric: "drag_increase_pct".into(),
        goal: Goal::Minimize,
    });
    let designed = design(&Vehicle::default_remus(), &spec).map_err(|e| ReportError::Write(e.to_string()))?;
    // The grid over the same space, each point a one-run design of its own (the same metrics).
    let points: Vec<(f64, f64)> = (0..GRID.0)
        .flat_map(|i| {
            (0..GRID.1).map(move |j| {
                (
                    0.4 * i as f64 / (GRID.0 - 1) as f64,
                    -20.0 + 40.0 * j as f64 / (GRID.1 - 1) as f64,
                )
            })
        })
        .collect();
    let grid: Vec<(f64, f64, f64, f64)> = points
        .par_iter()
        .filter_map(|&(x, angle)| {
            let v = fin(x, angle, PlanformChange::default(), VentralOverride::default()).ok()?;
            let (_, _, radius, _) = turn(v, 15.0, Dof::Three).ok()?;
            Some((radius, x, angle, 0.0))
        })
        .collect();
    let best = grid
        .iter()
        .copied()
        .filter(|g| g.0.is_finite())
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .ok_or_else(|| ReportError::Write("the grid has no turn".into()))?;
    let bare_model = dorsal_core::model::motion::Model::new(&Vehicle::default_remus())?;
    let drag_of = |x: f64, angle: f64| -> Result<f64> {
        let v = fin(x, angle, PlanformChange::default(), VentralOverride::default())?;
        Ok(drag_increase_pct(
            &bare_model,
            &dorsal_core::model::motion::Model::new(&v)?,
        ))
    };
    let thesis = fin(FIN_X_M, 0.0, PlanformChange::default(), VentralOverride::default())?;
    let (_, _, thesis_radius, _) = turn(thesis, 15.0, Dof::Three)?;
    Ok(FinStudies {
        planform,
        bare: (r, radius, speed),
        pair,
        grid_best: (best.0, best.1, best.2, drag_of(best.1, best.2)?),
        thesis_fin: (thesis_radius, drag_of(FIN_X_M, 0.0)?),
        design: designed,
    })
}

/// `fins.png`: the planform study's lift slope and yaw rate against the span, the 6-DOF pair study's roll against
/// the rudder, and the optimiser's front.
pub fn fins_figure(path: &Path, s: &FinStudies) -> Result<()> {
    figure(path, 2, 2, &|panels| {
        let series = |name: &str, points: Vec<(f64, f64)>| Series {
            name: name.to_string(),
            points,
        };
        let slope = line_panel(
            &panels[0],
            "planform at S = 0.0062 m²: lift slope against span",
            "span b (m)",
            "CLα (1/rad)",
            &[series(
                "eq. 61, AR = 2b²/S",
                s.planform.iter().map(|p| (p.span_m, p.lift_slope)).collect(),
            )],
            false,
        )?;
        let yaw = line_panel(
            &panels[1],
            "15° turn (3-DOF): yaw rate against span",
            "span b (m)",
            "steady yaw rate (deg/s)",
            &[
                series(
                    "fin at 0.15 m",
                    s.planform.iter().map(|p| (p.span_m, p.yaw_rate_deg_s)).collect(),
                ),
                series("bare", SPANS_M.iter().map(|&b| (b, s.bare.0)).collect()),
            ],
            false,
        )?;
        let names = ["bare", "with fin: the dorsal", "the dorsal + ventral pair"];
        let roll_series: Vec<Series> = names
            .iter()
            .enumerate()
            .map(|(k, name)| series(name, s.pair.iter().map(|(r, row)| (*r, row[k].0)).collect()))
            .collect();
        let roll = line_panel(
            &panels[2],
            "6-DOF turns: steady roll against rudder",
            "rudder (deg)",
            "steady roll φ (deg)",
            &roll_series,
            false,
        )?;
        let front = front_panel(&panels[3], s)?;
        Ok(vec![slope, yaw, roll, front])
    })
}

/// The front's panel: radius against drag, the grid's best, the thesis's fin and the bare vehicle marked.
fn front_panel(area: &super::plots::Area, s: &FinStudies) -> Result<super::plots::PanelLayout> {
    let points = |list: &[dorsal_core::studies::design::DesignPoint]| -> Vec<(f64, f64)> {
        list.iter()
            .map(|p| (metric(p, "drag_increase_pct"), metric(p, "radius_m")))
            .collect()
    };
    line_panel(
        area,
        "15° turn: the optimiser's Pareto front (fin x, angle)",
        "straight-run drag increase (%)",
        "turning radius (m)",
        &[
            Series {
                name: format!("front, {} runs", s.design.runs),
                points: points(&s.design.front),
            },
            Series {
                name: format!("best of a {}-point grid", GRID.0 * GRID.1),
                points: vec![(s.grid_best.3, s.grid_best.0)],
            },
            Series {
                name: "thesis's fin (0.15 m, 0°)".into(),
                points: vec![(s.thesis_fin.1, s.thesis_fin.0)],
            },
            Series {
                name: "bare".into(),
                points: vec![(0.0, s.bare.1)],
            },
        ],
        false,
    )
}

/// The report's section.
pub fn markdown(s: &FinStudies) -> String {
    let mut m = String::new();
    let _ = writeln!(m, "## The fin designer (`docs/fins.md`, `docs/design.md`)\n");
    let _ = writeln!(
        m,
        "![planform, pair, front](fins.png)\n\n**Planform at the thesis's area** (0.0062 m², the fin at 0.15 m, a 15° \
         turn, 3-DOF): a taller, narrower fin has the larger aspect ratio 2b²/S and so the larger lift slope (eq. 61); \
         at zero incidence its drag is its skin friction CD0·S, the same for every span, so the straight run's speed \
         does not change.\n"
    );
    let _ = writeln!(
        m,
        "| span b (m) | AR | CLα (1/rad) | yaw rate (deg/s) | radius (m) | straight-run speed (m/s) |"
    );
    let _ = writeln!(m, "|---|---|---|---|---|---|");
    let _ = writeln!(m, "| bare | | | {:.3} | {:.3} | {:.4} |", s.bare.0, s.bare.1, s.bare.2);
    for p in &s.planform {
        let _ = writeln!(
            m,
            "| {:.4} | {:.3} | {:.4} | {:.3} | {:.3} | {:.4} |",
            p.span_m, p.aspect_ratio, p.lift_slope, p.yaw_rate_deg_s, p.radius_m, p.steady_speed_m_s
        );
    }
    let _ = writeln!(
        m,
        "\n**The dorsal fin against the dorsal + anal pair** (6-DOF at 10 m with the depth autopilot, the fins at \
         0.15 m, the ventral linked): the dorsal fin's side force, above the centre of gravity, rights the vehicle \
         against its heel; the pair's roll moments cancel, and it heels as the bare vehicle does.\n"
    );
    let _ = writeln!(m, "| rudder (deg) | roll bare (deg) | roll, dorsal (deg) | roll, pair (deg) | yaw rate bare | dorsal | pair (deg/s) |");
    let _ = writeln!(m, "|---|---|---|---|---|---|---|");
    for (rudder, row) in &s.pair {
        let _ = writeln!(
            m,
            "| {rudder:.0} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} |",
            row[0].0, row[1].0, row[2].0, row[0].1, row[1].1, row[2].1
        );
    }
    let d = &s.design;
    let _ = writeln!(
        m,
        "\n**The optimiser** (`dorsal design --rudder 15 --minimize radius_m --vary dorsal-x=0:0.4,dorsal-angle=-20:20 \
         --pareto min:drag_increase_pct --budget {BUDGET}`): {} runs; its best radius {:.6} m at x = {:.4} m, {:.2}° \
         ({:+.2} % drag); the best of the {}-point grid of the same space {:.6} m at x = {:.4} m, {:.2}° ({:+.2} %); \
         the thesis's fin (0.15 m, 0°) {:.4} m ({:+.2} %); the bare vehicle {:.4} m. The front's {} designs trade the \
         radius against the straight run's drag: the fin turned against the rudder turns tightest and costs its \
         induced drag.\n",
        d.runs,
        metric(&d.best, "radius_m"),
        d.best.variables["dorsal_x"],
        d.best.variables["dorsal_angle"],
        metric(&d.best, "drag_increase_pct"),
        GRID.0 * GRID.1,
        s.grid_best.0,
        s.grid_best.1,
        s.grid_best.2,
        s.grid_best.3,
        s.thesis_fin.0,
        s.thesis_fin.1,
        s.bare.1,
        d.front.len()
    );
    m
}

/// `dorsal design --plot FILE`: the design's front (the second objective across, the first up), its best run and
/// the bare vehicle marked; without a front, every feasible run.
pub fn design_figure(path: &Path, d: &Design) -> Result<()> {
    let first = d.objective.metric.as_str();
    let second = d.second.as_ref().map_or("drag_increase_pct", |s| s.metric.as_str());
    let points = |list: &[dorsal_core::studies::design::DesignPoint]| -> Vec<(f64, f64)> {
        list.iter()
            .filter(|p| p.feasible)
            .map(|p| (metric(p, second), metric(p, first)))
            .collect()
    };
    let (name, shown) = if d.front.is_empty() {
        (format!("feasible runs ({})", d.runs), points(&d.history))
    } else {
        (format!("Pareto front ({} runs)", d.runs), points(&d.front))
    };
    let bare = d
        .bare
        .get(second)
        .copied()
        .flatten()
        .zip(d.bare.get(first).copied().flatten());
    let mut series = vec![
        Series { name, points: shown },
        Series {
            name: "best design".into(),
            points: vec![(metric(&d.best, second), metric(&d.best, first))],
        },
    ];
    if let Some(b) = bare {
        series.push(Series {
            name: "bare".into(),
            points: vec![b],
        });
    }
    figure(path, 1, 1, &|panels| {
        Ok(vec![line_panel(
            &panels[0],
            &format!("{}: {first} against {second}", d.maneuver),
            second,
            first,
            &series,
            false,
        )?])
    })
}
