"""The generation pipeline of one (object, rest pose) task, stage by stage: the stored point
cloud (Poisson-disk surface points, table points removed), the exhaustive wrench-closure filter
and finger assignments, wrist seeds and batched IK, the per-record kinematic and collision checks,
contact forces, and the independent re-verification of stored records."""
