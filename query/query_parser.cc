#include "query/query_parser.h"

#include <charconv>
#include <cmath>
#include <memory>
#include <vector>

#include "query/query_errors.h"

namespace mocapdb {
namespace {

using Kind = QueryNode::Kind;

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// Bytes that end an unquoted name: space, the operators, quotes and the
// comparison signs of bounds. Everything else (letters, digits, '-', '.',
// '_', ':', '/', UTF-8) may appear in one.
bool IsNameByte(char c) {
  static constexpr std::string_view kSpecial = "()&|=,[]{}\"<>";
  return !IsSpace(c) && static_cast<unsigned char>(c) >= 0x20 &&
         kSpecial.find(c) == std::string_view::npos;
}

struct Name {
  std::string text;
  uint32_t position = 0;  // 1-based byte position
  bool quoted = false;
};

// The result of a primary: a condition or a key restriction (which may only
// stand as an operand of '&').
struct Operand {
  QueryNodePtr node;
  std::vector<std::string> keys;
  std::vector<uint32_t> key_positions;
  bool is_keys = false;
  uint32_t position = 0;
};

class Parser {
 public:
  explicit Parser(std::string_view text) : text_(text) {}

  Result<QueryNodePtr> Parse() {
    if (text_.size() > kMaxQueryBytes) {
      return Status::InvalidArgument("query longer than " + std::to_string(kMaxQueryBytes) +
                                     " bytes");
    }
    SkipSpace();
    if (AtEnd()) return Error(pos_, "empty query");
    MOCAPDB_ASSIGN_OR_RETURN(QueryNodePtr root, Or());
    SkipSpace();
    if (!AtEnd()) return Error(pos_, "unexpected '" + std::string(1, text_[pos_]) + "'");
    return root;
  }

