"""The JSON the service answers with: pydantic models, so /docs documents every field."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field


class ErrorOut(BaseModel):
    detail: str = Field(description="What was wrong, in one line")


class HealthOut(BaseModel):
    """Answered without the token: nothing here names a path, a case or a label."""

    status: Literal["ok", "degraded", "unavailable"] = Field(
        "ok", description="degraded: some cases are set aside (GET /info lists them and why); retrievals go on "
        "without them. unavailable (status 503): retrievals would fail, e.g. the Dask cluster holding the "
        "shards does not answer")
    cases: int = Field(description="Cases in the memory (those set aside not counted)")
    skipped: int | None = Field(None, description="Cases of the manifest set aside: they cannot be read or "
                                "encoded (left out when the service needs a token and none was sent)")
    reason: str | None = Field(None, description="Why unavailable (left out without the token)")


class IndexInfo(BaseModel):
    segments: int = Field(description="Prepared index segments (cbr/segments.py)")
    rows: int = Field(description="Rows over all segments, tombstones included")
    alive: int = Field(description="Rows that are cases of the memory")
    loaded_from_disk: bool = Field(description="Whether the index was loaded from .vcbr-index/")


class StrategyInfo(BaseModel):
    name: str
    version: str
    params: dict[str, Any]
    index: IndexInfo


class AbstainInfo(BaseModel):
    alpha: float = Field(description="Abstention rate chosen beforehand (cbr/novelty.py)")
    strategies: list[str] = Field(description="Voting strategies")
    min_similarity: dict[str, float] = Field(description="Raw score floors per strategy")


class ConfigInfo(BaseModel):
    source: str | None = Field(description="The config file")
    combine: str = Field(description="How strategy scores combine")
    selector: str | None = Field(description="Selector kind, when one is configured")
    reuse: str | None = Field(description="Reuse method, when one is configured")
    abstain: AbstainInfo | None = Field(description="When the memory abstains; null: never")


class CacheInfo(BaseModel):
    path: str | None = Field(description="The SQLite representation cache")
    representations: int = Field(description="Cached representations (every strategy, targets too)")
    index_dir: str | None = Field(description="Where prepared indexes are saved")
    index_files: int
    index_bytes: int


class LimitsInfo(BaseModel):
    max_body_bytes: int
    max_pixels: int
    max_k: int
    max_batch: int
    work_bytes: int = Field(description="Decoded images that the requests in flight may hold together")
    max_video_frames: int = Field(description="Frames a recording in the `video` field may have")
    max_video_seconds: float = Field(description="Seconds a recording in the `video` field may last")


class KeptInfo(BaseModel):
    count: int = Field(description="Retrievals kept for reuse, revise and explain")
    bytes: int = Field(description="What they hold (the uploaded images as sent, and an estimate of the rest)")
    max_count: int = Field(description="--keep")
    max_bytes: int = Field(description="--keep-mb, in bytes: the oldest are forgotten first")
    evicted: int = Field(description="Retrievals forgotten since the start")


class InfoOut(BaseModel):
    library: str = Field(description="The library's name")
    path: str | None = Field(description="The library folder")
    version: str = Field(description="visual-cbr version")
    cases: int
    labels: dict[str, int] = Field(description="Cases per label")
    strategies: list[StrategyInfo]
    config: ConfigInfo
    cache: CacheInfo
    limits: LimitsInfo
    kept: KeptInfo
    skipped: dict[str, str] = Field(description="Cases set aside (they cannot be read or encoded): id -> why")
    auth: bool = Field(description="Whether requests need a bearer token")
    uptime_s: float
    refreshes: int = Field(description="Times a read found the manifest changed (by another process) and re-read it")


class ImagesOut(BaseModel):
    initial: str = Field(description="URL of the initial-state image S_i")
    final: str = Field(description="URL of the final-state image S_f")


class CaseOut(BaseModel):
    id: str
    label: str
    group: str | None = None
    objects: list[str] = []
    metadata: dict[str, Any] = Field(default_factory=dict, description="Free metadata of the case")
    has_trajectory: bool = Field(description="Whether the case has an action model to reuse")
    url: str = Field(description="URL of this case")
    images: ImagesOut


class CaseListOut(BaseModel):
    total: int = Field(description="Cases matching the filter")
    offset: int
    limit: int
    cases: list[CaseOut]


class DeletedOut(BaseModel):
    id: str = Field(description="The id removed")
    removed: CaseOut | None = Field(description="The case as it was; null when the id named a "
                                    "manifest entry that was refused (GET /info 'skipped'), not a case")
    cases: int = Field(description="Cases left in the memory")


class CasePatch(BaseModel):
    """A label and/or metadata merged into the case's (a key set to null is removed)."""

    model_config = ConfigDict(extra="forbid")
    label: str | None = None
    metadata: dict[str, Any] | None = None


