#include "workcell/dds/participant.hpp"

#include <fmt/format.h>

#include <map>
#include <mutex>
#include <stdexcept>

namespace workcell::dds {

std::string loopback_config() {
  // Interfaces: lo only, so nothing is sent on another network. AllowMulticast false: discovery
  // (SPDP) goes by unicast to the peers, here 127.0.0.1 at the ports of participant indices
  // 0 … MaxAutoParticipantIndex; ParticipantIndex auto gives each process of the domain its own.
  return fmt::format("<CycloneDDS><Domain id=\"any\">"
                     "<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
                     "<AllowMulticast>false</AllowMulticast></General>"
                     "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
                     "<MaxAutoParticipantIndex>{}</MaxAutoParticipantIndex>"
                     "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
                     "</Domain></CycloneDDS>",
                     kMaxParticipantIndex);
}

// A domain of this process, created with loopback_config(). Deleting it would delete every
// participant on it, so it is shared by them; creating and deleting it under one lock lets a new
// participant never race the deletion of the last one's domain.
class Participant::Domain {
 public:
  explicit Domain(std::uint32_t id) : handle_(dds_create_domain(id, loopback_config().c_str())) {
    if (handle_ == DDS_RETCODE_PRECONDITION_NOT_MET)
      throw std::runtime_error(
          fmt::format("DDS domain {} already exists in this process with another configuration", id));
    if (handle_ < 0)
      throw std::runtime_error(fmt::format("cannot create DDS domain {}: {}", id, dds_strretcode(handle_)));
  }
  ~Domain() { dds_delete(handle_); }
  Domain(const Domain&) = delete;
  Domain& operator=(const Domain&) = delete;

  static std::shared_ptr<Domain> shared(std::uint32_t id) {
    std::lock_guard lock(mutex_);
    std::weak_ptr<Domain>& slot = domains_[id];
    std::shared_ptr<Domain> domain = slot.lock();
    if (!domain) {
      domain.reset(new Domain(id), [](Domain* d) {
        std::lock_guard deleting(mutex_);
        delete d;
      });
      slot = domain;
    }
    return domain;
  }

 private:
  dds_entity_t handle_;
  static inline std::recursive_mutex
      mutex_;  // recursive: shared_ptr deletes at once if its control block cannot be allocated
  static inline std::map<std::uint32_t, std::weak_ptr<Domain>> domains_;
};

Participant::Participant(std::uint32_t domain_id) : domain_id_(domain_id) {
  if (domain_id > kMaxDomainId)
    throw std::runtime_error(fmt::format("DDS domain id {} is above {}", domain_id, kMaxDomainId));
  domain_ = Domain::shared(domain_id);
  participant_ = dds_create_participant(domain_id, nullptr, nullptr);
  if (participant_ < 0)
    throw std::runtime_error(
        fmt::format("cannot create a DDS participant on domain {}: {}", domain_id, dds_strretcode(participant_)));
}

Participant::~Participant() { dds_delete(participant_); }

}  // namespace workcell::dds
