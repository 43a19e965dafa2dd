//! The lab's towing tank: the PMM tests of the session's vehicle, bare and with its fin erected
//! ([`dorsal_core::tank`]), the derivatives estimated from the readings so far as a cycle plays (the first harmonic
//! by least squares over what the dynamometer has read), and the identification of the session's own run
//! ([`dorsal_core::ident`]: Nomoto 1 and the linear sway–yaw model, no bootstrap).

use dorsal_core::engine::RunResult;
use dorsal_core::ident::record::{Channel, Record};
use dorsal_core::ident::structure::ModelKind;
use dorsal_core::ident::{identify, IdentError, IdentSpec, Identification};
use dorsal_core::maneuvers::zigzag::Plane;
use dorsal_core::model::motion::Model;
use dorsal_core::model::vehicle::Vehicle;
use dorsal_core::tank::{run_tank, TankError, TankReport, TankSpec, TankTest};
use nalgebra::{Matrix3, Vector3};

/// The PMM tests the lab's tank window plays.
pub const PMM_TESTS: [TankTest; 4] = [
    TankTest::PureSway,
    TankTest::PureYaw,
    TankTest::PureHeave,
    TankTest::PurePitch,
];

/// The PMM tests of a vehicle, bare and with its fin erected, at the tank's defaults.
#[derive(Debug, Clone)]
pub struct TankPair {
    /// With the fin retracted, in the order of [`PMM_TESTS`].
    pub bare: Vec<Result<TankReport, TankError>>,
    /// With the fin erected (its geometry and angle as the vehicle file sets them).
    pub finned: Vec<Result<TankReport, TankError>>,
}

impl TankPair {
    /// Runs every PMM test on the vehicle bare and with its fin (about 0.4 ms a test).
    pub fn of(vehicle: &Vehicle) -> Self {
        let tests = |deployed: bool| -> Vec<Result<TankReport, TankError>> {
            let mut v = vehicle.clone();
            v.dorsal_fin.deployed = deployed;
            match Model::new(&v) {
                Ok(model) => PMM_TESTS.iter().map(|t| run_tank(&model, &TankSpec::new(*t))).collect(),
                Err(e) => PMM_TESTS
                    .iter()
                    .map(|_| {
                        Err(TankError::Setting {
                            field: "vehicle",
                            value: v.name.clone(),
                            reason: e.to_string(),
                        })
                    })
                    .collect(),
            }
        };
        Self {
            bare: tests(false),
            finned: tests(true),
        }
    }

    /// The report of `test` for the fin's erected fraction now (the nearer of the two).
    pub fn current(&self, test: TankTest, fin_fraction: f64) -> &Result<TankReport, TankError> {
        let index = PMM_TESTS.iter().position(|t| *t == test).unwrap_or(0);
        if fin_fraction >= 0.5 {
            &self.finned[index]
        } else {
            &self.bare[index]
        }
    }
}

/// The load a PMM test's derivatives come from, and the one that gives the moment: (force row, moment row) of
/// X Y Z K M N.
pub fn load_rows(test: TankTest) -> [usize; 2] {
    if test.is_vertical() {
        [2, 4]
    } else {
        [1, 5]
    }
}

