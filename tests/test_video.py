"""Keyframes and skill spans from recordings (cbr/video/), on tiny synthetic videos drawn with
numpy: a textured table, a block, an 'arm' (a bar reaching in from the left edge) that moves the
block and leaves. The true frames are known by construction."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from cbr.case import Demonstration
from cbr.cli import main
from cbr.errors import InputError
from cbr.evaluation.spans import match_spans, span_scores
from cbr.video import analyse, find_keyframes, read_recording, segment
from cbr.video import reader

S = 64


def _table(seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    small = rng.integers(90, 150, (8, 8, 3)).astype(np.uint8)
    return cv2.resize(small, (S, S), interpolation=cv2.INTER_CUBIC)


def _frame(table, block, arm, rng) -> np.ndarray:
    img = table.copy()
    x, y = block
    img[y:y + 8, x:x + 8] = (30, 30, 200)
    if arm is not None:                         # the arm: from the left edge to its tip
        ax, ay = arm
        img[ay:ay + 6, 0:ax] = (230, 230, 230)
    noisy = img.astype(np.float32) + rng.normal(0, 2.0, img.shape)
    return noisy.clip(0, 255).astype(np.uint8)


def episode(skills=1, stay=(), lead=8, tail=8, pause=14, leave_last=True, seed=1):
    """Frames and the true (S_i, S_f) of each skill: the arm reaches in from the left (6 frames),
    drags the block 10 px to the right (5 frames), then waits ``pause`` frames in view where
    ``stay`` says so, or leaves (5 frames) and the scene stays still a while."""
    rng = np.random.default_rng(seed)
    table, frames, truth = _table(seed), [], []
    block = [8, 28]

    def shoot(arm, n=1):
        for _ in range(n):
            frames.append(_frame(table, block, arm, rng))

    shoot(None, lead)
    present = False
    for k in range(skills):
        start = len(frames) - 1
        x0 = block[0]
        if not present:
            for ax in np.linspace(4, x0, 6).astype(int):
                shoot((int(ax), 29))
        for step in range(1, 6):
            block[0] = x0 + 2 * step
            shoot((block[0], 29))
        present = k in stay or (k == skills - 1 and not leave_last)
        if present:
            end = len(frames) - 1 if k in stay else None
            shoot((block[0], 29), pause if k in stay else tail)
        else:
            for ax in np.linspace(block[0], 0, 6)[1:]:
                shoot((int(ax), 29) if ax >= 1 else None)
            end = len(frames) - 1
            shoot(None, tail if k == skills - 1 else 6)
        truth.append((start, end))
    return frames, truth


def write_video(frames, path: Path, fps=10) -> Path:
    w = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), fps, (S, S))
    assert w.isOpened()
    w.set(cv2.VIDEOWRITER_PROP_QUALITY, 95)
    for f in frames:
        w.write(f)
    w.release()
    return path


def write_folder(frames, path: Path, name: str = "{:04d}.png") -> Path:
    path.mkdir(parents=True)
    for i, f in enumerate(frames):
        cv2.imwrite(str(path / name.format(i)), f)
    return path


def test_a_video_written_by_opencv_reads_back_whole(tmp_path):
    frames, _ = episode()
    rec = read_recording(write_video(frames, tmp_path / "v.avi"), None)
    assert len(rec) == len(frames) and rec.fps == pytest.approx(10) and rec.size == (S, S)
    again = rec.frames([0, len(frames) - 1])
    assert np.abs(again[0].astype(int) - frames[0]).mean() < 3     # MJPG, not lossless


@pytest.mark.parametrize("as_folder", [False, True])
def test_keyframes_are_the_last_still_frame_before_and_the_first_after(tmp_path, as_folder):
    frames, [(si, sf)] = episode()
    src = write_folder(frames, tmp_path / "f") if as_folder else write_video(frames, tmp_path / "v.avi")
    k = find_keyframes(src)
    assert (k.initial, k.final) == (si, sf)
    assert f"frame {si}" in k.reason and f"frame {sf}" in k.reason
    assert len(k.motion) == len(frames) and k.presence[si] == 0 and k.presence[si + 3] > 0
    demo = Demonstration.from_video(src)
    assert demo.initial.image.shape == (S, S, 3)
    err = [np.abs(demo.final.image.astype(int) - frames[t]).mean() for t in (sf, si)]
    assert err[0] < 4 and err[0] < err[1]


@pytest.mark.parametrize("name", ["frame{}.png", "shot_{}_cam0.jpg"])
def test_frames_named_without_padding_are_read_in_their_numbers_order(tmp_path, name):
    """frame2 before frame10 (as text, frame10 sorts first and the recording would be shuffled)."""
    frames, [(si, sf)] = episode()
    k = find_keyframes(write_folder(frames, tmp_path / "f", name))
    assert (k.initial, k.final) == (si, sf)


def test_a_folder_with_an_empty_frame_two_frames_of_one_number_or_hidden_files(tmp_path):
    """An empty frame is a one-line refusal (it was an OpenCV assertion, exit 70), so are frame1
    beside frame01 (no order between them); a hidden ._frame3.png (macOS) is not a frame."""
    frames, [(si, sf)] = episode()
    src = write_folder(frames, tmp_path / "f", "frame{}.png")
    (src / "._frame3.png").write_bytes(b"\x00\x05\x16\x07 not an image")
    assert (find_keyframes(src).initial, find_keyframes(src).final) == (si, sf)
    (src / "frame3.png").write_bytes(b"")
    with pytest.raises(InputError, match=r"cannot decode frame frame3.png \(an empty file\)"):
        find_keyframes(src)
    same = write_folder(frames, tmp_path / "g", "frame{}.png")
    cv2.imwrite(str(same / "frame01.png"), frames[1])
    with pytest.raises(InputError, match="frame01.png and frame1.png have the same number"):
        find_keyframes(same)


def test_the_keyframes_do_not_depend_on_the_noise_level(tmp_path):
    """The thresholds are the recording's own noise: a noisier camera, the same frames."""
    frames, [(si, sf)] = episode()
    noisy = [np.clip(f + np.random.default_rng(i).normal(0, 5, f.shape), 0, 255).astype(np.uint8)
             for i, f in enumerate(frames)]
    k = find_keyframes(write_folder(noisy, tmp_path / "f"))
    assert (k.initial, k.final) == (si, sf)


