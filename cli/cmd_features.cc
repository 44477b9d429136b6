// mocapdb features: computes the pose features of a database's motions
// (spec/features.md), or shows a motion's stored feature vectors.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "base/input_file.h"
#include "cli/command.h"
#include "cli/features_explain.h"
#include "mocapdb/catalog.h"
#include "mocapdb/database.h"
#include "mocapdb/feature_store.h"
#include "mocapdb/pose_index.h"
#include "mocapdb/pose_index_store.h"
#include "presentation/args.h"
#include "presentation/json.h"
#include "presentation/terminal_text.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb features DB [--schema FILE] [--all]\n"
    "       mocapdb features DB|CATALOG --show KEY [--frames A:B] [--json]\n"
    "       mocapdb features DB --explain KEY [--json]\n"
    "\n"
    "Computes the motion-matching features of every motion of DB that lacks them\n"
    "or whose features are stale (spec/features.md), and commits them in one\n"
    "commit. Motions with valid features are not recomputed. `mocapdb import`\n"
    "computes them for the motions it imports. Then stores the pose index that\n"
    "`mocapdb match` maps (spec/features.md section 7; rebuilt from the stored\n"
    "features, reading again only the motions changed since, and replacing a\n"
    "damaged one), and lists every motion that cannot be searched and why (a\n"
    "role no rule binds, too short for the schema's offsets, a frame time that\n"
    "is not positive).\n"
    "\n"
    "  --schema FILE  use this schema (spec/features.md section 2); a schema other\n"
    "                 than the stored one recomputes every motion. Default: the\n"
    "                 stored schema, or the default (Holden's 27 values)\n"
    "  --all          recompute every motion\n"
    "  --show KEY     print the stored feature vectors of KEY, raw and normalised\n"
    "                 with the statistics of the whole database, with their names\n"
    "  --frames A:B   with --show: these frames (0-based, half-open; default all)\n"
    "  --json         with --show: {key, names, frames: [{frame, complete, raw,\n"
    "                 normalised}]} (incomplete frames have null vectors);\n"
    "                 with --explain: {key, skeleton_hash, bound, roles: [{role,\n"
    "                 joint, index, rule, detail}]}\n"
    "  --explain KEY  how the schema's roles bind to KEY's skeleton: the joint and\n"
    "                 the rule (explicit, name, structure) of each role, or what\n"
    "                 was tried (spec/features.md section 2.4); exit 1 if unbound\n"
    "\n"
    "Exit status: 0 on success, 1 if a motion's features cannot be computed (the\n"
    "others are still stored) or on an error, 2 on a usage error.\n";

// Normalised with the statistics of the whole library when `library` is a catalog.
int Show(const Catalog& library, const Args& args) {
  const std::string key = *args.Value("show");
  auto motion = library.Find(key);
  if (!motion.ok()) return Fail("features", motion.status());
  const Database& db = library.DatabaseOf(*motion);
  auto schema = LoadFeatureSchema(db);
  if (!schema.ok()) return Fail("features", schema.status());
  auto view = ReadMotionFeatures(db, *motion, *schema);
  if (!view.ok()) return Fail("features", view.status());
  auto index = library.OpenPoseIndex();
  if (!index.ok()) return Fail("features", index.status());
  auto frames = ParseFramesOption(args, motion->frame_count());
  if (!frames.ok()) return Fail("features", frames.status());
  const std::vector<std::string> names = schema->DimensionNames();
  const uint32_t dims = view->dimensions;
  if (!args.Has("json")) {
    for (uint32_t f = frames->begin; f < frames->end; ++f) {
      if (view->flags[f] == 0) {
        std::printf("frame %u: incomplete (samples outside the motion)\n", f);
        continue;
      }
      std::span<const float> raw = view->values.subspan(size_t{f} * dims, dims);
      std::vector<float> normalised = (*index)->Normalise(raw);
      std::printf("frame %u:\n", f);
      for (uint32_t d = 0; d < dims; ++d) {
        std::printf("  %-32s %12.6g %12.6g\n", names[d].c_str(), raw[d], normalised[d]);
      }
    }
    return 0;
  }
  JsonWriter json;
  json.BeginObject();
  json.Key("key");
  json.String(key);
  json.Key("names");
  json.BeginArray();
  for (const std::string& name : names) json.String(name);
  json.EndArray();
  json.Key("frames");
  json.BeginArray();
  for (uint32_t f = frames->begin; f < frames->end; ++f) {
    json.BeginObject();
    json.Key("frame");
    json.Uint(f);
    json.Key("complete");
    json.Bool(view->flags[f] == 1);
    std::span<const float> raw = view->values.subspan(size_t{f} * dims, dims);
    json.Key("raw");
    if (view->flags[f] == 0) {
      json.Null();
      json.Key("normalised");
      json.Null();
    } else {
      json.BeginArray();
      for (float v : raw) json.Float(v);
      json.EndArray();
      json.Key("normalised");
      json.BeginArray();
      for (float v : (*index)->Normalise(raw)) json.Float(v);
      json.EndArray();
    }
    json.EndObject();
  }
  json.EndArray();
  json.EndObject();
  std::printf("%s\n", json.str().c_str());
  return 0;
}

