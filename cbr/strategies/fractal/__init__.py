"""Fractal strategy: the transformation S_i -> S_f as fractal codes, compared by Tversky's ratio model.

Encoding (paper section 4.1; McGreggor & Goel): at each abstraction level the source image is
cut into a grid of b x b blocks; for every block s the other image is searched for the block d
and the dihedral transform k that minimise the photometric error ||k(s) + c - d||^2, with c the
mean colour shift. Each best match is a code <<sx,sy>,<dx,dy>,k,c>.

Features: every code yields one hashed feature per chosen combination of its fields (source
position S, destination position D, transform K, quantised colour shift C, translation T = D - S).
Two demonstrations compare by Tversky's ratio model on the feature multisets,
f(X & Y) / (f(X & Y) + alpha f(X - Y) + beta f(Y - X)), per level, summed (or max) over levels.
Batch similarity is an inverted index over the hashed features (sorted arrays, searchsorted,
bincount): no Python loop over cases or features.

One module per job:

- ``search``: the block search of one level (one matrix product and an argmin), block sizes;
- ``features``: codes hashed into features;
- ``index``: the per-level index over all cases (dense and rare tiers, hash table, sampling);
- ``query``: a target's f(X & Y) against an index;
- ``strategy``: ``FractalStrategy``, its parameters, encoding, similarity and explanation.

The camera registration of S_f onto S_i is shared with other strategies
(cbr/strategies/registration.py). See docs/fractal.md for each choice where the paper is silent.
"""

from cbr.strategies.fractal.features import FIELDS, code_features, feature_subsets
from cbr.strategies.fractal.index import (CANDIDATE_CASES, IGNORED, FractalIndex, HashTable,
                                      build_index, sampled)
from cbr.strategies.fractal.query import (TargetFeatures, dense_sums, feature_ids, frequent_part,
                                      intersections, rare_part, target_features)
from cbr.strategies.fractal.search import (INVERSE, TRANSFORM_NAMES, TRANSFORM_SETS, derive_block_sizes,
                                       dihedral, one_blas_thread, search_level)
from cbr.strategies.fractal.strategy import FractalStrategy
from cbr.strategies.registration import register_translation   # where it was before the package

__all__ = ["CANDIDATE_CASES", "FIELDS", "IGNORED", "INVERSE", "TRANSFORM_NAMES", "TRANSFORM_SETS",
           "FractalIndex", "FractalStrategy", "HashTable", "TargetFeatures", "build_index",
           "code_features", "dense_sums", "derive_block_sizes", "dihedral", "feature_ids",
           "feature_subsets", "frequent_part", "intersections", "one_blas_thread", "rare_part",
           "register_translation", "sampled", "search_level", "target_features"]