def _refusal(tmp_path, frames) -> str:
    with pytest.raises(InputError) as err:
        find_keyframes(write_folder(frames, tmp_path / "f"))
    message = str(err.value)
    assert "\n" not in message
    return message


def test_refusals_are_one_line_each(tmp_path):
    frames, _ = episode()
    assert "nothing changed" in _refusal(tmp_path / "a", [frames[0]] * 20)
    assert "too short" in _refusal(tmp_path / "b", frames[:5])
    assert "never left" in _refusal(tmp_path / "c", episode(leave_last=False)[0])
    assert "no still scene at the start" in _refusal(tmp_path / "d", frames[10:])
    assert "never settles" in _refusal(tmp_path / "e", frames[:-9])
    came_and_went = frames[:14] + frames[13::-1]      # the arm reaches in and withdraws
    assert "nothing changed" in _refusal(tmp_path / "g", came_and_went)


def test_bad_files_and_limits_are_refused(tmp_path, monkeypatch):
    text = tmp_path / "notes.avi"
    text.write_text("not a video")
    for path, words in ((tmp_path / "missing.avi", "not found"), (text, "video"),
                        (Path("/dev/null"), "not a regular file")):
        with pytest.raises(InputError, match=words):
            find_keyframes(path)
    frames, _ = episode()
    video = write_video(frames, tmp_path / "v.avi")
    monkeypatch.setattr(reader, "MAX_FRAMES", 20)
    with pytest.raises(InputError, match="more than 20 frames"):
        read_recording(video)
    monkeypatch.setattr(reader, "MAX_FRAMES", 3000)
    monkeypatch.setattr(reader, "MAX_SECONDS", 2.0)
    with pytest.raises(InputError, match="longer than 2 s"):
        read_recording(video)
    # a time-lapse slower than 0.1 fps keeps its own rate (it was replaced by 10 fps, so a longer
    # recording than the limit passed): its 32 frames at 0.09 fps are 356 s
    monkeypatch.setattr(reader, "MAX_SECONDS", 300.0)
    slow = write_video(frames, tmp_path / "slow.avi", fps=0.09)
    with pytest.raises(InputError, match="longer than 300 s"):
        read_recording(slow)
    monkeypatch.setattr(reader, "MAX_VIDEO_BYTES", 100)
    with pytest.raises(InputError, match="bytes, more than"):
        read_recording(video)


