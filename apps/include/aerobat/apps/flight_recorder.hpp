#pragma once
/// \file flight_recorder.hpp
/// The flight recorder (DESIGN.md §5): what a run logs, written while it flies. The telemetry
/// task hands it a batch of new records each cycle (submit(): a move under a mutex — telemetry
/// is not a real-time task); the recorder's own thread, a normal thread outside the
/// executor, looks every `period` of wall time and hands what it finds to every sink, which
/// formats it and appends whole rows. A batch is written within `period` of its submission,
/// so after a SIGKILL the files hold everything but the last fraction of a second, each
/// ending on a whole row.
///
/// One writer, several sinks: RecordSinks are the file formats (TextFilesSink: the CSV and
/// JSONL files; McapSink: flight.mcap; ProblemLogSink: the planning problems) and see every
/// batch in submission order.
///
/// Threads: submit() from one producer thread (telemetry); close() and the destructor from
/// the thread that made the recorder; the sinks run on the recorder's thread only.

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "aerobat/apps/channels.hpp"
#include "aerobat/core/event.hpp"
#include "aerobat/middleware/task_stats.hpp"

namespace aerobat::apps {

/// Every task's statistics at one run time.
struct TaskStatsRecord {
  core::TimeNs t_run_ns = 0;
  std::vector<middleware::TaskStatsSnapshot> tasks;
};

/// Records that arrived since the previous batch, each list in arrival order.
struct RecordBatch {
  std::vector<TruthSample> truth;
  std::vector<EstimateMsg> estimates;
  std::vector<PlanPtr> plans;
  std::vector<core::Event> events;
  std::vector<MapPtr> maps;                    ///< each new map snapshot telemetry saw
  std::vector<TaskStatsRecord> task_stats;     ///< at the telemetry's task-stats rate
  std::vector<FramePtr> frames;                ///< camera frames handed to the recorder (may be none)

  [[nodiscard]] bool empty() const noexcept {
    return truth.empty() && estimates.empty() && plans.empty() && events.empty() && maps.empty() &&
           task_stats.empty() && frames.empty();
  }
  /// Append `other`'s records to this batch's (other is left empty).
  void append(RecordBatch& other);
};

/// One output format of the recorder.
class RecordSink {
 public:
  virtual ~RecordSink() = default;
  /// Write what `batch` makes final. Never throws: a failure is kept for finish().
  virtual void write(const RecordBatch& batch) noexcept = 0;
  /// The run is over: write what is left and close. Throws std::runtime_error naming every
  /// file that could not be written.
  virtual void finish() = 0;
};

class FlightRecorder {
 public:
  /// Start the writer thread. `period`: how long a submitted batch may wait to be written.
  explicit FlightRecorder(std::vector<std::unique_ptr<RecordSink>> sinks,
                          std::chrono::milliseconds period = std::chrono::milliseconds(50));
  /// close(), ignoring its errors, when it has not been called.
  ~FlightRecorder();
  FlightRecorder(const FlightRecorder&) = delete;
  FlightRecorder& operator=(const FlightRecorder&) = delete;

  /// Queue `batch`'s records for writing (batch is left empty, its capacity kept).
  void submit(RecordBatch& batch);
  /// Write everything submitted, finish every sink and stop the thread. Throws
  /// std::runtime_error naming every file that could not be written. Idempotent.
  void close();

 private:
  void loop();

  std::vector<std::unique_ptr<RecordSink>> sinks_;
  std::chrono::milliseconds period_;
  std::mutex mutex_;
  std::condition_variable wake_;
  RecordBatch pending_;  ///< guarded by mutex_
  bool stopping_ = false;  ///< guarded by mutex_
  bool closed_ = false;
  std::thread thread_;
};

}  // namespace aerobat::apps
