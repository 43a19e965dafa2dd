//! The report's waves (issue 33, item 4; `docs/waves.md`): the wave test's load amplitudes per metre of wave
//! amplitude against the period, the default vehicle held at 2, 5 and 10 m in head and in beam seas, beside the
//! closed form the beam-sea heave must equal, ρ·g·k·V·e^(−kz).

use std::fmt::Write as _;
use std::path::Path;

use super::error::Result;
use super::plots::{figure, line_panel, Series};
use dorsal_core::model::motion::Model;
use dorsal_core::model::vehicle::Vehicle;
use dorsal_core::simulator::Simulator;
use dorsal_core::studies::sea_keeping::{depth_keeping_in_waves, DepthKeepingErrors};
use dorsal_core::tank::waves::{run_wave_tank, WaveTankReport, WaveTankSpec};
use dorsal_core::waves::SeaState;

/// The periods of the sweep (s): 3 to 12 s in steps of 0.5 s.
const PERIODS_S: std::ops::RangeInclusive<u32> = 6..=24;
/// The depths of the sweep (m).
const DEPTHS_M: [f64; 3] = [2.0, 5.0, 10.0];
/// Head seas (toward the south, the vehicle heading north) and beam seas (toward the east) (deg).
const DIRECTIONS_DEG: [(f64, &str); 2] = [(180.0, "head seas"), (90.0, "beam seas")];

