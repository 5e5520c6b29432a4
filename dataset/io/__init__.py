"""Reading and writing datasets: the Parquet schema, atomic shards, ``meta/`` files, the reader
with the paper's augmentation, and the DexGraspBench exporter."""
