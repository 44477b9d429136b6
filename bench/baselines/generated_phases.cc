#include "bench/baselines/generated_phases.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <random>
#include <string_view>
#include <utility>

namespace mocapdb::bench {

std::vector<GeneratedMotion> GeneratePhaseCorpus(int motions) {
  // The draws of query_bench's original generator (std::mt19937_64, seed 42),
  // in the same order.
  std::mt19937_64 random(42);
  auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(random); };
  const char* const actions[] = {"Walk",  "SideStep", "TurnLeft", "TurnRight", "Crossover",
                                 "Pivot", "Jump",     "Stop",     "Pass"};
  std::vector<GeneratedMotion> corpus(static_cast<size_t>(std::max(motions, 0)));
  for (int m = 0; m < motions; ++m) {
    GeneratedMotion& motion = corpus[static_cast<size_t>(m)];
    char key[16];
    std::snprintf(key, sizeof(key), "g%05d", m);
    motion.key = key;
    motion.annotations.channels = {"Dribble", "Hand", "Action"};
    std::vector<AnnotatedPhase>& phases = motion.annotations.phases;
    phases.reserve(kGeneratedPhasesPerMotion);
    int64_t t = 0;
    for (int p = 0; p < 40; ++p) {
      const int64_t length = uniform(300, 700) * 1000;
      const int draw = uniform(0, 9);
      phases.push_back({"Dribble",
                        draw < 6   ? "ForwardD"
                        : draw < 8 ? "BackwardD"
                                   : "StillD",
                        t, t + length});
      const int64_t inset = uniform(10, 40) * 1000;
      phases.push_back(
          {"Hand", uniform(0, 2) < 2 ? "Rhand" : "Lhand", t + inset, t + length - inset});
      t += length;
    }
    // ELAN times are whole milliseconds: the action length is rounded down to
    // one (query_bench's generator used t / 20 in microseconds).
    const int64_t action_length = t / 20 / 1000 * 1000;
    for (int a = 0; a < 20; ++a) {
      const bool shoot = uniform(0, 9999) < 75;
      phases.push_back({"Action", shoot ? "Shoot" : actions[uniform(0, 8)], a * action_length,
                        (a + 1) * action_length});
    }
  }
  return corpus;
}

Status WriteGeneratedElan(const GeneratedMotion& motion, const std::filesystem::path& path) {
  const std::vector<AnnotatedPhase>& phases = motion.annotations.phases;
  // Slot 2i+1 starts phase i, slot 2i+2 ends it; listed in time order.
  std::vector<std::pair<int64_t, size_t>> slots;
  slots.reserve(2 * phases.size());
  for (size_t i = 0; i < phases.size(); ++i) {
    slots.emplace_back(phases[i].start_us, 2 * i + 1);
    slots.emplace_back(phases[i].end_us, 2 * i + 2);
  }
  std::stable_sort(slots.begin(), slots.end());
  std::string text =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<ANNOTATION_DOCUMENT AUTHOR=\"\" FORMAT=\"3.0\" VERSION=\"3.0\">\n"
      "<HEADER MEDIA_FILE=\"\" TIME_UNITS=\"milliseconds\">\n"
      "<MEDIA_DESCRIPTOR MEDIA_URL=\"file:///" +
      motion.key + ".bvh\" MIME_TYPE=\"unknown\"/>\n</HEADER>\n<TIME_ORDER>\n";
  for (const auto& [us, slot] : slots) {
    text += "<TIME_SLOT TIME_SLOT_ID=\"ts" + std::to_string(slot) + "\" TIME_VALUE=\"" +
            std::to_string(us / 1000) + "\"/>\n";
  }
  text += "</TIME_ORDER>\n";
  for (const std::string& channel : motion.annotations.channels) {
    const bool hand = channel == "Hand";
    text += "<TIER LINGUISTIC_TYPE_REF=\"" + std::string(hand ? "hand" : "phase") +
            "\" TIER_ID=\"" + channel + "\"" + (hand ? " PARENT_REF=\"Dribble\"" : "") + ">\n";
    for (size_t i = 0; i < phases.size(); ++i) {
      if (phases[i].channel != channel) continue;
      text += "<ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a" + std::to_string(i + 1) +
              "\" TIME_SLOT_REF1=\"ts" + std::to_string(2 * i + 1) + "\" TIME_SLOT_REF2=\"ts" +
              std::to_string(2 * i + 2) + "\"><ANNOTATION_VALUE>" + phases[i].value +
              "</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>\n";
    }
    text += "</TIER>\n";
  }
  text +=
      "<LINGUISTIC_TYPE GRAPHIC_REFERENCES=\"false\" LINGUISTIC_TYPE_ID=\"phase\" "
      "TIME_ALIGNABLE=\"true\"/>\n"
      "<LINGUISTIC_TYPE CONSTRAINTS=\"Included_In\" GRAPHIC_REFERENCES=\"false\" "
      "LINGUISTIC_TYPE_ID=\"hand\" TIME_ALIGNABLE=\"true\"/>\n"
      "<CONSTRAINT DESCRIPTION=\"Time alignable annotations within the parent annotation's time "
      "interval, gaps are allowed\" STEREOTYPE=\"Included_In\"/>\n"
      "</ANNOTATION_DOCUMENT>\n";
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) return Status::IOError(path.string() + ": cannot write the ELAN document");
  return Status::Ok();
}

}  // namespace mocapdb::bench
