"""The chain of one case as a library.

- :mod:`.settings`: what each stage reads of the validated config and the case's row (the
  rules' params), and the typed settings objects made from it;
- :mod:`.tables`: a stage's result, a table with the metadata it is written with;
- the stages, in chain order: :mod:`.importing` (pose import, kinematics), :mod:`.body` (body
  model, COM), :mod:`.loads` (estimated or measured loads), :mod:`.dynamics` (inverse dynamics,
  published moments and loads), :mod:`.simulate` (tracking simulation);
- :mod:`.case`: :func:`~aclmoments.pipeline.case.run_case`, the chain in memory.

This ``__init__`` imports nothing, so that a workflow script importing one stage module is
fingerprinted (:mod:`aclmoments.fingerprint`) with that stage's code only.
"""
