//! `--mcap`: the built binary's MCAP logs read back with the `mcap` crate: every channel typed (ROS 2 schemas), the
//! poses equal to the CSV's, the file at most twice the `.rrd`'s size, a sweep's runs named, an unwritable path
//! refused before any work.

mod common;

use std::collections::BTreeMap;
use std::path::Path;

use dorsal_outputs::mcap::container::{self as mcap, read::Summary};
use dorsal_outputs::mcap::msg::{self, PoseStamped};

/// The CSV's rows as maps from column to cell.
fn csv_rows(path: &Path) -> Vec<BTreeMap<String, String>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            header
                .iter()
                .zip(l.split(','))
                .map(|(h, c)| (h.to_string(), c.to_string()))
                .collect()
        })
        .collect()
}

/// The metadata records of an MCAP file, in order.
fn metadata(bytes: &[u8], summary: &Summary) -> Vec<mcap::records::Metadata> {
    summary
        .metadata_indexes
        .iter()
        .map(|i| mcap::read::metadata(bytes, i).unwrap())
        .collect()
}

#[test]
fn mcap_of_a_turn_is_typed_matches_the_csv_and_is_at_most_twice_the_rrd() {
    let dir = tempfile::tempdir().unwrap();
    let (mcap_path, rrd, csv) = (
        dir.path().join("turn.mcap"),
        dir.path().join("turn.rrd"),
        dir.path().join("turn.csv"),
    );
    let out = common::dorsal(&[
        "turn",
        "--rudder",
        "10",
        "--dorsal-x",
        "0.15",
        "--mcap",
        mcap_path.to_str().unwrap(),
        "--rrd",
        rrd.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    let bytes = std::fs::read(&mcap_path).unwrap();
    let (mcap_size, rrd_size) = (bytes.len() as u64, std::fs::metadata(&rrd).unwrap().len());
    eprintln!("65 s turn: MCAP {mcap_size} bytes, RRD {rrd_size} bytes");
    assert!(mcap_size <= 2 * rrd_size, "MCAP {mcap_size} B > 2 × RRD {rrd_size} B");

    let summary = Summary::read(&bytes).unwrap().expect("the file has a summary");
    assert!(!summary.channels.is_empty());
    for channel in summary.channels.values() {
        let schema = channel
            .schema
            .as_ref()
            .unwrap_or_else(|| panic!("{} has a schema", channel.topic));
        assert_ne!(schema.id, 0, "{}", channel.topic);
        assert_eq!(schema.encoding, "ros2msg", "{}", channel.topic);
        assert_eq!(channel.message_encoding, "cdr", "{}", channel.topic);
        assert!(!schema.data.is_empty(), "{}", channel.topic);
    }
    let rows = csv_rows(&csv);
    let pose_channel = summary.channels.values().find(|c| c.topic == "/pose").unwrap().id;
    let stats = summary.stats.as_ref().unwrap();
    assert_eq!(stats.channel_message_counts[&pose_channel], rows.len() as u64);

    let mut poses = Vec::new();
    let mut events = Vec::new();
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        let message = message.unwrap();
        match message.channel.topic.as_str() {
            "/pose" => poses.push((message.log_time, msg::decode::<PoseStamped>(&message.data).unwrap())),
            "/events" => events.push(msg::decode::<msg::Log>(&message.data).unwrap().msg),
            _ => {}
        }
    }
    assert_eq!(poses.len(), rows.len());
    for k in [0, 1, rows.len() / 3, rows.len() / 2, rows.len() - 1] {
        let (log_time, pose) = &poses[k];
        let row = &rows[k];
        let t: f64 = row["time_s"].parse().unwrap();
        assert!(
            (*log_time as f64 * 1e-9 - t).abs() < 1e-4,
            "row {k}: log time {log_time} ns, t {t} s"
        );
        assert_eq!(pose.header.frame_id, "world");
        for (value, column) in [
            (pose.pose.position.x, "x_m"),
            (pose.pose.position.y, "y_m"),
            (pose.pose.position.z, "z_m"),
        ] {
            let expected: f64 = row[column].parse().unwrap();
            assert!(
                (value - expected).abs() <= 1e-6,
                "row {k} {column}: {value} vs {expected}"
            );
        }
        let q = pose.pose.orientation;
        assert!(((q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w) - 1.0).abs() < 1e-9);
    }
    assert!(events.last().unwrap().starts_with("ended"), "{events:?}");

    let records = metadata(&bytes, &summary);
    let dorsal = records.iter().find(|m| m.name == "dorsal").expect("a dorsal record");
    for key in ["vehicle", "maneuver", "dof", "dorsal_fin", "version"] {
        assert!(dorsal.metadata.contains_key(key), "{key} in {:?}", dorsal.metadata);
    }
}

#[test]
fn mcap_of_a_sweep_names_each_run() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sweep.mcap");
    let out = common::dorsal(&[
        "sweep",
        "--rudder",
        "5:10:5",
        "--duration",
        "5",
        "--csv",
        dir.path().join("sweep.csv").to_str().unwrap(),
        "--mcap",
        path.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    let bytes = std::fs::read(&path).unwrap();
    let summary = Summary::read(&bytes).unwrap().unwrap();
    let records = metadata(&bytes, &summary);
    let mut labels: Vec<String> = records
        .iter()
        .filter(|m| m.name == "run")
        .map(|m| m.metadata["label"].clone())
        .collect();
    labels.sort();
    assert_eq!(labels, ["rudder_10", "rudder_5"]);
    for label in &labels {
        for topic in ["pose", "tf", "twist", "controls", "path", "events", "vehicle/hull"] {
            assert!(
                summary
                    .channels
                    .values()
                    .any(|c| c.topic == format!("/runs/{label}/{topic}")),
                "/runs/{label}/{topic}"
            );
        }
    }
    let dorsal = records.iter().find(|m| m.name == "dorsal").unwrap();
    assert_eq!(dorsal.metadata["runs"], "2");
}

#[test]
fn mcap_unwritable_path_is_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("t.csv");
    let out = common::dorsal(&[
        "turn",
        "--rudder",
        "10",
        "--csv",
        csv.to_str().unwrap(),
        "--mcap",
        "/nonexistent/dir/x.mcap",
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", common::stderr(&out));
    assert!(common::stderr(&out).contains("--mcap"), "{}", common::stderr(&out));
    assert!(!csv.exists(), "nothing written");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    assert!(!Path::new("/nonexistent/dir/x.mcap").exists());

    // One file for two outputs, and standard output, are refused too.
    let same = dir.path().join("same");
    let out = common::dorsal(&[
        "turn",
        "--mcap",
        same.to_str().unwrap(),
        "--rrd",
        same.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(common::stderr(&out).contains("--mcap"), "{}", common::stderr(&out));
    let out = common::dorsal(&["turn", "--mcap", "-"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(common::stderr(&out).contains("--mcap"), "{}", common::stderr(&out));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}
