#pragma once
/// \file dds_error.hpp
/// Errors of the DDS wrapper: set-up failures (participant, topic, reader, writer) throw
/// DdsError; per-sample operations (write, take) return a status instead (STYLE.md rule 9).

#include <stdexcept>
#include <string>

#include <dds/dds.h>

namespace aerobat::dds {

/// A Cyclone DDS call failed; what() names the call and Cyclone's reason.
class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& what_call, dds_return_t rc)
      : std::runtime_error(what_call + ": " + dds_strretcode(rc)), rc_(rc) {}
  [[nodiscard]] dds_return_t code() const noexcept { return rc_; }

 private:
  dds_return_t rc_;
};

/// Throws DdsError when `rc` is negative (a Cyclone error code); returns it otherwise.
inline dds_return_t check(dds_return_t rc, const char* what_call) {
  if (rc < 0) throw DdsError(what_call, rc);
  return rc;
}

}  // namespace aerobat::dds
