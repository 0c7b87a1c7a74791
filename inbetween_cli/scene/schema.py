"""JSON Schemas generated from the pydantic models (``make schemas``)."""

from __future__ import annotations

import json

from .model import Scene


def scene_schema_text() -> str:
    """The scene file's JSON Schema as stable, indented text."""
    schema = Scene.model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    return json.dumps(schema, indent=2, sort_keys=True, ensure_ascii=False) + "\n"
