"""A seeded camera model: the same demonstration seen through another camera (docs/camera.md).

Pure OpenCV / numpy image functions, one per perturbation kind, applied in a fixed order:

| kind | at strength 1 | a camera that ... |
|---|---|---|
| `exposure` | gain U(0.7, 1.3), white balance per channel U(0.9, 1.1), offset U(-20, 20) grey levels | is exposed and white-balanced otherwise |
| `defocus` | Gaussian blur, sigma U(0.4, 1.3) px | is slightly out of focus |
| `pose` | rotation U(-4, 4) degrees, scale U(0.96, 1.04), shift U(-5, 5) px per axis, about the centre | was bumped |
| `perspective` | each corner moved U(-4, 4) px per axis (a homography) | was tilted (not in the default set) |
| `noise` | additive Gaussian sensor noise, sigma 3 grey levels | has a noisier sensor |
| `jpeg` | JPEG compression at quality 60 | compresses its frames |

``strength`` s scales every deviation from the identity linearly (gain 1 +- 0.3 s, sigma
0.4 s .. 1.3 s, quality 100 - 40 s, ...); 0 is the identity. The default set and ranges are those
of the shared acceptance check (``../shared/acceptance/camera.sh``).

Every draw comes from its own random stream, seeded by (seed, the demonstration's key, the
state, the kind): a camera is deterministic per seed, and switching a kind off leaves every
other kind's draws as they were. ``states: independent`` (default, as the acceptance check
does) draws each state's camera separately; ``shared`` uses one camera for both states of a
demonstration (sensor noise stays independent).

>>> cam = Camera.from_dict({"kinds": ["exposure"], "strength": 0.5, "seed": 1})
>>> cam.kinds, cam.strength
(('exposure',), 0.5)
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass, replace
from typing import Any, Mapping

import cv2
import numpy as np

from cbr.case import Case, Demonstration, ImageSource
from cbr.errors import ConfigError

KINDS = ("exposure", "defocus", "pose", "perspective", "noise", "jpeg")
DEFAULT_KINDS = ("exposure", "defocus", "pose", "noise", "jpeg")
STATES = ("independent", "shared")
SUFFIX = "@camera"


# -- the image functions (pure: an image and parameters in, an image out) ----------------------
def exposure(img: np.ndarray, gain: float, balance: np.ndarray, offset: float) -> np.ndarray:
    """Gain x per-channel white balance, plus an offset, clipped to 0..255."""
    x = img.astype(np.float32) * np.float32(gain)
    if img.ndim == 3:
        x *= np.asarray(balance, np.float32)[: img.shape[2]]
    else:
        x *= np.float32(np.mean(balance))
    x += np.float32(offset)
    return np.clip(np.rint(x), 0, 255).astype(np.uint8)


def defocus(img: np.ndarray, sigma: float) -> np.ndarray:
    """Gaussian blur of standard deviation ``sigma`` px (none below 0.05)."""
    if sigma < 0.05:
        return img.copy()
    return cv2.GaussianBlur(img, (0, 0), float(sigma))


def pose(img: np.ndarray, angle: float, scale: float, shift: np.ndarray) -> np.ndarray:
    """A similarity about the image centre: rotation (degrees), scale, then a shift (px);
    borders reflected."""
    h, w = img.shape[:2]
    m = cv2.getRotationMatrix2D((w / 2, h / 2), float(angle), float(scale))
    m[:, 2] += np.asarray(shift, np.float64)
    return cv2.warpAffine(img, m, (w, h), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REFLECT)


def perspective(img: np.ndarray, corners: np.ndarray) -> np.ndarray:
    """A homography moving the four corners (TL, TR, BR, BL) by ``corners`` (4 x 2 px)."""
    h, w = img.shape[:2]
    src = np.float32([[0, 0], [w - 1, 0], [w - 1, h - 1], [0, h - 1]])
    hm = cv2.getPerspectiveTransform(src, src + np.asarray(corners, np.float32))
    return cv2.warpPerspective(img, hm, (w, h), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REFLECT)


def noise(img: np.ndarray, sigma: float, rng: np.random.Generator) -> np.ndarray:
    """Additive Gaussian noise of ``sigma`` grey levels, clipped."""
    if sigma <= 0:
        return img.copy()
    return np.clip(np.rint(img + rng.normal(0.0, sigma, img.shape)), 0, 255).astype(np.uint8)


def jpeg(img: np.ndarray, quality: int) -> np.ndarray:
    """The image after a JPEG encode / decode round trip at ``quality`` (100: unchanged)."""
    if quality >= 100:
        return img.copy()
    ok, buf = cv2.imencode(".jpg", img, [cv2.IMWRITE_JPEG_QUALITY, int(quality)])
    if not ok:   # pragma: no cover - OpenCV encodes any uint8 image
        raise ValueError("JPEG encoding failed")
    out = cv2.imdecode(buf, cv2.IMREAD_UNCHANGED)
    return out


# -- the seeded model --------------------------------------------------------------------------
@dataclass(frozen=True)
class Camera:
    """Which kinds, how strong, which seed; ``apply`` perturbs one image, ``demonstration`` both."""

    kinds: tuple[str, ...] = DEFAULT_KINDS
    strength: float = 1.0
    seed: int = 2026
    states: str = "independent"

    def __post_init__(self) -> None:
        object.__setattr__(self, "kinds", tuple(self.kinds))
        bad = [k for k in self.kinds if k not in KINDS]
        if bad or not self.kinds:
            raise ConfigError(f"camera.kinds: unknown kind(s) {bad}; valid: {', '.join(KINDS)}"
                              if bad else "camera.kinds must name at least one kind")
        if not (isinstance(self.strength, (int, float)) and not isinstance(self.strength, bool)
                and 0 <= float(self.strength) <= 3 and np.isfinite(self.strength)):
            raise ConfigError(f"camera.strength must be a number in [0, 3], not {self.strength!r}")
        if not isinstance(self.seed, int) or isinstance(self.seed, bool) or self.seed < 0:
            raise ConfigError(f"camera.seed must be an integer >= 0, not {self.seed!r}")
        if self.states not in STATES:
            raise ConfigError(f"camera.states must be one of {', '.join(STATES)}, not {self.states!r}")

    @classmethod
    def from_dict(cls, doc: Any, source: str = "<protocol>") -> "Camera":
        if doc is True or doc is None:
            return cls()
        if not isinstance(doc, Mapping):
            raise ConfigError(f"{source}: camera must be a mapping (kinds, strength, seed, states)")
        unknown = set(doc) - {"kinds", "strength", "seed", "states"}
        if unknown:
            raise ConfigError(f"{source}: camera: unknown key(s) {sorted(unknown)}; valid: kinds, "
                              "seed, states, strength")
        kinds = doc.get("kinds", list(DEFAULT_KINDS))
        if isinstance(kinds, str):
            kinds = [kinds]
        if not isinstance(kinds, list):
            raise ConfigError(f"{source}: camera.kinds must be a list of kinds")
        try:
            return cls(tuple(kinds), doc.get("strength", 1.0), doc.get("seed", 2026),
                       doc.get("states", "independent"))
        except ConfigError as exc:
            raise ConfigError(f"{source}: {exc}") from None

    def to_dict(self) -> dict[str, Any]:
        return {"kinds": list(self.kinds), "strength": self.strength, "seed": self.seed,
                "states": self.states}

    def with_kinds(self, kinds: tuple[str, ...]) -> "Camera":
        return replace(self, kinds=tuple(kinds))

    @property
    def tag(self) -> str:
        """A short name: the kinds (``all`` for the default set), strength when not 1."""
        kinds = "all" if set(self.kinds) == set(DEFAULT_KINDS) else "+".join(self.kinds)
        return kinds + (f"@{self.strength:g}" if self.strength != 1 else "")

    def _rng(self, key: str, state: int, kind: str) -> np.random.Generator:
        parts = [self.seed, zlib.crc32(key.encode()), state, KINDS.index(kind)]
        return np.random.default_rng(np.random.SeedSequence(parts))

    def draw(self, key: str, state: int) -> dict[str, dict[str, Any]]:
        """The parameters of each configured kind for one image (``state`` 0: S_i, 1: S_f)."""
        s = float(self.strength)
        geo_state = state if self.states == "independent" else 0
        out: dict[str, dict[str, Any]] = {}
        for kind in self.kinds:
            r = self._rng(key, state if kind == "noise" else geo_state, kind)
            if kind == "exposure":
                out[kind] = {"gain": 1 + s * r.uniform(-0.3, 0.3),
                             "balance": 1 + s * r.uniform(-0.1, 0.1, 3),
                             "offset": s * r.uniform(-20, 20)}
            elif kind == "defocus":
                out[kind] = {"sigma": s * r.uniform(0.4, 1.3)}
            elif kind == "pose":
                out[kind] = {"angle": s * r.uniform(-4, 4), "scale": 1 + s * r.uniform(-0.04, 0.04),
                             "shift": s * r.uniform(-5, 5, 2)}
            elif kind == "perspective":
                out[kind] = {"corners": s * r.uniform(-4, 4, (4, 2))}
            elif kind == "noise":
                out[kind] = {"sigma": 3.0 * s, "rng": r}
            elif kind == "jpeg":
                out[kind] = {"quality": int(round(min(100.0, max(5.0, 100 - 40 * s))))}
        return out

    def apply(self, img: np.ndarray, key: str, state: int = 0) -> np.ndarray:
        """One image through this camera (``key`` names the demonstration, e.g. its case id)."""
        p = self.draw(key, state)
        out = img
        for kind, fn in (("exposure", exposure), ("defocus", defocus), ("pose", pose),
                         ("perspective", perspective), ("noise", noise), ("jpeg", jpeg)):
            if kind in p:
                out = fn(out, **p[kind])
        return out if out is not img else img.copy()

    def demonstration(self, case: Demonstration, key: str | None = None) -> Demonstration:
        """A copy of a demonstration (a Case stays a Case, its id suffixed ``@camera``) whose two
        images went through this camera; labels, metadata and trajectory unchanged."""
        key = key if key is not None else (case.id if isinstance(case, Case) else case.digest())
        initial = ImageSource(self.apply(case.initial.image, key, 0))
        final = ImageSource(self.apply(case.final.image, key, 1))
        if isinstance(case, Case):
            return Case(initial, final, list(case.objects), dict(case.object_features),
                        dict(case.parameters), case.trajectory, id=case.id + SUFFIX,
                        label=case.label, group=case.group, metadata=dict(case.metadata))
        return Demonstration(initial, final, list(case.objects), dict(case.object_features),
                             dict(case.parameters), case.trajectory)


def sheet(img: np.ndarray, camera: Camera, key: str, state: int = 0) -> np.ndarray:
    """A figure: the image, then through each of the camera's kinds alone, then through all of
    them, each captioned (docs/camera.md shows one)."""
    tiles = [("as recorded", img)] + [(k, camera.with_kinds((k,)).apply(img, key, state))
                                      for k in camera.kinds] + [(f"all {len(camera.kinds)} kinds", camera.apply(img, key, state))]
    out = []
    for caption, tile in tiles:
        tile = tile if tile.ndim == 3 else cv2.cvtColor(tile, cv2.COLOR_GRAY2BGR)
        band = np.full((22, tile.shape[1], 3), 255, np.uint8)
        cv2.putText(band, caption, (6, 16), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 1, cv2.LINE_AA)
        out.append(np.vstack([band, tile]))
    cols = 4
    while len(out) % cols:
        out.append(np.full_like(out[0], 255))
    rows = [np.hstack(out[i:i + cols]) for i in range(0, len(out), cols)]
    return np.vstack(rows)


if __name__ == "__main__":   # python -m cbr.evaluation.camera LIBRARY CASE_ID OUT.png [SEED]
    import sys

    from cbr.library import load_library

    if len(sys.argv) < 4:
        sys.exit("usage: python -m cbr.evaluation.camera LIBRARY CASE_ID OUT.png [SEED]")
    _, cases = load_library(sys.argv[1])
    case = next(c for c in cases if c.id == sys.argv[2])
    cam = Camera(kinds=KINDS, seed=int(sys.argv[4]) if len(sys.argv) > 4 else 2026)
    cv2.imwrite(sys.argv[3], sheet(case.initial.image, cam, case.id, 0))
