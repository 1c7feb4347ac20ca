"""The documents that list the strategies name every registered one: the list is checked against
the registry (``cbr.registry.available``), so a new strategy cannot be left out of them."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from cbr.registry import STRATEGIES, available

REPO = Path(__file__).resolve().parent.parent


def built_in_strategies() -> list[str]:
    """The strategies visual-cbr itself registers (a test plugin, tests/conftest.py's
    test-histogram, or another installed package's are not documented here)."""
    return sorted(name for name, ep in available(STRATEGIES).items()
                  if ep.dist is not None and ep.dist.name == "visual-cbr")


def section(text: str, heading: str) -> str:
    """The Markdown section under ``heading`` (up to the next heading of the same or a higher level)."""
    level = len(heading) - len(heading.lstrip("#"))
    start = text.index(heading + "\n")
    end = re.search(rf"^#{{1,{level}}} ", text[start + len(heading):], flags=re.M)
    return text[start: start + len(heading) + end.start()] if end else text[start:]


def _strategies_docstring() -> str:
    import cbr.strategies as strategies

    return strategies.__doc__ or ""


# Each document that lists the strategies, and the part of it that holds the list.
LISTS = {
    "docs/architecture.md": lambda: (REPO / "docs" / "architecture.md").read_text(),
    "README.md (Documentation)": lambda: section((REPO / "README.md").read_text(), "## Documentation"),
    "cbr/strategies/__init__.py (docstring)": _strategies_docstring,
    "docs/configuration.md (strategies)": lambda: section((REPO / "docs" / "configuration.md").read_text(),
                                                          "## `strategies`"),
}


def test_the_registry_holds_the_built_in_strategies():
    assert {"fractal", "sift-matching", "sift-transformation", "change-flow"} <= set(built_in_strategies())
    assert "test-histogram" not in built_in_strategies()


@pytest.mark.parametrize("strategy", built_in_strategies())
@pytest.mark.parametrize("document", sorted(LISTS))
def test_each_document_listing_the_strategies_names_every_registered_one(document, strategy):
    """The name itself, not a page's path (docs/fractal.md does not name fractal)."""
    text = LISTS[document]()
    assert re.search(rf"(?<![\w/.-]){re.escape(strategy)}(?![\w-]|\.md)", text), \
        f"{document} does not name the registered strategy {strategy!r}"
