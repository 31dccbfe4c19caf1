// Test helper: the Markdown tables of a document, for the tests that check the README's tables
// against the ones generated from the declarations.
#pragma once

#include <string>
#include <vector>

namespace cfswarm::test {

// Every table of `text` whose first line is `header` (with its newline): the header and the
// lines that follow it while they start with '|'.
inline std::vector<std::string> MarkdownTables(const std::string& text, const std::string& header) {
  std::vector<std::string> tables;
  for (std::size_t at = text.find(header); at != std::string::npos;
       at = text.find(header, at + 1)) {
    std::size_t end = at;
    while (end < text.size() && text[end] == '|') {
      const std::size_t eol = text.find('\n', end);
      end = eol == std::string::npos ? text.size() : eol + 1;
    }
    tables.push_back(text.substr(at, end - at));
  }
  return tables;
}

}  // namespace cfswarm::test
