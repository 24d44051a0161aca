# bench-control: per-step time of the leader (admittance + notch + inverse
# force mapping) and follower (impedance + PID) controllers.
if(NOT TARGET d6_control)
  return()
endif()
d6_add_bench(NAME bench-control SOURCES bench_control.cpp LIBS d6_control d6_netem)
