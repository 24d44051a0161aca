#pragma once
/// @file participant.hpp
/// A DDS domain participant made from a role's Cyclone XML (scripts/pki
/// writes one per role: network interface, unicast peers, DDS Security), and
/// the small RAII helpers around Cyclone's C API.
#include <dds/dds.h>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace d6::teleop {

struct DdsError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// "what: dds_strretcode(rc)"; throws DdsError when rc < 0, else returns rc.
dds_entity_t dds_check(dds_entity_t rc, const std::string &what);

using Guid = std::array<uint8_t, 16>;
std::string guid_hex(const Guid &g);

/// Owns a dds_qos_t.
class Qos {
 public:
  explicit Qos(dds_qos_t *q) : q_(q) {}
  ~Qos() { dds_delete_qos(q_); }
  Qos(const Qos &) = delete;
  Qos &operator=(const Qos &) = delete;
  dds_qos_t *get() const { return q_; }

 private:
  dds_qos_t *q_;
};

/// Reads an XML config and says whether it enables DDS Security.
struct RoleConfig {
  std::string xml;  ///< the file's text ("" = Cyclone's defaults / CYCLONEDDS_URI)
  bool secure = false;
};
/// Throws DdsError naming the file when it can't be read.
RoleConfig load_role_config(const std::string &path);

class Participant {
 public:
  /// Creates domain `domain_id` from the XML text (if this process has not
  /// created it yet; then the first configuration stays) and a participant
  /// in it. A security set-up that fails (bad or expired certificate, wrong
  /// CA, unsigned permissions) makes Cyclone refuse the participant: DdsError.
  Participant(uint32_t domain_id, const RoleConfig &cfg);
  ~Participant();
  Participant(const Participant &) = delete;
  Participant &operator=(const Participant &) = delete;

  dds_entity_t handle() const { return participant_; }
  uint32_t domain_id() const { return domain_id_; }
  const Guid &guid() const { return guid_; }
  bool secure() const { return secure_; }

 private:
  uint32_t domain_id_;
  dds_entity_t domain_ = 0;  ///< > 0 when this object created the domain
  dds_entity_t participant_ = 0;
  Guid guid_{};
  bool secure_ = false;
};

}  // namespace d6::teleop
