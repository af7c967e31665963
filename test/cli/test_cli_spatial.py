"""``loglo-ros scenario run|check|list`` with a scenario that swings (the 3D model, issue 20)."""

import csv
import json

from loglo_ros.cli import main
from loglo_ros.model.spatial_runner import SPATIAL_COLUMNS


def test_a_shipped_side_tip_story_runs_by_name_and_writes_its_files(tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["scenario", "run", "cross_slope_pick", "--out", str(out), "--rate", "20"]) == 0
    printed = capsys.readouterr().out
    assert "(3D)" in printed and "right edge" in printed
    rows = list(csv.DictReader((out / "trajectory.csv").open()))
    assert list(rows[0]) == list(SPATIAL_COLUMNS)
    assert len(rows) == 12 * 20 + 1
    assert {r["mode"] for r in rows} >= {"rest", "right"}
    assert min(float(r["base_roll"]) for r in rows) < -0.1       # over the right: roll < 0
    assert all(float(r["base_pitch"]) == 0.0 for r in rows)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["tip_edges"] == ["right"] and summary["final_mode"] == "rest"
    events = json.loads((out / "events.json").read_text())
    assert [e["kind"] for e in events].count("tip_onset") >= 1
    assert (out / "spatial.png").stat().st_size > 10_000


def test_check_accepts_a_swinging_scenario_and_list_marks_the_3d_ones(capsys):
    assert main(["scenario", "check", "side_tip_swing"]) == 0
    assert main(["scenario", "list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "side_tip_swing (3D)" in lines and "paper_case1_horizontal" in lines


def test_a_swing_command_out_of_range_names_its_key(tmp_path, capsys):
    p = tmp_path / "s.yaml"
    p.write_text("duration: 1.0\nhydraulics: true\n"
                 "initial: {boom_angle_deg: 10.0, stick_angle_deg: -50.0}\n"
                 "commands: {swing: 1.5}\n")
    assert main(["scenario", "run", str(p), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "commands.swing" in err and "[-1, 1]" in err
