"""The ``vcbr`` command line, the top layer: the only code that sees an argparse ``Namespace``;
every command calls library functions with typed arguments.

Bad input: one line on stderr, exit status 2, no traceback, nothing changed. An unexpected
exception (a bug) is one line too, with exit status 70; ``-vv`` prints its traceback. ``-v``
shows diagnostics (logging at INFO, ``-vv`` DEBUG), ``-q`` only errors.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from pathlib import Path
from typing import Sequence

from cbr import __version__
from cbr.case import Case, Demonstration, ImageSource
from cbr.errors import InputError, VCBRError


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2
        self.exit(2, f"{self.prog}: error: {message}\n")


def _demo_args(p: argparse.ArgumentParser, required: bool = True) -> None:
    p.add_argument("--initial", required=required, help="initial-state image S_i")
    p.add_argument("--final", required=required, help="final-state image S_f")


def _config_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument("--config", help="YAML config (default: the shipped configs/default.yaml)")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="vcbr", description="Visual case-based reasoning over skill demonstrations.")
    parser.add_argument("--version", action="version", version=f"vcbr (visual-cbr) {__version__}")
    parser.add_argument("-v", "--verbose", action="count", default=0, help="more diagnostics (-vv: debug)")
    parser.add_argument("-q", "--quiet", action="store_true", help="errors only")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("retrieve", help="retrieve the cases most similar to a demonstration")
    p.add_argument("library")
    _demo_args(p)
    p.add_argument("-k", type=int, default=1, help="how many cases (default 1)")
    p.add_argument("--strategy", help="rank by this configured strategy alone")
    _config_arg(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")

    p = sub.add_parser("retain", help="add a labelled demonstration to a library")
    p.add_argument("library")
    _demo_args(p)
    p.add_argument("--label", required=True)
    p.add_argument("--id", help="case id (default: retained/<first 12 hex digits of the images' "
                   "content hash>, unique without coordination between processes)")
    p.add_argument("--group", help="who demonstrated (participant)")
    p.add_argument("--objects", nargs="*", default=[], help="objects involved")
    p.add_argument("--trajectory", help="action model CSV (header line, then x,y[,...] rows)")
    _config_arg(p)

    p = sub.add_parser("remove", help="remove a case from a library (its retained files too)")
    p.add_argument("library")
    p.add_argument("id", help="case id")
    _config_arg(p)

    p = sub.add_parser("relabel", help="change a case's label or metadata")
    p.add_argument("library")
    p.add_argument("id", help="case id")
    p.add_argument("--label", help="the new label")
    p.add_argument("--metadata", help="JSON object merged into the case's metadata (null removes a key)")
    _config_arg(p)

    p = sub.add_parser("encode", help="precompute every strategy's representations and index "
                       "(the cache and .vcbr-index/), on more cores or a Dask cluster if asked; "
                       "resumable: only what is missing is encoded")
    p.add_argument("library")
    _config_arg(p)
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, metavar="N", help="encode on N local worker "
                       "processes; this process stores (default: encode in this process)")
    where.add_argument("--scheduler", metavar="ADDRESS", help="encode on the workers of the Dask "
                       "scheduler at ADDRESS, e.g. tcp://host:8786 (the cluster extra; "
                       "docs/scaling.md)")
    p.add_argument("--limit", type=int, metavar="K", help="stop after encoding K demonstrations "
                   "(a rerun goes on from there)")
    p.add_argument("--connect-timeout", type=float, default=30.0, metavar="S",
                   help="--scheduler: seconds to reach it and see a worker (default 30)")

    p = sub.add_parser("info", help="describe a library and its cache")
    p.add_argument("library")
    _config_arg(p)

    p = sub.add_parser("cache", help="check or delete a library's representation cache")
    csub = p.add_subparsers(dest="cache_command", required=True, parser_class=_Parser)
    q = csub.add_parser("verify", help="SQLite's quick_check and a decode of every stored "
                        "representation, reading only; exit status 1 when damaged")
    q.add_argument("library")
    q = csub.add_parser("clear", help="delete the cache and damaged copies set aside (it is "
                        "rebuilt on use; cases and feedback are kept)")
    q.add_argument("library")

    p = sub.add_parser("evaluate", help="leave-one-out evaluation under the paper's protocols")
    p.add_argument("library")
    _config_arg(p)
    p.add_argument("--protocol", action="extend", nargs="+", help="protocol YAML files or built-in "
                   "names (default: loo, aggregate, individual, analogical from configs/protocols)")
    p.add_argument("--strategy", action="extend", nargs="+", help="evaluate only these strategies")
    p.add_argument("--label-field", help="field that counts as correct (builds a protocol)")
    p.add_argument("--same", action="extend", nargs="+", default=[], help="fields a candidate must share")
    p.add_argument("--differ", action="extend", nargs="+", default=[], help="fields a candidate must differ on")
    p.add_argument("--json", dest="json_out", help="write results as JSON (a list, one item per "
                   "protocol) to this file")
    p.add_argument("--markdown", action="store_true", help="print the tables as Markdown")
    p.add_argument("--table", action="extend", nargs="+", metavar="TABLE",
                   help="which tables to print: top1, top3, paper, agreement, cost, chance (default: "
                   "top1 top3 paper cost); agreement counts targets by how many single strategies "
                   "got them right, and how many of those each ensemble got right; cost: each "
                   "column's mean scoring ms and cases scored per target; chance is the top-1 "
                   "accuracy of a random candidate")
    p.add_argument("--compare", action="extend", nargs="+", default=[], metavar="CONFIG",
                   help="also evaluate the combination of each of these configs, a column each "
                   "named after the file")
    p.add_argument("--report", help="write PNG charts and index.html to this folder (needs the viz extra)")
    p.add_argument("--no-ensemble", action="store_true", help="skip the combined ensemble")
    p.add_argument("--camera", nargs="*", metavar="KIND", help="see each protocol's targets through "
                   "another camera (docs/camera.md), the library clean: one protocol per value, "
                   "each 'all' (the default kinds; the flag alone), 'clean' (no camera), a kind "
                   "(exposure, defocus, pose, perspective, noise, jpeg) or kinds joined by '+'")
    p.add_argument("--camera-strength", type=float, default=1.0, help="camera strength (default 1)")
    p.add_argument("--camera-seed", type=int, default=2026, help="camera seed (default 2026)")

    p = sub.add_parser("generate", help="render a synthetic demonstration library")
    p.add_argument("kind", choices=["tabletop", "robot-sim"],
                   help="tabletop: procedural renderer; robot-sim: a PyBullet robot arm (the sim "
                   "extra, docs/robot-sim.md)")
    p.add_argument("out")
    p.add_argument("--seed", type=int, help="default 2015 (tabletop), 2026 (robot-sim)")
    p.add_argument("--participants", type=int, help="default 9 (tabletop), 6 (robot-sim)")
    p.add_argument("--orientations", type=int, default=3, help="tabletop")
    p.add_argument("--repetitions", type=int, default=3, help="robot-sim: start poses per participant, "
                   "skill and object kind")
    p.add_argument("--arm-in-view", type=float, default=0.35, help="robot-sim: share of final states "
                   "with the arm left over the table")
    p.add_argument("--skills", nargs="*", help="subset of skills (default: all)")
    p.add_argument("--clutter", type=float, default=0.15, help="tabletop: share of states with a hand "
                   "in view")
    p.add_argument("--quality", type=int, help="JPEG quality (default 75 tabletop, 80 robot-sim)")
    p.add_argument("--jitter", type=float, default=1.0,
                   help="camera shake between S_i and S_f, px (and 0.3 deg of roll per px)")
    p.add_argument("--sheet", help="also write a contact sheet (PNG/JPEG) of the library here")

    p = sub.add_parser("bench", help="print speed figures (ratios measured in one run) and targets")
    p.add_argument("--cases", type=int, default=1000, help="case memory size for comparisons")
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--markdown", action="store_true", help="print the targets table as Markdown")
    p.add_argument("--check", action="store_true", help="exit 1 when a target is missed")
    p.add_argument("--json", dest="bench_json", metavar="FILE", help="also write the per-strategy "
                   "figures (query p50/p95, index build, index size, encode time, peak memory) "
                   "as JSON (docs/performance.md)")
    p.add_argument("--serve", action="store_true", help="instead: cold start and a load run against "
                   "`vcbr serve` (docs/serve.md)")
    p.add_argument("--abstain", action="store_true", help="instead: how often the memory abstains on "
                   "held-out demonstrations and on unrelated images (docs/serve.md)")
    p.add_argument("--novelty", action="store_true", help="instead: hold one label out at a time and "
                   "report how well the novelty score separates its demonstrations from known ones "
                   "(AUROC) and the abstention trade-off (docs/novelty.md)")
    p.add_argument("--library", help="--serve, --abstain, --novelty: the library (default cases/tabletop; --serve "
                   "copies it, never changes it)")
    _config_arg(p)
    p.add_argument("--clients", type=int, default=4, help="--serve: concurrent retrieving clients")
    p.add_argument("--retrieves", type=int, default=50, help="--serve: retrievals per client")
    p.add_argument("--writers", type=int, default=2, help="--serve: concurrent retaining clients")
    p.add_argument("--retains", type=int, default=20, help="--serve: retains per writer")

    p = sub.add_parser("serve", help="serve a library over HTTP: retrieve, retain, explain, a page")
    p.add_argument("library")
    _config_arg(p)
    p.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1: this machine only)")
    p.add_argument("--port", type=int, default=8000)
    p.add_argument("--token", help="require 'Authorization: Bearer TOKEN' on every request "
                   "(default: $VCBR_TOKEN; none: no token)")
    p.add_argument("--max-upload-mb", type=float, default=32.0, help="largest request body (default 32)")
    p.add_argument("--max-pixels", type=int, default=40_000_000, help="largest image (default 40 MP)")
    p.add_argument("--keep", type=int, default=128, help="recent retrievals kept for reuse, revise and "
                   "explain (default 128)")
    p.add_argument("--access-log", action="store_true", help="log every request")

    p = sub.add_parser("explain", help="draw why a case was retrieved")
    p.add_argument("library")
    _demo_args(p)
    p.add_argument("--case", help="explain this case instead of the retrieved one")
    _config_arg(p)
    p.add_argument("--out", required=True, help="output folder")

    p = sub.add_parser("meta", help="fit or describe the learned meta-selector")
    msub = p.add_subparsers(dest="meta_command", required=True, parser_class=_Parser)
    q = msub.add_parser("fit", help="train the learned selector from leave-one-out outcomes")
    q.add_argument("library")
    q.add_argument("-o", "--output", required=True, help="model file (JSON)")
    _config_arg(q)
    q.add_argument("--protocol", help="protocol whose outcomes train it (default: loo)")
    q.add_argument("--feedback", action="store_true", help="add revise() feedback of the library")
    q = msub.add_parser("show", help="describe a model file")
    q.add_argument("model")
    return parser


def _open(args: argparse.Namespace):
    from cbr.memory import CaseMemory

    return CaseMemory.open(args.library, config=args.config, show_progress=not args.quiet)


def _target(args: argparse.Namespace) -> Demonstration:
    for key in ("initial", "final"):
        if not Path(getattr(args, key)).is_file():
            raise InputError(f"--{key}: image not found: {getattr(args, key)}")
    demo = Demonstration(ImageSource(args.initial), ImageSource(args.final))
    return demo.load()


def cmd_retrieve(args: argparse.Namespace) -> int:
    target = _target(args)
    memory = _open(args)
    retrieval = memory.retrieve(target, k=args.k, strategy=args.strategy)
    for note in retrieval.diagnostics:
        print(f"note: {note}", file=sys.stderr)
    if args.json:
        print(json.dumps(retrieval.to_dict(), indent=2))
        return 0
    if retrieval.abstained:
        print(f"abstained: {retrieval.abstain_reason}")
        print("nearest cases (not an answer):")
    names = [args.strategy] if args.strategy else list(memory.strategies)
    print(f"{'rank':>4}  {'case':<24} {'label':<16} {'score':>8}  " +
          "  ".join(f"{n:>19}" for n in names))
    for c in retrieval.candidates:
        print(f"{c.rank:>4}  {c.case.id:<24} {c.case.label:<16} {c.score:8.3f}  " +
              "  ".join(f"{c.scores[n]:19.3f}" for n in names))
    return 0


def cmd_retain(args: argparse.Namespace) -> int:
    from cbr.library import read_trajectory

    demo = _target(args)
    memory = _open(args)
    cid = args.id if args.id is not None else f"retained/{demo.digest()[:12]}"
    traj = read_trajectory(Path(args.trajectory)) if args.trajectory else None
    case = memory.retain(Case(demo.initial, demo.final, objects=list(args.objects), trajectory=traj,
                              id=cid, label=args.label, group=args.group))
    print(f"retained {case.id} ({case.label}); the library now holds {len(memory)} cases")
    return 0


def cmd_encode(args: argparse.Namespace) -> int:
    from cbr.encoding import check_options, check_scheduler, encode_missing

    check_options(args.workers, args.scheduler, args.limit, args.connect_timeout)  # before any work
    if args.scheduler is not None:
        check_scheduler(args.scheduler, args.connect_timeout)
    memory = _open(args)
    report = encode_missing(memory, workers=args.workers, scheduler=args.scheduler,
                            limit=args.limit, connect_timeout=args.connect_timeout)
    print(report.summary())
    if report.missing:
        return 0
    memory.prepare_all()    # indexes prepared from the store, read lazily, or loaded as saved
    print(f"{memory.name}: {len(memory)} cases encoded and indexed for {', '.join(memory.strategies)}")
    if memory.read_only:
        print(f"note: {memory.root} is read-only: the new encodings were not cached", file=sys.stderr)
    return 0


def cmd_remove(args: argparse.Namespace) -> int:
    memory = _open(args)
    case = memory.remove(args.id)
    print(f"removed {case.id} ({case.label}); the library now holds {len(memory)} cases")
    return 0


def cmd_relabel(args: argparse.Namespace) -> int:
    metadata = None
    if args.metadata is not None:
        try:
            metadata = json.loads(args.metadata)
        except json.JSONDecodeError as exc:
            raise InputError(f"--metadata is not JSON: {exc.msg}") from None
        if not isinstance(metadata, dict):
            raise InputError("--metadata must be a JSON object")
    if args.label is None and metadata is None:
        raise InputError("give --label and/or --metadata")
    memory = _open(args)
    case = memory.relabel(args.id, label=args.label, metadata=metadata)
    print(f"relabelled {case.id}: label {case.label}")
    return 0


def cmd_info(args: argparse.Namespace) -> int:
    from collections import Counter

    memory = _open(args)
    print(f"library  {memory.name} ({memory.root})")
    print(f"cases    {len(memory)}")
    for label, n in sorted(Counter(c.label for c in memory.cases).items()):
        print(f"  {label:<20} {n}")
    groups = sorted({c.group for c in memory.cases if c.group})
    if groups:
        print(f"groups   {len(groups)}: {', '.join(groups)}")
    print(f"config   {memory.config.source} (combine: {memory.config.combine.method})")
    for name, strategy in memory.strategies.items():
        keys = [(c.id, c.digest()) for c in memory.cases]
        cached = len(memory.store.get_many(strategy, keys))
        print(f"  {name:<20} cached {cached}/{len(memory)}")
    print(f"feedback {len(memory.feedback())} revise() records")
    return 0


def cmd_cache(args: argparse.Namespace) -> int:
    from cbr.library import read_manifest
    from cbr.store import STORE_NAME, Store, cache_files

    root = Path(args.library)
    read_manifest(root)   # a library folder, or one clear line
    path = root / STORE_NAME
    if args.cache_command == "clear":
        files = cache_files(path)
        for f in files:
            f.unlink()
        print(f"removed {len(files)} file(s): {', '.join(f.name for f in files) or 'no cache'}")
        return 0
    if not path.exists():
        print(f"no cache at {path} (it is built on first use)")
        return 0
    store = Store(path, read_only=True)
    problems = store.verify()
    if problems:
        print(f"cache damaged: {path}: {'; '.join(problems)}; `vcbr cache clear {root}` deletes "
              "it (it is rebuilt on use)")
        return 1
    print(f"cache ok: {path}: {store.count()} representations, "
          f"{path.stat().st_size / 2**20:.1f} MiB")
    return 0


def cmd_evaluate(args: argparse.Namespace) -> int:
    from cbr.evaluation import DEFAULT_PROTOCOLS, Protocol, evaluate_memory, format_table
    from cbr.evaluation.runner import compare_combinations, score_matrices
    from cbr.evaluation.tables import DEFAULT_TABLES, check_tables
    from cbr.memory import CaseMemory

    tables = check_tables(args.table or DEFAULT_TABLES)
    if args.report:
        from cbr.visualisation._optional import require

        require()   # before minutes of evaluation, not after
    memory = _open(args)
    names = args.strategy or list(memory.strategies)
    for n in names:
        if n not in memory.strategies:
            raise InputError(f"--strategy {n!r} is not in the config; configured: "
                             f"{', '.join(memory.strategies)}")
    if not memory.cases:
        raise InputError(f"the library {memory.name} is empty: nothing to evaluate")
    if args.label_field or args.same or args.differ:
        if args.protocol:
            raise InputError("give either --protocol or --label-field/--same/--differ, not both")
        for field in [args.label_field or "label", *args.same, *args.differ]:
            if all(c.attribute(field) is None for c in memory.cases):
                raise InputError(f"no case of {memory.name} has the field {field!r}")
        protocols = [Protocol("custom", label_field=args.label_field or "label",
                              same=tuple(args.same), differ=tuple(args.differ))]
    else:
        protocols = [Protocol.load(p) for p in (args.protocol or DEFAULT_PROTOCOLS)]
    if args.camera is not None:
        protocols = _through_cameras(protocols, args.camera, args.camera_strength, args.camera_seed)
    others = {Path(c).stem: CaseMemory.open(args.library, config=c) for c in args.compare}
    memory.encode_all(names)
    timings: dict = {}
    matrices = None if memory.config.pipeline is not None else score_matrices(memory, names, timings)
    results = evaluate_memory(memory, protocols, names, ensemble=not args.no_ensemble,
                              matrices=matrices, timings=timings)
    if others:
        compare_combinations(memory, results, others, names, matrices, timings)
    print(format_table(results, markdown=args.markdown, tables=tables))
    if args.json_out:
        Path(args.json_out).write_text(json.dumps([r.to_dict() for r in results], indent=1))
        print(f"wrote {args.json_out}", file=sys.stderr)
    if args.report:
        from cbr.visualisation.report import write_report

        index = write_report(results, memory, Path(args.report))
        print(f"wrote {index}", file=sys.stderr)
    return 0


def _through_cameras(protocols, values: Sequence[str], strength: float, seed: int):
    """Each protocol once per ``--camera`` value (``all``, ``clean``, kinds joined by '+')."""
    from cbr.evaluation.camera import DEFAULT_KINDS, Camera

    out = []
    for protocol in protocols:
        for v in values or ["all"]:
            if v == "clean":
                out.append(protocol.through(None) if protocol.camera else protocol)
                continue
            kinds = DEFAULT_KINDS if v == "all" else tuple(v.split("+"))
            base = protocol.camera or Camera()
            out.append(protocol.through(Camera(kinds, strength, seed, base.states)))
    return out


def cmd_generate(args: argparse.Namespace) -> int:
    import cv2

    given = {k: v for k, v in (("seed", args.seed), ("participants", args.participants),
                               ("quality", args.quality)) if v is not None}
    if args.kind == "robot-sim":
        from cbr.datasets import robot_sim

        root = robot_sim.generate_library(args.out, repetitions=args.repetitions, skills=args.skills,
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


def _serve_extra() -> bool:
    from cbr.service import EXTRA_HINT, missing_extra

    if missing_extra() is not None:
        print(EXTRA_HINT, file=sys.stderr)
        return False
    return True


def cmd_serve(args: argparse.Namespace) -> int:
    import os

    if not _serve_extra():
        return 2
    from cbr.service.server import serve
    from cbr.service.state import Limits

    if not 0 <= args.port <= 65535:
        raise InputError(f"--port must be 0..65535, not {args.port}")
    if args.max_upload_mb <= 0 or args.max_pixels <= 0 or args.keep < 1:
        raise InputError("--max-upload-mb, --max-pixels and --keep must be positive")
    token = args.token if args.token is not None else os.environ.get("VCBR_TOKEN")
    limits = Limits(max_body=int(args.max_upload_mb * 1024 * 1024), max_pixels=args.max_pixels)
    return serve(args.library, args.config, args.host, args.port, token or None, limits, args.keep,
                 args.access_log)


def cmd_bench(args: argparse.Namespace) -> int:
    from cbr.bench.speed import run_bench

    if args.novelty:
        from cbr.bench.novelty import run_novelty_report

        return run_novelty_report(args.library or "cases/tabletop", args.config, markdown=args.markdown,
                                  show_progress=not args.quiet)
    if args.abstain:
        from cbr.bench.abstain import run_abstain_report

        return run_abstain_report(args.library or "cases/tabletop", args.config, markdown=args.markdown)
    if args.serve:
        if not _serve_extra():
            return 2
        from cbr.service.bench import run_serve_bench

        return run_serve_bench(library=args.library, config=args.config, clients=args.clients,
                               retrieves=args.retrieves, writers=args.writers, retains=args.retains,
                               markdown=args.markdown)

    if not 10 <= args.cases <= 35_000 or not 1 <= args.repeat <= 100:
        raise InputError("bench: --cases must be 10..35000 and --repeat 1..100")
    return run_bench(n_cases=args.cases, repeat=args.repeat, markdown=args.markdown, check=args.check,
                     json_path=args.bench_json, config_path=args.config)


def cmd_explain(args: argparse.Namespace) -> int:
    from cbr.visualisation.explain import explain

    target = _target(args)
    memory = _open(args)
    retrieval = memory.retrieve(target, k=5)
    figures = explain(memory, target, retrieval, Path(args.out), args.case)
    print(f"wrote {len(figures)} figures and {Path(args.out) / 'index.html'}")
    return 0


def cmd_meta(args: argparse.Namespace) -> int:
    from meta.selectors import LearnedSelector

    if args.meta_command == "show":
        print(LearnedSelector.load(args.model).describe())
        return 0
    from cbr.evaluation import Protocol
    from meta.evaluation import fit_from_library

    Protocol.load(args.protocol or "loo")             # a bad protocol or output: before any work
    if not Path(args.output).resolve().parent.is_dir():
        raise InputError(f"-o: the folder of {args.output} does not exist")
    memory = _open(args)
    if len(memory) < 4:
        raise InputError(f"the library {memory.name} has {len(memory)} case(s); fitting the "
                         "selector needs 4 at least")
    model = fit_from_library(memory, list(memory.strategies), protocol=args.protocol or "loo",
                             feedback=args.feedback)
    model.save(Path(args.output))
    print(model.describe())
    print(f"wrote {args.output}")
    return 0


COMMANDS = {"retrieve": cmd_retrieve, "retain": cmd_retain, "remove": cmd_remove,
            "relabel": cmd_relabel, "encode": cmd_encode, "info": cmd_info, "cache": cmd_cache,
            "evaluate": cmd_evaluate, "generate": cmd_generate, "bench": cmd_bench,
            "explain": cmd_explain, "meta": cmd_meta, "serve": cmd_serve}


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    level = logging.ERROR if args.quiet else (logging.WARNING, logging.INFO, logging.DEBUG)[min(args.verbose, 2)]
    logging.basicConfig(level=level, format="vcbr: %(levelname)s: %(message)s", stream=sys.stderr)
    try:
        return COMMANDS[args.command](args)
    except VCBRError as exc:
        print(f"vcbr: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"vcbr: error: {exc.strerror or exc}: {exc.filename or ''}".rstrip(": "), file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("vcbr: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # a bug: still one line (the traceback with -vv)
        logging.getLogger("vcbr").debug("traceback", exc_info=True)
        first = (str(exc).splitlines() or [""])[0][:300]
        print(f"vcbr: internal error (please report it): {type(exc).__name__}: {first}",
              file=sys.stderr)
        return INTERNAL_ERROR


INTERNAL_ERROR = 70  # EX_SOFTWARE
