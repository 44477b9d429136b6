// QuerySession: what the phase-query subcommands (query, phases, select,
// synthesize) open before they run: a database or a catalog (spec/catalog.md),
// read-only, and its compiled phase index, against which they parse their
// queries.
//
// The session owns the catalog (a database is a catalog of one); the index
// and every query parsed here borrow from it, so they are valid while the
// session lives (moving the session keeps them valid: the catalog stays where
// it is).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "mocapdb/catalog.h"
#include "mocapdb/database.h"
#include "mocapdb/phase_index.h"
#include "mocapdb/phase_query.h"
#include "mocapdb/status.h"

namespace mocapdb::cli {

class QuerySession {
 public:
  // Opens the database at `path` read-only, then its phase index. The error is
  // the first step's that fails, as is.
  static Result<QuerySession> Open(const std::string& path);
  // Opens the phase index of `db`, already open. REQUIRES: db != nullptr.
  static Result<QuerySession> Open(std::unique_ptr<Database> db);
  // Opens the phase index of `catalog`, already open. REQUIRES: catalog != nullptr.
  static Result<QuerySession> Open(std::unique_ptr<Catalog> catalog);

  const Catalog& catalog() const { return *catalog_; }
  // The one database of a session opened from a database.
  // REQUIRES: !catalog().is_catalog_file().
  const Database& db() const { return catalog_->shard(0); }
  const PhaseIndex& index() const { return index_; }

  // `text` parsed against the index (PhaseQuery::Parse's errors).
  Result<PhaseQuery> Parse(std::string_view text) const;
  // Each of `texts` parsed, in order; the first error stops.
  Result<std::vector<PhaseQuery>> ParseAll(const std::vector<std::string>& texts) const;

 private:
  QuerySession(std::unique_ptr<Catalog> catalog, PhaseIndex index)
      : catalog_(std::move(catalog)), index_(std::move(index)) {}

  std::unique_ptr<Catalog> catalog_;
  PhaseIndex index_;
};

}  // namespace mocapdb::cli
