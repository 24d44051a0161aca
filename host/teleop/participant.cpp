#include "teleop/participant.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace d6::teleop {

dds_entity_t dds_check(dds_entity_t rc, const std::string &what) {
  if (rc < 0) throw DdsError(what + ": " + dds_strretcode(rc));
  return rc;
}

std::string guid_hex(const Guid &g) {
  std::string s;
  char b[3];
  for (uint8_t v : g) {
    std::snprintf(b, sizeof b, "%02x", v);
    s += b;
  }
  return s;
}

RoleConfig load_role_config(const std::string &path) {
  RoleConfig c;
  if (path.empty()) return c;
  std::ifstream f(path);
  if (!f) throw DdsError("cannot read the DDS config '" + path + "'");
  std::stringstream ss;
  ss << f.rdbuf();
  c.xml = ss.str();
  c.secure = c.xml.find("<Security>") != std::string::npos;
  return c;
}

Participant::Participant(uint32_t domain_id, const RoleConfig &cfg) : domain_id_(domain_id), secure_(cfg.secure) {
  if (!cfg.xml.empty()) {
    const dds_entity_t d = dds_create_domain(domain_id, cfg.xml.c_str());
    if (d > 0) {
      domain_ = d;
    } else if (d != DDS_RETCODE_PRECONDITION_NOT_MET) {  // not "exists already in this process"
      dds_check(d, "DDS domain " + std::to_string(domain_id) + " from the role XML");
    }
  }
  participant_ = dds_create_participant(domain_id, nullptr, nullptr);
  if (participant_ < 0) {
    const dds_entity_t rc = participant_;
    participant_ = 0;
    if (domain_ > 0) dds_delete(domain_);
    dds_check(rc, std::string("DDS participant in domain ") + std::to_string(domain_id) +
                      (secure_ ? " (DDS Security refused the identity, or its files are unreadable)" : ""));
  }
  dds_guid_t g;
  dds_check(dds_get_guid(participant_, &g), "participant GUID");
  for (size_t i = 0; i < 16; ++i) guid_[i] = g.v[i];
}

Participant::~Participant() {
  if (participant_ > 0) dds_delete(participant_);
  if (domain_ > 0) dds_delete(domain_);
}

}  // namespace d6::teleop
