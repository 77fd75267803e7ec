//! Every example runs in a short smoke mode: the README's main job writes its
//! pictures and OBJs, the reports run on small inputs into a scratch folder.

use std::path::PathBuf;
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("incise-smoke-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn run_example(name: &str, args: &[&str]) {
    let status = Command::new(env!("CARGO"))
        .args(["run", "--quiet", "--release", "--example", name, "--"])
        .args(args)
        .status()
        .expect("cargo runs");
    assert!(status.success(), "example {name} failed: {status}");
}

/// What an example printed, after checking that it succeeded.
fn example_output(name: &str, args: &[&str]) -> String {
    let output = Command::new(env!("CARGO"))
        .args(["run", "--quiet", "--release", "--example", name, "--"])
        .args(args)
        .output()
        .expect("cargo runs");
    assert!(
        output.status.success(),
        "example {name} failed: {}",
        output.status
    );
    String::from_utf8_lossy(&output.stdout).into_owned()
}

#[test]
fn the_quickstart_writes_pictures_and_objs() {
    let out = scratch("quickstart");
    run_example(
        "quickstart",
        &["--steps", "3", "--out", out.to_str().unwrap()],
    );
    for file in ["rest.png", "deformed.png", "rest.obj", "deformed.obj"] {
        let bytes = std::fs::read(out.join(file)).unwrap_or_default();
        assert!(bytes.len() > 1000, "{file}: {} bytes", bytes.len());
        if file.ends_with(".png") {
            assert_eq!(&bytes[1..4], b"PNG", "{file}");
        }
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_speed_against_error_report_runs_in_smoke_mode() {
    let out = scratch("speed");
    run_example(
        "speed_vs_error",
        &["--quick", "--out", out.to_str().unwrap()],
    );
    let report = std::fs::read_to_string(out.join("speed-vs-error.md")).unwrap();
    assert!(report.contains("| direct |"), "{report}");
    assert!(report.contains("## Tolerance sweep"), "{report}");
    assert!(
        report.contains("| 1 | "),
        "the lagged-factor rows: {report}"
    );
    assert!(out.join("images").join("speed-vs-error.png").exists());
    assert!(out.join("images").join("tolerance-sweep.png").exists());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_thesis_tables_are_written_in_smoke_mode() {
    let out = scratch("thesis");
    run_example(
        "thesis_tables",
        &["--quick", "--out", out.to_str().unwrap()],
    );
    let report = std::fs::read_to_string(out.join("thesis-comparison.md")).unwrap();
    for section in [
        "## Table 5.1",
        "## Table 5.2",
        "## The curvature-point rule",
        "## §5.2",
        "## Table 5.3",
        "## Table 5.4",
        "## Figs. 5.16-5.19",
    ] {
        assert!(report.contains(section), "{section} missing: {report}");
    }
    for picture in [
        "thesis-punches.png",
        "thesis-kirigami.png",
        "thesis-pattern-1.png",
    ] {
        assert!(out.join("images").join(picture).exists(), "{picture}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn every_scenario_example_runs() {
    let out = scratch("scenarios");
    for name in [
        "single_cut",
        "partial_cut",
        "cross_cuts",
        "re_cut",
        "punch",
        "corner_cut_again",
        "kirigami",
        "folded_screen_cut",
    ] {
        run_example(name, &["--steps", "2", "--out", out.to_str().unwrap()]);
        assert!(out.join(format!("{name}-rest.png")).exists(), "{name}");
        assert!(out.join(format!("{name}-deformed.obj")).exists(), "{name}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_sphere_is_cut_through_the_camera() {
    let out = scratch("sphere");
    let printed = example_output(
        "sphere_screen_cut",
        &["--steps", "2", "--out", out.to_str().unwrap()],
    );
    assert!(printed.contains("2 pieces"), "{printed}");
    assert!(out.join("sphere_screen_cut-after.png").exists());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_sleeve_is_cut_off_across_its_seam() {
    let out = scratch("sleeve");
    let printed = example_output(
        "sleeve_blade",
        &["--steps", "2", "--out", out.to_str().unwrap()],
    );
    assert!(printed.contains("2 pieces"), "{printed}");
    assert!(out.join("sleeve_blade-after.png").exists());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_progressive_cut_separates_the_sheet_over_its_frames() {
    let out = scratch("progressive");
    let printed = example_output(
        "progressive_cut",
        &["--steps", "2", "--out", out.to_str().unwrap()],
    );
    assert!(printed.contains("2 pieces"), "{printed}");
    assert!(out.join("progressive_cut-half.png").exists());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_scalpel_drawn_through_the_camera_cuts_the_sheet_in_two() {
    let out = scratch("scalpel");
    let printed = example_output("scalpel", &["--steps", "2", "--out", out.to_str().unwrap()]);
    assert!(printed.contains("2 pieces"), "{printed}");
    assert!(out.join("scalpel-half.png").exists());
    assert!(out.join("scalpel-after.png").exists());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_notched_sheet_tears_in_two() {
    let out = scratch("tear");
    let printed = example_output("tear", &["--out", out.to_str().unwrap()]);
    assert!(printed.contains("2 pieces"), "{printed}");
    assert!(out.join("tear-deformed.png").exists());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_frame_budget_report_runs_in_smoke_mode() {
    let printed = example_output("frame_budget", &["--small"]);
    assert!(printed.contains("| a frame with a"), "{printed}");
    assert!(printed.contains("per vertex"), "{printed}");
}

#[test]
fn the_surface_speed_report_runs_in_smoke_mode() {
    let printed = example_output("surface_speed", &["--small", "--reps", "1"]);
    assert!(printed.contains("sphere / flat blade"), "{printed}");
    assert!(printed.contains("large / small"), "{printed}");
}

#[test]
fn the_refinement_pictures_are_written() {
    let out = scratch("refinement");
    run_example("refinement_pictures", &["--out", out.to_str().unwrap()]);
    for name in ["plain", "snapped", "refined"] {
        let bytes = std::fs::read(out.join(format!("refine-{name}.png"))).unwrap_or_default();
        assert!(bytes.len() > 1000 && &bytes[1..4] == b"PNG", "{name}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_cut_quality_table_prints() {
    let table = example_output("cut_quality", &["--quick"]);
    assert!(
        table.lines().filter(|l| l.starts_with("| 50x50")).count() >= 6,
        "{table}"
    );
}

#[test]
fn the_cut_phases_print_for_the_punch() {
    let text = example_output("cut_phases", &["--reps", "3"]);
    // The punch of docs/performance.md: 146 crossed triangles, the disc a piece of its own.
    assert!(text.contains("crossed triangles 146,"), "{text}");
    assert!(text.contains("pieces 2"), "{text}");
    assert!(text.contains("medians of 3 cuts, ms: total "), "{text}");
}

#[test]
fn the_first_step_ratios_print_for_both_ways_of_analysing() {
    let text = example_output("first_step", &["--rounds", "1"]);
    assert!(text.contains("1 rounds each (medians)"), "{text}");
    for row in ["beside (default)", "caller's thread"] {
        let line = text
            .lines()
            .find(|l| l.starts_with(row))
            .unwrap_or_else(|| panic!("no row {row}: {text}"));
        // Five positive figures, then how many of the one round passed 1.3x.
        let figures: Vec<f64> = line[row.len()..]
            .split_whitespace()
            .take(5)
            .map(|f| f.parse().unwrap())
            .collect();
        assert_eq!(figures.len(), 5, "{line}");
        assert!(figures.iter().all(|&f| f > 0.0 && f.is_finite()), "{line}");
        assert!(line.ends_with("of 1"), "{line}");
    }
}
