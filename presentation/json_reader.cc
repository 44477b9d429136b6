#include "presentation/json_reader.h"

#include "base/number.h"

namespace mocapdb::cli {
namespace {

constexpr int kMaxDepth = 64;

class JsonParser {
 public:
  JsonParser(std::string_view text, std::string_view source) : text_(text), source_(source) {}

  Result<JsonValue> Document() {
    JsonValue value;
    MOCAPDB_RETURN_IF_ERROR(Value(&value, 0));
    Space();
    if (at_ != text_.size()) return Error("text after the value");
    return value;
  }

 private:
  Status Error(const std::string& what) const {
    return Status::InvalidArgument(std::string(source_) + ": offset " + std::to_string(at_) + ": " +
                                   what);
  }
  char Peek() const { return at_ < text_.size() ? text_[at_] : '\0'; }
  void Space() {
    while (at_ < text_.size() &&
           (text_[at_] == ' ' || text_[at_] == '\t' || text_[at_] == '\n' || text_[at_] == '\r')) {
      ++at_;
    }
  }
  bool Literal(std::string_view word) {
    if (text_.substr(at_, word.size()) != word) return false;
    at_ += word.size();
    return true;
  }

  Status Value(JsonValue* out, int depth) {
    if (depth > kMaxDepth) return Error("nested too deeply");
    Space();
    const char c = Peek();
    if (c == '{') return Object(out, depth);
    if (c == '[') return Array(out, depth);
    if (c == '"') {
      out->kind = JsonValue::Kind::kString;
      return String(&out->string);
    }
    if (Literal("null")) return Status::Ok();
    if (Literal("true") || Literal("false")) {
      out->kind = JsonValue::Kind::kBool;
      out->boolean = text_[at_ - 1] == 'e' && text_[at_ - 2] == 'u';
      return Status::Ok();
    }
    const char* begin = text_.data() + at_;
    const char* stop = ParseNumber(begin, text_.data() + text_.size(), &out->number);
    if (stop == nullptr || c == '+' || c == '.') return Error("expected a value");
    out->kind = JsonValue::Kind::kNumber;
    at_ += static_cast<size_t>(stop - begin);
    return Status::Ok();
  }

  Status Array(JsonValue* out, int depth) {
    out->kind = JsonValue::Kind::kArray;
    ++at_;
    Space();
    if (Peek() == ']') return ++at_, Status::Ok();
    while (true) {
      out->array.emplace_back();
      MOCAPDB_RETURN_IF_ERROR(Value(&out->array.back(), depth + 1));
      Space();
      if (Peek() == ']') return ++at_, Status::Ok();
      if (Peek() != ',') return Error("expected ',' or ']'");
      ++at_;
    }
  }

  Status Object(JsonValue* out, int depth) {
    out->kind = JsonValue::Kind::kObject;
    ++at_;
    Space();
    if (Peek() == '}') return ++at_, Status::Ok();
    while (true) {
      Space();
      if (Peek() != '"') return Error("expected a member name");
      std::string key;
      MOCAPDB_RETURN_IF_ERROR(String(&key));
      Space();
      if (Peek() != ':') return Error("expected ':'");
      ++at_;
      JsonValue value;
      MOCAPDB_RETURN_IF_ERROR(Value(&value, depth + 1));
      if (!out->object.emplace(std::move(key), std::move(value)).second) {
        return Error("a member name twice");
      }
      Space();
      if (Peek() == '}') return ++at_, Status::Ok();
      if (Peek() != ',') return Error("expected ',' or '}'");
      ++at_;
    }
  }

  // Escapes other than \uXXXX of the basic plane are refused: the files read
  // here are written by mocapdb's JsonWriter, which emits UTF-8 as is.
  Status String(std::string* out) {
    ++at_;
    while (at_ < text_.size()) {
      const char c = text_[at_++];
      if (c == '"') return Status::Ok();
      if (static_cast<unsigned char>(c) < 0x20) return Error("a control character in a string");
      if (c != '\\') {
        out->push_back(c);
        continue;
      }
      const char e = Peek();
      ++at_;
      switch (e) {
        case '"':
        case '\\':
        case '/':
          out->push_back(e);
          break;
        case 'b':
          out->push_back('\b');
          break;
        case 'f':
          out->push_back('\f');
          break;
        case 'n':
          out->push_back('\n');
          break;
        case 'r':
          out->push_back('\r');
          break;
        case 't':
          out->push_back('\t');
          break;
        case 'u': {
          uint64_t code = 0;
          for (int i = 0; i < 4; ++i, ++at_) {
            const char h = Peek();
            int digit = h >= '0' && h <= '9'   ? h - '0'
                        : h >= 'a' && h <= 'f' ? h - 'a' + 10
                        : h >= 'A' && h <= 'F' ? h - 'A' + 10
                                               : -1;
            if (digit < 0) return Error("a bad \\u escape");
            code = code * 16 + static_cast<uint64_t>(digit);
          }
          if (code >= 0xD800 && code <= 0xDFFF) return Error("a surrogate \\u escape");
          if (code < 0x80) {
            out->push_back(static_cast<char>(code));
          } else if (code < 0x800) {
            out->push_back(static_cast<char>(0xC0 | (code >> 6)));
            out->push_back(static_cast<char>(0x80 | (code & 0x3F)));
          } else {
            out->push_back(static_cast<char>(0xE0 | (code >> 12)));
            out->push_back(static_cast<char>(0x80 | ((code >> 6) & 0x3F)));
            out->push_back(static_cast<char>(0x80 | (code & 0x3F)));
          }
          break;
        }
        default:
          return Error("a bad escape");
      }
    }
    return Error("an unterminated string");
  }

  std::string_view text_;
  std::string_view source_;
  size_t at_ = 0;
};

}  // namespace

const JsonValue* JsonValue::Find(std::string_view key) const {
  auto it = object.find(key);
  return it == object.end() ? nullptr : &it->second;
}

Result<JsonValue> ParseJson(std::string_view text, std::string_view source) {
  return JsonParser(text, source).Document();
}

}  // namespace mocapdb::cli
