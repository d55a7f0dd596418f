"""An LTS shown as its picture in Jupyter: registered with IPython's display formatters by type name.

The model knows no picture code (it sits below report/ in the layers), so it has no `_repr_svg_`; the
facade (fsmlang/__init__.py) calls `register` when it is imported inside an IPython shell, and
`%load_ext fsmlang.report.notebook` does the same in a shell started after fsmlang was imported.
"""

from __future__ import annotations

from typing import Any

from ..model.lts import LTS
from .picture import picture


def lts_svg(lts: LTS) -> str:
    """The SVG picture of `lts`: Graphviz's layout when installed, else networkx + matplotlib."""
    return picture(lts, "svg").decode("utf-8")


def register(shell: Any) -> None:
    """Make `shell` (an IPython InteractiveShell) display every LTS as `lts_svg` draws it."""
    svg = shell.display_formatter.formatters["image/svg+xml"]
    svg.for_type_by_name(LTS.__module__, LTS.__qualname__, lts_svg)


load_ipython_extension = register  # the name IPython's %load_ext calls
