#include "dds/security.h"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <sstream>
#include <utility>
#include <vector>

namespace wildfire {
namespace {

namespace fs = std::filesystem;

template <typename T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

// One file of the keystore: where the messages say it is (as the caller named the
// keystore) and where it really is (absolute, for DDS).
struct KeystoreFile {
  std::string shown;
  std::string absolute;
};

class Checker {
 public:
  Checker(const std::string& dir, std::string identity, std::time_t now_s)
      : identity_(std::move(identity)), now_s_(now_s) {
    std::string shown = dir;
    while (shown.size() > 1 && shown.back() == '/') shown.pop_back();
    shown_dir_ = shown;
    abs_dir_ = fs::absolute(fs::path(dir)).lexically_normal();
  }

  KeystoreFile File(const std::string& relative) const {
    return {shown_dir_ + "/" + relative, (abs_dir_ / relative).lexically_normal().string()};
  }

  [[noreturn]] void Fail(const KeystoreFile& file, const std::string& rule) const {
    ERR_clear_error();
    throw SecurityError(file.shown + " (identity " + identity_ + "): " + rule);
  }

  // Present, a regular file, readable: returns its bytes.
  std::string Read(const KeystoreFile& file) const {
    std::error_code ec;
    const fs::file_status st = fs::status(file.absolute, ec);
    // status() fails with "permission denied" on a directory that cannot be searched: that
    // file is there but cannot be read, it is not missing.
    if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory) {
      Fail(file, "cannot be read: " + ec.message());
    }
    if (!fs::exists(st)) Fail(file, "missing");
    if (!fs::is_regular_file(st)) Fail(file, "not a regular file");
    std::FILE* f = std::fopen(file.absolute.c_str(), "rb");
    if (f == nullptr) Fail(file, std::string("cannot be read: ") + std::strerror(errno));
    std::string bytes;
    char buffer[4096];
    size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) bytes.append(buffer, n);
    const bool failed = std::ferror(f) != 0;
    std::fclose(f);
    if (failed) Fail(file, "cannot be read: I/O error");
    if (bytes.empty()) Fail(file, "empty");
    return bytes;
  }

  Cert ReadCertificate(const KeystoreFile& file) const {
    const std::string bytes = Read(file);
    Bio bio(BIO_new_mem_buf(bytes.data(), static_cast<int>(bytes.size())));
    Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
    if (!cert) Fail(file, "not a PEM certificate");
    return cert;
  }

  Cert ReadCa(const KeystoreFile& file, const char* what, bool needs_digital_signature) const {
    Cert ca = ReadCertificate(file);
    if (X509_check_ca(ca.get()) == 0) Fail(file, std::string(what) + " is not a CA certificate");
    CheckValidity(file, ca.get(), what);
    if (needs_digital_signature && (X509_get_key_usage(ca.get()) & KU_DIGITAL_SIGNATURE) == 0) {
      Fail(file, std::string(what) +
                     " lacks the digitalSignature key usage (Fast DDS verifies S/MIME signatures "
                     "with it)");
    }
    return ca;
  }

  void CheckValidity(const KeystoreFile& file, X509* cert, const std::string& what) const {
    std::time_t now = now_s_;
    if (X509_cmp_time(X509_get0_notAfter(cert), &now) < 0) {
      Fail(file, what + " expired on " + Iso(X509_get0_notAfter(cert)));
    }
    if (X509_cmp_time(X509_get0_notBefore(cert), &now) > 0) {
      Fail(file, what + " is not valid before " + Iso(X509_get0_notBefore(cert)));
    }
  }

  // A store holding one trusted CA that verifies at now_s_, as Fast DDS's store does at
  // the real now.
  Store StoreOf(X509* ca) const {
    Store store(X509_STORE_new());
    if (!store || X509_STORE_add_cert(store.get(), ca) != 1) {
      throw SecurityError("CheckKeystore: OpenSSL cannot build a certificate store");
    }
    X509_VERIFY_PARAM_set_time(X509_STORE_get0_param(store.get()), now_s_);
    return store;
  }

