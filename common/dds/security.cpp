#include "dds/security.hpp"

#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <cctype>
#include <memory>
#include <vector>

#include "dds/security/dds_security_api_defs.h"

namespace dive::dds {

namespace {
namespace fs = std::filesystem;

// The enclave's files (contract: docs/security.md). Copies of the CAs and the governance live in
// the enclave so that one directory is all a process needs.
constexpr const char* kIdentityCa = "identity_ca.cert.pem";
constexpr const char* kPermissionsCa = "permissions_ca.cert.pem";
constexpr const char* kCert = "cert.pem";
constexpr const char* kKey = "key.pem";
constexpr const char* kGovernance = "governance.p7s";
constexpr const char* kPermissions = "permissions.p7s";

// Where Cyclone's builtin plugins are: found by CMake (find_path in common/dds/CMakeLists.txt).
constexpr const char* kSecurityPluginDir = DIVE_DDS_SECURITY_PLUGIN_DIR;
constexpr const char* kAuthPlugin = "libdds_security_auth.so";
constexpr const char* kAccessPlugin = "libdds_security_ac.so";
constexpr const char* kCryptoPlugin = "libdds_security_crypto.so";

template <auto Free>
struct Deleter {
  template <typename T>
  void operator()(T* p) const noexcept { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO_free_all>>;
using X509Ptr = std::unique_ptr<X509, Deleter<X509_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY_free>>;
using StorePtr = std::unique_ptr<X509_STORE, Deleter<X509_STORE_free>>;
using StoreCtxPtr = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Deleter<PKCS7_free>>;

// OpenSSL's own reason for the last failure (its error queue), e.g. "PEM routines::no start line".
std::string openssl_reason() {
  std::string out;
  while (const unsigned long e = ERR_get_error()) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    if (!out.empty()) out += "; ";
    out += buf;
  }
  return out.empty() ? "no OpenSSL reason given" : out;
}

[[noreturn]] void fail(const fs::path& file, const std::string& reason) {
  throw SecurityError(file.string() + ": " + reason);
}

void require_readable(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) fail(file, "missing (the enclave needs it; tools/dive-keystore makes it)");
  if (!fs::is_regular_file(file, ec)) fail(file, "not a regular file");
  if (::access(file.c_str(), R_OK) != 0) fail(file, "not readable by this user");
}

Bio open_file(const fs::path& file) {
  Bio bio(BIO_new_file(file.c_str(), "r"));
  if (!bio) fail(file, "cannot open: " + openssl_reason());
  return bio;
}

X509Ptr read_cert(const fs::path& file) {
  auto bio = open_file(file);
  X509Ptr cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) fail(file, "not a PEM X.509 certificate: " + openssl_reason());
  return cert;
}

// Never prompts: a passphrase-protected key is refused (a service has no terminal to ask on).
int no_passphrase(char*, int, int, void*) { return 0; }

KeyPtr read_key(const fs::path& file) {
  auto bio = open_file(file);
  KeyPtr key(PEM_read_bio_PrivateKey(bio.get(), nullptr, no_passphrase, nullptr));
  if (!key) fail(file, "not an unencrypted PEM private key: " + openssl_reason());
  return key;
}

void check_validity_period(const X509* cert, const fs::path& file) {
  if (X509_cmp_current_time(X509_get0_notBefore(cert)) > 0) fail(file, "certificate is not yet valid");
  if (X509_cmp_current_time(X509_get0_notAfter(cert)) < 0) fail(file, "certificate has expired");
}

StorePtr store_of(const X509* ca, const fs::path& ca_file) {
  StorePtr store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), const_cast<X509*>(ca)) != 1)
    fail(ca_file, "cannot use as a trust anchor: " + openssl_reason());
  return store;
}

void check_signed_by(X509* cert, const fs::path& cert_file, const X509* ca, const fs::path& ca_file) {
  auto store = store_of(ca, ca_file);
  StoreCtxPtr ctx(X509_STORE_CTX_new());
  if (!ctx || X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr) != 1)
    fail(cert_file, "cannot set up verification: " + openssl_reason());
  if (X509_verify_cert(ctx.get()) != 1)
    fail(cert_file, std::string("not signed by the identity CA ") + ca_file.string() + ": " +
                        X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())));
}

