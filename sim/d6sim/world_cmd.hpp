#pragma once
/// @file world_cmd.hpp
/// `d6sim world --side leader|follower`: one side's simulated world as a
/// real-time process behind the runtime (host/runtime), see world_cmd.cpp.

namespace d6sim {

/// argv[0] is "world"; returns the process exit code (0, 1 run-time failure, 2 usage/config).
int world_main(int argc, char **argv);

}  // namespace d6sim
