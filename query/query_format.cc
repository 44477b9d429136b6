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

std::string Format(const QueryNode& node, int level);

// The terms of an n-ary chain, each at `level` (a nested chain of the same
// operator keeps its parentheses: it is a different tree).
std::string Join(const std::vector<QueryNodePtr>& children, std::string_view separator, int level) {
  std::string text;
  for (size_t i = 0; i < children.size(); ++i) {
    if (i > 0) text += separator;
    text += Format(*children[i], level);
  }
  return text;
}

std::string Format(const QueryNode& node, int level) {
  auto wrap = [level](int own, std::string text) { return level > own ? "(" + text + ")" : text; };
  switch (node.kind) {
    case Kind::kPhase:
      return Quote(node.channel) + "=" + Quote(node.value);
    case Kind::kAnyChannel:
      return Quote(node.value);
    case Kind::kOr:
      return wrap(kOrLevel, Join(node.children, " | ", kAndLevel));
    case Kind::kAnd:
      return wrap(kAndLevel, Join(node.children, " & ", kThenLevel));
    case Kind::kKeys: {
      std::string text = Format(*node.children[0], kAndLevel);
      for (const QueryNode::KeyList& list : node.key_lists) {
        text += " & key in (";
        for (size_t i = 0; i < list.keys.size(); ++i) {
          text += (i ? ", " : "") + Quote(list.keys[i]);
        }
        text += ")";
      }
      // Parenthesized unless at the top: inside a chain, "X & key=k & Y"
      // would restrict X & Y, a different tree.
      return wrap(kOrLevel, text);
    }
    case Kind::kThen: {
      std::string text = Format(*node.children[0], kPostfixLevel);
      for (size_t i = 1; i < node.children.size(); ++i) {
        const int64_t gap = node.gaps_us[i - 1];
        text +=
            gap == QueryNode::kDefaultThenGapUs ? " then " : " then[<=" + Milliseconds(gap) + "] ";
        text += Format(*node.children[i], kPostfixLevel);
      }
      return wrap(kThenLevel, text);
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
