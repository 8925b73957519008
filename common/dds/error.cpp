#include "dds/error.hpp"

namespace dive::dds {

namespace {
std::string describe(std::string_view call, dds_return_t code) {
  std::string msg(call);
  msg += ": ";
  msg += dds_strretcode(code);
  msg += " (" + std::to_string(code) + ")";
  return msg;
}
}  // namespace

DdsError::DdsError(std::string_view call, dds_return_t code)
    : std::runtime_error(describe(call, code)), code_(code) {}

}  // namespace dive::dds
