//! One FMU instance: the vehicle it was exported with, its variables' values, and the run it steps
//! ([`ControlledRun`], dorsal's own engine and integrator): from the zero-rudder straight run at its steady speed, as
//! `dorsal turn` starts, each input applied as a program step at the communication point where it changed, the
//! integrator stopping exactly at every communication point.

use dorsal_core::engine::history::Layout;
use dorsal_core::engine::program::{FinCommand, Maneuver, PlaneCommand, RudderCommand, Step, VehicleChoice};
use dorsal_core::model::forces::{Family, ForceBreakdown};
use dorsal_core::model::vehicle::{DorsalOverride, PlanformChange};
use dorsal_core::{ControlledRun, Current, Dof, EndedBy, Simulator, Vehicle};
use serde::{Deserialize, Serialize};

use crate::variables::{variables, Causality, Kind, Role, Variable};

/// The resource file an FMU carries beside its vehicle (`resources/setup.toml`).
pub const SETUP_FILE: &str = "setup.toml";
/// The vehicle file an FMU carries (`resources/vehicle.toml`): the whole vehicle, its fins as exported.
pub const VEHICLE_FILE: &str = "vehicle.toml";
/// The FMU's model identifier: its shared library's name (`binaries/<platform>/dorsal_fmu.so`).
pub const MODEL_IDENTIFIER: &str = "dorsal_fmu";
/// The shortest communication step (s): the engine's shortest controlled step.
pub const MIN_STEP_S: f64 = dorsal_core::simulator::MIN_STEP_S;

/// What `dorsal fmu` exports: the degrees of freedom and the instantiation token of the description (its
/// variables' digest, so that a library and a description that disagree are refused).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Setup {
    /// 3 or 6.
    pub dof: u8,
    /// The description's instantiation token.
    pub instantiation_token: String,
}

/// The exported model: the vehicle, its degrees of freedom, and its variables.
#[derive(Debug, Clone)]
pub struct Exported {
    /// The vehicle as exported (its fin's start state and geometry the parameters' and inputs' start values).
    pub vehicle: Vehicle,
    /// Its degrees of freedom.
    pub dof: Dof,
    /// Its variables, value reference = index.
    pub variables: Vec<Variable>,
    /// The time history's columns its outputs read.
    layout: Layout,
}

