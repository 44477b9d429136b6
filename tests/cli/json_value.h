// A small JSON reader for the values of the commands' --json output in tests
// (tests/cli/strict_json.h judges validity; this one reads what is there).
#pragma once

#include <gtest/gtest.h>

#include <cctype>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace mocapdb::testing {

struct Json {
  std::variant<std::nullptr_t, bool, double, std::string, std::vector<Json>,
               std::map<std::string, Json>>
      value;
  const Json& operator[](const std::string& key) const {
    return std::get<std::map<std::string, Json>>(value).at(key);
  }
  const Json& operator[](size_t i) const { return std::get<std::vector<Json>>(value).at(i); }
  size_t size() const { return std::get<std::vector<Json>>(value).size(); }
  double number() const { return std::get<double>(value); }
  bool boolean() const { return std::get<bool>(value); }
  const std::string& str() const { return std::get<std::string>(value); }
  bool is_null() const { return std::holds_alternative<std::nullptr_t>(value); }
  bool has(const std::string& key) const {
    return std::get<std::map<std::string, Json>>(value).count(key) > 0;
  }
};

class JsonReader {
 public:
  explicit JsonReader(const std::string& text) : text_(text) {}
  Json Read() {
    Skip();
    Json json;
    char c = text_.at(at_);
    if (c == '{') {
      std::map<std::string, Json> object;
      ++at_;
      for (Skip(); text_.at(at_) != '}'; Skip()) {
        std::string key = ReadString();
        Skip();
        Expect(':');
        object[key] = Read();
        Skip();
        if (text_.at(at_) == ',') ++at_;
      }
      ++at_;
      json.value = std::move(object);
    } else if (c == '[') {
      std::vector<Json> array;
      ++at_;
      for (Skip(); text_.at(at_) != ']'; Skip()) {
        array.push_back(Read());
        Skip();
        if (text_.at(at_) == ',') ++at_;
      }
      ++at_;
      json.value = std::move(array);
    } else if (c == '"') {
      json.value = ReadString();
    } else if (text_.compare(at_, 4, "null") == 0) {
      at_ += 4;
    } else if (text_.compare(at_, 4, "true") == 0) {
      at_ += 4;
      json.value = true;
    } else if (text_.compare(at_, 5, "false") == 0) {
      at_ += 5;
      json.value = false;
    } else {
      size_t used = 0;
      json.value = std::stod(text_.substr(at_, 64), &used);
      at_ += used;
    }
    return json;
  }

 private:
  void Skip() {
    while (at_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[at_]))) ++at_;
  }
  void Expect(char c) {
    ASSERT_EQ(text_.at(at_), c);
    ++at_;
  }
  std::string ReadString() {
    std::string out;
    ++at_;  // the opening quote; keys and values here have no escapes but \"
    while (text_.at(at_) != '"') {
      if (text_[at_] == '\\') ++at_;
      out += text_[at_++];
    }
    ++at_;
    return out;
  }
  const std::string& text_;
  size_t at_ = 0;
};

inline Json ParseJson(const std::string& text) { return JsonReader(text).Read(); }

}  // namespace mocapdb::testing
