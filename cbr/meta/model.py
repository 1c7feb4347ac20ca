"""The learned selector's model: per strategy, a logistic model of P(its top-1 is right | signals).

``LearnedSelector`` holds the standardisation and coefficients, gives weights from a target's
signals, and reads and writes the model file (JSON with a checksum, never pickle);
``load_learned`` opens the file a config names. Fitting it is meta.learn's job.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from cbr.errors import ConfigError
from cbr.files import load_json, read_file
from cbr.meta.ranking import ranking_names
from cbr.meta.rules import output_weights
from cbr.meta.signals import SIGNALS

MODEL_FORMAT = "visual-cbr/learned-selector"
MAX_MODEL_BYTES = 1 << 22
MAX_MODEL_DEPTH = 32


def learned_features(strategies: Sequence[str]) -> list[str]:
    """What the learned selector reads: the image signals, then each strategy's ranking signals."""
    return list(SIGNALS) + ranking_names(strategies)


@dataclass
class LearnedSelector:
    """Per strategy, a logistic model of P(its top-1 is right | the target's signals)."""

    strategies: list[str]
    mean: np.ndarray
    scale: np.ndarray
    coef: np.ndarray          # (strategies, features)
    intercept: np.ndarray     # (strategies,)
    output: str = "weights"
    meta: dict[str, Any] = field(default_factory=dict)
    power: float = 1.0        # weights = p ** power: 1 keeps the probabilities, large ~ pick

    @property
    def features(self) -> list[str]:
        return learned_features(self.strategies)

    def probabilities(self, x: np.ndarray) -> np.ndarray:
        """(n, strategies) probabilities for an (n, features) matrix."""
        z = ((np.atleast_2d(x) - self.mean) / self.scale) @ self.coef.T + self.intercept
        return 1.0 / (1.0 + np.exp(-z))

    def weights_from_signals(self, signals: Mapping[str, float]) -> dict[str, float]:
        p = self.probabilities(np.array([[signals[s] for s in self.features]]))[0] ** self.power
        return output_weights(dict(zip(self.strategies, p.tolist())), self.output)

    # -- the model file: JSON with a checksum, never pickle ------------------------------------
    def to_json(self) -> str:
        payload = {"format": MODEL_FORMAT, "version": 1, "features": self.features,
                   "strategies": self.strategies, "output": self.output,
                   "scaler": {"mean": self.mean.tolist(), "scale": self.scale.tolist()},
                   "models": {s: {"coef": self.coef[i].tolist(), "intercept": float(self.intercept[i])}
                              for i, s in enumerate(self.strategies)},
                   "meta": self.meta}
        body = json.dumps(payload, sort_keys=True)
        return json.dumps({"sha256": hashlib.sha256(body.encode()).hexdigest(), "payload": payload},
                          indent=1, sort_keys=True)

    def save(self, path: str | Path) -> None:
        Path(path).write_text(self.to_json(), encoding="utf-8")

    @classmethod
    def load(cls, path: str | Path, output: str | None = None) -> "LearnedSelector":
        path = Path(path)
        if not os.path.exists(path):
            raise ConfigError(f"selector model not found: {path} (make one with vcbr meta fit)")
        if path.is_file() and path.stat().st_size > MAX_MODEL_BYTES:
            raise ConfigError(f"{path}: not a selector model file (larger than {MAX_MODEL_BYTES} bytes)")
        # a regular file only (a FIFO or a device is refused before it is read), read bounded,
        # its JSON nesting checked before it is parsed (cbr/files.py)
        data = read_file(path, MAX_MODEL_BYTES, "selector model", ConfigError)
        try:
            doc = load_json(data.decode("utf-8"), MAX_MODEL_BYTES, MAX_MODEL_DEPTH, str(path), ConfigError)
        except (UnicodeDecodeError, ConfigError) as exc:
            reason = "not UTF-8" if isinstance(exc, UnicodeDecodeError) else str(exc)[len(str(path)) + 2:]
            raise ConfigError(f"{path}: not a selector model file (corrupt JSON: {reason})") from None
        try:
            payload = doc["payload"]
            body = json.dumps(payload, sort_keys=True)
            if hashlib.sha256(body.encode()).hexdigest() != doc["sha256"]:
                raise ConfigError(f"{path}: the model file is corrupted (checksum mismatch)")
            if payload["format"] != MODEL_FORMAT or payload["version"] != 1:
                raise ConfigError(f"{path}: not a visual-cbr selector model (format {payload.get('format')!r})")
            strategies = list(payload["strategies"])
            features = learned_features(strategies)
            if payload["features"] != features and not _older(payload["features"], features):
                raise ConfigError(f"{path}: the model was trained on other signals; fit it again")
            coef = np.array([payload["models"][s]["coef"] for s in strategies], dtype=np.float64)
            intercept = np.array([payload["models"][s]["intercept"] for s in strategies], dtype=np.float64)
            mean = np.array(payload["scaler"]["mean"], dtype=np.float64)
            scale = np.array(payload["scaler"]["scale"], dtype=np.float64)
            nf = len(payload["features"])
            if coef.shape != (len(strategies), nf) or mean.shape != (nf,) or scale.shape != (nf,) \
                    or intercept.shape != (len(strategies),):
                raise ConfigError(f"{path}: the model file has arrays of the wrong shape")
            if not all(np.isfinite(a).all() for a in (coef, intercept, mean, scale)) or \
                    (scale <= 0).any():
                raise ConfigError(f"{path}: the model file holds NaN, infinite or non-positive "
                                  "scale values; fit it again")
            if payload.get("output", "weights") not in ("weights", "pick"):
                raise ConfigError(f"{path}: output must be weights or pick")
        except (KeyError, TypeError, ValueError, AttributeError) as exc:
            raise ConfigError(f"{path}: the model file is incomplete or corrupted ({exc!r})"[:300]) from None
        if payload["features"] != features:   # fitted before some signals existed: they weigh 0
            at = [features.index(f) for f in payload["features"]]
            full = np.zeros((len(strategies), len(features)))
            full[:, at] = coef
            coef = full
            m, sc = np.zeros(len(features)), np.ones(len(features))
            m[at], sc[at] = np.array(payload["scaler"]["mean"], float), np.array(payload["scaler"]["scale"], float)
            mean, scale = m, sc
        return cls(strategies, mean, scale, coef, intercept, output or payload.get("output", "weights"),
                   dict(payload.get("meta") or {}))

    def describe(self) -> str:
        lines = [f"learned selector: {len(self.strategies)} strategies, {len(self.features)} signals, "
                 f"output {self.output}"]
        for k, v in self.meta.items():
            if k == "fitted_on" and isinstance(v, dict):
                v = f"{v.get('library')} ({v.get('cases')} cases; {len(v.get('digests') or ())} recorded by content)"
            lines.append(f"  {k}: {v}")
        lines.append("  coefficients (standardised signals; positive = more likely right):")
        lines.append("    " + " " * 32 + "".join(f"{s[:12]:>13}" for s in self.strategies))
        for j, sig in enumerate(self.features):
            lines.append(f"    {sig:<32}" + "".join(f"{self.coef[i, j]:13.3f}" for i in range(len(self.strategies))))
        lines.append(f"    {'intercept':<32}" + "".join(f"{b:13.3f}" for b in self.intercept))
        return "\n".join(lines)


