#include "presentation/terminal_text.h"

#include <cstdint>
#include <cstdio>

#include "mocapdb/phase_query.h"
#include "presentation/utf8.h"

namespace mocapdb::cli {
namespace {

void AppendHex(std::string_view bytes, std::string* out) {
  for (const char c : bytes) {
    char escaped[5];
    std::snprintf(escaped, sizeof escaped, "\\x%02X", static_cast<unsigned char>(c));
    *out += escaped;
  }
}

std::string Escape(std::string_view text, bool keep_line_breaks, bool double_backslashes) {
  std::string out;
  out.reserve(text.size());
  while (!text.empty()) {
    uint32_t code_point = 0;
    const size_t length = DecodeUtf8(text, &code_point);
    const std::string_view sequence = text.substr(0, length == 0 ? 1 : length);
    if (keep_line_breaks && code_point == '\n') {
      out += '\n';
    } else if (length == 0 || code_point < 0x20 || (code_point >= 0x7F && code_point <= 0x9F)) {
      AppendHex(sequence, &out);
    } else if (code_point == '\\' && double_backslashes) {
      out += "\\\\";
    } else {
      out += sequence;
    }
    text.remove_prefix(sequence.size());
  }
  return out;
}

}  // namespace

std::string Printable(std::string_view text) { return Escape(text, false, true); }
std::string PrintableLines(std::string_view text) { return Escape(text, true, false); }
std::string PrintableQueryName(std::string_view name) {
  return Escape(QueryName(name), false, false);
}

}  // namespace mocapdb::cli
