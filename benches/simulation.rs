//! Speed of the simulation core: one 6-DOF right-hand side, one 65 s turn in 3-DOF (also in a current) and 6-DOF (at
//! depth, with the depth autopilot), the thesis-sized sweep (10 rudder × 21 fin angles × 5 fin positions), the standard maneuvers
//! (zig-zag, direct spiral), a 1,000-run zig-zag sweep, and what the Python package adds. Medians go to
//! docs/performance.md.

use dorsal::engine::program::RudderCommand;
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use dorsal::maneuvers::turn::{run_turn, TurnSpec};
use dorsal::model::motion::{Dof, Model, State};
use dorsal::model::vehicle::Vehicle;
use dorsal::studies::sweep::{run_sweep, SweepAxes};

/// The allocator the `dorsal` binary and the Python extension install (large buffers on huge pages), so that the
/// benchmarks measure what they run.
#[global_allocator]
static ALLOCATOR: dorsal::memory::HugePageAllocator = dorsal::memory::HugePageAllocator;

fn rhs(c: &mut Criterion) {
    let model = Model::new(&Vehicle::default_remus()).expect("the vehicle has a model");
    let mut state = State::straight(1.3);
    state.velocity_m_s.y = -0.05;
    state.rate_rad_s.z = 0.2;
    state.attitude_rad.x = 0.05;
    let y = state.to_array6();
    let controls = model.controls(0.17);
    c.bench_function("rhs_6dof", |b| {
        b.iter(|| model.derivative_6dof(black_box(&y), black_box(&controls)))
    });
}

fn turns(c: &mut Criterion) {
    let simulator = dorsal::Simulator::new(Vehicle::default_remus()).expect("the vehicle is valid");
    // The 6-DOF turn runs at the vehicle file's depth (10 m) with the depth autopilot holding it.
    for (name, dof) in [
        ("turn_65s_3dof", Dof::Three),
        ("turn_65s_6dof_depth_autopilot", Dof::Six),
    ] {
        let spec = TurnSpec {
            rudder_deg: 10.0,
            dof,
            ..Default::default()
        };
        c.bench_function(name, |b| {
            b.iter(|| run_turn(black_box(&simulator), black_box(&spec)).unwrap())
        });
    }
    // The same 6-DOF turn open loop (stern planes at 0), what the 6-DOF turn was before the autopilot.
    let open = TurnSpec {
        rudder_deg: 10.0,
        dof: Dof::Six,
        open_loop: true,
        ..Default::default()
    };
    c.bench_function("turn_65s_6dof_open_loop", |b| {
        b.iter(|| run_turn(black_box(&simulator), black_box(&open)).unwrap())
    });
    // The 3-DOF turn in a uniform 0.3 m/s current (the bound: at most 1.2× the still-water turn).
    let mut in_current = TurnSpec {
        rudder_deg: 10.0,
        ..Default::default()
    }
    .maneuver(Default::default());
    in_current.current = Some(dorsal::Current::uniform(0.3, 90.0));
    // The run and its metrics, as `run_turn` does for the still-water turn.
    c.bench_function("turn_65s_3dof_in_current", |b| {
        b.iter(|| {
            let run = simulator.run(black_box(&in_current)).unwrap();
            dorsal::maneuvers::turn_metrics::TurnMetrics::from_run(run.result())
        })
    });
}

/// A 4-lane, 100 m lawnmower survey by ALOS guidance, 3-DOF and 6-DOF (at 10 m, by 3-D ALOS), to its last waypoint,
/// with its metrics (the bounds: 20 ms and 100 ms).
fn survey(c: &mut Criterion) {
    use dorsal::maneuvers::survey::{SurveyReport, SurveySpec};
    use dorsal::simulator::Simulator;
    let simulator = Simulator::new(Vehicle::default_remus()).unwrap();
    for (name, dof, depth_m) in [
        ("survey_4_lanes_100m_3dof", Dof::Three, None),
        ("survey_4_lanes_100m_6dof_3d_alos", Dof::Six, Some(10.0)),
    ] {
        let spec = SurveySpec {
            dof,
            depth_m,
            ..Default::default()
        };
        let maneuver = spec.maneuver(Default::default());
        c.bench_function(name, |b| {
            b.iter(|| SurveyReport::of(&simulator.run(black_box(&maneuver)).unwrap()))
        });
    }
}

