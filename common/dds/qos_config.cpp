#include "dds/qos_config.hpp"

#include <yaml-cpp/yaml.h>

#include "config/param_reader.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace dive::dds {

namespace {

using config::ConfigError;
using config::ParamReader;

template <typename E>
using EnumTable = std::vector<std::pair<std::string, E>>;

const EnumTable<Reliability> kReliability{{"reliable", Reliability::Reliable},
                                          {"best_effort", Reliability::BestEffort}};
const EnumTable<History> kHistory{{"keep_last", History::KeepLast}, {"keep_all", History::KeepAll}};
const EnumTable<Durability> kDurability{{"volatile", Durability::Volatile},
                                        {"transient_local", Durability::TransientLocal}};
const EnumTable<Liveliness> kLiveliness{{"automatic", Liveliness::Automatic},
                                        {"manual_by_participant", Liveliness::ManualByParticipant},
                                        {"manual_by_topic", Liveliness::ManualByTopic}};
const EnumTable<Ownership> kOwnership{{"shared", Ownership::Shared}, {"exclusive", Ownership::Exclusive}};

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

// An enumerated key through ParamReader::text, so the message lists the allowed names.
template <typename E>
void enumerated(ParamReader& r, const std::string& key, E& value, const EnumTable<E>& table) {
  std::vector<std::string> names;
  std::string current;
  for (const auto& [name, v] : table) {
    names.push_back(name);
    if (v == value) current = name;
  }
  r.text(key, current, names);
  for (const auto& [name, v] : table)
    if (name == current) value = v;
}

void integer32(ParamReader& r, const std::string& key, std::int32_t& value, std::int64_t min, std::int64_t max) {
  std::int64_t v = value;
  r.integer(key, v, min, max);
  value = static_cast<std::int32_t>(v);
}

// Every key of a profile, read over `p` (which holds the base profile's values, or the defaults).
void read_profile_keys(ParamReader& r, QosProfile& p) {
  const std::string duration_unit = "s (0 = infinite)";
  enumerated(r, "reliability", p.reliability, kReliability);
  r.number("max_blocking_s", p.max_blocking_s, 0.0, kMaxBlockingMaxS, "s");
  enumerated(r, "history", p.history, kHistory);
  integer32(r, "depth", p.history_depth, 1, kHistoryDepthMax);
  integer32(r, "writer_depth", p.writer_history_depth, 0, kHistoryDepthMax);
  enumerated(r, "durability", p.durability, kDurability);
  r.number("deadline_s", p.deadline_s, 0.0, kDurationMaxS, duration_unit);
  enumerated(r, "liveliness", p.liveliness, kLiveliness);
  r.number("lease_s", p.lease_s, 0.0, kDurationMaxS, duration_unit);
  enumerated(r, "ownership", p.ownership, kOwnership);
  integer32(r, "strength", p.ownership_strength, 0, std::numeric_limits<std::int32_t>::max());
  r.text_list("partitions", p.partitions);
  for (const auto& name : p.partitions)
    if (name.find_first_of("*?[]\\") != std::string::npos)
      r.fail("partitions", "'" + name + "' is a pattern: a reader of it would hear partitions no grant pins",
             "plain names, \"\" for the default partition");
  r.reject_unknown();
}

class Parser {
 public:
  Parser(const std::string& origin, const YAML::Node& root)
      : root_(root.IsNull() ? YAML::Node(YAML::NodeType::Map) : root, origin, ""), profiles_(root_.child("profiles")) {}

  QosProfiles parse() {
    root_.reject_unknown();
    names_ = profiles_.keys();
    if (names_.empty()) root_.fail("profiles", "expected a non-empty mapping of profile names to profiles");
    for (const auto& name : names_) {
      std::vector<std::string> stack;
      resolve(name, stack);
    }
    return std::move(done_);
  }

 private:
  const QosProfile& resolve(const std::string& name, std::vector<std::string>& stack) {
    if (auto it = done_.find(name); it != done_.end()) return it->second;
    ParamReader r = profiles_.child(name);
    if (std::find(stack.begin(), stack.end(), name) != stack.end()) {
      stack.push_back(name);
      r.fail("base", "'base' chain loops: " + join(stack));
    }
    stack.push_back(name);
    QosProfile p;
    std::string base;
    r.text("base", base);
    if (!base.empty()) {
      if (std::find(names_.begin(), names_.end(), base) == names_.end())
        r.fail("base", "no profile named '" + base + "'", join(names_));
      p = resolve(base, stack);
    }
    read_profile_keys(r, p);
    if (std::string error; !p.validate(error)) throw ConfigError(r.file() + ": " + profiles_.path(name) + ": " + error);
    return done_.emplace(name, p).first->second;
  }

  ParamReader root_;
  ParamReader profiles_;
  std::vector<std::string> names_;
  QosProfiles done_;
};

}  // namespace

QosProfiles load_qos_profiles(const std::string& path) {
  return Parser(path, config::load_yaml_file(path, false)).parse();
}

QosProfiles parse_qos_profiles(std::string_view yaml_text, std::string_view origin) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::Exception& e) {
    throw ConfigError(std::string(origin) + ": cannot parse YAML: " + e.what());
  }
  return Parser(std::string(origin), root).parse();
}

const QosProfile& find_profile(const QosProfiles& profiles, const std::string& name) {
  if (auto it = profiles.find(name); it != profiles.end()) return it->second;
  std::vector<std::string> names;
  for (const auto& kv : profiles) names.push_back(kv.first);
  throw ConfigError("no QoS profile named '" + name + "' (allowed: " + join(names) + ")");
}

}  // namespace dive::dds
