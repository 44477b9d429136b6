// ANVIL .anvil reader, with its annotation specification (FIELD-NOTES,
// "ANVIL .anvil").
//
// Phases are attribute values of track elements. The channel of a phase is
// the track name (a dotted group path, such as "Dribble" or "gesture.phase");
// when the track has several attributes (declared in its track-spec or used
// by its elements), every channel of that track is qualified by the attribute
// name: "Global error[bodyPart]". An element without attributes gives one
// phase with an empty value on the plain track name. Values are trimmed of
// surrounding white space (pretty-printing, not content).
//
// Track types and times (seconds in the file, microseconds here):
//   primary       el start, end
//   primarypoint  el time (or start); a point: start = end
//   span          el start and end are indices of elements of the track
//                 named by the track's (or track-spec's) ref; the span runs
//                 from the first one's start to the last one's end
//   singleton     el ref (or index) names one element of the ref track
//   subdivision   el-group ref names an element of the ref track; its el
//                 children carry start and end, or if they carry none,
//                 divide the parent's span evenly in document order
//
// The spec is found from <specification src>: the path as written if it
// exists (absolute, or relative to the .anvil file's folder), else the file
// name alone (after the last '/' or '\', so a Windows path works) in the
// .anvil file's folder. A missing spec is NotFound naming the paths tried.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "annotation/xml_parser.h"
#include "mocapdb/annotation.h"
#include "mocapdb/status.h"

namespace mocapdb {

struct AnvilTrack {
  std::string name;
  std::string type;                     // primary, primarypoint, span, singleton, subdivision
  std::string ref;                      // the referenced track, for span, singleton, subdivision
  std::vector<std::string> attributes;  // declared and used, declared first
  size_t element_count = 0;
};

struct AnvilDocument {
  std::filesystem::path spec_path;  // the spec file read
  std::vector<AnvilTrack> tracks;   // in file order
  Annotations annotations;          // one phase per element attribute, file order
};

// `folder` is where the .anvil file lives (for the spec); `source_name`
// names it in errors.
Result<AnvilDocument> ReadAnvil(std::span<const char> bytes, std::string_view source_name,
                                const std::filesystem::path& folder, const XmlLimits& limits = {});
Result<AnvilDocument> ReadAnvilFile(const std::string& path, const XmlLimits& limits = {});

}  // namespace mocapdb