def test_motion_is_a_vectorised_curve_with_rests():
    frames = np.zeros((12, 32, 32, 3), np.uint8)
    frames[5:, 10:20, 10:20] = 200
    frames[8, 0:4, 0:4] = 255                  # a blink in one frame
    m = analyse(frames)
    assert np.nonzero(m.motion)[0].tolist() == [5, 8, 9]
    assert [(r.start, r.end) for r in m.rests] == [(0, 4), (5, 7), (9, 11)]


def test_segment_cuts_where_the_arm_leaves_and_where_it_waits(tmp_path):
    frames, truth = episode(skills=3, stay=(1,), seed=3)
    seg = segment(write_folder(frames, tmp_path / "f"))
    assert [(s.start, s.end) for s in seg.spans] == truth
    assert [s.present_at_start for s in seg.spans] == [False, False, True]
    arm_row = seg.spans[2].initial_image[30:34, 2:6].astype(int)       # the waiting arm at the edge
    assert frames[truth[2][0]][30:34, 2:6].min() > 200 and arm_row.max() < 200   # left out of S_i
    labels = iter(["push", "rotate", "stack"])

    class R:
        abstained, label = False, None

        def __init__(self):
            self.label = next(labels)

        def to_dict(self):
            return {"label": self.label}

    seg.label(lambda si, sf, traj: R())
    assert [s.label for s in seg.spans] == ["push", "rotate", "stack"]
    assert [s["label"] for s in seg.to_dict()["spans"]] == ["push", "rotate", "stack"]
    assert all(s.trajectory is None for s in seg.spans)          # no log given: none made up


def _log(n: int) -> np.ndarray:
    """An action model of one row per frame whose rows say which frame they are."""
    return np.c_[np.arange(n, dtype=float), np.zeros(n), np.full(n, 0.1), np.zeros(n)]


def test_the_logged_action_model_is_cut_to_each_span_and_to_the_keyframes(tmp_path):
    frames, truth = episode(skills=3, stay=(1,), seed=3)
    folder = write_folder(frames, tmp_path / "f")
    seg = segment(folder, trajectory=_log(len(frames)))
    got = []
    seg.label(lambda si, sf, traj: got.append(traj[:, 0].tolist()) or type("R", (), {"abstained": False, "label": "x"})())
    assert got == [list(map(float, range(a, b + 1))) for a, b in truth]
    one, one_truth = episode(skills=1, seed=2)
    k = find_keyframes(write_folder(one, tmp_path / "g"), trajectory=_log(len(one)))
    assert k.trajectory[[0, -1], 0].tolist() == [float(one_truth[0][0]), float(one_truth[0][1])]
    demo = Demonstration.from_video(tmp_path / "g", trajectory=_log(len(one)))
    assert demo.trajectory.shape == (one_truth[0][1] - one_truth[0][0] + 1, 4)


@pytest.mark.parametrize("bad, said", [("short", "has 5 rows and the recording"), ("nan", "finite"),
                                       ("flat", "shape")])
def test_an_action_model_that_is_not_one_row_per_frame_is_refused_in_one_line(tmp_path, bad, said):
    frames, _ = episode(skills=1, seed=2)
    log = {"short": _log(5), "nan": np.where(_log(len(frames)) == 0.1, np.nan, 0.0),
           "flat": np.arange(len(frames), dtype=float)}[bad]
    folder = write_folder(frames, tmp_path / "f")
    for call in (find_keyframes, segment):
        with pytest.raises(InputError, match=said) as err:
            call(folder, trajectory=log)
        assert "\n" not in str(err.value)


