#include "teleop/topics.hpp"

#include <cstring>

namespace d6::teleop {

bool valid_session_name(const char *s) {
  if (s == nullptr) return false;
  const size_t n = std::strlen(s);
  if (n == 0 || n > 31) return false;
  for (size_t i = 0; i < n; ++i) {
    const char c = s[i];
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) return false;
  }
  return true;
}

dds_qos_t *stream_qos(int32_t depth) {
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth < 1 ? 1 : depth);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  return q;
}

dds_qos_t *state_qos() {
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  return q;
}

dds_qos_t *command_qos() {
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 8);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  return q;
}

}  // namespace d6::teleop
