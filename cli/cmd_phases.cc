// mocapdb phases: the channels and values of a database's phase index.
#include <cstdio>
#include <string>
#include <vector>

#include "cli/command.h"
#include "mocapdb/phase_index.h"
#include "mocapdb/phase_query.h"
#include "presentation/args.h"
#include "presentation/json.h"
#include "presentation/json_shapes.h"
#include "presentation/query_session.h"
#include "presentation/reader_open.h"
#include "presentation/terminal_text.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb phases DB|CATALOG [KEY] [--json]\n"
    "\n"
    "Lists the channels (ELAN tiers, ANVIL tracks) of the phase index of DB and,\n"
    "per channel, its values with the number of phases of each, over every motion\n"
    "or, with KEY, in that motion only. Channels and values are sorted bytewise and\n"
    "printed as a query must write them: quoted when they hold a space or one of\n"
    "()&|=,[]{}\"<> (an ANVIL attribute channel: \"Global error[type]\"=none).\n"
    "\n"
    "  --json   one JSON object: {\"channels\": [{\"name\": ..., \"query_name\": ...,\n"
    "           \"values\": {value: count}, \"query_values\": [value as a query writes it]}]}\n"
    "\n"
    "Exit status: 0 on success, 1 if the database cannot be read or KEY has no\n"
    "phases, 2 on a usage error.\n";

int RunPhases(const std::vector<std::string>& argv) {
  Args args({"json"}, {});
  if (auto exit = ParseArgsOrExit("phases", kUsage, argv, &args)) return *exit;
  if (args.positional().empty() || args.positional().size() > 2) {
    return UsageError("phases", "expected DB and an optional KEY");
  }
  auto db = OpenLibraryForReading("phases", args.positional()[0]);
  if (!db.ok()) return Fail("phases", db.status());
  auto session = QuerySession::Open(std::move(db).value());
  if (!session.ok()) return Fail("phases", session.status());
  const PhaseIndex& index = session->index();
  std::optional<uint32_t> motion;
  if (args.positional().size() == 2) {
    motion = index.FindMotion(args.positional()[1]);
    if (!motion) {
      return Fail("phases",
                  Status::NotFound("no phases for motion key '" + args.positional()[1] + "'"));
    }
  }

  if (args.Has("json")) {
    JsonWriter json;
    WritePhaseDictionary(json, index, motion);
    std::printf("%s\n", json.str().c_str());
    return ReadExit(session->catalog(), 0);
  }
  for (uint32_t channel = 0; channel < index.channel_count(); ++channel) {
    const PhaseIndex::LabelRange labels = index.ChannelLabels(channel);
    std::vector<std::pair<std::string_view, uint64_t>> values;
    for (uint32_t label = labels.first; label < labels.first + labels.count; ++label) {
      const uint64_t count = PhaseCount(index, label, motion);
      if (count > 0) values.emplace_back(index.LabelValue(label), count);
    }
    if (values.empty()) continue;
    const std::string_view name = index.ChannelName(channel);
    std::printf("%s:", PrintableQueryName(name).c_str());
    for (const auto& [value, count] : values) {
      std::printf("  %s %llu", PrintableQueryName(value).c_str(),
                  static_cast<unsigned long long>(count));
    }
    std::printf("\n");
  }
  return ReadExit(session->catalog(), 0);
}

}  // namespace

MOCAPDB_COMMAND(phases, "phases", "list the channels and values of the phase index", RunPhases);

}  // namespace mocapdb::cli
