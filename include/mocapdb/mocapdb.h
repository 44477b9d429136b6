// The whole public API of mocapdb in one include. Each header below is also usable alone;
// this one is for programs that would rather not choose (the install test builds the
// README's example against it).
#pragma once

// Errors and files
#include "mocapdb/output_file.h"
#include "mocapdb/status.h"

// The motion model and BVH text
#include "mocapdb/bvh_reader.h"
#include "mocapdb/bvh_writer.h"
#include "mocapdb/motion.h"
#include "mocapdb/quaternion.h"
#include "mocapdb/skeleton.h"

// The database: layouts, views, gets, snapshots, the pose at a time
#include "mocapdb/database.h"
#include "mocapdb/database_snapshot.h"
#include "mocapdb/layout.h"
#include "mocapdb/motion_ref.h"
#include "mocapdb/motion_view.h"
#include "mocapdb/read_request.h"
#include "mocapdb/sample.h"

// Files into a database
#include "mocapdb/bulk_importer.h"
#include "mocapdb/input_files.h"
#include "mocapdb/motion_keys.h"

// Annotations, the phase index and PhaseQuery
#include "mocapdb/annotation.h"
#include "mocapdb/annotation_import.h"
#include "mocapdb/phase_index.h"
#include "mocapdb/phase_query.h"

// DTW selection (the paper's Algorithm 1)
#include "mocapdb/candidate_source.h"
#include "mocapdb/dtw.h"
#include "mocapdb/frame_distance.h"
#include "mocapdb/motion_store.h"
#include "mocapdb/motion_window.h"
#include "mocapdb/selector.h"

// Pose features and pose search
#include "mocapdb/feature_extractor.h"
#include "mocapdb/feature_schema.h"
#include "mocapdb/feature_store.h"
#include "mocapdb/pose_cost.h"
#include "mocapdb/pose_index.h"

// Forward kinematics and motion files in other formats
#include "mocapdb/kinematics.h"
#include "mocapdb/motion_files.h"

// Synthesis and its evaluation
#include "mocapdb/ground_path.h"
#include "mocapdb/motion_evaluation.h"
#include "mocapdb/path_synthesis.h"
#include "mocapdb/synthesis.h"

// Many database files as one library
#include "mocapdb/catalog.h"
#include "mocapdb/shard_writer.h"
