// A minimal streaming JSON writer for the commands' --json output. Numbers are
// printed in the shortest form that reads back to the same float32 or double
// (std::to_chars); strings are escaped per RFC 8259, and bytes that are not
// well-formed UTF-8 become U+FFFD, so the output is valid JSON whatever the
// input files held.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace mocapdb::cli {

class JsonWriter {
 public:
  void BeginObject();
  void EndObject();
  void BeginArray();
  void EndArray();
  void Key(std::string_view key);
  void String(std::string_view value);
  void Float(float value);    // shortest round-trip form
  void Double(double value);  // shortest round-trip form
  void Int(int64_t value);
  void Uint(uint64_t value);
  void Bool(bool value);
  void Null();

  // An object member: Key(key), then the value. The shape writers
  // (presentation/json_shapes.h) and the commands name each field on one line.
  void StringField(std::string_view key, std::string_view value);
  void FloatField(std::string_view key, float value);
  void DoubleField(std::string_view key, double value);
  // A measured time in microseconds, to the nanosecond: a sum of clock readings
  // in double carries noise past it (528.6579999999999 is written 528.658).
  void MicrosecondsField(std::string_view key, double microseconds);
  void IntField(std::string_view key, int64_t value);
  void UintField(std::string_view key, uint64_t value);
  void BoolField(std::string_view key, bool value);

  const std::string& str() const { return out_; }
  std::string Take() { return std::move(out_); }

 private:
  void Separate();
  std::string out_;
  bool need_comma_ = false;
};

}  // namespace mocapdb::cli