fn sweep(c: &mut Criterion) {
    let base = Vehicle::default_remus();
    let axes = SweepAxes {
        rudder_deg: (1..=10).map(f64::from).collect(),
        dorsal_angle_deg: Some((-10..=10).map(|a| 2.0 * f64::from(a)).collect()),
        dorsal_x_m: Some(vec![0.0, 0.1, 0.2, 0.3, 0.4]),
        ..Default::default()
    };
    let points = axes.points();
    assert_eq!(points.len(), 1050);
    let spec = TurnSpec::default();
    let mut group = c.benchmark_group("sweep");
    group.sample_size(10);
    group.bench_function("sweep_1050_turns_3dof", |b| {
        b.iter(|| run_sweep(&base, &points, &spec, &|_, _, _| {}).unwrap())
    });
    group.finish();
}

fn maneuvers(c: &mut Criterion) {
    use dorsal::maneuvers::spiral::SpiralSpec;
    use dorsal::maneuvers::zigzag::{ZigzagMetrics, ZigzagSpec};
    let vehicle = Vehicle::default_remus();
    let simulator = dorsal::Simulator::new(vehicle.clone()).expect("the vehicle is valid");
    let zigzag = ZigzagSpec::default();
    let zigzag_maneuver = zigzag.maneuver(Default::default());
    // A 3-DOF 10/10 zig-zag with 4 switches, stopped at the check after the last, sampled at 50 Hz, with metrics.
    c.bench_function("zigzag_10_10_3dof_4_switches", |b| {
        b.iter(|| {
            let run = simulator.run(black_box(&zigzag_maneuver)).unwrap();
            ZigzagMetrics::from_run(run.result(), &zigzag)
        })
    });
    // The direct spiral of 21 rudder angles (+25° to −25° and back: 41 holds of 60 s), sampled at 1 Hz.
    let spiral = SpiralSpec {
        rudder_deg: (0..21).map(|i| 25.0 - 2.5 * f64::from(i)).collect(),
        reverse: false,
        hold_s: 60.0,
        dof: Dof::Three,
        sample_rate_hz: 1.0,
    };
    let direct = spiral.direct(Default::default());
    c.bench_function("spiral_direct_21_steps", |b| {
        b.iter(|| {
            let run = simulator.run(black_box(&direct)).unwrap();
            spiral.direct_points(run.result())
        })
    });
    // 1,000 zig-zags over fin angle × x × rudder, in parallel on the machine's cores, metrics only.
    use dorsal::studies::sweep::for_each_point;
    let axes = SweepAxes {
        rudder_deg: (1..=10).map(|r| 2.0 * f64::from(r)).collect(),
        dorsal_angle_deg: Some((-5..5).map(|a| 4.0 * f64::from(a)).collect()),
        dorsal_x_m: Some((0..10).map(|x| 0.04 * f64::from(x)).collect()),
        ..Default::default()
    };
    let points = axes.points();
    assert_eq!(points.len(), 1000);
    let mut group = c.benchmark_group("sweep");
    group.sample_size(10);
    group.bench_function("sweep_1000_zigzags_3dof", |b| {
        b.iter(|| {
            let mut rows = 0;
            for_each_point(
                &vehicle,
                &points,
                &|p, simulator| {
                    let spec = ZigzagSpec {
                        rudder_deg: p.rudder_deg,
                        sample_rate_hz: 10.0,
                        ..Default::default()
                    };
                    let run = simulator.run(&spec.maneuver(Default::default())).unwrap();
                    Ok(ZigzagMetrics::from_run(run.result(), &spec).overshoot_deg.len())
                },
                &mut |chunk| {
                    rows += chunk.len();
                    Ok(())
                },
            )
            .unwrap();
            rows
        })
    });
    group.finish();
}

