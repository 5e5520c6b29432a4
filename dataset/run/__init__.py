"""Running generation: the worker functions, the resumable worker pool (``spawn`` or Ray),
per-process caches, deterministic random streams, the command line and dataset statistics."""
