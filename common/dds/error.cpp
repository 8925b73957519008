#include "dds/error.hpp"

namespace dive::dds {

namespace {
std::string describe(std::string_view call, std::string_view context, dds_return_t code) {
  std::string msg(call);
  if (!context.empty()) {
    msg += "(";
    msg += context;
    msg += ")";
  }
  msg += ": ";
  msg += dds_strretcode(code);
  msg += " (" + std::to_string(code) + ")";
  return msg;
}
}  // namespace

DdsError::DdsError(std::string_view call, std::string_view context, dds_return_t code)
    : std::runtime_error(describe(call, context, code)), code_(code) {}

}  // namespace dive::dds
