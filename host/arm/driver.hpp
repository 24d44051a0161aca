#pragma once
/// @file driver.hpp
/// The arm driver interface armd owns one of: one Cartesian position-servoed
/// arm (and its gripper) behind a link, driven once per f_c cycle. A driver
/// does I/O only: every safety decision (workspace, step, speed, watchdog,
/// e-stop latch) is the Guard's (guard.hpp), before a target reaches cycle().
///
/// Drivers register in registry.cpp with their name (`armd --driver NAME`),
/// their config block (keys under `driver.NAME.`) and command-line shortcuts,
/// so a new driver (lite6, fr3) plugs in without touching armd.
#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace d6::rt {
class Config;
}

namespace d6::arm {

using Vec6 = Eigen::Matrix<double, 6, 1>;

/// Fault codes a driver reports (arm_state_t.fault_code). An arm's own error
/// code goes into the text of kFaultArm ("arm error 31: collision").
enum FaultCode : int32_t {
  kFaultNone = 0,
  kFaultNotConnected = 1,  ///< no link yet (connecting, never answered)
  kFaultLinkTimeout = 2,   ///< the link answered before and has gone quiet
  kFaultLinkError = 3,     ///< socket / transport error
  kFaultProtocol = 4,      ///< undecodable or out-of-range state from the arm
  kFaultArm = 5,           ///< the arm reports an error of its own
};
const char *fault_name(int32_t code);

/// A guarded flange target for one cycle (arm base frame: x y z m, roll pitch yaw rad).
struct ArmTarget {
  Vec6 flange_pose = Vec6::Zero();
  int64_t seq = 0;  ///< the arm_command_t seq it derives from
};

/// Gripper target (gripper_command_t semantics).
struct GripperTarget {
  int8_t mode = 1;  ///< 1 position, 2 force (gripper_command_t::MODE_*)
  double position_m = 0.0;
  double force_n = 0.0;
  double force_limit_n = 0.0;
  int64_t seq = 0;
};

/// The arm's state as of the newest reading.
struct ArmReading {
  int64_t t_ns = 0;  ///< CLOCK_MONOTONIC of the reading
  Vec6 flange_pose = Vec6::Zero();
  Vec6 flange_twist = Vec6::Zero();  ///< [v m/s; omega rad/s], base frame
  int64_t command_seq_applied = 0;   ///< seq of the last target the arm executed (0: unknown)
  bool has_gripper = false;
  double gripper_position_m = 0.0;
  double gripper_force_n = 0.0;
  int32_t gripper_fault = 0;
};

struct DriverStatus {
  bool connected = false;
  int32_t fault_code = kFaultNotConnected;
  std::string fault_text = "not connected";
  bool ok() const { return connected && fault_code == kFaultNone; }
};

class ArmDriver {
 public:
  virtual ~ArmDriver() = default;
  virtual std::string name() const = 0;
  /// Opens the link (bounded wait). False when it cannot (status() says why);
  /// armd keeps calling cycle(), which keeps trying to (re)connect.
  virtual bool connect() = 0;
  /// One f_c cycle at now_ns: sends the target (nullptr: none, the arm keeps
  /// its last one / holds) and the gripper target (nullptr: none), and
  /// updates `out` when a newer state has arrived. Returns false when the
  /// link is down or the arm faulted (status() says which); `out` is then untouched.
  virtual bool cycle(int64_t now_ns, const ArmTarget *arm, const GripperTarget *gripper, ArmReading &out) = 0;
  /// Stops the arm now (the arm's own e-stop / stop where it has one). Until
  /// reset() the driver sends no targets.
  virtual void estop() = 0;
  /// Clears an e-stop and the arm's recoverable errors. True when done.
  virtual bool reset() = 0;
  virtual DriverStatus status() const = 0;
};

/// A command-line shortcut of a driver: `--sim-port 7700` sets `driver.sim.port`.
struct DriverOption {
  std::string flag;  ///< e.g. "--sim-port"
  std::string key;   ///< e.g. "driver.sim.port"
  std::string help;
};

struct DriverInfo {
  std::string name;           ///< `--driver NAME`
  std::string summary;        ///< one line for --help
  std::string defaults_yaml;  ///< the driver's keys (a mapping), placed under driver.NAME
  std::vector<DriverOption> options;
  /// Builds the driver from the effective config (throws rt::ConfigError naming a key).
  std::function<std::unique_ptr<ArmDriver>(const rt::Config &)> make;
};

/// Every driver this build has, in name order.
const std::vector<DriverInfo> &drivers();
/// nullptr when there is none of that name.
const DriverInfo *find_driver(const std::string &name);

}  // namespace d6::arm
