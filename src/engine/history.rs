//! The time history of any run as CSV: the state, the control angles, the setpoints and each force group's
//! X, Y, N at every output sample (and in 6-DOF, after the setpoints, each group's Z, K, M; in a current, last,
//! the velocity through the water, the current, the course and the crab angle; in a mission, its leg and the
//! cross- and along-track errors on it).

use std::fmt::Write as _;

use crate::analysis::balance::grouped;
use crate::engine::RunResult;
use crate::model::motion::{Dof, FinnedModel};

/// The CSV text: one header line, one row per sample. The first columns are those of the constant-rudder turn
/// (`rudder_deg`, `dorsal_deg` are the actual angles); commanded angles, setpoints and the fin fraction follow
/// the force groups. An autopilot that is off leaves its setpoint cell empty.
pub fn run_csv(models: &FinnedModel, run: &RunResult) -> String {
    let mut text = String::new();
    let _ = write_run_csv(
        models,
        run,
        &mut |chunk: &str| -> Result<(), std::convert::Infallible> {
            text.push_str(chunk);
            Ok(())
        },
    );
    text
}

/// Rows per chunk handed on by [`write_run_csv`]: a long run's CSV is never held whole.
const CSV_CHUNK_ROWS: usize = 2048;

/// The CSV of [`run_csv`], handed to `write` a chunk of rows at a time (the header first), so that writing a long
/// run's history holds one chunk, not the whole text.
pub fn write_run_csv<E>(
    models: &FinnedModel,
    run: &RunResult,
    write: &mut dyn FnMut(&str) -> Result<(), E>,
) -> Result<(), E> {
    let mut s = String::from(
        "time_s,x_m,y_m,z_m,roll_deg,pitch_deg,heading_deg,u_m_s,v_m_s,w_m_s,p_deg_s,q_deg_s,r_deg_s,speed_m_s,drift_deg,rudder_deg,dorsal_deg",
    );
    let groups = grouped(&run.forces_at(models, 0));
    for (name, _) in &groups {
        let _ = write!(s, ",{name}_X_n,{name}_Y_n,{name}_N_nm");
    }
    s.push_str(",stern_plane_deg,rudder_cmd_deg,stern_plane_cmd_deg,dorsal_cmd_deg,fin_fraction,heading_setpoint_deg,yaw_rate_setpoint_deg_s,depth_setpoint_m,pitch_setpoint_deg");
    // 6-DOF files add the vertical plane's loads at the end, so the columns of a 3-DOF file keep their places.
    let six_dof = run.maneuver.dof() == Dof::Six;
    if six_dof {
        for (name, _) in &groups {
            let _ = write!(s, ",{name}_Z_n,{name}_K_nm,{name}_M_nm");
        }
    }
    // A run in a current adds the velocity through the water, the current and the track's direction last.
    let current = run.maneuver.current.is_some();
    if current {
        s.push_str(",u_r_m_s,v_r_m_s,w_r_m_s,current_north_m_s,current_east_m_s,current_down_m_s,course_deg,crab_deg");
    }
    // A mission adds, last, its leg and the errors on it.
    let track = run.track();
    if track.is_some() {
        s.push_str(",leg,cross_track_m,along_track_m");
    }
    s.push('\n');
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.6}"));
    for (i, sample) in run.samples.iter().enumerate() {
        let st = &sample.state;
        // The velocity columns are over ground (in still water, through the water too).
        let (p, a, v, w) = (
            st.position_m,
            st.attitude_rad,
            run.ground_velocity_m_s(sample),
            st.rate_rad_s,
        );
        let _ = write!(
            s,
            "{:.4},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{},{}",
            sample.time_s,
            p.x,
            p.y,
            p.z,
            a.x.to_degrees(),
            a.y.to_degrees(),
            a.z.to_degrees(),
            v.x,
            v.y,
            v.z,
            w.x.to_degrees(),
            w.y.to_degrees(),
            w.z.to_degrees(),
            v.norm(),
            -v.y.atan2(v.x).to_degrees(),
            sample.actual.rudder_rad.to_degrees(),
            sample.actual.dorsal_rad.to_degrees(),
        );
        let loads = grouped(&run.forces_at(models, i));
        for (_, f) in &loads {
            let _ = write!(s, ",{:.6},{:.6},{:.6}", f[0], f[1], f[5]);
        }
        let sp = &sample.setpoints;
        let _ = write!(
            s,
            ",{:.6},{:.6},{:.6},{:.6},{:.4},{},{},{},{}",
            sample.actual.stern_plane_rad.to_degrees(),
            sample.commanded.rudder_rad.to_degrees(),
            sample.commanded.stern_plane_rad.to_degrees(),
            sample.commanded.dorsal_rad.to_degrees(),
            sample.fin_fraction,
            opt(sp.heading_rad.map(f64::to_degrees)),
            opt(sp.yaw_rate_rad_s.map(f64::to_degrees)),
            opt(sp.depth_m),
            opt(sp.pitch_rad.map(f64::to_degrees)),
        );
        if six_dof {
            for (_, f) in &loads {
                let _ = write!(s, ",{:.6},{:.6},{:.6}", f[2], f[3], f[4]);
            }
        }
        if current {
            let (r, c) = (st.velocity_m_s, run.current_at(sample));
            let _ = write!(
                s,
                ",{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6}",
                r.x,
                r.y,
                r.z,
                c.x,
                c.y,
                c.z,
                run.course_rad(sample).to_degrees(),
                run.crab_rad(sample).to_degrees()
            );
        }
        if let Some(track) = &track {
            let t = &track[i];
            let _ = write!(s, ",{},{:.6},{:.6}", t.leg, t.errors.cross_m, t.errors.along_m);
        }
        s.push('\n');
        if (i + 1) % CSV_CHUNK_ROWS == 0 {
            write(&s)?;
            s.clear();
        }
    }
    write(&s)
}
