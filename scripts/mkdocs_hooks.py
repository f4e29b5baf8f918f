"""MkDocs hook of the docs site: the configuration reference, generated from the pydantic models at build time.

``docs/configuration.md`` holds the marker ``<!-- config-reference -->``; on each build it is replaced by one table
per section of ``egoagent.config.Config`` (every key, its type, default and description), walked from the models
themselves, so the page cannot drift from the code. ``python scripts/mkdocs_hooks.py`` prints the same markdown.
"""

from __future__ import annotations

import json
import re
import sys
import types
import typing
from pathlib import Path
from typing import Any

from pydantic import BaseModel
from pydantic.fields import FieldInfo

MARKER = "<!-- config-reference -->"


def _type_name(annotation: Any) -> str:
    """A field's type as a reader writes it: ``int``, ``list[str] | None``, ``"pool" | "ray"``."""
    if annotation is None or annotation is type(None):
        return "None"
    origin = typing.get_origin(annotation)
    if origin is typing.Literal:
        return " | ".join(json.dumps(a) for a in typing.get_args(annotation))
    if origin in (typing.Union, types.UnionType):
        return " | ".join(_type_name(a) for a in typing.get_args(annotation))
    if origin is not None:
        args = ", ".join(_type_name(a) for a in typing.get_args(annotation))
        return f"{getattr(origin, '__name__', str(origin))}[{args}]"
    if isinstance(annotation, type):
        return annotation.__name__
    return str(annotation).replace("typing.", "")


def _bounds(field: FieldInfo) -> str:
    """The numeric bounds pydantic checks (``>= 0``, ``<= 1``), as one short note."""
    signs = {"ge": ">=", "gt": ">", "le": "<=", "lt": "<"}
    out = []
    for m in field.metadata:
        for attr, sign in signs.items():
            v = getattr(m, attr, None)
            if v is not None:
                out.append(f"{sign} {v:g}" if isinstance(v, float) else f"{sign} {v}")
    return ", ".join(out)


def _default(field: FieldInfo) -> str:
    value = field.get_default(call_default_factory=True)
    if isinstance(value, BaseModel):
        value = value.model_dump(mode="json")
    return json.dumps(value, ensure_ascii=False)


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _code(text: str) -> str:
    """A value as code in a table cell; a pipe inside a code span would end the cell, so it goes between spans."""
    return " \\| ".join(f"`{part.strip()}`" for part in text.split(" | "))


def _rows(model: type[BaseModel], prefix: str) -> list[tuple[str, str, str, str]]:
    rows: list[tuple[str, str, str, str]] = []
    for name, field in model.model_fields.items():
        key = f"{prefix}.{name}"
        ann = field.annotation
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            rows.extend(_rows(ann, key))
            continue
        kind = _type_name(ann)
        bounds = _bounds(field)
        if bounds:
            kind = f"{kind} ({bounds})"
        rows.append((key, kind, _default(field), field.description or ""))
    return rows


def config_reference() -> str:
    """Markdown: for each section of ``Config``, its docstring and a table of its keys."""
    root = Path(__file__).resolve().parent.parent
    if str(root) not in sys.path:
        sys.path.insert(0, str(root))
    from egoagent.config import Config

    parts: list[str] = []
    for section, field in Config.model_fields.items():
        model = field.annotation
        assert isinstance(model, type) and issubclass(model, BaseModel), section
        parts.append(f"### `{section}`\n")
        doc = (model.__doc__ or "").strip()
        if doc and not doc.startswith("Usage docs:"):  # pydantic's own BaseModel docstring
            parts.append(re.sub(r"\s+", " ", doc) + "\n")
        parts.append("| key | type | default | description |\n| --- | --- | --- | --- |")
        for key, kind, default, desc in _rows(model, section):
            parts.append(f"| `{key}` | {_code(kind)} | {_code(default)} | {_cell(desc)} |")
        parts.append("")
    return "\n".join(parts)


def on_page_markdown(markdown: str, page: Any, **kwargs: Any) -> str:  # MkDocs hook
    if MARKER in markdown:
        return markdown.replace(MARKER, config_reference())
    return markdown


if __name__ == "__main__":
    print(config_reference())
