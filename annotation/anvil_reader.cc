#include "annotation/anvil_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <unordered_map>

#include "annotation/anvil_spec.h"
#include "base/input_file.h"

namespace mocapdb {
namespace {

struct RawElement {
  std::optional<int64_t> index;
  std::optional<double> start, end, time, ref;
  std::optional<int64_t> group_ref;  // subdivision: the parent element's index
  std::vector<std::pair<std::string, std::string>> attributes;
};

struct RawTrack {
  AnvilTrack track;
  std::vector<RawElement> elements;
};

struct Span {
  int64_t start_us = 0;
  int64_t end_us = 0;
};

std::string_view Trim(std::string_view text) {
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t\r\n") - first + 1);
}

class AnvilHandler : public XmlHandler {
 public:
  AnvilHandler(std::vector<RawTrack>* tracks, std::string* spec_src)
      : tracks_(*tracks), spec_src_(*spec_src) {}

  Status StartElement(std::string_view name, const XmlAttributes& attributes) override {
    if (depth_++ == 0 && name != "annotation") {
      return Status::InvalidArgument("not an ANVIL file: root element <" + std::string(name) +
                                     ">, expected <annotation>");
    }
    if (name == "specification") {
      spec_src_ = std::string(attributes.Find("src").value_or(""));
    } else if (name == "track") {
      const auto track = attributes.Find("name");
      if (!track) return Status::InvalidArgument("track without name");
      RawTrack raw;
      raw.track.name = std::string(*track);
      raw.track.type = std::string(attributes.Find("type").value_or(""));
      raw.track.ref = std::string(attributes.Find("ref").value_or(""));
      tracks_.push_back(std::move(raw));
      in_track_ = true;
      // A track nested where it does not belong starts afresh: text must not
      // go to an element or attribute of the new (empty) track.
      in_element_ = in_attribute_ = false;
    } else if (name == "el-group" && in_track_) {
      MOCAPDB_ASSIGN_OR_RETURN(group_ref_, Number(attributes, "ref"));
      if (group_ref_ && !Integral(*group_ref_)) return Status::InvalidArgument("bad el-group ref");
    } else if (name == "el" && in_track_) {
      RawElement element;
      MOCAPDB_ASSIGN_OR_RETURN(const auto index, Number(attributes, "index"));
      if (index) element.index = static_cast<int64_t>(*index);
      MOCAPDB_ASSIGN_OR_RETURN(element.start, Number(attributes, "start"));
      MOCAPDB_ASSIGN_OR_RETURN(element.end, Number(attributes, "end"));
      MOCAPDB_ASSIGN_OR_RETURN(element.time, Number(attributes, "time"));
      MOCAPDB_ASSIGN_OR_RETURN(element.ref, Number(attributes, "ref"));
      if (group_ref_) element.group_ref = static_cast<int64_t>(*group_ref_);
      tracks_.back().elements.push_back(std::move(element));
      in_element_ = true;
      in_attribute_ = false;
    } else if (name == "attribute" && in_element_) {
      const auto attribute = attributes.Find("name");
      if (!attribute) return Status::InvalidArgument("attribute without name");
      tracks_.back().elements.back().attributes.emplace_back(std::string(*attribute), "");
      in_attribute_ = true;
    }
    return Status::Ok();
  }

  Status EndElement(std::string_view name) override {
    --depth_;
    if (name == "track") in_track_ = false;
    if (name == "el-group") group_ref_.reset();
    if (name == "el") in_element_ = false;
    if (name == "attribute") in_attribute_ = false;
    return Status::Ok();
  }

  Status Text(std::string_view text) override {
    if (in_attribute_) tracks_.back().elements.back().attributes.back().second.append(text);
    return Status::Ok();
  }

 private:
  static bool Integral(double x) { return x >= 0 && x < 2e9 && x == std::floor(x); }

  // A non-negative decimal number (seconds or an index), if the attribute is present.
  static Result<std::optional<double>> Number(const XmlAttributes& attributes,
                                              std::string_view name) {
    const auto text = attributes.Find(name);
    if (!text) return std::optional<double>();
    const std::string_view trimmed = Trim(*text);
    double value = 0;
    const auto [end, error] =
        std::from_chars(trimmed.data(), trimmed.data() + trimmed.size(), value);
    if (error != std::errc() || end != trimmed.data() + trimmed.size() || !(value >= 0) ||
        value > 9.0e12) {
      return Status::InvalidArgument(std::string(name) + " '" + std::string(*text) +
                                     "' is not a non-negative number");
    }
    return std::optional<double>(value);
  }

