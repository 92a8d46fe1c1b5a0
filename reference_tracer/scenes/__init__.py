"""Built-in scenes shipped as TOML files; render them by name (``reference-tracer scenes``)."""
