// CheckKeystore and ApplySecurity against keystores made by the real scripts
// (make_keystore.sh, make_bad_identity.sh): a good identity passes, and each bad file is
// refused with one line naming the file, the identity and the rule it breaks.
#include "dds/security.h"

#include <grp.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <string>

namespace wildfire {
namespace {

namespace fs = std::filesystem;

constexpr std::time_t kYear_s = 365 * 24 * 3600;

void RunShell(const std::string& command) { ASSERT_EQ(std::system(command.c_str()), 0) << command; }

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

// One keystore for the whole suite (3 UAVs and every kind of bad identity); tests that
// damage files work on their own copy.
class SecurityTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    char templ[] = "/tmp/wildfire_security_test.XXXXXX";
    ASSERT_NE(mkdtemp(templ), nullptr);
    root_ = templ;
    keystore_ = root_ / "ks";
    const std::string log = " >> '" + (root_ / "make.log").string() + "' 2>&1";
    RunShell("bash '" WILDFIRE_MAKE_KEYSTORE "' '" + keystore_.string() + "' --uavs 3" + log);
    for (const char* kind :
         {"expired", "foreign", "wrong-signer", "other-subject", "expired-grant"}) {
      RunShell("bash '" WILDFIRE_MAKE_BAD_IDENTITY "' '" + keystore_.string() + "' " + kind +
               " bad_" + kind + log);
    }
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }

  // A fresh copy of the keystore, for a test that damages it.
  fs::path Copy(const std::string& name) {
    const fs::path copy = root_ / name;
    fs::remove_all(copy);
    fs::copy(keystore_, copy, fs::copy_options::recursive);
    return copy;
  }

  // The message CheckKeystore throws, or "" if it accepts the identity.
  static std::string Refusal(const fs::path& dir, const std::string& identity,
                             std::time_t now_s = std::time(nullptr)) {
    try {
      CheckKeystore(dir.string(), identity, now_s);
    } catch (const SecurityError& e) {
      return e.what();
    }
    return "";
  }

  // The message names the file (as the keystore was named), the identity and the rule.
  static void ExpectRefused(const fs::path& dir, const std::string& identity,
                            const std::string& file, const std::string& rule,
                            std::time_t now_s = std::time(nullptr)) {
    const std::string message = Refusal(dir, identity, now_s);
    const std::string prefix = (dir / file).string() + " (identity " + identity + "): ";
    EXPECT_EQ(message.substr(0, prefix.size()), prefix) << message;
    EXPECT_NE(message.find(rule, prefix.size()), std::string::npos)
        << "rule '" << rule << "' in: " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }

  // Lets any user search the suite's directory, the copy `ks` and its `subdirs`.
  static void OpenTo(const fs::path& ks, std::initializer_list<const char*> subdirs) {
    if (geteuid() != 0) return;  // only root's child needs them open
    ASSERT_EQ(chmod(root_.c_str(), 0711), 0);
    ASSERT_EQ(chmod(ks.c_str(), 0711), 0);
    for (const char* d : subdirs) ASSERT_EQ(chmod((ks / d).c_str(), 0711), 0) << d;
  }

  // Refusal() as a user without CAP_DAC_OVERRIDE: this process if it is not root, else a
  // child that became nobody.
  static std::string RefusalUnprivileged(const fs::path& dir, const std::string& identity) {
    if (geteuid() != 0) return Refusal(dir, identity);
    int fds[2];
    if (pipe(fds) != 0) return "pipe failed";
    const pid_t pid = fork();
    if (pid < 0) return "fork failed";
    if (pid == 0) {
      close(fds[0]);
      const gid_t nobody = 65534;
      const std::string message =
          setgroups(0, nullptr) == 0 && setgid(nobody) == 0 && setuid(nobody) == 0
              ? Refusal(dir, identity)
              : "cannot become nobody";
      const ssize_t written = write(fds[1], message.data(), message.size());
      _exit(written == static_cast<ssize_t>(message.size()) ? 0 : 1);
    }
    close(fds[1]);
    std::string message;
    char buffer[512];
    ssize_t n = 0;
    while ((n = read(fds[0], buffer, sizeof buffer)) > 0)
      message.append(buffer, static_cast<size_t>(n));
    close(fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    chmod(root_.c_str(), 0700);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) message += " [child failed]";
    return message;
  }

