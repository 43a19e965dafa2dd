//! The bounds of one run, which every maneuver program is checked against before it starts (its length, sample
//! rate, steps and memory).

/// Longest simulated time of one maneuver (s).
pub const MAX_DURATION_S: f64 = 7200.0;
/// Highest output sample rate (Hz).
pub const MAX_SAMPLE_RATE_HZ: f64 = 1000.0;
/// Most steps in one program.
pub const MAX_STEPS: usize = 10_000;
/// Most memory one run may hold (bytes): its output samples and its continuous solution (one piece per integrator
/// step). A run that would need more is refused before it starts where its length is known (no `stop` step), and
/// stopped with an error naming `sample_rate_hz` and `tolerance` where it is not.
pub const MAX_RUN_BYTES: f64 = 512e6;
