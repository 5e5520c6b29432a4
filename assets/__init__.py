"""Data only: the built-in Allegro hand MJCF and object definitions (installed as dexgrasp_env.assets)."""