// Verifies the S/MIME document against the permissions CA and returns the signed content.
std::string verified_content(const fs::path& file, const X509* ca, const fs::path& ca_file) {
  auto bio = open_file(file);
  BIO* content_raw = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(bio.get(), &content_raw));
  Bio content(content_raw);
  if (!p7) fail(file, "not an S/MIME signed document: " + openssl_reason());
  auto store = store_of(ca, ca_file);
  Bio out(BIO_new(BIO_s_mem()));
  // PKCS7_TEXT: the document was signed with `smime -sign -text`; strip the text/plain header.
  if (!out || PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1)
    fail(file, "not signed by the permissions CA " + ca_file.string() + ": " + openssl_reason());
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return n > 0 ? std::string(data, static_cast<std::size_t>(n)) : std::string();
}

std::string trim(std::string s) {
  const auto not_space = [](unsigned char c) { return !std::isspace(c); };
  s.erase(s.begin(), std::find_if(s.begin(), s.end(), not_space));
  s.erase(std::find_if(s.rbegin(), s.rend(), not_space).base(), s.end());
  return s;
}

// A distinguished name as a sorted list of "KEY=value" (key upper-cased), so "CN=plant,O=dive",
// "O=dive, CN=plant" and the certificate's subject compare equal.
using Rdns = std::vector<std::string>;

Rdns normalise(std::string key_value) {
  key_value = trim(std::move(key_value));
  const auto eq = key_value.find('=');
  std::string key = trim(key_value.substr(0, eq));
  std::transform(key.begin(), key.end(), key.begin(), [](unsigned char c) { return std::toupper(c); });
  return {key + "=" + (eq == std::string::npos ? std::string() : trim(key_value.substr(eq + 1)))};
}

Rdns parse_dn(const std::string& dn) {
  Rdns out;
  std::size_t start = 0;
  while (start <= dn.size()) {
    const auto comma = dn.find(',', start);
    const auto part = dn.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!trim(part).empty()) out.push_back(normalise(part).front());
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  std::sort(out.begin(), out.end());
  return out;
}

