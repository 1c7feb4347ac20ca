"""``vcbr segment``: a recording cut into skills (cbr/video/), each span retrieved from a
library and labelled, with abstention where a span matches nothing; a table, JSON or a
timeline figure (docs/video.md). The ``--video`` argument of retrieve, explain and retain is
in common.py."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from cbr.case import Demonstration
from cbr.cli.common import add_config_arg, add_trajectory_arg, check_png_out, open_memory, read_action_model
from cbr.cli.retrieval import json_document


def _add_segment(sub) -> None:
    p = sub.add_parser("segment", help="cut a recording into skills and label each from a library")
    p.add_argument("library")
    p.add_argument("--video", required=True, help="a video file OpenCV reads, or a folder of frames")
    p.add_argument("--fps", type=float, help="frames a second of a folder of frames (default 10)")
    add_trajectory_arg(p)
    p.add_argument("--figure", metavar="PNG", help="draw the timeline with the keyframes and labels")
    add_config_arg(p)
    p.add_argument("--json", action="store_true", help='print JSON: {"provenance", "config", "results": '
                   "[{source, n_frames, fps, cuts, spans: [{start, end, label, abstained, retrieval}], "
                   "motion, presence}]}")
    p.set_defaults(handler=cmd_segment)


def cmd_segment(args: argparse.Namespace) -> int:
    from cbr.video import segment

    check_png_out(args.figure, "--figure")
    seg = segment(args.video, args.fps, trajectory=read_action_model(args))
    memory = open_memory(args)
    seg.label(lambda si, sf, traj: memory.retrieve(Demonstration(si, sf, trajectory=traj), k=1))
    if args.figure:
        from cbr.visualisation.video import timeline_figure

        Path(args.figure).write_bytes(timeline_figure(seg))
    if args.json:
        print(json.dumps(json_document(memory.config, args.config, [seg.to_dict()]), indent=2))
        return 0
    print(f"{seg.source}: {seg.n_frames} frames at {seg.fps:g} a second, {len(seg.spans)} skills")
    print(f"{'skill':>5}  {'S_i':>9}  {'S_f':>9}  {'label':<16} confidence")
    for n, s in enumerate(seg.spans, 1):
        r = s.retrieval
        label = f"abstained ({r.best.case.label}?)" if s.abstained and r.candidates else s.label or "-"
        conf = f"{r.confidence:.2f}" if r is not None and r.confidence is not None and not s.abstained else "-"
        print(f"{n:>5}  {s.start:>4} {s.start / seg.fps:4.1f}s {s.end:>4} {s.end / seg.fps:4.1f}s  "
              f"{label:<16} {conf}")
    return 0


PARSERS = {"segment": _add_segment}


def register(subparsers, *names: str) -> None:
    """Add the commands ``names`` of this module (default: all of them) to ``subparsers``."""
    for name in names or PARSERS:
        PARSERS[name](subparsers)
