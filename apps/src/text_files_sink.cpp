#include "aerobat/apps/text_files_sink.hpp"

#include <stdexcept>

#include "aerobat/apps/output_rows.hpp"

namespace aerobat::apps {

TextFilesSink::TextFilesSink(const std::filesystem::path& dir, double max_wait_s)
    : trajectory_(dir / "trajectory.csv"),
      plans_(dir / "plans.csv"),
      events_(dir / "events.jsonl"),
      max_wait_ns_(core::secondsToNs(max_wait_s)) {
  text_.precision(9);  // the precision of every output file
  writeTrajectoryHeader(text_);
  flush(text_, trajectory_);
  writePlansHeader(text_);
  flush(text_, plans_);
}

void TextFilesSink::flush(std::ostringstream& out, AppendFile& file) {
  const std::string rows = out.str();
  if (!rows.empty()) file.append(rows);
  out.str({});
  out.clear();
}

void TextFilesSink::trajectoryRows(std::ostringstream& out, bool all) {
  while (!waiting_.empty()) {
    const TruthSample& t = waiting_.front();
    while (!ahead_.empty() && ahead_.front().header.t_sample_ns <= t.header.t_sample_ns) {
      current_ = ahead_.front();
      ahead_.pop_front();
    }
    const bool paired = !ahead_.empty();  // a later estimate exists: no other will be chosen
    const bool stale = waiting_.back().header.t_sample_ns - t.header.t_sample_ns >= max_wait_ns_;
    if (!all && !paired && !stale) return;
    writeTrajectoryRow(out, t, current_ ? &*current_ : nullptr);
    waiting_.pop_front();
  }
}

void TextFilesSink::write(const RecordBatch& batch) noexcept {
  try {
    waiting_.insert(waiting_.end(), batch.truth.begin(), batch.truth.end());
    ahead_.insert(ahead_.end(), batch.estimates.begin(), batch.estimates.end());
    trajectoryRows(text_, false);
    flush(text_, trajectory_);
    for (const auto& p : batch.plans) {
      if (p) writePlanRow(text_, *p);
    }
    flush(text_, plans_);
    for (const auto& e : batch.events) writeEventLine(text_, e);
    flush(text_, events_);
  } catch (const std::exception&) {  // NOLINT(bugprone-empty-catch): out of memory; the rows are lost
    text_.str({});
    text_.clear();
  }
}

void TextFilesSink::finish() {
  trajectoryRows(text_, true);
  flush(text_, trajectory_);
  std::string failures;
  for (AppendFile* f : {&trajectory_, &plans_, &events_}) {
    try {
      f->close();
    } catch (const std::exception& e) {
      failures += (failures.empty() ? "" : "; ") + std::string(e.what());
    }
  }
  if (!failures.empty()) throw std::runtime_error(failures);
}

}  // namespace aerobat::apps
