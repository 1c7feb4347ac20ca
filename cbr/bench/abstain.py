"""``vcbr bench --abstain``: how often the memory abstains, on data nothing was chosen with.

- Held-out demonstrations: a library rendered with another seed (new participants' takes of
  the same skills, ``--abstain-participants`` of them); each is a target once. An abstention
  here is a false one.
- Images a tabletop memory should not label: a blank pair, random noise, a printed page, a
  smooth texture, and coloured discs on a plain ground (each pair two different images).

``abstain.alpha`` comes from the config as it is; nothing here is fitted. The calibration is
the library's own (cbr/novelty.py).
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import cv2
import numpy as np

from cbr.case import Demonstration
from cbr.config import Config
from cbr.datasets.tabletop import generate_library
from cbr.library import load_library
from cbr.memory import CaseMemory


def odd_images(seed: int = 7, size: tuple[int, int] = (480, 640)) -> dict[str, Demonstration]:
    """Targets unrelated to a tabletop demonstration, two different images each."""
    rng = np.random.default_rng(seed)
    h, w = size

    def page(r: np.random.Generator) -> np.ndarray:
        img = np.full((h, w, 3), 250, np.uint8)
        words = ["case", "memory", "skill", "robot", "feature", "index", "retrieval", "table"]
        for y in range(34, h - 10, 30):
            cv2.putText(img, " ".join(r.choice(words, 5)), (14, y), cv2.FONT_HERSHEY_SIMPLEX, 0.9,
                        (20, 20, 20), 2, cv2.LINE_AA)
        return img

    def texture(r: np.random.Generator) -> np.ndarray:
        small = r.integers(0, 256, (h // 16, w // 16, 3), dtype=np.uint8)
        return cv2.GaussianBlur(cv2.resize(small, (w, h), interpolation=cv2.INTER_CUBIC), (0, 0), 3)

    def discs(r: np.random.Generator) -> np.ndarray:
        img = np.full((h, w, 3), r.integers(0, 255, 3), np.uint8)
        for _ in range(12):
            centre = tuple(int(v) for v in r.integers(0, min(h, w), 2))
            cv2.circle(img, centre, int(r.integers(10, 80)), tuple(int(v) for v in r.integers(0, 255, 3)), -1)
        return img

    blank = np.full((h, w, 3), 128, np.uint8)
    return {"blank": Demonstration(blank, blank.copy()),
            "noise": Demonstration(rng.integers(0, 256, (h, w, 3), dtype=np.uint8),
                                   rng.integers(0, 256, (h, w, 3), dtype=np.uint8)),
            "printed page": Demonstration(page(rng), page(rng)),
            "smooth texture": Demonstration(texture(rng), texture(rng)),
            "discs on a plain ground": Demonstration(discs(rng), discs(rng))}


def run_abstain_report(library: str | Path, config: str | Path | None = None, seed: int = 4242,
                       participants: int = 2, markdown: bool = False) -> int:
    cfg = Config.load(config) if config else Config.default()
    if cfg.abstain is None:
        print(f"{cfg.source}: no 'abstain' section; nothing to measure")
        return 2
    memory = CaseMemory.open(library, config=cfg)
    memory.prepare_all()
    with tempfile.TemporaryDirectory(prefix="vcbr-abstain-") as tmp:
        held = generate_library(Path(tmp) / "heldout", seed=seed, participants=participants,
                                show_progress=False)
        targets = load_library(held)[1]
        abstained, right = [], 0
        for case in targets:
            r = memory.retrieve(Demonstration(case.initial, case.final), k=1)
            if r.abstained:
                abstained.append(case.id)
            right += r.best.case.label == case.label
    rows = [(f"held-out demonstrations (seed {seed}, {len(targets)})",
             f"{len(abstained)} abstained ({100 * len(abstained) / max(1, len(targets)):.1f} %); "
             f"top-1 label right {right}")]
    for name, demo in odd_images().items():
        r = memory.retrieve(demo, k=1)
        rows.append((name, ("abstained: " + r.abstain_reason.removeprefix("too far from every case: "))
                     if r.abstained else f"NOT abstained: labelled {r.best.case.label} "
                     f"(novelty {', '.join(f'{k} {v:.3f}' for k, v in r.novelty.items())})"))
    print(f"{memory.name}: {len(memory)} cases, {cfg.source}, abstain alpha {cfg.abstain.alpha}")
    if markdown:
        print("| target | result |\n|---|---|")
        for k, v in rows:
            print(f"| {k} | {v} |")
    else:
        for k, v in rows:
            print(f"{k:<40} {v}")
    if abstained:
        print("abstained on: " + ", ".join(abstained))
    return 0
