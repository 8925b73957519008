#include "config/param_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace dive::config {
namespace {

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

std::string range(double min, double max, const std::string& unit) {
  std::ostringstream os;
  os << "[" << min << ", " << max << "] " << unit;
  return os.str();
}

std::string raw(const YAML::Node& n) { return n.IsScalar() ? "'" + n.Scalar() + "'" : std::string("a non-scalar"); }

}  // namespace

ParamReader::ParamReader(YAML::Node node, std::string file, std::string prefix)
    : node_(std::move(node)), file_(std::move(file)), prefix_(std::move(prefix)) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    std::ostringstream os;
    os << file_ << ": " << (prefix_.empty() ? std::string("<root>") : prefix_) << ": must be a mapping of keys";
    if (node_.Mark().line >= 0) os << " [line " << node_.Mark().line + 1 << "]";
    throw ConfigError(os.str());
  }
}

std::string ParamReader::path(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

std::string ParamReader::where(const std::string& key) const { return file_ + ": " + path(key); }

void ParamReader::fail(const std::string& key, const std::string& why, const std::string& allowed) const {
  std::ostringstream os;
  os << where(key) << ": " << why;
  if (!allowed.empty()) os << " (allowed: " << allowed << ")";
  // The line of the key when it is in the file, else of the mapping it belongs in.
  int line = -1;
  if (node_ && node_.IsMap()) {
    for (const auto& kv : node_)
      if (kv.first.as<std::string>() == key) line = kv.first.Mark().line;
    if (line < 0) line = node_.Mark().line;
  }
  if (line >= 0) os << " [line " << line + 1 << "]";
  throw ConfigError(os.str());
}

bool ParamReader::has(const std::string& key) const {
  if (!node_ || !node_.IsMap()) return false;
  for (const auto& kv : node_)
    if (kv.first.as<std::string>() == key) return true;
  return false;
}

std::vector<std::string> ParamReader::keys() const {
  std::vector<std::string> out;
  if (node_ && node_.IsMap())
    for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

const YAML::Node* ParamReader::find(const std::string& key) {
  declared_.insert(key);
  if (!node_ || !node_.IsMap()) return nullptr;
  scratch_.reset(node_[key]);  // an absent key stays undefined: yaml-cpp adds it only on assignment
  if (!scratch_ || scratch_.IsNull()) return nullptr;
  return &scratch_;
}

void ParamReader::number(const std::string& key, double& value, double min, double max, const std::string& unit) {
  const YAML::Node* n = find(key);
  if (!n) return;
  double v = 0.0;
  if (!n->IsScalar() || !YAML::convert<double>::decode(*n, v) || !std::isfinite(v))
    fail(key, raw(*n) + " is not a finite number", range(min, max, unit));
  if (v < min || v > max) {
    std::ostringstream got;
    got << v << " " << unit << " is out of range";
    fail(key, got.str(), range(min, max, unit));
  }
  value = v;
}

void ParamReader::integer(const std::string& key, std::int64_t& value, std::int64_t min, std::int64_t max) {
  const YAML::Node* n = find(key);
  if (!n) return;
  const std::string allowed = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  std::int64_t v = 0;
  if (!n->IsScalar() || !YAML::convert<std::int64_t>::decode(*n, v)) fail(key, raw(*n) + " is not an integer", allowed);
  if (v < min || v > max) fail(key, std::to_string(v) + " is out of range", allowed);
  value = v;
}

void ParamReader::unsigned_integer(const std::string& key, std::uint64_t& value) {
  const YAML::Node* n = find(key);
  if (!n) return;
  std::uint64_t v = 0;
  if (!n->IsScalar() || n->Scalar().starts_with("-") || !YAML::convert<std::uint64_t>::decode(*n, v))
    fail(key, raw(*n) + " is not a non-negative integer", "an integer in [0, 18446744073709551615]");
  value = v;
}

void ParamReader::boolean(const std::string& key, bool& value) {
  const YAML::Node* n = find(key);
  if (!n) return;
  bool v = false;
  if (!n->IsScalar() || !YAML::convert<bool>::decode(*n, v)) fail(key, raw(*n) + " must be true or false", "true, false");
  value = v;
}

void ParamReader::text(const std::string& key, std::string& value, const std::vector<std::string>& allowed) {
  const YAML::Node* n = find(key);
  if (!n) return;
  const std::string listed = allowed.empty() ? "a string" : join(allowed);
  if (!n->IsScalar()) fail(key, "expected a scalar value, got a list or mapping", listed);
  const std::string v = n->Scalar();
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), v) == allowed.end())
    fail(key, "unknown value '" + v + "'", listed);
  value = v;
}

void ParamReader::text_list(const std::string& key, std::vector<std::string>& value) {
  const YAML::Node* n = find(key);
  if (!n) return;
  if (!n->IsSequence()) fail(key, "expected a list of strings", "[\"a\", \"b\"]");
  std::vector<std::string> items;
  for (const auto& item : *n) {
    if (!item.IsScalar()) fail(key, "expected a list of strings, got a nested list or mapping", "[\"a\", \"b\"]");
    items.push_back(item.Scalar());
  }
  value = std::move(items);
}

ParamReader ParamReader::child(const std::string& key) {
  declared_.insert(key);
  YAML::Node sub;
  if (node_ && node_.IsMap()) sub.reset(node_[key]);
  return ParamReader(sub, file_, path(key));
}

void ParamReader::retired(const std::string& key, const std::string& why) {
  declared_.insert(key);
  retired_.insert(key);
  if (has(key)) fail(key, "this key was removed: " + why);
}

void ParamReader::reject_unknown() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (declared_.contains(key)) continue;
    std::vector<std::string> known;
    for (const auto& k : declared_)
      if (!retired_.contains(k)) known.push_back(k);
    fail(key, "unknown key", join(known));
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
