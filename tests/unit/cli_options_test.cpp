// Program options every service shares (node/cli_options.hpp), the default config lookup
// (node/install_paths.hpp) and the --version text (node/version.hpp).
#include <dds/version.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "node/cli_options.hpp"
#include "node/fleet.hpp"
#include "node/install_paths.hpp"
#include "node/version.hpp"

namespace dive::node {
namespace {
namespace fs = std::filesystem;

// A scratch tree: <root>/prefix/bin/prog (an installed layout) and <root>/src/config (a source tree).
class ConfigLookup : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(exe_.parent_path());
    fs::create_directories(source_config_);
  }
  void TearDown() override { fs::remove_all(root_); }
  void install_share_config() { fs::create_directories(installed_config_); }
  const fs::path root_ = fs::temp_directory_path() / ("cli_options_test." + std::to_string(::getpid()));
  const fs::path exe_ = root_ / "prefix/bin/prog";
  const fs::path installed_config_ = root_ / "prefix/share/dive/config";
  const fs::path source_config_ = root_ / "src/config";
};

TEST_F(ConfigLookup, InstalledShareDirectoryWinsOverTheSourceTree) {
  install_share_config();
  EXPECT_EQ(default_config_dir(exe_, source_config_), installed_config_.string());
}

TEST_F(ConfigLookup, SourceTreeWhenNotInstalled) {
  EXPECT_EQ(default_config_dir(exe_, source_config_), source_config_.string());
}

TEST_F(ConfigLookup, RelativeConfigWhenNeitherExists) {
  fs::remove_all(source_config_);
  EXPECT_EQ(default_config_dir(exe_, source_config_), "config");
  EXPECT_EQ(default_config_dir({}, {}), "config");
}

TEST_F(ConfigLookup, AFileNamedConfigIsNotADirectory) {
  fs::create_directories(installed_config_.parent_path());
  { std::ofstream(installed_config_) << "not a directory\n"; }
  EXPECT_EQ(default_config_dir(exe_, source_config_), source_config_.string());
}

TEST(ConfigLookupOfThisProcess, IsTheSourceTreeConfigForABuildTreeBinary) {
  // This test binary lives in the build tree: no share/dive/config beside it, so the baked-in source config/.
  EXPECT_EQ(default_config_dir(), DIVE_TEST_SOURCE_CONFIG_DIR);
  EXPECT_EQ(executable_path().filename(), "cli_options_test");
}

TEST(Version, TextNamesProgramVersionRevisionAndCyclone) {
  EXPECT_EQ(version_text("divectl", {"1.2.3", "0123456789ab", "0.10.2"}),
            "divectl 1.2.3 (git 0123456789ab) Cyclone DDS 0.10.2");
}

TEST(Version, BuildInfoIsThisBuilds) {
  const auto b = build_info();
  EXPECT_EQ(b.project_version, DIVE_TEST_PROJECT_VERSION);
  EXPECT_EQ(b.dds_version, DDS_VERSION);
  EXPECT_FALSE(b.git_revision.empty());
}

// Parses argv with the common options and one subcommand "sub" (as divectl declares them).
struct Parsed {
  CommonOptions o;
  int rc = -1;
};
Parsed parse(std::vector<std::string> args) {
  Parsed p;
  CLI::App app{"test"};
  add_common_options(app, p.o);
  double value = 0.0;
  app.add_subcommand("sub")->add_option("value", value);
  std::vector<const char*> argv{"prog"};
  for (const auto& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
    p.rc = 0;
  } catch (const CLI::ParseError& e) {
    p.rc = e.get_exit_code();
  }
  return p;
}

TEST(CommonOptions, GlobalOptionAfterTheSubcommandEqualsBefore) {
  const auto after = parse({"sub", "10", "--domain", "5", "--vehicle", "sub7"});
  const auto before = parse({"--domain", "5", "--vehicle", "sub7", "sub", "10"});
  ASSERT_EQ(after.rc, 0);
  ASSERT_EQ(before.rc, 0);
  EXPECT_EQ(after.o.domain, 5);
  EXPECT_EQ(before.o.domain, 5);
  EXPECT_EQ(after.o.vehicle_id, "sub7");
}

TEST(CommonOptions, VehicleAloneIsAFleetOfOne) {
  ::unsetenv("DIVE_VEHICLES");
  const auto p = parse({"--vehicle", "sub7"});
  ASSERT_EQ(p.rc, 0);
  EXPECT_EQ(p.o.vehicle_ids, (std::vector<std::string>{"sub7"}));
  EXPECT_EQ(parse({}).o.vehicle_ids, (std::vector<std::string>{"sub1"}));
}

