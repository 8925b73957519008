// DDS Security credentials of one participant: the enclave directory of a keystore (layout in
// docs/security.md, made by tools/dive-keystore), checked with OpenSSL before Cyclone sees it, and
// turned into the dds.sec.* QoS properties of the builtin authentication, access-control and
// crypto plugins. Checking first is for the operator: Cyclone only says "participant creation
// failed", we say which file is wrong and why.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include "config/config_error.hpp"

namespace dive::dds {

struct SecurityOptions {
  std::string keystore_dir;  // the keystore root (holds enclaves/<name>/...); absolute once resolved
  std::string enclave;       // the identity's name, e.g. "plant"
  bool insecure = false;     // explicit opt-out: no DDS Security at all (logged loudly)
  // Optional: a directory of further identity CA certificates whose peers this participant also accepts
  // (Cyclone's dds.sec.auth.trusted_ca_dir, e.g. while moving to a new identity CA). With it, the enclave's
  // own identity CA must be one of them. Empty: only the enclave's identity CA.
  std::string trusted_ca_dir;
};

// A credential problem: what() names the file and the reason. A kind of configuration error, so
// that programs exit 2 on it as on a bad config key.
class SecurityError : public config::ConfigError {
 public:
  using config::ConfigError::ConfigError;
};

// <keystore>/enclaves/<enclave>
std::filesystem::path enclave_dir(const SecurityOptions& o);

// Checks the enclave's files exist and are readable; the certificate parses, is valid now and is
// signed by identity_ca.cert.pem; key.pem matches it; permissions.p7s and governance.p7s are
// S/MIME signed by permissions_ca.cert.pem; the permissions grant's subject_name is the
// certificate's subject. Throws SecurityError on the first failure. Not for insecure options.
void validate_enclave(const SecurityOptions& o);

// The end of the enclave's identity certificate's validity (notAfter), in seconds since the Unix epoch.
// Throws SecurityError when the certificate cannot be read.
[[nodiscard]] std::int64_t identity_not_after_unix_s(const SecurityOptions& o);

// Sets the dds.sec.* properties (plugins and the enclave's files) on `qos`. Does not validate.
void set_security_properties(dds_qos_t* qos, const SecurityOptions& o);

}  // namespace dive::dds
