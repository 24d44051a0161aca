#pragma once
/// @file sessions.hpp
/// The session rules of d6-server, pure (time passed in, no I/O): a named
/// session pairs exactly one leader with one follower; another participant
/// announcing a taken role is refused with the reason; a side silent past the
/// timeout ends its part (the slot is free again and the other side is told);
/// a stop command ends the session for both sides (their participants are
/// refused from then on; new participants may start it again).
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "teleop/participant.hpp"

namespace d6::server {

using teleop::Guid;

enum class SideRole { kLeader = 0, kFollower = 1 };
const char *side_name(SideRole r);

enum class State { kWaiting, kActive, kStopped };

struct Side {
  bool present = false;
  Guid guid{};
  int64_t last_seen_ns = 0;
  std::string name;
};

struct Session {
  std::string name;
  Side side[2];
  State state = State::kWaiting;
  std::string reason;              ///< why the state last changed
  std::set<Guid> stopped;          ///< participants released by a stop command
  bool active() const { return state == State::kActive; }
  bool is_side(SideRole r, const Guid &g) const {
    const Side &s = side[static_cast<int>(r)];
    return s.present && s.guid == g;
  }
};

struct AnnounceResult {
  bool accepted = false;
  bool changed = false;  ///< the session's state or sides changed (publish status)
  std::string reason;
};

class SessionTable {
 public:
  explicit SessionTable(int64_t side_timeout_ns) : timeout_ns_(side_timeout_ns) {}
  /// The session, created waiting on first use.
  Session &get(const std::string &name);
  const Session *find(const std::string &name) const;
  AnnounceResult announce(const std::string &session, SideRole role, const Guid &g, const std::string &client_name,
                          int64_t now_ns);
  /// A stream message from g: refreshes the side's liveness if g is that side.
  bool seen(const std::string &session, SideRole role, const Guid &g, int64_t now_ns);
  /// Ends the part of every side silent for longer than the timeout; returns
  /// the sessions that changed.
  std::vector<std::string> expire(int64_t now_ns);
  /// Stop command: releases both sides. Returns false if the session is unknown.
  bool stop(const std::string &session, const std::string &by);
  const std::map<std::string, Session> &sessions() const { return sessions_; }
  int64_t timeout_ns() const { return timeout_ns_; }

 private:
  void update_state(Session &s, const std::string &reason);
  int64_t timeout_ns_;
  std::map<std::string, Session> sessions_;
};

}  // namespace d6::server
