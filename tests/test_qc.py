"""Quality gates: import gates that refuse a wrong unit, rate or absurd value before any output,
physics gates read from the stage metadata, clear errors for bad files and sheets."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from aclmoments import runlog
from aclmoments.errors import InputError, NoContactError
from aclmoments.formats.bvh import BvhFormatError, parse_bvh, read_bvh
from aclmoments.formats.pose import PoseImportError, import_bvh, load_preset
from aclmoments.outputs import figures, qc, qc_physics
from aclmoments.workflow_config import ConfigError, load_cases

REPO = Path(__file__).resolve().parents[1]
SAMPLE = REPO / "data" / "raw" / "cmu_127_13" / "cmu_127_13_run_sidestep_left.bvh"
CMU_SCALE = 0.0254 / 0.45
CASE = {
    "case_id": "cmu_127_13",
    "metres_per_unit": CMU_SCALE,
    "frame_rate_hz": 120.0,
    "drop_first_frame": True,
    "height_m": 1.75,
    "ic_time_s": None,
}


def gated(text=None, **changes):
    """Import gates of the sample file (or ``text``) with the case fields changed."""
    case = {**CASE, **changes}
    motion = read_bvh(SAMPLE) if text is None else parse_bvh(text, source="sample.bvh")
    before = qc.check_bvh_values(case, motion, source="sample.bvh")
    track = import_bvh(
        motion,
        load_preset("cmu"),
        metres_per_unit=case["metres_per_unit"],
        up_axis="+y",
        frame_rate_hz=case["frame_rate_hz"],
        drop_first_frame=case["drop_first_frame"],
    )
    return qc.check_import(case, track, source="sample.bvh", before=before)


def by_gate(rows):
    return {r["gate"]: r for r in rows}


def test_sample_passes_every_import_gate():
    rows = by_gate(gated())
    assert {r["status"] for r in rows.values()} == {"pass"}
    assert rows["standing_height"]["value"] == pytest.approx(1.0, abs=0.05)
    assert rows["frame_rate"]["value"] == pytest.approx(1.0, abs=1e-4)


def test_sheet_rate_60_for_a_120_hz_file_is_refused():
    with pytest.raises(qc.ImportGateError) as err:
        gated(frame_rate_hz=60.0)
    text = str(err.value)
    assert text.startswith("case cmu_127_13: sample.bvh: gate frame_rate:")
    assert "60 Hz" in text and "120 Hz" in text


def test_inches_for_the_cmu_file_is_refused_with_the_likely_unit():
    with pytest.raises(qc.ImportGateError) as err:
        gated(metres_per_unit=0.0254)
    text = str(err.value)
    assert "gate standing_height" in text and "ratio 0.44" in text
    assert "CMU units" in text


def scaled_text(factor):
    """The sample file with every length (offsets, position channels) times ``factor``."""
    motion = read_bvh(SAMPLE)
    positions = {
        j.channel_start + k
        for j in motion.joints
        for k, ch in enumerate(j.channels)
        if ch.endswith("position")
    }
    out, in_motion = [], False
    for line in SAMPLE.read_text().splitlines():
        words = line.split()
        if words[:1] == ["OFFSET"]:
            line = (
                line.split("OFFSET")[0]
                + "OFFSET "
                + " ".join(f"{float(x) * factor:.6f}" for x in words[1:])
            )
        elif in_motion and words and not line.startswith("Frame"):
            line = " ".join(
                f"{float(x) * factor:.6f}" if k in positions else x for k, x in enumerate(words)
            )
        in_motion |= line.strip() == "MOTION"
        out.append(line)
    return "\n".join(out) + "\n"


def test_millimetre_file_with_the_cmu_scale_is_refused_as_millimetres():
    with pytest.raises(qc.ImportGateError) as err:
        gated(scaled_text(CMU_SCALE * 1000.0))
    text = str(err.value)
    assert "gate standing_height" in text and "millimetres" in text


def test_slightly_short_skeleton_warns():
    rows = by_gate(gated(height_m=1.75 * 1.2))
    assert rows["standing_height"]["status"] == "warn"


def with_frame(text, frame, value):
    lines = text.splitlines()
    first = next(i for i, line in enumerate(lines) if line.startswith("Frame Time")) + 1
    n = len(lines[first + frame].split())
    lines[first + frame] = " ".join([value] * n)
    return "\n".join(lines) + "\n", first + frame + 1


def test_frame_of_1e300_is_refused_naming_frame_line_and_channel():
    text, line = with_frame(SAMPLE.read_text(), 49, "1e300")
    with pytest.raises(qc.ImportGateError) as err:
        gated(text)
    message = str(err.value)
    assert f"line {line}, frame 49" in message
    assert "'Hips' Xposition" in message and "1000 m" in message


def test_large_rotation_values_are_refused():
    lines = SAMPLE.read_text().splitlines()
    first = next(i for i, line in enumerate(lines) if line.startswith("Frame Time")) + 1
    words = lines[first + 30].split()
    words[5] = "1e200"  # a rotation channel of the root
    lines[first + 30] = " ".join(words)
    with pytest.raises(qc.ImportGateError, match="frame 30.*rotation|rotation_channels"):
        gated("\n".join(lines) + "\n")


def test_a_jump_of_the_root_is_refused_as_a_speed():
    lines = SAMPLE.read_text().splitlines()
    first = next(i for i, line in enumerate(lines) if line.startswith("Frame Time")) + 1
    words = lines[first + 40].split()
    words[0] = str(float(words[0]) + 200.0)  # 11 m in one frame
    lines[first + 40] = " ".join(words)
    with pytest.raises(qc.ImportGateError, match="point_speed.*frame 40"):
        gated("\n".join(lines) + "\n")


def test_angular_velocity_bound_names_row_and_column():
    data = pd.DataFrame(
        {"time_s": np.arange(5) / 100.0, "pelvis_x_m": 0.0, "right_knee_flexion_rad": 0.0}
    )
    data.loc[3, "right_knee_flexion_rad"] = 2.0  # 200 rad/s
    rows = by_gate(qc.track_bound_gates("c", data, 0.01))
    row = rows["angular_velocity_bound"]
    assert row["status"] == "fail" and "right_knee_flexion_rad" in row["message"]
    assert "row 3" in row["message"]


@pytest.mark.parametrize("column", ["ic_time_s", "contact_end_s", "window_end_s"])
def test_sheet_times_beyond_the_track_are_refused(column):
    with pytest.raises(qc.ImportGateError, match=f"{column}_inside_track"):
        gated(**{column: 9.5})


def test_sheet_time_inside_the_track_passes():
    assert by_gate(gated(ic_time_s=0.36))["ic_time_s_inside_track"]["status"] == "pass"


# --------------------------------------------------------------------------------------------
# Physics gates
# --------------------------------------------------------------------------------------------


def grf_table(peak_bw=2.5):
    n = 100
    contact = np.zeros(n, bool)
    contact[40:60] = True
    bw = np.where(contact, peak_bw, 0.0)
    return pd.DataFrame(
        {
            "time_s": np.arange(n) / 1000.0,
            "left_contact": False,
            "right_contact": contact,
            "grf_x_BW": 0.0,
            "grf_y_BW": 0.0,
            "grf_z_BW": bw,
        }
    )


DIAGNOSTICS = {
    "ic_time_s": 0.04,
    "ic_source": "detected",
    "flight_samples": 80,
    "flight_core_mean_com_acc_z_m_s2": -9.57,
    "flight_rms_force_BW": 0.56,
    "cop_bound_active_samples": 0,
    "cop_fallback_samples": 0,
    "negative_vertical_in_contact_samples": 0,
}
RESIDUALS = {
    "contact_samples": 20,
    "residual_f_peak_N": 1e-12,
    "force_threshold_N": 90.0,
    "residual_m_rms_Nm": 10.0,
    "moment_threshold_Nm": 15.0,
}
TRACKING = [{"coordinate": "right_knee_flexion", "rms_contact_deg": 0.15, "rms_run_deg": 0.2}]


def physics(diagnostics=DIAGNOSTICS, grf=None, residuals=RESIDUALS, tracking=TRACKING):
    rows = qc_physics.physics_gates(
        "c",
        grf_table() if grf is None else grf,
        {"diagnostics": diagnostics},
        {"residuals": residuals},
        {"tracking_rms": tracking},
    )
    return by_gate(rows)


def test_sample_like_physics_passes():
    rows = physics()
    assert rows["flight_com_acceleration"]["status"] == "pass"
    assert {r["status"] for g, r in rows.items() if g != "friction_clipping"} == {"pass"}
    assert rows["friction_clipping"]["status"] == "not available"


@pytest.mark.parametrize(
    "acc, status",
    [(-9.57, "pass"), (-3.78, "warn"), (-2.16, "fail"), (-1.8, "fail"), (-20.0, "fail")],
)
def test_flight_com_acceleration_against_g(acc, status):
    rows = physics({**DIAGNOSTICS, "flight_core_mean_com_acc_z_m_s2": acc})
    assert rows["flight_com_acceleration"]["status"] == status


def test_flight_gate_uses_the_whole_flight_when_the_core_is_missing():
    diag = {k: v for k, v in DIAGNOSTICS.items() if k != "flight_core_mean_com_acc_z_m_s2"}
    rows = physics({**diag, "flight_mean_com_acc_z_m_s2": -2.2})
    assert rows["flight_com_acceleration"]["status"] == "fail"
    assert "frame rate" in rows["flight_com_acceleration"]["message"]


def test_missing_keys_are_not_available_never_errors():
    rows = physics({}, residuals=None, tracking=None)
    for gate in (
        "initial_contact",
        "flight_com_acceleration",
        "flight_force_rms",
        "root_residual_force",
        "tracking_rms",
        "cop_bound_or_fallback",
    ):
        assert rows[gate]["status"] == "not available", gate


def test_no_initial_contact_fails_with_advice():
    rows = physics({**DIAGNOSTICS, "ic_time_s": None, "ic_source": "none"})
    assert rows["initial_contact"]["status"] == "fail"
    assert "ic_time_s" in rows["initial_contact"]["message"]


def test_peak_grf_beyond_10_bw_fails():
    assert physics(grf=grf_table(11.0))["peak_grf"]["status"] == "fail"
    assert physics(grf=grf_table(8.0))["peak_grf"]["status"] == "warn"


def test_a_stance_loaded_at_the_record_end_warns_unless_the_body_is_at_rest():
    # The fit's last force is its extrapolation: a record that ends with the right foot
    # carrying 2 BW warns; one that ends standing (1 BW), or in flight, passes.
    def ending(last_bw):
        table = grf_table()
        table.loc[40:, "right_contact"] = True
        table.loc[40:, "grf_z_BW"] = last_bw
        return table

    gate = "stance_at_record_end"
    loaded = physics(grf=ending(2.0))[gate]
    assert loaded["status"] == "warn" and loaded["value"] == pytest.approx(1.0)
    assert "not at rest" in loaded["message"]
    assert physics(grf=ending(1.0))[gate]["status"] == "pass"
    assert physics()[gate]["status"] == "pass"  # ends in flight


def test_absurd_residual_moment_fails():
    rows = physics(residuals={**RESIDUALS, "residual_m_rms_Nm": 219034.0})
    assert rows["root_residual_moment"]["status"] == "fail"
    rows = physics(residuals={**RESIDUALS, "residual_m_rms_Nm": 124.0})
    assert rows["root_residual_moment"]["status"] == "warn"


def test_tracking_and_friction_gates():
    rows = physics(tracking=[{"coordinate": "right_knee_valgus", "rms_contact_deg": 7.0}])
    assert rows["tracking_rms"]["status"] == "fail"
    rows = physics({**DIAGNOSTICS, "friction_clipped_samples": 15})
    assert (
        rows["friction_clipping"]["status"] == "fail" and rows["friction_clipping"]["value"] == 0.75
    )


def test_gimbal_gate_warns_for_leg_joints_only():
    assert qc.gimbal_gate("c", {"right_knee": 3})["status"] == "warn"
    assert qc.gimbal_gate("c", {"left_shoulder": 3})["status"] == "pass"


def test_table_and_markdown():
    rows = list(physics({**DIAGNOSTICS, "flight_core_mean_com_acc_z_m_s2": -2.16}).values())
    table = qc.case_gates([qc.gate_row("c", "import", "frame_rate", "pass", 1.0)], rows)
    assert list(table.columns) == list(qc.COLUMNS)
    text = qc.markdown_table(table)
    assert "| c | FAIL | flight_com_acceleration |" in text
    assert qc.worst_status(table.to_dict("records")) == "fail"


# --------------------------------------------------------------------------------------------
# Clear errors
# --------------------------------------------------------------------------------------------


def test_empty_and_binary_files_are_reported_as_such(tmp_path):
    empty = tmp_path / "empty.bvh"
    empty.write_text("")
    with pytest.raises(BvhFormatError, match="empty"):
        read_bvh(empty)
    blank = tmp_path / "blank.bvh"
    blank.write_text("\n\n  \n")
    with pytest.raises(BvhFormatError, match="empty"):
        read_bvh(blank)
    binary = tmp_path / "binary.bvh"
    binary.write_bytes(bytes(range(256)) * 8)
    with pytest.raises(BvhFormatError, match="binary"):
        read_bvh(binary)
    other = tmp_path / "other.bvh"
    other.write_text("time,x\n0,1\n")
    with pytest.raises(BvhFormatError, match="line 1: a BVH file starts with HIERARCHY"):
        read_bvh(other)


def test_non_numeric_value_names_line_frame_and_value():
    text, line = with_frame(SAMPLE.read_text(), 10, "abc")
    with pytest.raises(BvhFormatError, match=f"line {line}: motion frame 10, value 1: 'abc'"):
        parse_bvh(text, "x.bvh")
    text, line = with_frame(SAMPLE.read_text(), 12, "nan")
    with pytest.raises(BvhFormatError, match=f"line {line}: motion frame 12, value 1"):
        parse_bvh(text, "x.bvh")


def test_input_errors_share_one_base():
    for kind in (BvhFormatError, PoseImportError, qc.ImportGateError, NoContactError):
        assert issubclass(kind, InputError)


def test_input_error_message_gets_the_case_id():
    err = BvhFormatError("x.bvh: line 3: bad")
    assert runlog.input_error_message(err, "c1") == "case c1: x.bvh: line 3: bad"
    assert runlog.input_error_message(ValueError("case c1: ok"), "c1") == "case c1: ok"


def test_script_input_error_is_one_line_without_traceback(tmp_path):
    script = tmp_path / "script.py"
    log = tmp_path / "job.log"
    script.write_text(
        "from aclmoments import runlog\n"
        "from aclmoments.formats.bvh import BvhFormatError\n"
        f"runlog.configure({str(log)!r}, case='c1')\n"
        "raise BvhFormatError('x.bvh: line 3: motion frame 0 has 2 values')\n"
    )
    proc = subprocess.run([sys.executable, str(script)], capture_output=True, text=True)
    assert proc.returncode == 1
    assert "Traceback" not in proc.stderr
    assert "case c1: x.bvh: line 3: motion frame 0 has 2 values" in log.read_text()
    assert len(log.read_text().strip().splitlines()) == 1


def write_sheet(tmp_path, text):
    sheet = tmp_path / "cases.tsv"
    sheet.write_text(text)
    return sheet


SCHEMA = REPO / "workflow" / "schemas" / "cases.schema.yaml"


@pytest.mark.parametrize("text", ["", "# comment\n\n# another\n", "\n\n"])
def test_empty_or_comment_only_sheet_is_a_clean_config_error(tmp_path, text):
    with pytest.raises(ConfigError, match="the cases sheet has no header and no rows"):
        load_cases(write_sheet(tmp_path, text), SCHEMA)


def test_header_only_sheet_is_a_clean_config_error(tmp_path):
    with pytest.raises(ConfigError, match="the cases sheet has no rows"):
        load_cases(write_sheet(tmp_path, "case_id\tpose_file\n# c\n"), SCHEMA)


def test_long_case_id_is_refused(tmp_path):
    (tmp_path / "p.bvh").write_text(SAMPLE.read_text())
    header = (
        "case_id\tpose_file\tformat\tskeleton_preset\tbody_mass_kg\theight_m\tsex\tinjured_side"
    )
    row = "\tp.bvh\tbvh\tcmu\t70\t1.75\tmale\tright"
    sheet = write_sheet(tmp_path, f"{header}\n{'a' * 300}{row}\n")
    with pytest.raises(ConfigError, match="300 characters, at most 64"):
        load_cases(sheet, SCHEMA, base_dir=tmp_path)
    sheet = write_sheet(tmp_path, f"{header}\n{'a' * 64}{row}\n")
    assert len(load_cases(sheet, SCHEMA, base_dir=tmp_path)) == 1


# --------------------------------------------------------------------------------------------
# Figures
# --------------------------------------------------------------------------------------------


def test_mark_failed_gates_puts_a_banner():
    import matplotlib.pyplot as plt

    fig, _ = plt.subplots()
    assert figures.mark_failed_gates(fig, []) is fig and not fig.texts
    figures.mark_failed_gates(fig, ["flight_com_acceleration"])
    assert any("QC FAILED: flight_com_acceleration" in t.get_text() for t in fig.texts)
    plt.close(fig)


def test_overview_without_initial_contact_draws():
    import matplotlib.pyplot as plt

    from aclmoments import conventions as cv

    t = np.arange(10) / 100.0
    kin = pd.DataFrame({"time_s": t, **{f"{c}_rad": 0.0 for c, _ in cv.JOINT_HINGES["right_knee"]}})
    grf = pd.DataFrame({"time_s": t, "grf_vertical_N": 0.0, "grf_ap_N": 0.0, "grf_ml_N": 0.0})
    moments = {f"{c}_Nm": 0.0 for j in ("knee", "ankle") for c, _ in cv.JOINT_HINGES[f"right_{j}"]}
    sim = pd.DataFrame({"time_s": t, **moments})
    fig = figures.plot_overview(kin, grf, sim, sim, ic_time_s=None, side="right", case_id="c")
    assert "no initial contact" in fig.axes[-1].get_xlabel()
    plt.close(fig)


def test_csv_rate_against_the_sheet(tmp_path):
    from aclmoments.formats.pose import coordinate_columns, read_angle_csv

    table = pd.DataFrame({"time_s": np.arange(20) / 100.0})
    for col in coordinate_columns():
        table[col] = 0.0
    table["pelvis_z_m"] = 0.9
    path = tmp_path / "angles.csv"
    table.to_csv(path, index=False)
    case = {"case_id": "c", "height_m": 1.8, "frame_rate_hz": 50.0}
    track = read_angle_csv(path, frame_rate_hz=50.0)
    with pytest.raises(qc.ImportGateError, match="gate frame_rate"):
        qc.check_import(case, track, source=str(path))
    track = read_angle_csv(path, frame_rate_hz=100.0)
    rows = by_gate(qc.check_import({**case, "frame_rate_hz": 100.0}, track, source=str(path)))
    assert rows["frame_rate"]["status"] == "pass"
    assert rows["standing_height"]["status"] == "not available"


def test_ic_time_beyond_the_track_is_refused_with_the_sheet(tmp_path):
    (tmp_path / "p.bvh").write_text(SAMPLE.read_text())
    header = "case_id\tpose_file\tformat\tskeleton_preset\tmetres_per_unit\tframe_rate_hz"
    header += "\tdrop_first_frame\tbody_mass_kg\theight_m\tsex\tinjured_side\tic_time_s"
    row = "c1\tp.bvh\tbvh\tcmu\t0.0564444\t120\ttrue\t70\t1.75\tmale\tright\t"
    with pytest.raises(ConfigError, match=r"case 'c1', column 'ic_time_s': 9.5 s lies outside"):
        load_cases(write_sheet(tmp_path, f"{header}\n{row}9.5\n"), SCHEMA, base_dir=tmp_path)
    cases = load_cases(write_sheet(tmp_path, f"{header}\n{row}0.36\n"), SCHEMA, base_dir=tmp_path)
    assert cases.loc["c1", "ic_time_s"] == 0.36


def test_the_cop_bound_gate_warns_on_noisy_dynamics_but_never_fails():
    # 20 contact samples in grf_table(): 12 and 20 of them moved into the sole.
    assert (
        physics({**DIAGNOSTICS, "cop_bound_active_samples": 8})["cop_bound_or_fallback"]["status"]
        == "pass"
    )
    for moved in (12, 20):
        row = physics({**DIAGNOSTICS, "cop_bound_active_samples": moved})["cop_bound_or_fallback"]
        assert row["status"] == "warn", row


def test_case_table_of_the_qc_rule():
    """A pose file without import gates gets a 'not available' row; a failed gate stops the
    run with qc.strict only."""
    metas = ({"diagnostics": {**DIAGNOSTICS, "flight_core_mean_com_acc_z_m_s2": -2.16}},
             {"residuals": RESIDUALS}, {"tracking_rms": TRACKING})  # fmt: skip
    table = qc_physics.case_table("c", {}, grf_table(), *metas)
    assert list(table.columns) == list(qc.COLUMNS)
    first = table.iloc[0]
    assert (first["gate"], first["status"]) == ("import_gates", "not available")
    assert "fail" in set(table["status"])
    gates = [qc.gate_row("c", "import", "frame_rate", "pass", 1.0)]
    table = qc_physics.case_table("c", {"quality": {"gates": gates}}, grf_table(), *metas)
    assert table.iloc[0]["gate"] == "frame_rate"
    with pytest.raises(qc.QcGateFailed, match="flight_com_acceleration"):
        qc_physics.case_table("c", {}, grf_table(), *metas, strict=True)
