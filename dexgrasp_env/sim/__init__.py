"""The simulated world below the Gymnasium API: scene composition (arena + hand + object),
physics presets, named accessors over ``MjModel``/``MjData`` (:class:`Physics`), simulated
depth cameras, rendering and video recording. Everything here works on a compiled scene and
knows nothing of episodes; :mod:`dexgrasp_env.env` builds the environment on top of it."""
