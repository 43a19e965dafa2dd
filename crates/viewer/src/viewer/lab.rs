//! The viewer lab's state, shared by the window and `dorsal screenshot`: the settings, the session, what the
//! panels show, and how the user's actions become session commands, vehicles and ghosts. No window here.

use std::path::{Path, PathBuf};

use anyhow::{anyhow, Result};

use crate::render::camera::OrbitCamera;
use crate::render::frame::{build, ArrowOptions, Frame, FrameInput, GhostInput, OceanInput, WaterSurface};
use crate::ui::settings::{GhostSetting, ViewerSettings};
use crate::ui::{Actions, LabView};
use dorsal_core::engine::history::run_csv;
use dorsal_core::engine::program::{Maneuver, VehicleChoice};
use dorsal_core::maneuvers::scenario::{Scenario, ScenarioGhost};
use dorsal_core::model::forces::Family;
use dorsal_core::model::table::{coefficient_table, Entry};
use dorsal_core::model::vehicle::{PlanformChange, Vehicle, VentralOverride};
use dorsal_lab::lab::choice::{ManeuverChoice, ManeuverKind};
use dorsal_lab::lab::design::{design_front, DesignFront};
use dorsal_lab::lab::metrics::{live_metrics, MetricRow};
use dorsal_lab::lab::prediction::Prediction;
use dorsal_lab::lab::session::{GhostSpec, Session, StabilityPair};
use dorsal_lab::lab::tank::{identify_run, RunIdentification, TankPair};

use super::platform;

/// Where the running maneuver came from.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// The maneuver picker.
    Picker,
    /// A maneuver file.
    File(PathBuf, Box<Maneuver>),
    /// A scenario (its title, caption and maneuver).
    Scenario(Box<Scenario>),
}

/// How often the metrics panel is recomputed (s of simulated time).
const METRICS_INTERVAL_S: f64 = 0.25;

/// The lab: everything the window shows, without the window.
pub struct Lab {
    /// The vehicle file the sliders start from.
    pub base: Vehicle,
    /// Its preset name or path (for maneuver files and the picker).
    pub base_name: String,
    /// The panel's state.
    pub settings: ViewerSettings,
    /// The running session.
    pub session: Session,
    /// Where the maneuver came from.
    pub source: Source,
    /// A ghost set by a scenario (another preset, another guidance law), until the user changes the ghost.
    pub ghost_override: Option<GhostSpec>,
    /// The steady-turn prediction.
    pub prediction: Result<Prediction, dorsal_lab::lab::prediction::PredictionError>,
    /// The derived coefficients of the vehicle.
    pub coefficients: Vec<Entry>,
    /// The running maneuver's metrics known at `metrics_time_s`.
    pub metrics: Vec<MetricRow>,
    metrics_time_s: f64,
    /// A status line.
    pub status: String,
    /// The force family under the pointer.
    pub hovered: Option<Family>,
    /// The shipped scenarios.
    pub scenarios: Vec<Scenario>,
    /// The playhead when the user last commanded (s).
    commanded_at_s: Option<f64>,
    /// The last identification of the run (asked for in the tank window; cleared when the run starts again).
    pub identification: Option<RunIdentification>,
    /// The fin designer's last front (asked for in its window).
    pub design: Option<Result<DesignFront, String>>,
}

impl Lab {
    /// A lab on `base` (named `base_name`) with `settings`, running the picked maneuver.
    pub fn new(base: Vehicle, base_name: String, mut settings: ViewerSettings) -> Result<Self> {
        let session = start_session(&base, &base_name, &mut settings, &Source::Picker, None)?;
        let prediction = settings.predict(&base);
        let mut lab = Self {
            base,
            base_name,
            settings,
            session,
            source: Source::Picker,
            ghost_override: None,
            prediction,
            coefficients: Vec::new(),
            metrics: Vec::new(),
            metrics_time_s: f64::NEG_INFINITY,
            status: String::new(),
            hovered: None,
            scenarios: Scenario::shipped(),
            commanded_at_s: None,
            identification: None,
            design: None,
        };
        lab.vehicle_changed();
        Ok(lab)
    }

    /// The vehicle choice of a maneuver file that reproduces the vehicle.
    fn vehicle_choice(&self) -> VehicleChoice {
        vehicle_choice(&self.base, &self.base_name, &self.settings)
    }

    /// Starts the current maneuver again from t = 0 (the picker's with its parameters, or the file's).
    pub fn restart(&mut self) -> Result<()> {
        self.session = start_session(
            &self.base,
            &self.base_name,
            &mut self.settings,
            &self.source,
            self.ghost_override.as_ref(),
        )?;
        self.commanded_at_s = None;
        self.vehicle_changed();
        Ok(())
    }

