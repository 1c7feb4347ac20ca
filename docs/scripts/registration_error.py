"""How well each camera fit of cbr/strategies/registration.py recovers the camera between S_i and S_f
(docs/camera.md, "Registration beyond translation"): every demonstration of the given groups is
seen through the camera model (cbr/evaluation/camera.py, `pose` and the other default kinds),
whose true poses give the true transform between the two states; each fit is run as change-flow
runs it (working size, colour line first; the flow fit for one pass, without
`register_similarity`'s second pass on the residual) and its error is the largest displacement, in camera
pixels, at 48 points over the image.

    python docs/scripts/registration_error.py cases/robot-sim --groups r1 r2 r3 --seed 7
"""

from __future__ import annotations

import argparse
import pathlib

import cv2
import numpy as np
import yaml

from cbr.case import to_grey, to_working_size
from cbr.evaluation.camera import Camera
from cbr.strategies.fractal import register_translation
from cbr.strategies.registration import apply_lines, colour_lines, direct_similarity, flow_similarity

FITS = {"flow": flow_similarity, "direct": direct_similarity}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("library")
    ap.add_argument("--groups", nargs="+", required=True)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--working-size", type=int, nargs=2, default=[300, 180])
    args = ap.parse_args()
    root = pathlib.Path(args.library)
    cases = [c for c in yaml.safe_load(open(root / "cases.yaml"))["cases"] if c.get("group") in args.groups]
    camera, size = Camera(seed=args.seed), tuple(args.working_size)
    errors: dict[str, list[float]] = {k: [] for k in FITS}
    for case in cases:
        images = [cv2.imread(str(root / case[k])) for k in ("initial", "final")]
        h, w = images[0].shape[:2]

        def pose(state: int) -> np.ndarray:
            p = camera.draw(case["id"], state)["pose"]
            m = cv2.getRotationMatrix2D((w / 2, h / 2), p["angle"], p["scale"])
            m[:, 2] += p["shift"]
            return np.vstack([m, [0, 0, 1]])

        truth = pose(1) @ np.linalg.inv(pose(0))
        a, b = (to_working_size(camera.apply(img, case["id"], k), size).astype(np.float32)
                for k, img in enumerate(images))
        shaken = np.ascontiguousarray(register_translation(a.transpose(2, 0, 1), b.transpose(2, 0, 1)).transpose(1, 2, 0))
        b = apply_lines(b, colour_lines(shaken, a))
        pixel = (w / size[0], h / size[1])
        gx, gy = np.meshgrid(np.linspace(10, w - 10, 8), np.linspace(10, h - 10, 6))
        points = np.stack([gx.ravel(), gy.ravel(), np.ones(gx.size)])
        to_camera = np.diag([pixel[0], pixel[1], 1.0])
        for name, fit in FITS.items():
            model = fit(to_grey(a.clip(0, 255).astype(np.uint8)), to_grey(b.clip(0, 255).astype(np.uint8)), pixel)
            if model is None:
                errors[name].append(np.inf)
                continue
            native = to_camera @ np.vstack([model, [0, 0, 1]]) @ np.linalg.inv(to_camera)
            errors[name].append(float(np.hypot(*((native - truth)[:2] @ points)).max()))
    print(f"{len(cases)} demonstrations of {args.library} ({' '.join(args.groups)}), camera seed {args.seed}")
    print("| fit | refused | within 1 px | within 2 px | median error of the fits (px) |")
    print("|---|---|---|---|---|")
    for name, e in errors.items():
        e = np.array(e)
        fitted = e[np.isfinite(e)]
        print(f"| {name} | {int((~np.isfinite(e)).sum())} | {int((e <= 1).sum())} | {int((e <= 2).sum())} "
              f"| {np.median(fitted) if len(fitted) else float('nan'):.2f} |")


if __name__ == "__main__":
    main()
