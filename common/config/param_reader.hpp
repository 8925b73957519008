#pragma once
// Reads one YAML mapping where every parameter is declared once with its unit, range and default
// (the default is the value already in the field). A bad or unknown key throws ConfigError naming
// the file, the full key and the allowed range. Only config loading uses this; the core never sees YAML.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>

namespace dive::config {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ParamReader {
 public:
  ParamReader(YAML::Node node, std::string file, std::string prefix);

  void number(const std::string& key, double& value, double min, double max, const std::string& unit);
  void integer(const std::string& key, std::int64_t& value, std::int64_t min, std::int64_t max);
  void unsigned_integer(const std::string& key, std::uint64_t& value);
  void boolean(const std::string& key, bool& value);
  void text(const std::string& key, std::string& value, const std::set<std::string>& allowed = {});
  // A nested mapping (absent = empty, all defaults).
  ParamReader child(const std::string& key);
  // Marks a key the caller reads itself (e.g. a list), so reject_unknown() accepts it.
  void declare(const std::string& key) { declared_.insert(key); }
  // Throws if the mapping holds a key nobody declared (a typo must not silently use a default).
  void reject_unknown() const;
  [[nodiscard]] std::string where(const std::string& key) const;

 private:
  const YAML::Node* find(const std::string& key);
  YAML::Node node_;
  std::string file_, prefix_;
  std::set<std::string> declared_;
  YAML::Node scratch_;
};

// Loads a YAML file; a missing file is an empty mapping only when `optional`.
YAML::Node load_yaml_file(const std::string& path, bool optional);

}  // namespace dive::config
