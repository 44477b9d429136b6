#include "mocapdb/synthesis.h"

#include "synthesis/continuation.h"

namespace mocapdb {
namespace {

Result<SelectionReport> SelectStep(MotionStore* store, const SelectOptions& options,
                                   const Motion& current, uint32_t skeleton_id,
                                   CandidateSource* source) {
  MOCAPDB_ASSIGN_OR_RETURN(Selector selector, Selector::Create(store, options));
  MOCAPDB_RETURN_IF_ERROR(selector.SetCurrent(
      current, skeleton_id, FrameMetric::AllJoints(static_cast<uint32_t>(current.joint_count()))));
  return selector.Select(source);
}

}  // namespace

Result<SynthesisResult> Synthesize(MotionStore* store, std::string_view start_key, size_t steps,
                                   const CandidateSourceFactory& sources,
                                   const SynthesisOptions& options) {
  MOCAPDB_RETURN_IF_ERROR(options.select.Validate());
  MOCAPDB_ASSIGN_OR_RETURN(MotionRef start, store->Find(start_key));
  if (start.frame_count() == 0) {
    return Status::InvalidArgument(std::string(start_key) + ": the start motion has no frames");
  }
  SynthesisResult result;
  MOCAPDB_ASSIGN_OR_RETURN(result.motion, store->Fetch(start, FrameRange{0, start.frame_count()}));
  SelectOptions select = options.select;
  select.fetch_frames = true;

  for (size_t step = 0; step < steps; ++step) {
    MOCAPDB_ASSIGN_OR_RETURN(std::unique_ptr<CandidateSource> source, sources(step));
    MOCAPDB_ASSIGN_OR_RETURN(SelectionReport report, SelectStep(store, select, result.motion,
                                                                start.skeleton_id(), source.get()));
    SynthesisStep record;
    record.iterations = report.iterations;
    record.times = report.times;
    if (report.choices.empty() && options.fall_back_to_best) {
      SelectOptions best = select;
      best.mode = SelectMode::kBest;
      best.budget_us.reset();
      MOCAPDB_ASSIGN_OR_RETURN(source, sources(step));
      MOCAPDB_ASSIGN_OR_RETURN(
          report, SelectStep(store, best, result.motion, start.skeleton_id(), source.get()));
      record.fell_back = true;
      record.iterations += report.iterations;
      record.times.query_us += report.times.query_us;
      record.times.dtw_us += report.times.dtw_us;
      record.times.get_us += report.times.get_us;
    }
    if (report.choices.empty()) {
      return Status::NotFound("step " + std::to_string(step + 1) +
                              ": no candidate of the skeleton of " + std::string(start_key) +
                              " to continue with (" + std::to_string(report.iterations) +
                              " compared, " + std::to_string(report.skipped) + " skipped)");
    }
    Choice& choice = report.choices.front();
    uint32_t begin = result.motion.frame_count;
    AppendContinuation(choice.frames, options.crossfade_frames, &result.motion);
    record.output = FrameRange{begin, result.motion.frame_count};
    choice.frames = Motion();
    record.choice = std::move(choice);
    result.steps.push_back(std::move(record));
  }
  return result;
}

}  // namespace mocapdb