Rdns subject_of(const X509* cert) {
  Rdns out;
  const X509_NAME* name = X509_get_subject_name(cert);
  for (int i = 0; i < X509_NAME_entry_count(name); ++i) {
    const X509_NAME_ENTRY* e = X509_NAME_get_entry(name, i);
    unsigned char* utf8 = nullptr;
    const int len = ASN1_STRING_to_UTF8(&utf8, X509_NAME_ENTRY_get_data(e));
    const std::string value = len > 0 ? std::string(reinterpret_cast<char*>(utf8), static_cast<std::size_t>(len)) : "";
    OPENSSL_free(utf8);
    out.push_back(normalise(std::string(OBJ_nid2sn(OBJ_obj2nid(X509_NAME_ENTRY_get_object(e)))) + "=" + value)
                      .front());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string join(const Rdns& rdns) {
  std::string s;
  for (const auto& r : rdns) s += (s.empty() ? "" : ",") + r;
  return s;
}

void check_grant_subject(const std::string& permissions, const fs::path& file, const X509* cert,
                         const fs::path& cert_file) {
  constexpr std::string_view open = "<subject_name>", close = "</subject_name>";
  const auto begin = permissions.find(open);
  const auto end = begin == std::string::npos ? begin : permissions.find(close, begin);
  if (end == std::string::npos) fail(file, "the signed permissions hold no <subject_name>");
  const auto granted = parse_dn(permissions.substr(begin + open.size(), end - begin - open.size()));
  const auto subject = subject_of(cert);
  if (granted != subject)
    fail(file, "permissions are for subject '" + join(granted) + "', but " + cert_file.string() + " is '" +
                   join(subject) + "'");
}

std::string file_uri(const fs::path& p) { return "file:" + p.string(); }
}  // namespace

fs::path enclave_dir(const SecurityOptions& o) { return fs::path(o.keystore_dir) / "enclaves" / o.enclave; }

void validate_enclave(const SecurityOptions& o) {
  if (o.enclave.empty() || o.enclave.find('/') != std::string::npos || o.enclave == "." || o.enclave == "..")
    throw SecurityError("enclave name '" + o.enclave + "' is not a plain name (e.g. plant, operator)");
  const auto dir = enclave_dir(o);
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    fail(dir, "no such enclave directory in the keystore (tools/dive-keystore add " + o.keystore_dir + " " + o.enclave + " --role operator makes an operator)");
  for (const char* f : {kIdentityCa, kPermissionsCa, kCert, kKey, kGovernance, kPermissions}) require_readable(dir / f);
  for (const char* f : {kAuthPlugin, kAccessPlugin, kCryptoPlugin}) require_readable(fs::path(kSecurityPluginDir) / f);
  ERR_clear_error();

  const auto identity_ca = read_cert(dir / kIdentityCa);
  check_validity_period(identity_ca.get(), dir / kIdentityCa);
  const auto cert = read_cert(dir / kCert);
  check_validity_period(cert.get(), dir / kCert);
  check_signed_by(cert.get(), dir / kCert, identity_ca.get(), dir / kIdentityCa);
  const auto key = read_key(dir / kKey);
  if (X509_check_private_key(cert.get(), key.get()) != 1)
    fail(dir / kKey, "private key does not match the certificate " + (dir / kCert).string());

  const auto permissions_ca = read_cert(dir / kPermissionsCa);
  check_validity_period(permissions_ca.get(), dir / kPermissionsCa);
  verified_content(dir / kGovernance, permissions_ca.get(), dir / kPermissionsCa);
  const auto permissions = verified_content(dir / kPermissions, permissions_ca.get(), dir / kPermissionsCa);
  check_grant_subject(permissions, dir / kPermissions, cert.get(), dir / kCert);
}

void set_security_properties(dds_qos_t* qos, const SecurityOptions& o) {
  const fs::path plugins(kSecurityPluginDir);
  const auto dir = enclave_dir(o);
  const std::pair<const char*, std::string> props[] = {
      // Entry points as exported by the plugins of Cyclone 0.10 (nm -D libdds_security_*.so).
      {DDS_SEC_PROP_AUTH_LIBRARY_PATH, (plugins / kAuthPlugin).string()},
      {DDS_SEC_PROP_AUTH_LIBRARY_INIT, "init_authentication"},
      {DDS_SEC_PROP_AUTH_LIBRARY_FINALIZE, "finalize_authentication"},
      {DDS_SEC_PROP_ACCESS_LIBRARY_PATH, (plugins / kAccessPlugin).string()},
      {DDS_SEC_PROP_ACCESS_LIBRARY_INIT, "init_access_control"},
      {DDS_SEC_PROP_ACCESS_LIBRARY_FINALIZE, "finalize_access_control"},
      {DDS_SEC_PROP_CRYPTO_LIBRARY_PATH, (plugins / kCryptoPlugin).string()},
      {DDS_SEC_PROP_CRYPTO_LIBRARY_INIT, "init_crypto"},
      {DDS_SEC_PROP_CRYPTO_LIBRARY_FINALIZE, "finalize_crypto"},
      {DDS_SEC_PROP_AUTH_IDENTITY_CA, file_uri(dir / kIdentityCa)},
      {DDS_SEC_PROP_AUTH_IDENTITY_CERT, file_uri(dir / kCert)},
      {DDS_SEC_PROP_AUTH_PRIV_KEY, file_uri(dir / kKey)},
      {DDS_SEC_PROP_ACCESS_PERMISSIONS_CA, file_uri(dir / kPermissionsCa)},
      {DDS_SEC_PROP_ACCESS_GOVERNANCE, file_uri(dir / kGovernance)},
      {DDS_SEC_PROP_ACCESS_PERMISSIONS, file_uri(dir / kPermissions)},
  };
  for (const auto& [name, value] : props) dds_qset_prop(qos, name, value.c_str());
  if (!o.trusted_ca_dir.empty()) dds_qset_prop(qos, DDS_SEC_PROP_ACCESS_TRUSTED_CA_DIR, o.trusted_ca_dir.c_str());
}

std::int64_t identity_not_after_unix_s(const SecurityOptions& o) {
  const auto file = enclave_dir(o) / "cert.pem";
  const auto cert = read_cert(file);
  std::tm end{};
  if (ASN1_TIME_to_tm(X509_get0_notAfter(cert.get()), &end) != 1) fail(file, "unreadable notAfter: " + openssl_reason());
  return static_cast<std::int64_t>(timegm(&end));
}

}  // namespace dive::dds
