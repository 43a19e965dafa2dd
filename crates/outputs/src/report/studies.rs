//! The thesis's maneuvering studies (chapters 4–5, Appendix A), computed for one vehicle preset.

use dorsal_core::maneuvers::turn::{run_turn, Turn, TurnSpec};
use dorsal_core::maneuvers::turn_metrics::TurnMetrics;
use dorsal_core::model::vehicle::{DorsalOverride, Vehicle};
use dorsal_core::simulator::Simulator;
use dorsal_core::studies::sweep::{run_sweep, SweepAxes, SweepError, SweepRow};

/// The grids of the studies.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyGrid {
    /// Rudder angles (deg), the thesis's 1…10°.
    pub rudders_deg: Vec<f64>,
    /// Dorsal-fin angles (deg) of the fin-angle study.
    pub fin_angles_deg: Vec<f64>,
    /// Dorsal-fin positions (m forward of the CG).
    pub fin_xs_m: Vec<f64>,
    /// The fin position of the heat maps and of Table 5 (m).
    pub table_x_m: f64,
    /// Area ratios of Table 5 (rudder and dorsal fin, as multiples of one rudder fin's area).
    pub area_ratios: Vec<f64>,
}

impl StudyGrid {
    /// The full grid of the report: 10 rudder × 21 fin angles × 7 positions, and a 4 × 4 area table.
    pub fn full() -> Self {
        Self {
            rudders_deg: (1..=10).map(f64::from).collect(),
            fin_angles_deg: (-10..=10).map(|a| 2.0 * f64::from(a)).collect(),
            fin_xs_m: vec![-0.3, 0.0, 0.1, 0.15, 0.2, 0.3, 0.4],
            table_x_m: 0.15,
            area_ratios: vec![0.5, 1.0, 1.5, 2.0],
        }
    }

    /// A small grid with the same structure, for tests.
    pub fn quick() -> Self {
        Self {
            rudders_deg: vec![1.0, 4.0, 10.0],
            fin_angles_deg: vec![-10.0, 0.0, 10.0],
            fin_xs_m: vec![-0.3, 0.0, 0.15, 0.4],
            table_x_m: 0.15,
            area_ratios: vec![1.0, 2.0],
        }
    }
}

/// One row of Table 5: rudder and fin area ratios with the fin at the table's x.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AreaRow {
    /// Rudder area / the vehicle file's rudder area.
    pub rudder_area_ratio: f64,
    /// Dorsal-fin area / one rudder fin's area.
    pub fin_area_ratio: f64,
    /// Fin angle (deg).
    pub fin_angle_deg: f64,
    /// The turn with the fin.
    pub metrics: TurnMetrics,
    /// The bare vehicle with the same rudder.
    pub bare: TurnMetrics,
}

/// The best fin configuration at one rudder angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Best {
    /// Rudder angle (deg).
    pub rudder_deg: f64,
    /// Fin position (m).
    pub fin_x_m: f64,
    /// Fin angle (deg).
    pub fin_angle_deg: f64,
    /// Its metrics.
    pub metrics: TurnMetrics,
    /// The bare vehicle's metrics at that rudder.
    pub bare: TurnMetrics,
}

impl Best {
    /// Yaw-rate gain over the bare vehicle (%).
    pub fn yaw_rate_gain_pct(&self) -> f64 {
        100.0 * (self.metrics.yaw_rate_deg_s / self.bare.yaw_rate_deg_s - 1.0)
    }

    /// Radius change over the bare vehicle (%; negative is tighter).
    pub fn radius_change_pct(&self) -> f64 {
        match (self.metrics.radius_m, self.bare.radius_m) {
            (Some(a), Some(b)) => 100.0 * (a / b - 1.0),
            _ => f64::NAN,
        }
    }
}

/// Every study of one vehicle preset.
#[derive(Debug, Clone)]
pub struct Studies {
    /// Preset name.
    pub preset: String,
    /// The vehicle's name.
    pub name: String,
    /// The grid used.
    pub grid: StudyGrid,
    /// The bare vehicle's turns at each rudder angle (with time histories, for the circles).
    pub bare_turns: Vec<Turn>,
    /// The bare vehicle's steady rows at each rudder angle (metrics and forces).
    pub bare: Vec<SweepRow>,
    /// Fin rows over rudder × fin angle × fin x.
    pub finned: Vec<SweepRow>,
    /// Table 5.
    pub area_table: Vec<AreaRow>,
    /// Yaw-rate histories (time s, yaw rate deg/s) at rudder 10° for the bare vehicle and fin −10° at 0.1 and 0.2 m.
    pub yaw_rate_histories: Vec<YawRateHistory>,
}

impl Studies {
    /// The finned row at (rudder, fin angle, fin x), if on the grid.
    pub fn finned_at(&self, rudder_deg: f64, angle_deg: f64, x_m: f64) -> Option<&SweepRow> {
        self.finned.iter().find(|r| {
            r.point.rudder_deg == rudder_deg && r.dorsal_angle_deg == angle_deg && (r.dorsal_x_m - x_m).abs() < 1e-12
        })
    }

    /// The bare row at a rudder angle.
    pub fn bare_at(&self, rudder_deg: f64) -> &SweepRow {
        self.bare
            .iter()
            .find(|r| r.point.rudder_deg == rudder_deg)
            .expect("the bare study covers every rudder angle")
    }

