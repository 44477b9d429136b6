// The catalog file (spec/catalog.md section 1): its header and version,
// comments, blank lines and CRLF, how locations resolve, and the text that is
// refused, each error naming the file and line.
#include "catalog/catalog_file.h"

#include <gtest/gtest.h>

#include <string>

namespace mocapdb {
namespace {

std::string Error(std::string_view text) {
  auto entries = ParseCatalogText(text, "/lib/music.catalog");
  EXPECT_FALSE(entries.ok());
  return entries.ok() ? "" : std::string(entries.status().message());
}

TEST(CatalogFile, ResolvesRelativePathsAgainstTheCatalogsFolder) {
  auto entries = ParseCatalogText(
      "mocapdb-catalog 1\r\n"
      "# shards of the studio library\r\n"
      "\r\n"
      "  shard-000.mocapdb  \r\n"
      "sub/../other.mocapdb\n"
      "/data/abs.mocapdb\n"
      "https://cdn.example.org/a.mocapdb\n",
      "/lib/music.catalog");
  ASSERT_TRUE(entries.ok()) << entries.status().ToString();
  ASSERT_EQ(entries->size(), 4u);
  EXPECT_EQ((*entries)[0].location, "shard-000.mocapdb");
  EXPECT_EQ((*entries)[0].resolved, "/lib/shard-000.mocapdb");
  EXPECT_EQ((*entries)[0].line, 4u);
  EXPECT_EQ((*entries)[1].resolved, "/lib/other.mocapdb");
  EXPECT_EQ((*entries)[2].resolved, "/data/abs.mocapdb");
  EXPECT_EQ((*entries)[3].resolved, "https://cdn.example.org/a.mocapdb");
  EXPECT_EQ((*entries)[3].line, 7u);
}

TEST(CatalogFile, RefusesAnotherHeaderOrVersionNamingLineOne) {
  EXPECT_EQ(Error("mocapdb-catalog 2\na.mocapdb\n"),
            "/lib/music.catalog:1: unsupported catalog version '2' (this reader knows 1)");
  EXPECT_EQ(Error("a.mocapdb\n"),
            "/lib/music.catalog:1: not a catalog: expected 'mocapdb-catalog 1'");
  EXPECT_EQ(Error(""), "/lib/music.catalog: empty file, not a catalog");
}

TEST(CatalogFile, RefusesACatalogListingNothing) {
  EXPECT_EQ(Error("mocapdb-catalog 1\n# nothing yet\n\n"), "/lib/music.catalog: lists no database");
}

TEST(CatalogFile, RefusesALocationListedTwiceNamingBothLines) {
  EXPECT_EQ(Error("mocapdb-catalog 1\na.mocapdb\nb.mocapdb\n./a.mocapdb\n"),
            "/lib/music.catalog:4: './a.mocapdb' is listed twice (also on line 2)");
}

TEST(CatalogFile, CallsAFileWithoutTheMagicNotACatalogWhateverItsFirstLine) {
  // A database file given as a catalog: binary, its first "line" thousands of bytes long.
  EXPECT_EQ(Error(std::string(kMaxCatalogLineBytes + 100, '\x01')),
            "/lib/music.catalog:1: not a catalog: expected 'mocapdb-catalog 1'");
}

TEST(CatalogFile, RefusesAnOverlongLine) {
  const std::string text = "mocapdb-catalog 1\n" + std::string(kMaxCatalogLineBytes + 1, 'a');
  EXPECT_EQ(Error(text), "/lib/music.catalog:2: line longer than 4096 bytes");
}

}  // namespace
}  // namespace mocapdb
