// ConnectionTable (server/http/connection_table.h): the per-client connection count.
#include "server/http/connection_table.h"

#include <gtest/gtest.h>

namespace uavrecon::server::http {
namespace {

TEST(ConnectionTableTest, EachClientMayHoldUpToTheCap) {
  ConnectionTable table(2);
  EXPECT_TRUE(table.Admit("10.0.0.1"));
  EXPECT_TRUE(table.Admit("10.0.0.1"));
  EXPECT_FALSE(table.Admit("10.0.0.1"));
  EXPECT_EQ(table.OpenConnectionsOf("10.0.0.1"), 2);
  EXPECT_TRUE(table.Admit("10.0.0.2")) << "another client is not affected";
  table.Release("10.0.0.1");
  EXPECT_TRUE(table.Admit("10.0.0.1")) << "a closed connection frees its place";
  EXPECT_EQ(table.OpenConnectionsOf("10.0.0.3"), 0);
}

TEST(ConnectionTableTest, AdmittedConnectionReleasesOnlyWhatItWasAdmitted) {
  ConnectionTable table(1);
  {
    AdmittedConnection first(table, "::1");
    EXPECT_TRUE(first.admitted());
    AdmittedConnection second(table, "::1");
    EXPECT_FALSE(second.admitted());
  }
  EXPECT_EQ(table.OpenConnectionsOf("::1"), 0);
}

}  // namespace
}  // namespace uavrecon::server::http
