"""The development figures of docs/video.md: segment() on the development sequences (robot-sim
participants r1-r3, sequence seed 1; the bench's reported split is r4-r6 and seed 2), cuts with
and without steadying the light, and each span's label with and without the logged action model.

    python docs/dev-splits/video_dev.py [N]        # N sequences (default 40), about 15 min on 2 cores
"""

import json
import sys
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from cbr.case import Demonstration
from cbr.evaluation.spans import span_scores
from cbr.library import read_trajectory
from cbr.memory import CaseMemory
from cbr.video import segment
import cbr.video.motion as motion


def film(job):
    from cbr.datasets.episodes import sequence_episode

    i, folder = job
    return str(sequence_episode(1, i, (1, 2, 3), 2026).write(Path(folder) / f"sequence-1-{i}.avi"))


def main(n: int) -> None:
    memory = CaseMemory.open("cases/robot-sim", show_progress=False)
    with tempfile.TemporaryDirectory() as folder:
        with ProcessPoolExecutor(2) as pool:
            videos = list(pool.map(film, [(i, folder) for i in range(n)]))
        truths = [[(t["start"], t["end"], t["label"]) for t in json.loads(Path(v).with_suffix(".json").read_text())["spans"]]
                  for v in videos]
        plain, steadied = motion.steady, []
        motion.steady = lambda small: small
        unsteady = [[(s.start, s.end) for s in segment(v).spans] for v in videos]
        motion.steady = plain
        logged, images = [], []
        for v, truth in zip(videos, truths):
            seg = segment(v, trajectory=read_trajectory(Path(v).with_suffix(".trajectory.csv")))
            for rows, out in ((True, logged), (False, images)):
                labels = []
                for s in seg.spans:
                    r = memory.retrieve(Demonstration(s.initial_image, s.final_image,
                                                      trajectory=s.trajectory if rows else None), k=1)
                    labels.append((s.start, s.end, None if r.abstained else r.label))
                out.append((labels, truth))
            steadied.append([(s.start, s.end) for s in seg.spans])
    a, b = span_scores(logged, 5), span_scores(images, 5)
    same = sum(x == y for x, y in zip(steadied, unsteady))
    print(f"{n} development sequences, {a['true']} spans: F1 {a['f1']:.3f} within 5 frames; cuts the same "
          f"with and without steadying the light in {same} of {n}; labels with the logged action model "
          f"{a['label_accuracy']:.1%}, from the images alone {b['label_accuracy']:.1%}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 40)