    /// The configuration with the highest yaw rate at each rudder angle.
    pub fn best_per_rudder(&self) -> Vec<Best> {
        self.grid
            .rudders_deg
            .iter()
            .map(|&rudder| {
                let best = self
                    .finned
                    .iter()
                    .filter(|r| r.point.rudder_deg == rudder)
                    .max_by(|a, b| a.metrics.yaw_rate_deg_s.total_cmp(&b.metrics.yaw_rate_deg_s))
                    .expect("the grid has fin rows at every rudder angle");
                Best {
                    rudder_deg: rudder,
                    fin_x_m: best.dorsal_x_m,
                    fin_angle_deg: best.dorsal_angle_deg,
                    metrics: best.metrics,
                    bare: self.bare_at(rudder).metrics,
                }
            })
            .collect()
    }
}

/// A labelled yaw-rate history: (time (s), yaw rate (deg/s)) pairs.
pub type YawRateHistory = (String, Vec<(f64, f64)>);

/// Runs every study for a preset.
pub fn run_studies(preset: &str, grid: &StudyGrid) -> Result<Studies, SweepError> {
    let base = Vehicle::preset(preset)?;
    let bare_simulator = Simulator::new(base.clone())?;
    let spec = TurnSpec {
        sample_interval_s: 0.05,
        ..Default::default()
    };
    let bare_turns: Vec<Turn> = grid
        .rudders_deg
        .iter()
        .map(|&rudder_deg| {
            run_turn(&bare_simulator, &TurnSpec { rudder_deg, ..spec })
                .map_err(|source| SweepError::Diverged { rudder_deg, source })
        })
        .collect::<Result<_, _>>()?;
    let sweep = |axes: SweepAxes| run_sweep(&base, &axes.points(), &spec, &|_, _, _| {});
    let bare = sweep(SweepAxes {
        rudder_deg: grid.rudders_deg.clone(),
        ..Default::default()
    })?;
    let finned = sweep(SweepAxes {
        rudder_deg: grid.rudders_deg.clone(),
        dorsal_angle_deg: Some(grid.fin_angles_deg.clone()),
        dorsal_x_m: Some(grid.fin_xs_m.clone()),
        ..Default::default()
    })?;

    let table_rudder = *grid.rudders_deg.last().expect("at least one rudder angle");
    let area_table = area_table(&base, grid, &spec, table_rudder)?;
    let yaw_rate_histories = yaw_rate_histories(&base, &bare_simulator, &spec, table_rudder)?;
    Ok(Studies {
        preset: preset.to_string(),
        name: base.name.clone(),
        grid: grid.clone(),
        bare_turns,
        bare,
        finned,
        area_table,
        yaw_rate_histories,
    })
}

/// Table 5: the rudder and fin area ratios at the table's rudder angle, the fin at the table's x, not deflected
/// and turned against the rudder, each against the bare vehicle with the same rudder.
fn area_table(
    base: &Vehicle,
    grid: &StudyGrid,
    spec: &TurnSpec,
    table_rudder: f64,
) -> Result<Vec<AreaRow>, SweepError> {
    let sweep = |axes: SweepAxes| run_sweep(base, &axes.points(), spec, &|_, _, _| {});
    let bare_by_rudder_area = sweep(SweepAxes {
        rudder_deg: vec![table_rudder],
        rudder_area_ratio: Some(grid.area_ratios.clone()),
        ..Default::default()
    })?;
    let mut area_table = Vec::new();
    for &fin_angle in &[0.0, -table_rudder] {
        let rows = sweep(SweepAxes {
            rudder_deg: vec![table_rudder],
            dorsal_angle_deg: Some(vec![fin_angle]),
            dorsal_x_m: Some(vec![grid.table_x_m]),
            dorsal_area_ratio: Some(grid.area_ratios.clone()),
            rudder_area_ratio: Some(grid.area_ratios.clone()),
            ..Default::default()
        })?;
        for row in rows {
            let bare = bare_by_rudder_area
                .iter()
                .find(|b| b.point.rudder_area_ratio == row.point.rudder_area_ratio)
                .expect("a bare run per rudder area");
            area_table.push(AreaRow {
                rudder_area_ratio: row.point.rudder_area_ratio,
                fin_area_ratio: row.point.dorsal_area_ratio.unwrap_or(1.0),
                fin_angle_deg: fin_angle,
                metrics: row.metrics,
                bare: bare.metrics,
            });
        }
    }
    Ok(area_table)
}

/// The yaw-rate histories (the first 30 s) of the bare vehicle and of the fin turned against the rudder at two
/// positions, at the table's rudder angle.
fn yaw_rate_histories(
    base: &Vehicle,
    bare: &Simulator,
    spec: &TurnSpec,
    table_rudder: f64,
) -> Result<Vec<YawRateHistory>, SweepError> {
    let history = |turn: &Turn| -> Vec<(f64, f64)> {
        turn.samples()
            .iter()
            .filter(|s| s.time_s <= 30.0)
            .map(|s| (s.time_s, s.state.rate_rad_s.z.to_degrees()))
            .collect()
    };
    let rudder_10 = TurnSpec {
        rudder_deg: table_rudder,
        ..*spec
    };
    let mut yaw_rate_histories = vec![(
        "bare".to_string(),
        history(&run_turn(bare, &rudder_10).map_err(|source| SweepError::Diverged {
            rudder_deg: table_rudder,
            source,
        })?),
    )];
    for x in [0.1, 0.2] {
        let vehicle = DorsalOverride {
            x_m: Some(x),
            angle_deg: Some(-table_rudder),
            ..Default::default()
        }
        .apply(base)?;
        let turn = run_turn(&Simulator::new(vehicle)?, &rudder_10).map_err(|source| SweepError::Diverged {
            rudder_deg: table_rudder,
            source,
        })?;
        yaw_rate_histories.push((format!("fin {:+}° at x = {x} m", -table_rudder), history(&turn)));
    }
    Ok(yaw_rate_histories)
}
