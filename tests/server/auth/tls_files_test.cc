// TLS files (server/auth/tls_files.h): a certificate and key that load, and clear refusals
// naming the flag for every way they can be wrong.
#include "server/auth/tls_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

namespace uavrecon::server::auth {
namespace {
using ::testing::HasSubstr;

const std::filesystem::path kTestData = UAVRECON_TLS_TESTDATA;

TlsFiles Pair() { return {kTestData / "server_cert.pem", kTestData / "server_key.pem"}; }

TEST(TlsFilesTest, NoFilesIsPlaintextAndOk) {
  EXPECT_FALSE(TlsFiles{}.enabled());
  EXPECT_TRUE(ValidateTlsFiles(TlsFiles{}).ok());
}

TEST(TlsFilesTest, AMatchingPairLoads) {
  EXPECT_TRUE(ValidateTlsFiles(Pair()).ok()) << ValidateTlsFiles(Pair());
  absl::StatusOr<std::shared_ptr<SSL_CTX>> context = MakeServerSslContext(Pair());
  ASSERT_TRUE(context.ok()) << context.status();
  EXPECT_NE(context->get(), nullptr);
  absl::StatusOr<TlsPem> pem = ReadTlsPem(Pair());
  ASSERT_TRUE(pem.ok()) << pem.status();
  EXPECT_THAT(pem->certificate_chain, HasSubstr("BEGIN CERTIFICATE"));
  EXPECT_THAT(pem->private_key, HasSubstr("PRIVATE KEY"));
}

TEST(TlsFilesTest, RefusesHalfAPairAKeyOfAnotherCertificateAndFilesThatAreNotPem) {
  const std::string not_pem = ::testing::TempDir() + "/tls_files_test_not_pem.txt";
  std::ofstream(not_pem) << "hello";
  const std::pair<TlsFiles, const char*> cases[] = {
      {{kTestData / "server_cert.pem", ""}, "TLS needs both --tls-cert and --tls-key"},
      {{"", kTestData / "server_key.pem"}, "TLS needs both --tls-cert and --tls-key"},
      {{kTestData / "absent.pem", kTestData / "server_key.pem"}, "--tls-cert '"},
      {{not_pem, kTestData / "server_key.pem"}, "is not a PEM certificate"},
      {{kTestData / "server_cert.pem", not_pem}, "is not a PEM private key"},
      {{kTestData / "server_cert.pem", kTestData / "other_key.pem"},
       "does not match the certificate of --tls-cert"},
  };
  for (const auto& [files, message] : cases) {
    const absl::Status status = ValidateTlsFiles(files);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << message;
    EXPECT_THAT(status.message(), HasSubstr(message));
  }
}

}  // namespace
}  // namespace uavrecon::server::auth