class CandidateOut(BaseModel):
    rank: int
    id: str
    label: str
    score: float = Field(description="Combined score (the config's fusion)")
    scores: dict[str, float] = Field(description="Every strategy's own raw score")
    url: str = Field(description="URL of the case")
    images: ImagesOut


class StrategyBestOut(BaseModel):
    id: str
    label: str
    score: float = Field(description="The strategy's own raw score of this case")
    rank: int | None = Field(description="Its rank in the combined answer; null when it is not among the k")
    url: str = Field(description="URL of the case")
    images: ImagesOut


class StrategyOut(BaseModel):
    name: str
    weight: float | None = Field(description="Its weight in the combination for this target (the "
                                 "selector's, or the config's); null when the fusion gave it none")
    best: StrategyBestOut | None = Field(description="Its own top case, by its score alone; null when it "
                                         "scored no case")


class RetrievalOut(BaseModel):
    retrieval_id: str = Field(description="Refers to this retrieval in /reuse, /revise, /retrievals/{id}/explain")
    label: str | None = Field(description="The answer: the best case's label, null when abstained")
    abstained: bool = Field(description="The target is too far from every case (docs/serve.md)")
    abstain_reason: str = Field(description="Why, when abstained")
    novelty: dict[str, float] = Field(description="Per strategy: share of the library's own nearest-case "
                                                   "scores at or below the target's best score (small = novel)")
    k: int
    strategy: str | None = Field(description="The one strategy ranked by, when asked for")
    candidates: list[CandidateOut] = Field(description="Best first")
    confidence: float | None = Field(None, description="How likely the answer is right, in [0, 1]; null when "
                                     "the memory gives none")
    strategies: list[StrategyOut] = Field(description="Per strategy, in the config's order: its weight in the "
                                          "combination and its own top case with its score")
    strategy_best: dict[str, str] = Field(description="Each strategy's own top-1 case id (also in strategies)")
    weights: dict[str, float] = Field(description="Strategy weights fusion used (also in strategies)")
    signals: dict[str, float] = Field(description="The meta-selector's signals of the target")
    diagnostics: list[str] = Field(description="Strategies' notes on the target")
    keyframes: dict[str, Any] | None = Field(None, description="With a video: the frames chosen as S_i and "
                                             "S_f (initial, final, their seconds, n_frames, fps, change) and "
                                             "why (reason)")


class BatchOut(BaseModel):
    results: list[RetrievalOut] = Field(description="One retrieval per target, in the order sent")


class ReuseIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    retrieval_id: str
    rank: int = Field(1, ge=1, description="Which candidate's action model (1 = best)")


class ReuseOut(BaseModel):
    retrieval_id: str
    rank: int
    case_id: str
    trajectory: list[list[float]] = Field(description="The action model in the target's frame, one row per step")
    transform: list[list[float]] = Field(description="2 x 3 transform, case initial image -> target initial image")
    inliers: int
    estimated: bool = Field(description="False: no transform could be trusted, the identity was used")
    reason: str


class ReviseIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    retrieval_id: str
    label: str | None = Field(None, description="The target's true label")
    correct: bool | None = Field(None, description="Whether the retrieval was right (instead of a label)")
    retain_as: str | None = Field(None, description="Retain the labelled target as a new case with this id")


class ReviseOut(BaseModel):
    retrieval_id: str
    correct: bool
    feedback_records: int = Field(description="revise() records in the library's feedback log")
    retained: CaseOut | None = Field(description="The new case, when retain_as was given")


class FigureOut(BaseModel):
    name: str
    caption: str
    url: str
    counts: dict[str, int] = Field(description="What was drawn (matches, arrows, codes)")


class ExplainOut(BaseModel):
    retrieval_id: str
    case_id: str = Field(description="The case explained (the best candidate)")
    page: str = Field(description="URL of the explanation page (index.html)")
    figures: list[FigureOut]