  static inline fs::path root_;
  static inline fs::path keystore_;
};

TEST_F(SecurityTest, EveryGoodIdentityPassesWithAbsolutePaths) {
  for (const std::string identity : {"fire_server", "ground_station", "uav_0", "uav_1", "uav_2"}) {
    EXPECT_EQ(Refusal(keystore_, identity), "") << identity;
  }
  const SecurityFiles files = CheckKeystore(keystore_.string(), "uav_2");
  EXPECT_EQ(files.identity, "uav_2");
  EXPECT_EQ(files.certificate, (keystore_ / "identities/uav_2/cert.pem").string());
  EXPECT_EQ(files.private_key, (keystore_ / "identities/uav_2/key.pem").string());
  EXPECT_EQ(files.permissions, (keystore_ / "identities/uav_2/permissions.p7s").string());
  EXPECT_EQ(files.governance, (keystore_ / "governance.p7s").string());
  EXPECT_EQ(files.identity_ca, (keystore_ / "ca/identity_ca.pem").string());
  EXPECT_EQ(files.permissions_ca, (keystore_ / "ca/permissions_ca.pem").string());
}

TEST_F(SecurityTest, RelativeKeystorePathGivesAbsoluteFilesAndRelativeMessages) {
  const fs::path cwd = fs::current_path();
  fs::current_path(root_);
  const SecurityFiles files = CheckKeystore("ks/", "uav_0");
  EXPECT_EQ(files.certificate, (keystore_ / "identities/uav_0/cert.pem").string());
  const std::string message = Refusal("ks", "uav_9");
  fs::current_path(cwd);
  EXPECT_EQ(message, "ks/identities/uav_9/cert.pem (identity uav_9): missing");
}

TEST_F(SecurityTest, UnknownIdentityIsMissingCertificate) {
  ExpectRefused(keystore_, "uav_7", "identities/uav_7/cert.pem", "missing");
}

TEST_F(SecurityTest, IdentityMustBeAPlainName) {
  for (const std::string bad : {"", "..", "../ks/identities/uav_0", "uav 0"}) {
    try {
      CheckKeystore(keystore_.string(), bad);
      ADD_FAILURE() << "accepted identity '" << bad << "'";
    } catch (const SecurityError& e) {
      EXPECT_NE(std::string(e.what()).find("must be a plain name"), std::string::npos) << e.what();
    }
  }
}

TEST_F(SecurityTest, EachMissingFileIsNamed) {
  for (const std::string file : {"ca/identity_ca.pem", "ca/permissions_ca.pem", "governance.p7s",
                                 "identities/uav_1/cert.pem", "identities/uav_1/key.pem",
                                 "identities/uav_1/permissions.p7s"}) {
    const fs::path ks = Copy("missing");
    ASSERT_TRUE(fs::remove(ks / file)) << file;
    ExpectRefused(ks, "uav_1", file, "missing");
  }
}

TEST_F(SecurityTest, DirectoryInPlaceOfFileIsRefused) {
  const fs::path ks = Copy("directory");
  fs::remove(ks / "identities/uav_1/permissions.p7s");
  fs::create_directory(ks / "identities/uav_1/permissions.p7s");
  ExpectRefused(ks, "uav_1", "identities/uav_1/permissions.p7s", "not a regular file");
}

// Root reads a chmod 000 file and enters a chmod 000 directory (CAP_DAC_OVERRIDE), so as
// root these checks run in a child that has become the unprivileged user nobody, with the
// keystore copy's directories opened to it (except the one under test).
TEST_F(SecurityTest, UnreadableFileIsRefused) {
  const fs::path ks = Copy("unreadable");
  OpenTo(ks, {"ca", "identities", "identities/uav_1"});
  const fs::path key = ks / "identities/uav_1/key.pem";
  ASSERT_EQ(chmod(key.c_str(), 0), 0);
  EXPECT_EQ(RefusalUnprivileged(ks, "uav_1"),
            (ks / "identities/uav_1/key.pem").string() +
                " (identity uav_1): cannot be read: Permission denied");
}

