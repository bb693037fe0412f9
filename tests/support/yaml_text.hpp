#pragma once
/// Splicing YAML text into inline test scenarios: `text` with every non-empty line indented
/// by `spaces` more, so a fragment written at one depth nests under a template's keys.

#include <cstddef>
#include <string>

namespace canyon::test {

inline std::string indent(const std::string& text, int spaces) {
  std::string out;
  const std::string pad(static_cast<std::size_t>(spaces), ' ');
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    const std::string line = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    out += (line.empty() ? "" : pad) + line + "\n";
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

}  // namespace canyon::test