def test_the_command_line_takes_the_logged_action_model_with_a_video(tmp_path, toy_library, capsys):
    frames, truth = episode(skills=1, seed=2)
    folder = write_folder(frames, tmp_path / "f")
    log, cfg = tmp_path / "log.csv", tmp_path / "toy.yaml"
    cfg.write_text("strategies: {test-histogram: {}}\n")
    np.savetxt(log, _log(len(frames)), delimiter=",", header="x,y,z,gripper", comments="")
    status, out, err = vcbr(capsys, "retain", toy_library, "--video", folder, "--trajectory", log,
                            "--label", "push", "--id", "from-video", "--config", cfg)
    assert status == 0, err
    rows = np.loadtxt(toy_library / "retained" / "from-video" / "trajectory.csv", delimiter=",", skiprows=1)
    assert rows[[0, -1], 0].tolist() == [float(truth[0][0]), float(truth[0][1])]
    np.savetxt(log, _log(3), delimiter=",", header="x,y,z,gripper", comments="")
    status, _, err = vcbr(capsys, "retrieve", toy_library, "--video", folder, "--trajectory", log, "--config", cfg)
    assert status == 2 and "has 3 rows and the recording" in err and len(err.strip().splitlines()) == 1, err

def test_a_short_wait_in_view_does_not_cut(tmp_path):
    frames, truth = episode(skills=2, stay=(0,), pause=5, seed=4)
    seg = segment(write_folder(frames, tmp_path / "f"))
    assert [(s.start, s.end) for s in seg.spans] == [(truth[0][0], truth[1][1])]


def test_span_matching_counts_each_true_span_once():
    true = [(10, 40, "push"), (44, 90, "rotate")]
    assert match_spans([(12, 41, None), (11, 40, None)], true, 3) == {0: 1}
    s = span_scores([([(11, 40, "push"), (45, 95, "rotate"), (100, 120, "x")], true)], tolerance=5)
    assert (s["right"], s["found"], s["true"]) == (2, 3, 2)
    assert s["f1"] == pytest.approx(2 * (2 / 3) / (2 / 3 + 1)) and s["label_accuracy"] == 1.0
    assert span_scores([([(11, 40, None)], true)], 5)["label_accuracy"] == 0.0   # abstained


def vcbr(capsys, *args) -> tuple[int, str, str]:
    capsys.readouterr()
    status = main([str(a) for a in args])
    out = capsys.readouterr()
    return status, out.out, out.err


def test_the_cli_takes_a_video_and_refuses_in_one_line(tmp_path, toy_library, capsys):
    frames, _ = episode()
    video = write_video(frames, tmp_path / "v.avi")
    still = write_video([frames[0]] * 20, tmp_path / "still.avi")
    cfg = tmp_path / "toy.yaml"
    cfg.write_text("strategies: {test-histogram: {}}\n")       # a cheap strategy (tests/conftest.py)
    status, out, err = vcbr(capsys, "retrieve", toy_library, "--video", video, "--config", cfg, "--json",
                            "--keyframes", tmp_path / "k.png")
    assert status == 0, err
    assert "S_i = frame 7" in err and (tmp_path / "k.png").read_bytes()[:4] == b"\x89PNG"
    assert json.loads(out)["results"][0]["candidates"]
    for bad, words in ((("--video", still), "nothing changed"), (("--video", video, "--initial", video), "not both"),
                       ((), "--initial and --final")):
        status, _, err = vcbr(capsys, "retrieve", toy_library, *bad, "--config", cfg)
        assert status == 2 and len(err.strip().splitlines()) == 1 and words in err, err
    status, out, err = vcbr(capsys, "segment", toy_library, "--video", video, "--config", cfg,
                            "--figure", tmp_path / "t.png")
    assert status == 0, err
    assert "1 skills" in out and (tmp_path / "t.png").stat().st_size > 1000
    status, out, err = vcbr(capsys, "retain", toy_library, "--video", video, "--label", "bright", "--config", cfg)
    assert status == 0 and "retained retained/" in out, err


