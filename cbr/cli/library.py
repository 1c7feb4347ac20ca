"""The commands on a case library's cases: ``vcbr info`` describes it (``--json``: one object
with provenance), ``retain``, ``remove`` and ``relabel`` change its cases, ``generate`` renders a
synthetic library. Making one and bringing one's own demonstrations in: importing.py."""

from __future__ import annotations

import argparse
import json

from cbr.case import Case
from cbr.cli.common import add_config_arg, add_demo_args, add_video_args, open_memory, read_demonstration
from cbr.errors import InputError


def _add_retain(sub) -> None:
    p = sub.add_parser("retain", help="add a labelled demonstration to a library")
    p.add_argument("library")
    add_demo_args(p, required=False)
    add_video_args(p)
    p.add_argument("--label", required=True)
    p.add_argument("--id", help="case id (default: retained/<first 12 hex digits of the demonstration's "
                   "content hash>, unique without coordination between processes)")
    p.add_argument("--group", help="who demonstrated (participant)")
    p.add_argument("--objects", nargs="*", default=[], help="objects involved")
    add_config_arg(p)
    p.set_defaults(handler=cmd_retain)


def cmd_retain(args: argparse.Namespace) -> int:
    demo = read_demonstration(args)
    memory = open_memory(args)
    cid = args.id if args.id is not None else f"retained/{demo.digest()[:12]}"
    case = memory.retain(Case(demo.initial, demo.final, objects=list(args.objects), trajectory=demo.trajectory,
                              id=cid, label=args.label, group=args.group))
    print(f"retained {case.id} ({case.label}); the library now holds {len(memory)} cases")
    return 0


def _add_remove(sub) -> None:
    p = sub.add_parser("remove", help="remove a case from a library (its retained files too)")
    p.add_argument("library")
    p.add_argument("id", help="case id")
    add_config_arg(p)
    p.set_defaults(handler=cmd_remove)


def cmd_remove(args: argparse.Namespace) -> int:
    from cbr.memory import CaseMemory

    # not strict: a manifest entry that does not load (and so refuses the library elsewhere)
    # can be taken out by its id
    memory = CaseMemory.open(args.library, config=args.config, show_progress=not args.quiet,
                             strict=False)
    case = memory.remove(args.id)
    what = f"{case.id} ({case.label})" if case is not None else f"the refused entry {args.id}"
    print(f"removed {what}; the library now holds {len(memory)} cases")
    return 0


def _add_relabel(sub) -> None:
    p = sub.add_parser("relabel", help="change a case's label or metadata")
    p.add_argument("library")
    p.add_argument("id", help="case id")
    p.add_argument("--label", help="the new label")
    p.add_argument("--metadata", help="JSON object merged into the case's metadata (null removes a key)")
    add_config_arg(p)
    p.set_defaults(handler=cmd_relabel)


def cmd_relabel(args: argparse.Namespace) -> int:
    metadata = None
    if args.metadata is not None:
        from cbr.files import load_json
        from cbr.library import MAX_METADATA_DEPTH, MAX_METADATA_JSON

        metadata = load_json(args.metadata, MAX_METADATA_JSON, MAX_METADATA_DEPTH, "--metadata",
                             InputError)
        if not isinstance(metadata, dict):
            raise InputError("--metadata must be a JSON object")
    if args.label is None and metadata is None:
        raise InputError("give --label and/or --metadata")
    memory = open_memory(args)
    case = memory.relabel(args.id, label=args.label, metadata=metadata)
    changed = ([f"label {case.label}"] if args.label is not None else []) + \
        ([f"metadata {', '.join(sorted(metadata))} set" if metadata else "metadata unchanged (an empty object)"]
         if metadata is not None else [])
    print(f"relabelled {case.id}: {'; '.join(changed)}")
    return 0


def _add_info(sub) -> None:
    p = sub.add_parser("info", help="describe a library and its cache")
    p.add_argument("library")
    p.add_argument("--json", action="store_true", help="one JSON object on stdout: cases (the "
                   "count), labels and groups with their counts, strategies' cache counts, "
                   "provenance")
    add_config_arg(p)
    p.set_defaults(handler=cmd_info)