/// Why a call fails: the variable it concerns (where one does) and what is wrong, as the host's log shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct FmuError {
    /// The variable's name, where the problem is one variable's.
    pub variable: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl std::fmt::Display for FmuError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.variable {
            Some(v) => write!(f, "{v}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for FmuError {}

fn fail(variable: Option<&str>, message: impl Into<String>) -> FmuError {
    FmuError {
        variable: variable.map(str::to_string),
        message: message.into(),
    }
}

/// The maneuver an FMU runs: `dof`, heading autopilot off (the rudder is the input), the depth autopilot as asked,
/// tolerance and start depth as given, the samples as sparse as the engine allows (the FMU reads the time reached).
fn maneuver(dof: Dof, tolerance: f64, depth_m: Option<f64>, depth_hold: bool, current: Option<Current>) -> Maneuver {
    let mut m = Maneuver::new("fmu".into(), VehicleChoice::default(), dof, 1e-3, 0.01, Vec::new());
    m.tolerance = tolerance;
    m.initial.depth_m = depth_m;
    m.autopilot.heading_hold = Some(false);
    m.autopilot.depth_hold = Some(depth_hold && dof == Dof::Six);
    m.current = current;
    m
}

/// The default tolerance of the FMU: that of `dorsal turn` (the thesis's ode45, 1e-6).
pub fn default_tolerance() -> f64 {
    dorsal_core::maneuvers::turn::TurnSpec::default().tolerances.relative
}

impl Exported {
    /// The model of `vehicle` in `dof`: its outputs are the columns of its time history.
    pub fn new(vehicle: Vehicle, dof: Dof) -> Result<Self, FmuError> {
        let simulator = Simulator::new(vehicle.clone()).map_err(|e| fail(None, e.to_string()))?;
        // The columns of a run in a current (of zero speed: still water), so that the outputs are the same whatever
        // the current's parameters: the velocity through the water, the current, the course and the crab angle.
        let still = Current::uniform(0.0, 0.0);
        let m = maneuver(dof, default_tolerance(), None, true, Some(still));
        let mut run = ControlledRun::new(&simulator, &m).map_err(|e| fail(None, e.to_string()))?;
        let layout = run.layout();
        let columns: Vec<String> = layout.columns.iter().map(|c| c.name.clone()).collect();
        // Every family of the model in calm water (the ventral fin's where the vehicle has one).
        let (_, forces) = run.latest_row(&layout);
        let families: Vec<Family> = Family::ALL
            .into_iter()
            .filter(|&f| match f {
                Family::VentralFin => forces.has_ventral_fin,
                Family::FroudeKrylov | Family::Diffraction => false,
                _ => true,
            })
            .collect();
        let variables = variables(&vehicle, dof, default_tolerance(), &columns, &families);
        Ok(Self {
            vehicle,
            dof,
            variables,
            layout,
        })
    }

    /// Reads an FMU's resources folder (`resources/` with [`VEHICLE_FILE`] and [`SETUP_FILE`]), checking its
    /// token against `token` (the host's, from the description).
    pub fn from_resources(folder: &std::path::Path, token: &str) -> Result<Self, FmuError> {
        let read = |name: &str| {
            std::fs::read_to_string(folder.join(name)).map_err(|e| {
                fail(
                    None,
                    format!("cannot read the FMU's resource {name} in {}: {e}", folder.display()),
                )
            })
        };
        let vehicle = Vehicle::from_toml_str(&read(VEHICLE_FILE)?)
            .map_err(|e| fail(None, format!("resources/{VEHICLE_FILE}: {e}")))?;
        let setup: Setup =
            toml::from_str(&read(SETUP_FILE)?).map_err(|e| fail(None, format!("resources/{SETUP_FILE}: {e}")))?;
        let dof = match setup.dof {
            3 => Dof::Three,
            6 => Dof::Six,
            n => return Err(fail(None, format!("resources/{SETUP_FILE}: dof = {n}, allowed 3 or 6"))),
        };
        let exported = Self::new(vehicle, dof)?;
        let own = exported.token();
        if token != own || setup.instantiation_token != own {
            return Err(fail(
                None,
                format!("instantiationToken {token} does not match this FMU's model ({own}): re-export it with `dorsal fmu`"),
            ));
        }
        Ok(exported)
    }

    /// The instantiation token: a digest of the vehicle and of the variables' names, types and causalities
    /// (FNV-1a, 64 bits, as `{dorsal-…}`).
    pub fn token(&self) -> String {
        let mut text = self.vehicle.to_toml_string();
        text += if self.dof == Dof::Six { "6" } else { "3" };
        for v in &self.variables {
            text += &format!("{}:{:?}:{:?};", v.name, v.kind, v.causality);
        }
        let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
        for b in text.bytes() {
            hash = (hash ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
        format!("{{dorsal-{hash:016x}}}")
    }

    /// The resource files an FMU of this model carries: ([`VEHICLE_FILE`], text), ([`SETUP_FILE`], text).
    pub fn resources(&self) -> [(&'static str, String); 2] {
        let setup = Setup {
            dof: if self.dof == Dof::Six { 6 } else { 3 },
            instantiation_token: self.token(),
        };
        [
            (VEHICLE_FILE, self.vehicle.to_toml_string()),
            (SETUP_FILE, toml::to_string(&setup).expect("the setup serialises")),
        ]
    }
}

/// The FMI 3.0 states an instance goes through (co-simulation without event mode).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Instantiated: parameters, inputs and start values may be set.
    Instantiated,
    /// Initialization mode: as instantiated, and the outputs may be read.
    Initialization,
    /// Step mode: inputs set, steps taken, outputs read.
    Step,
    /// Terminated: outputs read only.
    Terminated,
}

/// The inputs as last applied to the run (a changed one becomes a program step).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Applied {
    rudder_deg: f64,
    planes_deg: f64,
    thrust: f64,
    dorsal_deg: f64,
    erected: bool,
}

/// One instance of the FMU.
pub struct Instance {
    exported: Exported,
    values: Vec<f64>,
    phase: Phase,
    run: Option<ControlledRun>,
    applied: Option<Applied>,
    outputs: Vec<f64>,
    forces: Option<ForceBreakdown>,
    stop_time_s: Option<f64>,
    /// Whether the `tolerance` parameter was set (then the host's tolerance does not replace it).
    tolerance_set: bool,
}

impl Instance {
    /// A new instance of `exported`, every variable at its start value.
    pub fn new(exported: Exported) -> Self {
        let values = exported.variables.iter().map(|v| v.start.unwrap_or(0.0)).collect();
        Self {
            exported,
            values,
            phase: Phase::Instantiated,
            run: None,
            applied: None,
            outputs: Vec::new(),
            forces: None,
            stop_time_s: None,
            tolerance_set: false,
        }
    }

    /// The FMI state it is in.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// Its variables.
    pub fn variables(&self) -> &[Variable] {
        &self.exported.variables
    }

    fn variable(&self, value_reference: u32, kind: Kind) -> Result<&Variable, FmuError> {
        let v = self
            .exported
            .variables
            .get(value_reference as usize)
            .ok_or_else(|| fail(None, format!("no variable has value reference {value_reference}")))?;
        if v.kind != kind {
            return Err(fail(
                Some(&v.name),
                format!("is a {:?} variable, not a {kind:?} one", v.kind),
            ));
        }
        Ok(v)
    }

    fn value_of(&self, role: Role) -> f64 {
        self.exported
            .variables
            .iter()
            .position(|v| v.role == role)
            .map_or(f64::NAN, |i| self.values[i])
    }

    fn has(&self, role: Role) -> bool {
        self.exported.variables.iter().any(|v| v.role == role)
    }

    /// Sets a variable (`value` a Boolean's 0 or 1 for a [`Kind::Boolean`]): an input at any time before it is
    /// terminated, a parameter only before the run starts; a value out of range or not finite is refused, naming the
    /// variable and its range.
    pub fn set(&mut self, value_reference: u32, kind: Kind, value: f64) -> Result<(), FmuError> {
        let v = self.variable(value_reference, kind)?;
        let (name, role) = (v.name.clone(), v.role);
        match (v.causality, self.phase) {
            (Causality::Independent | Causality::Output, _) => {
                return Err(fail(
                    Some(&name),
                    format!("is {:?}: it cannot be set", v.causality).to_lowercase(),
                ))
            }
            (_, Phase::Terminated) => return Err(fail(Some(&name), "the instance is terminated")),
            (Causality::Parameter, Phase::Step) => {
                return Err(fail(
                    Some(&name),
                    "is a fixed parameter: set it before exitInitializationMode",
                ))
            }
            _ => {}
        }
        if !v.allows(value) {
            return Err(fail(
                Some(&name),
                format!(
                    "{} is out of range, allowed {}",
                    dorsal_core::model::vehicle::exact_number(value),
                    v.range_text()
                ),
            ));
        }
        let starts_the_run = v.causality == Causality::Parameter || v.role == Role::DorsalErected;
        if starts_the_run && self.phase != Phase::Step && self.values[value_reference as usize] != value {
            // The run is made again from the new parameters (and the fin's start state).
            self.run = None;
            self.outputs.clear();
        }
        self.tolerance_set |= role == Role::Tolerance;
        self.values[value_reference as usize] = value;
        Ok(())
    }

    /// Reads a variable: the time, a parameter or an input as set, an output at the time reached.
    pub fn get(&mut self, value_reference: u32, kind: Kind) -> Result<f64, FmuError> {
        let v = self.variable(value_reference, kind)?;
        match v.role {
            Role::Read(0) => Ok(self.run.as_ref().map_or(0.0, ControlledRun::time_s)),
            Role::Read(column) => {
                if self.outputs.is_empty() {
                    self.start_run()?;
                }
                Ok(self.outputs[column])
            }
            Role::Force(family, axis) => {
                if self.outputs.is_empty() {
                    self.start_run()?;
                }
                Ok(self.forces.as_ref().map_or(f64::NAN, |b| b.get(family)[axis]))
            }
            _ => Ok(self.values[value_reference as usize]),
        }
    }

    /// Enters initialization mode: the host's tolerance (where it gives one) replaces the parameter's, the run
    /// starts at `start_time_s` (only 0: a maneuver's time starts there) and may not pass the engine's longest run.
    pub fn enter_initialization(
        &mut self,
        tolerance: Option<f64>,
        start_time_s: f64,
        stop_time_s: Option<f64>,
    ) -> Result<(), FmuError> {
        if self.phase != Phase::Instantiated {
            return Err(fail(None, format!("enterInitializationMode in {:?} mode", self.phase)));
        }
        if start_time_s != 0.0 {
            return Err(fail(
                Some("time"),
                format!("startTime {start_time_s}: dorsal's runs start at 0 s"),
            ));
        }
        let longest = dorsal_core::engine::limits::MAX_DURATION_S;
        if let Some(stop) = stop_time_s {
            if !(stop.is_finite() && stop > 0.0 && stop <= longest) {
                return Err(fail(Some("time"), format!("stopTime {stop}: allowed (0, {longest}] s")));
            }
        }
        // The host's tolerance (FMPy passes its default experiment's) replaces the default, not one set explicitly.
        if let (Some(tol), false) = (tolerance, self.tolerance_set) {
            let vr = self
                .exported
                .variables
                .iter()
                .position(|v| v.role == Role::Tolerance)
                .unwrap_or(0);
            self.set(vr as u32, Kind::Float64, tol)?;
            self.tolerance_set = false;
        }
        self.stop_time_s = stop_time_s;
        self.phase = Phase::Initialization;
        Ok(())
    }

    /// Leaves initialization mode: the run starts from the parameters and the inputs' values.
    pub fn exit_initialization(&mut self) -> Result<(), FmuError> {
        if self.phase != Phase::Initialization {
            return Err(fail(None, format!("exitInitializationMode in {:?} mode", self.phase)));
        }
        if self.run.is_none() {
            self.start_run()?;
        }
        self.phase = Phase::Step;
        Ok(())
    }

    /// The vehicle with the parameters' fin and the fin erected as the input says (at the start).
    fn vehicle(&self) -> Result<Vehicle, FmuError> {
        let base = &self.exported.vehicle;
        let fin = &base.dorsal_fin;
        let changed = |role: Role, was: f64| {
            let now = self.value_of(role);
            (now != was).then_some(now)
        };
        let change = DorsalOverride {
            x_m: changed(Role::DorsalX, fin.x_m),
            area_m2: changed(Role::DorsalArea, fin.area_m2),
            planform: PlanformChange {
                span_m: changed(Role::DorsalSpan, fin.span_m),
                sweep_deg: changed(Role::DorsalSweep, fin.sweep_deg),
                ..Default::default()
            },
            ..Default::default()
        };
        // The vehicle file's field as the parameter that set it (`dorsal_fin.span_m` → `dorsal_span_m`; a chord,
        // which the area and the span give, → `dorsal_area_m2`).
        let mut vehicle = change.apply(base).map_err(|e| {
            let parameter = e.field().and_then(|f| f.strip_prefix("dorsal_fin.")).map(|f| {
                let name = format!("dorsal_{f}");
                if self.exported.variables.iter().any(|v| v.name == name) {
                    name
                } else {
                    "dorsal_area_m2".to_string()
                }
            });
            fail(parameter.as_deref(), e.to_string())
        })?;
        vehicle.dorsal_fin.deployed = self.value_of(Role::DorsalErected) != 0.0;
        Ok(vehicle)
    }

    /// Starts the run from the parameters (and the fin's input), at t = 0, nothing integrated.
    fn start_run(&mut self) -> Result<(), FmuError> {
        let vehicle = self.vehicle()?;
        let simulator = Simulator::new(vehicle).map_err(|e| fail(None, e.to_string()))?;
        let speed = self.value_of(Role::CurrentSpeed);
        let current = (speed > 0.0).then(|| Current {
            speed_m_s: Some(speed),
            direction_deg: Some(self.value_of(Role::CurrentDirection)),
            ..Default::default()
        });
        let depth = self.has(Role::StartDepth).then(|| self.value_of(Role::StartDepth));
        let hold = self.has(Role::DepthHold) && self.value_of(Role::DepthHold) != 0.0;
        let m = maneuver(self.exported.dof, self.value_of(Role::Tolerance), depth, hold, current);
        let mut run = ControlledRun::new(&simulator, &m).map_err(|e| self.run_error(&e))?;
        (self.outputs, self.forces) = {
            let (row, forces) = run.latest_row(&self.exported.layout);
            (row, Some(forces))
        };
        self.run = Some(run);
        self.applied = None;
        Ok(())
    }

    /// A run's error as the FMU's: the maneuver's field as the variable that set it.
    fn run_error(&self, e: &dorsal_core::RunError) -> FmuError {
        let text = e.to_string();
        let field = match e {
            dorsal_core::RunError::Program(p) => p.field.as_str(),
            _ => "",
        };
        let variable = if field.ends_with("rudder_deg") {
            Some("rudder_deg")
        } else if field.ends_with("stern_plane_deg") {
            Some("stern_planes_deg")
        } else if field.ends_with("dorsal_angle_deg") {
            Some("dorsal_angle_deg")
        } else if field.ends_with("thrust_fraction") {
            Some("thrust_fraction")
        } else if field.starts_with("initial.depth") {
            Some("start_depth_m")
        } else if field.starts_with("current") {
            Some("current_speed_m_s")
        } else if field == "tolerance" {
            Some("tolerance")
        } else if field == "duration_s" {
            Some("time")
        } else {
            None
        };
        fail(variable, text)
    }

    /// The inputs now, and the program step that applies those changed since `was` (all, at the first step).
    fn commands(&self, was: Option<Applied>) -> (Applied, Step) {
        let now = Applied {
            rudder_deg: self.value_of(Role::Rudder),
            planes_deg: if self.has(Role::SternPlanes) {
                self.value_of(Role::SternPlanes)
            } else {
                0.0
            },
            thrust: self.value_of(Role::Thrust),
            dorsal_deg: self.value_of(Role::DorsalAngle),
            erected: self.value_of(Role::DorsalErected) != 0.0,
        };
        let start = Applied {
            rudder_deg: 0.0,
            planes_deg: 0.0,
            thrust: 1.0,
            dorsal_deg: self.exported.vehicle.dorsal_fin.angle_deg,
            erected: now.erected,
        };
        let was = was.unwrap_or(start);
        let hold = self.has(Role::DepthHold) && self.value_of(Role::DepthHold) != 0.0;
        let changed = |a: f64, b: f64| (a != b).then_some(a);
        let step = Step {
            label: Some("FMU inputs".into()),
            rudder: changed(now.rudder_deg, was.rudder_deg).map(RudderCommand::AngleDeg),
            plane: (!hold && self.has(Role::SternPlanes))
                .then(|| changed(now.planes_deg, was.planes_deg).map(PlaneCommand::AngleDeg))
                .flatten(),
            thrust_fraction: changed(now.thrust, was.thrust),
            dorsal_angle_deg: changed(now.dorsal_deg, was.dorsal_deg),
            dorsal: (now.erected != was.erected).then_some(if now.erected {
                FinCommand::Deploy
            } else {
                FinCommand::Retract
            }),
            ..Default::default()
        };
        (now, step)
    }

    /// Steps from `time_s` (the time reached) by `step_s`, the inputs changed since the last step applied at
    /// `time_s`; returns whether the run ended by itself (a broach, the seabed: the host should stop).
    pub fn do_step(&mut self, time_s: f64, step_s: f64) -> Result<bool, FmuError> {
        if self.phase != Phase::Step {
            return Err(fail(None, format!("doStep in {:?} mode", self.phase)));
        }
        if !(step_s.is_finite() && step_s >= MIN_STEP_S) {
            return Err(fail(
                Some("communicationStepSize"),
                format!("{step_s} s: allowed at least {MIN_STEP_S} s (the engine's shortest controlled step)"),
            ));
        }
        let reached = self.run.as_ref().map_or(0.0, ControlledRun::time_s);
        if (time_s - reached).abs() > 1e-9 * reached.max(1.0) {
            return Err(fail(
                Some("currentCommunicationPoint"),
                format!("{time_s} s, but the instance is at {reached} s"),
            ));
        }
        if let Some(stop) = self.stop_time_s {
            if reached + step_s > stop * (1.0 + 1e-12) + 1e-9 {
                return Err(fail(
                    Some("time"),
                    format!("a step to {} s passes stopTime {stop} s", reached + step_s),
                ));
            }
        }
        let (now, step) = self.commands(self.applied);
        let run = self.run.as_mut().expect("a run in step mode");
        if let Some(ended) = run.ended_by() {
            return Err(fail(None, format!("the run has ended ({ended:?}) at {reached} s")));
        }
        if let Err(e) = run.step(step, step_s) {
            return Err(self.run_error(&e));
        }
        let run = self.run.as_mut().expect("a run in step mode");
        (self.outputs, self.forces) = {
            let (row, forces) = run.latest_row(&self.exported.layout);
            (row, Some(forces))
        };
        self.applied = Some(now);
        Ok(run.ended_by().is_some_and(|e| e != EndedBy::Duration))
    }

    /// Why the run ended by itself, where it did.
    pub fn ended_by(&self) -> Option<EndedBy> {
        self.run.as_ref().and_then(ControlledRun::ended_by)
    }

    /// Terminates: the outputs stay readable.
    pub fn terminate(&mut self) {
        self.phase = Phase::Terminated;
    }

    /// Back to the state just after instantiation: start values, no run.
    pub fn reset(&mut self) {
        *self = Self::new(self.exported.clone());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn instance(dof: Dof) -> Instance {
        let vehicle = Vehicle::preset("remus100-trakht2019").unwrap();
        Instance::new(Exported::new(vehicle, dof).unwrap())
    }

    fn vr(instance: &Instance, name: &str) -> u32 {
        instance
            .variables()
            .iter()
            .find(|v| v.name == name)
            .unwrap()
            .value_reference
    }

    #[test]
    fn bad_inputs_name_their_variable_and_change_nothing() {
        let mut fmu = instance(Dof::Three);
        let rudder = vr(&fmu, "rudder_deg");
        for bad in [f64::NAN, 99.0, -1e9, f64::INFINITY] {
            let e = fmu.set(rudder, Kind::Float64, bad).unwrap_err();
            assert_eq!(e.variable.as_deref(), Some("rudder_deg"), "{bad}: {e}");
        }
        assert_eq!(fmu.get(rudder, Kind::Float64).unwrap(), 0.0);
        let e = fmu.set(vr(&fmu, "tolerance"), Kind::Float64, 0.5).unwrap_err();
        assert_eq!(e.variable.as_deref(), Some("tolerance"));
        let e = fmu.set(vr(&fmu, "x_m"), Kind::Float64, 1.0).unwrap_err();
        assert_eq!(e.variable.as_deref(), Some("x_m"), "{e}");
        fmu.enter_initialization(None, 0.0, Some(10.0)).unwrap();
        fmu.exit_initialization().unwrap();
        for bad in [0.0, -1.0, f64::NAN, 1e-4] {
            let e = fmu.do_step(0.0, bad).unwrap_err();
            assert_eq!(e.variable.as_deref(), Some("communicationStepSize"), "{bad}: {e}");
        }
        let e = fmu.set(vr(&fmu, "dorsal_area_m2"), Kind::Float64, 0.02).unwrap_err();
        assert_eq!(e.variable.as_deref(), Some("dorsal_area_m2"), "{e}");
        let e = fmu.do_step(0.0, 11.0).unwrap_err();
        assert_eq!(e.variable.as_deref(), Some("time"), "{e}");
        assert!(!fmu.do_step(0.0, 1.0).unwrap());
        assert!((fmu.get(0, Kind::Float64).unwrap() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_fin_parameter_out_of_range_is_refused_at_initialization_naming_it() {
        // Out of the variable's own range: refused when set.
        for (name, bad) in [
            ("dorsal_span_m", -1.0),
            ("dorsal_span_m", 0.0),
            ("dorsal_sweep_deg", 90.0),
            ("dorsal_area_m2", 5.0),
        ] {
            let mut fmu = instance(Dof::Three);
            let e = fmu.set(vr(&fmu, name), Kind::Float64, bad).unwrap_err();
            assert_eq!(e.variable.as_deref(), Some(name), "{e}");
        }
        // In range alone but not on this hull: refused at initialization, naming it.
        for (name, bad) in [("dorsal_x_m", 50.0), ("dorsal_area_m2", 0.9)] {
            let mut fmu = instance(Dof::Three);
            fmu.set(vr(&fmu, name), Kind::Float64, bad).unwrap();
            fmu.enter_initialization(None, 0.0, None).unwrap();
            let e = fmu.exit_initialization().unwrap_err();
            assert_eq!(e.variable.as_deref(), Some(name), "{e}");
        }
    }

    #[test]
    fn the_families_wrenches_sum_to_the_groups_and_the_rudder_is_its_own_family() {
        for dof in [Dof::Three, Dof::Six] {
            let mut fmu = instance(dof);
            let rudder = vr(&fmu, "rudder_deg");
            fmu.set(rudder, Kind::Float64, 10.0).unwrap();
            fmu.enter_initialization(None, 0.0, None).unwrap();
            fmu.exit_initialization().unwrap();
            fmu.do_step(0.0, 5.0).unwrap();
            let outputs: Vec<(String, u32)> = fmu
                .variables()
                .iter()
                .filter(|v| v.causality == Causality::Output)
                .map(|v| (v.name.clone(), v.value_reference))
                .collect();
            let mut sum = |pick: &dyn Fn(&str) -> bool| {
                let refs: Vec<u32> = outputs.iter().filter(|(n, _)| pick(n)).map(|(_, r)| *r).collect();
                assert!(refs.len() >= 8, "{refs:?}");
                refs.iter().map(|&r| fmu.get(r, Kind::Float64).unwrap()).sum::<f64>()
            };
            for axis in ["_X_n", "_Y_n", "_N_nm"] {
                let families = sum(&|n: &str| n.starts_with("force_") && n.ends_with(axis));
                let groups = sum(&|n: &str| !n.starts_with("force_") && n.ends_with(axis));
                assert!(
                    (families - groups).abs() < 1e-9 * (1.0 + groups.abs()),
                    "{dof:?}{axis}: {families} vs {groups}"
                );
            }
            let (family, group) = (vr(&fmu, "force_rudder_Y_n"), vr(&fmu, "rudder_Y_n"));
            let (a, b) = (
                fmu.get(family, Kind::Float64).unwrap(),
                fmu.get(group, Kind::Float64).unwrap(),
            );
            assert!(a != 0.0 && a == b, "{a} vs {b}");
            assert_eq!(
                fmu.variables().iter().any(|v| v.name == "force_rudder_K_nm"),
                dof == Dof::Six
            );
        }
    }

    #[test]
    fn the_hosts_tolerance_replaces_the_default_not_a_tolerance_set() {
        let tolerance = |set: Option<f64>| {
            let mut fmu = instance(Dof::Three);
            let t = vr(&fmu, "tolerance");
            if let Some(value) = set {
                fmu.set(t, Kind::Float64, value).unwrap();
            }
            fmu.enter_initialization(Some(1e-7), 0.0, None).unwrap();
            fmu.get(t, Kind::Float64).unwrap()
        };
        assert_eq!(tolerance(None), 1e-7);
        assert_eq!(tolerance(Some(1e-9)), 1e-9);
    }

    #[test]
    fn the_current_is_an_output_whatever_its_parameters() {
        let current = |speed: f64| {
            let mut fmu = instance(Dof::Three);
            let (s, d) = (vr(&fmu, "current_speed_m_s"), vr(&fmu, "current_direction_deg"));
            fmu.set(s, Kind::Float64, speed).unwrap();
            fmu.set(d, Kind::Float64, 90.0).unwrap();
            fmu.enter_initialization(None, 0.0, None).unwrap();
            fmu.exit_initialization().unwrap();
            fmu.do_step(0.0, 10.0).unwrap();
            let [north, east, v_r, v] = ["current_north_m_s", "current_east_m_s", "v_r_m_s", "v_m_s"].map(|n| {
                let r = vr(&fmu, n);
                fmu.get(r, Kind::Float64).unwrap()
            });
            (north, east, v_r, v)
        };
        let (north, east, v_r, v) = current(0.0);
        assert_eq!((north, east), (0.0, 0.0));
        assert_eq!(v_r, v, "in still water through the water is over ground");
        // Heading north, the 0.5 m/s current toward the east is the sway over ground less that through the water.
        let (north, east, v_r, v) = current(0.5);
        assert!(north.abs() < 1e-12 && (east - 0.5).abs() < 1e-12, "{north}, {east}");
        assert!(
            (v - v_r - 0.5).abs() < 0.01,
            "sway over ground {v}, through the water {v_r} m/s"
        );
    }

    #[test]
    fn a_longer_span_erected_turns_tighter_as_the_same_vehicle_built_with_it() {
        // The span parameter against the vehicle the planform flag builds: the same yaw rate after 30 s.
        let yaw_rate = |fmu: &mut Instance| {
            let (r, f, out) = (vr(fmu, "rudder_deg"), vr(fmu, "dorsal_erected"), vr(fmu, "r_deg_s"));
            fmu.set(r, Kind::Float64, 10.0).unwrap();
            fmu.set(f, Kind::Boolean, 1.0).unwrap();
            fmu.enter_initialization(None, 0.0, None).unwrap();
            fmu.exit_initialization().unwrap();
            for k in 0..30 {
                fmu.do_step(k as f64, 1.0).unwrap();
            }
            fmu.get(out, Kind::Float64).unwrap()
        };
        let base = Vehicle::preset("remus100-trakht2019").unwrap();
        let longer = DorsalOverride {
            planform: PlanformChange {
                span_m: Some(base.dorsal_fin.span_m * 1.5),
                ..Default::default()
            },
            ..Default::default()
        }
        .apply(&base)
        .unwrap();
        let mut by_parameter = instance(Dof::Three);
        let span = vr(&by_parameter, "dorsal_span_m");
        by_parameter
            .set(span, Kind::Float64, base.dorsal_fin.span_m * 1.5)
            .unwrap();
        let mut built = Instance::new(Exported::new(longer, Dof::Three).unwrap());
        let (a, b) = (yaw_rate(&mut by_parameter), yaw_rate(&mut built));
        assert_eq!(a, b);
        assert_ne!(a, yaw_rate(&mut instance(Dof::Three)));
    }
}
