"""Snakemake script of rule tables: the tables across cases (Parquet, CSV and Markdown)."""

from pathlib import Path

from aclmoments import bodymodel, io, runlog, tables
from aclmoments.opensim_io import body_mass_kg

sm = snakemake  # noqa: F821
runlog.configure(sm.log[0])
inp, code = sm.input, sm.params.code
truths = {path: io.read_meta(path)["summary"] for path in inp.truth}
summary, quality, residuals, inertia, tracking, sim_vs_id = ([] for _ in range(6))
for k, case in enumerate(sm.params.cases):
    # The sheet's body mass, or an OpenSim case's model mass when the sheet leaves it empty.
    mass = body_mass_kg(case["body_mass_kg"], io.read_meta(inp.pose[k])["quality"])
    case = {**case, "body_mass_kg": mass}
    kin, _ = io.read_table(inp.kinematics[k])
    grf, grf_meta = io.read_table(inp.grf[k])
    diagnostics = grf_meta["diagnostics"]
    truth = truths[case["truth_file"]] if case["truth_file"] else None
    summary.append(
        tables.kinematics_summary_row(
            case, kin, grf, diagnostics, truth, ic_peak_window_s=sm.params.ic_peak_window_s
        )
    )
    quality.append(tables.grf_quality_row(case, diagnostics))
    ne_meta = io.read_meta(inp.newton_euler[k])
    agreement = {f"engines_{key}": v for key, v in ne_meta["engine_agreement"].items()}
    residuals.append({"case_id": case["case_id"], **ne_meta["residuals"], **agreement})
    anthro_meta = io.read_meta(inp.anthropometry[k])
    table = bodymodel.inertia_comparison(
        bodymodel.geometry_from_json(anthro_meta["geometry"]),
        mass,
        case["height_m"],
        case["sex"],
    )
    table.insert(0, "case_id", case["case_id"])
    inertia += table.to_dict("records")
    tracking += map(tables.with_paper_tracking_rms, io.read_meta(inp.simulation[k])["tracking_rms"])
    sim_vs_id += io.read_table(inp.sim_vs_id[k])[0].to_dict("records")
for name, rows in (
    ("kinematics_summary", summary),
    ("grf_quality", quality),
    ("residuals", residuals),
    ("inertia_comparison", inertia),
    ("tracking_rms", tracking),
    ("sim_vs_id", sim_vs_id),
):
    stem = Path(sm.output[name]).with_suffix("")
    io.write_table_set(rows, stem, stage=name, caption=tables.CAPTIONS[name], code=code)
