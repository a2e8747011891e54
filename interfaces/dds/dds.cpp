#include "interfaces/dds/dds.hpp"

#include <filesystem>
#include <map>
#include <mutex>
#include <string>

namespace pinblast::dds {

DdsError::DdsError(std::string call, dds_return_t code)
    : std::runtime_error(call + ": " + dds_strretcode(code) + " (" + std::to_string(code) + ")"),
      call_(std::move(call)),
      code_(code) {}

dds_return_t check(dds_return_t rc, const char* call) {
  if (rc < 0) throw DdsError(call, rc);
  return rc;
}

Qos::Qos() : qos_(dds_create_qos()) {
  if (!qos_) throw DdsError("dds_create_qos", DDS_RETCODE_OUT_OF_RESOURCES);
}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    reset();
    handle_ = std::exchange(other.handle_, 0);
  }
  return *this;
}

void Entity::reset() noexcept {
  if (handle_ > 0) dds_delete(handle_);
  handle_ = 0;
}

namespace {

// Domains this process created from an explicit configuration, shared by its participants and
// deleted with the last of them (deleting a domain deletes every participant in it).
struct DomainRef {
  dds_entity_t handle = 0;
  int participants = 0;
  std::string xml;
};
std::mutex domains_mutex;
std::map<int, DomainRef> domains;

void acquire_domain(int domain_id, const std::string& xml) {
  const std::lock_guard lock(domains_mutex);
  DomainRef& d = domains[domain_id];
  if (d.participants > 0) {
    if (d.xml != xml) {
      throw std::invalid_argument("DDS configuration: domain_id: domain " +
                                  std::to_string(domain_id) +
                                  " is in use in this process with another configuration");
    }
  } else {
    const dds_entity_t h = dds_create_domain(static_cast<dds_domainid_t>(domain_id), xml.c_str());
    if (h < 0) {
      domains.erase(domain_id);
      // PRECONDITION_NOT_MET: the domain exists already, made by a participant created outside
      // this layer with another configuration; ERROR: the configuration was refused (Cyclone
      // logs why on stderr).
      throw DdsError("dds_create_domain", h);
    }
    d.handle = h;
    d.xml = xml;
  }
  ++d.participants;
}

void release_domain(int domain_id) noexcept {
  const std::lock_guard lock(domains_mutex);
  const auto it = domains.find(domain_id);
  if (it == domains.end()) return;
  if (--it->second.participants == 0) {
    dds_delete(it->second.handle);
    domains.erase(it);
  }
}

// The DDS Security identity of each domain's secured participants in this process. Cyclone
// 0.10.2's access-control plugin holds one permissions document per domain and process (the first
// participant's), so a second identity would silently act with the first one's permissions.
struct SecuredDomain {
  std::string identity;
  int participants = 0;
};
std::map<int, SecuredDomain> secured_domains;

std::string identity_of(const SecurityConfig& s) {
  std::string key;
  for (const std::string* f :
       {&s.identity_ca, &s.permissions_ca, &s.governance, &s.identity.certificate,
        &s.identity.private_key, &s.identity.permissions})
    key += std::filesystem::absolute(*f).lexically_normal().string() + '\n';
  return key;
}

void acquire_identity(int domain_id, const SecurityConfig& security) {
  const std::lock_guard lock(domains_mutex);
  SecuredDomain& d = secured_domains[domain_id];
  const std::string identity = identity_of(security);
  if (d.participants > 0 && d.identity != identity)
    throw std::invalid_argument(
        "DDS configuration: security: domain " + std::to_string(domain_id) +
        " has a secured participant with another identity in this process (Cyclone's access "
        "control holds one permissions document per domain and process)");
  d.identity = identity;
  ++d.participants;
}

void release_identity(int domain_id) noexcept {
  const std::lock_guard lock(domains_mutex);
  const auto it = secured_domains.find(domain_id);
  if (it != secured_domains.end() && --it->second.participants == 0) secured_domains.erase(it);
}

void check_config(const DdsConfig& config) {
  const std::vector<ConfigProblem> problems = validate(config);
  if (!problems.empty()) {
    throw std::invalid_argument("DDS configuration: " + problems.front().key + ": " +
                                problems.front().message);
  }
}

}  // namespace

