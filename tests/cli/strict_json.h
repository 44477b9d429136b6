// A strict RFC 8259 validator for the commands' --json output: the grammar,
// string escapes, no raw control characters and well-formed UTF-8. It accepts
// exactly what a conforming parser must accept (the lax reader of
// select_commands_test.cc reads values; this one judges validity).
#pragma once

#include <cctype>
#include <cstdint>
#include <string>
#include <string_view>

namespace mocapdb::testing {

class StrictJson {
 public:
  // True if `text` is one JSON value with optional white space around it;
  // otherwise false, with the byte offset and reason in *error.
  static bool Valid(std::string_view text, std::string* error) {
    StrictJson json(text);
    const bool ok = json.Value() && (json.Space(), json.at_ == text.size());
    if (!ok) *error = "offset " + std::to_string(json.at_) + ": " + json.why_;
    return ok;
  }

 private:
  explicit StrictJson(std::string_view text) : text_(text) {}

  bool Fail(const char* why) {
    why_ = why;
    return false;
  }
  unsigned char Peek() const { return at_ < text_.size() ? text_[at_] : 0; }
  void Space() {
    while (at_ < text_.size() &&
           (Peek() == ' ' || Peek() == '\t' || Peek() == '\n' || Peek() == '\r')) {
      ++at_;
    }
  }
  bool Literal(std::string_view word) {
    if (text_.substr(at_, word.size()) != word) return Fail("bad literal");
    at_ += word.size();
    return true;
  }
  bool Value() {
    Space();
    switch (Peek()) {
      case '{':
        return Object();
      case '[':
        return Array();
      case '"':
        return String();
      case 't':
        return Literal("true");
      case 'f':
        return Literal("false");
      case 'n':
        return Literal("null");
      default:
        return Number();
    }
  }
  bool Object() {
    ++at_;
    Space();
    if (Peek() == '}') return ++at_, true;
    for (;;) {
      Space();
      if (Peek() != '"' || !String()) return Fail("expected a string key");
      Space();
      if (Peek() != ':') return Fail("expected ':'");
      ++at_;
      if (!Value()) return false;
      Space();
      if (Peek() == '}') return ++at_, true;
      if (Peek() != ',') return Fail("expected ',' or '}'");
      ++at_;
    }
  }
  bool Array() {
    ++at_;
    Space();
    if (Peek() == ']') return ++at_, true;
    for (;;) {
      if (!Value()) return false;
      Space();
      if (Peek() == ']') return ++at_, true;
      if (Peek() != ',') return Fail("expected ',' or ']'");
      ++at_;
    }
  }
  bool Digits() {
    if (Peek() < '0' || Peek() > '9') return Fail("expected a digit");
    while (Peek() >= '0' && Peek() <= '9') ++at_;
    return true;
  }
  bool Number() {
    if (Peek() == '-') ++at_;
    if (Peek() == '0') {
      ++at_;
    } else if (!Digits()) {
      return false;
    }
    if (Peek() == '.' && (++at_, !Digits())) return false;
    if (Peek() == 'e' || Peek() == 'E') {
      ++at_;
      if (Peek() == '+' || Peek() == '-') ++at_;
      if (!Digits()) return false;
    }
    return true;
  }
  bool String() {
    ++at_;
    while (at_ < text_.size()) {
      const unsigned char c = Peek();
      if (c == '"') return ++at_, true;
      if (c < 0x20) return Fail("raw control character in a string");
      if (c == '\\') {
        ++at_;
        const unsigned char e = Peek();
        if (e == 'u') {
          if (at_ + 4 >= text_.size()) return Fail("bad \\u escape");
          for (int i = 1; i <= 4; ++i) {
            if (!std::isxdigit(static_cast<unsigned char>(text_[at_ + i]))) {
              return Fail("bad \\u escape");
            }
          }
          at_ += 5;
        } else if (std::string_view("\"\\/bfnrt").find(static_cast<char>(e)) !=
                   std::string_view::npos) {
          ++at_;
        } else {
          return Fail("bad escape");
        }
        continue;
      }
      if (c < 0x80) {
        ++at_;
        continue;
      }
      // Well-formed UTF-8 (RFC 3629).
      const int length = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC2 ? 2 : 0;
      if (length == 0 || c > 0xF4 || at_ + length > text_.size()) return Fail("bad UTF-8");
      uint32_t code_point = c & (length == 2 ? 0x1F : length == 3 ? 0x0F : 0x07);
      for (int i = 1; i < length; ++i) {
        const unsigned char next = static_cast<unsigned char>(text_[at_ + i]);
        if ((next & 0xC0) != 0x80) return Fail("bad UTF-8");
        code_point = (code_point << 6) | (next & 0x3F);
      }
      const uint32_t smallest = length == 2 ? 0x80 : length == 3 ? 0x800 : 0x10000;
      if (code_point < smallest || code_point > 0x10FFFF ||
          (code_point >= 0xD800 && code_point <= 0xDFFF)) {
        return Fail("bad UTF-8");
      }
      at_ += static_cast<size_t>(length);
    }
    return Fail("unterminated string");
  }

  std::string_view text_;
  size_t at_ = 0;
  std::string why_;
};

}  // namespace mocapdb::testing
