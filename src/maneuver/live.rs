//! Real-time stepping of the model for the interactive viewer: fixed-step RK4 on the 3-DOF or 6-DOF equations,
//! controls that change while it runs, a trail and a short history for the live plots.

use std::collections::VecDeque;

use crate::model::forces::{Controls, ForceBreakdown};
use crate::model::integrate::rk4_step;
use crate::model::motion::{Dof, Model, State};

/// Integration step of the live simulation (s): small against the vehicle's ~1 s time constants.
pub const LIVE_STEP_S: f64 = 0.005;

/// One point of the live history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiveSample {
    /// Simulation time (s).
    pub time_s: f64,
    /// State at that time.
    pub state: State,
    /// Controls at that time.
    pub controls: Controls,
    /// Every force family at that time.
    pub forces: ForceBreakdown,
}

/// A running simulation whose controls and vehicle may change between steps.
#[derive(Debug, Clone)]
pub struct LiveSim {
    /// The current model (rebuilt when the geometry changes).
    pub model: Model,
    /// Degrees of freedom.
    pub dof: Dof,
    /// Controls applied from now on.
    pub controls: Controls,
    /// Simulation time (s).
    pub time_s: f64,
    /// Current state.
    pub state: State,
    /// Earth positions of the past path, one per `trail_interval_s`.
    pub trail: Vec<[f64; 3]>,
    /// Recent samples for plots and recording, one per `trail_interval_s`.
    pub history: VecDeque<LiveSample>,
    /// Longest history kept (samples).
    pub history_capacity: usize,
    last_trail_time_s: f64,
}

/// Spacing of trail points and history samples (s).
const TRAIL_INTERVAL_S: f64 = 0.05;

impl LiveSim {
    /// Starts at the straight-run steady state of `model`.
    pub fn new(model: Model, dof: Dof, controls: Controls) -> Self {
        let state = State::straight(model.steady_speed_m_s());
        let mut sim = Self {
            model,
            dof,
            controls,
            time_s: 0.0,
            state,
            trail: Vec::new(),
            history: VecDeque::new(),
            history_capacity: 20 * 60 * 10,
            last_trail_time_s: f64::NEG_INFINITY,
        };
        sim.record_point();
        sim
    }

    /// Back to the straight run at the origin, keeping the model and controls.
    pub fn reset(&mut self) {
        *self = Self::new(self.model.clone(), self.dof, self.controls);
    }

    /// Replaces the model (new geometry or vehicle), keeping the state.
    pub fn set_model(&mut self, model: Model) {
        self.model = model;
    }

    /// Advances the simulation by `duration_s` of simulated time in fixed RK4 steps.
    pub fn advance(&mut self, duration_s: f64) {
        let steps = (duration_s / LIVE_STEP_S).round().max(0.0) as usize;
        for _ in 0..steps {
            self.step();
        }
    }

    /// One fixed RK4 step.
    pub fn step(&mut self) {
        let (model, controls) = (&self.model, &self.controls);
        self.state = match self.dof {
            Dof::Three => {
                let y = rk4_step(
                    |_, y| model.derivative_3dof(y, controls),
                    self.time_s,
                    &self.state.to_array3(),
                    LIVE_STEP_S,
                );
                State::from_array3(&y)
            }
            Dof::Six => {
                let y = rk4_step(
                    |_, y| model.derivative_6dof(y, controls),
                    self.time_s,
                    &self.state.to_array6(),
                    LIVE_STEP_S,
                );
                State::from_array6(&y)
            }
        };
        self.time_s += LIVE_STEP_S;
        if !self.state.to_array6().iter().all(|v| v.is_finite()) || self.state.speed_m_s() > 50.0 {
            // A live session never dies: a diverged state restarts from the straight run.
            self.reset();
            return;
        }
        if self.time_s - self.last_trail_time_s >= TRAIL_INTERVAL_S - 1e-9 {
            self.record_point();
        }
    }

    fn record_point(&mut self) {
        self.last_trail_time_s = self.time_s;
        self.trail.push(self.state.position_m.into());
        let forces = self.forces();
        self.history.push_back(LiveSample {
            time_s: self.time_s,
            state: self.state,
            controls: self.controls,
            forces,
        });
        while self.history.len() > self.history_capacity {
            self.history.pop_front();
        }
    }

    /// The force breakdown now.
    pub fn forces(&self) -> ForceBreakdown {
        self.model.forces(&self.state, &self.controls)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maneuver::turn::{run_turn, TurnSpec};
    use crate::model::vehicle::Vehicle;

    #[test]
    fn live_rk4_agrees_with_the_adaptive_turn() {
        let model = Model::new(&Vehicle::default_remus());
        let mut sim = LiveSim::new(model.clone(), Dof::Three, model.controls(0.1));
        sim.advance(20.0);
        let turn = run_turn(
            &model,
            &TurnSpec {
                rudder_deg: 0.1f64.to_degrees(),
                duration_s: 20.0,
                ..Default::default()
            },
        )
        .unwrap();
        let (a, b) = (sim.state, turn.last().state);
        assert!(
            (a.position_m - b.position_m).norm() < 1e-3,
            "{:?} vs {:?}",
            a.position_m,
            b.position_m
        );
        assert!((a.rate_rad_s.z - b.rate_rad_s.z).abs() < 1e-6);
        assert!(sim.trail.len() > 390 && sim.history.len() == sim.trail.len());
    }

    #[test]
    fn changing_the_rudder_bends_the_path() {
        let model = Model::new(&Vehicle::default_remus());
        let mut sim = LiveSim::new(model.clone(), Dof::Six, model.controls(0.0));
        sim.advance(2.0);
        assert!(sim.state.position_m.y.abs() < 0.05);
        sim.controls.rudder_rad = 0.2;
        sim.advance(5.0);
        assert!(sim.state.attitude_rad.z > 0.5, "heading {}", sim.state.attitude_rad.z);
        sim.reset();
        assert_eq!(sim.time_s, 0.0);
        assert_eq!(sim.trail.len(), 1);
    }
}