  void CheckSignedBy(const KeystoreFile& file, X509* cert, X509* ca,
                     const KeystoreFile& ca_file) const {
    Store store = StoreOf(ca);
    StoreCtx ctx(X509_STORE_CTX_new());
    if (!ctx || X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr) != 1) {
      throw SecurityError("CheckKeystore: OpenSSL cannot build a verification context");
    }
    // The flags Fast DDS 2.9.1 verifies identities with (PKIDH.cpp, verify_certificate).
    X509_STORE_CTX_set_flags(ctx.get(), X509_V_FLAG_CHECK_SS_SIGNATURE | X509_V_FLAG_POLICY_CHECK);
    if (X509_verify_cert(ctx.get()) == 1) return;
    const int error = X509_STORE_CTX_get_error(ctx.get());
    if (error == X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY ||
        error == X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT ||
        error == X509_V_ERR_CERT_SIGNATURE_FAILURE ||
        error == X509_V_ERR_DEPTH_ZERO_SELF_SIGNED_CERT) {
      Fail(file, "certificate not signed by the identity CA " + ca_file.shown + " (its issuer is " +
                     Rfc2253(X509_get_issuer_name(cert)) + ")");
    }
    Fail(file, std::string("certificate does not verify against the identity CA ") + ca_file.shown +
                   ": " + X509_verify_cert_error_string(error));
  }

  void CheckKeyMatches(const KeystoreFile& file, X509* cert, const KeystoreFile& cert_file) const {
    const std::string bytes = Read(file);
    Bio bio(BIO_new_mem_buf(bytes.data(), static_cast<int>(bytes.size())));
    // A callback that supplies no password: an encrypted key fails here instead of prompting.
    auto no_password = [](char*, int, int, void*) { return -1; };
    Key key(PEM_read_bio_PrivateKey(bio.get(), nullptr, no_password, nullptr));
    if (!key) Fail(file, "not an unencrypted PEM private key");
    if (X509_check_private_key(cert, key.get()) != 1) {
      Fail(file, "private key does not match the certificate " + cert_file.shown);
    }
  }

  // The S/MIME document's signed content, verified as Fast DDS verifies it
  // (Permissions.cpp: SMIME_read_PKCS7, then PKCS7_verify with the permissions CA, PKCS7_TEXT).
  std::string VerifySigned(const KeystoreFile& file, X509* permissions_ca,
                           const KeystoreFile& ca_file) const {
    const std::string bytes = Read(file);
    Bio in(BIO_new_mem_buf(bytes.data(), static_cast<int>(bytes.size())));
    BIO* indata_raw = nullptr;
    Pkcs7 p7(SMIME_read_PKCS7(in.get(), &indata_raw));
    Bio indata(indata_raw);
    if (!p7) Fail(file, "not an S/MIME signed document");
    Store store = StoreOf(permissions_ca);
    Bio out(BIO_new(BIO_s_mem()));
    ERR_clear_error();
    if (PKCS7_verify(p7.get(), nullptr, store.get(), indata.get(), out.get(), PKCS7_TEXT) != 1) {
      std::string detail;
      const char* data = nullptr;
      int flags = 0;
      const unsigned long err = ERR_peek_last_error_data(&data, &flags);
      if (err != 0) {
        const char* reason = ERR_reason_error_string(err);
        detail = reason != nullptr ? reason : "unknown error";
        if (data != nullptr && (flags & ERR_TXT_STRING) != 0 && *data != '\0')
          detail += std::string(" (") + data + ")";
      }
      std::string signer;
      STACK_OF(X509)* signers = PKCS7_get0_signers(p7.get(), nullptr, 0);
      if (signers != nullptr && sk_X509_num(signers) > 0) {
        signer = ", signed by " + Rfc2253(X509_get_subject_name(sk_X509_value(signers, 0)));
      }
      sk_X509_free(signers);
      Fail(file, "not signed by the permissions CA " + ca_file.shown + signer +
                     (detail.empty() ? "" : ": " + detail));
    }
    BUF_MEM* mem = nullptr;
    BIO_get_mem_ptr(out.get(), &mem);
    return mem != nullptr ? std::string(mem->data, mem->length) : std::string();
  }

  // The grant for the certificate's subject, valid at now_s_.
  void CheckGrant(const KeystoreFile& file, const std::string& document, X509* cert) const {
    const std::string subject = Rfc2253(X509_get_subject_name(cert));
    if (document.find("<permissions>") == std::string::npos)
      Fail(file, "signed content is not a permissions document");
    std::vector<std::string> others;
    std::string expired;
    for (size_t at = document.find("<grant"); at != std::string::npos;
         at = document.find("<grant", at + 1)) {
      const size_t end = document.find("</grant>", at);
      const std::string grant =
          document.substr(at, end == std::string::npos ? std::string::npos : end - at);
      const std::string granted = Element(grant, "subject_name");
      if (!SameRfc2253(granted, subject)) {
        others.push_back(granted);
        continue;
      }
      const std::string not_before = Element(grant, "not_before");
      const std::string not_after = Element(grant, "not_after");
      std::time_t begin = 0, finish = 0;
      if (!LocalTime(not_before, &begin) || !LocalTime(not_after, &finish)) {
        Fail(file, "grant for " + subject + ": validity '" + not_before + "' to '" + not_after +
                       "' is not two YYYY-MM-DDTHH:MM:SS times");
      }
      if (std::difftime(now_s_, begin) >= 0 && std::difftime(finish, now_s_) >= 0) return;
      expired = not_before + " to " + not_after;
    }
    if (!expired.empty()) {
      Fail(file, "grant for " + subject + " is valid from " + expired + " (local time), not now");
    }
    std::string listed;
    for (const std::string& o : others) listed += (listed.empty() ? "" : "; ") + o;
    Fail(file, "no grant for the certificate's subject " + subject +
                   (listed.empty() ? " (no grant at all)" : " (grants: " + listed + ")"));
  }

  const std::string& identity() const { return identity_; }

 private:
  static std::string Iso(const ASN1_TIME* t) {
    std::tm tm{};
    if (ASN1_TIME_to_tm(t, &tm) != 1) return "(unreadable time)";
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return text;
  }

  // The subject as Fast DDS prints it for the comparison (PKIDH.cpp: X509_NAME_print_ex
  // with XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB).
  static std::string Rfc2253(const X509_NAME* name) {
    Bio bio(BIO_new(BIO_s_mem()));
    X509_NAME_print_ex(bio.get(), name, 0, XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
    BUF_MEM* mem = nullptr;
    BIO_get_mem_ptr(bio.get(), &mem);
    return mem != nullptr ? std::string(mem->data, mem->length) : std::string();
  }

  // Fast DDS (Permissions.cpp, rfc2253_string_compare) splits both names at every comma and
  // compares the parts in order with the spaces around each part trimmed.
  static bool SameRfc2253(const std::string& a, const std::string& b) {
    auto parts = [](const std::string& s) {
      std::vector<std::string> out;
      std::stringstream in(s);
      std::string part;
      while (std::getline(in, part, ',')) {
        const size_t first = part.find_first_not_of(' ');
        const size_t last = part.find_last_not_of(' ');
        out.push_back(first == std::string::npos ? std::string()
                                                 : part.substr(first, last - first + 1));
      }
      return out;
    };
    return !a.empty() && parts(a) == parts(b);
  }

  static std::string Element(const std::string& xml, const std::string& tag) {
    const std::string open = "<" + tag + ">";
    const size_t begin = xml.find(open);
    if (begin == std::string::npos) return std::string();
    const size_t end = xml.find("</" + tag + ">", begin);
    if (end == std::string::npos) return std::string();
    return xml.substr(begin + open.size(), end - begin - open.size());
  }

  // As Fast DDS reads a validity time (PermissionsParser.cpp): "%Y-%m-%dT%T", then mktime,
  // that is local time.
  static bool LocalTime(const std::string& text, std::time_t* out) {
    std::tm tm{};
    std::istringstream in(text);
    in >> std::get_time(&tm, "%Y-%m-%dT%T");
    if (in.fail()) return false;
    tm.tm_isdst = -1;
    *out = std::mktime(&tm);
    return true;
  }

  std::string identity_;
  std::time_t now_s_;
  std::string shown_dir_;
  fs::path abs_dir_;
};

