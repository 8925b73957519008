// Error handling for the Cyclone DDS C API: every negative return code becomes a DdsError.
#pragma once

#include <dds/dds.h>

#include <stdexcept>
#include <string>
#include <string_view>

namespace dive::dds {

// Thrown when a dds_* call returns a negative code. what() names the call, what it was about
// and the Cyclone description, e.g. "dds_create_writer(dive/command): Inconsistent policy (-8)".
class DdsError : public std::runtime_error {
 public:
  DdsError(std::string_view call, std::string_view context, dds_return_t code);
  [[nodiscard]] dds_return_t code() const noexcept { return code_; }

 private:
  dds_return_t code_;
};

// Returns `rc` when it is >= 0 (a handle, a count or DDS_RETCODE_OK), throws DdsError otherwise.
// `context` (e.g. the topic name) is only formatted into the message on failure.
inline dds_return_t check(dds_return_t rc, std::string_view call, std::string_view context = {}) {
  if (rc < 0) {
    throw DdsError(call, context, rc);
  }
  return rc;
}

}  // namespace dive::dds
