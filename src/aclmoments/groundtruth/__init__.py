"""Ground-truth cases whose loads are known, to measure how accurate the estimated moments are.

Real injury video has no ground truth. A ground-truth case here is a designed landing or cut of
a 16-segment body on which only gravity and the contacts of the feet act (the injured foot's,
and in designs with a second contact the other foot's, the load split between them designed);
its motion is solved so that Newton's laws hold exactly, and its loads are derived from it.
The analysis never sees the truth body: pose files are made from the truth at lab or video
quality, with a skeleton and pose errors of a real capture.

Modules, in the order of the data flow:

* :mod:`.design`: the designs (``data/groundtruth_designs.yaml``);
* :mod:`.profiles`: the smooth time functions designs are made of;
* :mod:`.body`: the truth body, which differs from de Leva's tables;
* :mod:`.feet`: the feet's soles, pitch, nominal COP and designed paths;
* :mod:`.stance`: each foot's designed GRF and the COM path it implies;
* :mod:`.motion`: the designed targets of the motion (COM, feet) and the solved motion;
* :mod:`.solver`: the constraint equations and their integration;
* :mod:`.plate`: each foot's contact wrench, COP, free moment and the joint moments they imply;
* :mod:`.truth`: a solved case, its table, Table 1 summary and realism checks;
* :mod:`.degrade`: pose files of a quality (correlated pose error, skeleton, timing);
* :mod:`.write` and :mod:`.generate`: the files and the configured cases.
"""