bool IsPlainName(const std::string& name) {
  if (name.empty() || name == "." || name == "..") return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

void SetProperty(eprosima::fastdds::dds::DomainParticipantQos* qos, const std::string& name,
                 const std::string& value) {
  auto& properties = qos->properties().properties();
  for (auto& p : properties) {
    if (p.name() == name) {
      p.value(value);
      return;
    }
  }
  properties.emplace_back(name, value);
}

}  // namespace

SecurityFiles CheckKeystore(const std::string& dir, const std::string& identity,
                            std::time_t now_s) {
  if (!IsPlainName(identity)) {
    throw SecurityError("CheckKeystore: identity '" + identity +
                        "': must be a plain name ([A-Za-z0-9_.-]+)");
  }
  if (dir.empty()) throw SecurityError("CheckKeystore: keystore directory '': must not be empty");
  const Checker check(dir, identity, now_s);
  const std::string own = "identities/" + identity + "/";
  const KeystoreFile identity_ca = check.File("ca/identity_ca.pem");
  const KeystoreFile permissions_ca = check.File("ca/permissions_ca.pem");
  const KeystoreFile governance = check.File("governance.p7s");
  const KeystoreFile certificate = check.File(own + "cert.pem");
  const KeystoreFile private_key = check.File(own + "key.pem");
  const KeystoreFile permissions = check.File(own + "permissions.p7s");

  const Cert id_ca = check.ReadCa(identity_ca, "identity CA", false);
  const Cert perm_ca = check.ReadCa(permissions_ca, "permissions CA", true);
  const Cert cert = check.ReadCertificate(certificate);
  check.CheckValidity(certificate, cert.get(), "certificate");
  check.CheckSignedBy(certificate, cert.get(), id_ca.get(), identity_ca);
  check.CheckKeyMatches(private_key, cert.get(), certificate);
  const std::string governance_xml = check.VerifySigned(governance, perm_ca.get(), permissions_ca);
  if (governance_xml.find("<domain_access_rules>") == std::string::npos) {
    check.Fail(governance, "signed content is not a governance document");
  }
  const std::string permissions_xml =
      check.VerifySigned(permissions, perm_ca.get(), permissions_ca);
  check.CheckGrant(permissions, permissions_xml, cert.get());

  return {identity,
          identity_ca.absolute,
          permissions_ca.absolute,
          governance.absolute,
          certificate.absolute,
          private_key.absolute,
          permissions.absolute};
}

