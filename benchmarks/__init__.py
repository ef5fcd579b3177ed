"""Benchmarks: ``python -m benchmarks [plant|ais|tracking|all]`` prints figures beside a
baseline measured in the same run. The README quotes their output."""
