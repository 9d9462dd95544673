# Benchmarks (Google Benchmark). Speed is measured here, never asserted in tests.