fn prediction(c: &mut Criterion) {
    use dorsal::lab::prediction::predict;
    use dorsal::model::vehicle::DorsalOverride;
    let vehicle = DorsalOverride {
        x_m: Some(0.15),
        angle_deg: Some(-10.0),
        ..Default::default()
    }
    .apply(&Vehicle::default_remus())
    .unwrap();
    // What one slider change costs the viewer: two models built and two 65 s turns run (with and without the fin).
    c.bench_function("prediction_per_slider_change", |b| {
        b.iter(|| predict(black_box(&vehicle), 10.0, Dof::Three).unwrap())
    });
}

fn recording(c: &mut Criterion) {
    use dorsal::record;
    let simulator = dorsal::Simulator::new(Vehicle::default_remus()).expect("the vehicle is valid");
    let turn = run_turn(
        &simulator,
        &TurnSpec {
            rudder_deg: 10.0,
            ..Default::default()
        },
    )
    .unwrap();
    let models = simulator.models();
    // The cost recording adds to a 65 s turn at 50 Hz: the scene, 3251 samples of every entity, encoded in memory.
    c.bench_function("record_turn_65s_50hz", |b| {
        b.iter(|| {
            let (rec, storage) = rerun::RecordingStreamBuilder::new("bench").memory().unwrap();
            record::log_run(&rec, "", models, &turn.run).unwrap();
            rec.flush_blocking().unwrap();
            black_box(storage.take().len())
        })
    });
}

fn stability(c: &mut Criterion) {
    use dorsal::analysis::stability::Stability;
    use dorsal::model::vehicle::DorsalOverride;
    use dorsal::studies::sensitivity::{sensitivity, Measured};
    use dorsal::studies::uncertainty::monte_carlo;
    use rayon::prelude::*;
    let bare = Vehicle::default_remus();
    let mut fin = bare.clone();
    fin.dorsal_fin.deployed = true;
    // One configuration: the model derived from its file, both trims, every linearisation (what `dorsal stability`
    // computes per point).
    c.bench_function("stability_one_configuration", |b| {
        b.iter(|| Stability::analyse(&Model::new(black_box(&fin)).expect("the vehicle has a model"), None).unwrap())
    });
    // The fin's root locus: 100 fin positions, in parallel as the CLI runs them.
    let locus: Vec<Vehicle> = (0..100)
        .map(|i| {
            DorsalOverride {
                x_m: Some(-0.45 + 0.008 * f64::from(i)),
                ..Default::default()
            }
            .apply(&bare)
            .unwrap()
        })
        .collect();
    c.bench_function("root_locus_100_points", |b| {
        b.iter(|| {
            locus
                .par_iter()
                .map(|v| {
                    Stability::analyse(&Model::new(v).expect("the vehicle has a model"), None)
                        .unwrap()
                        .horizontal
                        .criterion
                })
                .sum::<f64>()
        })
    });
    let mut group = c.benchmark_group("studies");
    group.sample_size(10);
    group.bench_function("sensitivity_turn_10deg", |b| {
        b.iter(|| sensitivity(Measured::maneuver("turn", 10.0).unwrap(), &bare, &fin, 0.01).unwrap())
    });
    group.bench_function("monte_carlo_1000_turns", |b| {
        b.iter(|| {
            monte_carlo(
                Measured::maneuver("turn", 10.0).unwrap(),
                &bare,
                &fin,
                &bare.uncertainty,
                500,
                1,
            )
            .unwrap()
        })
    });
    group.finish();
}

