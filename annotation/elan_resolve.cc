// Resolution of a RawDocument: tier hierarchy, interpolation of unaligned
// time slots along their chains, spans of reference annotations.
#include <algorithm>
#include <cstdio>
#include <string>

#include "annotation/elan_raw.h"

namespace mocapdb::elan {
namespace {

struct Span {
  int64_t start_us = 0;
  int64_t end_us = 0;
};

Status Bad(std::string_view source, const std::string& message) {
  return Status::InvalidArgument(std::string(source) + ": " + message);
}

// "1500 ms", "12.25 ms": microseconds for a message.
std::string Milliseconds(int64_t us) {
  char text[40];
  std::snprintf(text, sizeof text, "%.3f", static_cast<double>(us) / 1000.0);
  std::string out = text;
  out.erase(out.find_last_not_of('0') + 1);
  if (out.back() == '.') out.pop_back();
  return out + " ms";
}

Status ResolveTiers(const RawDocument& raw, std::string_view source, ElanDocument* doc) {
  std::vector<uint32_t> parent(raw.tiers.size(), kNone);
  for (size_t t = 0; t < raw.tiers.size(); ++t) {
    const RawTier& tier = raw.tiers[t];
    const auto constraint = raw.constraints.find(tier.linguistic_type);
    doc->tiers.push_back({tier.id, tier.parent, tier.linguistic_type,
                          constraint == raw.constraints.end() ? "" : constraint->second, 0, 0});
    if (tier.parent.empty()) continue;
    const auto it = raw.tier_ids.find(tier.parent);
    if (it == raw.tier_ids.end()) {
      return Bad(source, "tier '" + tier.id + "': PARENT_REF '" + tier.parent + "' names no tier");
    }
    parent[t] = it->second;
  }
  // Each walk up the hierarchy stops at a tier an earlier walk cleared, so
  // the check is linear; meeting a tier of the current walk is a cycle.
  std::vector<uint32_t> walk(raw.tiers.size(), kNone);
  std::vector<bool> cleared(raw.tiers.size(), false);
  for (uint32_t t = 0; t < raw.tiers.size(); ++t) {
    uint32_t up = t;
    while (up != kNone && !cleared[up]) {
      if (walk[up] == t) {
        return Bad(source, "tier '" + raw.tiers[t].id + "': PARENT_REF forms a cycle");
      }
      walk[up] = t;
      up = parent[up];
    }
    for (up = t; up != kNone && !cleared[up]; up = parent[up]) cleared[up] = true;
  }
  return Status::Ok();
}

// Gives every unaligned slot used by an alignable annotation a time; returns
// how many were given one.
size_t InterpolateSlots(const RawDocument& raw, std::vector<std::optional<int64_t>>* times) {
  const size_t n = raw.slots.size();
  // Nearest aligned times before and after each slot in TIME_ORDER: the
  // fallback for a chain that reaches no aligned slot in its tier.
  std::vector<std::optional<int64_t>> before(n), after(n);
  for (size_t i = 1; i < n; ++i) before[i] = raw.slots[i - 1] ? raw.slots[i - 1] : before[i - 1];
  for (size_t i = n; i-- > 1;) after[i - 1] = raw.slots[i] ? raw.slots[i] : after[i];

  std::vector<std::vector<uint32_t>> by_tier(raw.tiers.size());
  for (uint32_t a = 0; a < raw.annotations.size(); ++a) {
    if (raw.annotations[a].aligned) by_tier[raw.annotations[a].tier].push_back(a);
  }
  size_t interpolated = 0;
  std::vector<bool> done(n, false);
  std::unordered_map<uint32_t, uint32_t> next, prev;
  std::vector<uint32_t> chain;
  for (const std::vector<uint32_t>& tier : by_tier) {
    next.clear();
    prev.clear();
    for (uint32_t a : tier) {
      next.emplace(raw.annotations[a].slot1, raw.annotations[a].slot2);
      prev.emplace(raw.annotations[a].slot2, raw.annotations[a].slot1);
    }
    const size_t limit = tier.size() + 1;  // a chain is no longer than its tier
    for (uint32_t a : tier) {
      for (const uint32_t slot : {raw.annotations[a].slot1, raw.annotations[a].slot2}) {
        if (raw.slots[slot] || done[slot]) continue;
        uint32_t first = slot;
        for (size_t steps = 0; !raw.slots[first] && steps < limit; ++steps) {
          const auto it = prev.find(first);
          if (it == prev.end()) break;
          first = it->second;
        }
        chain.assign(1, first);
        for (size_t steps = 0; steps < limit && (chain.size() == 1 || !raw.slots[chain.back()]);
             ++steps) {
          const auto it = next.find(chain.back());
          if (it == next.end() || it->second == first) break;
          chain.push_back(it->second);
        }
        const uint32_t last = chain.back();
        const int64_t t0 = raw.slots[first] ? *raw.slots[first] : before[first].value_or(0);
        const int64_t t1 =
            raw.slots[last] ? *raw.slots[last] : after[last].value_or(std::max<int64_t>(t0, 0));
        size_t k = 0;
        for (uint32_t s : chain) k += !raw.slots[s] && !done[s];
        size_t j = 0;
        for (uint32_t s : chain) {
          if (raw.slots[s] || done[s]) continue;
          ++j;
          const __int128 offset = static_cast<__int128>(t1 - t0) * static_cast<__int128>(j) /
                                  static_cast<__int128>(k + 1);
          (*times)[s] = t0 + static_cast<int64_t>(offset);
          done[s] = true;
          ++interpolated;
        }
      }
    }
  }
  return interpolated;
}

// The spans of all annotations: alignable ones from their slots, references
// from their parent, shared out among siblings in PREVIOUS_ANNOTATION order.
Status ComputeSpans(const RawDocument& raw, const std::vector<std::optional<int64_t>>& times,
                    std::string_view source, std::vector<Span>* spans) {
  const size_t n = raw.annotations.size();
  std::unordered_map<std::string_view, uint32_t> ids;
  ids.reserve(n);
  for (uint32_t a = 0; a < n; ++a) {
    if (!ids.emplace(raw.annotations[a].id, a).second) {
      return Bad(source, "duplicate ANNOTATION_ID '" + raw.annotations[a].id + "'");
    }
  }
  std::vector<uint32_t> parent(n, kNone), share(n, 0), shares(n, 1);
  std::unordered_map<uint64_t, std::vector<uint32_t>> siblings;  // (tier, parent) -> children
  for (uint32_t a = 0; a < n; ++a) {
    const RawAnnotation& annotation = raw.annotations[a];
    if (annotation.aligned) continue;
    const auto it = ids.find(annotation.ref);
    if (it == ids.end()) {
      return Bad(source, "annotation '" + annotation.id + "': ANNOTATION_REF '" + annotation.ref +
                             "' names no annotation");
    }
    parent[a] = it->second;
    siblings[(uint64_t{annotation.tier} << 32) | it->second].push_back(a);
  }
  for (auto& [key, children] : siblings) {
    if (children.size() == 1) continue;
    // Order by the PREVIOUS_ANNOTATION chain; children it does not reach
    // (a broken chain) follow in file order.
    std::unordered_map<std::string_view, uint32_t> after_previous;
    for (uint32_t c : children) {
      if (!raw.annotations[c].previous.empty()) {
        after_previous.emplace(raw.annotations[c].previous, c);
      }
    }
    std::vector<uint32_t> ordered;
    std::vector<bool> placed_flag(children.size(), false);
    std::unordered_map<uint32_t, size_t> position;
    for (size_t i = 0; i < children.size(); ++i) position[children[i]] = i;
    for (size_t i = 0; i < children.size(); ++i) {
      const RawAnnotation& child = raw.annotations[children[i]];
      const auto prev = ids.find(child.previous);
      const bool has_previous_sibling =
          !child.previous.empty() && prev != ids.end() && position.contains(prev->second);
      if (has_previous_sibling || placed_flag[i]) continue;
      for (uint32_t c = children[i]; !placed_flag[position[c]];) {
        placed_flag[position[c]] = true;
        ordered.push_back(c);
        const auto next = after_previous.find(raw.annotations[c].id);
        if (next == after_previous.end() || !position.contains(next->second)) break;
        c = next->second;
      }
    }
    for (size_t i = 0; i < children.size(); ++i) {
      if (!placed_flag[i]) ordered.push_back(children[i]);
    }
    for (uint32_t i = 0; i < ordered.size(); ++i) {
      share[ordered[i]] = i;
      shares[ordered[i]] = static_cast<uint32_t>(ordered.size());
    }
  }

  spans->assign(n, Span{});
  std::vector<uint8_t> state(n, 0);  // 0 unresolved, 1 on the stack, 2 resolved
  std::vector<uint32_t> stack;
  for (uint32_t a = 0; a < n; ++a) {
    for (uint32_t x = a; state[x] != 2;) {
      const RawAnnotation& annotation = raw.annotations[x];
      if (annotation.aligned) {
        const int64_t start = times[annotation.slot1].value_or(0);
        const int64_t end = times[annotation.slot2].value_or(start);
        // Swapping would invent a phase the file does not describe
        // (spec/phase-index.md, "Reversed intervals").
        if (end < start) {
          return Bad(source, "annotation '" + annotation.id + "' ends before it starts (" +
                                 Milliseconds(end) + " < " + Milliseconds(start) + ")");
        }
        (*spans)[x] = {start, end};
        state[x] = 2;
        break;
      }
      if (state[x] == 1) {
        return Bad(source, "annotation '" + annotation.id + "': ANNOTATION_REF forms a cycle");
      }
      state[x] = 1;
      stack.push_back(x);
      x = parent[x];
    }
    while (!stack.empty()) {
      const uint32_t x = stack.back();
      stack.pop_back();
      const Span whole = (*spans)[parent[x]];
      const __int128 length = whole.end_us - whole.start_us;
      const auto at = [&](uint32_t i) {
        return whole.start_us + static_cast<int64_t>(length * i / shares[x]);
      };
      (*spans)[x] = {at(share[x]), share[x] + 1 == shares[x] ? whole.end_us : at(share[x] + 1)};
      state[x] = 2;
    }
  }
  return Status::Ok();
}

}  // namespace

Result<ElanDocument> Resolve(RawDocument raw, std::string_view source) {
  ElanDocument doc;
  doc.format = raw.format;
  doc.time_slot_count = raw.slots.size();
  for (const auto& slot : raw.slots) doc.unaligned_slot_count += !slot;
  MOCAPDB_RETURN_IF_ERROR(ResolveTiers(raw, source, &doc));

  std::vector<std::optional<int64_t>> times = raw.slots;
  doc.interpolated_slot_count = InterpolateSlots(raw, &times);
  std::vector<Span> spans;
  MOCAPDB_RETURN_IF_ERROR(ComputeSpans(raw, times, source, &spans));

  for (const RawTier& tier : raw.tiers) doc.annotations.channels.push_back(tier.id);
  doc.annotations.phases.reserve(raw.annotations.size());
  for (size_t a = 0; a < raw.annotations.size(); ++a) {
    RawAnnotation& annotation = raw.annotations[a];
    ElanTier& tier = doc.tiers[annotation.tier];
    (annotation.aligned ? tier.aligned_count : tier.reference_count)++;
    (annotation.aligned ? doc.aligned_count : doc.reference_count)++;
    doc.annotations.phases.push_back(
        {tier.id, std::move(annotation.value), spans[a].start_us, spans[a].end_us});
  }
  return doc;
}

}  // namespace mocapdb::elan
