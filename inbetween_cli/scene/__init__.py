"""The scene file: pydantic models, loading with source positions, JSON Schema."""
