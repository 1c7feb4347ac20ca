"""Demonstrations from recordings: S_i and S_f of one skill, or the spans of several (core).

One job: read a recording (a video file OpenCV decodes, or a folder of frames; reader.py,
bounded), measure motion and the demonstrator's presence over it (motion.py, vectorised), and
choose keyframes (keyframes.py) or cut it into skills (segment.py), each choice explained or
refused in one line. It imports no other part of visual-cbr but errors and files, so the case
model can delegate to it (``Demonstration.from_video``). docs/video.md says how the choices are
made.

>>> import numpy as np
>>> from cbr.video import analyse
>>> frames = np.zeros((12, 32, 32, 3), np.uint8); frames[5:, 10:20, 10:20] = 200
>>> [(r.start, r.end) for r in analyse(frames).rests]
[(0, 4), (5, 11)]
"""

from cbr.video.keyframes import Keyframes, find_keyframes
from cbr.video.motion import Motion, Rest, analyse
from cbr.video.reader import Recording, read_recording
from cbr.video.segment import Segmentation, Span, segment

__all__ = ["Keyframes", "Motion", "Recording", "Rest", "Segmentation", "Span", "analyse",
           "find_keyframes", "read_recording", "segment"]
