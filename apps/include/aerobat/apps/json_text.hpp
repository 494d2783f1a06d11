#pragma once
/// \file json_text.hpp
/// The JSON files aerobat writes (summary.json, table.json, run.json, events.jsonl, `monitor
/// --json`) are nlohmann::ordered_json values (keys in the order they were set) turned into
/// text here, in one place.

#include <string>

#include <nlohmann/json.hpp>

namespace aerobat::apps {

/// A JSON value whose object keys keep their insertion order.
using Json = nlohmann::ordered_json;

/// `j` as JSON text, one line without spaces (or `indent` spaces a level): numbers as nlohmann writes them
/// (integers as integers, doubles in the shortest form that reads back to the same double), non-finite
/// doubles as null, and every ill-formed UTF-8 sequence in a string as U+FFFD (one per maximal
/// subpart, RFC 8259 §8.1: a JSON text is UTF-8), so user text (a mission name, an event's
/// detail) never makes a file unreadable.
[[nodiscard]] std::string jsonText(const Json& j, int indent = -1);

}  // namespace aerobat::apps