 private:
  Status Error(size_t at, std::string_view message) const {
    return QueryError(text_, static_cast<uint32_t>(at + 1), message);
  }
  bool AtEnd() const { return pos_ >= text_.size(); }
  void SkipSpace() {
    while (!AtEnd() && IsSpace(text_[pos_])) ++pos_;
  }
  bool Accept(char c) {
    SkipSpace();
    if (!AtEnd() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  Status Expect(char c, std::string_view what) {
    if (Accept(c)) return Status::Ok();
    return Error(pos_, "expected '" + std::string(1, c) + "' " + std::string(what));
  }
  // The unquoted word at the cursor, without consuming it.
  std::string_view PeekWord() {
    SkipSpace();
    size_t end = pos_;
    while (end < text_.size() && IsNameByte(text_[end])) ++end;
    return text_.substr(pos_, end - pos_);
  }

  Result<Name> ParseName(std::string_view what) {
    SkipSpace();
    Name name;
    name.position = static_cast<uint32_t>(pos_ + 1);
    if (AtEnd()) return Error(pos_, "expected " + std::string(what) + ", found the end");
    if (text_[pos_] == '"') {
      name.quoted = true;
      ++pos_;
      while (true) {
        if (AtEnd()) return Error(name.position - 1, "unterminated quoted name");
        const char c = text_[pos_++];
        if (c == '"') break;
        if (c == '\\') {
          if (AtEnd()) return Error(name.position - 1, "unterminated quoted name");
          const char escaped = text_[pos_++];
          if (escaped != '"' && escaped != '\\') {
            return Error(pos_ - 2, "unknown escape (only \\\" and \\\\ are allowed)");
          }
          name.text += escaped;
        } else {
          name.text += c;
        }
      }
      return name;
    }
    const std::string_view word = PeekWord();
    if (word.empty()) {
      return Error(
          pos_, "expected " + std::string(what) + ", found '" + std::string(1, text_[pos_]) + "'");
    }
    pos_ += word.size();
    name.text = std::string(word);
    return name;
  }

  // Chains of one operator become one n-ary node (query_node.h): a flat chain
  // of any length costs no recursion here or anywhere after.
  Result<QueryNodePtr> Or() {
    std::vector<QueryNodePtr> terms;
    do {
      MOCAPDB_ASSIGN_OR_RETURN(QueryNodePtr term, And());
      terms.push_back(std::move(term));
    } while (Accept('|'));
    return Chain(Kind::kOr, std::move(terms));
  }

  // An '&' chain; its key restrictions, all together, restrict the
  // conjunction of the rest.
  Result<QueryNodePtr> And() {
    std::vector<QueryNodePtr> conditions;
    std::vector<QueryNode::KeyList> key_lists;
    uint32_t first_position = 0;
    do {
      MOCAPDB_ASSIGN_OR_RETURN(Operand operand, Sequence());
      if (first_position == 0) first_position = operand.position;
      if (operand.is_keys) {
        key_lists.push_back({std::move(operand.keys), std::move(operand.key_positions)});
      } else {
        conditions.push_back(std::move(operand.node));
      }
    } while (Accept('&'));
    if (conditions.empty()) {
      return Error(first_position - 1,
                   "a key restriction needs a phase condition: write COND & key=...");
    }
    QueryNodePtr conjunction = Chain(Kind::kAnd, std::move(conditions));
    if (key_lists.empty()) return conjunction;
    auto node = std::make_shared<QueryNode>();
    node->kind = Kind::kKeys;
    node->children = {std::move(conjunction)};
    node->key_lists = std::move(key_lists);
    return QueryNodePtr(std::move(node));
  }

  Result<Operand> Sequence() {
    MOCAPDB_ASSIGN_OR_RETURN(Operand first, Postfix());
    std::vector<QueryNodePtr> steps;
    std::vector<int64_t> gaps;
    while (PeekWord() == "then") {
      const size_t at = pos_;
      pos_ += 4;
      if (first.is_keys) return Error(at, "'then' cannot follow a key restriction");
      int64_t max_us = QueryNode::kDefaultThenGapUs;
      SkipSpace();
      if (Accept('[')) {
        SkipSpace();
        if (text_.substr(pos_, 2) == "<=") pos_ += 2;
        MOCAPDB_ASSIGN_OR_RETURN(max_us, ParseDuration());
        MOCAPDB_RETURN_IF_ERROR(Expect(']', "after the bound of 'then'"));
      }
      MOCAPDB_ASSIGN_OR_RETURN(Operand next, Postfix());
      if (next.is_keys) return Error(next.position - 1, "'then' cannot take a key restriction");
      if (steps.empty()) steps.push_back(first.node);
      steps.push_back(std::move(next.node));
      gaps.push_back(max_us);
    }
    if (!steps.empty()) {
      auto node = std::make_shared<QueryNode>();
      node->kind = Kind::kThen;
      node->children = std::move(steps);
      node->gaps_us = std::move(gaps);
      first.node = std::move(node);
    }
    return first;
  }

  Result<Operand> Postfix() {
    MOCAPDB_ASSIGN_OR_RETURN(Operand operand, Primary());
    while (Accept('{')) {
      const size_t at = pos_ - 1;
      if (operand.is_keys) return Error(at, "a key restriction has no duration");
      // Bounds after bounds (`Q{>=1s}{<=2s}`) tighten one node: a long run of
      // them nests nothing.
      auto node = std::make_shared<QueryNode>();
      if (operand.node->kind == Kind::kDuration) {
        *node = *operand.node;
      } else {
        node->kind = Kind::kDuration;
        node->children = {operand.node};
      }
      do {
        SkipSpace();
        const size_t sign_at = pos_;
        std::string_view sign = text_.substr(pos_, 2);
        if (sign == ">=" || sign == "<=") {
          pos_ += 2;
        } else if (!sign.empty() && (sign[0] == '>' || sign[0] == '<')) {
          sign = sign.substr(0, 1);
          ++pos_;
        } else {
          return Error(sign_at, "expected >=, >, <= or < in a duration bound");
        }
        MOCAPDB_ASSIGN_OR_RETURN(const int64_t us, ParseDuration());
        if (sign == ">=") node->min_us = std::max(node->min_us, us);
        if (sign == ">") node->min_us = std::max(node->min_us, us + 1);
        if (sign == "<=") node->max_us = std::min(node->max_us, us);
        if (sign == "<") {
          if (us == 0) return Error(sign_at, "'<0' matches no duration");
          node->max_us = std::min(node->max_us, us - 1);
        }
      } while (Accept(','));
      MOCAPDB_RETURN_IF_ERROR(Expect('}', "to close the duration bound"));
      operand.node = std::move(node);
    }
    return operand;
  }

  // A non-negative number with an optional unit, "ms" (the default) or "s".
  Result<int64_t> ParseDuration() {
    SkipSpace();
    const size_t at = pos_;
    double value = 0;
    const char* begin = text_.data() + pos_;
    const auto [end, error] = std::from_chars(begin, text_.data() + text_.size(), value);
    if (error != std::errc() || !(value >= 0) || !std::isfinite(value)) {
      return Error(at, "expected a duration such as 500ms or 1.5s");
    }
    pos_ += static_cast<size_t>(end - begin);
    double scale = 1000.0;
    if (text_.substr(pos_, 2) == "ms") {
      pos_ += 2;
    } else if (text_.substr(pos_, 1) == "s") {
      pos_ += 1;
      scale = 1e6;
    }
    if (!AtEnd() && IsNameByte(text_[pos_])) return Error(pos_, "unknown duration unit");
    const double us = value * scale;
    if (us > 9.0e18) return Error(at, "duration too large");
    return static_cast<int64_t>(std::llround(us));
  }

  Result<Operand> Primary() {
    SkipSpace();
    Operand operand;
    operand.position = static_cast<uint32_t>(pos_ + 1);
    if (Accept('(')) {
      // The only recursion of the parser: bounded by kMaxQueryDepth.
      if (++depth_ > kMaxQueryDepth) {
        return Error(pos_ - 1,
                     "more than " + std::to_string(kMaxQueryDepth) + " nested parentheses");
      }
      MOCAPDB_ASSIGN_OR_RETURN(operand.node, Or());
      MOCAPDB_RETURN_IF_ERROR(Expect(')', "to close '('"));
      --depth_;
      return operand;
    }
    if (PeekWord() == "key") {
      const size_t after = pos_ + 3;
      size_t next = after;
      while (next < text_.size() && IsSpace(text_[next])) ++next;
      const bool is_in = text_.substr(next, 2) == "in" &&
                         (next + 2 == text_.size() || !IsNameByte(text_[next + 2]));
      if ((next < text_.size() && text_[next] == '=') || is_in) {
        pos_ = next + (is_in ? 2 : 1);
        MOCAPDB_RETURN_IF_ERROR(KeyList(is_in, &operand));
        return operand;
      }
    }
    MOCAPDB_ASSIGN_OR_RETURN(Name first, ParseName("a channel or value name"));
    auto node = std::make_shared<QueryNode>();
    std::string channel = first.text;
    SkipSpace();
    const bool qualified = !AtEnd() && text_[pos_] == '[';
    if (qualified) {
      ++pos_;
      MOCAPDB_ASSIGN_OR_RETURN(Name attribute, ParseName("an attribute name"));
      MOCAPDB_RETURN_IF_ERROR(Expect(']', "after the attribute name"));
      channel += "[" + attribute.text + "]";
    }
    if (Accept('=')) {
      MOCAPDB_ASSIGN_OR_RETURN(Name value, ParseName("a value"));
      node->kind = Kind::kPhase;
      node->channel = std::move(channel);
      node->channel_column = first.position;
      node->value = std::move(value.text);
      node->value_column = value.position;
    } else if (qualified) {
      return Error(pos_, "expected '=' and a value after " + channel);
    } else {
      if (!first.quoted && first.text == "then") {
        return Error(first.position - 1, "'then' needs a left operand");
      }
      node->kind = Kind::kAnyChannel;
      node->value = std::move(first.text);
      node->value_column = first.position;
    }
    operand.node = std::move(node);
    return operand;
  }

  Status KeyList(bool is_list, Operand* operand) {
    operand->is_keys = true;
    if (is_list) MOCAPDB_RETURN_IF_ERROR(Expect('(', "after 'key in'"));
    do {
      MOCAPDB_ASSIGN_OR_RETURN(Name key, ParseName("a motion key"));
      operand->keys.push_back(std::move(key.text));
      operand->key_positions.push_back(key.position);
    } while (is_list && Accept(','));
    if (is_list) MOCAPDB_RETURN_IF_ERROR(Expect(')', "to close the key list"));
    return Status::Ok();
  }

  static QueryNodePtr Chain(Kind kind, std::vector<QueryNodePtr> terms) {
    if (terms.size() == 1) return std::move(terms.front());
    auto node = std::make_shared<QueryNode>();
    node->kind = kind;
    node->children = std::move(terms);
    return node;
  }

  std::string_view text_;
  size_t pos_ = 0;
  int depth_ = 0;
};

}  // namespace

Result<QueryNodePtr> ParseQueryText(std::string_view text) { return Parser(text).Parse(); }

}  // namespace mocapdb
