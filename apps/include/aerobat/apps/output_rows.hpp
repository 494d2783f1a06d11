#pragma once
/// \file output_rows.hpp
/// The rows of the files a run streams while it flies (trajectory.csv, plans.csv,
/// events.jsonl; DESIGN.md §5): one function per header and per row, shared by the flight
/// recorder and every reader of the format. Each writes whole lines ending in '\n'; numbers
/// take the stream's precision (the outputs use 9 digits).

#include <ostream>

#include "aerobat/apps/messages.hpp"
#include "aerobat/core/event.hpp"

namespace aerobat::apps {

/// trajectory.csv's header line.
void writeTrajectoryHeader(std::ostream& f);

/// One trajectory.csv row: the truth sample `t` with the estimate that was latest at its time
/// (`est` null: none yet, the estimate fields are left empty).
void writeTrajectoryRow(std::ostream& f, const TruthSample& t, const EstimateMsg* est);

/// plans.csv's header line.
void writePlansHeader(std::ostream& f);

/// One plans.csv row: one planning cycle.
void writePlanRow(std::ostream& f, const PlanRecord& pr);

/// One events.jsonl line: the event as a JSON object.
void writeEventLine(std::ostream& f, const core::Event& e);

}  // namespace aerobat::apps
