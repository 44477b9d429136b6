#include "cli/features_explain.h"

#include <cstdio>

#include "mocapdb/feature_store.h"
#include "presentation/args.h"
#include "presentation/json.h"

namespace mocapdb::cli {

int ExplainBinding(const Database& db, const std::string& key, bool json) {
  auto motion = db.Find(key);
  if (!motion.ok()) return Fail("features", motion.status());
  auto schema = FeatureSchemaOrDefault(db);
  if (!schema.ok()) return Fail("features", schema.status());
  auto skeleton = db.GetSkeleton(*motion);
  if (!skeleton.ok()) return Fail("features", skeleton.status());
  auto roles = schema->Explain(**skeleton, key);
  if (!roles.ok()) return Fail("features", roles.status());
  bool bound = true;
  for (const RoleBinding& role : *roles) bound = bound && role.joint.has_value();
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(RigHash(**skeleton)));
  if (json) {
    JsonWriter out;
    out.BeginObject();
    out.StringField("key", key);
    out.StringField("skeleton_hash", hash);
    out.Key("bound");
    out.Bool(bound);
    out.Key("roles");
    out.BeginArray();
    for (const RoleBinding& role : *roles) {
      out.BeginObject();
      out.StringField("role", role.role);
      out.Key("joint");
      role.joint ? out.String((*skeleton)->joint(*role.joint).name) : out.Null();
      out.Key("index");
      role.joint ? out.Uint(*role.joint) : out.Null();
      out.Key("rule");
      role.joint ? out.String(BindRuleName(role.rule)) : out.Null();
      out.StringField("detail", role.detail);
      out.EndObject();
    }
    out.EndArray();
    out.EndObject();
    std::printf("%s\n", out.str().c_str());
    return bound ? 0 : 1;
  }
  std::printf("%s: skeleton hash %s, %s\n", key.c_str(), hash,
              bound ? "every role bound" : "a role is unbound");
  std::printf("  %-12s %-28s %5s  %-9s %s\n", "role", "joint", "index", "rule", "detail");
  for (const RoleBinding& role : *roles) {
    const std::string joint = role.joint ? (*skeleton)->joint(*role.joint).name : "-";
    const std::string index = role.joint ? std::to_string(*role.joint) : "-";
    const std::string rule = role.joint ? std::string(BindRuleName(role.rule)) : "unbound";
    std::printf("  %-12s %-28s %5s  %-9s %s\n", role.role.c_str(), joint.c_str(), index.c_str(),
                rule.c_str(), role.detail.c_str());
  }
  return bound ? 0 : 1;
}

}  // namespace mocapdb::cli
