// Internal to the BVH reader: a cursor over the text that splits it into
// whitespace-separated tokens and keeps the line and column of each, so every
// error can say "name:line:column: message". Line breaks are LF, CRLF or a
// lone CR; columns count bytes from 1 (a tab is one column).
//
// The lexer borrows the text and the source name; both must outlive it.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "mocapdb/status.h"

namespace mocapdb::bvh_internal {

struct Token {
  std::string_view text;  // empty at the end of the input
  size_t line = 1;
  size_t column = 1;
};

inline bool IsInlineSpace(char c) { return c == ' ' || c == '\t' || c == '\f' || c == '\v'; }
inline bool IsLineBreak(char c) { return c == '\n' || c == '\r'; }
inline bool IsSpace(char c) { return IsInlineSpace(c) || IsLineBreak(c); }

// ASCII case-insensitive equality (BVH keywords are matched this way).
bool EqualsIgnoreCase(std::string_view a, std::string_view b);

// `text` quoted for a message: at most 32 bytes, bytes outside printable
// ASCII shown as \xNN (binary input must not reach the terminal raw).
std::string Quoted(std::string_view text);

// The end of the message for a number that is finite as a double but not as
// the float32 it is stored as (1e39, 1e308): refused, never stored as inf.
inline constexpr std::string_view kOutOfFloatRange =
    "is outside the float32 range (values are stored as finite float32)";

class Lexer {
 public:
  Lexer(std::string_view text, std::string_view source_name);

  // Skips whitespace and line breaks, then returns the next token.
  Token Next();
  // The rest of the current line, without surrounding inline whitespace, and
  // consumes the line break after it. Used for names, which may hold spaces.
  Token RestOfLine();
  // Consumes one line break at the cursor if there is one; true if it did.
  bool ConsumeLineBreak();

  // "name:line:column: message" as an InvalidArgument status.
  Status Error(size_t line, size_t column, std::string_view message) const;
  Status Error(const Token& token, std::string_view message) const {
    return Error(token.line, token.column, message);
  }
  // The same text for a warning.
  std::string Where(size_t line, size_t column, std::string_view message) const;

  // Raw access for the frame reader's tight loop, which walks the bytes itself
  // and hands the cursor back with Reset.
  const char* position() const { return pos_; }
  const char* end() const { return end_; }
  size_t line() const { return line_; }
  const char* line_start() const { return line_start_; }
  size_t ColumnOf(const char* p) const { return static_cast<size_t>(p - line_start_) + 1; }
  void Reset(const char* position, size_t line, const char* line_start) {
    pos_ = position;
    line_ = line;
    line_start_ = line_start;
  }

 private:
  const char* pos_;
  const char* end_;
  const char* line_start_;
  size_t line_ = 1;
  std::string_view source_name_;
};

}  // namespace mocapdb::bvh_internal
