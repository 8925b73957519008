#include "dds/qos_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace dive::dds {

namespace {

template <typename E>
using EnumTable = std::vector<std::pair<const char*, E>>;

const EnumTable<Reliability> kReliability{{"reliable", Reliability::Reliable},
                                          {"best_effort", Reliability::BestEffort}};
const EnumTable<History> kHistory{{"keep_last", History::KeepLast}, {"keep_all", History::KeepAll}};
const EnumTable<Durability> kDurability{{"volatile", Durability::Volatile},
                                        {"transient_local", Durability::TransientLocal}};
const EnumTable<Liveliness> kLiveliness{{"automatic", Liveliness::Automatic},
                                        {"manual_by_participant", Liveliness::ManualByParticipant},
                                        {"manual_by_topic", Liveliness::ManualByTopic}};
const EnumTable<Ownership> kOwnership{{"shared", Ownership::Shared}, {"exclusive", Ownership::Exclusive}};

const std::vector<std::string> kKeys{"base",     "reliability", "max_blocking_s", "history",   "depth",
                                     "writer_depth", "durability", "deadline_s", "liveliness",    "lease_s",   "ownership",
                                     "strength"};

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) {
    out += (out.empty() ? "" : ", ") + item;
  }
  return out;
}

class Parser {
 public:
  Parser(std::string origin, const YAML::Node& root) : origin_(std::move(origin)), root_(root) {}

  QosProfiles parse() {
    if (!root_.IsMap()) {
      fail("", root_, "expected a mapping with the key 'profiles'");
    }
    for (const auto& kv : root_) {
      if (kv.first.as<std::string>() != "profiles") {
        fail(kv.first.as<std::string>(), kv.first, "unknown key; allowed: profiles");
      }
    }
    profiles_ = root_["profiles"];
    if (!profiles_ || !profiles_.IsMap() || profiles_.size() == 0) {
      fail("profiles", profiles_ ? profiles_ : root_, "expected a non-empty mapping of profile names to profiles");
    }
    for (const auto& kv : profiles_) {
      std::vector<std::string> stack;
      resolve(kv.first.as<std::string>(), stack);
    }
    return std::move(done_);
  }

 private:
  [[noreturn]] void fail(const std::string& path, const YAML::Node& at, const std::string& what) const {
    std::ostringstream os;
    os << origin_;
    if (at.Mark().line >= 0) {
      os << ":" << at.Mark().line + 1;
    }
    os << ": " << (path.empty() ? "" : path + ": ") << what;
    throw std::runtime_error(os.str());
  }

  const QosProfile& resolve(const std::string& name, std::vector<std::string>& stack) {
    if (auto it = done_.find(name); it != done_.end()) {
      return it->second;
    }
    const std::string path = "profiles." + name;
    if (std::find(stack.begin(), stack.end(), name) != stack.end()) {
      stack.push_back(name);
      fail(path + ".base", profiles_[name], "'base' chain loops: " + join(stack));
    }
    stack.push_back(name);
    const YAML::Node node = profiles_[name];
    if (!node.IsMap()) {
      fail(path, node, "expected a mapping of QoS keys (" + join(kKeys) + ")");
    }
    QosProfile p;
    if (const YAML::Node base = node["base"]) {
      const std::string base_name = scalar(base, path + ".base");
      if (!profiles_[base_name]) {
        fail(path + ".base", base, "no profile named '" + base_name + "'");
      }
      p = resolve(base_name, stack);
    }
    for (const auto& kv : node) {
      apply(p, kv.first.as<std::string>(), kv.second, path);
    }
    std::string error;
    if (!p.validate(error)) {
      fail(path, node, error);
    }
    return done_.emplace(name, p).first->second;
  }

