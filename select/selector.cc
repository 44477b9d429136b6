#include "mocapdb/selector.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>

namespace mocapdb {
namespace {

using Clock = std::chrono::steady_clock;

double MicrosecondsBetween(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double, std::micro>(to - from).count();
}

}  // namespace

Status SelectOptions::Validate() const {
  if (window == 0 || window > kMaxWindow) {
    return Status::InvalidArgument("the DTW window must be between 1 and 1000 frames, not " +
                                   std::to_string(window));
  }
  if (mode == SelectMode::kKBest && k == 0) return Status::InvalidArgument("k-best needs k >= 1");
  if (std::isnan(threshold) || threshold < 0) {
    return Status::InvalidArgument("the threshold must be a number >= 0");
  }
  return Status::Ok();
}

SelectMode DefaultSelectMode(double threshold) {
  return std::isinf(threshold) ? SelectMode::kBest : SelectMode::kFirst;
}

Status ParseSelectMode(std::string_view text, SelectOptions* options) {
  if (text == "first" || text == "best") {
    options->mode = text == "first" ? SelectMode::kFirst : SelectMode::kBest;
    options->k = 1;
    return Status::Ok();
  }
  if (text.starts_with("k=")) {
    std::string_view digits = text.substr(2);
    uint32_t k = 0;
    auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), k);
    if (error == std::errc() && end == digits.data() + digits.size() && k >= 1) {
      options->mode = SelectMode::kKBest;
      options->k = k;
      return Status::Ok();
    }
  }
  return Status::InvalidArgument("mode '" + std::string(text) +
                                 "': expected first, best or k=K with K >= 1");
}

Result<Selector> Selector::Create(MotionStore* store, const SelectOptions& options) {
  MOCAPDB_RETURN_IF_ERROR(options.Validate());
  return Selector(store, options);
}

Status Selector::SetCurrent(const MotionRef& motion, std::optional<uint32_t> end_frame,
                            FrameMetric metric) {
  uint32_t end = end_frame.value_or(motion.frame_count());
  if (end == 0 || end > motion.frame_count()) {
    return Status::InvalidArgument(std::string(motion.key()) + ": frame " + std::to_string(end) +
                                   " is outside 1.." + std::to_string(motion.frame_count()) +
                                   " (the current motion must end after its first frame)");
  }
  if (metric.min_joint_count() > motion.joint_count()) {
    return Status::InvalidArgument(std::string(motion.key()) + " has fewer joints than the metric");
  }
  FrameRange frames{end - std::min(end, options_.window), end};
  // The window is read through views, which verify nothing: its checksums are
  // verified once here, as a chosen candidate's are when its frames are
  // fetched, so that damage is an error and never a changed distance.
  if (Result<Motion> verified = store_->Fetch(motion, frames); !verified.ok()) {
    return verified.status().WithContext("the current motion " + std::string(motion.key()));
  }
  MOCAPDB_RETURN_IF_ERROR(store_->FillWindow(motion, frames, metric, &current_));
  if (!current_.AllFinite()) {
    return Status::Corruption(std::string(motion.key()) + " frames " +
                              std::to_string(frames.begin) + "-" + std::to_string(frames.end) +
                              ": non-finite rotations in the current motion (damaged data)");
  }
  metric_ = std::move(metric);
  skeleton_id_ = motion.skeleton_id();
  joint_count_ = motion.joint_count();
  has_current_ = true;
  return Status::Ok();
}

Status Selector::SetCurrent(const Motion& motion, uint32_t skeleton_id, FrameMetric metric) {
  if (motion.frame_count == 0) return Status::InvalidArgument("the current motion has no frames");
  if (metric.min_joint_count() > motion.joint_count()) {
    return Status::InvalidArgument("the current motion has fewer joints than the metric");
  }
  uint32_t end = motion.frame_count;
  current_.Fill(motion, FrameRange{end - std::min(end, options_.window), end}, metric);
  metric_ = std::move(metric);
  skeleton_id_ = skeleton_id;
  joint_count_ = static_cast<uint32_t>(motion.joint_count());
  has_current_ = true;
  return Status::Ok();
}