    fn vehicle_changed(&mut self) {
        self.identification = None;
        self.coefficients = coefficient_table(self.session.main.models().nearest(1.0));
        self.prediction = self.settings.predict(&self.base);
        self.metrics_time_s = f64::NEG_INFINITY;
    }

    /// Applies one frame's actions; an error goes to the status line (the session keeps running).
    pub fn apply(&mut self, actions: Actions) {
        if let Err(e) = self.try_apply(actions) {
            self.status = format!("{e:#}");
        }
    }

    fn try_apply(&mut self, actions: Actions) -> Result<()> {
        self.hovered = actions.hovered;
        if let Some(i) = actions.scenario {
            let scenario = self.scenarios[i].clone();
            self.load_scenario(scenario, Path::new("assets/scenarios/scenario.toml"))?;
            return Ok(());
        }
        if let Some(name) = actions.preset {
            self.set_base(Vehicle::preset(&name)?, name)?;
        }
        if let Some(path) = actions.open_path {
            self.open(&path)?;
            return Ok(());
        }
        if actions.pick {
            self.pick()?;
            self.status.clear();
        } else if actions.restart {
            self.restart()?;
            self.status.clear();
        }
        if actions.vehicle_changed {
            let vehicle = self.settings.vehicle(&self.base)?;
            // The ghost's spec first (a second fin is built on the new vehicle), so that one rerun serves both.
            self.session.ghost_spec = ghost_spec(&self.settings, &vehicle, self.ghost_override.as_ref())?;
            self.session.set_vehicle(vehicle)?;
            self.vehicle_changed();
        }
        if actions.ghost_changed {
            self.ghost_override = None;
            let ghost = ghost_spec(&self.settings, self.session.main.vehicle(), None)?;
            self.session.set_ghost(ghost)?;
        }
        let turns_fin = actions.commands.iter().any(|c| c.dorsal_angle_deg.is_some());
        let moves_rudder = actions.commands.iter().any(|c| c.rudder_angle_deg().is_some());
        for step in actions.commands {
            self.session.command(step)?;
            self.commanded_at_s = Some(self.session.time_s);
        }
        if turns_fin {
            // The stability window follows the fin's angle as its slider moves (the trim changes with it).
            let vehicle = self.settings.vehicle(&self.base)?;
            self.session.stability = StabilityPair::of(&vehicle);
            self.session.tank = TankPair::of(&vehicle);
        }
        if turns_fin || moves_rudder {
            // The prediction is of a steady turn at the rudder and fin the sliders now hold.
            self.prediction = self.settings.predict(&self.base);
        }
        if let Some(rudder_deg) = actions.design_rudder_deg {
            self.design = Some(design_front(self.session.main.vehicle(), rudder_deg));
        }
        if actions.identify_run {
            self.identification = Some(identify_run(self.session.main.run(), self.session.time_s));
        }
        if let Some(t) = actions.seek_s {
            self.session.seek(t);
        }
        if actions.single_step {
            self.session.advance(1.0 / self.session.maneuver.sample_rate_hz)?;
        }
        if actions.record {
            self.status = platform::save_recording(
                &self.session,
                &self.maneuver_file(),
                &format!("dorsal-session-{}.rrd", stamp()),
            )?;
        }
        if actions.save_maneuver {
            let name = format!("dorsal-session-{}.toml", stamp());
            let text = self.maneuver_file();
            self.status = platform::save(&name, "maneuver file", "application/toml", text.as_bytes())?;
            self.status.push_str(&format!(" (run it with `dorsal run {name}`)"));
        }
        if actions.save_csv {
            let name = format!("dorsal-session-{}.csv", stamp());
            self.status = platform::save(&name, "time history", "text/csv", self.history_csv().as_bytes())?;
        }
        Ok(())
    }

    /// Picks the maneuver picker's choice (leaving a file or scenario).
    pub fn pick(&mut self) -> Result<()> {
        self.source = Source::Picker;
        self.ghost_override = None;
        self.restart()
    }

    fn set_base(&mut self, base: Vehicle, name: String) -> Result<()> {
        self.adopt_vehicle(base, name);
        self.restart()
    }

