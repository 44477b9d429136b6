#include "presentation/option_values.h"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace mocapdb::cli {

Result<uint64_t> ParseUnsigned(const std::string& text, const std::string& what) {
  uint64_t value = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty()) {
    return Status::InvalidArgument(what + ": '" + text + "' is not a non-negative integer");
  }
  return value;
}

Result<double> ParseDouble(const std::string& text, const std::string& what) {
  double value = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty()) {
    return Status::InvalidArgument(what + ": '" + text + "' is not a number");
  }
  return value;
}

namespace {

// "[A, B)" and "A-B" as "A:B"; any other text as it is, for the caller's error.
std::string ColonSpelling(const std::string& text) {
  if (text.size() > 2 && text.front() == '[' && text.back() == ')') {
    std::string inner = text.substr(1, text.size() - 2);
    inner.erase(std::remove(inner.begin(), inner.end(), ' '), inner.end());
    if (size_t comma = inner.find(','); comma != std::string::npos) inner[comma] = ':';
    return inner;
  }
  size_t dash = text.find('-');
  if (dash != std::string::npos && dash > 0 && text.find(':') == std::string::npos) {
    return text.substr(0, dash) + ":" + text.substr(dash + 1);
  }
  return text;
}

}  // namespace

Result<FrameRange> ParseFrameRange(const std::string& text, uint32_t frame_count) {
  const std::string colon_text = ColonSpelling(text);
  size_t colon = colon_text.find(':');
  if (colon == std::string::npos) {
    return Status::InvalidArgument("--frames '" + text + "': expected A:B (0-based, half-open)");
  }
  FrameRange range{0, frame_count};
  std::string first = colon_text.substr(0, colon);
  std::string second = colon_text.substr(colon + 1);
  if (!first.empty()) {
    MOCAPDB_ASSIGN_OR_RETURN(uint64_t begin, ParseUnsigned(first, "--frames start"));
    if (begin > frame_count) begin = frame_count + uint64_t{1};
    range.begin = static_cast<uint32_t>(std::min<uint64_t>(begin, UINT32_MAX));
  }
  if (!second.empty()) {
    MOCAPDB_ASSIGN_OR_RETURN(uint64_t end, ParseUnsigned(second, "--frames end"));
    range.end = static_cast<uint32_t>(std::min<uint64_t>(end, UINT32_MAX));
  }
  if (range.begin > range.end || range.end > frame_count) {
    return Status::InvalidArgument("--frames " + text + ": out of range for a motion of " +
                                   std::to_string(frame_count) + " frames");
  }
  return range;
}

Result<Microseconds> ParseDuration(const std::string& text, const std::string& what) {
  static constexpr std::pair<const char*, double> kUnits[] = {{"us", 1.0}, {"ms", 1e3}, {"s", 1e6}};
  const size_t digits_end = text.find_first_not_of("0123456789.eE+-");
  const std::string number = text.substr(0, digits_end);
  const std::string unit = digits_end == std::string::npos ? "" : text.substr(digits_end);
  auto value = ParseDouble(number, what);
  const auto* known = std::find_if(std::begin(kUnits), std::end(kUnits),
                                   [&](const auto& u) { return unit == u.first; });
  if (!value.ok() || known == std::end(kUnits) || !std::isfinite(*value) || *value < 0) {
    return Status::InvalidArgument(what + " '" + text +
                                   "': expected a duration with its unit, such as 500us, 2ms "
                                   "or 1.5s");
  }
  return Microseconds(*value * known->second);
}

uint64_t WholeMicroseconds(Microseconds duration) {
  const double count = std::ceil(duration.count());
  constexpr double kLargest = static_cast<double>(INT64_MAX);
  return count >= kLargest ? uint64_t{INT64_MAX} : static_cast<uint64_t>(count);
}

}  // namespace mocapdb::cli
