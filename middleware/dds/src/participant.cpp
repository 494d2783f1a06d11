#include "aerobat/dds/participant.hpp"

#include <map>
#include <mutex>
#include <stdexcept>

#include "aerobat/dds/dds_error.hpp"

namespace aerobat::dds {
namespace {

/// Domains this process created, with the number of live participants in each.
struct DomainRegistry {
  std::mutex mutex;
  std::map<int, std::pair<dds_entity_t, int>> domains;  // id -> (domain handle, participants)
};

DomainRegistry& registry() {
  static DomainRegistry r;
  return r;
}

}  // namespace

bool isValidInterfaceName(const std::string& name) noexcept {
  if (name.empty() || name.size() > 64) return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '_' || c == ':' || c == '-';
    if (!ok) return false;
  }
  return true;
}

std::string cycloneConfigXml(const std::string& interface_name) {
  // `lo` has no multicast: Cyclone says so once on stderr and discovers peers on the same host
  // by unicast. (Setting AllowMulticast=false instead stops that discovery: no peers left.)
  return "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface name=\"" + interface_name +
         "\"/></Interfaces></General></Domain></CycloneDDS>";
}

Participant::Participant(int domain, const std::string& interface_name)
    : domain_(domain), interface_(interface_name) {
  if (domain < 0 || domain > 232) throw std::invalid_argument("DDS domain must be in 0..232, got " + std::to_string(domain));
  if (!isValidInterfaceName(interface_name)) {
    throw std::invalid_argument("DDS interface name '" + interface_name + "' is not valid (1-64 of [A-Za-z0-9._:-])");
  }
  auto& r = registry();
  std::lock_guard lock(r.mutex);
  auto it = r.domains.find(domain);
  if (it == r.domains.end()) {
    const dds_entity_t d = dds_create_domain(static_cast<dds_domainid_t>(domain), cycloneConfigXml(interface_name).c_str());
    check(d, ("dds_create_domain(" + std::to_string(domain) + ", interface " + interface_name + ")").c_str());
    it = r.domains.emplace(domain, std::pair{d, 0}).first;
  }
  const dds_entity_t p = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (p < 0) {
    if (it->second.second == 0) {
      (void)dds_delete(it->second.first);
      r.domains.erase(it);
    }
    throw DdsError("dds_create_participant", p);
  }
  participant_ = Entity(p);
  ++it->second.second;
}

Participant::~Participant() {
  participant_.reset();
  auto& r = registry();
  std::lock_guard lock(r.mutex);
  auto it = r.domains.find(domain_);
  if (it != r.domains.end() && --it->second.second == 0) {
    (void)dds_delete(it->second.first);
    r.domains.erase(it);
  }
}

}  // namespace aerobat::dds
