# Planner benchmarks (issue 6): one NBV planning update on a 20,000-point map.
uavrecon_benchmark(planner_bench SOURCES planner_bench.cc DEPS uavrecon_sim_planner)
