#include "config/param_reader.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

namespace dive::config {

ParamReader::ParamReader(YAML::Node node, std::string file, std::string prefix)
    : node_(std::move(node)), file_(std::move(file)), prefix_(std::move(prefix)) {
  if (node_ && !node_.IsNull() && !node_.IsMap())
    throw ConfigError(file_ + ": '" + (prefix_.empty() ? std::string("<root>") : prefix_) + "' must be a mapping");
}

std::string ParamReader::where(const std::string& key) const {
  return file_ + ": '" + (prefix_.empty() ? key : prefix_ + "." + key) + "'";
}

const YAML::Node* ParamReader::find(const std::string& key) {
  declared_.insert(key);
  if (!node_ || !node_.IsMap()) return nullptr;
  scratch_.reset(node_[key]);
  if (!scratch_ || scratch_.IsNull()) return nullptr;
  return &scratch_;
}

void ParamReader::number(const std::string& key, double& value, double min, double max, const std::string& unit) {
  const YAML::Node* n = find(key);
  if (!n) return;
  double v = 0.0;
  const std::string raw = n->IsScalar() ? n->Scalar() : std::string("<not a scalar>");
  if (!n->IsScalar() || !YAML::convert<double>::decode(*n, v) || !std::isfinite(v)) {
    throw ConfigError(where(key) + " must be a finite number (" + unit + "), got '" + raw + "'");
  }
  if (v < min || v > max) {
    std::ostringstream msg;
    msg << where(key) << " = " << v << " " << unit << " is out of range [" << min << ", " << max << "]";
    throw ConfigError(msg.str());
  }
  value = v;
}

void ParamReader::integer(const std::string& key, std::int64_t& value, std::int64_t min, std::int64_t max) {
  const YAML::Node* n = find(key);
  if (!n) return;
  std::int64_t v = 0;
  if (!n->IsScalar() || !YAML::convert<std::int64_t>::decode(*n, v))
    throw ConfigError(where(key) + " must be an integer, got '" + (n->IsScalar() ? n->Scalar() : "?") + "'");
  if (v < min || v > max) {
    std::ostringstream msg;
    msg << where(key) << " = " << v << " is out of range [" << min << ", " << max << "]";
    throw ConfigError(msg.str());
  }
  value = v;
}

void ParamReader::unsigned_integer(const std::string& key, std::uint64_t& value) {
  const YAML::Node* n = find(key);
  if (!n) return;
  std::uint64_t v = 0;
  if (!n->IsScalar() || n->Scalar().starts_with("-") || !YAML::convert<std::uint64_t>::decode(*n, v))
    throw ConfigError(where(key) + " must be a non-negative integer, got '" + (n->IsScalar() ? n->Scalar() : "?") + "'");
  value = v;
}

void ParamReader::boolean(const std::string& key, bool& value) {
  const YAML::Node* n = find(key);
  if (!n) return;
  bool v = false;
  if (!n->IsScalar() || !YAML::convert<bool>::decode(*n, v))
    throw ConfigError(where(key) + " must be true or false, got '" + (n->IsScalar() ? n->Scalar() : "?") + "'");
  value = v;
}

void ParamReader::text(const std::string& key, std::string& value, const std::set<std::string>& allowed) {
  const YAML::Node* n = find(key);
  if (!n) return;
  if (!n->IsScalar()) throw ConfigError(where(key) + " must be a string");
  const std::string v = n->Scalar();
  if (!allowed.empty() && !allowed.contains(v)) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    throw ConfigError(where(key) + " = '" + v + "' is not one of: " + list);
  }
  value = v;
}

ParamReader ParamReader::child(const std::string& key) {
  declared_.insert(key);
  YAML::Node sub = (node_ && node_.IsMap()) ? node_[key] : YAML::Node();
  return ParamReader(sub, file_, prefix_.empty() ? key : prefix_ + "." + key);
}

void ParamReader::reject_unknown() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (!declared_.contains(key)) throw ConfigError(where(key) + " is not a known key");
  }
}

YAML::Node load_yaml_file(const std::string& path, bool optional) {
  if (!std::filesystem::exists(path)) {
    if (optional) return YAML::Node(YAML::NodeType::Map);
    throw ConfigError(path + ": file not found");
  }
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": cannot parse YAML: " + e.what());
  }
}

}  // namespace dive::config
