#pragma once
/// @file convert.hpp
/// The DDS teleop types carry the same content as the LCM ones, plus the
/// session name: conversions both ways (the nodes keep their LCM types).
#include <string>

#include "d6lcm/teleop_feedback_t.hpp"
#include "d6lcm/teleop_setpoint_t.hpp"
#include "teleop_types.h"

namespace d6::teleop {

/// Copies the content; session is truncated to the IDL bound (string<32>).
d6dds_TeleopSetpoint to_dds(const d6lcm::teleop_setpoint_t &m, const std::string &session);
d6dds_TeleopFeedback to_dds(const d6lcm::teleop_feedback_t &m, const std::string &session);
d6lcm::teleop_setpoint_t to_lcm(const d6dds_TeleopSetpoint &m);
d6lcm::teleop_feedback_t to_lcm(const d6dds_TeleopFeedback &m);

}  // namespace d6::teleop
