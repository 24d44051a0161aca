#include "apps/common/dds_leg.hpp"

#include <spdlog/spdlog.h>

#include "teleop/topics.hpp"

namespace d6::apps {

DdsSettings read_dds(const rt::Config &c) {
  DdsSettings s;
  s.enabled = c.choice("teleop.transport", {"lcm", "dds"}) == "dds";
  s.session = c.str("teleop.dds.session");
  s.xml = c.str("teleop.dds.xml");
  s.domain = static_cast<uint32_t>(c.integer("teleop.dds.domain", 0, 230));
  s.insecure = c.flag("teleop.dds.insecure");
  if (!s.enabled) return s;
  if (!teleop::valid_session_name(s.session.c_str()))
    throw rt::ConfigError("teleop.dds.session: '" + s.session + "' must be 1-31 of [A-Za-z0-9_]");
  if (s.xml.empty() && !s.insecure)
    throw rt::ConfigError("teleop.dds.xml: DDS Security is on by default: give the role's cyclone.xml from "
                          "scripts/pki (--dds-xml), or --insecure on a closed lab LAN");
  if (c.str("teleop.net") != "local")
    throw rt::ConfigError("teleop.net: with teleop.transport dds the network is emulated by d6-server (its --net); "
                          "the node's must be local");
  return s;
}

DdsLeg::DdsLeg(teleop::Role role, const DdsSettings &s, double watchdog_timeout_s)
    : ep_(role, [&] {
        teleop::EndpointOptions o;
        o.domain_id = s.domain;
        o.xml_path = s.xml;
        o.insecure = s.insecure;
        o.session = s.session;
        o.watchdog_timeout_s = watchdog_timeout_s;
        return o;
      }()),
      session_(s.session) {
  if (s.insecure) spdlog::warn("event=insecure reason=\"DDS Security is off (--insecure): closed lab LAN only\"");
}

std::string DdsLeg::describe() const {
  return "dds session=" + session_ + " secure=" + (ep_.participant().secure() ? "true" : "false") +
         " guid=" + teleop::guid_hex(ep_.participant().guid());
}

void DdsLeg::spin(int64_t now_ns) {
  ep_.spin(now_ns);
  const teleop::SessionView &v = ep_.session();
  if (v.have_reply && (!logged_ || v.accepted != last_accepted_)) {
    spdlog::log(v.accepted ? spdlog::level::info : spdlog::level::warn, "event=session reply={} reason=\"{}\"",
                v.accepted ? "accepted" : "refused", v.reply_reason);
    last_accepted_ = v.accepted;
    logged_ = true;
  }
  if (v.have_status && (static_cast<int>(v.state) != last_state_ || v.paired != last_paired_ ||
                        v.status_reason != last_reason_)) {
    static const char *const kState[] = {"waiting", "active", "stopped"};
    const int st = static_cast<int>(v.state);
    spdlog::info("event=session state={} paired={} leader={} follower={} net={} reason=\"{}\"",
                 st >= 0 && st < 3 ? kState[st] : "unknown", v.paired, v.leader_present, v.follower_present, v.net,
                 v.status_reason);
    last_state_ = st;
    last_paired_ = v.paired;
    last_reason_ = v.status_reason;
  }
}

}  // namespace d6::apps