Result<SelectionReport> Selector::Select(CandidateSource* source) {
  if (!has_current_) return Status::InvalidArgument("Select before SetCurrent");
  SelectionReport report;
  const bool first_mode = options_.mode == SelectMode::kFirst;
  const size_t keep = options_.mode == SelectMode::kKBest ? options_.k : 1;
  const Clock::time_point start = Clock::now();
  // Kept sorted by distance, then by iteration (insertion after equals).
  std::vector<Choice>& kept = report.choices;
  Candidate candidate;
  for (;;) {
    Clock::time_point before_query = Clock::now();
    if (options_.budget_us && MicrosecondsBetween(start, before_query) >= *options_.budget_us) {
      report.budget_exhausted = true;
      break;
    }
    bool more = source->Next(&candidate);
    Clock::time_point after_query = Clock::now();
    report.times.query_us += MicrosecondsBetween(before_query, after_query);
    if (!more) {
      // A source that stopped on an error (a query over its budget) is not
      // a source that ran dry.
      MOCAPDB_RETURN_IF_ERROR(source->status());
      break;
    }

    Result<MotionRef> motion = store_->Find(candidate.key);
    if (!motion.ok() && !motion.status().IsNotFound()) {
      return motion.status().WithContext("finding candidate " + std::string(candidate.key));
    }
    uint32_t frame_count = motion.ok() ? motion->frame_count() : 0;
    uint32_t end = std::min(candidate.end_frame.value_or(frame_count), frame_count);
    uint64_t* skip_reason =
        !motion.ok() ? &report.skipped_no_motion
        : motion->skeleton_id() != skeleton_id_ || motion->joint_count() != joint_count_
            ? &report.skipped_other_skeleton
        : candidate.start_frame >= end ? &report.skipped_no_frames
                                       : nullptr;
    if (skip_reason != nullptr) {
      ++*skip_reason;
      ++report.skipped;
      report.times.dtw_us += MicrosecondsBetween(after_query, Clock::now());
      continue;
    }
    uint32_t window_end =
        candidate.start_frame + std::min(options_.window, frame_count - candidate.start_frame);
    Status filled = store_->FillWindow(*motion, FrameRange{candidate.start_frame, window_end},
                                       metric_, &candidate_);
    if (!filled.ok()) return filled.WithContext("reading candidate " + std::string(candidate.key));
    if (!candidate_.AllFinite()) {
      return Status::Corruption("candidate " + std::string(candidate.key) + " frames " +
                                std::to_string(candidate.start_frame) + "-" +
                                std::to_string(window_end) +
                                ": non-finite rotations (damaged data; `mocapdb check` finds it)");
    }
    const double bound = first_mode           ? options_.threshold
                         : kept.size() < keep ? std::numeric_limits<double>::infinity()
                                              : kept.back().distance;
    DtwResult result = dtw_.Run(current_, candidate_, metric_.weights(), options_.dtw, bound);
    report.times.dtw_us += MicrosecondsBetween(after_query, Clock::now());
    ++report.iterations;
    if (result.abandoned) {
      ++report.abandoned;
      continue;
    }
    if (std::isinf(result.distance)) continue;  // no warping path (the band)
    // First mode keeps the nearest fully compared candidate as a fallback; it
    // is >= threshold, so a candidate under the threshold always replaces it.
    if (kept.size() == keep && !(result.distance < kept.back().distance)) continue;
    Choice choice;
    choice.key = std::string(candidate.key);
    choice.start_frame = candidate.start_frame;
    choice.end_frame = end;
    choice.distance = result.distance;
    choice.under_threshold = result.distance < options_.threshold;
    choice.iteration = report.iterations;
    auto at = std::upper_bound(kept.begin(), kept.end(), choice.distance,
                               [](double d, const Choice& c) { return d < c.distance; });
    kept.insert(at, std::move(choice));
    if (kept.size() > keep) kept.pop_back();
    if (first_mode && kept.front().under_threshold) break;
  }

  if (options_.fetch_frames) {
    Clock::time_point before_get = Clock::now();
    for (Choice& choice : kept) {
      MOCAPDB_ASSIGN_OR_RETURN(MotionRef motion, store_->Find(choice.key));
      Result<Motion> frames =
          store_->Fetch(motion, FrameRange{choice.start_frame, choice.end_frame});
      if (!frames.ok()) return frames.status().WithContext("fetching " + choice.key);
      choice.frames = std::move(frames).value();
    }
    report.times.get_us = MicrosecondsBetween(before_get, Clock::now());
  }
  return report;
}

}  // namespace mocapdb
