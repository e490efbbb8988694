// The bad-input corpus tests/data/bad: every malformed vessel (*.toml) and scenario
// (scenario_*.toml) file must be refused with InvalidInput and a ONE-line message
// "FILE:LINE: ..." naming the expected key (manifest tests/data/bad/EXPECTED.txt).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "shipstab/vessel_io.h"

namespace shipstab {
namespace {

namespace fs = std::filesystem;

const fs::path kBadDir = fs::path(SHIPSTAB_SOURCE_DIR) / "tests" / "data" / "bad";

struct Entry {
  std::string file;
  std::string line;
  std::string word;
};

std::vector<Entry> read_manifest() {
  std::ifstream in(kBadDir / "EXPECTED.txt");
  EXPECT_TRUE(in.good()) << "cannot open " << (kBadDir / "EXPECTED.txt");
  std::vector<Entry> entries;
  std::string text;
  while (std::getline(in, text)) {
    if (text.empty() || text[0] == '#') continue;
    std::istringstream fields(text);
    Entry e;
    fields >> e.file >> e.line >> e.word;
    EXPECT_FALSE(e.word.empty()) << "manifest line '" << text << "' needs 3 fields";
    std::string extra;
    EXPECT_FALSE(fields >> extra) << "manifest line '" << text << "' has more than 3 fields";
    entries.push_back(e);
  }
  return entries;
}

TEST(BadCorpus, EveryFileIsRefusedWithAOneLineMessageNamingFileLineAndKey) {
  const auto entries = read_manifest();
  std::size_t vessels = 0, scenarios = 0;
  for (const auto& e : entries) {
    SCOPED_TRACE(e.file);
    const fs::path path = kBadDir / e.file;
    ASSERT_TRUE(fs::is_regular_file(path)) << path << " is in the manifest but missing";
    const bool scenario = e.file.rfind("scenario_", 0) == 0;
    (scenario ? scenarios : vessels) += 1;
    std::string message;
    try {
      if (scenario)
        (void)load_scenario(path);
      else
        (void)load_vessel(path);
      ADD_FAILURE() << e.file << " was accepted";
      continue;
    } catch (const InvalidInput& err) {
      message = err.what();
    } catch (const std::exception& err) {
      ADD_FAILURE() << e.file << " threw a non-InvalidInput exception: " << err.what();
      continue;
    }
    std::cout << "  " << e.file << " -> " << message.substr(kBadDir.string().size() + 1) << "\n";
    EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
    EXPECT_EQ(message.find('\r'), std::string::npos) << "not one line: " << message;
    const std::string prefix = path.string() + ":" + e.line + ":";
    EXPECT_EQ(message.rfind(prefix, 0), 0u) << "expected prefix '" << prefix << "': " << message;
    EXPECT_NE(message.find(e.word), std::string::npos)
        << "expected '" << e.word << "' in: " << message;
  }
  EXPECT_GE(vessels, 30u);
  EXPECT_GE(scenarios, 8u);
}

TEST(BadCorpus, EveryTomlFileInTheFolderIsInTheManifest) {
  std::set<std::string> listed;
  for (const auto& e : read_manifest()) {
    EXPECT_TRUE(listed.insert(e.file).second) << e.file << " is listed twice";
  }
  std::size_t count = 0;
  for (const auto& item : fs::directory_iterator(kBadDir)) {
    if (item.path().extension() != ".toml") continue;
    ++count;
    EXPECT_TRUE(listed.count(item.path().filename().string()))
        << item.path().filename() << " is not in EXPECTED.txt";
  }
  EXPECT_EQ(count, listed.size());
}

}  // namespace
}  // namespace shipstab
