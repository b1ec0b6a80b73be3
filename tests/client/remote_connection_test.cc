#include "client/remote_connection.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

namespace uavrecon::client {
namespace {
using ::testing::HasSubstr;

// A command line shaped like `uavrecon`'s: remote subcommands (one nested, as `sweep submit`),
// a local one, and the global options added last, as main.cc does.
struct Cli {
  Cli() {
    app.require_subcommand(1);
    CLI::App* get_command = app.add_subcommand("get", "");
    get_command->add_option("id", get_id);
    AddRemoteOptions(get_command, &get);
    CLI::App* sweep = app.add_subcommand("sweep", "");
    sweep->require_subcommand(1);
    AddRemoteOptions(sweep->add_subcommand("submit", ""), &sweep_submit);
    CLI::App* run = app.add_subcommand("run", "");
    run->add_option("spec", run_spec);
    AddGlobalRemoteOptions(app);
  }
  // Parses `words` (without the program name); the ParseError's message, or "" when parsed.
  std::string Parse(std::vector<std::string> words) {
    std::reverse(words.begin(), words.end());  // CLI11 takes them last first
    try {
      app.parse(words);
    } catch (const CLI::ParseError& error) {
      return error.what();
    }
    return "";
  }

  CLI::App app{"uavrecon"};
  RemoteOptions get, sweep_submit;
  std::string get_id, run_spec;
};

TEST(GlobalRemoteOptionsTest, BeforeTheSubcommandTheyReachIt) {
  Cli cli;
  ASSERT_EQ(cli.Parse({"--server", "10.0.0.1:7", "--timeout", "3.5", "--json", "get", "m"}), "");
  EXPECT_EQ(cli.get_id, "m");
  EXPECT_EQ(cli.get.server, "10.0.0.1:7");
  EXPECT_EQ(cli.get.timeout_s, 3.5);
  EXPECT_TRUE(cli.get.json);
  EXPECT_EQ(cli.sweep_submit.server, "");  // only the subcommand that runs gets them
}

TEST(GlobalRemoteOptionsTest, AfterTheSubcommandTheyWorkAsBefore) {
  Cli cli;
  ASSERT_EQ(cli.Parse({"get", "m", "--server", "10.0.0.1:7", "--timeout", "2"}), "");
  EXPECT_EQ(cli.get.server, "10.0.0.1:7");
  EXPECT_EQ(cli.get.timeout_s, 2.0);
  EXPECT_FALSE(cli.get.json);
}

TEST(GlobalRemoteOptionsTest, GivenOnBothSidesTheOneAfterTheSubcommandWins) {
  Cli cli;
  ASSERT_EQ(cli.Parse({"--server", "before:1", "--timeout", "9", "get", "--server", "after:2", "m"}), "");
  EXPECT_EQ(cli.get.server, "after:2");
  EXPECT_EQ(cli.get.timeout_s, 9.0);
}

TEST(GlobalRemoteOptionsTest, NestedSubcommandsGetThemToo) {
  Cli cli;
  ASSERT_EQ(cli.Parse({"--server", "10.0.0.1:7", "sweep", "submit"}), "");
  EXPECT_EQ(cli.sweep_submit.server, "10.0.0.1:7");
  EXPECT_EQ(cli.get.server, "");
}

TEST(GlobalRemoteOptionsTest, ALocalSubcommandRefusesThem) {
  Cli cli;
  EXPECT_THAT(cli.Parse({"--server", "10.0.0.1:7", "run", "spec.json"}),
              HasSubstr("--server: is not an option of `uavrecon run`"));
  Cli json;
  EXPECT_THAT(json.Parse({"--json", "run", "spec.json"}), HasSubstr("--json: is not an option of `uavrecon run`"));
}

TEST(GlobalRemoteOptionsTest, TheyAreCheckedAsAfterTheSubcommand) {
  Cli before;
  EXPECT_THAT(before.Parse({"--timeout", "0", "get", "m"}), HasSubstr("--timeout"));
  Cli after;
  EXPECT_THAT(after.Parse({"get", "m", "--timeout", "-1"}), HasSubstr("--timeout"));
}

}  // namespace
}  // namespace uavrecon::client
