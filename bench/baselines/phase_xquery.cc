#include "bench/baselines/phase_xquery.h"

#include <cmath>
#include <cstdio>

namespace mocapdb::bench {
namespace {

// An XQuery string literal: quotes doubled, & escaped (XQuery expands
// character references inside literals).
std::string Literal(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') {
      out += "\"\"";
    } else if (c == '&') {
      out += "&amp;";
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// The annotations of condition `c` below `from` (a document node or the database).
std::string Annotations(const std::string& from, const PhaseCondition& c) {
  return from + "/ANNOTATION_DOCUMENT/TIER[@TIER_ID = " + Literal(c.channel) +
         "]/ANNOTATION/ALIGNABLE_ANNOTATION[ANNOTATION_VALUE = " + Literal(c.value) + "]";
}

// `let` clauses binding $<v>s and $<v>e to annotation $<v>'s times.
std::string TimesOf(const std::string& v, SlotTimes times) {
  if (times == SlotTimes::kPrecomputed) {
    return "let $" + v + "s := xs:integer($" + v + "/@START), $" + v + "e := xs:integer($" + v +
           "/@END)\n";
  }
  const std::string slots = "$" + v + "/../../../TIME_ORDER/TIME_SLOT";
  return "let $" + v + "s := xs:integer(" + slots + "[@TIME_SLOT_ID = $" + v +
         "/@TIME_SLOT_REF1]/@TIME_VALUE), $" + v + "e := xs:integer(" + slots +
         "[@TIME_SLOT_ID = $" + v + "/@TIME_SLOT_REF2]/@TIME_VALUE)\n";
}

std::string PhaseFields(const std::string& v, const PhaseCondition& c) {
  return Literal(c.channel) + ", " + Literal(c.value) + ", $" + v + "s, $" + v + "e";
}

void AppendTime(double ms, std::string* out) {
  char text[32];
  if (std::nearbyint(ms) == ms) {
    std::snprintf(text, sizeof(text), "%.0f", ms);
  } else {
    std::snprintf(text, sizeof(text), "%.6f", ms);  // never equal to an XQuery integer
  }
  *out += text;
}

}  // namespace

std::string PhaseXQuery(const std::string& database, const std::vector<PhaseCondition>& conditions,
                        SlotTimes times, bool first_only) {
  const std::string key = "substring-before(db:path($a), '.eaf')";
  std::string flwor = "for $a in " +
                      Annotations("db:open(" + Literal(database) + ")", conditions[0]) + "\n" +
                      TimesOf("a", times);
  if (conditions.size() == 1) {
    flwor +=
        "return string-join((" + key + ", $as, $ae, " + PhaseFields("a", conditions[0]) + "), ' ')";
  } else {
    flwor += "for $b in " + Annotations("root($a)", conditions[1]) + "\n" + TimesOf("b", times) +
             "let $lo := max(($as, $bs)), $hi := min(($ae, $be))\n"
             "where $lo < $hi or ($lo = $hi and ($as = $ae or $bs = $be))\n"
             "return string-join((" +
             key + ", $lo, $hi, " + PhaseFields("a", conditions[0]) + ", " +
             PhaseFields("b", conditions[1]) + "), ' ')";
  }
  const std::string prolog = "declare option output:item-separator \"&#10;\";\n";
  return prolog + (first_only ? "head((\n" + flwor + "\n))" : flwor);
}

std::string CreateDatabaseXQuery(const std::string& database, const std::filesystem::path& folder,
                                 SlotTimes times) {
  const std::string dir = Literal(folder.string() + "/");
  // kPrecomputed: each document is copied in memory with START and END added
  // to its annotations (one map of its slots), then stored. Updating the
  // stored documents instead (insert node into the database) costs BaseX a
  // table shift per attribute: 52 s for 10,000 phases on this machine.
  const std::string documents =
      times == SlotTimes::kResolvedInQuery
          ? "$files ! (" + dir + " || .)"
          : "$files ! (copy $d := doc(" + dir +
                " || .) modify (\n"
                "  let $t := map:merge($d/ANNOTATION_DOCUMENT/TIME_ORDER/TIME_SLOT ! "
                "map:entry(string(@TIME_SLOT_ID), string(@TIME_VALUE)))\n"
                "  for $a in $d/ANNOTATION_DOCUMENT/TIER/ANNOTATION/ALIGNABLE_ANNOTATION\n"
                "  return (insert node attribute START { $t(string($a/@TIME_SLOT_REF1)) } into "
                "$a,\n"
                "          insert node attribute END { $t(string($a/@TIME_SLOT_REF2)) } into $a))\n"
                "  return $d)";
  return "let $files := sort(file:list(" + dir +
         ", false(), '*.eaf'))\n"
         "return db:create(" +
         Literal(database) + ", " + documents +
         ", $files, map { 'textindex': true(), 'attrindex': true(), 'tokenindex': true(), "
         "'ftindex': false(), 'updindex': false() })";
}

std::string HitLine(const QueryHit& hit) {
  std::string line(hit.key);
  line += ' ';
  AppendTime(hit.start_ms, &line);
  line += ' ';
  AppendTime(hit.end_ms, &line);
  for (const MatchedPhase& phase : hit.phases) {
    line += ' ';
    line += phase.channel;
    line += ' ';
    line += phase.value;
    line += ' ';
    AppendTime(phase.start_ms, &line);
    line += ' ';
    AppendTime(phase.end_ms, &line);
  }
  return line;
}

}  // namespace mocapdb::bench