def load_learned(spec: Mapping[str, Any], strategies: Sequence[str],
                 base_dir: str | Path | None) -> list["LearnedSelector"]:
    """The model file(s) of ``selector.model`` (a path or a list of paths), each checked."""
    out = []
    for name in ([spec["model"]] if isinstance(spec["model"], str) else spec["model"]):
        model = Path(name)
        if not model.is_absolute() and base_dir is not None:
            model = Path(base_dir) / model
        inner = LearnedSelector.load(model, spec.get("output"))
        if inner.strategies != list(strategies):
            raise ConfigError(f"{model}: fitted for strategies {inner.strategies}, the config has "
                              f"{list(strategies)}; fit it with this config")
        inner.power = float(spec.get("power", 1.0))
        out.append(inner)
    return out


def _older(saved: Sequence[str], features: Sequence[str]) -> bool:
    """Whether a model's signals are the current ones minus some added since (in order)."""
    return len(saved) < len(features) and set(saved) <= set(features) and \
        [f for f in features if f in set(saved)] == list(saved)


#: at most this many case digests record what a model was fitted on (the first in sorted order)
FINGERPRINT_CASES = 2000


def fitted_on(name: str, digests: Sequence[str]) -> dict[str, Any]:
    """What a model records of the library it was fitted on: its name, its case count and a
    fixed sample of its cases' content digests (12 hex digits each: what the images are, not
    what the cases are called)."""
    short = sorted({d[:12] for d in digests})
    return {"library": name, "cases": len(digests), "digests": short[:FINGERPRINT_CASES]}


def shared_cases(record: Mapping[str, Any], digests: Sequence[str]) -> tuple[int, int] | None:
    """(how many of the recorded cases a library holding ``digests`` has, how many were
    recorded); None for a model that recorded nothing."""
    recorded = set(record.get("digests") or ())
    if not recorded:
        return None
    return len(recorded & {d[:12] for d in digests}), len(recorded)


def same_library(record: Mapping[str, Any], digests: Sequence[str]) -> bool:
    """Whether a library holding ``digests`` is the one ``record`` (``fitted_on``) describes: at
    least half of the recorded cases are in it, images and all (retains and removals change little)."""
    shared = shared_cases(record, digests)
    return shared is None or shared[0] >= 0.5 * shared[1]


def logit(p: float) -> float:
    p = min(max(p, 1e-3), 1 - 1e-3)
    return math.log(p / (1 - p))