/// The sweep: for each direction and depth, the wave test at each period (a 2 m wave: 1 m of amplitude, so every
/// amplitude is per metre of wave amplitude).
#[derive(Debug, Clone)]
pub struct WaveStudies {
    /// (direction's name, depth m, the reports along the periods).
    pub sweeps: Vec<(&'static str, f64, Vec<WaveTankReport>)>,
    /// The water's density (kg/m³).
    pub density_kg_m3: f64,
    /// Depth keeping in two seas at [`DEPTHS_M`]: (the sea's name, its wavenumber at the peak 1/m, the errors).
    pub depth_keeping: Vec<(&'static str, f64, Vec<DepthKeepingErrors>)>,
}

/// The seas of the depth-keeping runs: a regular 1 m, 8 s head sea and a JONSWAP sea of the same height and peak.
const KEEPING_SEAS: [(&str, &str); 2] = [
    ("regular, H 1 m, T 8 s, head seas", "height=1,period=8,direction=180"),
    (
        "JONSWAP, Hs 1 m, Tp 8 s, head seas",
        "spectrum=jonswap,hs=1,tp=8,direction=180",
    ),
];

/// Runs the sweep on the default preset, bare.
pub fn run_wave_studies() -> Result<WaveStudies> {
    let model = Model::new(&Vehicle::default_remus())?;
    let mut sweeps = Vec::new();
    for (direction_deg, name) in DIRECTIONS_DEG {
        for depth_m in DEPTHS_M {
            let reports = PERIODS_S
                .map(|half| {
                    let spec = WaveTankSpec {
                        height_m: 2.0,
                        period_s: 0.5 * f64::from(half),
                        direction_deg,
                        depth_m,
                        water_depth_m: None,
                        spheroid_m: None,
                    };
                    run_wave_tank(&model, &spec).map_err(|e| super::ReportError::Write(format!("wave test: {e}")))
                })
                .collect::<Result<Vec<_>>>()?;
            sweeps.push((name, depth_m, reports));
        }
    }
    let simulator = Simulator::new(Vehicle::default_remus())?;
    let depth_keeping = KEEPING_SEAS
        .iter()
        .map(|&(name, text)| {
            let sea = SeaState::parse(text).map_err(super::ReportError::Write)?;
            let errors = depth_keeping_in_waves(&simulator, &sea, &DEPTHS_M)
                .map_err(|e| super::ReportError::Write(format!("depth keeping in waves: {e}")))?;
            let k = dorsal_core::waves::wavenumber(std::f64::consts::TAU / 8.0, None);
            Ok((name, k, errors))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(WaveStudies {
        sweeps,
        density_kg_m3: model.coefficients.density_kg_m3,
        depth_keeping,
    })
}

/// One panel: the seas it shows, the load it reads, its title and its axis.
type Panel = (&'static str, fn(&WaveTankReport) -> f64, &'static str, &'static str);

/// The figure: the heave force (Froude–Krylov and diffraction together) and the pitch moment in head seas, and the
/// heave force and the sway force in beam seas, against the period.
pub fn waves_figure(path: &Path, s: &WaveStudies) -> Result<()> {
    let panels: [Panel; 4] = [
        (
            "head seas",
            |r| r.heave_force_amplitude_n,
            "heave force in head seas",
            "Z (N per m of amplitude)",
        ),
        (
            "head seas",
            |r| r.pitch_moment_amplitude_nm,
            "pitch moment in head seas",
            "M (N·m per m)",
        ),
        (
            "beam seas",
            |r| r.heave_force_amplitude_n,
            "heave force in beam seas",
            "Z (N per m of amplitude)",
        ),
        (
            "beam seas",
            |r| r.sway_force_amplitude_n,
            "sway force in beam seas",
            "Y (N per m of amplitude)",
        ),
    ];
    figure(path, 2, 2, &|areas| {
        let mut layouts = Vec::new();
        for (area, (direction, value, title, unit)) in areas.iter().zip(panels.iter()) {
            let series: Vec<Series> = s
                .sweeps
                .iter()
                .filter(|(name, _, _)| name == direction)
                .map(|(_, depth, reports)| Series {
                    name: format!("at {depth} m"),
                    points: reports.iter().map(|r| (r.period_s, value(r))).collect(),
                })
                .collect();
            layouts.push(line_panel(area, title, "wave period (s)", unit, &series, false)?);
        }
        Ok(layouts)
    })
}

/// The section of the report: what was run, a table at three periods, the beam-sea check.
pub fn markdown(s: &WaveStudies) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "## Waves: the vehicle held in a regular wave\n");
    let _ = writeln!(
        md,
        "`dorsal tank waves` on the default vehicle (bare), held heading north at 2, 5 and 10 m in deep water, periods \
         3–12 s; every load is an amplitude per metre of wave amplitude (Froude–Krylov and long-wave diffraction \
         together, body axes, moments about the centre of buoyancy; `docs/waves.md`). The loads decay as e^(−kz): \
         the deeper and the shorter the wave, the less the vehicle feels it.\n"
    );
    let _ = writeln!(md, "![wave loads against the period](waves.png)\n");
    let _ = writeln!(
        md,
        "| seas | depth (m) | T (s) | heave, Froude–Krylov (N) | heave, both (N) | pitch (N·m) | surge (N) | sway (N) | beam-sea check ρgkV·e^(−kz) (N) |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|");
    for (name, depth, reports) in &s.sweeps {
        for r in reports.iter().filter(|r| [4.0, 6.0, 10.0].contains(&r.period_s)) {
            let check = if *name == "beam seas" {
                let k = r.wavenumber_rad_m;
                format!("{:.2}", s.density_kg_m3 * 9.81 * k * r.volume_m3 * (-k * depth).exp())
            } else {
                "—".to_string()
            };
            let _ = writeln!(
                md,
                "| {name} | {depth} | {} | {:.2} | {:.2} | {:.3} | {:.2} | {:.2} | {check} |",
                r.period_s,
                r.froude_krylov_heave_n,
                r.heave_force_amplitude_n,
                r.pitch_moment_amplitude_nm,
                r.surge_force_amplitude_n,
                r.sway_force_amplitude_n
            );
        }
    }
    let _ = writeln!(md, "\n### Depth keeping near the surface\n");
    let _ = writeln!(
        md,
        "The default vehicle running straight north, its depth and heading autopilots on, at 2, 5 and 10 m for \
         140 s in each sea (`dorsal_core::studies::sea_keeping`); RMS errors over the last 80 s. The orbital flow \
         heaves and pitches it, and the errors fall with depth as e^(−kz) (k at the 8 s period: the ratio column).\n"
    );
    let _ = writeln!(
        md,
        "| sea | depth (m) | RMS depth error (m) | RMS pitch (deg) | ratio to the shallower | e^(−kΔz) |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    for (name, k, errors) in &s.depth_keeping {
        for (i, e) in errors.iter().enumerate() {
            let (ratio, decay) = match i.checked_sub(1).map(|j| errors[j]) {
                Some(p) => (
                    format!("{:.3}", e.depth_rms_m / p.depth_rms_m),
                    format!("{:.3}", (-k * (e.depth_m - p.depth_m)).exp()),
                ),
                None => ("—".into(), "—".into()),
            };
            let _ = writeln!(
                md,
                "| {name} | {} | {:.3} | {:.2} | {ratio} | {decay} |",
                e.depth_m, e.depth_rms_m, e.pitch_rms_deg
            );
        }
    }
    md
}