  std::vector<RawTrack>& tracks_;
  std::string& spec_src_;
  std::optional<double> group_ref_;
  int depth_ = 0;
  bool in_track_ = false;
  bool in_element_ = false;
  bool in_attribute_ = false;
};

int64_t SecondsToUs(double seconds) { return static_cast<int64_t>(std::llround(seconds * 1e6)); }

// Resolves the spans of every track's elements, following refs between
// tracks (each track once; a cycle is an error).
class SpanResolver {
 public:
  SpanResolver(std::vector<RawTrack>* tracks, std::string_view source)
      : tracks_(*tracks), source_(source), spans_(tracks->size()), state_(tracks->size(), 0) {
    for (size_t t = 0; t < tracks_.size(); ++t) by_name_.emplace(tracks_[t].track.name, t);
  }

  Status ResolveAll() {
    for (size_t t = 0; t < tracks_.size(); ++t) MOCAPDB_RETURN_IF_ERROR(Resolve(t, 0));
    return Status::Ok();
  }
  const std::vector<Span>& spans(size_t track) const { return spans_[track]; }

 private:
  Status Bad(size_t track, const std::string& message) const {
    return Status::InvalidArgument(std::string(source_) + ": track '" + tracks_[track].track.name +
                                   "': " + message);
  }

  // The element of `track` with index `index` (by its index attribute, or
  // its position when it has none).
  Result<Span> Element(size_t track, double index, size_t from) const {
    const auto& positions = positions_.at(track);
    const auto it = positions.find(static_cast<int64_t>(index));
    if (index != std::floor(index) || it == positions.end()) {
      return Bad(from, "refers to element " + std::to_string(index) + " of track '" +
                           tracks_[track].track.name + "', which does not exist");
    }
    return spans_[track][it->second];
  }

  Status Resolve(size_t t, int depth) {
    if (state_[t] == 2) return Status::Ok();
    if (state_[t] == 1 || depth > 64) return Bad(t, "track references form a cycle");
    state_[t] = 1;
    RawTrack& raw = tracks_[t];
    const std::string& type = raw.track.type;
    std::optional<size_t> ref;
    if (type == "span" || type == "singleton" || type == "subdivision") {
      const auto it = by_name_.find(raw.track.ref);
      if (raw.track.ref.empty() || it == by_name_.end()) {
        return Bad(t, type + " track refers to track '" + raw.track.ref + "', which is absent");
      }
      ref = it->second;
      MOCAPDB_RETURN_IF_ERROR(Resolve(*ref, depth + 1));
    }
    std::vector<Span>& spans = spans_[t];
    auto& positions = positions_[t];
    for (size_t e = 0; e < raw.elements.size(); ++e) {
      const RawElement& element = raw.elements[e];
      positions.emplace(element.index.value_or(static_cast<int64_t>(e)), e);
      Span span;
      if (type == "primary" || type.empty()) {
        if (!element.start || !element.end) return Bad(t, "element without start and end");
        span = {SecondsToUs(*element.start), SecondsToUs(*element.end)};
      } else if (type == "primarypoint") {
        const auto time = element.time ? element.time : element.start;
        if (!time) return Bad(t, "point element without time");
        span = {SecondsToUs(*time), SecondsToUs(*time)};
      } else if (type == "span") {
        if (!element.start || !element.end) return Bad(t, "span element without start and end");
        MOCAPDB_ASSIGN_OR_RETURN(const Span first, Element(*ref, *element.start, t));
        MOCAPDB_ASSIGN_OR_RETURN(const Span last, Element(*ref, *element.end, t));
        span = {first.start_us, last.end_us};
      } else if (type == "singleton") {
        const auto target = element.ref ? element.ref : element.start;
        const double index = target.value_or(static_cast<double>(element.index.value_or(0)));
        MOCAPDB_ASSIGN_OR_RETURN(span, Element(*ref, index, t));
      } else if (type == "subdivision") {
        if (!element.group_ref) return Bad(t, "subdivision element outside an el-group");
        MOCAPDB_ASSIGN_OR_RETURN(span, Element(*ref, static_cast<double>(*element.group_ref), t));
        if (element.start && element.end) {
          span = {SecondsToUs(*element.start), SecondsToUs(*element.end)};
        }
      } else {
        return Bad(t, "unknown track type '" + type + "'");
      }
      // Swapping would invent a phase the file does not describe
      // (spec/phase-index.md, "Reversed intervals").
      if (span.end_us < span.start_us) {
        return Bad(t, "element " + std::to_string(element.index.value_or(static_cast<int64_t>(e))) +
                          " ends before it starts (" + std::to_string(span.end_us) + " us < " +
                          std::to_string(span.start_us) + " us)");
      }
      spans.push_back(span);
    }
    if (type == "subdivision") DivideUntimed(t);
    state_[t] = 2;
    return Status::Ok();
  }