    /// Opens a scenario, maneuver or vehicle file (what it is, is read from its contents).
    pub fn open(&mut self, path: &Path) -> Result<()> {
        #[cfg(not(target_arch = "wasm32"))]
        let text = dorsal_outputs::input::read_text("the file", path)?;
        #[cfg(target_arch = "wasm32")]
        let text = std::fs::read_to_string(path).map_err(|e| anyhow!("{}: cannot read: {e}", path.display()))?;
        self.open_text(path, &text)
    }

    /// Opens the contents `text` of a scenario, maneuver or vehicle file named `path` (a relative vehicle path in
    /// it is read from beside it, where the platform has files).
    pub fn open_text(&mut self, path: &Path, text: &str) -> Result<()> {
        if let Ok(scenario) = Scenario::from_toml_str(text) {
            return self.load_scenario(scenario, path);
        }
        let maneuver_error = match Maneuver::from_toml_str(text) {
            Ok(maneuver) => {
                let vehicle = platform::maneuver_vehicle(&maneuver, path)?;
                self.adopt_vehicle(vehicle, maneuver.vehicle.preset.clone());
                self.source = Source::File(path.to_path_buf(), Box::new(maneuver));
                self.ghost_override = None;
                self.restart()?;
                self.status = format!("opened maneuver {}", path.display());
                return Ok(());
            }
            Err(e) => e,
        };
        match Vehicle::from_toml_str(text) {
            Ok(vehicle) => {
                self.set_base(vehicle, path.display().to_string())?;
                self.status = format!("opened vehicle {}", path.display());
                Ok(())
            }
            Err(vehicle_error) => Err(anyhow!(
                "{}: neither a maneuver file ({maneuver_error}) nor a vehicle file ({vehicle_error})",
                path.display()
            )),
        }
    }

    /// Makes `vehicle` (a preset, a file, a maneuver's or a scenario's) the base: its fin and speed on the sliders,
    /// the user's choices of view (maneuver, ghost, arrows, windows, time scale) kept.
    fn adopt_vehicle(&mut self, vehicle: Vehicle, name: String) {
        let keep = self.settings.clone();
        self.settings = ViewerSettings {
            choice: keep.choice,
            ghost: keep.ghost,
            visible_forces: keep.visible_forces,
            newtons_per_m: keep.newtons_per_m,
            time_scale: keep.time_scale,
            follow_camera: keep.follow_camera,
            show_free_body: keep.show_free_body,
            free_body_numbers: keep.free_body_numbers,
            show_stability: keep.show_stability,
            show_tank: keep.show_tank,
            tank_test: keep.tank_test,
            ..ViewerSettings::from_vehicle(&vehicle, keep.rudder_deg)
        };
        self.base = vehicle;
        self.base_name = name;
    }

    /// Runs a scenario (`beside` resolves a relative vehicle path).
    pub fn load_scenario(&mut self, scenario: Scenario, beside: &Path) -> Result<()> {
        let vehicle = platform::maneuver_vehicle(&scenario.maneuver, beside)?;
        self.adopt_vehicle(vehicle, scenario.maneuver.vehicle.preset.clone());
        self.ghost_override = None;
        match &scenario.ghost {
            Some(ScenarioGhost::WithoutFin) => self.settings.ghost = GhostSetting::WithoutFin,
            Some(ScenarioGhost::Vehicle(choice)) => {
                let m = Maneuver {
                    vehicle: choice.clone(),
                    ..scenario.maneuver.clone()
                };
                let vehicle = platform::maneuver_vehicle(&m, beside)?;
                self.ghost_override = Some(GhostSpec::Vehicle(Box::new(vehicle)));
            }
            Some(ScenarioGhost::Guidance(guidance)) => self.ghost_override = Some(GhostSpec::Guidance(*guidance)),
            Some(ScenarioGhost::CalmSea) => self.ghost_override = Some(GhostSpec::CalmSea),
            None => self.settings.ghost = GhostSetting::Off,
        }
        self.source = Source::Scenario(Box::new(scenario));
        self.restart()?;
        self.status.clear();
        Ok(())
    }

    /// Moves the session on by `real_dt_s` of wall time (scaled; nothing while paused) and refreshes the metrics.
    pub fn tick(&mut self, real_dt_s: f64) {
        if !self.settings.paused && !self.session.finished() {
            if let Err(e) = self.session.advance(real_dt_s * self.settings.time_scale) {
                self.status = format!("{e}");
                self.settings.paused = true;
            }
        }
        self.refresh_metrics();
        self.sync_controls();
    }

