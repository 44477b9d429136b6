// The README's library example: open a database read-only, find a motion, read
// one joint through a zero-copy view, materialize a frame range into a
// caller-owned buffer, then run the paper's selection (Algorithm 1) for a
// PhaseQuery. Built against an installed mocapdb by tests/install/run.sh.
//
//   example DB KEY 'QUERY'
#include <algorithm>
#include <cstdio>
#include <vector>

#include "mocapdb/mocapdb.h"  // the umbrella header: the whole public API

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: example DB KEY QUERY\n");
    return 2;
  }
  auto db = mocapdb::Database::Open(argv[1]);  // read-only by default
  if (!db.ok()) return std::fprintf(stderr, "%s\n", db.status().ToString().c_str()), 1;

  auto motion = (*db)->Find(argv[2]);  // a hash probe in the mapped directory
  if (!motion.ok()) return std::fprintf(stderr, "%s\n", motion.status().ToString().c_str()), 1;

  // Zero-copy: joint 0's rotations over every frame, straight from the map.
  auto view = (*db)->Rotations(*motion, 0, {0, motion->frame_count()});
  if (view.ok()) {
    const mocapdb::Quat& q = (*view)[view->size() - 1];
    std::printf("last rotation of joint 0: %g %g %g %g\n", q.w, q.x, q.y, q.z);
  }

  // Materialized, verified: frames [0, 10) of every joint into our own buffer.
  mocapdb::GetRequest request;
  request.frames = {0, std::min<uint32_t>(10, motion->frame_count())};
  std::vector<mocapdb::Quat> rotations(request.frames.size() * motion->joint_count());
  std::vector<mocapdb::Vec3> root(request.frames.size());
  mocapdb::Status status = (*db)->Get(*motion, request, {rotations, root, {}});
  if (!status.ok()) return std::fprintf(stderr, "%s\n", status.ToString().c_str()), 1;
  std::printf("root at frame 0: %g %g %g\n", root[0].x, root[0].y, root[0].z);

  // Selection: the first hit of the query that continues KEY well.
  auto index = mocapdb::PhaseIndex::Open(**db);
  if (!index.ok()) return std::fprintf(stderr, "%s\n", index.status().ToString().c_str()), 1;
  auto query = mocapdb::PhaseQuery::Parse(argv[3], *index);
  if (!query.ok()) return std::fprintf(stderr, "%s\n", query.status().ToString().c_str()), 1;
  auto cursor = mocapdb::QueryCursor::Open(*index, *query);
  if (!cursor.ok()) return std::fprintf(stderr, "%s\n", cursor.status().ToString().c_str()), 1;

  mocapdb::DatabaseMotionStore store(**db);
  mocapdb::SelectOptions options;  // mode first, window 10, no threshold: the first candidate
  auto selector = mocapdb::Selector::Create(&store, options);
  if (!selector.ok()) return 1;
  status = selector->SetCurrent(*motion, std::nullopt,
                                mocapdb::FrameMetric::AllJoints(motion->joint_count()));
  if (!status.ok()) return std::fprintf(stderr, "%s\n", status.ToString().c_str()), 1;
  mocapdb::QueryCandidateSource candidates(std::move(*cursor));
  auto report = selector->Select(&candidates);
  if (!report.ok()) return std::fprintf(stderr, "%s\n", report.status().ToString().c_str()), 1;
  for (const mocapdb::Choice& choice : report->choices) {
    std::printf("selected %s [%u, %u) distance %.3f after %llu candidates\n", choice.key.c_str(),
                choice.start_frame, choice.end_frame, choice.distance,
                static_cast<unsigned long long>(report->iterations));
  }
  return report->choices.empty() ? 1 : 0;
}
