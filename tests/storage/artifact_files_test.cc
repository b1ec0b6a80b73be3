#include "storage/artifact_files.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace uavrecon::storage {
namespace {
namespace fs = std::filesystem;

TEST(Sha256Test, KnownVectors) {
  // FIPS 180-2 test vectors.
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(WriteFileDurablyTest, WritesReplacesAndLeavesNoTemporary) {
  const fs::path dir = fs::path(::testing::TempDir()) / "durable_write";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path path = dir / "a.bin";
  ASSERT_TRUE(WriteFileDurably(path, "first").ok());
  ASSERT_TRUE(WriteFileDurably(path, std::string(200000, 'x')).ok());
  EXPECT_EQ(fs::file_size(path), 200000u);
  EXPECT_FALSE(fs::exists(dir / "a.bin.tmp"));
  auto digest = Sha256OfFile(path);
  ASSERT_TRUE(digest.ok());
  EXPECT_EQ(*digest, Sha256Hex(std::string(200000, 'x')));
}

TEST(WriteFileDurablyTest, MissingFolderIsAnError) {
  const absl::Status status = WriteFileDurably("/nonexistent-uavrecon-dir/a.bin", "x");
  EXPECT_EQ(status.code(), absl::StatusCode::kInternal);
  EXPECT_NE(status.message().find("/nonexistent-uavrecon-dir/a.bin.tmp"), std::string::npos);
  EXPECT_EQ(Sha256OfFile("/nonexistent-uavrecon-dir/a.bin").status().code(), absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace uavrecon::storage