/// A 600 s lab free run with 100 commands (one every 6 s, alternating rudder angles), resumed at each, against one
/// 600 s run of the same final program from t = 0 (the bound: at most 3×).
fn lab_session(c: &mut Criterion) {
    use dorsal::engine::program::Step;
    use dorsal::lab::choice::ManeuverChoice;
    use dorsal::lab::session::Session;
    let vehicle = Vehicle::default_remus();
    let simulator = dorsal::Simulator::new(vehicle.clone()).expect("the vehicle is valid");
    let session = || {
        let choice = ManeuverChoice::default();
        let mut s = Session::start(vehicle.clone(), choice.maneuver(Default::default()), true, None).unwrap();
        for i in 0..100 {
            s.advance(6.0).unwrap();
            let rudder = if i % 2 == 0 { 10.0 } else { -10.0 };
            s.command(Step {
                rudder: Some(RudderCommand::AngleDeg(rudder)),
                ..Default::default()
            })
            .unwrap();
        }
        s
    };
    let finished = session();
    let program = finished.maneuver.clone();
    let mut group = c.benchmark_group("lab");
    group.sample_size(10);
    group.bench_function("lab_session_600s_100_commands", |b| b.iter(|| black_box(session())));
    group.bench_function("run_600s_same_program", |b| {
        b.iter(|| simulator.run(black_box(&program)).unwrap())
    });
    group.finish();
}

/// What the Python package's routes cost in Rust: a held simulator's turn from keywords (the catalogue's
/// parameters, the run, its metrics as a JSON value: what `sim.turn(10)` does below the Python layer), beside the
/// bare turn of `turn_65s_3dof`; and one 0.1 s step of a driven run
/// (the Gymnasium environments' step).
fn python(c: &mut Criterion) {
    let simulator = dorsal::Simulator::preset("remus100-trakht2019").unwrap();
    c.bench_function("turn_65s_3dof_held_simulator_from_keywords", |b| {
        use dorsal::maneuvers::keywords::{KeywordValue, Keywords};
        b.iter(|| {
            let mut kw = Keywords::new();
            kw.insert("rudder", KeywordValue::Integer(10));
            let (turn, options) = dorsal::Standard::with_keywords("turn", kw).unwrap();
            turn.run_with(black_box(&simulator), &options).unwrap().json
        })
    });
    // `run.table` of a 600 s 6-DOF run at 50 Hz (30,001 rows × 88 columns, each row's loads a force breakdown).
    let long = simulator
        .run(
            &TurnSpec {
                rudder_deg: 10.0,
                dof: Dof::Six,
                duration_s: 600.0,
                ..Default::default()
            }
            .maneuver(Default::default()),
        )
        .unwrap();
    c.bench_function("run_table_600s_6dof", |b| b.iter(|| black_box(&long).table()));
    let mut m = dorsal::Maneuver::new("driven".into(), Default::default(), Dof::Three, 1.0, 10.0, vec![]);
    m.current = Some(dorsal::Current::uniform(0.2, 90.0));
    let mut group = c.benchmark_group("python");
    group.bench_function("controlled_run_600_steps_of_0_1s", |b| {
        b.iter(|| {
            let mut run = dorsal::ControlledRun::new(&simulator, &m).unwrap();
            for k in 0..600 {
                let command = dorsal::Step {
                    rudder: Some(RudderCommand::AngleDeg(if (k / 50) % 2 == 0 { 5.0 } else { -5.0 })),
                    ..Default::default()
                };
                run.step(command, 0.1).unwrap();
            }
            run
        })
    });
    group.finish();
}

/// The towing tank: a PMM test of 5 cycles (1,000 readings, their first harmonic, the trims and the model's
/// derivatives it is compared with), and a static drift sweep of 21 conditions.
fn tank(c: &mut Criterion) {
    use dorsal::tank::{run_tank, TankSpec, TankTest};
    let model = Model::new(&Vehicle::default_remus()).unwrap();
    let pmm = TankSpec {
        cycles: 5,
        ..TankSpec::new(TankTest::PureYaw)
    };
    c.bench_function("tank_pure_yaw_5_cycles", |b| {
        b.iter(|| run_tank(black_box(&model), &pmm).unwrap())
    });
    let drift = TankSpec::new(TankTest::StaticDrift);
    c.bench_function("tank_static_drift_21_points", |b| {
        b.iter(|| run_tank(black_box(&model), &drift).unwrap())
    });
}

