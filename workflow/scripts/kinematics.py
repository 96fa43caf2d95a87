"""Snakemake script of rule kinematics: the pose file (BVH, CSV, or an OpenSim model and its
motion) -> pose.parquet (the track as read, in model coordinates) -> kinematics.parquet
(smoothed and differentiated on the analysis grid)."""

from aclmoments import runlog
from aclmoments.pipeline import importing, settings
from aclmoments.pipeline.tables import write

sm = snakemake  # noqa: F821
log = runlog.configure(sm.log[0])
case, code = sm.params.case, sm.params.code
log.info("case %s: importing %s (%s)", case["case_id"], sm.input.pose, case["format"])
# The files come from the rule's inputs; the sheet's columns from its parameters.
files = {"pose_file": sm.input.pose}
if case["format"] == "opensim":
    files["model_file"] = sm.input.opensim[0]
pose = importing.import_pose(case, files, settings.ImportSettings.from_params(sm.params))
write(pose, sm.output.pose, case_id=case["case_id"], code=code)
log.info("case %s: %d frames imported", case["case_id"], len(pose.data))
kin = importing.kinematics(pose, case, settings.KinematicsSettings.from_params(sm.params))
write(kin, sm.output.kinematics, case_id=case["case_id"], code=code)