def test_the_service_retrieves_from_a_video_field_and_bounds_it(tmp_path, toy_library, monkeypatch):
    httpx = pytest.importorskip("httpx")
    pytest.importorskip("fastapi")
    from cbr.memory import CaseMemory
    from cbr.service import uploads
    from cbr.service.app import create_app
    from cbr.service.state import ServiceState
    from tests.serving import InProcess

    frames, _ = episode()
    video = write_video(frames, tmp_path / "v.avi").read_bytes()
    state = ServiceState(CaseMemory.open(toy_library, {"strategies": {"test-histogram": {}}}), token="t")
    server = InProcess(create_app(state))
    try:
        def post(files):
            return httpx.post(f"{server.url}/retrieve", files=files, data={"k": "1"},
                              headers={"Authorization": "Bearer t"}, timeout=60)

        r = post({"video": ("v.avi", video)})
        assert r.status_code == 200, r.text
        assert r.json()["candidates"] and "S_i = frame 7" in r.json()["diagnostics"][0]
        assert r.json()["keyframes"]["initial"] == 7 and "S_i = frame 7" in r.json()["keyframes"]["reason"]
        still = write_video([frames[0]] * 20, tmp_path / "still.avi").read_bytes()
        for files, status, words in (({"video": ("s.avi", still)}, 422, "nothing changed"),
                                     ({"video": ("x.avi", b"not a video")}, 422, "video"),
                                     ({"video": ("e.avi", b"")}, 400, "empty"),
                                     ({"video": ("v.avi", video), "initial": ("i.png", b"x")}, 422, "not both"),
                                     ({}, 422, "initial")):
            r = post(files)
            assert r.status_code == status and words in r.text, r.text
        monkeypatch.setattr(uploads, "VIDEO_MAX_FRAMES", 10)
        r = post({"video": ("v.avi", video)})
        assert r.status_code == 413 and "more than 10 frames" in r.text and "VCBR_" not in r.text, r.text
        limits = httpx.get(f"{server.url}/info", headers={"Authorization": "Bearer t"}).json()["limits"]
        assert limits["max_video_frames"] == 10 and limits["max_video_seconds"] == uploads.VIDEO_MAX_SECONDS
    finally:
        server.stop()


@pytest.mark.slow
def test_a_filmed_robot_sim_episode_is_the_library_demonstration_and_its_keyframes_are_found(tmp_path):
    """One short simulated episode (about 8 s): its true S_i is the bundled library's photograph
    of the same simulation (up to the sensor noise), and the keyframes found in the written
    video are the true ones."""
    pytest.importorskip("pybullet")
    from cbr.datasets.episodes import case_episode

    ep = case_episode(2026, 1, "push", "cube", 2)
    lib = Path(__file__).resolve().parent.parent / "cases" / "robot-sim" / "push" / "r1"
    for index, name in ((ep.initial, "initial"), (ep.final, "final")):
        photo = cv2.imread(str(lib / f"cube-2-{name}.jpg")).astype(int)
        assert np.abs(ep.frames[index].astype(int) - photo).mean() < 4, name   # noise: sigma 2
    assert np.abs(ep.frames[ep.initial].astype(int) - ep.frames[ep.final]).mean() > 0.5
    k = find_keyframes(ep.write(tmp_path / "ep.avi"))
    assert (k.initial, k.final) == (ep.initial, ep.final)
    assert json.loads((tmp_path / "ep.json").read_text())["spans"][0]["label"] == "push"


def test_a_bad_limit_in_the_environment_is_one_clear_error(monkeypatch):
    from cbr.video import reader

    monkeypatch.setenv("VCBR_MAX_VIDEO_FRAMES", "abc")
    assert reader._env_limit("VCBR_MAX_VIDEO_FRAMES", 3000, int) == (
        3000, "$VCBR_MAX_VIDEO_FRAMES must be a positive integer, not 'abc'")
    for bad in ("-5", "0", "nan", "inf"):
        monkeypatch.setenv("VCBR_MAX_VIDEO_SECONDS", bad)
        assert reader._env_limit("VCBR_MAX_VIDEO_SECONDS", 600.0, float)[1]
    monkeypatch.setenv("VCBR_MAX_VIDEO_SECONDS", "90")
    assert reader._env_limit("VCBR_MAX_VIDEO_SECONDS", 600.0, float) == (90.0, "")


def test_an_empty_path_and_a_symlink_loop_are_refused_in_one_line(tmp_path):
    from cbr.errors import InputError
    from cbr.video.reader import read_recording

    loop = tmp_path / "loop"
    loop.symlink_to(loop)
    for path, said in (("", "empty path"), (loop, "symbolic links")):
        with pytest.raises(InputError, match=said) as err:
            read_recording(path)
        assert "\n" not in str(err.value)


