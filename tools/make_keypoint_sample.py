"""Write a truth design's motion as a 3-D keypoint CSV (the shipped video-like keypoint case).

    python tools/make_keypoint_sample.py DESIGN SET RATE_HZ OUT.csv [DRIFT_M FRAME_NOISE_M SEED]

Places the keypoints of keypoint set SET (e.g. halpe26) on the truth body of data/raw/DESIGN
(truth.parquet, truth_model.xml) and samples them at RATE_HZ
(:func:`aclmoments.groundtruth.keypoints.truth_keypoint_table`), with a Gauss-Markov drift of
DRIFT_M (correlation time 0.25 s) and white frame noise FRAME_NOISE_M per keypoint and axis,
seeded: the same arguments always give the same file. The shipped sample is

    python tools/make_keypoint_sample.py L1 halpe26 50 data/raw/L1/L1_halpe26.csv 0.015 0.008 0
"""

from __future__ import annotations

import sys

from aclmoments.formats.keypoints import load_keypoint_set
from aclmoments.groundtruth.keypoints import truth_keypoint_table


def main(argv: list[str]) -> int:
    if len(argv) not in (4, 7):
        print(__doc__)
        return 2
    design, name, rate, out = argv[:4]
    drift, noise, seed = (
        (float(argv[4]), float(argv[5]), int(argv[6])) if len(argv) == 7 else (0, 0, 0)
    )
    table = truth_keypoint_table(
        f"data/raw/{design}",
        load_keypoint_set(name),
        float(rate),
        drift_m=drift,
        frame_noise_m=noise,
        seed=seed,
    )
    with open(out, "w") as fh:
        fh.write(f"# {design} truth as {name} keypoints, {float(rate):g} Hz, metres, z up; ")
        fh.write(f"drift {drift:g} m, frame noise {noise:g} m, seed {seed} ")
        fh.write("(tools/make_keypoint_sample.py)\n")
        table.to_csv(fh, index=False, float_format="%.6f")
    print(f"{out}: {len(table)} frames, {(len(table.columns) - 1) // 4} keypoints")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