  void apply(QosProfile& p, const std::string& key, const YAML::Node& v, const std::string& profile_path) {
    const std::string path = profile_path + "." + key;
    if (key == "base") {
      // handled in resolve()
    } else if (key == "reliability") {
      p.reliability = enumerated(v, path, kReliability);
    } else if (key == "max_blocking_s") {
      p.max_blocking_s = seconds(v, path, kMaxBlockingMaxS, false);
    } else if (key == "history") {
      p.history = enumerated(v, path, kHistory);
    } else if (key == "depth") {
      p.history_depth = static_cast<std::int32_t>(integer(v, path, 1, kHistoryDepthMax));
    } else if (key == "writer_depth") {
      p.writer_history_depth = static_cast<std::int32_t>(integer(v, path, 0, kHistoryDepthMax));
    } else if (key == "durability") {
      p.durability = enumerated(v, path, kDurability);
    } else if (key == "deadline_s") {
      p.deadline_s = seconds(v, path, kDurationMaxS, true);
    } else if (key == "liveliness") {
      p.liveliness = enumerated(v, path, kLiveliness);
    } else if (key == "lease_s") {
      p.lease_s = seconds(v, path, kDurationMaxS, true);
    } else if (key == "ownership") {
      p.ownership = enumerated(v, path, kOwnership);
    } else if (key == "strength") {
      p.ownership_strength =
          static_cast<std::int32_t>(integer(v, path, 0, std::numeric_limits<std::int32_t>::max()));
    } else {
      fail(path, v, "unknown key; allowed: " + join(kKeys));
    }
  }

  std::string scalar(const YAML::Node& v, const std::string& path) const {
    if (!v.IsScalar()) {
      fail(path, v, "expected a scalar value");
    }
    return v.Scalar();
  }

  template <typename E>
  E enumerated(const YAML::Node& v, const std::string& path, const EnumTable<E>& table) const {
    const std::string s = scalar(v, path);
    std::vector<std::string> allowed;
    for (const auto& [name, value] : table) {
      if (s == name) {
        return value;
      }
      allowed.emplace_back(name);
    }
    fail(path, v, "unknown value '" + s + "'; allowed: " + join(allowed));
  }

  double seconds(const YAML::Node& v, const std::string& path, double max, bool zero_is_infinite) const {
    std::ostringstream range;
    range << "a number of seconds in [0, " << max << "]" << (zero_is_infinite ? " (0 = infinite)" : "");
    const std::string s = scalar(v, path);
    double d = 0.0;
    try {
      d = v.as<double>();
    } catch (const YAML::Exception&) {
      fail(path, v, "expected " + range.str() + ", got '" + s + "'");
    }
    if (!(d >= 0.0 && d <= max)) {  // also rejects NaN and .inf
      fail(path, v, "expected " + range.str() + ", got " + s);
    }
    return d;
  }

  std::int64_t integer(const YAML::Node& v, const std::string& path, std::int64_t lo, std::int64_t hi) const {
    const std::string range = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    const std::string s = scalar(v, path);
    std::int64_t i = 0;
    try {
      i = v.as<std::int64_t>();
    } catch (const YAML::Exception&) {
      fail(path, v, "expected " + range + ", got '" + s + "'");
    }
    if (i < lo || i > hi) {
      fail(path, v, "expected " + range + ", got " + s);
    }
    return i;
  }

  std::string origin_;
  YAML::Node root_;
  YAML::Node profiles_;
  QosProfiles done_;
};

QosProfiles parse_root(const std::string& origin, const YAML::Node& root) { return Parser(origin, root).parse(); }

}  // namespace

QosProfiles load_qos_profiles(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot open QoS profile file");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return parse_root(path, root);
}

QosProfiles parse_qos_profiles(std::string_view yaml_text, std::string_view origin) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(std::string(origin) + ": " + e.what());
  }
  return parse_root(std::string(origin), root);
}

const QosProfile& find_profile(const QosProfiles& profiles, const std::string& name) {
  if (auto it = profiles.find(name); it != profiles.end()) {
    return it->second;
  }
  std::vector<std::string> names;
  for (const auto& kv : profiles) {
    names.push_back(kv.first);
  }
  throw std::runtime_error("no QoS profile named '" + name + "'; known: " + join(names));
}

}  // namespace dive::dds
