"""``vcbr bench --video``: keyframes and skill spans found in simulated recordings, measured
against the truth the simulator knows (docs/video.md).

1. **Keyframes.** Every complete demonstration of the reported participants of a robot-sim
   library (their first repetition of each skill and object kind, ``REPETITIONS``: filming is
   most of the cost, 7 s an episode on a free core) is filmed again as a whole episode (cbr/datasets/episodes.py: the same simulation as
   the library's photographs), written as a video and read back by ``find_keyframes``; the
   error is |found - true| frames for S_i and S_f.
2. **Accuracy.** The ensemble's top-1 accuracy on the library's leave-one-out
   (configs/protocols/robot-sim-loo.yaml), targets the reported participants' complete
   demonstrations: ``given`` with the library's photographs and action models, ``auto`` with
   the keyframes found in the videos and the action model the robot logged while filming (one
   row per frame) cut to them (a refused video counts as wrong), each target's own case left out.
3. **Segmentation.** Recordings of 2-4 skills on one scene (the arm leaving or waiting in view
   between them) are cut by ``segment``; each span is retrieved from the whole library with its
   rows of the logged action model. A span is right when both ends lie within ``TOLERANCE``
   frames of a true span's (F1), and labelled right when its retrieval answers the true skill
   (label accuracy, per true span); ``label_accuracy_images`` is the same without the action
   model (a recording with no robot log: only the images speak).

Splits: participants r1-r3 and sequence seed ``DEV_SEED`` are the development split (the only
data any keyframe or segmentation parameter was looked at on); the reported figures are
r4-r6 and sequence seed ``TEST_SEED``. Nothing is fitted here.
"""

from __future__ import annotations

import json
import os
import re
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from pathlib import Path
from typing import Any

import cv2
import numpy as np
from tqdm import tqdm

from cbr.case import Case, ImageSource
from cbr.errors import InputError, VCBRError
from cbr.evaluation.protocol import Protocol
from cbr.evaluation.runner import ENSEMBLE, evaluate_memory
from cbr.evaluation.spans import span_scores

LIBRARY = "cases/robot-sim"
LIBRARY_SEED = 2026
SPLITS = {"dev": ((1, 2, 3), 1), "test": ((4, 5, 6), 2)}     # participants, sequence seed
DEV_SEED, TEST_SEED = SPLITS["dev"][1], SPLITS["test"][1]
SEQUENCES = 10
REPETITIONS = (1,)                 # of each participant's skill and kind: filming is the cost
TOLERANCE = 5                      # frames (0.5 s at the episodes' 10 frames a second)
_ID = re.compile(r"^(push|rotate|stack|place-in-tray)/r(\d+)/(cube|bar|duck)-(\d+)$")


class VideoTargets:
    """Each target seen through its video: a Case with the keyframes found in its episode (the
    given images where the video was refused, counted wrong afterwards), everything else (the
    action model too) the case's, so that only the keyframes differ from ``given``. Used as a
    protocol's camera by the leave-one-out runner (cbr/evaluation/runner.py)."""

    tag = "video"
    suffix = "@video"

    def __init__(self, found: dict[str, tuple[np.ndarray, np.ndarray] | None]):
        self.found = found

    def demonstration(self, case: Case) -> Case:
        found = self.found.get(case.id)
        initial, final, traj = (ImageSource(found[0]), ImageSource(found[1]), found[2]) if found is not None \
            else (case.initial, case.final, case.trajectory)
        return Case(initial, final, list(case.objects), dict(case.object_features), dict(case.parameters),
                    traj, id=case.id + self.suffix, label=case.label, group=case.group,
                    metadata=dict(case.metadata))


def _film_case(job: tuple[str, str]) -> dict[str, Any]:
    """One library demonstration filmed, written, read back: truth, found keyframes or refusal."""
    from cbr.datasets.episodes import case_episode
    from cbr.video import find_keyframes

    case_id, folder = job
    skill, participant, kind, rep = _ID.match(case_id).groups()
    ep = case_episode(LIBRARY_SEED, int(participant), skill, kind, int(rep))
    path = ep.write(Path(folder) / (case_id.replace("/", "_") + ".avi"))
    out: dict[str, Any] = {"id": case_id, "initial": ep.initial, "final": ep.final, "frames": len(ep.frames)}
    try:
        k = find_keyframes(path, trajectory=ep.trajectory)
        out.update(found=(k.initial, k.final), images=(k.initial_image, k.final_image, k.trajectory))
    except VCBRError as exc:
        out["refused"] = str(exc)
    path.unlink()
    return out


