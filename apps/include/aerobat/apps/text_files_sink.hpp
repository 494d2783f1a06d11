#pragma once
/// \file text_files_sink.hpp
/// The flight recorder's sink for the text outputs of DESIGN.md §5: trajectory.csv,
/// plans.csv and events.jsonl in one folder, appended row by row (AppendFile) with the row
/// functions of output_rows.hpp, so the files equal the ones the whole log would give.
///
/// A trajectory row pairs a truth sample with the estimate that was latest at its time, so it
/// is written once an estimate later than the sample has arrived (the pairing is final then),
/// or when the sample is `max_wait_s` of flight time older than the newest truth sample (the
/// estimator has stopped publishing), or at finish().
///
/// Threads: the recorder's thread only.

#include <deque>
#include <filesystem>
#include <optional>
#include <sstream>

#include "aerobat/apps/append_file.hpp"
#include "aerobat/apps/flight_recorder.hpp"

namespace aerobat::apps {

class TextFilesSink final : public RecordSink {
 public:
  /// Create the three files in `dir` (an existing folder) with their headers. Throws
  /// std::runtime_error naming the file that cannot be created.
  explicit TextFilesSink(const std::filesystem::path& dir, double max_wait_s = 1.0);
  void write(const RecordBatch& batch) noexcept override;
  void finish() override;

 private:
  /// Format the trajectory rows that are final (all of them when `all`) into `out`.
  void trajectoryRows(std::ostringstream& out, bool all);
  void flush(std::ostringstream& out, AppendFile& file);

  AppendFile trajectory_, plans_, events_;
  core::TimeNs max_wait_ns_;
  std::deque<TruthSample> waiting_;     ///< truth samples whose estimate may still come
  std::deque<EstimateMsg> ahead_;       ///< estimates later than the oldest waiting sample
  std::optional<EstimateMsg> current_;  ///< the latest estimate at the oldest waiting sample
  std::ostringstream text_;
};

}  // namespace aerobat::apps
