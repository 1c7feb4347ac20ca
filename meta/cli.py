"""``vcbr meta fit`` and ``vcbr meta show``."""

from __future__ import annotations

from pathlib import Path

from meta.selectors import LearnedSelector


def run_meta(args) -> int:
    if args.meta_command == "show":
        print(LearnedSelector.load(args.model).describe())
        return 0
    from cbr.memory import CaseMemory
    from meta.evaluation import fit_from_library

    memory = CaseMemory.open(args.library, config=args.config)
    model = fit_from_library(memory, list(memory.strategies), protocol=args.protocol or "loo",
                             feedback=args.feedback)
    model.save(Path(args.output))
    print(model.describe())
    print(f"wrote {args.output}")
    return 0
