#pragma once
/// \file participant.hpp
/// A DDS domain participant whose Cyclone DDS configuration pins one network interface
/// (DESIGN.md §6: `lo` in every shipped mission, test and benchmark). The configuration is
/// given to dds_create_domain() explicitly, so CYCLONEDDS_URI and the host's default
/// interface never decide where the traffic goes.
///
/// Within one process, all participants of one domain share that domain's configuration:
/// the first participant creates the domain, the last one deletes it (reference counted).
///
/// Threads: construct and destroy on one thread; handle() from any thread.

#include <string>

#include "aerobat/dds/entity.hpp"

namespace aerobat::dds {

/// Whether `name` can name a network interface or address in the Cyclone configuration:
/// 1–64 characters from [A-Za-z0-9._:-] (an interface such as `lo` or `eth0`, an IPv4 or IPv6
/// address). Names with other characters would break the XML. Existence is checked by Cyclone.
[[nodiscard]] bool isValidInterfaceName(const std::string& name) noexcept;

/// The Cyclone DDS XML configuration used for `interface_name` (e.g. "lo").
[[nodiscard]] std::string cycloneConfigXml(const std::string& interface_name);

class Participant {
 public:
  /// Throws DdsError when the domain or the participant cannot be created (e.g. no such
  /// interface), std::invalid_argument for a domain outside 0..232 or an invalid interface name.
  Participant(int domain, const std::string& interface_name);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  Participant(Participant&&) = delete;
  Participant& operator=(Participant&&) = delete;

  [[nodiscard]] dds_entity_t handle() const noexcept { return participant_.get(); }
  [[nodiscard]] int domain() const noexcept { return domain_; }
  [[nodiscard]] const std::string& interfaceName() const noexcept { return interface_; }

 private:
  int domain_;
  std::string interface_;
  Entity participant_;
};

}  // namespace aerobat::dds
