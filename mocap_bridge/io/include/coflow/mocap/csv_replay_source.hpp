#pragma once
// PoseSource replaying EuRoC-style ground truth: one CSV file per rigid body, rows
// `timestamp [ns], p_x, p_y, p_z, q_w, q_x, q_y, q_z` (header and '#' lines skipped; more
// columns after the quaternion are ignored). Rows of all files with the same timestamp
// form one frame; exposure time = the row's timestamp. Malformed rows are counted and
// skipped. EuRoC's Vicon data is Z-up in metres: configure the bridge's frame
// convention to match the file, not Motive's default.

#include <cstdint>
#include <string>
#include <vector>

#include "coflow/mocap/frame_convention.hpp"
#include "coflow/mocap/pose_source.hpp"

namespace coflow::mocap {

struct CsvBodyFile {
  std::int32_t body_id = 0;
  std::string path;
};

struct CsvReplayConfig {
  std::vector<CsvBodyFile> bodies;
  QuaternionOrder quaternion_order = QuaternionOrder::kWxyz;  // EuRoC: w x y z
};

class CsvReplaySource final : public PoseSource {
 public:
  // Reads every file; throws std::runtime_error naming a file that cannot be opened.
  explicit CsvReplaySource(CsvReplayConfig config);

  SourceStatus next_frame(std::chrono::milliseconds timeout, MocapFrame& out) override;
  SourceCounters counters() const override { return counters_; }
  std::string describe() const override;

 private:
  struct Row {
    std::int64_t t_ns = 0;
    double v[7] = {};
  };
  struct Track {
    std::int32_t body_id = 0;
    std::vector<Row> rows;
    std::size_t next = 0;
  };
  CsvReplayConfig config_;
  std::vector<Track> tracks_;
  std::int64_t frame_number_ = 0;
  SourceCounters counters_{};
};

}  // namespace coflow::mocap
