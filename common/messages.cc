#include "common/messages.h"

#include <sstream>

#include "common/parameters.h"

namespace grainflow {

std::string elide(const std::string& value, std::size_t max) {
  if (value.size() <= max) return value;
  std::size_t head = max > 24 ? max - 24 : max / 2;
  // Do not cut a UTF-8 sequence in two.
  while (head > 0 && (static_cast<unsigned char>(value[head]) & 0xC0) == 0x80) --head;
  return value.substr(0, head) + "... (" + std::to_string(value.size()) + " characters)";
}

namespace {

std::string elide_words(const std::string& line) {
  std::string out, word;
  auto flush = [&] {
    out += elide(word);
    word.clear();
  };
  for (char c : line) {
    if (c == ' ') {
      flush();
      out += c;
    } else {
      word += c;
    }
  }
  flush();
  return out;
}

}  // namespace

std::string format_error(const std::string& prefix, const std::string& what) {
  std::istringstream in(what);
  std::string line, out;
  bool first = true;
  while (std::getline(in, line)) {
    line = trim(line);
    if (line.empty()) continue;
    out += first ? prefix + ": " + elide_words(line) : "\n  " + elide_words(line);
    first = false;
  }
  if (first) out = prefix + ": unknown error";
  return out;
}

}  // namespace grainflow