/// The derivatives a PMM test's readings up to `until_s` give: for the force and the moment, the first harmonic
/// F ≈ c + a·cos ωt + b·sin ωt fitted by least squares to the readings so far (over whole cycles it is the report's
/// harmonic), the damping a/V and the added mass −b/(V·ω) with V the motion's velocity amplitude. None before a
/// quarter of a cycle.
pub fn estimate_so_far(report: &TankReport, test: TankTest, until_s: f64) -> Option<[(f64, f64); 2]> {
    let frequency = report.frequency_hz?;
    let amplitude = report.amplitude_m?;
    let omega = std::f64::consts::TAU * frequency;
    if until_s < 0.25 / frequency {
        return None;
    }
    // The velocity amplitude: of sway or heave aω; of yaw or pitch ψ₀·ω with ψ₀ = aω/U.
    let yaw_like = matches!(test, TankTest::PureYaw | TankTest::PurePitch);
    let velocity = if yaw_like {
        amplitude * omega * omega / report.speed_m_s
    } else {
        amplitude * omega
    };
    let rows = load_rows(test);
    let mut out = [(0.0, 0.0); 2];
    for (slot, row) in out.iter_mut().zip(rows) {
        let mut normal = Matrix3::zeros();
        let mut rhs = Vector3::zeros();
        for r in report.readings.iter().filter(|r| r.time_s <= until_s) {
            let basis = Vector3::new(1.0, r.condition.cos(), r.condition.sin());
            normal += basis * basis.transpose();
            rhs += basis * r.loads[row];
        }
        let c = normal.lu().solve(&rhs)?;
        *slot = (c.y / velocity, -c.z / (velocity * omega));
    }
    Some(out)
}

/// The duration of a PMM test's readings (s).
pub fn duration_s(report: &TankReport) -> f64 {
    report.readings.last().map_or(0.0, |r| r.time_s)
}

/// The identification of a session's run: Nomoto 1 and the linear sway–yaw model from its record (v, r, the rudder
/// and the heading at its output samples), without a bootstrap.
#[derive(Debug, Clone)]
pub struct RunIdentification {
    /// Nomoto's first-order model.
    pub nomoto: Result<Identification, IdentError>,
    /// The linear sway–yaw model.
    pub linear: Result<Identification, IdentError>,
    /// The run's end (s) when it was identified.
    pub until_s: f64,
}

/// Identifies the run up to `until_s`.
pub fn identify_run(run: &RunResult, until_s: f64) -> RunIdentification {
    let samples: Vec<_> = run.samples.iter().filter(|s| s.time_s <= until_s).collect();
    let record = Record::new(
        samples.iter().map(|s| s.time_s).collect(),
        vec![
            (Channel::Sway, samples.iter().map(|s| s.state.velocity_m_s.y).collect()),
            (Channel::YawRate, samples.iter().map(|s| s.state.rate_rad_s.z).collect()),
            (Channel::Rudder, samples.iter().map(|s| s.actual.rudder_rad).collect()),
            (
                Channel::Heading,
                samples.iter().map(|s| s.state.attitude_rad.z).collect(),
            ),
        ],
    );
    let of = |model: ModelKind| -> Result<Identification, IdentError> {
        let spec = IdentSpec {
            replicates: 0,
            ..IdentSpec::new(model, Plane::Horizontal)
        };
        identify(record.as_ref().map_err(|e| IdentError::Record(e.clone()))?, &spec)
    };
    RunIdentification {
        nomoto: of(ModelKind::Nomoto1),
        linear: of(ModelKind::Linear),
        until_s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_estimate_over_the_whole_record_is_the_tanks_and_a_quarter_cycle_gives_none() {
        let pair = TankPair::of(&Vehicle::default_remus());
        for test in PMM_TESTS {
            let report = pair.current(test, 0.0).as_ref().unwrap();
            let names: Vec<&str> = report.derivatives.keys().copied().collect();
            let [(force_damping, force_mass), (moment_damping, moment_mass)] =
                estimate_so_far(report, test, duration_s(report)).unwrap();
            // The report's derivatives in its order (BTreeMap: the moment's letters sort before the force's for
            // sway and yaw, N < Y; M < Z for heave and pitch).
            let d = &report.derivatives;
            let (moment, moment_dot, force, force_dot) = (names[0], names[1], names[2], names[3]);
            for (value, name) in [
                (force_damping, force),
                (force_mass, force_dot),
                (moment_damping, moment),
                (moment_mass, moment_dot),
            ] {
                let expected = d[name].value;
                assert!(
                    (value - expected).abs() <= 1e-6 * expected.abs().max(1e-9),
                    "{test:?} {name}: {value} vs {expected}"
                );
            }
            assert!(estimate_so_far(report, test, 0.1 / report.frequency_hz.unwrap()).is_none());
        }
    }
}
