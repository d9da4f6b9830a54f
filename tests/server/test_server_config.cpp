// The server's config file (server/src/server_config.hpp): lines read into the arguments the
// command-line parser takes, comments and blank lines skipped, bare flags, each bad line refused
// naming FILE:LINE, and the command line after the file so that it overrides it.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "server_config.hpp"

namespace ws = wheelset::server;

namespace {

const std::vector<ws::OptionSpec> kOptions = {{"store"}, {"listen"}, {"workers"}, {"insecure", false}};

std::vector<std::string> texts(const std::vector<ws::Argument>& args) {
  std::vector<std::string> out;
  for (const auto& a : args) out.push_back(a.text);
  return out;
}

// The message of the ConfigError that parsing `text` throws ("" when it throws none).
std::string errorOf(const std::string& text) {
  try {
    ws::parseConfigText(text, "server.conf", kOptions);
  } catch (const ws::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ServerConfig, LinesBecomeArgumentsSkippingCommentsAndBlankLines) {
  const auto args = ws::parseConfigText(
      "# the shared server\n"
      "\n"
      "store = /var/lib/wheelset/jobs.sqlite\n"
      "   listen=0.0.0.0:50051   # all interfaces\n"
      "\t\n"
      "insecure\n",
      "server.conf", kOptions);
  EXPECT_EQ(texts(args), (std::vector<std::string>{"--store", "/var/lib/wheelset/jobs.sqlite", "--listen", "0.0.0.0:50051",
                                                   "--insecure"}));
  ASSERT_EQ(args.size(), 5u);
  EXPECT_EQ(args[0].origin, "server.conf:3");
  EXPECT_EQ(args[3].origin, "server.conf:4");  // a value carries its line
  EXPECT_EQ(args[4].origin, "server.conf:6");
}

TEST(ServerConfig, AValueKeepsItsInnerSpacesAndEqualsSigns) {
  const auto args = ws::parseConfigText("listen = a b=c\n", "f", kOptions);
  EXPECT_EQ(texts(args), (std::vector<std::string>{"--listen", "a b=c"}));
}

TEST(ServerConfig, AnUnknownNameIsRefusedNamingFileLineAndName) {
  const std::string e = errorOf("store = x\n\nstroe = y\n");
  EXPECT_NE(e.find("server.conf:3"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown name 'stroe'"), std::string::npos) << e;
}

TEST(ServerConfig, AMissingValueIsRefused) {
  for (const std::string text : {"workers\n", "workers =\n", "workers =   # none\n"}) {
    const std::string e = errorOf(text);
    EXPECT_NE(e.find("server.conf:1: 'workers' needs a value"), std::string::npos) << text << " -> " << e;
  }
}

TEST(ServerConfig, ABareFlagTakesNoValue) {
  const std::string e = errorOf("insecure = yes\n");
  EXPECT_NE(e.find("server.conf:1: 'insecure' is a flag without a value"), std::string::npos) << e;
}

TEST(ServerConfig, ANameTwiceDashesANestedConfigAndNoNameAreRefused) {
  EXPECT_NE(errorOf("store = a\nstore = b\n").find("server.conf:2: 'store' given twice (first at line 1)"),
            std::string::npos);
  EXPECT_NE(errorOf("--store = a\n").find("server.conf:1: '--store': write the name without"), std::string::npos);
  EXPECT_NE(errorOf("config = other.conf\n").find("server.conf:1: 'config'"), std::string::npos);
  EXPECT_NE(errorOf("= a\n").find("server.conf:1: no name before '='"), std::string::npos);
}

class ServerConfigFile : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (std::filesystem::temp_directory_path() /
             ("wheelset_server_config_" + std::to_string(::getpid()) + ".conf")).string();
    std::ofstream(path_) << "store = from-file.sqlite\nworkers = 3\n";
  }
  void TearDown() override { std::remove(path_.c_str()); }
  std::string path_;
};

TEST_F(ServerConfigFile, TheCommandLineComesAfterTheFileSoItsLastValueWins) {
  // The parser keeps a flag's last value: the command line's --workers 5 overrides the file's 3,
  // wherever --config stands on the command line.
  for (const auto& command_line : {std::vector<std::string>{"--config", path_, "--workers", "5"},
                                   std::vector<std::string>{"--workers", "5", "--config", path_}}) {
    const auto args = ws::expandConfig(command_line, kOptions);
    EXPECT_EQ(texts(args), (std::vector<std::string>{"--store", "from-file.sqlite", "--workers", "3", "--workers", "5"}));
    EXPECT_EQ(args.back().origin, "");  // the command line's
    EXPECT_EQ(args.front().origin, path_ + ":1");
  }
}

TEST_F(ServerConfigFile, WithoutConfigTheCommandLineIsUnchanged) {
  EXPECT_EQ(texts(ws::expandConfig({"--store", "a", "--insecure"}, kOptions)),
            (std::vector<std::string>{"--store", "a", "--insecure"}));
}

TEST_F(ServerConfigFile, AMissingFileASecondConfigOrNoFileNameAreRefused) {
  auto errorOfCommandLine = [](const std::vector<std::string>& command_line) -> std::string {
    try {
      ws::expandConfig(command_line, kOptions);
    } catch (const ws::ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(errorOfCommandLine({"--config", path_ + ".absent"}).find("cannot be read"), std::string::npos);
  EXPECT_NE(errorOfCommandLine({"--config", path_, "--config", path_}).find("--config given twice"), std::string::npos);
  EXPECT_NE(errorOfCommandLine({"--config"}).find("--config needs a file"), std::string::npos);
}

}  // namespace
