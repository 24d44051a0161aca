# sim_realtime_factor: simulated seconds per wall second of the two-arm bilateral world.
d6_add_bench(NAME bench-sim SOURCES bench_sim.cpp LIBS d6sim_core)
