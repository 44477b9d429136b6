#include "presentation/json.h"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "presentation/utf8.h"

namespace mocapdb::cli {

void JsonWriter::Separate() {
  if (need_comma_) out_ += ',';
  need_comma_ = false;
}

void JsonWriter::BeginObject() {
  Separate();
  out_ += '{';
}
void JsonWriter::EndObject() {
  out_ += '}';
  need_comma_ = true;
}
void JsonWriter::BeginArray() {
  Separate();
  out_ += '[';
}
void JsonWriter::EndArray() {
  out_ += ']';
  need_comma_ = true;
}

void JsonWriter::Key(std::string_view key) {
  String(key);
  out_ += ':';
  need_comma_ = false;
}

// Input files may hold any bytes: control characters are escaped, and every
// byte that is not part of well-formed UTF-8 becomes U+FFFD, so the output is
// always valid JSON (RFC 8259 requires UTF-8). The C1 controls and U+2028/9
// are escaped too: they are valid JSON but act on terminals or break
// JavaScript that embeds the text.
void JsonWriter::String(std::string_view value) {
  Separate();
  out_ += '"';
  while (!value.empty()) {
    uint32_t code_point = 0;
    const size_t length = DecodeUtf8(value, &code_point);
    if (length == 0) {
      out_ += "\\ufffd";
      value.remove_prefix(1);
      continue;
    }
    switch (code_point) {
      case '"':
        out_ += "\\\"";
        break;
      case '\\':
        out_ += "\\\\";
        break;
      case '\n':
        out_ += "\\n";
        break;
      case '\r':
        out_ += "\\r";
        break;
      case '\t':
        out_ += "\\t";
        break;
      default:
        if (code_point < 0x20 || (code_point >= 0x7F && code_point <= 0x9F) ||
            code_point == 0x2028 || code_point == 0x2029) {
          char buf[16];  // "\\u" and up to 8 hex digits as GCC counts an unsigned
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(code_point));
          out_ += buf;
        } else {
          out_.append(value.data(), length);
        }
    }
    value.remove_prefix(length);
  }
  out_ += '"';
  need_comma_ = true;
}

void JsonWriter::Float(float value) {
  if (!std::isfinite(value)) return Null();
  Separate();
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
  out_.append(buf, end);
  need_comma_ = true;
}

void JsonWriter::Double(double value) {
  if (!std::isfinite(value)) return Null();
  Separate();
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
  out_.append(buf, end);
  need_comma_ = true;
}

void JsonWriter::Int(int64_t value) {
  Separate();
  out_ += std::to_string(value);
  need_comma_ = true;
}
void JsonWriter::Uint(uint64_t value) {
  Separate();
  out_ += std::to_string(value);
  need_comma_ = true;
}
void JsonWriter::Bool(bool value) {
  Separate();
  out_ += value ? "true" : "false";
  need_comma_ = true;
}
void JsonWriter::Null() {
  Separate();
  out_ += "null";
  need_comma_ = true;
}

void JsonWriter::StringField(std::string_view key, std::string_view value) {
  Key(key);
  String(value);
}
void JsonWriter::FloatField(std::string_view key, float value) {
  Key(key);
  Float(value);
}
void JsonWriter::DoubleField(std::string_view key, double value) {
  Key(key);
  Double(value);
}
void JsonWriter::MicrosecondsField(std::string_view key, double microseconds) {
  Key(key);
  Double(std::round(microseconds * 1000.0) / 1000.0);
}
void JsonWriter::IntField(std::string_view key, int64_t value) {
  Key(key);
  Int(value);
}
void JsonWriter::UintField(std::string_view key, uint64_t value) {
  Key(key);
  Uint(value);
}
void JsonWriter::BoolField(std::string_view key, bool value) {
  Key(key);
  Bool(value);
}

}  // namespace mocapdb::cli