TEST_F(SecurityTest, UnreachableDirectoryIsNotMistakenForMissing) {
  const fs::path ks = Copy("unreachable");
  OpenTo(ks, {"ca", "identities"});
  const fs::path dir = ks / "identities/uav_1";
  ASSERT_EQ(chmod(dir.c_str(), 0), 0);
  EXPECT_EQ(RefusalUnprivileged(ks, "uav_1"),
            (ks / "identities/uav_1/cert.pem").string() +
                " (identity uav_1): cannot be read: Permission denied");
  ASSERT_EQ(chmod(dir.c_str(), 0700), 0);
}

TEST_F(SecurityTest, GarbageInsteadOfPemIsRefused) {
  const fs::path ks = Copy("garbage");
  WriteText(ks / "identities/uav_1/cert.pem", "not a certificate\n");
  ExpectRefused(ks, "uav_1", "identities/uav_1/cert.pem", "not a PEM certificate");
  WriteText(ks / "ca/identity_ca.pem", "");
  ExpectRefused(ks, "uav_1", "ca/identity_ca.pem", "empty");
}

TEST_F(SecurityTest, ForeignCaCertificateIsRefused) {
  ExpectRefused(keystore_, "bad_foreign", "identities/bad_foreign/cert.pem",
                "certificate not signed by the identity CA " +
                    (keystore_ / "ca/identity_ca.pem").string() +
                    " (its issuer is CN=foreign CA,O=wildfire-swarm,C=US)");
}

TEST_F(SecurityTest, ExpiredCertificateIsRefused) {
  ExpectRefused(keystore_, "bad_expired", "identities/bad_expired/cert.pem",
                "certificate expired on 2021-01-01T00:00:00Z");
}

TEST_F(SecurityTest, TheCheckIsAtTheGivenTime) {
  // The CAs and the certificates live 10 years from today and the CAs are checked first:
  // 11 years on the identity CA has expired, a year ago it was not yet valid.
  ExpectRefused(keystore_, "uav_0", "ca/identity_ca.pem", "identity CA expired on",
                std::time(nullptr) + 11 * kYear_s);
  ExpectRefused(keystore_, "uav_0", "ca/identity_ca.pem", "identity CA is not valid before",
                std::time(nullptr) - kYear_s);
  EXPECT_EQ(Refusal(keystore_, "uav_0", std::time(nullptr) + 9 * kYear_s), "");
}

TEST_F(SecurityTest, KeyOfAnotherIdentityIsRefused) {
  const fs::path ks = Copy("wrong_key");
  fs::copy_file(ks / "identities/uav_0/key.pem", ks / "identities/uav_1/key.pem",
                fs::copy_options::overwrite_existing);
  ExpectRefused(
      ks, "uav_1", "identities/uav_1/key.pem",
      "private key does not match the certificate " + (ks / "identities/uav_1/cert.pem").string());
}

TEST_F(SecurityTest, PermissionsSignedByTheWrongCaAreRefused) {
  ExpectRefused(keystore_, "bad_wrong-signer", "identities/bad_wrong-signer/permissions.p7s",
                "not signed by the permissions CA " +
                    (keystore_ / "ca/permissions_ca.pem").string() +
                    ", signed by CN=wildfire-swarm identity CA,O=wildfire-swarm,C=US");
}

TEST_F(SecurityTest, GovernanceSignedByTheWrongCaIsRefused) {
  const fs::path ks = Copy("wrong_governance");
  fs::copy_file(ks / "identities/bad_wrong-signer/permissions.p7s", ks / "governance.p7s",
                fs::copy_options::overwrite_existing);
  ExpectRefused(ks, "uav_1", "governance.p7s", "not signed by the permissions CA");
}

TEST_F(SecurityTest, PermissionsEditedAfterSigningAreRefused) {
  // uav_1 widening its own grant to UAV 3's partition breaks the signature.
  const fs::path ks = Copy("edited");
  const fs::path p7s = ks / "identities/uav_1/permissions.p7s";
  std::string text = ReadText(p7s);
  const std::string from = "<partition>uav_1</partition>";
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "<partition>uav_3</partition>");
  WriteText(p7s, text);
  ExpectRefused(ks, "uav_1", "identities/uav_1/permissions.p7s",
                "not signed by the permissions CA");
}