Participant::Participant(const DdsConfig& config) : config_(config) {
  check_config(config_);
  const std::string xml = domain_xml(config_);
  if (!xml.empty()) {
    acquire_domain(config_.domain_id, xml);
    owns_domain_ref_ = true;
  }
  if (config_.security.enabled()) {
    try {
      acquire_identity(config_.domain_id, config_.security);
    } catch (...) {
      release();
      throw;
    }
    owns_identity_ = true;
  }
  // Security as the participant's QoS properties: its identity is its own, not the domain's.
  // A refusal (a bad certificate, a document not signed by the CA, no grant for the subject) is
  // only DDS_RETCODE_ERROR here; Cyclone logs the reason.
  Qos qos;
  for (const auto& [name, value] : security_properties(config_.security))
    dds_qset_prop(qos.get(), name.c_str(), value.c_str());
  const dds_entity_t h =
      dds_create_participant(static_cast<dds_domainid_t>(config_.domain_id), qos.get(), nullptr);
  if (h < 0) {
    release();
    throw DdsError("dds_create_participant", h);
  }
  Entity::operator=(Entity(h));
}

Participant::Participant(Participant&& other) noexcept
    : Entity(std::move(other)),
      config_(std::move(other.config_)),
      owns_domain_ref_(std::exchange(other.owns_domain_ref_, false)),
      owns_identity_(std::exchange(other.owns_identity_, false)) {}

Participant& Participant::operator=(Participant&& other) noexcept {
  if (this != &other) {
    reset();
    release();
    Entity::operator=(std::move(other));
    config_ = std::move(other.config_);
    owns_domain_ref_ = std::exchange(other.owns_domain_ref_, false);
    owns_identity_ = std::exchange(other.owns_identity_, false);
  }
  return *this;
}

Participant::~Participant() {
  reset();
  release();
}

void Participant::release() noexcept {
  if (owns_domain_ref_) release_domain(config_.domain_id);
  if (owns_identity_) release_identity(config_.domain_id);
  owns_domain_ref_ = false;
  owns_identity_ = false;
}

void Participant::assert_liveliness() const {
  check(dds_assert_liveliness(handle()), "dds_assert_liveliness");
}

Qos endpoint_qos(const Participant& participant, const Qos& topic_qos) {
  Qos q;
  check(dds_copy_qos(q.get(), topic_qos.get()), "dds_copy_qos");
  dds_qset_partition1(q.get(), participant.config().partition.c_str());
  return q;
}

dds_entity_t create_reader(const Participant& participant, dds_entity_t topic, const Qos& qos) {
  const dds_entity_t r = check(
      dds_create_reader(participant.handle(), topic, endpoint_qos(participant, qos).get(), nullptr),
      "dds_create_reader");
  const dds_return_t rc = dds_set_status_mask(r, reader_status_mask);
  if (rc < 0) {
    dds_delete(r);
    throw DdsError("dds_set_status_mask", rc);
  }
  return r;
}

DeadlineStatus poll_deadline_missed(dds_entity_t reader) {
  dds_requested_deadline_missed_status_t s;
  check(dds_get_requested_deadline_missed_status(reader, &s),
        "dds_get_requested_deadline_missed_status");
  return {s.total_count, s.total_count_change};
}

LivelinessStatus poll_liveliness(dds_entity_t reader) {
  dds_liveliness_changed_status_t s;
  check(dds_get_liveliness_changed_status(reader, &s), "dds_get_liveliness_changed_status");
  return {s.alive_count, s.not_alive_count, s.alive_count_change, s.not_alive_count_change};
}

std::uint32_t matched_writers(dds_entity_t reader) {
  dds_subscription_matched_status_t s;
  check(dds_get_subscription_matched_status(reader, &s), "dds_get_subscription_matched_status");
  return s.current_count;
}

std::uint32_t incompatible_offers(dds_entity_t reader) {
  dds_requested_incompatible_qos_status_t s;
  check(dds_get_requested_incompatible_qos_status(reader, &s),
        "dds_get_requested_incompatible_qos_status");
  return s.total_count;
}

WaitSet::WaitSet(const Participant& participant)
    : Entity(check(dds_create_waitset(participant.handle()), "dds_create_waitset")) {}

void WaitSet::attach(const Entity& entity, dds_attach_t token) {
  check(dds_waitset_attach(handle(), entity.handle(), token), "dds_waitset_attach");
}

void WaitSet::detach(const Entity& entity) {
  check(dds_waitset_detach(handle(), entity.handle()), "dds_waitset_detach");
}

int WaitSet::wait(std::chrono::nanoseconds timeout, std::span<dds_attach_t> triggered) const {
  return check(dds_waitset_wait(handle(), triggered.empty() ? nullptr : triggered.data(),
                                triggered.size(), static_cast<dds_duration_t>(timeout.count())),
               "dds_waitset_wait");
}

}  // namespace pinblast::dds
