# benchmarks: see bench_simplify.cpp
