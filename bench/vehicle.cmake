# Vehicle benchmarks (included from bench/CMakeLists.txt).
uavrecon_benchmark(vehicle_bench SOURCES vehicle_bench.cc DEPS uavrecon_sim_vehicle)
