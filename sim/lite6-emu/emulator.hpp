#pragma once
/// @file emulator.hpp
/// An emulated UFactory Lite6 controller: the command port (502) and the
/// report ports (30001 normal, 30002 rich, 30003 real) served as the
/// controller serves them, in front of the project's arm servo model
/// (d6sim::ArmServo with the Lite6 profile). One thread, one poll loop, real
/// time. It records every request it receives (hex, one frame per line) and
/// can inject a controller error mid-motion or a malformed report packet.
#include "world/arm_model.hpp"

#include <cstdint>
#include <string>

namespace d6sim {

struct Lite6EmuOptions {
  std::string bind = "127.0.0.1";     ///< must be a 127.0.0.0/8 address
  int cmd_port = 502;                 ///< 0: any free port; -1: not served
  int real_port = 30003;
  int normal_port = 30001;
  int rich_port = 30002;
  std::string ports_file;             ///< written once every port is bound: "cmd N\nreal N\n..."
  std::string capture_file;           ///< every request frame received, as a hex line
  std::string summary_file;           ///< written at exit: "key value" lines
  std::string version = "6,9,LI1006EMU0001,AC1300EMU0001,v2.5.0";
  double max_step_mm = 10.0;          ///< a servo target further than this from the pose: error 60
  int inject_error = 0;               ///< controller error code to raise ...
  int inject_after = 0;               ///< ... after this many accepted servo targets
  std::string report_fault;           ///< wrong-size | bad-state | bad-mode | truncate | nan
  std::string report_fault_port = "real";  ///< real | normal | rich
  int report_fault_after = 0;         ///< packets sent on that port before the fault
  double duration_s = 0.0;            ///< 0: until SIGINT/SIGTERM
  int world_arm_port = 0;             ///< > 0: the arm is `d6sim world`'s, through its arm link on 127.0.0.1
  double world_wait_s = 10.0;         ///< wait this long for the world's first reply before serving
};

/// With world_arm_port the emulated arm is the simulated world's (the arm link
/// armd's sim driver speaks, d6::arm::SimDriver): each f_c step forwards the
/// newest accepted servo target and takes the world's pose, so the
/// controller protocol runs in front of the bilateral simulation's arm.
///
/// Runs the emulator until stop() returns true or the duration ends.
/// Throws std::runtime_error (bind failure, bad option) before serving.
int run_lite6_emulator(const Lite6EmuOptions &o, const ArmProfile &arm, bool (*stop)());

}  // namespace d6sim
