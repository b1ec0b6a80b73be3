# Google Benchmark programs (`make bench` runs them all).
