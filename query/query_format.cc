// FormatQuery: the canonical text of a syntax tree (see query_parser.h).
#include <string>

#include "mocapdb/phase_query.h"
#include "query/query_parser.h"

namespace mocapdb {
namespace {

using Kind = QueryNode::Kind;

// Precedence levels, loosest first.
constexpr int kOrLevel = 0;
constexpr int kAndLevel = 1;
constexpr int kThenLevel = 2;
constexpr int kPostfixLevel = 3;

std::string Quote(const std::string& name) { return QueryName(name); }

std::string Milliseconds(int64_t us) {
  std::string text = std::to_string(us / 1000);
  const int64_t fraction = us % 1000;
  if (fraction != 0) {
    std::string digits = std::to_string(fraction + 1000).substr(1);
    while (digits.back() == '0') digits.pop_back();
    text += "." + digits;
  }
  return text + "ms";
}

std::string Format(const QueryNode& node, int level) {
  auto wrap = [level](int own, std::string text) { return level > own ? "(" + text + ")" : text; };
  switch (node.kind) {
    case Kind::kPhase:
      return Quote(node.channel) + "=" + Quote(node.value);
    case Kind::kAnyChannel:
      return Quote(node.value);
    case Kind::kOr:
      return wrap(kOrLevel, Format(*node.children[0], kOrLevel) + " | " +
                                Format(*node.children[1], kAndLevel));
    case Kind::kAnd:
      return wrap(kAndLevel, Format(*node.children[0], kAndLevel) + " & " +
                                 Format(*node.children[1], kThenLevel));
    case Kind::kKeys: {
      std::string keys;
      for (size_t i = 0; i < node.keys.size(); ++i) {
        keys += (i ? ", " : "") + Quote(node.keys[i]);
      }
      // Parenthesized unless at the top: inside a chain, "X & key=k & Y"
      // would restrict X & Y, a different tree.
      return wrap(kOrLevel, Format(*node.children[0], kAndLevel) + " & key in (" + keys + ")");
    }
    case Kind::kThen: {
      const std::string bound = node.max_us == QueryNode::kDefaultThenGapUs
                                    ? ""
                                    : "[<=" + Milliseconds(node.max_us) + "]";
      return wrap(kThenLevel, Format(*node.children[0], kThenLevel) + " then" + bound + " " +
                                  Format(*node.children[1], kPostfixLevel));
    }
    case Kind::kDuration: {
      std::string bounds;
      if (node.min_us > 0 || node.max_us == QueryNode::kUnbounded) {
        bounds = ">=" + Milliseconds(node.min_us);
      }
      if (node.max_us != QueryNode::kUnbounded) {
        bounds += (bounds.empty() ? "<=" : ",<=") + Milliseconds(node.max_us);
      }
      return Format(*node.children[0], kPostfixLevel) + "{" + bounds + "}";
    }
  }
  return "";
}

}  // namespace

std::string QueryName(std::string_view name) {
  bool bare = !name.empty() && name != "then" && name != "key";
  for (const char c : name) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte <= 0x20 || std::string_view("()&|=,[]{}\"<>").find(c) != std::string_view::npos) {
      bare = false;
    }
  }
  if (bare) return std::string(name);
  std::string quoted = "\"";
  for (const char c : name) {
    if (c == '"' || c == '\\') quoted += '\\';
    quoted += c;
  }
  return quoted + "\"";
}

std::string ShownName(std::string_view name) {
  std::string written = QueryName(name);
  return written.front() == '"' ? written : "'" + written + "'";
}

std::string FormatQuery(const QueryNode& node) { return Format(node, kOrLevel); }

}  // namespace mocapdb