    /// Puts the command sliders where the program has the controls at the playhead (a zig-zag's rudder flips on
    /// its slider; a scenario's rudder shows), so that a command starts from what the vehicle is doing.
    pub fn sync_controls(&mut self) {
        let t = self.session.time_s;
        let held = self.session.main.samples_until(t).last().map_or(0.0, |s| s.time_s);
        // The user's last command is in the output samples after its time only (one at that very time may have been
        // recorded before it): following an older one would pull the slider back and lose the command (a second press
        // of → a frame after the first).
        if self
            .commanded_at_s
            .is_some_and(|at| held <= at + 1e-9 && t >= at - 1e-9)
        {
            return;
        }
        let s = self.session.main.sample_at(t);
        let settings = &mut self.settings;
        // A slider keeps the value the user typed unless the program's differs by more than the degree round trip.
        let follow = |slider: &mut f64, value: f64| {
            if (*slider - value).abs() > 1e-9 {
                *slider = value;
            }
        };
        follow(&mut settings.rudder_deg, s.commanded.rudder_rad.to_degrees());
        if let Some(h) = s.setpoints.heading_rad {
            follow(&mut settings.heading_setpoint_deg, h.to_degrees());
        }
        if let Some(z) = s.setpoints.depth_m {
            follow(&mut settings.depth_setpoint_m, z);
        }
        if s.fin_fraction > 0.0 {
            follow(&mut settings.dorsal_angle_deg, s.commanded.dorsal_rad.to_degrees());
        }
    }

    /// Recomputes the metrics panel when the playhead has moved enough.
    pub fn refresh_metrics(&mut self) {
        let t = self.session.time_s;
        if (t - self.metrics_time_s).abs() < METRICS_INTERVAL_S {
            return;
        }
        self.metrics_time_s = t;
        let standard = matches!(self.source, Source::Picker) && !self.session.maneuver.name.ends_with("then free run");
        let choice = standard.then_some(&self.settings.choice);
        self.metrics = live_metrics(choice, self.session.main.run(), t);
    }

    /// What runs where it is not the picker's maneuver, for the picker to say: a scenario's or a file's maneuver
    /// (`scenario`, `file`), `mission` where it has waypoints (its title is the caption's, its file the status's).
    fn running(&self) -> Option<String> {
        let (what, maneuver) = match &self.source {
            Source::Picker => return None,
            Source::File(_, m) => ("file", m.as_ref()),
            Source::Scenario(s) => ("scenario", &s.maneuver),
        };
        Some(if maneuver.mission().is_some() { "mission" } else { what }.to_string())
    }

    /// The settings for the panels to edit, beside what they show.
    pub fn split(&mut self) -> (&mut ViewerSettings, LabView<'_>) {
        let view = LabView {
            session: &self.session,
            prediction: &self.prediction,
            coefficients: &self.coefficients,
            status: &self.status,
            caption: match &self.source {
                Source::Scenario(s) => Some((s.title.as_str(), s.caption.as_str())),
                _ => None,
            },
            metrics: &self.metrics,
            scenarios: &self.scenarios,
            vehicle_name: &self.base_name,
            hovered: self.hovered,
            platform: platform::CAPABILITIES,
            identification: self.identification.as_ref(),
            design: self.design.as_ref(),
            running: self.running(),
        };
        (&mut self.settings, view)
    }

    /// The 3-D frame at the playhead, seen by `camera`.
    pub fn frame(&self, camera: &OrbitCamera, aspect: f32) -> Frame {
        let t = self.session.time_s;
        let main = &self.session.main;
        let sample = main.sample_at(t);
        let model = main.models().nearest(sample.fin_fraction);
        let forces = main.forces_at(t);
        let trail = main.trail_until(t);
        let ghost = self
            .session
            .ghost
            .as_ref()
            .map(|g| (g, g.sample_at(t), g.trail_until(t)));
        let waypoints = main.run().waypoints_m();
        let current = main.current_at(t);
        let ocean = (!waypoints.is_empty() || main.maneuver().current.is_some()).then(|| OceanInput {
            waypoints: &waypoints,
            acceptance_radius_m: main.maneuver().mission().map_or(0.0, |(_, g)| g.acceptance_radius_m),
            leg: main.track_at(t).map(|p| p.leg),
            current_m_s: current.into(),
            time_s: t,
        });
        build(&FrameInput {
            model,
            state: &sample.state,
            controls: &sample.actual,
            dorsal_deploy: sample.fin_fraction as f32,
            forces: Some((
                &forces,
                ArrowOptions {
                    visible: self.settings.visible_forces,
                    newtons_per_m: self.settings.newtons_per_m,
                },
            )),
            trail: &trail,
            camera,
            aspect,
            ghost: ghost.as_ref().map(|(g, s, trail)| GhostInput {
                model: g.models().nearest(s.fin_fraction),
                state: &s.state,
                controls: &s.actual,
                dorsal_deploy: s.fin_fraction as f32,
                trail,
            }),
            water_surface: (self.session.maneuver.dof == dorsal_core::model::motion::Dof::Six).then(|| WaterSurface {
                sea: main.run().waves.as_deref().map(|w| w.sea()),
                time_s: t,
            }),
            highlight: self.hovered,
            ocean,
        })
    }

