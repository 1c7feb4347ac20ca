"""What the command groups of the ``vcbr`` command line share: the parser class (one-line
errors, exit status 2), the arguments several commands take, opening the library and reading
the target demonstration of a command (two images, or a recording: ``--video``)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from cbr.case import Demonstration, ImageSource
from cbr.errors import InputError
from cbr.files import file_kind


class Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2
        self.exit(2, f"{self.prog}: error: {message}\n")


def add_demo_args(p: argparse.ArgumentParser, required: bool = True) -> None:
    p.add_argument("--initial", required=required, help="initial-state image S_i")
    p.add_argument("--final", required=required, help="final-state image S_f")


def add_config_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument("--config", help="YAML config (default: the shipped configs/default.yaml)")


def open_memory(args: argparse.Namespace):
    """The library ``args.library`` under ``args.config`` (progress bars unless ``-q``)."""
    from cbr.memory import CaseMemory

    return CaseMemory.open(args.library, config=args.config, show_progress=not args.quiet)


def read_target(args: argparse.Namespace) -> Demonstration:
    """The demonstration of ``--initial`` and ``--final``, loaded."""
    for key in ("initial", "final"):
        path = Path(getattr(args, key))
        if not path.exists():
            raise InputError(f"--{key}: image not found: {path}")
        if not path.is_file():      # never opened: a FIFO would block, /dev/zero never end
            raise InputError(f"--{key}: {path} is not a regular file ({file_kind(path.stat().st_mode)})")
    demo = Demonstration(ImageSource(args.initial), ImageSource(args.final), trajectory=read_action_model(args))
    return demo.load()


def add_video_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--video", help="a recording (a video file OpenCV reads, or a folder of frames): S_i "
                   "and S_f are picked from it instead of --initial and --final (docs/video.md)")
    p.add_argument("--fps", type=float, help="--video: frames a second of a folder of frames (default 10)")
    p.add_argument("--keyframes", metavar="PNG", help="--video: also draw the keyframes' figure there")
    add_trajectory_arg(p)


def add_trajectory_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument("--trajectory", metavar="CSV", help="the action model (a header line, then x,y[,...] "
                   "rows, x, y in the images' pixels): the demonstration's as it is; with --video the one "
                   "logged while filming, one row per frame, cut to the frames of S_i to S_f")


def read_action_model(args: argparse.Namespace):
    """The ``--trajectory`` CSV as an array, or None."""
    from cbr.library import read_trajectory

    return read_trajectory(Path(args.trajectory)) if getattr(args, "trajectory", None) else None


def check_png_out(path: str | None, flag: str) -> None:
    """Refuse, before any work, a figure's path that is not a .png in an existing folder."""
    if path is None:
        return
    out = Path(path)
    if out.suffix.lower() != ".png":
        raise InputError(f"{flag}: {path} must name a .png file (the figure is a PNG)")
    if not out.parent.is_dir():
        raise InputError(f"{flag}: folder not found: {out.parent}")


def read_demonstration(args: argparse.Namespace) -> Demonstration:
    """The target of ``--video``, or of ``--initial`` and ``--final``; one of the two, whole.
    With ``--video`` the keyframes chosen are kept in ``args.keyframes_chosen`` (their summary)."""
    if getattr(args, "video", None):
        if args.initial or args.final:
            raise InputError("give --video, or --initial and --final, not both")
        from cbr.video import find_keyframes

        check_png_out(args.keyframes, "--keyframes")
        k = find_keyframes(args.video, args.fps, read_action_model(args))
        args.keyframes_chosen = k.summary()
        if not args.quiet:
            print(f"keyframes: {k.reason}", file=sys.stderr)
        if args.keyframes:     # written once the command has succeeded (cbr/cli/__init__.py)
            from cbr.visualisation.video import keyframes_figure

            args.pending_files = [*getattr(args, "pending_files", []), (args.keyframes, keyframes_figure(k))]
        return Demonstration(k.initial_image, k.final_image, trajectory=k.trajectory)
    for flag in ("fps", "keyframes"):
        if getattr(args, flag, None) is not None:
            raise InputError(f"--{flag} goes with --video")
    if not args.initial or not args.final:
        raise InputError("give --initial and --final (the two state images), or --video")
    return read_target(args)
