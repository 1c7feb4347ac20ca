"""The viz extra, imported in this one place: matplotlib draws the charts, jinja2 renders the
pages. Without it everything else works (``vcbr evaluate`` without ``--report`` too); asking
for a chart or a page raises one ``ConfigError`` line that says how to install it.
"""

from __future__ import annotations

from typing import Any

from cbr.errors import ConfigError

INSTALL = "pip install 'visual-cbr[viz]'"


def _missing(what: str, exc: ImportError) -> ConfigError:
    return ConfigError(f"{what} needs the viz extra: {INSTALL} ({exc})")


def matplotlib_figure(**kwargs: Any):
    """A new ``matplotlib.figure.Figure`` on its own Agg canvas (no pyplot state, no display)."""
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError as exc:
        raise _missing("drawing charts", exc) from exc
    fig = Figure(**kwargs)
    FigureCanvasAgg(fig)
    return fig


def confusion_display():
    """scikit-learn's ``ConfusionMatrixDisplay`` (it draws with matplotlib)."""
    try:
        import matplotlib  # noqa: F401  - sklearn's own check would raise a plain ImportError
        from sklearn.metrics import ConfusionMatrixDisplay
    except ImportError as exc:
        raise _missing("drawing confusion matrices", exc) from exc
    return ConfusionMatrixDisplay


def templates():
    """The jinja2 environment of cbr/visualisation/templates, autoescaping every page."""
    try:
        import jinja2
    except ImportError as exc:
        raise _missing("writing HTML pages", exc) from exc
    return jinja2.Environment(loader=jinja2.PackageLoader("cbr.visualisation", "templates"),
                              autoescape=True, undefined=jinja2.StrictUndefined,
                              trim_blocks=True, lstrip_blocks=True, keep_trailing_newline=True)


def require() -> None:
    """Raise the ``ConfigError`` now if the extra is missing (before a long evaluation)."""
    matplotlib_figure()
    confusion_display()
    templates()