def _film_sequence(job: tuple[int, int, tuple[int, ...], str]) -> dict[str, Any]:
    from cbr.datasets.episodes import sequence_episode
    from cbr.video import segment

    seed, index, participants, folder = job
    ep = sequence_episode(seed, index, participants, LIBRARY_SEED)
    path = ep.write(Path(folder) / f"sequence-{seed}-{index}.avi")
    out: dict[str, Any] = {"name": ep.name, "truth": ep.spans, "frames": len(ep.frames)}
    try:
        seg = segment(path, trajectory=ep.trajectory)
        out["spans"] = [(s.start, s.end, s.initial_image, s.final_image, s.trajectory) for s in seg.spans]
    except VCBRError as exc:
        out["spans"], out["refused"] = [], str(exc)
    path.unlink()
    return out


def _run(fn, jobs: list, workers: int, desc: str, show: bool) -> list:
    if workers <= 1:
        return [fn(j) for j in tqdm(jobs, desc=desc, unit="video", disable=not show)]
    with ProcessPoolExecutor(workers) as pool:
        return list(tqdm(pool.map(fn, jobs), total=len(jobs), desc=desc, unit="video", disable=not show))


def check_library(memory) -> None:
    """Refuse a library the simulator cannot film again: ids not robot-sim's, or images not
    those of the seed ``LIBRARY_SEED`` (the first case's S_i against its film's first frame)."""
    bad = next((c.id for c in memory.cases if not _ID.match(c.id)), None)
    if bad is not None or not memory.cases:
        raise InputError(f"bench --video: {memory.name} is not a robot-sim library (case {bad!r}); its "
                         "demonstrations cannot be filmed again (vcbr generate robot-sim makes one)")
    from cbr.datasets.episodes import case_episode

    case = memory.cases[0]
    skill, participant, kind, rep = _ID.match(case.id).groups()
    ep = case_episode(LIBRARY_SEED, int(participant), skill, kind, int(rep))
    given = cv2.resize(case.initial.image, (ep.frames[0].shape[1], ep.frames[0].shape[0])).astype(np.int16)
    if float(np.abs(ep.frames[0].astype(np.int16) - given).mean()) > 6.0:
        raise InputError(f"bench --video: {memory.name} was not generated with robot-sim seed {LIBRARY_SEED} "
                         f"(case {case.id} differs from its film); its episodes cannot be filmed again")


def measure(memory, split: str = "test", sequences: int = SEQUENCES, workers: int | None = None,
            show_progress: bool = True, max_targets: int | None = None) -> dict[str, Any]:
    """The figures of the module docstring for ``memory`` (a robot-sim library); with
    ``max_targets``, only the first that many targets are filmed (a quick look)."""
    if split not in SPLITS:
        raise InputError(f"bench --video: split must be one of {', '.join(SPLITS)}, not {split!r}")
    check_library(memory)
    participants, seq_seed = SPLITS[split]
    workers = workers or min(2, os.cpu_count() or 1)
    base = Protocol.load("robot-sim-loo")
    groups = [f"r{p}" for p in participants]
    protocol = replace(base, name=f"robot-sim-loo-{split}",
                       targets_where={**base.targets_where, "group": groups, "repetition": list(REPETITIONS)})
    targets = [memory.cases[t].id for t in protocol.target_indices(memory.cases)][:max_targets]
    if max_targets is not None:
        ids = targets + [t + VideoTargets.suffix for t in targets]       # the video copies too
        protocol = replace(protocol, targets_where={**protocol.targets_where, "id": ids})
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="vcbr-video-") as folder:
        films = _run(_film_case, [(c, folder) for c in targets], workers, "film demonstrations", show_progress)
        seqs = _run(_film_sequence, [(seq_seed, i, participants, folder) for i in range(sequences)],
                    workers, "film sequences", show_progress)
    filmed = time.perf_counter() - t0
    found = {f["id"]: f.get("images") for f in films}
    video = replace(protocol, name=protocol.name + "+video", camera=VideoTargets(found))
    results = evaluate_memory(memory, [protocol, video])
    given, auto = (_ensemble(r, found if r.protocol.camera else None) for r in results)
    recs, images = [], []
    for s in tqdm(seqs, desc="retrieve spans", unit="sequence", disable=not show_progress):
        truth = [(t["start"], t["end"], t["label"]) for t in s["truth"]]
        recs.append(([(a, b, _label(memory, si, sf, tr)) for a, b, si, sf, tr in s["spans"]], truth))
        images.append(([(a, b, _label(memory, si, sf, None)) for a, b, si, sf, _ in s["spans"]], truth))
    seg = span_scores(recs, TOLERANCE)
    seg["label_accuracy_images"] = span_scores(images, TOLERANCE)["label_accuracy"]
    ok = [f for f in films if "found" in f]
    return {
        "library": memory.name, "split": split, "participants": groups, "sequence_seed": seq_seed,
        "keyframes": {"initial_error_frames_p50": _p50([abs(f["found"][0] - f["initial"]) for f in ok]),
                      "final_error_frames_p50": _p50([abs(f["found"][1] - f["final"]) for f in ok]),
                      "initial_error_frames_p90": _p50([abs(f["found"][0] - f["initial"]) for f in ok], 90),
                      "final_error_frames_p90": _p50([abs(f["found"][1] - f["final"]) for f in ok], 90),
                      "videos": len(films), "refused": {f["id"]: f["refused"] for f in films if "refused" in f},
                      "frames_p50": _p50([f["frames"] for f in films])},
        "accuracy": {"given": given, "auto": auto, "targets": len(targets), "protocol": "robot-sim-loo",
                     "column": ENSEMBLE},
        "segmentation": {**seg, "sequences": len(seqs),
                         "refused": {s["name"]: s["refused"] for s in seqs if "refused" in s}},
        "seconds": {"filming": round(filmed, 1), "total": round(time.perf_counter() - t0, 1)},
    }


