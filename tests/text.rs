//! What a class reads: every string the lab, the page, the report and the command line show has its glyphs in the
//! lab's font, and the lab at rest shows no `NaN`, `inf` or negative zero.
#![cfg(feature = "viewer")]

mod common;

use dorsal::lab::choice::ManeuverKind;
use dorsal::model::forces::Family;
use dorsal::model::vehicle::Vehicle;
use dorsal::ui::settings::{GhostSetting, ViewerSettings};
use dorsal::viewer::lab::Lab;
use dorsal::viewer::paint::layout;

/// A context set up as the window's and the page's.
fn context() -> egui::Context {
    let ctx = egui::Context::default();
    dorsal::ui::configure(&ctx);
    // The fonts are loaded when a frame begins.
    ctx.run_ui(Default::default(), |_| {}).textures_delta.clear();
    ctx
}

/// Every text the lab shows at 1280×720 (its panels and, with `windows`, the free-body, stability and help
/// windows open), after a few frames.
fn shown(ctx: &egui::Context, lab: &mut Lab, windows: bool) -> Vec<String> {
    lab.settings.show_free_body = windows;
    lab.settings.show_stability = windows;
    lab.settings.show_help = windows;
    let mut laid = layout(ctx, common::screen(1280, 720), lab, (1280, 720));
    for _ in 0..3 {
        laid = layout(ctx, common::screen(1280, 720), lab, (1280, 720));
    }
    laid.text_rects.into_iter().map(|(_, t)| t).collect()
}

/// The lab on `vehicle` with a ghost, `kind` picked and run for `t_s`.
fn lab_at(vehicle: &Vehicle, kind: ManeuverKind, t_s: f64) -> Lab {
    let mut settings = ViewerSettings::from_vehicle(vehicle, 10.0);
    settings.choice.kind = kind;
    settings.ghost = GhostSetting::WithoutFin;
    let mut lab = Lab::new(vehicle.clone(), "remus100-trakht2019".into(), settings).unwrap();
    lab.session.advance(t_s).unwrap();
    lab.refresh_metrics();
    lab
}

/// Every string a user is shown: the lab's text in each maneuver and each shipped scenario with its windows open,
/// the force families' names and explanations, the coefficient table, the shortcuts, the report's figure labels,
/// and what the command line prints for the coefficients, a turn, a zig-zag and the stability analysis.
fn user_visible_strings(ctx: &egui::Context) -> Vec<(String, String)> {
    let mut strings: Vec<(String, String)> = Vec::new();
    let mut add = |source: &str, text: &str| strings.push((source.to_string(), text.to_string()));
    let vehicle = common::counter_rotated_fin_vehicle();
    for kind in ManeuverKind::all() {
        let mut lab = lab_at(&vehicle, kind, 12.0);
        for text in shown(ctx, &mut lab, true) {
            add(&format!("the lab, {kind:?}"), &text);
        }
        for e in &lab.coefficients {
            for text in [e.key, e.description, e.unit] {
                add("the coefficient table", text);
            }
        }
    }
    let mut lab = lab_at(&vehicle, ManeuverKind::FreeRun, 0.0);
    for scenario in lab.scenarios.clone() {
        add("a scenario's title", &scenario.title);
        add("a scenario's caption", &scenario.caption);
        lab.load_scenario(scenario.clone(), std::path::Path::new("assets/scenarios"))
            .unwrap();
        lab.session.advance(5.0).unwrap();
        lab.refresh_metrics();
        for text in shown(ctx, &mut lab, true) {
            add(&format!("the lab, scenario {:?}", scenario.title), &text);
        }
    }
    for family in Family::ALL {
        add("a force family", family.label());
        add("a force family", family.explanation());
    }
    for (key, what) in dorsal::ui::SHORTCUTS {
        add("the shortcuts", key);
        add("the shortcuts", what);
    }
    for (label, _) in dorsal::report::plots::STEADY_METRICS
        .iter()
        .chain(&dorsal::report::plots::TRANSIENT_METRICS)
    {
        add("a report figure", label);
    }
    for argv in [
        &["coeffs"][..],
        &["turn", "--rudder", "10", "--dorsal-x", "0.15"],
        &["zigzag", "--dof", "6"],
        &["stability", "--dorsal-x", "0.15"],
    ] {
        for line in dorsal_stdout(argv).lines() {
            add(&format!("dorsal {}", argv.join(" ")), line);
        }
    }
    strings
}

