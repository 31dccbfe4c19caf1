// The scenario's key tables (io/key_table.h, io/scenario.cc) are the README's (issue 11 item 2):
// the rows the loader reads with are printed into the README's tables, so a key added, renamed or
// re-documented fails here until the README shows it (the message prints the table to paste).
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "io/scenario.h"
#include "tests/support/files.h"
#include "tests/support/markdown.h"

namespace cfswarm {
namespace {

namespace fs = std::filesystem;

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST_CASE("README: the scenario key tables are the ones generated from the loader's rows") {
  const std::string readme = test::ReadFile(fs::path(CFSWARM_SOURCE_DIR) / "README.md");
  REQUIRE(!readme.empty());
  std::vector<std::string> generated;
  for (const KeyTableDoc& table : ScenarioKeyTables()) {
    const std::string markdown = MarkdownKeyTable(table.keys);
    generated.push_back(markdown);
    const std::string name = table.name, caption = table.caption;
    CAPTURE(name);
    INFO("expected in README.md:\n" << caption << ":\n\n" << markdown);
    CHECK(Contains(readme, std::string(table.caption) + ":\n\n" + markdown));
  }
  CHECK(generated.size() == 4);
  // The other way: no key table in the README that no rows make.
  const std::string header = "| key | type, unit | default | meaning and checks |\n";
  const std::vector<std::string> tables = test::MarkdownTables(readme, header);
  for (const std::string& table : tables) {
    CAPTURE(table);
    CHECK(std::find(generated.begin(), generated.end(), table) != generated.end());
  }
  CHECK(tables.size() == 4);
}

TEST_CASE("scenario key tables: every key once per map, a sub-key under a documented map") {
  for (const KeyTableDoc& table : ScenarioKeyTables()) {
    const std::string name = table.name;
    CAPTURE(name);
    std::vector<std::string> keys;
    for (const KeyDoc& d : table.keys) {
      CAPTURE(d.key);
      CHECK(!d.type.empty());
      CHECK(!d.default_text.empty());
      CHECK(!d.doc.empty());
      CHECK(std::find(keys.begin(), keys.end(), d.key) == keys.end());
      // "a.b" and "a[].b" follow a row for "a".
      const std::size_t dot = d.key.rfind('.');
      if (dot != std::string::npos) {
        std::string parent = d.key.substr(0, dot);
        if (parent.size() > 2 && parent.compare(parent.size() - 2, 2, "[]") == 0)
          parent.resize(parent.size() - 2);
        CHECK(std::find(keys.begin(), keys.end(), parent) != keys.end());
      }
      keys.push_back(d.key);
    }
    CHECK(keys.size() >= 4);
  }
}

}  // namespace
}  // namespace cfswarm
