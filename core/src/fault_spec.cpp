#include "aerobat/core/fault_spec.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "aerobat/core/config.hpp"

namespace aerobat::core {
namespace {

/// One key of the grammar: its name, what its value stands for, and the allowed range.
struct KeySpec {
  const char* key;
  const char* symbol;  ///< T, S, A, G, M, K
  double lo, hi;
  bool lo_open;        ///< lo itself not allowed
  bool integer;
};

constexpr KeySpec kAt{"at", "T", 0.0, 3600.0, false, false};
constexpr KeySpec kFor{"for", "S", 0.0, 3600.0, true, false};
constexpr KeySpec kAccel{"accel", "A", -1000.0, 1000.0, false, false};
constexpr KeySpec kGyro{"gyro", "G", -100.0, 100.0, false, false};
constexpr KeySpec kMs{"ms", "M", 0.0, 10'000.0, true, false};
constexpr KeySpec kCycles{"cycles", "K", 1.0, 100'000.0, false, true};

std::vector<KeySpec> keysOf(FaultKind k) {
  switch (k) {
    case FaultKind::kCameraBlackout:
    case FaultKind::kLidarDropout: return {kAt, kFor};
    case FaultKind::kImuSpike:
    case FaultKind::kImuBiasStep: return {kAt, kAccel, kGyro};
    case FaultKind::kFrameDelay: return {kAt, kFor, kMs};
    case FaultKind::kPlannerInfeasible: return {kAt, kCycles};
    case FaultKind::kSimStall: return {kAt, kMs};
    case FaultKind::kNone: break;
  }
  return {};
}

std::vector<std::string> splitOn(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::size_t from = 0;
  while (true) {
    const auto at = text.find(sep, from);
    parts.push_back(text.substr(from, at == std::string::npos ? std::string::npos : at - from));
    if (at == std::string::npos) return parts;
    from = at + 1;
  }
}

std::string number(double v) {
  std::ostringstream os;
  os.precision(9);
  os << v;
  return os.str();
}

double readValue(const std::string& fail_prefix, const KeySpec& k, const std::string& text) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto res = std::from_chars(text.data(), end, v);
  if (text.empty() || res.ec != std::errc() || res.ptr != end || !std::isfinite(v)) {
    throw ConfigError(fail_prefix + k.key + "='" + text + "' is not a finite number");
  }
  if (k.integer && v != std::floor(v)) throw ConfigError(fail_prefix + k.key + "='" + text + "' is not an integer");
  const bool low = k.lo_open ? !(v > k.lo) : v < k.lo;
  if (low || v > k.hi) {
    throw ConfigError(fail_prefix + k.key + "=" + text + " is out of range (allowed: " + (k.lo_open ? "more than " : "") +
                      number(k.lo) + " to " + number(k.hi) + ")");
  }
  return v;
}

}  // namespace

std::string faultGrammar(FaultKind kind) {
  std::string g(name(kind));
  for (const KeySpec& k : keysOf(kind)) g += std::string(":") + k.key + "=" + k.symbol;
  return g;
}

std::string faultGrammars() {
  std::string all;
  for (const auto& n : kFaultKindNames) all += (all.empty() ? "" : "; ") + faultGrammar(n.value);
  return all;
}

FaultSpec parseFault(const std::string& text) {
  const std::string quoted = "'" + text + "': ";
  const std::vector<std::string> parts = splitOn(text, ':');
  const auto kind = parseEnum(kFaultKindNames, parts[0]);
  if (!kind) {
    throw ConfigError(quoted + "unknown fault '" + parts[0] + "' (allowed: " + joinWords(enumNames(kFaultKindNames)) + ")");
  }
  const std::string expected = " (expected " + faultGrammar(*kind) + ")";
  const std::vector<KeySpec> keys = keysOf(*kind);
  std::vector<double> values(keys.size(), 0.0);
  std::vector<bool> seen(keys.size(), false);
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const std::string& field = parts[i];
    const auto eq = field.find('=');
    const std::string key = field.substr(0, eq);
    std::size_t j = 0;
    while (j < keys.size() && key != keys[j].key) ++j;
    if (eq == std::string::npos) throw ConfigError(quoted + "'" + field + "' is not key=value" + expected);
    if (j == keys.size()) throw ConfigError(quoted + "'" + key + "' is not a key of " + parts[0] + expected);
    if (seen[j]) throw ConfigError(quoted + key + " is given twice" + expected);
    values[j] = readValue(quoted, keys[j], field.substr(eq + 1));
    seen[j] = true;
  }
  for (std::size_t j = 0; j < keys.size(); ++j) {
    if (!seen[j]) throw ConfigError(quoted + "missing " + keys[j].key + "=" + keys[j].symbol + expected);
  }
  FaultSpec f;
  f.kind = *kind;
  for (std::size_t j = 0; j < keys.size(); ++j) {
    const std::string key = keys[j].key;
    const double v = values[j];
    if (key == "at") f.at_ns = secondsToNs(v);
    if (key == "for") f.for_ns = secondsToNs(v);
    if (key == "accel") f.accel_mps2 = v;
    if (key == "gyro") f.gyro_rad_s = v;
    if (key == "ms") f.delay_ns = static_cast<TimeNs>(std::llround(v * static_cast<double>(kNsPerMs)));
    if (key == "cycles") f.cycles = static_cast<long>(v);
  }
  return f;
}

std::string FaultSpec::text() const {
  std::string t(name(kind));
  for (const KeySpec& k : keysOf(kind)) {
    const std::string key = k.key;
    const double v = key == "at"      ? nsToSeconds(at_ns)
                     : key == "for"   ? nsToSeconds(for_ns)
                     : key == "accel" ? accel_mps2
                     : key == "gyro"  ? gyro_rad_s
                     : key == "ms"    ? nsToMs(delay_ns)
                                      : static_cast<double>(cycles);
    t += ":" + key + "=" + number(v);
  }
  return t;
}

}  // namespace aerobat::core
