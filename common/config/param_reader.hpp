#pragma once
// Reads one YAML mapping where every parameter is declared once with its unit, range and default
// (the default is the value already in the field). Every config file goes through it (plant, autopilot,
// services, watchdog, environment and qos.yaml), so a bad value reads the same wherever it is:
//   <file>: <key>: <why> (allowed: <range or values>) [line N]
// and throws ConfigError (programs exit 2 on it). Only config loading uses this; the core never sees YAML.
#include <yaml-cpp/yaml.h>

#include "config/config_error.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace dive::config {

class ParamReader {
 public:
  ParamReader(YAML::Node node, std::string file, std::string prefix);

  // Each reads `key` if present (absent or null keeps the default already in `value`).
  void number(const std::string& key, double& value, double min, double max, const std::string& unit);
  void integer(const std::string& key, std::int64_t& value, std::int64_t min, std::int64_t max);
  void unsigned_integer(const std::string& key, std::uint64_t& value);
  void boolean(const std::string& key, bool& value);
  // `allowed` in the order the message lists them; empty = any string.
  void text(const std::string& key, std::string& value, const std::vector<std::string>& allowed = {});
  // A list of strings (absent or null keeps the default).
  void text_list(const std::string& key, std::vector<std::string>& value);
  // A nested mapping (absent = empty, all defaults).
  ParamReader child(const std::string& key);
  // Marks a key the caller reads itself (e.g. a list), so reject_unknown() accepts it.
  void declare(const std::string& key) { declared_.insert(key); }
  // A key that used to exist: present, it is refused with `why` (where the setting lives now).
  void retired(const std::string& key, const std::string& why);
  // Throws if the mapping holds a key nobody declared (a typo must not silently use a default).
  void reject_unknown() const;
  // The names of the mapping's keys, in file order (for mappings of named entries, e.g. QoS profiles).
  [[nodiscard]] std::vector<std::string> keys() const;
  [[nodiscard]] bool has(const std::string& key) const;
  // Throws ConfigError "<file>: <prefix>.<key>: <why> (allowed: <allowed>) [line N]".
  [[noreturn]] void fail(const std::string& key, const std::string& why, const std::string& allowed = "") const;
  [[nodiscard]] std::string where(const std::string& key) const;  // "<file>: <prefix>.<key>"
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] std::string path(const std::string& key) const;  // "<prefix>.<key>"

 private:
  const YAML::Node* find(const std::string& key);
  YAML::Node node_;
  std::string file_, prefix_;
  std::set<std::string> declared_;
  std::set<std::string> retired_;  // declared, but not listed as allowed
  YAML::Node scratch_;
};

// Reads the SI `key` into `model_value`, a field the core keeps in other units (the paper's ft, slug,
// lbf): `model_from_si` (a model/units.hpp function) converts once, here at load. An absent key leaves
// the field's default untouched, so the built-in paper figures take no round trip through SI.
template <class ModelFromSi>
void number_in_model_units(ParamReader& r, const std::string& key, double& model_value, double min_si,
                           double max_si, const std::string& unit_si, ModelFromSi model_from_si) {
  double si = std::numeric_limits<double>::quiet_NaN();  // number() refuses a non-finite value in the file
  r.number(key, si, min_si, max_si, unit_si);
  if (!std::isnan(si)) model_value = model_from_si(si);
}

// Loads a YAML file; a missing file is an empty mapping only when `optional`.
YAML::Node load_yaml_file(const std::string& path, bool optional);

}  // namespace dive::config
