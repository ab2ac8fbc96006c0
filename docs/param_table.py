"""Sphinx directive ``.. parameter-table:: module.Class``: a table of a class's parameters.

One row per parameter of ``Class.__init__``: its name, its default (from the signature, so the
table cannot drift from the code) and its description (from the numpydoc ``Parameters``
section of the class docstring: what the parameter does, the reason for its default and a link
to the page that holds the measurements, ``docs/defaults.rst``). A description is one
paragraph; its lines are joined.
"""

from __future__ import annotations

import importlib
import inspect
from typing import Any

from docutils.parsers.rst import directives
from numpydoc.docscrape import NumpyDocString
from sphinx.util.docutils import SphinxDirective


def _resolve(path: str) -> Any:
    module, _, name = path.rpartition(".")
    return getattr(importlib.import_module(module), name)


def _description(lines: list[str]) -> str:
    return " ".join(s.strip() for s in lines).strip()


_PLAIN = (str, int, float, bool, type(None))


def _default(param: inspect.Parameter) -> str:
    if param.kind is inspect.Parameter.VAR_KEYWORD:
        return ""
    if param.default is inspect.Parameter.empty:
        return "(required)"
    value = param.default
    if isinstance(value, tuple) and not all(isinstance(v, _PLAIN) for v in value):
        return "``(" + ", ".join(_call(v) for v in value) + ")``"
    if isinstance(value, (*_PLAIN, tuple)):
        return f"``{value!r}``"
    return f"``{_call(value)}``"


def _call(value: Any) -> str:
    """``Name()`` for an operator object, its repr for a plain value."""
    return repr(value) if isinstance(value, _PLAIN) else f"{type(value).__name__}()"


class ParameterTable(SphinxDirective):
    """Render the parameter table of the class named by the directive's argument."""

    required_arguments = 1
    option_spec = {"caption": directives.unchanged}

    def run(self) -> list[Any]:
        cls = _resolve(self.arguments[0])
        # rebuild the page when the docstring or the signature changes
        self.env.note_dependency(inspect.getfile(cls))
        doc = NumpyDocString(inspect.getdoc(cls) or "")
        described = {}
        for p in doc["Parameters"]:
            for name in p.name.split(","):
                described[name.strip().lstrip("*")] = _description(p.desc)
        sig = inspect.signature(cls.__init__)
        caption = self.options.get("caption", f"Parameters of ``{cls.__name__}``")
        lines = [f".. list-table:: {caption}", "   :header-rows: 1", "   :widths: 16 18 66", "",
                 "   * - parameter", "     - default", "     - meaning"]
        for name, param in sig.parameters.items():
            if name == "self":
                continue
            star = "**" if param.kind is inspect.Parameter.VAR_KEYWORD else ""
            shown = f"``{star}{name}``"
            desc = described.get(name, "").replace("\n", " ")
            lines += [f"   * - {shown}", f"     - {_default(param)}", f"     - {desc}"]
        return self.parse_text_to_nodes("\n".join(lines))


def setup(app: Any) -> dict[str, Any]:
    """Register the directive."""
    app.add_directive("parameter-table", ParameterTable)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
