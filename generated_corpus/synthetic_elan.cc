#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "generated_corpus/splitmix.h"
#include "generated_corpus/synthetic_corpus.h"

namespace mocapdb::synth {
namespace {

struct Segment {
  uint32_t begin_ms;
  uint32_t end_ms;
  std::string_view value;
};

template <size_t N>
std::string_view Pick(const std::array<std::string_view, N>& values,
                      const std::array<double, N>& weights, SplitMix64& rng) {
  double u = rng.Unit();
  for (size_t i = 0; i + 1 < N; ++i) {
    if (u < weights[i]) return values[i];
    u -= weights[i];
  }
  return values[N - 1];
}

// Back-to-back segments covering [begin, end), each between min_ms and max_ms
// long, except that a remainder shorter than min_ms joins the last one.
template <size_t N>
std::vector<Segment> BackToBack(uint32_t begin, uint32_t end, double min_ms, double max_ms,
                                const std::array<std::string_view, N>& values,
                                const std::array<double, N>& weights, SplitMix64& rng) {
  std::vector<Segment> segments;
  uint32_t at = begin;
  while (at < end) {
    uint32_t remaining = end - at;
    if (remaining < min_ms) {
      if (!segments.empty()) segments.back().end_ms = end;
      break;
    }
    uint32_t length = static_cast<uint32_t>(rng.Uniform(min_ms, max_ms));
    uint32_t stop = length >= remaining || remaining - length < min_ms / 2 ? end : at + length;
    segments.push_back(Segment{at, stop, Pick(values, weights, rng)});
    at = stop;
  }
  return segments;
}

// Builds the document: time slots are numbered as annotations claim them and
// listed in time order, as ELAN itself writes them.
class EafWriter {
 public:
  void Tier(std::string_view id, std::string_view type, std::string_view parent,
            const std::vector<Segment>& segments) {
    tiers_ += "    <TIER LINGUISTIC_TYPE_REF=\"" + std::string(type) + "\" TIER_ID=\"" +
              std::string(id) + "\"";
    if (!parent.empty()) tiers_ += " PARENT_REF=\"" + std::string(parent) + "\"";
    tiers_ += ">\n";
    for (const Segment& segment : segments) {
      std::string ref1 = Slot(segment.begin_ms);
      std::string ref2 = Slot(segment.end_ms);
      tiers_ += "        <ANNOTATION>\n            <ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a" +
                std::to_string(++annotations_) + "\" TIME_SLOT_REF1=\"" + ref1 +
                "\" TIME_SLOT_REF2=\"" + ref2 + "\">\n                <ANNOTATION_VALUE>" +
                std::string(segment.value) +
                "</ANNOTATION_VALUE>\n            </ALIGNABLE_ANNOTATION>\n        </ANNOTATION>\n";
    }
    tiers_ += "    </TIER>\n";
  }

  std::string Finish(const std::string& key) {
    std::stable_sort(slots_.begin(), slots_.end(),
                     [](const auto& a, const auto& b) { return a.second < b.second; });
    std::string media = EscapeXml(key) + ".bvh";
    std::string out =
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
        "<ANNOTATION_DOCUMENT AUTHOR=\"mocapdb synth\" DATE=\"2000-01-01T00:00:00+00:00\" "
        "FORMAT=\"3.0\" VERSION=\"3.0\" "
        "xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
        "xsi:noNamespaceSchemaLocation=\"http://www.mpi.nl/tools/elan/EAFv3.0.xsd\">\n"
        "    <HEADER MEDIA_FILE=\"\" TIME_UNITS=\"milliseconds\">\n"
        "        <MEDIA_DESCRIPTOR MEDIA_URL=\"file:///" +
        media + "\" MIME_TYPE=\"unknown\" RELATIVE_MEDIA_URL=\"./" + media +
        "\"/>\n"
        "        <PROPERTY NAME=\"lastUsedAnnotationId\">" +
        std::to_string(annotations_) + "</PROPERTY>\n    </HEADER>\n    <TIME_ORDER>\n";
    for (const auto& [id, value] : slots_) {
      out += "        <TIME_SLOT TIME_SLOT_ID=\"ts" + std::to_string(id) + "\" TIME_VALUE=\"" +
             std::to_string(value) + "\"/>\n";
    }
    out += "    </TIME_ORDER>\n" + tiers_;
    out +=
        "    <LINGUISTIC_TYPE GRAPHIC_REFERENCES=\"false\" LINGUISTIC_TYPE_ID=\"phase\" "
        "TIME_ALIGNABLE=\"true\"/>\n"
        "    <LINGUISTIC_TYPE CONSTRAINTS=\"Included_In\" GRAPHIC_REFERENCES=\"false\" "
        "LINGUISTIC_TYPE_ID=\"hand\" TIME_ALIGNABLE=\"true\"/>\n"
        "    <CONSTRAINT DESCRIPTION=\"Time alignable annotations within the parent "
        "annotation's time interval, gaps are allowed\" STEREOTYPE=\"Included_In\"/>\n"
        "</ANNOTATION_DOCUMENT>\n";
    return out;
  }

 private:
  std::string Slot(uint32_t value) {
    slots_.emplace_back(static_cast<uint32_t>(slots_.size() + 1), value);
    return "ts" + std::to_string(slots_.size());
  }

  std::vector<std::pair<uint32_t, uint32_t>> slots_;  // id, time in ms
  std::string tiers_;
  uint32_t annotations_ = 0;
};

}  // namespace

std::string EscapeXml(std::string_view text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string GenerateElan(const std::string& key, uint32_t frames, double frame_time,
                         uint64_t seed) {
  SplitMix64 rng(DeriveSeed(seed, 0x656C616Eull));
  double seconds = frame_time > 0 ? frames * frame_time : 0.0;
  uint32_t duration = static_cast<uint32_t>(std::min(std::floor(seconds * 1000.0), 4.0e9));

  uint32_t lead = static_cast<uint32_t>(duration * rng.Uniform(0.0, 0.15));
  uint32_t tail = static_cast<uint32_t>(duration * rng.Uniform(0.0, 0.15));
  std::vector<Segment> dribble = BackToBack<3>(
      lead, duration - tail, 400, 900, {"ForwardD", "BackwardD", "StillD"}, {0.6, 0.2, 0.2}, rng);
  std::vector<Segment> hands;
  for (const Segment& phase : dribble) {
    uint32_t length = phase.end_ms - phase.begin_ms;
    uint32_t margin_begin = static_cast<uint32_t>(length * rng.Uniform(0.0, 0.08));
    uint32_t margin_end = static_cast<uint32_t>(length * rng.Uniform(0.0, 0.08));
    std::string_view hand = rng.Chance(0.75) ? "Rhand" : "Lhand";
    hands.push_back(Segment{phase.begin_ms + margin_begin, phase.end_ms - margin_end, hand});
  }
  std::vector<Segment> actions = BackToBack<6>(
      0, duration, 800, 2500, {"Walk", "SideStep", "TurnLeft", "TurnRight", "Crossover", "Shoot"},
      {0.4, 0.15, 0.12, 0.12, 0.13, 0.08}, rng);

  EafWriter writer;
  writer.Tier("Dribble", "phase", "", dribble);
  writer.Tier("Hand", "hand", "Dribble", hands);
  writer.Tier("Action", "phase", "", actions);
  return writer.Finish(key);
}

}  // namespace mocapdb::synth