/// What `dorsal ARGV` prints on standard output (it must succeed).
fn dorsal_stdout(argv: &[&str]) -> String {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_dorsal"))
        .args(argv)
        .output()
        .expect("the binary runs");
    assert!(
        out.status.success(),
        "dorsal {}: {}",
        argv.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8")
}

#[test]
fn every_user_visible_string_has_its_glyphs() {
    let ctx = context();
    let strings = user_visible_strings(&ctx);
    assert!(strings.len() > 500, "the strings are found ({})", strings.len());
    let notation = strings.iter().map(|(_, t)| t.as_str()).collect::<String>();
    for needed in ['ṙ', 'δ', '′', '\u{0307}', '²', '·', '—'] {
        assert!(
            notation.contains(needed),
            "the strings include the notation's {needed:?}"
        );
    }
    let mut missing: Vec<String> = strings
        .iter()
        .filter_map(|(source, text)| {
            let m = dorsal::ui::fonts::missing_glyphs(&ctx, text);
            (!m.is_empty()).then(|| format!("{source}: {text:?} lacks {m:?}"))
        })
        .collect();
    missing.dedup();
    assert!(
        missing.is_empty(),
        "glyphs missing from the lab's font:\n{}",
        missing.join("\n")
    );
}

#[test]
fn the_fonts_check_finds_a_missing_glyph() {
    let ctx = context();
    assert_eq!(
        dorsal::ui::fonts::missing_glyphs(&ctx, "Yṙ = Nv̇, δr = 10°"),
        Vec::<char>::new()
    );
    assert_eq!(dorsal::ui::fonts::missing_glyphs(&ctx, "船 (ship) ☃"), vec!['船']);
}

/// Whether `t` shows a negative zero ("-0.000 deg", "−0").
fn negative_zero(t: &str) -> bool {
    let chars: Vec<char> = t.chars().collect();
    (0..chars.len()).any(|i| {
        let minus = chars[i] == '-' || chars[i] == '−';
        let starts_number = i == 0 || !chars[i - 1].is_alphanumeric();
        let zeros = chars[i + 1..].iter().take_while(|c| **c == '0' || **c == '.').count();
        let ends = chars.get(i + 1 + zeros).is_none_or(|c| !c.is_ascii_digit());
        minus && starts_number && zeros > 0 && chars[i + 1] == '0' && ends
    })
}

/// Whether `t` shows `NaN` or `inf` as a word.
fn undefined_number(t: &str) -> bool {
    t.split(|c: char| !c.is_alphanumeric())
        .any(|w| w == "NaN" || w == "inf")
}

#[test]
fn the_command_lines_text_for_a_straight_run_shows_no_nan_inf_or_negative_zero() {
    // A 0° "turn" goes straight: no radius (U/r is infinite), a drift of zero give or take integrator noise.
    for argv in [
        &["turn", "--rudder", "0"][..],
        &["turn", "--rudder", "0", "--dof", "6"],
        &["stability"],
    ] {
        for line in dorsal_stdout(argv).lines() {
            assert!(!negative_zero(line), "dorsal {}: {line:?}", argv.join(" "));
            assert!(!undefined_number(line), "dorsal {}: {line:?}", argv.join(" "));
        }
    }
}

#[test]
fn the_lab_at_rest_shows_no_nan_inf_or_negative_zero() {
    // The default free run: 0° rudder, the fin folded; the predicted yaw rates with and without the fin are both
    // zero, the drift is zero give or take integrator noise, and the speed is steady to 1e-13.
    let vehicle = Vehicle::default_remus();
    let settings = ViewerSettings::from_vehicle(&vehicle, 0.0);
    assert!(!settings.dorsal_deployed, "the default lab's fin is folded");
    let mut lab = Lab::new(vehicle, "remus100-trakht2019".into(), settings).unwrap();
    lab.session.advance(20.0).unwrap();
    lab.refresh_metrics();
    let ctx = context();
    let texts = shown(&ctx, &mut lab, true);
    assert!(texts.len() > 50, "the lab's text is seen ({})", texts.len());
    for t in &texts {
        let lower = t.to_lowercase();
        assert!(
            !lower.contains("nan") && !lower.contains("inf"),
            "the lab at rest shows {t:?}"
        );
        assert!(!negative_zero(t), "the lab at rest shows a negative zero: {t:?}");
        // An axis label of the speed plot at integrator noise would run to 13 digits.
        let longest = t
            .split(|c: char| !(c.is_ascii_digit() || c == '.'))
            .map(|n| n.chars().filter(char::is_ascii_digit).count())
            .max()
            .unwrap_or(0);
        assert!(longest <= 8, "a number with more digits than it means: {t:?}");
    }
    assert!(texts.iter().any(|t| t == "—"), "the undefined change reads —");
    assert!(
        negative_zero("-0.000 deg") && negative_zero("drift −0.0") && !negative_zero("-0.001") && !negative_zero("x-0")
    );
}
