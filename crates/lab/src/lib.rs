//! The lab's logic without a window, on the simulation core (`dorsal-core`): the maneuver picker, the session that
//! runs the vehicle and its ghost on the front door, the free-body diagram's numbers, the metrics panel, the
//! predictions. The viewer (`dorsal-viewer`) draws it; the command line names its maneuvers.

pub mod lab;
