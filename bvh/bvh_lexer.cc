#include <cstdio>

#include "bvh/bvh_lexer_internal.h"

namespace mocapdb::bvh_internal {

bool EqualsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

std::string Quoted(std::string_view text) {
  constexpr size_t kMaxShown = 32;
  std::string out = "'";
  for (size_t i = 0; i < text.size() && i < kMaxShown; ++i) {
    unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    }
  }
  if (text.size() > kMaxShown) out += "...";
  out += "'";
  return out;
}

Lexer::Lexer(std::string_view text, std::string_view source_name)
    : pos_(text.data()),
      end_(text.data() + text.size()),
      line_start_(text.data()),
      source_name_(source_name) {
  // A UTF-8 byte order mark is not part of the first token.
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") pos_ += 3;
}

bool Lexer::ConsumeLineBreak() {
  if (pos_ == end_ || !IsLineBreak(*pos_)) return false;
  if (*pos_ == '\r' && pos_ + 1 != end_ && pos_[1] == '\n') ++pos_;
  ++pos_;
  ++line_;
  line_start_ = pos_;
  return true;
}

Token Lexer::Next() {
  while (pos_ != end_ && IsSpace(*pos_)) {
    if (!ConsumeLineBreak()) ++pos_;
  }
  const char* begin = pos_;
  while (pos_ != end_ && !IsSpace(*pos_)) ++pos_;
  return Token{std::string_view(begin, static_cast<size_t>(pos_ - begin)), line_, ColumnOf(begin)};
}

Token Lexer::RestOfLine() {
  while (pos_ != end_ && IsInlineSpace(*pos_)) ++pos_;
  const char* begin = pos_;
  while (pos_ != end_ && !IsLineBreak(*pos_)) ++pos_;
  const char* stop = pos_;
  while (stop != begin && IsInlineSpace(stop[-1])) --stop;
  Token token{std::string_view(begin, static_cast<size_t>(stop - begin)), line_, ColumnOf(begin)};
  ConsumeLineBreak();
  return token;
}

std::string Lexer::Where(size_t line, size_t column, std::string_view message) const {
  std::string out(source_name_);
  out += ':';
  out += std::to_string(line);
  out += ':';
  out += std::to_string(column);
  out += ": ";
  out += message;
  return out;
}

Status Lexer::Error(size_t line, size_t column, std::string_view message) const {
  return Status::InvalidArgument(Where(line, column, message));
}

}  // namespace mocapdb::bvh_internal
