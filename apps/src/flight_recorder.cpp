#include "aerobat/apps/flight_recorder.hpp"

#include <iterator>
#include <stdexcept>

namespace aerobat::apps {

namespace {
template <typename V>
void moveAppend(V& to, V& from) {
  if (to.empty()) {
    to.swap(from);
  } else {
    to.insert(to.end(), std::make_move_iterator(from.begin()), std::make_move_iterator(from.end()));
  }
  from.clear();
}
}  // namespace

void RecordBatch::append(RecordBatch& other) {
  moveAppend(truth, other.truth);
  moveAppend(estimates, other.estimates);
  moveAppend(plans, other.plans);
  moveAppend(events, other.events);
  moveAppend(maps, other.maps);
  moveAppend(task_stats, other.task_stats);
  moveAppend(frames, other.frames);
}

FlightRecorder::FlightRecorder(std::vector<std::unique_ptr<RecordSink>> sinks, std::chrono::milliseconds period)
    : sinks_(std::move(sinks)), period_(period), thread_([this] { loop(); }) {}

FlightRecorder::~FlightRecorder() {
  try {
    close();
  } catch (const std::exception&) {  // NOLINT(bugprone-empty-catch): the caller did not ask
  }
}

void FlightRecorder::submit(RecordBatch& batch) {
  if (batch.empty()) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  pending_.append(batch);
  // No wake-up: the writer looks every period, so the producer never hands its core over.
}

void FlightRecorder::loop() {
  RecordBatch batch;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait_for(lock, period_, [this] { return stopping_ || !pending_.empty(); });
    const bool last = stopping_;
    batch.append(pending_);
    lock.unlock();
    if (!batch.empty()) {
      for (auto& sink : sinks_) sink->write(batch);
    }
    batch = RecordBatch{};
    lock.lock();
    if (last && pending_.empty()) return;
  }
}

void FlightRecorder::close() {
  if (closed_) return;
  closed_ = true;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  thread_.join();
  std::string failures;
  for (auto& sink : sinks_) {
    try {
      sink->finish();
    } catch (const std::exception& e) {
      failures += (failures.empty() ? "" : "; ") + std::string(e.what());
    }
  }
  if (!failures.empty()) throw std::runtime_error(failures);
}

}  // namespace aerobat::apps
