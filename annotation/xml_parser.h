// Internal: a SAX parser over Xerces-C++ configured for untrusted files, with
// a Xerces-free callback interface in UTF-8. The only file that includes
// Xerces headers is xml_parser.cc.
//
// Safe configuration (FIELD-NOTES, "Xerces-C++"): no validation, no schema
// loading (every ELAN file names an http schema; nothing is ever fetched), no
// external DTD, default entity resolution disabled, an entity resolver that
// returns empty input for every external entity, a SecurityManager bounding
// entity expansion; on top of that a declared external entity is refused,
// element depth and the size of each attribute value and text run are bounded.
// Any Xerces exception, and any error a handler returns, becomes a Status
// naming the file, line and column: "006_02.eaf:41:17: message".
//
// Xerces is initialized once per process (std::call_once) and never
// terminated, so parsers may be used from any thread at any time; each call
// builds its own reader, so concurrent calls are safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mocapdb/status.h"

namespace mocapdb {

struct XmlLimits {
  uint32_t max_depth = 64;                   // element nesting
  size_t max_value_bytes = size_t{1} << 20;  // one attribute value or text run, UTF-8
  uint32_t max_entity_expansions = 100;      // internal entities (SecurityManager)
};

// The attributes of one element, UTF-8, valid during the StartElement call.
class XmlAttributes {
 public:
  std::optional<std::string_view> Find(std::string_view name) const {
    for (size_t i = 0; i < count_; ++i) {
      if ((*pairs_)[i].first == name) return std::string_view((*pairs_)[i].second);
    }
    return std::nullopt;
  }
  size_t size() const { return count_; }

 private:
  friend class XmlAttributesBuilder;
  const std::vector<std::pair<std::string, std::string>>* pairs_ = nullptr;
  size_t count_ = 0;
};

// Callbacks of one document. A non-ok Status stops the parse; the parser
// prefixes it with "file:line:column: ".
class XmlHandler {
 public:
  virtual ~XmlHandler() = default;
  virtual Status StartElement(std::string_view name, const XmlAttributes& attributes) = 0;
  virtual Status EndElement(std::string_view name) = 0;
  // Character data of the current element, possibly in several pieces.
  virtual Status Text(std::string_view text) = 0;
};

// Parses `bytes` (any encoding Xerces senses: UTF-8, UTF-16 with BOM,
// ISO-8859-1 by declaration...). A document whose declaration claims UTF-16
// while its bytes are 8-bit (no BOM, "<?xml" in ASCII) is read as UTF-8.
// `source_name` names the file in messages. Errors: InvalidArgument for
// malformed or refused XML and for handler errors.
Status ParseXml(std::span<const char> bytes, std::string_view source_name, XmlHandler* handler,
                const XmlLimits& limits = {});

}  // namespace mocapdb