    /// The session's program so far as a maneuver file that reproduces it (`dorsal run`).
    pub fn maneuver_file(&self) -> String {
        let mut maneuver = self.session.maneuver.clone();
        maneuver.vehicle = self.vehicle_choice();
        maneuver.to_toml_string()
    }

    /// The vehicle's time history up to the playhead, as the CSV of `dorsal run --csv`.
    pub fn history_csv(&self) -> String {
        let main = &self.session.main;
        run_csv(main.models(), &main.run().until(self.session.time_s))
    }
}

/// The vehicle choice of a maneuver file that reproduces the settings' vehicle on the base `base_name` (`base`): the
/// planform and the anal fin only where they differ from the base's.
fn vehicle_choice(base: &Vehicle, base_name: &str, s: &ViewerSettings) -> VehicleChoice {
    let d = &base.dorsal_fin;
    let changed = |a: f64, b: f64| (a != b).then_some(a);
    // With the area given, the taper is given by the tip chord (the root follows, `DorsalOverride`).
    let tip_chord_m = (s.dorsal_taper != d.taper_ratio)
        .then(|| s.dorsal_taper * 2.0 * s.dorsal_area_m2 / (s.dorsal_span_m * (1.0 + s.dorsal_taper)));
    VehicleChoice {
        preset: base_name.to_string(),
        dorsal_x_m: Some(s.dorsal_x_m),
        dorsal_area_m2: Some(s.dorsal_area_m2),
        dorsal_angle_deg: Some(s.dorsal_angle_deg),
        dorsal_deployed: Some(s.dorsal_deployed),
        dorsal_planform: PlanformChange {
            span_m: changed(s.dorsal_span_m, d.span_m),
            root_chord_m: None,
            tip_chord_m,
            sweep_deg: changed(s.dorsal_sweep_deg, d.sweep_deg),
        },
        ventral: VentralOverride {
            linked: s.ventral_pair,
            ..VentralOverride::default()
        },
    }
}

/// The ghost beside `vehicle`: a scenario's when it set one, else what the settings ask for.
fn ghost_spec(
    settings: &ViewerSettings,
    vehicle: &Vehicle,
    scenario_ghost: Option<&GhostSpec>,
) -> Result<Option<GhostSpec>> {
    Ok(match scenario_ghost {
        Some(spec) => Some(spec.clone()),
        None => settings.ghost_spec(vehicle)?,
    })
}

/// A session of `source`'s maneuver from t = 0 on the settings' vehicle, with its ghost (a 6-DOF free run starts
/// at the depth setpoint, its heading setpoint back to 0).
fn start_session(
    base: &Vehicle,
    base_name: &str,
    settings: &mut ViewerSettings,
    source: &Source,
    scenario_ghost: Option<&GhostSpec>,
) -> Result<Session> {
    let vehicle = settings.vehicle(base)?;
    let (maneuver, open_ended) = match source {
        Source::Picker => {
            let free = settings.choice.kind == ManeuverKind::FreeRun;
            // A free run starts at the rudder slider's angle (the other maneuvers have their own).
            let c = &ManeuverChoice {
                rudder_deg: settings.rudder_deg,
                ..settings.choice.clone()
            };
            let mut m = c.maneuver(vehicle_choice(base, base_name, settings));
            if free && c.dof() == dorsal_core::model::motion::Dof::Six {
                m.initial.depth_m = Some(settings.depth_setpoint_m);
                settings.heading_setpoint_deg = 0.0;
            }
            m.waves = settings.sea.state();
            (m, free)
        }
        Source::File(_, m) => ((**m).clone(), false),
        Source::Scenario(s) => (s.maneuver.clone(), false),
    };
    let ghost = ghost_spec(settings, &vehicle, scenario_ghost)?;
    Ok(Session::start(vehicle, maneuver, open_ended, ghost)?)
}

/// Seconds since the Unix epoch, for file names.
pub fn stamp() -> u64 {
    web_time::SystemTime::now()
        .duration_since(web_time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs())
}