TEST(CommonOptions, VehiclesReplacesVehicleAndWorksAfterTheSubcommand) {
  ::unsetenv("DIVE_VEHICLES");
  const auto p = parse({"sub", "1", "--vehicle", "x", "--vehicles", "v08..v11,z"});
  ASSERT_EQ(p.rc, 0);
  EXPECT_EQ(p.o.vehicle_ids, (std::vector<std::string>{"v08", "v09", "v10", "v11", "z"}));
  EXPECT_EQ(p.o.vehicle_id, "x");  // the one a client addresses: --vehicle, given
  EXPECT_EQ(parse({"--vehicles", "v08..v11"}).o.vehicle_id, "v08");  // else the list's first
  ::setenv("DIVE_VEHICLES", "", 1);  // compose passes an empty one when no fleet is asked for
  EXPECT_EQ(parse({"--vehicle", "sub7"}).o.vehicle_ids, (std::vector<std::string>{"sub7"}));
  ::setenv("DIVE_VEHICLES", "a1..a3", 1);
  EXPECT_EQ(parse({}).o.vehicle_ids, (std::vector<std::string>{"a1", "a2", "a3"}));
  ::unsetenv("DIVE_VEHICLES");
}

TEST(CommonOptions, BadVehicleListIsAUsageError) {
  for (const char* bad : {"sub1,,sub2", "sub5..sub1", "a1..b3", "sub1,sub1", "sub1..sub100000", ""})
    EXPECT_NE(parse({"--vehicles", bad}).rc, 0) << bad;
  EXPECT_NE(parse({"--vehicle", "has space"}).rc, 0);
  EXPECT_NE(parse({"--vehicle", std::string(33, 'x')}).rc, 0);
}

TEST(VehicleList, RangesKeepTheFirstEndsPaddingAndListsKeepOrder) {
  EXPECT_EQ(parse_vehicle_list("sub1..sub3"), (std::vector<std::string>{"sub1", "sub2", "sub3"}));
  EXPECT_EQ(parse_vehicle_list("v098..v101"), (std::vector<std::string>{"v098", "v099", "v100", "v101"}));
  EXPECT_EQ(parse_vehicle_list(" b , a "), (std::vector<std::string>{"b", "a"}));
  EXPECT_EQ(parse_vehicle_list("sub1..sub50").size(), 50u);
  EXPECT_EQ(parse_vehicle_list("x7..x7"), (std::vector<std::string>{"x7"}));
}

TEST(VehicleList, RefusesWhatCannotBeAnInstanceKey) {
  EXPECT_THROW((void)parse_vehicle_list(std::string(33, 'a')), std::invalid_argument);  // IDL string<32>
  EXPECT_NO_THROW((void)parse_vehicle_list(std::string(32, 'a')));
  EXPECT_THROW((void)parse_vehicle_list("a..b"), std::invalid_argument);  // no numbers
  EXPECT_THROW((void)parse_vehicle_list("s1..s501"), std::invalid_argument);  // over kMaxVehiclesPerProcess
  EXPECT_NO_THROW((void)parse_vehicle_list("s1..s500"));
  EXPECT_THROW((void)parse_vehicle_list("s1..s3,s2"), std::invalid_argument);  // duplicate
}

TEST(CommonOptions, UnknownOptionAfterTheSubcommandIsStillAnError) {
  EXPECT_NE(parse({"sub", "10", "--bogus"}).rc, 0);
}

TEST(CommonOptions, ConfigFlagOverEnvironmentOverLocatedDefault) {
  ::unsetenv("DIVE_CONFIG");
  EXPECT_EQ(parse({}).o.config_dir, DIVE_TEST_SOURCE_CONFIG_DIR);
  ::setenv("DIVE_CONFIG", "/from/env", 1);
  EXPECT_EQ(parse({}).o.config_dir, "/from/env");
  EXPECT_EQ(parse({"--config", "/from/flag"}).o.config_dir, "/from/flag");
  ::unsetenv("DIVE_CONFIG");
}

TEST(CommonOptions, VersionFlagExitsZero) { EXPECT_EQ(parse({"--version"}).rc, 0); }

TEST(CommonOptions, HelpListsTheEnvironment) {
  CLI::App app{"test"};
  CommonOptions o;
  add_common_options(app, o);
  const std::string help = app.help();
  for (const char* env : {"DIVE_DOMAIN", "DIVE_VEHICLE_ID", "DIVE_CONFIG", "DIVE_LOG_LEVEL", "DIVE_HEARTBEAT_FILE",
                          "DIVE_KEYSTORE", "DIVE_ENCLAVE", "DIVE_INSECURE", "CYCLONEDDS_URI", "DIVE_DDS_INTERFACE",
                          "DIVE_VEHICLES", "DIVE_REALTIME"})
    EXPECT_NE(help.find(env), std::string::npos) << env << " missing from:\n" << help;
  EXPECT_NE(help.find("--version"), std::string::npos);
}

}  // namespace
}  // namespace dive::node
