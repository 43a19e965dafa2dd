//! One output sample of a run: the time, the state, the controls asked for and those the surfaces have, the fin's
//! erected fraction and the autopilots' setpoints.

use crate::model::forces::Controls;
use crate::model::motion::State;

/// Autopilot setpoints in force (None: that autopilot is off).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Setpoints {
    /// Heading setpoint (rad).
    pub heading_rad: Option<f64>,
    /// Yaw-rate setpoint (rad/s).
    pub yaw_rate_rad_s: Option<f64>,
    /// Depth setpoint (m).
    pub depth_m: Option<f64>,
    /// Pitch setpoint, given or commanded by the depth loop (rad).
    pub pitch_rad: Option<f64>,
}

/// The memory one output sample holds (bytes), for the run's memory bound ([`super::limits::MAX_RUN_BYTES`]).
pub const SAMPLE_BYTES: usize = std::mem::size_of::<RunSample>();

/// One output sample of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSample {
    /// Simulation time (s).
    pub time_s: f64,
    /// The full state (3-DOF runs have the out-of-plane states at zero).
    pub state: State,
    /// Control angles asked for (by the program or an autopilot, saturated) (rad).
    pub commanded: Controls,
    /// Control angles the surfaces have (after their rate limits) (rad).
    pub actual: Controls,
    /// Erected fraction of the dorsal fin's span (0 retracted, 1 erected).
    pub fin_fraction: f64,
    /// Autopilot setpoints.
    pub setpoints: Setpoints,
}

/// A buffer this large (bytes) or larger is asked to be backed by huge pages ([`sample_buffer`]).
#[cfg(target_os = "linux")]
const HUGE_PAGE_BUFFER_BYTES: usize = 4 << 20;

/// An empty vector with room for `count` samples. On Linux a buffer of many megabytes (a long run at a high sample
/// rate: an hour at 50 Hz is 43 MB) is asked to be backed by transparent huge pages: filling it then takes a page
/// fault per 2 MiB instead of per 4 KiB, which was half the time of such a run (`docs/performance.md`).
pub(crate) fn sample_buffer(count: usize) -> Vec<RunSample> {
    let buffer: Vec<RunSample> = Vec::with_capacity(count);
    #[cfg(target_os = "linux")]
    advise_huge_pages(buffer.as_ptr().cast(), buffer.capacity() * SAMPLE_BYTES);
    buffer
}

/// Advises the kernel to back the whole 4 KiB pages of `len` bytes from `start` with huge pages (no effect where
/// transparent huge pages are off; the advice is all it is: an error changes nothing).
#[cfg(target_os = "linux")]
fn advise_huge_pages(start: *const u8, len: usize) {
    const PAGE: usize = 4096;
    if len < HUGE_PAGE_BUFFER_BYTES {
        return;
    }
    let first = (start as usize).div_ceil(PAGE) * PAGE;
    let end = (start as usize + len) / PAGE * PAGE;
    if end > first {
        // SAFETY: the range lies inside the vector's own allocation, and MADV_HUGEPAGE only advises how its pages
        // are backed: it neither reads, writes nor frees them.
        unsafe {
            libc::madvise(first as *mut libc::c_void, end - first, libc::MADV_HUGEPAGE);
        }
    }
}
