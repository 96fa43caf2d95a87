"""Solve ground-truth designs and pickle them: ``python solve_truths.py OUT_DIR NAME ...``.

The background job of the ``solved_truths`` fixture (conftest.py): each named design of the
design file (SOLVED_DESIGNS), configured as ``config/config.yaml``'s ``groundtruth`` section
configures it, solved by :func:`aclmoments.groundtruth.truth.make_truth` and written to
``OUT_DIR/NAME.pkl`` (written to a temporary name first, so a file that exists is whole)."""

import os
import pickle
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
#: The designs with a second contact, a stick landing or a pitched foot
#: (tests/test_groundtruth_contacts.py): what the ``solved_truths`` fixture solves.
SOLVED_DESIGNS = (
    "stick_landing",
    "bilateral_drop",
    "other_foot_midstance",
    "heel_strike_cut",
    "forefoot_landing",
)


def main(out_dir: str, names: list[str]) -> None:
    import yaml

    from aclmoments.groundtruth.design import load_designs
    from aclmoments.groundtruth.generate import configured_design
    from aclmoments.groundtruth.truth import make_truth

    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())["groundtruth"]
    designs = load_designs()
    for name in names:
        truth = make_truth(configured_design(designs[name], config))
        path = Path(out_dir) / f"{name}.pkl"
        tmp = path.with_suffix(".tmp")
        tmp.write_bytes(pickle.dumps(truth))
        os.replace(tmp, path)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
