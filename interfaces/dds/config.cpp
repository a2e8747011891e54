#include "interfaces/dds/config.hpp"

#include <filesystem>
#include <string>

namespace pinblast::dds {

namespace {

bool valid_partition_char(char c) {
  // DDS partition names are matched as fnmatch patterns: '*', '?', '[' and '\' would make one
  // plant's partition match another's.
  return c > ' ' && c < 127 && c != '*' && c != '?' && c != '[' && c != ']' && c != '\\';
}

// The security files with their keys, in the order they are checked.
std::vector<std::pair<const char*, const std::string*>> security_files(const SecurityConfig& s) {
  return {{"security.identity_ca", &s.identity_ca},
          {"security.permissions_ca", &s.permissions_ca},
          {"security.governance", &s.governance},
          {"security.certificate", &s.identity.certificate},
          {"security.private_key", &s.identity.private_key},
          {"security.permissions", &s.identity.permissions}};
}

}  // namespace

bool SecurityConfig::enabled() const {
  for (const auto& [key, path] : security_files(*this))
    if (!path->empty()) return true;
  return false;
}

std::vector<ConfigProblem> validate(const DdsConfig& config) {
  std::vector<ConfigProblem> problems;
  if (config.domain_id < 0 || config.domain_id > 230) {
    problems.push_back(
        {"domain_id", std::to_string(config.domain_id) + " is outside the allowed range [0, 230]"});
  }
  if (config.partition.empty()) {
    problems.push_back({"partition", "must not be empty"});
  } else {
    for (const char c : config.partition) {
      if (!valid_partition_char(c)) {
        problems.push_back({"partition", "'" + config.partition +
                                             "' has a character outside printable ASCII or one "
                                             "of * ? [ ] \\ (partition names are patterns)"});
        break;
      }
    }
  }
  const auto positive = [&](const char* key, std::int64_t value) {
    if (value <= 0) {
      problems.push_back({key, std::to_string(value) + " ns must be positive"});
    }
  };
  positive("command_deadline_ns", config.command_deadline_ns);
  positive("command_lifespan_ns", config.command_lifespan_ns);
  positive("controller_lease_ns", config.controller_lease_ns);
  // Half a security configuration is refused, never run unsecured.
  if (config.security.enabled()) {
    for (const auto& [key, path] : security_files(config.security)) {
      if (path->empty())
        problems.push_back({key, "required when any security file is given"});
      else if (!std::filesystem::is_regular_file(*path))
        problems.push_back({key, "no such file: " + *path});
    }
  }
  return problems;
}

std::vector<std::pair<std::string, std::string>> security_properties(
    const SecurityConfig& security) {
  if (!security.enabled()) return {};
  // Cyclone finds its plugins by library name in its own folder; without all nine of these
  // properties it creates no secured participant.
  std::vector<std::pair<std::string, std::string>> p{
      {"dds.sec.auth.library.path", "dds_security_auth"},
      {"dds.sec.auth.library.init", "init_authentication"},
      {"dds.sec.auth.library.finalize", "finalize_authentication"},
      {"dds.sec.access.library.path", "dds_security_ac"},
      {"dds.sec.access.library.init", "init_access_control"},
      {"dds.sec.access.library.finalize", "finalize_access_control"},
      {"dds.sec.crypto.library.path", "dds_security_crypto"},
      {"dds.sec.crypto.library.init", "init_crypto"},
      {"dds.sec.crypto.library.finalize", "finalize_crypto"}};
  const auto file = [](const std::string& path) {
    return "file:" + std::filesystem::absolute(path).lexically_normal().string();
  };
  p.emplace_back("dds.sec.auth.identity_ca", file(security.identity_ca));
  p.emplace_back("dds.sec.auth.identity_certificate", file(security.identity.certificate));
  p.emplace_back("dds.sec.auth.private_key", file(security.identity.private_key));
  p.emplace_back("dds.sec.access.permissions_ca", file(security.permissions_ca));
  p.emplace_back("dds.sec.access.governance", file(security.governance));
  p.emplace_back("dds.sec.access.permissions", file(security.identity.permissions));
  return p;
}

std::string domain_xml(const DdsConfig& config) {
  std::string xml = config.loopback ? loopback_xml() : "";
  if (!config.cyclone_xml.empty()) {
    if (!xml.empty()) xml += ',';
    xml += config.cyclone_xml;
  }
  return xml;
}

}  // namespace pinblast::dds