def cmd_info(args: argparse.Namespace) -> int:
    from collections import Counter

    memory = open_memory(args)
    labels = dict(sorted(Counter(c.label for c in memory.cases).items()))
    groups = dict(sorted(Counter(c.group for c in memory.cases if c.group).items()))
    keys = [(c.id, c.digest()) for c in memory.cases]
    cached = {name: len(memory.store.get_many(strategy, keys))
              for name, strategy in memory.strategies.items()}
    if args.json:
        from cbr.provenance import provenance

        print(json.dumps({"library": memory.name, "root": str(memory.root), "cases": len(memory),
                          "labels": labels, "groups": groups, "skipped": dict(memory.skipped),
                          "config": args.config or "default",     # as docs/cli.md says
                          "combine": memory.config.combine.method,
                          "cached": cached, "feedback": len(memory.feedback()),
                          "provenance": provenance(memory.config)}, indent=2))
        return 0
    print(f"library  {memory.name} ({memory.root})")
    print(f"cases    {len(memory)}")
    for cid, why in memory.skipped.items():
        print(f"  set aside {cid}: {why}")
    for label, n in labels.items():
        print(f"  {label:<20} {n}")
    if groups:
        print(f"groups   {len(groups)}: {', '.join(groups)}")
    print(f"config   {memory.config.source} (combine: {memory.config.combine.method})")
    for name, n in cached.items():
        print(f"  {name:<20} cached {n}/{len(memory)}")
    print(f"feedback {len(memory.feedback())} revise() records")
    return 0


def _add_generate(sub) -> None:
    p = sub.add_parser("generate", help="render a synthetic demonstration library")
    p.add_argument("kind", choices=["tabletop", "robot-sim", "robot-families"],
                   help="tabletop: procedural renderer; robot-sim: a PyBullet robot arm (the sim "
                   "extra, docs/robot-sim.md); robot-families: the arm through 6 skill families x 4 "
                   "tasks with articulated objects (the sim extra, docs/robot-families.md)")
    p.add_argument("out")
    p.add_argument("--seed", type=int, help="default 2015 (tabletop), 2026 (robot-sim), 2027 (robot-families)")
    p.add_argument("--participants", type=int, help="default 9 (tabletop), 6 (robot-sim), 10 (robot-families)")
    p.add_argument("--orientations", type=int, default=3, help="tabletop")
    p.add_argument("--repetitions", type=int, help="robot-sim: start poses per participant, skill and "
                   "object kind (default 3); robot-families: runs per participant and task (default 1)")
    p.add_argument("--arm-in-view", type=float, default=0.35, help="robot-sim: share of final states "
                   "with the arm left over the table")
    p.add_argument("--skills", nargs="*", help="subset of skills (robot-families: of skill families; "
                   "default: all)")
    p.add_argument("--tasks", nargs="*", help="robot-families: subset of tasks (default: all 24)")
    p.add_argument("--clutter", type=float, default=0.15, help="tabletop: share of states with a hand "
                   "in view")
    p.add_argument("--quality", type=int, help="JPEG quality (default 75 tabletop, 80 robot-sim and "
                   "robot-families)")
    p.add_argument("--jitter", type=float, default=1.0,
                   help="camera shake between S_i and S_f, px (and 0.3 deg of roll per px)")
    p.add_argument("--sheet", help="also write a contact sheet (PNG/JPEG) of the library here")
    p.set_defaults(handler=cmd_generate)


def cmd_generate(args: argparse.Namespace) -> int:
    import cv2

    given = {k: v for k, v in (("seed", args.seed), ("participants", args.participants),
                               ("quality", args.quality)) if v is not None}
    if args.kind == "robot-families":
        from cbr.datasets import families

        if args.repetitions is not None:
            given["repetitions"] = args.repetitions
        tasks = list(args.tasks or [])
        for family in args.skills or []:     # a family stands for its four tasks
            if family not in families.FAMILIES:
                raise InputError(f"unknown skill family {family!r}; valid: {', '.join(families.FAMILIES)}")
            tasks += [t for t in families.FAMILIES[family] if t not in tasks]
        root = families.generate_library(args.out, tasks=tasks or None, show_progress=not args.quiet, **given)
        sheet = (lambda: families.contact_sheet(root, group="f1"))
    elif args.kind == "robot-sim":
        from cbr.datasets import robot_sim

        reps = 3 if args.repetitions is None else args.repetitions
        root = robot_sim.generate_library(args.out, repetitions=reps, skills=args.skills,
                                          arm_in_view=args.arm_in_view,
                                          show_progress=not args.quiet, **given)
        sheet = (lambda: robot_sim.contact_sheet(root, group="r1", repetition=1))
    else:
        from cbr.datasets.tabletop import contact_sheet, generate_library

        root = generate_library(args.out, orientations=args.orientations, skills=args.skills,
                                clutter=args.clutter, jitter=args.jitter,
                                show_progress=not args.quiet, **given)
        sheet = (lambda: contact_sheet(root, group="p1", orientation=1))
    print(f"wrote {root / 'cases.yaml'}")
    if args.sheet:
        cv2.imwrite(args.sheet, sheet())
        print(f"wrote {args.sheet}")
    return 0


PARSERS = {"retain": _add_retain, "remove": _add_remove, "relabel": _add_relabel,
           "info": _add_info, "generate": _add_generate}


def register(subparsers, *names: str) -> None:
    """Add the commands ``names`` of this module (default: all of them) to ``subparsers``."""
    for name in names or PARSERS:
        PARSERS[name](subparsers)
