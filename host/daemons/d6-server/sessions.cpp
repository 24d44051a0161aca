#include "sessions.hpp"

namespace d6::server {

const char *side_name(SideRole r) { return r == SideRole::kLeader ? "leader" : "follower"; }

Session &SessionTable::get(const std::string &name) {
  auto it = sessions_.find(name);
  if (it == sessions_.end()) {
    it = sessions_.emplace(name, Session{}).first;
    it->second.name = name;
    it->second.reason = "created: waiting for a leader and a follower";
  }
  return it->second;
}

const Session *SessionTable::find(const std::string &name) const {
  auto it = sessions_.find(name);
  return it == sessions_.end() ? nullptr : &it->second;
}

void SessionTable::update_state(Session &s, const std::string &reason) {
  s.reason = reason;
  if (s.state == State::kStopped && !s.side[0].present && !s.side[1].present) return;
  s.state = s.side[0].present && s.side[1].present ? State::kActive : State::kWaiting;
}

AnnounceResult SessionTable::announce(const std::string &session, SideRole role, const Guid &g,
                                      const std::string &client_name, int64_t now_ns) {
  Session &s = get(session);
  AnnounceResult r;
  Side &me = s.side[static_cast<int>(role)];
  Side &other = s.side[1 - static_cast<int>(role)];
  const std::string what = std::string(side_name(role)) + " " + teleop::guid_hex(g).substr(0, 12);
  if (s.stopped.count(g)) {
    r.reason = "session " + session + " was stopped by a command: this participant is released";
    return r;
  }
  if (other.present && other.guid == g) {
    r.reason = "this participant is already the " + std::string(side_name(role == SideRole::kLeader ? SideRole::kFollower
                                                                                                      : SideRole::kLeader)) +
               " of session " + session;
    return r;
  }
  if (me.present && me.guid != g) {
    r.reason = "session " + session + " already has a " + side_name(role) + " (" + me.name + ", " +
               teleop::guid_hex(me.guid).substr(0, 12) + ")";
    return r;
  }
  r.accepted = true;
  if (me.present) {  // a heartbeat of the side itself
    me.last_seen_ns = now_ns;
    r.reason = "accepted as " + std::string(side_name(role)) + " of session " + session;
    return r;
  }
  me.present = true;
  me.guid = g;
  me.name = client_name;
  me.last_seen_ns = now_ns;
  if (s.state == State::kStopped) s.state = State::kWaiting;
  update_state(s, what + " joined" + (other.present ? ": session active" : ": waiting for the other side"));
  r.changed = true;
  r.reason = "accepted as " + std::string(side_name(role)) + " of session " + session;
  return r;
}

bool SessionTable::seen(const std::string &session, SideRole role, const Guid &g, int64_t now_ns) {
  auto it = sessions_.find(session);
  if (it == sessions_.end() || !it->second.is_side(role, g)) return false;
  it->second.side[static_cast<int>(role)].last_seen_ns = now_ns;
  return true;
}

std::vector<std::string> SessionTable::expire(int64_t now_ns) {
  std::vector<std::string> changed;
  for (auto &[name, s] : sessions_) {
    bool c = false;
    std::string reason;
    for (int i = 0; i < 2; ++i) {
      Side &side = s.side[i];
      if (side.present && now_ns - side.last_seen_ns > timeout_ns_) {
        side.present = false;
        c = true;
        reason += std::string(reason.empty() ? "" : "; ") + side_name(static_cast<SideRole>(i)) + " silent for " +
                  std::to_string((now_ns - side.last_seen_ns) / 1000000) + " ms: its part of the session ended";
      }
    }
    if (c) {
      update_state(s, reason);
      changed.push_back(name);
    }
  }
  return changed;
}

bool SessionTable::stop(const std::string &session, const std::string &by) {
  auto it = sessions_.find(session);
  if (it == sessions_.end()) return false;
  Session &s = it->second;
  for (Side &side : s.side) {
    if (side.present) s.stopped.insert(side.guid);
    side.present = false;
  }
  s.state = State::kStopped;
  s.reason = "stopped by " + by;
  return true;
}

}  // namespace d6::server