def _ensemble(result, found: dict | None) -> float:
    col = next(r for r in result.results if r.strategy == ENSEMBLE)
    refused = {k for k, v in (found or {}).items() if v is None}
    right = sum(o.correct and o.target.removesuffix(VideoTargets.suffix) not in refused for o in col.outcomes)
    return right / len(col.outcomes) if col.outcomes else 0.0


def _label(memory, initial: np.ndarray, final: np.ndarray, trajectory: np.ndarray | None) -> str | None:
    from cbr.case import Demonstration

    r = memory.retrieve(Demonstration(initial, final, trajectory=trajectory), k=1)
    return None if r.abstained else r.label


def _p50(values: list, q: float = 50) -> float | None:
    return float(np.percentile(values, q)) if values else None


def run_video_bench(library: str | None, config: str | None, json_path: str | None = None,
                    split: str = "test", show_progress: bool = True) -> int:
    """Measure, print the figures in words, write them as JSON (``json_path``)."""
    from cbr.memory import CaseMemory

    memory = CaseMemory.open(library or LIBRARY, config=config, show_progress=show_progress)
    d = measure(memory, split, show_progress=show_progress)
    k, a, s = d["keyframes"], d["accuracy"], d["segmentation"]
    print(f"video bench on {d['library']}, participants {', '.join(d['participants'])} "
          f"and sequence seed {d['sequence_seed']} ({split} split)")
    print(f"keyframes: {k['videos']} videos ({len(k['refused'])} refused), error p50 S_i "
          f"{k['initial_error_frames_p50']} / S_f {k['final_error_frames_p50']} frames")
    print(f"accuracy (ensemble, leave-one-out, {a['targets']} targets): given keyframes "
          f"{a['given']:.1%}, automatic {a['auto']:.1%} (target: within 2 points: "
          f"{'met' if a['auto'] >= a['given'] - 0.02 else 'missed'})")
    print(f"segmentation of {s['sequences']} recordings ({s['true']} skills): F1 {s['f1']:.3f} within "
          f"{s['tolerance_frames']} frames (target 0.9: {'met' if s['f1'] >= 0.9 else 'missed'}), "
          f"label accuracy {s['label_accuracy']:.1%} (target >= given - 5 points: "
          f"{'met' if s['label_accuracy'] >= a['given'] - 0.05 else 'missed'}); from the images "
          f"alone (no logged action model) {s['label_accuracy_images']:.1%}")
    print(f"took {d['seconds']['total']:.0f} s ({d['seconds']['filming']:.0f} s filming)")
    if json_path:
        from cbr.provenance import provenance

        d["provenance"] = provenance(memory.config)    # the versions the figures ran on
        d["command"] = f"vcbr bench --video --split {split}" + (f" --library {library}" if library else "")
        Path(json_path).write_text(json.dumps(d, indent=2))
    return 0
