// Where the plant's DDS traffic goes: domain, partition, network configuration and the QoS
// timings. A plain struct with its defaults; validated once, before any entity is created.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace pinblast::dds {

// One participant's identity under DDS Security (tools/make-dds-security.sh makes them).
struct Identity {
  std::string certificate;  // PEM identity certificate, signed by the identity CA
  std::string private_key;  // its PEM private key, unencrypted
  std::string permissions;  // the identity's grant, S/MIME signed by the permissions CA
};

// DDS Security with the plugins Cyclone ships (authentication, access control, cryptography):
// file paths, empty for an unsecured participant. Set, they are given to the participant as
// QoS properties, so participants of one process may hold different identities.
struct SecurityConfig {
  std::string identity_ca;     // PEM certificate of the CA that signs the identities
  std::string permissions_ca;  // PEM certificate of the CA that signs governance and permissions
  std::string governance;      // the domain's rules, S/MIME signed by the permissions CA
  Identity identity;
  bool enabled() const;
};

struct DdsConfig {
  // DDS domain; Cyclone derives the UDP ports from it (7400 + 250 * domain_id + ...), so at most
  // 230 keeps them below 65536.
  int domain_id = 42;
  // Every writer and reader of the plant is in this one partition: two plants (or two test runs)
  // on one domain stay apart.
  std::string partition = "pinblast";
  // true: the shipped loopback configuration (loopback.xml: 127.0.0.1 only, no multicast).
  // false: Cyclone's own configuration (CYCLONEDDS_URI, else its defaults: the first real
  // interface, multicast discovery).
  bool loopback = true;
  // More Cyclone configuration, read after the loopback one (or alone without loopback): XML text
  // or a file://PATH, e.g. a <Security> section or tracing. Empty: nothing more.
  std::string cyclone_xml;
  // The controller's commands: a reader of ValveSetpoint or PulsePlan reports a missed deadline
  // when an instance gets no new sample for this long, and a command older than the lifespan is
  // never delivered.
  std::int64_t command_deadline_ns = 500'000'000;
  std::int64_t command_lifespan_ns = 500'000'000;
  // The controller's writers are alive while its participant asserts liveliness (any write does)
  // at least this often; a valve sees the controller lost one lease after its last assertion.
  std::int64_t controller_lease_ns = 250'000'000;
  // Unsecured when empty (the default).
  SecurityConfig security;
};

// One thing wrong with a configuration: the key ("domain_id") and what is wrong with its value.
struct ConfigProblem {
  std::string key;
  std::string message;
};

// Every problem of the configuration, empty when it is valid. A security configuration needs
// all six files, each existing ("security.identity_ca", "security.certificate", ...).
std::vector<ConfigProblem> validate(const DdsConfig& config);

// The shipped loopback configuration (interfaces/dds/loopback.xml), as Cyclone XML.
const char* loopback_xml();

// The configuration a participant's domain is created with: loopback_xml() and then
// config.cyclone_xml, as Cyclone reads a list of sources ("<xml>,file://path"). Empty when
// neither applies: Cyclone then reads CYCLONEDDS_URI or uses its defaults.
std::string domain_xml(const DdsConfig& config);

// The participant's QoS properties of config.security: the three plugins
// (dds.sec.{auth,access,crypto}.library.{path,init,finalize}) and its files as "file:" URIs of
// absolute paths. Empty without security.
std::vector<std::pair<std::string, std::string>> security_properties(
    const SecurityConfig& security);

}  // namespace pinblast::dds
