#include "presentation/query_session.h"

namespace mocapdb::cli {

Result<QuerySession> QuerySession::Open(const std::string& path) {
  MOCAPDB_ASSIGN_OR_RETURN(std::unique_ptr<Database> db, Database::Open(path));
  return Open(std::move(db));
}

Result<QuerySession> QuerySession::Open(std::unique_ptr<Database> db) {
  return Open(Catalog::OfDatabase(std::move(db)));
}

Result<QuerySession> QuerySession::Open(std::unique_ptr<Catalog> catalog) {
  MOCAPDB_ASSIGN_OR_RETURN(PhaseIndex index, catalog->OpenPhaseIndex());
  return QuerySession(std::move(catalog), std::move(index));
}

Result<PhaseQuery> QuerySession::Parse(std::string_view text) const {
  return PhaseQuery::Parse(text, index_);
}

Result<std::vector<PhaseQuery>> QuerySession::ParseAll(
    const std::vector<std::string>& texts) const {
  std::vector<PhaseQuery> queries;
  queries.reserve(texts.size());
  for (const std::string& text : texts) {
    MOCAPDB_ASSIGN_OR_RETURN(PhaseQuery query, Parse(text));
    queries.push_back(std::move(query));
  }
  return queries;
}

}  // namespace mocapdb::cli