TEST_F(SecurityTest, PermissionsOfAnotherSubjectAreRefused) {
  ExpectRefused(keystore_, "bad_other-subject", "identities/bad_other-subject/permissions.p7s",
                "no grant for the certificate's subject CN=bad_other-subject,O=wildfire-swarm,C=US "
                "(grants: CN=other_bad_other-subject,O=wildfire-swarm,C=US)");
  // Another UAV's (properly signed) permissions file does not serve either.
  const fs::path ks = Copy("swapped");
  fs::copy_file(ks / "identities/uav_0/permissions.p7s", ks / "identities/uav_1/permissions.p7s",
                fs::copy_options::overwrite_existing);
  ExpectRefused(ks, "uav_1", "identities/uav_1/permissions.p7s",
                "no grant for the certificate's subject CN=uav_1,O=wildfire-swarm,C=US");
}

TEST_F(SecurityTest, ExpiredGrantIsRefused) {
  ExpectRefused(
      keystore_, "bad_expired-grant", "identities/bad_expired-grant/permissions.p7s",
      "grant for CN=bad_expired-grant,O=wildfire-swarm,C=US is valid from 2020-01-01T00:00:00 to "
      "2021-01-01T00:00:00 (local time), not now");
}

TEST_F(SecurityTest, ApplySecuritySetsThePluginsWithFileUris) {
  const SecurityFiles files = CheckKeystore(keystore_.string(), "uav_2");
  eprosima::fastdds::dds::DomainParticipantQos qos;
  qos.properties().properties().emplace_back("dds.sec.auth.plugin", "stale");
  ApplySecurity(files, &qos);
  ApplySecurity(files, &qos);  // twice: still one property of each name
  auto value = [&](const std::string& name) {
    int count = 0;
    std::string found;
    for (const auto& p : qos.properties().properties()) {
      if (p.name() == name) {
        ++count;
        found = p.value();
      }
    }
    EXPECT_EQ(count, 1) << name;
    return found;
  };
  const std::string ks = "file://" + keystore_.string();
  EXPECT_EQ(value("dds.sec.auth.plugin"), "builtin.PKI-DH");
  EXPECT_EQ(value("dds.sec.auth.builtin.PKI-DH.identity_ca"), ks + "/ca/identity_ca.pem");
  EXPECT_EQ(value("dds.sec.auth.builtin.PKI-DH.identity_certificate"),
            ks + "/identities/uav_2/cert.pem");
  EXPECT_EQ(value("dds.sec.auth.builtin.PKI-DH.private_key"), ks + "/identities/uav_2/key.pem");
  EXPECT_EQ(value("dds.sec.access.plugin"), "builtin.Access-Permissions");
  EXPECT_EQ(value("dds.sec.access.builtin.Access-Permissions.permissions_ca"),
            ks + "/ca/permissions_ca.pem");
  EXPECT_EQ(value("dds.sec.access.builtin.Access-Permissions.governance"), ks + "/governance.p7s");
  EXPECT_EQ(value("dds.sec.access.builtin.Access-Permissions.permissions"),
            ks + "/identities/uav_2/permissions.p7s");
  EXPECT_EQ(value("dds.sec.crypto.plugin"), "builtin.AES-GCM-GMAC");
}

TEST_F(SecurityTest, ApplySecurityRefusesRelativePathsAndNullQos) {
  SecurityFiles files = CheckKeystore(keystore_.string(), "uav_2");
  files.private_key = "identities/uav_2/key.pem";
  eprosima::fastdds::dds::DomainParticipantQos qos;
  try {
    ApplySecurity(files, &qos);
    ADD_FAILURE() << "accepted a relative path";
  } catch (const SecurityError& e) {
    EXPECT_EQ(
        std::string(e.what()),
        "ApplySecurity: SecurityFiles.private_key = 'identities/uav_2/key.pem' (identity uav_2): "
        "must be an absolute path");
  }
  EXPECT_THROW(ApplySecurity(CheckKeystore(keystore_.string(), "uav_2"), nullptr), SecurityError);
}

}  // namespace
}  // namespace wildfire
