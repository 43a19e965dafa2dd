//! Clean interrupts (issue 11, item 4): SIGINT and SIGTERM during a long sweep stop it, remove its unfinished
//! output files and exit with 130 and 143, saying so in one line; on Linux even SIGKILL leaves no file (the
//! temporary files have no name until complete).

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn interrupted_sweep_leaves_nothing(signal: i32, expected_code: Option<i32>) {
    let dir = tempfile::tempdir().unwrap();
    let (csv, rrd) = (dir.path().join("sweep.csv"), dir.path().join("sweep.rrd"));
    let child = Command::new(env!("CARGO_BIN_EXE_dorsal"))
        .args([
            "sweep",
            "--rudder",
            "1:30:0.25",
            "--dorsal-angle",
            "-20:20:1",
            "--duration",
            "600",
        ])
        .arg("--csv")
        .arg(&csv)
        .arg("--rrd")
        .arg(&rrd)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Let the sweep reserve its outputs and start writing (it runs for minutes), then interrupt.
    std::thread::sleep(Duration::from_millis(1500));
    let start = Instant::now();
    unsafe {
        libc::kill(child.id() as i32, signal);
    }
    let output = child.wait_with_output().unwrap();
    assert!(
        start.elapsed() < Duration::from_secs(30),
        "the signal stopped the sweep"
    );
    assert_eq!(output.status.code(), expected_code);
    if expected_code.is_some() {
        let message = String::from_utf8_lossy(&output.stderr);
        assert!(
            message.contains("interrupted by") && message.contains("removed"),
            "{message}"
        );
    }
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert!(left.is_empty(), "left behind: {left:?}");
}

#[test]
fn sigint_removes_the_unfinished_outputs_and_exits_130() {
    interrupted_sweep_leaves_nothing(libc::SIGINT, Some(130));
}

#[test]
fn sigterm_removes_the_unfinished_outputs_and_exits_143() {
    interrupted_sweep_leaves_nothing(libc::SIGTERM, Some(143));
}

#[cfg(target_os = "linux")]
#[test]
fn sigkill_leaves_no_file_on_linux() {
    // Killed without a chance to clean up: the unnamed temporary files vanish with the process.
    interrupted_sweep_leaves_nothing(libc::SIGKILL, None);
}

#[test]
fn an_interrupted_report_leaves_its_folder_as_it_was() {
    // `report --out` is written as a whole: a new folder does not appear, an existing one keeps its files.
    let dir = tempfile::tempdir().unwrap();
    let existing = dir.path().join("old");
    std::fs::create_dir(&existing).unwrap();
    std::fs::write(existing.join("report.md"), "the old report").unwrap();
    for out in [dir.path().join("new"), existing.clone()] {
        let child = Command::new(env!("CARGO_BIN_EXE_dorsal"))
            .args(["report", "--out"])
            .arg(&out)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // The full report runs for many seconds in a debug build; its staging folder is made at once.
        std::thread::sleep(Duration::from_millis(1500));
        unsafe {
            libc::kill(child.id() as i32, libc::SIGINT);
        }
        let output = child.wait_with_output().unwrap();
        assert_eq!(
            output.status.code(),
            Some(130),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
    }
    let mut left: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, ["old"], "no new folder, no staging folder");
    let kept: Vec<_> = std::fs::read_dir(&existing).unwrap().collect();
    assert_eq!(kept.len(), 1);
    assert_eq!(
        std::fs::read_to_string(existing.join("report.md")).unwrap(),
        "the old report"
    );
}
