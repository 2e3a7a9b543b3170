#pragma once
// dds::Participant: a DDS domain participant on a domain confined to this host. Every domain is
// created in code with loopback_config(): the loopback interface only, multicast off, discovery by
// unicast to 127.0.0.1 (docs/dds.md). No environment is read: CYCLONEDDS_URI is ignored.
#include <dds/dds.h>

#include <cstdint>
#include <memory>
#include <string>

namespace workcell::dds {

// Processes on one domain on this host: discovery probes the participant indices 0 … this.
inline constexpr int kMaxParticipantIndex = 20;
// Cyclone's port mapping, 7400 + 250·domain + 11 + 2·index, stays below 65536 up to here.
inline constexpr std::uint32_t kMaxDomainId = 230;

// The Cyclone DDS configuration (XML) every domain of this module is created with.
std::string loopback_config();

class Participant {
 public:
  // The participants of one process on one domain id share its domain, which lives as long as the
  // last of them. Throws std::runtime_error when the domain or the participant cannot be created:
  // an id above kMaxDomainId, or one this process already uses with another configuration.
  explicit Participant(std::uint32_t domain_id);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t handle() const { return participant_; }
  std::uint32_t domain_id() const { return domain_id_; }

 private:
  class Domain;
  std::uint32_t domain_id_;
  std::shared_ptr<Domain> domain_;
  dds_entity_t participant_ = 0;
};

}  // namespace workcell::dds