std::array<uint8_t, 12> SecuredPrefix(const std::string& certificate_pem,
                                      const std::array<uint8_t, 12>& candidate) {
  FILE* f = std::fopen(certificate_pem.c_str(), "r");
  if (!f) throw SecurityError(certificate_pem + ": cannot read the certificate");
  X509* cert = PEM_read_X509(f, nullptr, nullptr, nullptr);
  std::fclose(f);
  if (!cert) throw SecurityError(certificate_pem + ": not a PEM certificate");
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  const bool named =
      X509_NAME_digest(X509_get_subject_name(cert), EVP_sha256(), md, &length) && length == 32;
  X509_free(cert);
  if (!named) throw SecurityError(certificate_pem + ": cannot hash the subject name");
  std::array<uint8_t, 12> p{};
  p[0] = static_cast<uint8_t>(0x80 | (md[0] >> 1));
  for (int i = 1; i < 6; ++i) p[i] = static_cast<uint8_t>((md[i - 1] << 7) | (md[i] >> 1));
  unsigned char key[16];
  std::copy(candidate.begin(), candidate.end(), key);
  const unsigned char participant_entity[4] = {0x00, 0x00, 0x01, 0xc1};
  std::copy(participant_entity, participant_entity + 4, key + 12);
  unsigned char md2[EVP_MAX_MD_SIZE];
  if (!EVP_Digest(key, sizeof key, md2, nullptr, EVP_sha256(), nullptr))
    throw SecurityError(certificate_pem + ": cannot hash the participant key");
  for (int i = 0; i < 6; ++i) p[6 + i] = md2[i];
  return p;
}

SecurityFiles CheckKeystore(const std::string& dir, const std::string& identity) {
  return CheckKeystore(dir, identity, std::time(nullptr));
}

void ApplySecurity(const SecurityFiles& files, eprosima::fastdds::dds::DomainParticipantQos* qos) {
  if (qos == nullptr) throw SecurityError("ApplySecurity: qos is null");
  const std::pair<const char*, const std::string*> paths[] = {
      {"identity_ca", &files.identity_ca}, {"permissions_ca", &files.permissions_ca},
      {"governance", &files.governance},   {"certificate", &files.certificate},
      {"private_key", &files.private_key}, {"permissions", &files.permissions}};
  for (const auto& [field, path] : paths) {
    if (path->empty() || path->front() != '/') {
      throw SecurityError("ApplySecurity: SecurityFiles." + std::string(field) + " = '" + *path +
                          "' (identity " + files.identity + "): must be an absolute path");
    }
  }
  // Fast DDS takes "file://" and the rest as the path, undecoded: file:///abs/path.
  auto uri = [](const std::string& path) { return "file://" + path; };
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  SetProperty(qos, "dds.sec.auth.plugin", "builtin.PKI-DH");
  SetProperty(qos, auth + "identity_ca", uri(files.identity_ca));
  SetProperty(qos, auth + "identity_certificate", uri(files.certificate));
  SetProperty(qos, auth + "private_key", uri(files.private_key));
  SetProperty(qos, "dds.sec.access.plugin", "builtin.Access-Permissions");
  SetProperty(qos, access + "permissions_ca", uri(files.permissions_ca));
  SetProperty(qos, access + "governance", uri(files.governance));
  SetProperty(qos, access + "permissions", uri(files.permissions));
  SetProperty(qos, "dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace wildfire
