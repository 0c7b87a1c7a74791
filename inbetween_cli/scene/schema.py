"""JSON Schemas generated from the pydantic models (``make schemas``)."""

from __future__ import annotations

import json

from .model import Scene


def scene_schema_text() -> str:
    """The scene file's JSON Schema as stable, indented text."""
    schema = Scene.model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    return json.dumps(schema, indent=2, sort_keys=True, ensure_ascii=False) + "\n"


def report_schema_text() -> str:
    """``report.json``'s JSON Schema as stable, indented text."""
    from ..report import Report

    schema = Report.model_json_schema(by_alias=True)
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    return json.dumps(schema, indent=2, sort_keys=True, ensure_ascii=False) + "\n"