  // Subdivision elements without times share their parent's span evenly.
  void DivideUntimed(size_t t) {
    const RawTrack& raw = tracks_[t];
    std::unordered_map<int64_t, std::vector<size_t>> groups;
    for (size_t e = 0; e < raw.elements.size(); ++e) {
      if (!raw.elements[e].start || !raw.elements[e].end) {
        groups[*raw.elements[e].group_ref].push_back(e);
      }
    }
    for (const auto& [group, members] : groups) {
      const Span whole = spans_[t][members.front()];
      const int64_t length = whole.end_us - whole.start_us;
      // A local, not the binding: clang 14 cannot capture structured bindings.
      const int64_t count = static_cast<int64_t>(members.size());
      for (size_t i = 0; i < members.size(); ++i) {
        const auto at = [&](size_t k) {
          return whole.start_us + static_cast<int64_t>(static_cast<__int128>(length) *
                                                       static_cast<int64_t>(k) / count);
        };
        spans_[t][members[i]] = {at(i), i + 1 == members.size() ? whole.end_us : at(i + 1)};
      }
    }
  }

  std::vector<RawTrack>& tracks_;
  std::string_view source_;
  std::vector<std::vector<Span>> spans_;
  std::vector<uint8_t> state_;
  std::unordered_map<std::string, size_t> by_name_;
  std::unordered_map<size_t, std::unordered_map<int64_t, size_t>> positions_;
};

}  // namespace

Result<AnvilDocument> ReadAnvil(std::span<const char> bytes, std::string_view source_name,
                                const std::filesystem::path& folder, const XmlLimits& limits) {
  std::vector<RawTrack> tracks;
  std::string spec_src;
  AnvilHandler handler(&tracks, &spec_src);
  MOCAPDB_RETURN_IF_ERROR(ParseXml(bytes, source_name, &handler, limits));

  AnvilDocument doc;
  Result<std::filesystem::path> spec_path = anvil::FindSpec(spec_src, folder);
  if (!spec_path.ok()) return spec_path.status().WithContext(source_name);
  doc.spec_path = *spec_path;
  MOCAPDB_ASSIGN_OR_RETURN(const anvil::Spec spec, anvil::ReadSpecFile(doc.spec_path, limits));

  for (RawTrack& raw : tracks) {
    const auto it = spec.find(raw.track.name);
    if (it != spec.end()) {
      if (raw.track.type.empty()) raw.track.type = it->second.type;
      if (raw.track.ref.empty()) raw.track.ref = it->second.ref;
      raw.track.attributes = it->second.attributes;
    }
    for (const RawElement& element : raw.elements) {
      for (const auto& [name, value] : element.attributes) {
        auto& names = raw.track.attributes;
        if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
      }
    }
    raw.track.element_count = raw.elements.size();
  }
  SpanResolver resolver(&tracks, source_name);
  MOCAPDB_RETURN_IF_ERROR(resolver.ResolveAll());

  for (size_t t = 0; t < tracks.size(); ++t) {
    RawTrack& raw = tracks[t];
    const bool qualified = raw.track.attributes.size() > 1;
    doc.annotations.channels.push_back(raw.track.name);
    for (size_t e = 0; e < raw.elements.size(); ++e) {
      const auto& span = resolver.spans(t)[e];
      if (raw.elements[e].attributes.empty()) {
        doc.annotations.phases.push_back({raw.track.name, "", span.start_us, span.end_us});
      }
      for (const auto& [name, value] : raw.elements[e].attributes) {
        doc.annotations.phases.push_back(
            {qualified ? raw.track.name + "[" + name + "]" : raw.track.name,
             std::string(Trim(value)), span.start_us, span.end_us});
      }
    }
    doc.tracks.push_back(std::move(raw.track));
  }
  return doc;
}

Result<AnvilDocument> ReadAnvilFile(const std::string& path, const XmlLimits& limits) {
  MOCAPDB_ASSIGN_OR_RETURN(const std::string bytes, ReadInputFile(path));
  return ReadAnvil(bytes, path, std::filesystem::path(path).parent_path(), limits);
}

}  // namespace mocapdb