/// Identification: the linear sway–yaw model from a 300 s 3-2-1-1 trial at 20 Hz (6,001 samples) with 1 % noise, by
/// equation error and output error with a bootstrap of 200 replicates (on every core), and without the bootstrap.
fn identification(c: &mut Criterion) {
    use dorsal::engine::program::VehicleChoice;
    use dorsal::ident::record::{ColumnMap, Record};
    use dorsal::ident::structure::ModelKind;
    use dorsal::ident::trial::{TrialInput, TrialSpec};
    use dorsal::ident::{identify, IdentSpec};
    use dorsal::maneuvers::zigzag::Plane;
    let simulator = dorsal::simulator::Simulator::new(Vehicle::default_remus()).unwrap();
    let trial = TrialSpec::new(TrialInput::ThreeTwoOneOne, Plane::Horizontal, 0.05)
        .maneuver(simulator.model(), VehicleChoice::default(), 30.0)
        .unwrap();
    let spec = IdentSpec::new(ModelKind::Linear, Plane::Horizontal);
    let csv = simulator.run(&trial).unwrap().csv();
    let record = Record::from_csv(
        &csv,
        &ColumnMap::default(),
        &spec.needed_channels(),
        &spec.optional_channels(),
    )
    .unwrap()
    .with_noise(0.01, 1);
    let mut group = c.benchmark_group("identification");
    group.sample_size(10);
    group.bench_function("identify_linear_300s_20hz_bootstrap_200", |b| {
        b.iter(|| identify(black_box(&record), &spec).unwrap())
    });
    let single = IdentSpec {
        replicates: 0,
        ..spec.clone()
    };
    group.bench_function("identify_linear_300s_20hz_no_bootstrap", |b| {
        b.iter(|| identify(black_box(&record), &single).unwrap())
    });
    group.finish();
}

/// The fin designer (issue 31): a 15° turn with the dorsal fin alone and with the dorsal + ventral pair (the
/// bound: within 1.15×), and a 200-run optimisation of the report's space (the bound: 2 s on 2 cores).
fn fins(c: &mut Criterion) {
    use dorsal::model::vehicle::{DorsalOverride, VentralOverride};
    let fin = |ventral: VentralOverride| {
        DorsalOverride {
            x_m: Some(0.15),
            ventral,
            ..Default::default()
        }
        .apply(&Vehicle::default_remus())
        .expect("the fins are in range")
    };
    let spec = TurnSpec {
        rudder_deg: 15.0,
        dof: Dof::Six,
        ..Default::default()
    };
    let one = dorsal::Simulator::new(fin(VentralOverride::default())).expect("valid");
    let two = dorsal::Simulator::new(fin(VentralOverride {
        linked: true,
        ..Default::default()
    }))
    .expect("valid");
    c.bench_function("turn_15deg_6dof_dorsal_fin", |b| {
        b.iter(|| run_turn(black_box(&one), black_box(&spec)).unwrap())
    });
    c.bench_function("turn_15deg_6dof_dorsal_and_ventral_fins", |b| {
        b.iter(|| run_turn(black_box(&two), black_box(&spec)).unwrap())
    });
    use dorsal::studies::design::{design, DesignSpec, Goal, Objective, Variable};
    let mut standard = dorsal::maneuvers::Standard::default_of("turn").expect("the turn");
    standard.set_parameter("rudder_deg", 15.0).expect("in range");
    standard.set_run_settings(Dof::Three, 10.0);
    let variable = |name: &str, min: f64, max: f64| Variable {
        name: name.into(),
        min,
        max,
    };
    let design_spec = DesignSpec {
        standard,
        options: dorsal::maneuvers::keywords::RunOptions {
            sample_rate_hz: 10.0,
            ..Default::default()
        },
        objective: Objective {
            metric: "radius_m".into(),
            goal: Goal::Minimize,
        },
        variables: vec![variable("dorsal_x", 0.0, 0.4), variable("dorsal_angle", -20.0, 20.0)],
        constraints: Vec::new(),
        budget: 200,
        seed: 1,
        pair: false,
        second: None,
    };
    let mut group = c.benchmark_group("design");
    group.sample_size(10);
    group.bench_function("design_200_runs_turn_15deg", |b| {
        b.iter(|| design(&Vehicle::default_remus(), black_box(&design_spec)).unwrap())
    });
    group.finish();
}