def test_the_service_takes_the_logged_action_model_with_a_video_and_with_a_case(tmp_path, toy_library):
    """``trajectory`` on POST /retrieve (with a video: one row per frame, cut to S_i..S_f) and
    on POST /cases reaches the strategy that reads it: motion scores a retained stroke > 0
    against the video's, 0 without one; a log of another length is a 422 naming its rows."""
    pytest.importorskip("fastapi")
    from cbr.memory import CaseMemory
    from cbr.service.app import create_app
    from cbr.service.client import Client, ServiceError
    from cbr.service.state import ServiceState
    from tests.serving import InProcess

    frames, truth = episode(skills=1, seed=2)
    video = write_video(frames, tmp_path / "v.avi")
    log = _log(len(frames))
    log[:, 1] = np.sin(np.arange(len(frames)) / 3.0) * 5            # a stroke with a shape
    state = ServiceState(CaseMemory.open(toy_library, {"strategies": {"test-histogram": {}, "motion": {}}}),
                         token="t")
    server = InProcess(create_app(state))
    try:
        with Client(server.url, token="t") as client:
            a, b = truth[0]
            case = client.add_case(frames[a], frames[b], "push", id="logged", trajectory=log[a:b + 1])
            assert case["has_trajectory"] is True
            import httpx

            auth = {"Authorization": "Bearer t"}
            made = client.add_case(video=video, trajectory=log, label="push", id="from-video")
            assert made["has_trajectory"] is True                               # retained from a video
            r = httpx.post(f"{server.url}/cases", headers=auth, data={"label": "push"},
                           files={"video": ("v.avi", video.read_bytes()), "initial": ("i.png", b"x")})
            assert r.status_code == 422 and "not both" in r.text, r.text
            client.delete_case("from-video")
            with_log = client.retrieve(video=video, trajectory=log, k=10)
            without = client.retrieve(video=video, k=10)
            motion = {r["id"]: r["scores"]["motion"] for r in with_log["candidates"]}
            assert motion["logged"] > 0 and with_log["candidates"][0]["id"] == "logged"
            assert all(r["scores"]["motion"] == 0 for r in without["candidates"])
            with pytest.raises(ServiceError) as err:
                client.retrieve(video=video, trajectory=log[:5])
            assert err.value.status == 422 and "field 'trajectory'" in err.value.detail and "5 rows" in err.value.detail
            with pytest.raises(ServiceError) as err:
                client.retrieve(frames[a], frames[b], trajectory=tmp_path / "v.avi")   # not CSV
            assert err.value.status == 422 and "trajectory" in err.value.detail
    finally:
        server.stop()


