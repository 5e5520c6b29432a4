"""Robot adapters (reserved): the ``Robot`` protocol that the real-robot pipeline drives, the
simulated robot over ``DexGrasp-v0`` and a recording fake for tests. Empty until the robot
pipeline lands; nothing imports it yet."""