/// 600 s of 6-DOF depth keeping at 5 m (depth and heading autopilots) in still water and in a JONSWAP sea of 50
/// components (H_s 1 m, T_p 8 s, head seas; the bound: at most 20× still water).
fn waves(c: &mut Criterion) {
    let simulator = dorsal::Simulator::new(Vehicle::default_remus()).unwrap();
    let mut still = dorsal::Maneuver::new(
        "depth keeping".into(),
        Default::default(),
        Dof::Six,
        600.0,
        10.0,
        Vec::new(),
    );
    still.initial.depth_m = Some(5.0);
    let mut sea = still.clone();
    sea.waves = Some(dorsal::waves::SeaState::parse("spectrum=jonswap,hs=1,tp=8,direction=180,components=50").unwrap());
    let mut group = c.benchmark_group("waves");
    group.sample_size(10);
    group.bench_function("depth_keeping_600s_6dof_still_water", |b| {
        b.iter(|| simulator.run(black_box(&still)).unwrap())
    });
    group.bench_function("depth_keeping_600s_6dof_jonswap_50_components", |b| {
        b.iter(|| simulator.run(black_box(&sea)).unwrap())
    });
    group.finish();
}

/// The bridges to other tools: the FMU stepping a 65 s 10° turn at FMPy's default step (650 communication points,
/// each an input check, a program step and the outputs' row), and an MCAP log of the same turn at 50 Hz (3251
/// samples of pose, tf, twist, 13 wrenches and controls, encoded, compressed and written to a file).
fn bridges(c: &mut Criterion) {
    use dorsal_fmu::instance::{Exported, Instance};
    use dorsal_fmu::variables::Kind;
    let exported = Exported::new(Vehicle::default_remus(), Dof::Three).unwrap();
    let rudder = exported
        .variables
        .iter()
        .find(|v| v.name == "rudder_deg")
        .unwrap()
        .value_reference;
    let mut group = c.benchmark_group("bridges");
    group.bench_function("fmu_turn_65s_3dof_650_steps_of_0_1s", |b| {
        b.iter(|| {
            let mut fmu = Instance::new(exported.clone());
            fmu.set(rudder, Kind::Float64, 10.0).unwrap();
            fmu.enter_initialization(None, 0.0, Some(65.0)).unwrap();
            fmu.exit_initialization().unwrap();
            for k in 0..650 {
                fmu.do_step(k as f64 * 0.1, 0.1).unwrap();
            }
            black_box(fmu.get(0, Kind::Float64).unwrap())
        })
    });
    let simulator = dorsal::Simulator::new(Vehicle::default_remus()).unwrap();
    let turn = simulator
        .run(&TurnSpec::default().maneuver(Default::default()))
        .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("turn.mcap");
    group.bench_function("mcap_turn_65s_50hz", |b| {
        b.iter(|| {
            let out = dorsal::output::AtomicOutput::reserve(&path, "--mcap").unwrap();
            let mut writer = dorsal::mcap::McapWriter::create(out).unwrap();
            writer.write_run("turn", "", turn.models(), turn.result()).unwrap();
            writer.finish().unwrap();
        })
    });
    group.finish();
}

criterion_group!(
    benches,
    bridges,
    waves,
    fins,
    identification,
    tank,
    python,
    lab_session,
    rhs,
    turns,
    survey,
    sweep,
    maneuvers,
    prediction,
    recording,
    stability
);
criterion_main!(benches);