@pytest.mark.parametrize("light", ["flicker", "drift", "gain"])
def test_keyframes_hold_when_the_light_changes_over_the_recording(tmp_path, light):
    """A lamp that flickers (+20 grey levels every other frame), a slow drift (20 levels over the
    recording) or an automatic exposure (x1.25 from the middle on) changes every pixel: the
    keyframes are still the true ones, not a frame with the arm, "nothing changed" or "never left"."""
    frames, truth = episode(seed=5)
    n = len(frames)
    change = {"flicker": lambda t, f: f + 20.0 * (t % 2), "drift": lambda t, f: f + 20.0 * t / n,
              "gain": lambda t, f: f * (1.25 if t >= n // 2 else 1.0)}[light]
    lit = [np.clip(change(t, f.astype(np.float32)), 0, 255).astype(np.uint8) for t, f in enumerate(frames)]
    k = find_keyframes(write_folder(lit, tmp_path / "f"))
    assert (k.initial, k.final) == truth[0]


def test_a_visit_that_changes_nothing_is_no_skill_for_segment_either(tmp_path):
    """The arm comes in, waits still in view, and leaves without touching anything: keyframes say
    "nothing changed", and segment, which keeps spans that end with the arm in view (it may hide
    a change), refuses it as well."""
    rng = np.random.default_rng(7)
    table, block = _table(7), (30, 28)
    arm = [None] * 8 + [(int(x), 29) for x in np.linspace(4, 20, 5)] + [(20, 29)] * 14 + \
          [(int(x), 29) for x in np.linspace(20, 0, 5)[1:-1]] + [None] * 8
    frames = [_frame(table, block, a, rng) for a in arm]
    folder = write_folder(frames, tmp_path / "f")
    for call in (find_keyframes, segment):
        with pytest.raises(InputError, match="nothing changed"):
            call(folder)


def test_a_frame_over_the_pixel_limit_and_gif_frames_in_a_folder(tmp_path):
    from cbr.video.reader import Bounds

    frames, truth = episode(seed=2)
    with pytest.raises(InputError, match=r"frame 0000.png is 64 x 64 px, more than 1000 pixels"):
        read_recording(write_folder(frames, tmp_path / "f"), bounds=Bounds(pixels=1000))
    gifs = write_folder(frames, tmp_path / "g", "{:04d}.gif")          # GIF is an image format read
    assert len(read_recording(gifs)) == len(frames)                    # (were skipped: no frame)


def test_fps_is_for_a_folder_and_the_video_flags_go_with_video(tmp_path, toy_library, capsys):
    frames, _ = episode(seed=2)
    video = write_video(frames, tmp_path / "v.avi")
    with pytest.raises(InputError, match=r"plays at its own rate \(10 fps\); fps is for a folder"):
        read_recording(video, fps=3)
    cfg = tmp_path / "toy.yaml"
    cfg.write_text("strategies: {test-histogram: {}}\n")
    imgs = [str(p) for p in sorted(toy_library.rglob("*.png"))[:2]]
    for extra, said in ((("--initial", imgs[0], "--final", imgs[1], "--fps", "5"), "--fps goes with --video"),
                        (("--initial", imgs[0], "--final", imgs[1], "--keyframes", tmp_path / "k.png"),
                         "--keyframes goes with --video"),
                        (("--video", video, "--keyframes", tmp_path / "k.txt"), "must name a .png file"),
                        (("--video", video, "--keyframes", tmp_path / "no" / "k.png"), "folder not found")):
        status, _, err = vcbr(capsys, "retrieve", toy_library, *extra, "--config", cfg)
        assert status == 2 and said in err and len(err.strip().splitlines()) == 1, err
    status, _, err = vcbr(capsys, "segment", toy_library, "--video", video, "--figure", tmp_path / "t.txt",
                          "--config", cfg)
    assert status == 2 and "must name a .png file" in err


def test_retrieve_json_from_a_video_says_which_frames_and_quiet_is_quiet(tmp_path, toy_library, capsys):
    frames, truth = episode(seed=2)
    video = write_video(frames, tmp_path / "v.avi")
    cfg = tmp_path / "toy.yaml"
    cfg.write_text("strategies: {test-histogram: {}, motion: {}}\n")   # motion notes: no action model
    status, out, err = vcbr(capsys, "retrieve", toy_library, "--video", video, "--config", cfg, "--json")
    assert status == 0 and "note: motion" in err, err
    result = json.loads(out)["results"][0]
    assert result["diagnostics"][0].startswith(f"keyframes: S_i = frame {truth[0][0]} "), result["diagnostics"]
    assert (result["keyframes"]["initial"], result["keyframes"]["final"]) == truth[0]
    status, out, err = vcbr(capsys, "-q", "retrieve", toy_library, "--video", video, "--config", cfg)
    assert status == 0 and err == "", err


def test_an_action_model_given_as_a_path_or_out_of_range_is_refused_in_one_line(tmp_path):
    frames, _ = episode(seed=2)
    folder = write_folder(frames, tmp_path / "f")
    with pytest.raises(InputError, match="read a CSV with cbr.library.read_trajectory"):
        find_keyframes(folder, trajectory=str(tmp_path / "log.csv"))
    with pytest.raises(InputError, match=r"within \+-1e\+09"):
        Demonstration.from_video(folder, trajectory=_log(len(frames)) * 1e300)


def test_a_retain_that_fails_leaves_no_keyframes_figure(tmp_path, toy_library, capsys):
    frames, _ = episode(seed=2)
    video = write_video(frames, tmp_path / "v.avi")
    cfg = tmp_path / "toy.yaml"
    cfg.write_text("strategies: {test-histogram: {}}\n")
    args = ("retain", toy_library, "--video", video, "--label", "x", "--id", "twice", "--config", cfg,
            "--keyframes")
    assert vcbr(capsys, *args, tmp_path / "first.png")[0] == 0 and (tmp_path / "first.png").exists()
    status, _, err = vcbr(capsys, *args, tmp_path / "second.png")           # the id is taken
    assert status == 2 and "twice" in err and not (tmp_path / "second.png").exists(), err