int Compute(Database* db, const Args& args) {
  auto stored = LoadFeatureSchema(*db);
  if (!stored.ok() && !stored.status().IsNotFound()) return Fail("features", stored.status());
  FeatureSchema schema = stored.ok() ? *stored : FeatureSchema::Default();
  if (auto file = args.Value("schema")) {
    auto text = ReadInputFile(*file, FeatureSchema::kMaxTextBytes);
    if (!text.ok()) return Fail("features", text.status());
    auto parsed = FeatureSchema::Parse(*text, *file);
    if (!parsed.ok()) return Fail("features", parsed.status());
    schema = ResolveKeyScopes(*db, *parsed);
  }
  const bool new_schema = !stored.ok() || stored->Hash() != schema.Hash();
  // Other groups alone (not in the hash) are stored without recomputing anything.
  if (new_schema || stored->ToText() != schema.ToText()) {
    if (Status s = StageFeatureSchema(db, schema); !s.ok()) return Fail("features", s);
  }
  // Motions the stored pose index vouches for are checked without reading their poses.
  auto vouched = StoredIndexFingerprints(*db);
  if (!vouched.ok()) return Fail("features", vouched.status());
  std::vector<std::string> keys = db->Keys();
  size_t computed = 0, kept = 0, failed = 0;
  for (const std::string& key : keys) {
    auto ref = db->Find(key);
    if (!ref.ok()) return Fail("features", ref.status());
    if (!new_schema && !args.Has("all")) {
      auto fingerprint = vouched->find(key);
      if (fingerprint != vouched->end()
              ? ReadMotionFeaturesOfFingerprint(*db, *ref, schema, fingerprint->second).ok()
              : ReadMotionFeatures(*db, *ref, schema).ok()) {
        ++kept;
        continue;
      }
    }
    auto motion = db->ReadMotion(*ref, {0, ref->frame_count()});
    Status status = motion.ok() ? StageMotionFeatures(db, key, *motion, schema) : motion.status();
    if (!status.ok()) {
      std::fprintf(stderr, "mocapdb features: %s\n", PrintableLines(status.message()).c_str());
      // Features of another schema must not stay behind looking valid.
      if (Status d = DeleteMotionFeatures(db, key); !d.ok()) return Fail("features", d);
      ++failed;
      continue;
    }
    ++computed;
  }
  if (Status s = db->Commit(); !s.ok()) return Fail("features", s);
  std::printf("features of %zu motions computed, %zu kept, %zu failed (%u values per frame)\n",
              computed, kept, failed, schema.dimensions());
  // The index of what was just committed, in the next commit (spec/features.md 7.3).
  auto rebuild = StagePoseIndex(db);
  if (!rebuild.ok()) return Fail("features", rebuild.status());
  if (Status s = db->Commit(); !s.ok()) return Fail("features", s);
  std::printf("pose index stored: %zu motions read again, %llu unchanged%s%s\n",
              rebuild->reread.size(), static_cast<unsigned long long>(rebuild->reused),
              rebuild->note.empty() ? "" : "; ", PrintableLines(rebuild->note).c_str());
  for (const FeaturelessMotion& motion : rebuild->left_out) {
    std::printf("left out: %s: %s\n", motion.key.c_str(), motion.reason.c_str());
  }
  return failed == 0 ? 0 : 1;
}

int RunFeatures(const std::vector<std::string>& argv) {
  Args args({"all", "json"}, {"schema", "show", "frames", "explain"});
  if (auto exit = ParseArgsOrExit("features", kUsage, argv, &args)) return *exit;
  if (args.positional().size() != 1) return UsageError("features", "expected DB");
  if (args.Has("show") && (args.Has("schema") || args.Has("all"))) {
    return UsageError("features", "--show does not combine with --schema or --all");
  }
  const bool reads = args.Has("show") || args.Has("explain");
  if (args.Has("explain") &&
      (args.Has("show") || args.Has("schema") || args.Has("all") || args.Has("frames"))) {
    return UsageError("features", "--explain takes only --json");
  }
  if (!reads && (args.Has("frames") || args.Has("json"))) {
    return UsageError("features", "--frames and --json go with --show or --explain");
  }
  if (args.Has("show")) {
    auto library = Catalog::OpenDatabaseOrCatalog(args.positional()[0]);
    if (!library.ok()) return Fail("features", library.status());
    return Show(**library, args);
  }
  auto db = Database::Open(args.positional()[0], {.read_only = reads});
  if (!db.ok()) return Fail("features", db.status());
  if (auto key = args.Value("explain")) return ExplainBinding(**db, *key, args.Has("json"));
  return Compute(db->get(), args);
}

}  // namespace

MOCAPDB_COMMAND(features, "features", "compute or show the pose features of motion matching",
                RunFeatures);

}  // namespace mocapdb::cli
