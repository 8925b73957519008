#include "node/fleet.hpp"

#include <charconv>
#include <stdexcept>
#include <unordered_set>

namespace dive::node {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  return s;
}

struct NumberedId {
  std::string_view prefix, digits;
};

// "sub07" -> {"sub", "07"}; nullopt-like empty digits when the id does not end in a number.
NumberedId split_number(std::string_view id) {
  std::size_t i = id.size();
  while (i > 0 && id[i - 1] >= '0' && id[i - 1] <= '9') --i;
  return {id.substr(0, i), id.substr(i)};
}

unsigned long to_number(std::string_view digits, std::string_view item) {
  unsigned long n = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
  if (ec != std::errc() || end != digits.data() + digits.size())
    throw std::invalid_argument("vehicle range '" + std::string(item) + "': number out of range");
  return n;
}

void append_range(std::string_view item, std::size_t dots, std::vector<std::string>& out) {
  const auto first = split_number(trim(item.substr(0, dots)));
  const auto last = split_number(trim(item.substr(dots + 2)));
  if (first.digits.empty() || last.digits.empty() || first.prefix != last.prefix)
    throw std::invalid_argument("vehicle range '" + std::string(item) +
                                "': both ends need the same prefix and a number (e.g. sub1..sub50)");
  const unsigned long from = to_number(first.digits, item), to = to_number(last.digits, item);
  if (to < from) throw std::invalid_argument("vehicle range '" + std::string(item) + "' runs backwards");
  if (to - from >= kMaxVehiclesPerProcess)
    throw std::invalid_argument("vehicle range '" + std::string(item) + "' has more than " +
                                std::to_string(kMaxVehiclesPerProcess) + " vehicles");
  for (unsigned long n = from; n <= to; ++n) {
    std::string number = std::to_string(n);
    if (number.size() < first.digits.size()) number.insert(0, first.digits.size() - number.size(), '0');
    out.push_back(std::string(first.prefix) + number);
  }
}

}  // namespace

bool valid_vehicle_id(std::string_view id) noexcept {
  if (id.empty() || id.size() > kMaxVehicleIdLength) return false;
  for (const char c : id)
    if (c <= ' ' || c > '~' || c == ',') return false;
  return true;
}

std::vector<std::string> parse_vehicle_list(std::string_view list) {
  std::vector<std::string> ids;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string_view item = trim(list.substr(start, comma - start));
    if (item.empty()) throw std::invalid_argument("vehicle list '" + std::string(list) + "' has an empty item");
    if (const auto dots = item.find(".."); dots != std::string_view::npos) append_range(item, dots, ids);
    else ids.emplace_back(item);
    if (ids.size() > kMaxVehiclesPerProcess)
      throw std::invalid_argument("vehicle list has more than " + std::to_string(kMaxVehiclesPerProcess) +
                                  " vehicles");
    start = comma + 1;
  }
  std::unordered_set<std::string> seen;
  for (const auto& id : ids) {
    if (!valid_vehicle_id(id))
      throw std::invalid_argument("vehicle id '" + id + "': 1 to " + std::to_string(kMaxVehicleIdLength) +
                                  " printable characters, no ',' or space");
    if (!seen.insert(id).second) throw std::invalid_argument("vehicle id '" + id + "' is listed twice");
  }
  return ids;
}

}  // namespace dive::node
